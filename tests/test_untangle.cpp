// The Newton untangler of integer-grid maps (param/MapUntangler.h): its per-triangle
// energy and the region problem against finite differences, and what it must keep
// (seamlessness, singularities, boundary iso-lines) while it removes folds.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <cmath>
#include <random>

#include "SampleMaps.h"
#include "TestMeshes.h"
#include "param/MapUntangler.h"
#include "param/UntangleEnergy.h"
#include "param/UntangleProblem.h"
#include "param/VertexFan.h"
#include "quality/MapQuality.h"

using namespace quadcage;

namespace {

Eigen::Matrix2d mat(const Eigen::Vector4d& x) {
  Eigen::Matrix2d J;
  J << x[0], x[1], x[2], x[3];
  return J;
}

// A sample's MIQ map (cones, seams with quarter turns) and its singular vertices.
using quadcage::test::SampleMap;
using quadcage::test::sampleMap;

std::vector<MovableVertex> movableNear(const SampleMap& s, int centre, int rings) {
  std::vector<char> near(s.mesh.n_vertices(), 0), pinned(s.mesh.n_vertices(), 0);
  for (int v : s.singular) pinned[v] = 1;
  std::vector<int> front{centre};
  near[centre] = 1;
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int v : front)
      for (auto w : OpenMesh::make_smart(s.mesh.vertex_handle(v), s.mesh).vertices())
        if (!near[w.idx()]) {
          near[w.idx()] = 1;
          next.push_back(w.idx());
        }
    front.swap(next);
  }
  std::vector<MovableVertex> movable;
  for (auto v : s.mesh.vertices()) {
    MovableVertex mv;
    if (near[v.idx()] && !pinned[v.idx()] && makeMovableVertex(s.mesh, s.map, v, {}, mv)) movable.push_back(mv);
  }
  return movable;
}

int folds(const TriMesh& mesh, const IntegerGridMap& map) {
  int count = 0;
  for (auto f : mesh.faces()) count += faceHasArea(mesh, f) && !(cornerSignedArea(map, f) > 0);
  return count;
}

}  // namespace

TEST(UntangleEnergy, GradientAndHessianMatchFiniteDifferences) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> entry(-2, 2);
  for (double eps : {1.0, 1e-1, 1e-3})
    for (double theta : {1.0 / 128, 0.3})
      for (int trial = 0; trial < 20; ++trial) {
        Eigen::Vector4d x(entry(random), entry(random), entry(random), entry(random));
        if (trial == 0) x = {1, 0.2, 0.1, -0.8};  // folded
        const JacobianEnergy e = untangleEnergy(mat(x), eps, theta, true);
        const double step = 1e-5 * eps;  // the curvature near det = 0 varies on the scale of eps
        for (int k = 0; k < 4; ++k) {
          Eigen::Vector4d d = Eigen::Vector4d::Zero();
          d[k] = step;
          const JacobianEnergy plus = untangleEnergy(mat(x + d), eps, theta, true);
          const JacobianEnergy minus = untangleEnergy(mat(x - d), eps, theta, true);
          const double fd = (plus.value - minus.value) / (2 * step);
          EXPECT_NEAR(e.gradient[k], fd, 1e-6 * (1 + std::abs(fd))) << "eps " << eps << " k " << k;
          const Eigen::Vector4d fdColumn = (plus.gradient - minus.gradient) / (2 * step);
          for (int r = 0; r < 4; ++r)
            EXPECT_NEAR(e.hessian(r, k), fdColumn[r], 1e-5 * (1 + std::abs(fdColumn[r]))) << "eps " << eps;
        }
      }
}

TEST(UntangleEnergy, RotationsAreCriticalAndFoldsStayFinite) {
  for (double angle : {0.0, 0.7, 2.5}) {
    Eigen::Matrix2d R;
    R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    const JacobianEnergy e = untangleEnergy(R, 1e-12, 1.0 / 128, false);
    EXPECT_NEAR(e.value, 2.0, 1e-12);
    EXPECT_LT(e.gradient.norm(), 1e-10);
    // A stretch or a shrink costs more.
    EXPECT_GT(untangleEnergy(1.3 * R, 1e-12, 1.0 / 128, false).value, e.value);
    EXPECT_GT(untangleEnergy(R * Eigen::Vector2d(1.5, 1 / 1.5).asDiagonal(), 1e-12, 1.0 / 128, false).value,
              e.value);
  }
  // A reflection: finite while eps > 0, and far above the minimum; worse as eps shrinks.
  const Eigen::Matrix2d mirror = Eigen::Vector2d(1, -1).asDiagonal();
  const double at3 = untangleEnergy(mirror, 1e-3, 1.0 / 128, false).value;
  EXPECT_TRUE(std::isfinite(at3));
  EXPECT_GT(at3, 1e3);
  EXPECT_GT(untangleEnergy(mirror, 1e-4, 1.0 / 128, false).value, at3);
  EXPECT_GT(regularizedDeterminant(-1, 1e-3), 0.0);
  EXPECT_NEAR(regularizedDeterminant(2, 1e-9), 2.0, 1e-12);
}

TEST(UntangleEnergy, ProjectionIsPositiveSemidefiniteAndKeepsSuchMatrices) {
  const JacobianEnergy folded = untangleEnergy(Eigen::Vector2d(1, -0.5).asDiagonal(), 0.1, 1.0 / 128, true);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> exact(folded.hessian);
  ASSERT_LT(exact.eigenvalues().minCoeff(), 0.0);  // the case that needs the projection
  const Eigen::Matrix4d projected = projectToPositiveSemidefinite(folded.hessian);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> after(projected);
  EXPECT_GE(after.eigenvalues().minCoeff(), -1e-12);
  Eigen::Matrix4d A = Eigen::Matrix4d::Random();
  const Eigen::Matrix4d psd = A * A.transpose();
  EXPECT_LT((projectToPositiveSemidefinite(psd) - psd).norm(), 1e-12 * psd.norm());
}

TEST(UntangleEnergy, ClosedFormProjectionIsTheEigensolverProjection) {
  // projectedUntangleHessian (the untangler's) against the generic 4x4 projection, on
  // folded, degenerate, conformal (v - w = 0), anti-conformal (v + w = 0) and random
  // Jacobians over a range of eps; definite Hessians come back unchanged.
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> entry(-2.0, 2.0);
  std::vector<Eigen::Matrix2d> jacobians;
  auto matrix = [](double a, double b, double c, double d) {
    Eigen::Matrix2d J;
    J << a, b, c, d;
    return J;
  };
  jacobians.push_back(Eigen::Matrix2d::Zero());
  jacobians.push_back(Eigen::Matrix2d::Identity());
  jacobians.push_back(matrix(0.8, -0.6, 0.6, 0.8));   // a rotation: conformal
  jacobians.push_back(matrix(0.8, 0.6, 0.6, -0.8));   // a reflection: anti-conformal
  jacobians.push_back(matrix(1, 0, 0, -0.5));         // folded
  jacobians.push_back(matrix(1, 2, 0.5, 1));          // degenerate (det 0)
  for (int k = 0; k < 400; ++k) jacobians.push_back(matrix(entry(rng), entry(rng), entry(rng), entry(rng)));
  int projectedCount = 0, keptCount = 0;
  for (const Eigen::Matrix2d& J : jacobians)
    for (double eps : {1e-8, 1e-3, 0.1, 1.0})
      for (double theta : {1.0 / 128, 0.5}) {
        const JacobianEnergy e = untangleEnergy(J, eps, theta, true);
        const Eigen::Matrix4d generic = projectToPositiveSemidefinite(e.hessian);
        const Eigen::Matrix4d closed = projectedUntangleHessian(J, e);
        EXPECT_LE((closed - generic).norm(), 1e-10 * std::max(1.0, e.hessian.norm()))
            << "J = " << J << ", eps " << eps << ", theta " << theta;
        if (closed == e.hessian) ++keptCount;
        else ++projectedCount;
      }
  EXPECT_GT(projectedCount, 100);  // both branches are exercised
  EXPECT_GT(keptCount, 100);
}

TEST(UntangleEnergy, CornerJacobianIsTheMapsDifferential) {
  // Reference triangle (0,0), (2,0), (0.5,1.5); uv = A p + b.
  Eigen::Matrix2d B;
  B << 2, 0.5, 0, 1.5;
  Eigen::Matrix2d A;
  A << 0.3, -1.1, 0.7, 0.4;
  const Eigen::Vector2d b(5, -3);
  Eigen::Matrix<double, 6, 1> corners;
  const Eigen::Vector2d p[3] = {{0, 0}, {2, 0}, {0.5, 1.5}};
  for (int m = 0; m < 3; ++m) corners.segment<2>(2 * m) = A * p[m] + b;
  const Eigen::Vector4d J = jacobianOfCorners(B.inverse()) * corners;
  EXPECT_LT((mat(J) - A).norm(), 1e-14);
}

TEST(UntangleProblem, DerivativesMatchFiniteDifferencesAcrossSeamsAndCones) {
  SampleMap s = sampleMap("spot.obj", 300);
  ASSERT_FALSE(s.singular.empty());
  // Vertices around a cone: their fans cross cut edges with quarter turns.
  std::vector<MovableVertex> movable = movableNear(s, s.singular.front(), 3);
  ASSERT_GT(movable.size(), 10u);
  int rotated = 0;
  for (const auto& mv : movable)
    for (const auto& g : mv.fan.fromReference) rotated += g.rotation != 0;
  ASSERT_GT(rotated, 0) << "the region must cross a seam with a quarter turn";
  UntangleProblem problem(s.mesh, s.map, movable, 1.0 / 128);
  const int n = problem.unknowns();
  std::mt19937 random(3);
  std::normal_distribution<double> normal(0, 0.05);
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x[k] = normal(random);
  Eigen::VectorXd direction(n);
  for (int k = 0; k < n; ++k) direction[k] = normal(random);
  const double eps = 0.05, step = 1e-6;
  IntegerGridMap map = s.map;
  problem.place(map, x);
  EXPECT_LE(measureMapQuality(s.mesh, map, s.singular).seamlessResidual, 1e-12);
  Eigen::VectorXd gradient;
  std::vector<Eigen::Triplet<double>> triplets;
  problem.derivatives(map, eps, gradient, triplets, true);
  Eigen::SparseMatrix<double> lower(n, n);
  lower.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SparseMatrix<double> H = lower.selfadjointView<Eigen::Lower>();
  auto energyAt = [&](const Eigen::VectorXd& y) {
    IntegerGridMap m = s.map;
    problem.place(m, y);
    return problem.energy(m, eps);
  };
  auto gradientAt = [&](const Eigen::VectorXd& y) {
    IntegerGridMap m = s.map;
    problem.place(m, y);
    Eigen::VectorXd g;
    std::vector<Eigen::Triplet<double>> t;
    problem.derivatives(m, eps, g, t, true);
    return g;
  };
  const double fd = (energyAt(x + step * direction) - energyAt(x - step * direction)) / (2 * step);
  EXPECT_NEAR(gradient.dot(direction), fd, 1e-6 * (1 + std::abs(fd)));
  const Eigen::VectorXd fdHessian = (gradientAt(x + step * direction) - gradientAt(x - step * direction)) / (2 * step);
  const Eigen::VectorXd Hd = H * direction;
  EXPECT_LT((Hd - fdHessian).norm(), 1e-5 * (1 + fdHessian.norm()));
  // The projected Hessian is positive semi-definite: d^T H d >= 0.
  problem.derivatives(map, eps, gradient, triplets, false);
  lower.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SparseMatrix<double> Hp = lower.selfadjointView<Eigen::Lower>();
  EXPECT_GE(direction.dot(Hp * direction), 0.0);
}

TEST(MapUntangler, UntanglesAFoldedGridPatchAndKeepsGridPoints) {
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {2.5 * p[0], 2.5 * p[1]};
    if (std::fabs(p[0] - 0.5) < 1e-9 && std::fabs(p[1] - 0.5) < 1e-9) map.cornerUv[h.idx()] = {1.25 + 0.45, 1.25 + 0.1};
  }
  const std::vector<Uv> before = map.cornerUv;
  ASSERT_GT(folds(mesh, map), 0);
  MapUntangleResult r = untangleMap(mesh, map, {});
  EXPECT_GT(r.flippedBefore, 0);
  EXPECT_EQ(r.flippedAfter, 0);
  EXPECT_EQ(folds(mesh, map), 0);
  EXPECT_GT(r.newtonSteps, 0);
  MapQuality q = measureMapQuality(mesh, map, {});
  EXPECT_EQ(q.flipped + q.degenerate, 0);
  // Boundary vertices slide on their iso-lines; the corners (grid points) stay.
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    const bool onX = std::fabs(p[0]) < 1e-9 || std::fabs(p[0] - 1) < 1e-9;
    const bool onY = std::fabs(p[1]) < 1e-9 || std::fabs(p[1] - 1) < 1e-9;
    if (onX) {
      EXPECT_EQ(map.cornerUv[h.idx()][0], before[h.idx()][0]);
    }
    if (onY) {
      EXPECT_EQ(map.cornerUv[h.idx()][1], before[h.idx()][1]);
    }
  }
}

namespace {

bool foldNear(const SampleMap& s, OpenMesh::SmartVertexHandle v) {
  for (auto w : v.vertices())
    for (auto f : w.faces())
      if (faceHasArea(s.mesh, f) && !(cornerSignedArea(s.map, f) > 0)) return true;
  return false;
}

// Spot's map with two movable neighbours of a cone thrown: across the cone (so the map
// turns around it by another multiple of 2 pi), or over one of their other neighbours
// away from the cone. The cone is one the map turns around positively (a cone it winds
// the wrong way cannot be unfolded by moving vertices), with no fold nearby.
struct ThrownCone {
  SampleMap s;
  IntegerGridMap original;  // before the throw
  OpenMesh::SmartVertexHandle cone;
  int foldsBefore = 0, foldsThrown = 0;
};

ThrownCone throwNextToACone(bool acrossTheCone) {
  ThrownCone t;
  t.s = sampleMap("spot.obj", 300);
  SampleMap& s = t.s;
  for (int c : s.singular) {
    auto v = OpenMesh::make_smart(s.mesh.vertex_handle(c), s.mesh);
    if (!v.is_boundary() && cornerAngleSum(s.map, v) > 1.0 && !foldNear(s, v)) {
      t.cone = v;
      break;
    }
  }
  if (!t.cone.is_valid()) return t;
  t.foldsBefore = folds(s.mesh, s.map);
  t.original = s.map;
  std::vector<char> singular(s.mesh.n_vertices(), 0);
  for (int v : s.singular) singular[v] = 1;
  int thrown = 0;
  for (auto w : t.cone.vertices()) {
    MovableVertex mv;
    if (singular[w.idx()] || !makeMovableVertex(s.mesh, s.map, w, {}, mv)) continue;
    for (size_t k = 0; k < mv.fan.out.size(); ++k) {
      auto over = mv.fan.out[k].to();
      bool nextToCone = false;
      for (auto u : over.vertices()) nextToCone = nextToCone || u == t.cone;
      if (acrossTheCone ? over != t.cone : (over == t.cone || singular[over.idx()] || nextToCone)) continue;
      // `over`'s corner in w's reference chart; w goes 0.6 of the way beyond it.
      const Uv c = mv.fan.fromReference[k].inverse().apply(s.map.cornerUv[mv.fan.out[k].idx()]);
      const Uv p = referencePoint(s.map, mv.fan);
      placeVertex(s.map, mv.fan, {c[0] + 0.6 * (c[0] - p[0]), c[1] + 0.6 * (c[1] - p[1])});
      ++thrown;
      break;
    }
    if (thrown == 2) break;
  }
  t.foldsThrown = thrown == 2 ? folds(s.mesh, s.map) : 0;
  return t;
}

}  // namespace

TEST(MapUntangler, UntanglesFoldsAroundAConeAndKeepsSeamsAndIntegers) {
  ThrownCone t = throwNextToACone(false);
  ASSERT_TRUE(t.cone.is_valid());
  ASSERT_GT(t.foldsThrown, t.foldsBefore);
  ASSERT_TRUE(foldNear(t.s, t.cone));
  MapUntangleResult r = untangleMap(t.s.mesh, t.s.map, t.s.singular);
  EXPECT_EQ(r.flippedBefore, t.foldsThrown);
  EXPECT_LE(r.flippedAfter, t.foldsBefore);
  EXPECT_FALSE(foldNear(t.s, t.cone));
  MapQuality q = measureMapQuality(t.s.mesh, t.s.map, t.s.singular);
  EXPECT_LE(q.seamlessResidual, 1e-9);
  EXPECT_LE(q.integerResidual, 1e-9);
  for (int v : t.s.singular)  // singular corners are exactly where they were
    for (auto h : OpenMesh::make_smart(t.s.mesh.vertex_handle(v), t.s.mesh).incoming_halfedges())
      if (!h.is_boundary()) {
        EXPECT_EQ(t.s.map.cornerUv[h.idx()], t.original.cornerUv[h.idx()]);
      }
}

TEST(MapUntangler, NeverChangesTheTurningAroundAFixedCone) {
  // Thrown across the cone: unfolding it by moving vertices would keep the wrong
  // turning (a cone of another index) or pass a vertex over the cone; the untangler
  // does neither and leaves those folds exactly as they are.
  ThrownCone t = throwNextToACone(true);
  ASSERT_TRUE(t.cone.is_valid());
  ASSERT_GT(t.foldsThrown, t.foldsBefore);
  const double turning = cornerAngleSum(t.s.map, t.cone);
  const IntegerGridMap thrownMap = t.s.map;
  MapUntangleResult r = untangleMap(t.s.mesh, t.s.map, t.s.singular);
  EXPECT_GE(r.rejectedTurning, 1);
  EXPECT_TRUE(foldNear(t.s, t.cone));
  EXPECT_NEAR(cornerAngleSum(t.s.map, t.cone), turning, 1e-9);
  for (auto w : t.cone.vertices())
    for (auto h : w.incoming_halfedges())
      if (!h.is_boundary()) {
        EXPECT_EQ(t.s.map.cornerUv[h.idx()], thrownMap.cornerUv[h.idx()]);
      }
}

TEST(MapUntangler, LeavesTheMapExactlyAsItWasWhenNothingMayMove) {
  TriMesh mesh = quadcage::test::makeGridPatch(4);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {1.7 * p[0], 1.7 * p[1]};
    if (std::fabs(p[0] - 0.5) < 1e-9 && std::fabs(p[1] - 0.5) < 1e-9) map.cornerUv[h.idx()] = {1.3, 1.2};
  }
  std::vector<int> all;
  for (auto v : mesh.vertices()) all.push_back(v.idx());
  const std::vector<Uv> before = map.cornerUv;
  MapUntangleResult r = untangleMap(mesh, map, all);
  EXPECT_GT(r.flippedBefore, 0);
  EXPECT_EQ(r.flippedAfter, r.flippedBefore);
  EXPECT_EQ(map.cornerUv, before);
}
