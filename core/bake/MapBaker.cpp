#include "bake/MapBaker.h"

#include <omp.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "bake/SurfaceProjector.h"
#include "subdiv/Subdivision.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Unit face normals and angle-weighted pseudo-normals (Baerentzen and Aanaes 2005):
// the sign of (q - c) . n at the closest point c is the side q is on, with n the face
// normal inside a face, the sum of the two face normals on an edge and the
// angle-weighted vertex normal at a vertex.
struct PseudoNormals {
  std::vector<Vec3> face, edge, vertex;

  explicit PseudoNormals(const TriMesh& mesh)
      : face(mesh.n_faces(), Vec3(0, 0, 0)), edge(mesh.n_edges(), Vec3(0, 0, 0)), vertex(mesh.n_vertices(), Vec3(0, 0, 0)) {
    for (auto f : mesh.faces()) {
      auto h = f.halfedge();
      const Vec3 &a = mesh.point(h.from()), &b = mesh.point(h.to()), &c = mesh.point(h.next().to());
      Vec3 n = cross(b - a, c - a);
      double len = n.norm();
      if (!(len > 0)) continue;
      n /= len;
      face[f.idx()] = n;
      for (auto g : f.halfedges()) {
        edge[g.edge().idx()] += n;
        Vec3 e1 = mesh.point(g.next().to()) - mesh.point(g.to()), e2 = mesh.point(g.from()) - mesh.point(g.to());
        double angle = std::atan2(cross(e1, e2).norm(), dot(e1, e2));
        vertex[g.to().idx()] += angle * n;
      }
    }
  }
};

double signedDistance(const TriMesh& mesh, const PseudoNormals& normals, const Vec3& q, const ClosestPoint& c) {
  const Vec3 d = q - c.point;
  const double distance = d.norm();
  if (!(distance > 0)) return 0;
  auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(c.face)), mesh);
  auto h0 = f.halfedge(), h1 = h0.next(), h2 = h1.next();
  const Vec3 &p0 = mesh.point(h0.from()), &p1 = mesh.point(h0.to()), &p2 = mesh.point(h1.to());
  // Barycentric coordinates of c in (p0, p1, p2).
  const Vec3 v0 = p1 - p0, v1 = p2 - p0, v2 = c.point - p0;
  const double d00 = dot(v0, v0), d01 = dot(v0, v1), d11 = dot(v1, v1), d20 = dot(v2, v0), d21 = dot(v2, v1);
  const double denom = d00 * d11 - d01 * d01;
  Vec3 n = normals.face[f.idx()];
  if (denom > 0) {
    const double l1 = (d11 * d20 - d01 * d21) / denom, l2 = (d00 * d21 - d01 * d20) / denom, l0 = 1 - l1 - l2;
    constexpr double eps = 1e-7;
    const bool z0 = l0 < eps, z1 = l1 < eps, z2 = l2 < eps;
    if (z1 && z2) n = normals.vertex[h0.from().idx()];
    else if (z0 && z2) n = normals.vertex[h0.to().idx()];
    else if (z0 && z1) n = normals.vertex[h1.to().idx()];
    else if (z0) n = normals.edge[h1.edge().idx()];  // p1 - p2
    else if (z1) n = normals.edge[h2.edge().idx()];  // p2 - p0
    else if (z2) n = normals.edge[h0.edge().idx()];  // p0 - p1
  }
  return dot(d, n) >= 0 ? distance : -distance;
}

}  // namespace

unsigned parseBakeMaps(const std::string& list) {
  unsigned maps = 0;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    if (name == "distortion") maps |= kBakeDistortion;
    else if (name == "flip") maps |= kBakeFlip;
    else if (name == "deviation") maps |= kBakeDeviation;
    else if (name == "all") maps |= kBakeAll;
    else throw std::invalid_argument("--maps: unknown map '" + name + "' (use distortion, flip, deviation)");
  }
  if (maps == 0) throw std::invalid_argument("--maps: no map given (use distortion, flip, deviation)");
  return maps;
}

const BakedChannel* BakeResult::channel(const std::string& name) const {
  for (const auto& c : channels)
    if (c.name == name) return &c;
  return nullptr;
}

TriangleDistortion triangleDistortion(const TriMesh& input, const IntegerGridMap& map, OpenMesh::FaceHandle fh) {
  TriangleDistortion d;
  auto f = OpenMesh::make_smart(fh, input);
  auto h = f.halfedge();
  const Vec3 p0 = input.point(h.from()), p1 = input.point(h.to()), p2 = input.point(h.next().to());
  const Vec3 n = cross(p1 - p0, p2 - p0);
  const auto uv = faceUvs(input, map, f);
  const double areaUv = 0.5 * ((uv[1][0] - uv[0][0]) * (uv[2][1] - uv[0][1]) - (uv[2][0] - uv[0][0]) * (uv[1][1] - uv[0][1]));
  if (!(n.norm() > 0) || areaUv == 0 || !(map.scale > 0)) {
    d.flipped = true;
    d.dirichlet = d.conformal = d.area = kNaN;
    return d;
  }
  // The triangle in its own frame (e1 along p0p1, e2 = n x e1), as MapQuality does.
  const Vec3 e1 = (p1 - p0).normalized(), e2 = cross(n.normalized(), e1);
  Eigen::Matrix2d X, U;
  X << dot(p1 - p0, e1), dot(p2 - p0, e1), dot(p1 - p0, e2), dot(p2 - p0, e2);
  U << uv[1][0] - uv[0][0], uv[2][0] - uv[0][0], uv[1][1] - uv[0][1], uv[2][1] - uv[0][1];
  const Eigen::Matrix2d J = U * X.inverse() / map.scale;
  d.flipped = !(J.determinant() > 0);
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(J);
  const double s1 = svd.singularValues()[0], s2 = svd.singularValues()[1];
  if (!(s2 > 0)) {
    d.flipped = true;
    d.dirichlet = d.conformal = d.area = kNaN;
    return d;
  }
  d.dirichlet = s1 * s1 + s2 * s2 + 1 / (s1 * s1) + 1 / (s2 * s2);
  d.conformal = s1 / s2;
  d.area = s1 * s2;
  return d;
}

BakeResult bakeMaps(const TriMesh& input, const IntegerGridMap& map, const PolyMesh& cage, const BakeOptions& options) {
  if (options.maps == 0 || (options.maps & ~static_cast<unsigned>(kBakeAll)) != 0)
    throw std::invalid_argument("bake: no maps, or an unknown map, requested");
  if (map.cornerUv.size() != input.n_halfedges())
    throw std::invalid_argument("bake: the map has " + std::to_string(map.cornerUv.size()) + " corner uvs for " +
                                std::to_string(input.n_halfedges()) + " halfedges");
  if (cage.n_faces() == 0) throw std::invalid_argument("bake: the cage has no faces");
  auto t = Clock::now();
  BakeResult r;
  r.atlas = layoutAtlas(static_cast<int>(cage.n_faces()), options.atlas);
  const TextureAtlas& a = r.atlas;
  const bool distortion = options.maps & kBakeDistortion, flip = options.maps & kBakeFlip,
             deviation = options.maps & kBakeDeviation;
  const size_t texels = static_cast<size_t>(a.width) * static_cast<size_t>(a.height);
  auto addChannel = [&](const char* name, const char* group) {
    r.channels.push_back({name, group, std::vector<float>(texels, 0.0f)});
    return r.channels.size() - 1;
  };
  constexpr size_t kNone = static_cast<size_t>(-1);
  size_t cDirichlet = kNone, cConformal = kNone, cArea = kNone, cFlip = kNone, cDeviation = kNone;
  if (distortion) {
    cDirichlet = addChannel("dirichlet", "distortion");
    cConformal = addChannel("conformal", "distortion");
    cArea = addChannel("area", "distortion");
  }
  if (flip) cFlip = addChannel("flip", "flip");
  if (deviation) cDeviation = addChannel("deviation", "deviation");
  r.coverage.assign(texels, 0);

  SurfaceProjector projector(input);
  if (projector.empty()) throw std::invalid_argument("bake: the input mesh has no area");
  r.bboxDiagonal = projector.boundingBoxDiagonal();
  std::vector<TriangleDistortion> perFace;
  if (distortion || flip) {
    perFace.resize(input.n_faces());
    for (auto f : input.faces()) perFace[f.idx()] = triangleDistortion(input, map, f);
  }
  std::unique_ptr<LimitEvaluator> limit;
  std::unique_ptr<PseudoNormals> normals;
  if (deviation) {
    limit = std::make_unique<LimitEvaluator>(cage);
    normals = std::make_unique<PseudoNormals>(input);
  }
  const int T = a.tileSize;
  std::vector<std::array<double, 2>> st;  // raster order: rows from the top
  st.reserve(static_cast<size_t>(T) * static_cast<size_t>(T));
  for (int row = 0; row < T; ++row)
    for (int i = 0; i < T; ++i) st.push_back(a.texelParameter(i, row));
  std::vector<int> quads;
  for (auto f : cage.faces()) {
    if (f.valence() == 4) quads.push_back(f.idx());
    else ++r.skippedFaces;
  }
  r.bakedFaces = static_cast<int>(quads.size());
  r.threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  r.secondsSetup = since(t);

  t = Clock::now();
  const double diagonal = r.bboxDiagonal > 0 ? r.bboxDiagonal : 1.0;
  std::vector<std::string> errors(quads.size());
  const long nQuads = static_cast<long>(quads.size());
#pragma omp parallel for schedule(dynamic, 4) num_threads(r.threads)
  for (long q = 0; q < nQuads; ++q) {
    try {
      const int face = quads[static_cast<size_t>(q)];
      auto fh = OpenMesh::make_smart(cage.face_handle(static_cast<unsigned>(face)), cage);
      std::array<Vec3, 4> p;
      int k = 0;
      for (auto v : fh.vertices()) p[k++] = cage.point(v);
      // A face OpenSubdiv gives no limit patch keeps NaN deviations (counted), rather
      // than failing the whole bake.
      std::vector<LimitSample> samples;
      bool hasLimit = deviation;
      if (deviation) {
        try {
          samples = limit->evaluate(face, st);
        } catch (const std::exception&) {
          hasLimit = false;
#pragma omp atomic
          ++r.facesWithoutLimit;
        }
      }
      const int x0 = a.tileX(face), y0 = a.tileY(face);
      ClosestPoint hint, rowHint;
      for (int row = 0; row < T; ++row) {
        if (row > 0) hint = rowHint;
        for (int i = 0; i < T; ++i) {
          const size_t j = static_cast<size_t>(row) * static_cast<size_t>(T) + static_cast<size_t>(i);
          const double s = st[j][0], tt = st[j][1];
          const Vec3 point = (1 - s) * (1 - tt) * p[0] + s * (1 - tt) * p[1] + s * tt * p[2] + (1 - s) * tt * p[3];
          const ClosestPoint c = hint.face >= 0 ? projector.closest(point, hint) : projector.closest(point);
          hint = c;
          if (i == 0) rowHint = c;
          const size_t texel = r.texel(x0 + i, y0 + row);
          if (distortion || flip) {
            const TriangleDistortion& d = perFace[static_cast<size_t>(c.face)];
            if (distortion) {
              r.channels[cDirichlet].values[texel] = static_cast<float>(d.dirichlet);
              r.channels[cConformal].values[texel] = static_cast<float>(d.conformal);
              r.channels[cArea].values[texel] = static_cast<float>(d.area);
            }
            if (flip) r.channels[cFlip].values[texel] = d.flipped ? 1.0f : 0.0f;
          }
          if (deviation && !hasLimit) {
            r.channels[cDeviation].values[texel] = std::numeric_limits<float>::quiet_NaN();
          } else if (deviation) {
            const Vec3& onLimit = samples[j].position;
            const ClosestPoint e = projector.closest(onLimit, c);
            r.channels[cDeviation].values[texel] = static_cast<float>(signedDistance(input, *normals, onLimit, e) / diagonal);
          }
          r.coverage[texel] = 1;
        }
      }
    } catch (const std::exception& e) {
      errors[static_cast<size_t>(q)] = e.what();
    }
  }
  for (const auto& e : errors)
    if (!e.empty()) throw std::runtime_error("bake: " + e);
  for (uint8_t c : r.coverage) r.bakedTexels += c;
  if (flip)
    for (size_t i = 0; i < texels; ++i) r.flipTexels += r.coverage[i] && r.channels[cFlip].values[i] > 0.5f;
  r.secondsBake = since(t);

  // Dilation: each round fills the empty texels next to filled ones (as they were at
  // the start of the round) with the mean of their filled 8-neighbours' finite values.
  t = Clock::now();
  const int W = a.width, H = a.height;
  std::vector<uint8_t> before;
  for (int round = 0; round < a.gutter; ++round) {
    before = r.coverage;
#pragma omp parallel for schedule(static) num_threads(r.threads)
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const size_t here = r.texel(x, y);
        if (before[here]) continue;
        int filled = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((dx || dy) && nx >= 0 && ny >= 0 && nx < W && ny < H && before[r.texel(nx, ny)]) ++filled;
          }
        if (!filled) continue;
        for (auto& channel : r.channels) {
          double sum = 0;
          int count = 0;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = x + dx, ny = y + dy;
              if (!(dx || dy) || nx < 0 || ny < 0 || nx >= W || ny >= H || !before[r.texel(nx, ny)]) continue;
              const float v = channel.values[r.texel(nx, ny)];
              if (std::isfinite(v)) {
                sum += v;
                ++count;
              }
            }
          channel.values[here] = count ? static_cast<float>(sum / count) : std::numeric_limits<float>::quiet_NaN();
        }
        r.coverage[here] = 2;
      }
    }
  }
  r.secondsDilate = since(t);
  return r;
}

}  // namespace quadcage
