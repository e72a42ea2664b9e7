#include "render/SoftwareRenderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadcage {

namespace {

struct View {
  Vec3 eye, right, up;  // unit: towards the camera, screen right, screen up
  Vec3 center;
  double scale = 1;     // samples per mesh unit
  int w = 0, h = 0;     // sample grid
  Vec3 light;
  // Sample-space x (right), y (down), depth (towards the eye).
  Vec3 project(const Vec3& p) const {
    const Vec3 d = p - center;
    return Vec3(0.5 * w + scale * dot(d, right), 0.5 * h - scale * dot(d, up), dot(d, eye));
  }
};

View makeView(const PolyMesh& mesh, const RenderOptions& o) {
  View v;
  const double az = o.azimuthDegrees * M_PI / 180.0, el = o.elevationDegrees * M_PI / 180.0;
  v.eye = Vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  v.right = Vec3(std::cos(az), 0, -std::sin(az));
  v.up = cross(v.eye, v.right);
  v.center = o.center;
  double radius = o.radius;
  if (!(radius > 0)) std::tie(v.center, radius) = boundingSphere(mesh);
  if (!(radius > 0)) radius = 1;
  v.w = o.width * o.supersample;
  v.h = o.height * o.supersample;
  v.scale = std::min(v.w, v.h) / (2.0 * radius * o.margin);
  // A head light from above left, so faces square to the view are not all the same grey.
  v.light = (v.eye + 0.35 * v.up - 0.25 * v.right).normalized();
  return v;
}

// Corner (s, t) of corner k of a face with n corners (see RenderOptions::faceColor).
std::array<double, 2> cornerParameter(int k, int n) {
  if (n == 4) {
    static const double st[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    return {st[k][0], st[k][1]};
  }
  const double a = 2 * M_PI * k / n;
  return {0.5 + 0.5 * std::cos(a), 0.5 + 0.5 * std::sin(a)};
}

double edgeFunction(const Vec3& a, const Vec3& b, double x, double y) {
  return (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
}

}  // namespace

std::pair<Vec3, double> boundingSphere(const PolyMesh& mesh) {
  Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  bool any = false;
  for (auto v : mesh.vertices()) {
    if (v.valence() == 0) continue;
    lo.minimize(mesh.point(v));
    hi.maximize(mesh.point(v));
    any = true;
  }
  if (!any) return {Vec3(0, 0, 0), 0.0};
  return {0.5 * (lo + hi), 0.5 * (hi - lo).norm()};
}

double framingRadius(const PolyMesh& mesh, const Vec3& center, const std::vector<double>& azimuthsDegrees,
                     double elevationDegrees) {
  double radius = 0;
  for (double azimuth : azimuthsDegrees) {
    RenderOptions o;
    o.azimuthDegrees = azimuth;
    o.elevationDegrees = elevationDegrees;
    o.center = center;
    o.radius = 1;
    const View v = makeView(mesh, o);
    for (auto vh : mesh.vertices()) {
      if (vh.valence() == 0) continue;
      const Vec3 d = mesh.point(vh) - center;
      radius = std::max({radius, std::fabs(dot(d, v.right)), std::fabs(dot(d, v.up))});
    }
  }
  return radius;
}

RenderedImage renderMesh(const PolyMesh& mesh, const RenderOptions& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > 8192 || o.height > 8192 || o.supersample < 1 || o.supersample > 8)
    throw std::invalid_argument("renderMesh: image size 1..8192 and supersampling 1..8");
  const View v = makeView(mesh, o);
  const size_t samples = static_cast<size_t>(v.w) * static_cast<size_t>(v.h);
  const double none = -std::numeric_limits<double>::infinity();
  std::vector<double> depth(samples, none);
  std::vector<std::array<uint8_t, 3>> color(samples, o.background);
  std::vector<int> faceOf(samples, -1);

  std::vector<Vec3> screen(mesh.n_vertices());
  for (auto vh : mesh.vertices()) screen[vh.idx()] = v.project(mesh.point(vh));

  std::vector<int> corners;
  for (auto f : mesh.faces()) {
    corners.clear();
    for (auto vh : f.vertices()) corners.push_back(vh.idx());
    const int n = static_cast<int>(corners.size());
    if (n < 3) continue;
    // Newell normal: one shade per polygon, like a flat-shaded viewport.
    Vec3 normal(0, 0, 0);
    for (int k = 0; k < n; ++k) {
      const Vec3 &a = mesh.point(mesh.vertex_handle(corners[k])), &b = mesh.point(mesh.vertex_handle(corners[(k + 1) % n]));
      normal += Vec3((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
    }
    const double len = normal.norm();
    const double lambert = len > 0 ? std::fabs(dot(normal / len, v.light)) : 0.0;
    const double shade = o.ambient + (1 - o.ambient) * lambert;
    std::array<uint8_t, 3> flat;
    for (int c = 0; c < 3; ++c) flat[c] = static_cast<uint8_t>(std::lround(o.surface[c] * shade));
    for (int k = 1; k + 1 < n; ++k) {
      const int idx[3] = {0, k, k + 1};
      const Vec3 &a = screen[corners[0]], &b = screen[corners[k]], &c = screen[corners[k + 1]];
      const double area = edgeFunction(a, b, c[0], c[1]);
      if (area == 0) continue;
      const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a[0], b[0], c[0]}))));
      const int x1 = std::min(v.w - 1, static_cast<int>(std::ceil(std::max({a[0], b[0], c[0]}))));
      const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a[1], b[1], c[1]}))));
      const int y1 = std::min(v.h - 1, static_cast<int>(std::ceil(std::max({a[1], b[1], c[1]}))));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          const double px = x + 0.5, py = y + 0.5;
          // Barycentrics signed by the triangle's orientation, so both windings fill.
          const double wa = edgeFunction(b, c, px, py) / area, wb = edgeFunction(c, a, px, py) / area,
                       wc = edgeFunction(a, b, px, py) / area;
          if (wa < 0 || wb < 0 || wc < 0) continue;
          const double z = wa * a[2] + wb * b[2] + wc * c[2];
          const size_t i = static_cast<size_t>(y) * static_cast<size_t>(v.w) + static_cast<size_t>(x);
          if (z <= depth[i]) continue;
          depth[i] = z;
          faceOf[i] = f.idx();
          if (o.faceColor) {
            const auto p0 = cornerParameter(idx[0], n), p1 = cornerParameter(idx[1], n), p2 = cornerParameter(idx[2], n);
            const auto albedo = o.faceColor(f.idx(), wa * p0[0] + wb * p1[0] + wc * p2[0], wa * p0[1] + wb * p1[1] + wc * p2[1]);
            for (int ch = 0; ch < 3; ++ch) color[i][ch] = static_cast<uint8_t>(std::lround(albedo[ch] * shade));
          } else {
            color[i] = flat;
          }
        }
    }
  }

  if (o.drawEdges) {
    // A line sample shows where it is not behind the surface by more than a small
    // bias (the edge lies on its own faces); lines are `supersample` samples wide, about
    // one output pixel.
    const double bias = 2.0 / v.scale;
    const int half = o.supersample / 2;
    for (auto e : mesh.edges()) {
      const auto h = e.h0();
      const Vec3 &a = screen[h.from().idx()], &b = screen[h.to().idx()];
      const double length = std::max(std::fabs(b[0] - a[0]), std::fabs(b[1] - a[1]));
      const int steps = std::max(1, static_cast<int>(std::ceil(2 * length)));
      for (int k = 0; k <= steps; ++k) {
        const double u = static_cast<double>(k) / steps;
        const double x = a[0] + u * (b[0] - a[0]), y = a[1] + u * (b[1] - a[1]), z = a[2] + u * (b[2] - a[2]);
        const int cx = static_cast<int>(std::floor(x)), cy = static_cast<int>(std::floor(y));
        for (int dy = -half; dy < o.supersample - half; ++dy)
          for (int dx = -half; dx < o.supersample - half; ++dx) {
            const int sx = cx + dx, sy = cy + dy;
            if (sx < 0 || sy < 0 || sx >= v.w || sy >= v.h) continue;
            const size_t i = static_cast<size_t>(sy) * static_cast<size_t>(v.w) + static_cast<size_t>(sx);
            if (depth[i] == none || z + bias < depth[i]) continue;
            color[i] = o.edge;
          }
      }
    }
  }

  RenderedImage out;
  out.width = o.width;
  out.height = o.height;
  const size_t pixels = static_cast<size_t>(o.width) * static_cast<size_t>(o.height);
  out.rgb.resize(3 * pixels);
  out.coverage.resize(pixels);
  out.depth.resize(pixels);
  out.face.resize(pixels);
  const int ss = o.supersample;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) {
      int sum[3] = {0, 0, 0}, covered = 0;
      double nearest = none;
      for (int dy = 0; dy < ss; ++dy)
        for (int dx = 0; dx < ss; ++dx) {
          const size_t i = static_cast<size_t>(y * ss + dy) * static_cast<size_t>(v.w) + static_cast<size_t>(x * ss + dx);
          for (int c = 0; c < 3; ++c) sum[c] += color[i][c];
          if (depth[i] != none) {
            ++covered;
            nearest = std::max(nearest, depth[i]);
          }
        }
      const size_t p = static_cast<size_t>(y) * static_cast<size_t>(o.width) + static_cast<size_t>(x);
      for (int c = 0; c < 3; ++c) out.rgb[3 * p + static_cast<size_t>(c)] = static_cast<uint8_t>((sum[c] + ss * ss / 2) / (ss * ss));
      out.coverage[p] = static_cast<float>(covered) / static_cast<float>(ss * ss);
      out.depth[p] = nearest == none ? std::nanf("") : static_cast<float>(nearest);
      out.face[p] = faceOf[static_cast<size_t>(y * ss + ss / 2) * static_cast<size_t>(v.w) + static_cast<size_t>(x * ss + ss / 2)];
    }
  return out;
}

RenderedImage renderMesh(const TriMesh& mesh, const RenderOptions& options) {
  PolyMesh poly;
  for (auto v : mesh.vertices()) poly.add_vertex(mesh.point(v));
  std::vector<PolyMesh::VertexHandle> corners;
  for (auto f : mesh.faces()) {
    corners.clear();
    for (auto v : f.vertices()) corners.push_back(poly.vertex_handle(static_cast<unsigned>(v.idx())));
    poly.add_face(corners);
  }
  return renderMesh(poly, options);
}

}  // namespace quadcage
