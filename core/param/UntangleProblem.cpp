#include "param/UntangleProblem.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "param/UntangleEnergy.h"

namespace quadcage {

namespace {

Eigen::Matrix2d rotationMatrix(int quarterTurns) {
  const Uv x = rotateUv({1, 0}, quarterTurns), y = rotateUv({0, 1}, quarterTurns);
  Eigen::Matrix2d R;
  R << x[0], y[0], x[1], y[1];
  return R;
}

}  // namespace

UntangleProblem::UntangleProblem(const TriMesh& mesh, const IntegerGridMap& map, std::vector<MovableVertex> movable,
                                 double theta)
    : movable_(std::move(movable)), theta_(theta) {
  std::vector<int> owner(mesh.n_halfedges(), -1), fanIndex(mesh.n_halfedges(), -1);
  std::vector<char> touched(mesh.n_faces(), 0);
  std::vector<OpenMesh::SmartFaceHandle> faces;
  for (size_t i = 0; i < movable_.size(); ++i) {
    const VertexFan& fan = movable_[i].fan;
    for (size_t k = 0; k < fan.out.size(); ++k) {
      owner[fan.out[k].prev().idx()] = static_cast<int>(i);
      fanIndex[fan.out[k].prev().idx()] = static_cast<int>(k);
      auto f = fan.out[k].face();
      if (!touched[f.idx()] && faceHasArea(mesh, f)) faces.push_back(f);
      touched[f.idx()] = 1;
    }
    for (int c = 0; c < 2; ++c) unknown_.push_back(movable_[i].keep[c] ? -1 : unknowns_++);
    const Uv p = referencePoint(map, fan);
    point_.push_back(p[0]);
    point_.push_back(p[1]);
  }
  double uvArea = 0, area = 0;
  for (auto f : faces) {
    auto h = f.halfedge();
    const Vec3 p0 = mesh.point(h.from());
    uvArea += std::max(0.0, cornerSignedArea(map, f));
    area += 0.5 * ((mesh.point(h.to()) - p0) % (mesh.point(h.next().to()) - p0)).norm();
  }
  const double scale = uvArea > 0 && area > 0 ? std::sqrt(uvArea / area) : map.scale;
  for (auto f : faces) {
    Term t;
    auto h = f.halfedge();
    const std::array<OpenMesh::SmartHalfedgeHandle, 3> corners{h.prev(), h, h.next()};
    const Vec3 p0 = mesh.point(h.from()), p1 = mesh.point(h.to()), p2 = mesh.point(h.next().to());
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    const double length = e1.norm();
    const Vec3 x = e1 / length, n = (e1 % e2).normalized(), y = n % x;
    Eigen::Matrix2d B;
    B << length, dot(e2, x), 0, dot(e2, y);
    B *= scale;
    t.referenceInverse = B.inverse();
    t.cornersToJacobian = jacobianOfCorners(t.referenceInverse);
    t.weight = 0.5 * B.determinant();
    for (int m = 0; m < 3; ++m) {
      t.corner[m] = corners[m].idx();
      t.owner[m] = owner[corners[m].idx()];
      t.chart[m] = t.owner[m] >= 0
                       ? rotationMatrix(movable_[t.owner[m]].fan.fromReference[fanIndex[corners[m].idx()]].rotation)
                       : Eigen::Matrix2d::Zero();
    }
    terms_.push_back(t);
  }
}

Eigen::Matrix2d UntangleProblem::jacobian(const IntegerGridMap& map, const Term& t) const {
  const Uv& a = map.cornerUv[t.corner[0]];
  const Uv& b = map.cornerUv[t.corner[1]];
  const Uv& c = map.cornerUv[t.corner[2]];
  Eigen::Matrix2d U;
  U << b[0] - a[0], c[0] - a[0], b[1] - a[1], c[1] - a[1];
  return U * t.referenceInverse;
}

double UntangleProblem::minDeterminant(const IntegerGridMap& map) const {
  double lowest = 1e300;
  for (const Term& t : terms_) lowest = std::min(lowest, jacobian(map, t).determinant());
  return lowest;
}

int UntangleProblem::foldedTriangles(const IntegerGridMap& map) const {
  int count = 0;
  for (const Term& t : terms_) count += !(jacobian(map, t).determinant() > 0);
  return count;
}

double UntangleProblem::energy(const IntegerGridMap& map, double eps) const {
  double sum = 0;
  for (const Term& t : terms_) sum += t.weight * untangleEnergy(jacobian(map, t), eps, theta_, false).value;
  return sum;
}

void UntangleProblem::derivatives(const IntegerGridMap& map, double eps, Eigen::VectorXd& gradient,
                                  std::vector<Eigen::Triplet<double>>& hessian, bool exactHessian) const {
  gradient.setZero(unknowns_);
  hessian.clear();
  for (const Term& t : terms_) {
    const JacobianEnergy e = untangleEnergy(jacobian(map, t), eps, theta_, true);
    const Eigen::Matrix<double, 6, 1> g = t.weight * t.cornersToJacobian.transpose() * e.gradient;
    const Eigen::Matrix4d HJ = exactHessian ? e.hessian : projectedUntangleHessian(jacobian(map, t), e);
    const Eigen::Matrix<double, 6, 6> H = t.weight * t.cornersToJacobian.transpose() * HJ * t.cornersToJacobian;
    for (int m = 0; m < 3; ++m) {
      if (t.owner[m] < 0) continue;
      const Eigen::Vector2d gm = t.chart[m].transpose() * g.segment<2>(2 * m);
      for (int c = 0; c < 2; ++c)
        if (const int row = unknown_[2 * t.owner[m] + c]; row >= 0) gradient[row] += gm[c];
      for (int n = 0; n < 3; ++n) {
        if (t.owner[n] < 0) continue;
        const Eigen::Matrix2d block = t.chart[m].transpose() * H.block<2, 2>(2 * m, 2 * n) * t.chart[n];
        for (int c = 0; c < 2; ++c)
          for (int d = 0; d < 2; ++d) {
            const int row = unknown_[2 * t.owner[m] + c], col = unknown_[2 * t.owner[n] + d];
            if (row >= 0 && col >= 0 && row >= col) hessian.emplace_back(row, col, block(c, d));
          }
      }
    }
  }
}

std::vector<int> UntangleProblem::fixedVertices(const TriMesh& mesh) const {
  std::vector<int> fixed;
  for (const Term& t : terms_)
    for (int m = 0; m < 3; ++m)
      if (t.owner[m] < 0) fixed.push_back(mesh.to_vertex_handle(OpenMesh::HalfedgeHandle(t.corner[m])).idx());
  std::sort(fixed.begin(), fixed.end());
  fixed.erase(std::unique(fixed.begin(), fixed.end()), fixed.end());
  return fixed;
}

std::vector<std::pair<int, Uv>> UntangleProblem::corners(const IntegerGridMap& map) const {
  std::vector<std::pair<int, Uv>> saved;
  for (const MovableVertex& mv : movable_)
    for (auto h : mv.fan.out) saved.emplace_back(h.prev().idx(), map.cornerUv[h.prev().idx()]);
  return saved;
}

void UntangleProblem::restore(IntegerGridMap& map, const std::vector<std::pair<int, Uv>>& corners) {
  for (const auto& [corner, uv] : corners) map.cornerUv[corner] = uv;
}

void UntangleProblem::place(IntegerGridMap& map, const Eigen::VectorXd& offset) const {
  for (size_t i = 0; i < movable_.size(); ++i) {
    Uv p{point_[2 * i], point_[2 * i + 1]};
    for (int c = 0; c < 2; ++c)
      if (const int k = unknown_[2 * i + c]; k >= 0) p[c] += offset[k];
    placeVertex(map, movable_[i].fan, p);
  }
}

}  // namespace quadcage
