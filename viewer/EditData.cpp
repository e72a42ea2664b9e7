#include "EditData.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "OverlayData.h"
#include "Style.h"

namespace quadcage::viewer {

namespace {

void push3(std::vector<float>& out, const Vec3& p) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k]));
}

void pushSegment(std::vector<float>& out, const Vec3& a, const Vec3& b, const std::array<uint8_t, 3>& rgb8) {
  push3(out, a);
  push3(out, b);
  for (int k = 0; k < 3; ++k) out.push_back(rgb8[k] / 255.0f);
  out.push_back(1.0f);
}

Eigen::Vector3d toEigen(const Vec3& p) { return {p[0], p[1], p[2]}; }

}  // namespace

std::vector<float> lineEdgeSegments(const TriMesh& mesh, const std::vector<char>& lineEdge) {
  std::vector<float> out;
  const size_t n = std::min(lineEdge.size(), static_cast<size_t>(mesh.n_edges()));
  for (size_t e = 0; e < n; ++e) {
    if (!lineEdge[e]) continue;
    const auto h = mesh.halfedge_handle(mesh.edge_handle(static_cast<unsigned>(e)), 0);
    pushSegment(out, mesh.point(mesh.from_vertex_handle(h)), mesh.point(mesh.to_vertex_handle(h)),
                style::kFeatureLineRGB8);
  }
  return out;
}

std::vector<float> vertexPathSegments(const TriMesh& mesh, const std::vector<int>& vertices,
                                      const std::array<uint8_t, 3>& rgb8) {
  std::vector<float> out;
  for (size_t i = 1; i < vertices.size(); ++i)
    pushSegment(out, mesh.point(mesh.vertex_handle(static_cast<unsigned>(vertices[i - 1]))),
                mesh.point(mesh.vertex_handle(static_cast<unsigned>(vertices[i]))), rgb8);
  return out;
}

std::optional<Eigen::Vector2d> projectToWindow(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                                               const Eigen::Vector3d& point, int width, int height) {
  if (width <= 0 || height <= 0) return std::nullopt;
  const Eigen::Vector4d clip =
      projection.cast<double>() * view.cast<double>() * Eigen::Vector4d(point.x(), point.y(), point.z(), 1.0);
  if (clip.w() <= 0) return std::nullopt;  // behind the eye
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if (std::abs(ndc.x()) > 1 || std::abs(ndc.y()) > 1 || std::abs(ndc.z()) > 1) return std::nullopt;
  // The inverse of screenRay's pixel centre: ndcX = 2 (x + 0.5) / width - 1.
  return Eigen::Vector2d((ndc.x() + 1.0) * 0.5 * width - 0.5, (1.0 - ndc.y()) * 0.5 * height - 0.5);
}

namespace {

// The vertex lies on the surface: hidden when the ray to it hits the surface farther
// than the tolerance in front of it. (A ray through a vertex may slip between its faces
// by rounding: a miss or a hit behind it counts as visible.)
bool visibleAt(const Eigen::Vector3d& p, const Eigen::Vector2d& window, const Eigen::Matrix4f& view,
               const Eigen::Matrix4f& projection, int width, int height, const SingularityPickOptions& options) {
  if (!options.picker || options.visibleTolerance <= 0) return true;
  const Ray ray = screenRay(view, projection, window.x(), window.y(), width, height);
  const std::optional<PickHit> hit = options.picker->pick(ray);
  const double length = ray.direction.norm();
  const double tVertex = (p - ray.origin).dot(ray.direction) / (length * length);
  return !hit || (tVertex - hit->t) * length <= options.visibleTolerance;
}

}  // namespace

std::optional<int> pickSingularity(const TriMesh& mesh, const std::vector<int>& candidates, const Eigen::Matrix4f& view,
                                   const Eigen::Matrix4f& projection, int width, int height, double x, double y,
                                   const SingularityPickOptions& options) {
  std::optional<int> best;
  double bestDistance = options.maxPixels;
  for (int v : candidates) {
    if (v < 0 || v >= static_cast<int>(mesh.n_vertices())) continue;
    const Eigen::Vector3d p = toEigen(mesh.point(mesh.vertex_handle(static_cast<unsigned>(v))));
    const std::optional<Eigen::Vector2d> w = projectToWindow(view, projection, p, width, height);
    if (!w) continue;
    const double d = std::hypot(w->x() - x, w->y() - y);
    if (d > bestDistance || !visibleAt(p, *w, view, projection, width, height, options)) continue;
    best = v;
    bestDistance = d;
  }
  return best;
}

std::vector<int> singularitiesInBox(const TriMesh& mesh, const std::vector<int>& candidates,
                                    const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width,
                                    int height, double x0, double y0, double x1, double y1,
                                    const SingularityPickOptions& options) {
  const double left = std::min(x0, x1), right = std::max(x0, x1), top = std::min(y0, y1), bottom = std::max(y0, y1);
  std::vector<int> inside;
  for (int v : candidates) {
    if (v < 0 || v >= static_cast<int>(mesh.n_vertices())) continue;
    const Eigen::Vector3d p = toEigen(mesh.point(mesh.vertex_handle(static_cast<unsigned>(v))));
    const std::optional<Eigen::Vector2d> w = projectToWindow(view, projection, p, width, height);
    if (!w || w->x() < left || w->x() > right || w->y() < top || w->y() > bottom) continue;
    if (visibleAt(p, *w, view, projection, width, height, options)) inside.push_back(v);
  }
  return inside;
}

SelectionPoints selectionPoints(const TriMesh& mesh, const std::vector<int>& vertices, const std::vector<int>& index4) {
  SelectionPoints out;
  auto push = [&](std::vector<float>& to, const Vec3& p, const std::array<uint8_t, 3>& rgb8) {
    push3(to, p);
    for (int k = 0; k < 3; ++k) to.push_back(rgb8[k] / 255.0f);
    to.push_back(kPointDisc);
  };
  for (size_t i = 0; i < vertices.size() && i < index4.size(); ++i) {
    const int v = vertices[i];
    if (v < 0 || v >= static_cast<int>(mesh.n_vertices())) continue;
    const Vec3 p = mesh.point(mesh.vertex_handle(static_cast<unsigned>(v)));
    push(out.ring, p, style::kSelectionRGB8);
    push(out.centre, p, style::singularityRGB8(index4[i]));
  }
  return out;
}

std::optional<SurfaceSample> sampleAtVertex(const TriMesh& mesh, int v) {
  const auto vh = mesh.vertex_handle(static_cast<unsigned>(v));
  for (auto fh : mesh.vf_range(vh)) {
    auto h = OpenMesh::make_smart(mesh.halfedge_handle(fh), mesh);
    SurfaceSample s;
    s.face = fh.idx();
    s.bary = {0, 0, 0};
    // Face frame order: p0 = from(halfedge(f)), p1 = to, p2 = next's to.
    const int corners[3] = {h.from().idx(), h.to().idx(), h.next().to().idx()};
    for (int k = 0; k < 3; ++k)
      if (corners[k] == v) s.bary[k] = 1.0;
    return s;
  }
  return std::nullopt;
}

}  // namespace quadcage::viewer
