#include "comb/StrokeSamples.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace quadcage {

namespace {
std::array<Vec3, 3> corners(const TriMesh& mesh, int face) {
  auto h = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(face)), mesh).halfedge();
  return {mesh.point(h.from()), mesh.point(h.to()), mesh.point(h.next().to())};
}
}  // namespace

Vec3 samplePoint(const TriMesh& mesh, const SurfaceSample& s) {
  auto c = corners(mesh, s.face);
  return s.bary[0] * c[0] + s.bary[1] * c[1] + s.bary[2] * c[2];
}

SurfaceSample sampleInFace(const TriMesh& mesh, int face, const Vec3& p) {
  auto c = corners(mesh, face);
  // Least squares in the triangle's plane (p may be off it by round-off).
  const Vec3 a = c[1] - c[0], b = c[2] - c[0], d = p - c[0];
  const double aa = dot(a, a), ab = dot(a, b), bb = dot(b, b), da = dot(d, a), db = dot(d, b);
  const double det = aa * bb - ab * ab;
  SurfaceSample s;
  s.face = face;
  if (!(det > 0)) return s;  // zero area: its first corner
  double u = (bb * da - ab * db) / det, v = (aa * db - ab * da) / det;
  u = std::clamp(u, 0.0, 1.0);
  v = std::clamp(v, 0.0, 1.0);
  if (u + v > 1) {
    const double sum = u + v;
    u /= sum;
    v /= sum;
  }
  s.bary = {1 - u - v, u, v};
  return s;
}

std::vector<SurfaceSample> projectStroke(const TriMesh& mesh, const SurfaceProjector& projector,
                                         const std::vector<Vec3>& points) {
  if (projector.empty()) throw std::invalid_argument("the mesh has no face with area to project a stroke on");
  std::vector<SurfaceSample> samples;
  ClosestPoint previous;
  Vec3 last(0, 0, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw std::invalid_argument("stroke point " + std::to_string(i) + " is not finite");
    // The previous answer as hint: consecutive points are close (only a speed-up).
    ClosestPoint c = previous.face >= 0 ? projector.closest(p, previous) : projector.closest(p);
    previous = c;
    if (!samples.empty() && c.point == last) continue;
    last = c.point;
    samples.push_back(sampleInFace(mesh, c.face, c.point));
  }
  return samples;
}

}  // namespace quadcage
