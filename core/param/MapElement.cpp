#include "param/MapElement.h"

#include <Eigen/Dense>
#include <cmath>

namespace quadcage {

namespace {
Eigen::Vector2d rot90(const Eigen::Vector2d& v) { return {-v[1], v[0]}; }
}  // namespace

MapElement makeMapElement(const TriMesh& mesh, const SurfaceGeometry& geometry, double theta,
                          OpenMesh::SmartFaceHandle f, double lengthCell) {
  MapElement el;
  auto h = f.halfedge();
  el.corner = {h.prev().idx(), h.idx(), h.next().idx()};
  const FaceFrame& fr = geometry.frames[f.idx()];
  Vec3 p0 = mesh.point(h.from()), p1 = mesh.point(h.to()), p2 = mesh.point(h.next().to());
  el.x[0] = {0, 0};
  el.x[1] = {snapToGrid(dot(p1 - p0, fr.e1), lengthCell), snapToGrid(dot(p1 - p0, fr.e2), lengthCell)};
  el.x[2] = {snapToGrid(dot(p2 - p0, fr.e1), lengthCell), snapToGrid(dot(p2 - p0, fr.e2), lengthCell)};
  el.area = 0.5 * (el.x[1][0] * el.x[2][1] - el.x[1][1] * el.x[2][0]);
  if (!(el.area > 0) || fr.area <= 0) el.area = 0;
  for (int i = 0; i < 3; ++i)
    el.grad[i] = el.area > 0 ? Eigen::Vector2d(rot90(el.x[(i + 2) % 3] - el.x[(i + 1) % 3]) / (2 * el.area))
                             : Eigen::Vector2d(0, 0);
  theta = snapAngle(theta);  // solver output: round-off must not steer the rounding
  el.a = {std::cos(theta), std::sin(theta)};
  el.b = rot90(el.a);
  return el;
}

void setTargetDensity(MapElement& el, double density) {
  el.a *= density / el.density;
  el.b *= density / el.density;
  el.density = density;
}

Eigen::Matrix2d quarterTurns(int k) {
  k = ((k % 4) + 4) % 4;
  Eigen::Matrix2d r;
  switch (k) {
    case 0: r << 1, 0, 0, 1; break;
    case 1: r << 0, -1, 1, 0; break;
    case 2: r << -1, 0, 0, -1; break;
    default: r << 0, 1, -1, 0; break;
  }
  return r;
}

Eigen::Matrix2d mapJacobian(const MapElement& el, const std::array<Eigen::Vector2d, 3>& uv) {
  Eigen::Matrix2d X, U;
  X.col(0) = el.x[1] - el.x[0];
  X.col(1) = el.x[2] - el.x[0];
  U.col(0) = uv[1] - uv[0];
  U.col(1) = uv[2] - uv[0];
  return std::fabs(X.determinant()) > 0 ? Eigen::Matrix2d(U * X.inverse()) : Eigen::Matrix2d::Zero();
}

}  // namespace quadcage
