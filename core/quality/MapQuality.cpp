#include "quality/MapQuality.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace quadcage {

namespace {

std::array<double, 2> rotate(const Uv& p, int k) {
  switch (((k % 4) + 4) % 4) {
    case 0: return {p[0], p[1]};
    case 1: return {-p[1], p[0]};
    case 2: return {-p[0], -p[1]};
    default: return {p[1], -p[0]};
  }
}

DistributionStats stats(std::vector<double> values) {
  DistributionStats s;
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  s.p95 = values[std::min(values.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(values.size())))];
  s.max = values.back();
  return s;
}

double gridDistance(double x) { return std::fabs(x - std::round(x)); }

}  // namespace

EdgeTransition edgeTransition(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::EdgeHandle eh) {
  auto e = OpenMesh::make_smart(eh, mesh);
  auto h0 = e.h0(), h1 = e.h1();
  const Uv& l0 = map.cornerUv[h0.prev().idx()];  // from(h0) in f
  const Uv& l1 = map.cornerUv[h0.idx()];         // to(h0) in f
  const Uv& r0 = map.cornerUv[h1.idx()];         // from(h0) in g
  const Uv& r1 = map.cornerUv[h1.prev().idx()];  // to(h0) in g
  EdgeTransition t;
  double lx = l1[0] - l0[0], ly = l1[1] - l0[1], rx = r1[0] - r0[0], ry = r1[1] - r0[1];
  if (lx * lx + ly * ly > 0 && rx * rx + ry * ry > 0) {
    double angle = std::atan2(lx * ry - ly * rx, lx * rx + ly * ry);
    t.rotation = ((static_cast<int>(std::lround(angle / M_PI_2)) % 4) + 4) % 4;
  }
  auto rl0 = rotate(l0, t.rotation), rl1 = rotate(l1, t.rotation);
  t.translation = {std::round(r0[0] - rl0[0]), std::round(r0[1] - rl0[1])};
  for (int c = 0; c < 2; ++c) {
    t.residual = std::max(t.residual, std::fabs(rl0[c] + t.translation[c] - r0[c]));
    t.residual = std::max(t.residual, std::fabs(rl1[c] + t.translation[c] - r1[c]));
  }
  return t;
}

MapQuality measureMapQuality(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& singularVertices) {
  MapQuality q;
  std::vector<double> conformal, area;
  const double s2 = map.scale * map.scale;
  for (auto f : mesh.faces()) {
    auto h = f.halfedge();
    Vec3 p0 = mesh.point(h.from()), p1 = mesh.point(h.to()), p2 = mesh.point(h.next().to());
    Vec3 n = cross(p1 - p0, p2 - p0);
    double area3 = 0.5 * n.norm();
    double areaUv = uvSignedArea(mesh, map, f);
    if (area3 <= 0 || areaUv == 0) {
      ++q.degenerate;
      continue;
    }
    if (areaUv < 0) {
      ++q.flipped;
      q.flippedFaces.push_back(f.idx());
      continue;
    }
    Vec3 e1 = (p1 - p0).normalized(), e2 = cross(n.normalized(), e1);
    Eigen::Matrix2d X, U;
    X << dot(p1 - p0, e1), dot(p2 - p0, e1), dot(p1 - p0, e2), dot(p2 - p0, e2);
    auto uv = faceUvs(mesh, map, f);
    U << uv[1][0] - uv[0][0], uv[2][0] - uv[0][0], uv[1][1] - uv[0][1], uv[2][1] - uv[0][1];
    Eigen::JacobiSVD<Eigen::Matrix2d> svd(U * X.inverse());
    Eigen::Vector2d sigma = svd.singularValues();
    conformal.push_back(sigma[1] > 0 ? sigma[0] / sigma[1] : 1e300);
    area.push_back(sigma[0] * sigma[1] / s2);
  }
  q.conformal = stats(conformal);
  q.area = stats(area);
  for (auto e : mesh.edges())
    if (!e.is_boundary()) q.seamlessResidual = std::max(q.seamlessResidual, edgeTransition(mesh, map, e).residual);
  for (int v : singularVertices) {
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).incoming_halfedges()) {
      if (h.is_boundary()) continue;
      const Uv& uv = map.cornerUv[h.idx()];
      q.integerResidual = std::max({q.integerResidual, gridDistance(uv[0]), gridDistance(uv[1])});
    }
  }
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary() || !h.opp().is_boundary()) continue;
    const Uv& a = map.cornerUv[h.prev().idx()];
    const Uv& b = map.cornerUv[h.idx()];
    int c = std::fabs(b[0] - a[0]) < std::fabs(b[1] - a[1]) ? 0 : 1;  // the constant coordinate
    q.integerResidual = std::max({q.integerResidual, gridDistance(a[c]), gridDistance(b[c]), std::fabs(b[c] - a[c])});
  }
  return q;
}

}  // namespace quadcage
