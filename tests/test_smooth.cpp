// Smooth direct parametrization (seed 000): element energies against finite
// differences, invariances, PSD projection, the flip-free step bound, and the Newton
// loop (monotone, never a flipped triangle) on a disk and on closed meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "param/SmoothEnergies.h"
#include "param/SmoothParametrizer.h"

using namespace quadcage;
using namespace quadcage::smooth;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct FdError {
  double gradient = std::numeric_limits<double>::infinity();
  double hessian = std::numeric_limits<double>::infinity();
};

// Central differences of the value (for the gradient) and of the analytic gradient
// (for the exact Hessian), best relative error over a sweep of step sizes.
template <int N, class F>
FdError finiteDifferenceError(F f, const Eigen::Matrix<double, N, 1>& x) {
  const ElementEval<N> e = f(x, HessianMode::Exact);
  FdError err;
  for (double h : {1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6}) {
    Eigen::Matrix<double, N, 1> g;
    Eigen::Matrix<double, N, N> H;
    for (int k = 0; k < N; ++k) {
      Eigen::Matrix<double, N, 1> xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      ElementEval<N> ep = f(xp, HessianMode::Exact), em = f(xm, HessianMode::Exact);
      g[k] = (ep.value - em.value) / (2 * h);
      H.col(k) = (ep.gradient - em.gradient) / (2 * h);
    }
    err.gradient = std::min(err.gradient, (g - e.gradient).norm() / std::max(e.gradient.norm(), 1e-300));
    err.hessian = std::min(err.hessian, (H - e.hessian).norm() / std::max(e.hessian.norm(), 1e-300));
  }
  return err;
}

template <int N>
double minEigenvalue(const Eigen::Matrix<double, N, N>& H) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(0.5 * (H + H.transpose()));
  return eig.eigenvalues().minCoeff();
}

struct Random {
  std::mt19937 rng{12345};
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  template <int N>
  Eigen::Matrix<double, N, 1> vector(double a, double b) {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = uniform(a, b);
    return v;
  }
  // A rest triangle of reasonable shape, CCW.
  TriangleRest triangle() {
    for (;;) {
      Eigen::Vector2d p0 = vector<2>(-1, 1), p1 = vector<2>(-1, 1), p2 = vector<2>(-1, 1);
      Eigen::Vector2d a = p1 - p0, b = p2 - p0;
      double area = 0.5 * (a[0] * b[1] - a[1] * b[0]);
      if (std::fabs(area) < 0.15) continue;
      if (area < 0) std::swap(p1, p2);
      rest0 = p0;
      rest1 = p1;
      rest2 = p2;
      return makeTriangleRest(p0, p1, p2);
    }
  }
  // uv corners of the last triangle under a random orientation-preserving affine map.
  Vector6d mappedCorners(double minDet = 0.3) {
    for (;;) {
      Eigen::Matrix2d M;
      M << uniform(-1.5, 1.5), uniform(-1.5, 1.5), uniform(-1.5, 1.5), uniform(-1.5, 1.5);
      if (M.determinant() < minDet) continue;
      Eigen::Vector2d t = vector<2>(-3, 3);
      Vector6d x;
      x.segment<2>(0) = M * rest0 + t;
      x.segment<2>(2) = M * rest1 + t;
      x.segment<2>(4) = M * rest2 + t;
      return x;
    }
  }
  Vector8d edgePair() {
    for (;;) {
      Vector8d x = vector<8>(-2, 2);
      if ((x.segment<2>(2) - x.segment<2>(0)).norm() > 0.3 && (x.segment<2>(6) - x.segment<2>(4)).norm() > 0.3) return x;
    }
  }
  Eigen::Vector2d rest0, rest1, rest2;
};

constexpr double kFdTolerance = 1e-6;
constexpr int kTrials = 40;

}  // namespace

// ---------------------------------------------------------------------------------
// Finite differences: gradient and exact Hessian of every term.

TEST(SmoothEnergy, SymmetricDirichletMatchesFiniteDifferences) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    TriangleRest rest = r.triangle();
    Vector6d x = r.mappedCorners();
    FdError err = finiteDifferenceError<6>([&](const Vector6d& v, HessianMode m) { return symmetricDirichlet(rest, v, m); }, x);
    EXPECT_LE(err.gradient, kFdTolerance) << "trial " << trial;
    EXPECT_LE(err.hessian, kFdTolerance) << "trial " << trial;
  }
}

TEST(SmoothEnergy, AnglePenaltyMatchesFiniteDifferences) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vector8d x = r.edgePair();
    FdError err = finiteDifferenceError<8>([](const Vector8d& v, HessianMode m) { return anglePenalty(v, m); }, x);
    EXPECT_LE(err.gradient, kFdTolerance) << "trial " << trial;
    EXPECT_LE(err.hessian, kFdTolerance) << "trial " << trial;
  }
}

TEST(SmoothEnergy, LengthPenaltyMatchesFiniteDifferences) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vector8d x = r.edgePair();
    FdError err = finiteDifferenceError<8>([](const Vector8d& v, HessianMode m) { return lengthPenalty(v, m); }, x);
    EXPECT_LE(err.gradient, kFdTolerance) << "trial " << trial;
    EXPECT_LE(err.hessian, kFdTolerance) << "trial " << trial;
  }
}

TEST(SmoothEnergy, TranslationPenaltyMatchesFiniteDifferences) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vector8d x = r.edgePair();
    const int k = trial % 4;
    FdError err =
        finiteDifferenceError<8>([k](const Vector8d& v, HessianMode m) { return translationPenalty(v, k, m); }, x);
    EXPECT_LE(err.gradient, kFdTolerance) << "trial " << trial;
    EXPECT_LE(err.hessian, kFdTolerance) << "trial " << trial;
  }
}

TEST(SmoothEnergy, SingularityPenaltyMatchesFiniteDifferences) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Vector2d x = r.vector<2>(-3, 3);
    FdError err = finiteDifferenceError<2>([](const Eigen::Vector2d& v, HessianMode m) { return integerPointPenalty(v, m); }, x);
    EXPECT_LE(err.gradient, kFdTolerance) << "trial " << trial;
    EXPECT_LE(err.hessian, kFdTolerance) << "trial " << trial;
  }
}

TEST(SmoothEnergy, DirectionPenaltyMatchesFiniteDifferences) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    TriangleRest rest = r.triangle();
    Vector6d x = r.mappedCorners();
    double phi = r.uniform(-kPi, kPi);
    Eigen::Vector2d d(std::cos(phi), std::sin(phi));
    FdError err = finiteDifferenceError<6>(
        [&](const Vector6d& v, HessianMode m) { return directionPenalty(rest, d, v, m); }, x);
    EXPECT_LE(err.gradient, kFdTolerance) << "trial " << trial;
    EXPECT_LE(err.hessian, kFdTolerance) << "trial " << trial;
  }
}

TEST(SmoothEnergy, EdgeAlignmentPenaltyMatchesFiniteDifferences) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vector6d x = r.mappedCorners();
    const int from = trial % 3, to = (from + 1 + trial / 3 % 2) % 3;
    FdError err = finiteDifferenceError<6>(
        [&](const Vector6d& v, HessianMode m) { return edgeAlignmentPenalty(from, to, v, m); }, x);
    EXPECT_LE(err.gradient, kFdTolerance) << "trial " << trial;
    EXPECT_LE(err.hessian, kFdTolerance) << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------------
// Invariances: the minima the seed names.

TEST(SmoothEnergy, SymmetricDirichletIsFourAtIsometriesAndGrowsOtherwise) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    TriangleRest rest = r.triangle();
    double phi = r.uniform(-kPi, kPi);
    Eigen::Matrix2d R;
    R << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
    Eigen::Vector2d t = r.vector<2>(-5, 5);
    Vector6d x;
    x << R * r.rest0 + t, R * r.rest1 + t, R * r.rest2 + t;
    auto e = symmetricDirichlet(rest, x, HessianMode::Exact);
    EXPECT_NEAR(e.value / rest.area, 4.0, 1e-12);
    EXPECT_LE(e.gradient.norm(), 1e-10 * rest.area / std::sqrt(rest.area));
    // Uniform scaling by s: 2 s^2 + 2 / s^2.
    const double s = r.uniform(0.3, 3.0);
    Vector6d xs;
    xs << s * R * r.rest0 + t, s * R * r.rest1 + t, s * R * r.rest2 + t;
    EXPECT_NEAR(symmetricDirichlet(rest, xs, HessianMode::None).value / rest.area, 2 * s * s + 2 / (s * s), 1e-10);
    // Flipped or degenerate: infinite.
    Vector6d flipped;
    flipped << r.rest0, r.rest2, r.rest1;
    EXPECT_TRUE(std::isinf(symmetricDirichlet(rest, flipped, HessianMode::None).value));
  }
}

TEST(SmoothEnergy, SeamPenaltiesVanishAtGridAutomorphisms) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vector8d x = r.edgePair();
    const int k = trial % 4;
    const Eigen::Matrix2d R = quarterTurns(k);
    Eigen::Vector2d t(std::round(r.uniform(-5, 5)), std::round(r.uniform(-5, 5)));
    x.segment<2>(4) = R * x.segment<2>(0) + t;
    x.segment<2>(6) = R * x.segment<2>(2) + t;
    EXPECT_EQ(nearestQuarterTurn(x.segment<2>(2) - x.segment<2>(0), x.segment<2>(6) - x.segment<2>(4)), k);
    for (HessianMode m : {HessianMode::Exact}) {
      auto a = anglePenalty(x, m), l = lengthPenalty(x, m), tr = translationPenalty(x, k, m);
      EXPECT_NEAR(a.value, 0.0, 1e-12);
      EXPECT_NEAR(l.value, 0.0, 1e-12);
      EXPECT_NEAR(tr.value, 0.0, 1e-12);
      EXPECT_LE(a.gradient.norm() + l.gradient.norm() + tr.gradient.norm(), 1e-9);
    }
    // Non-integer translation, wrong rotation, unequal length: positive.
    Vector8d shifted = x;
    shifted.segment<2>(4) += Eigen::Vector2d(0.3, 0.0);
    shifted.segment<2>(6) += Eigen::Vector2d(0.3, 0.0);
    EXPECT_GT(translationPenalty(shifted, k, HessianMode::None).value, 0.1);
    EXPECT_NEAR(anglePenalty(shifted, HessianMode::None).value, 0.0, 1e-12);  // rotation unchanged
    Vector8d turned = x;
    Eigen::Matrix2d R30;
    R30 << std::cos(kPi / 6), -std::sin(kPi / 6), std::sin(kPi / 6), std::cos(kPi / 6);
    turned.segment<2>(6) = turned.segment<2>(4) + R30 * (x.segment<2>(6) - x.segment<2>(4));
    EXPECT_NEAR(anglePenalty(turned, HessianMode::None).value, 1 - std::cos(4 * kPi / 6), 1e-12);
    Vector8d longer = x;
    longer.segment<2>(6) = longer.segment<2>(4) + 1.5 * (x.segment<2>(6) - x.segment<2>(4));
    EXPECT_GT(lengthPenalty(longer, HessianMode::None).value, 0.0);
    // Opposite orientation of one image (the two halfedges) is a half turn: still 0.
    Vector8d reversed = x;
    std::swap(reversed.segment<2>(4)[0], reversed.segment<2>(6)[0]);
    std::swap(reversed.segment<2>(4)[1], reversed.segment<2>(6)[1]);
    EXPECT_NEAR(anglePenalty(reversed, HessianMode::None).value, 0.0, 1e-12);
  }
  // Singularity: zero exactly on integer points, 4 at half-integer ones.
  EXPECT_NEAR(integerPointPenalty(Eigen::Vector2d(3, -7), HessianMode::None).value, 0.0, 1e-12);
  EXPECT_NEAR(integerPointPenalty(Eigen::Vector2d(0.5, -1.5), HessianMode::None).value, 4.0, 1e-12);
}

TEST(SmoothEnergy, DirectionPenaltyVanishesWhenTheTargetMapsToAGridAxis) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    TriangleRest rest = r.triangle();
    Vector6d x = r.mappedCorners();
    Eigen::Matrix2d J = triangleJacobian(rest, x);
    // d = J^-1 * (grid axis k) normalized.
    Eigen::Vector2d axis = quarterTurns(trial % 4).col(0);
    Eigen::Vector2d d = (J.inverse() * axis).normalized();
    EXPECT_NEAR(directionPenalty(rest, d, x, HessianMode::None).value, 0.0, 1e-10);
    Eigen::Vector2d diagonal = (J.inverse() * Eigen::Vector2d(1, 1)).normalized();
    EXPECT_NEAR(directionPenalty(rest, diagonal, x, HessianMode::None).value, 2.0 * rest.area, 1e-10);
  }
}

TEST(SmoothEnergy, EdgeAlignmentPenaltyVanishesOnGridAxesAndIsTwoOnDiagonals) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Vector6d x = r.mappedCorners();
    const double length = r.uniform(0.1, 3.0);
    const Eigen::Vector2d axis = quarterTurns(trial % 4).col(0);
    x.segment<2>(4) = x.segment<2>(2) + length * axis;  // corner 1 -> 2 along a grid axis
    EXPECT_NEAR(edgeAlignmentPenalty(1, 2, x, HessianMode::None).value, 0.0, 1e-12);
    EXPECT_NEAR(edgeAlignmentPenalty(2, 1, x, HessianMode::None).value, 0.0, 1e-12);  // either orientation
    EXPECT_LE(edgeAlignmentPenalty(1, 2, x, HessianMode::Exact).gradient.norm(), 1e-9);
    x.segment<2>(4) = x.segment<2>(2) + length * Eigen::Vector2d(1, 1).normalized();
    EXPECT_NEAR(edgeAlignmentPenalty(1, 2, x, HessianMode::None).value, 2.0, 1e-12);
    // Scale free: the same at any length.
    x.segment<2>(4) = x.segment<2>(2) + 7 * length * Eigen::Vector2d(1, 1).normalized();
    EXPECT_NEAR(edgeAlignmentPenalty(1, 2, x, HessianMode::None).value, 2.0, 1e-12);
    auto projected = edgeAlignmentPenalty(0, 2, r.mappedCorners(), HessianMode::Projected);
    EXPECT_GE(minEigenvalue<6>(projected.hessian), -1e-10 * (1 + projected.hessian.norm()));
  }
}

// ---------------------------------------------------------------------------------
// PSD projection.

TEST(SmoothProjection, ClampsNegativeEigenvaluesAndKeepsPsdInput) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    Eigen::Matrix<double, 8, 8> A;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) A(i, j) = r.uniform(-1, 1);
    Eigen::Matrix<double, 8, 8> S = A + A.transpose();
    Eigen::Matrix<double, 8, 8> P = projectPsd<8>(S);
    EXPECT_GE(minEigenvalue<8>(P), -1e-12 * S.norm());
    // Positive eigen-directions are kept: P - S is PSD too.
    EXPECT_GE(minEigenvalue<8>(Eigen::Matrix<double, 8, 8>(P - S)), -1e-12 * S.norm());
    Eigen::Matrix<double, 8, 8> psd = A.transpose() * A;
    EXPECT_LE((projectPsd<8>(psd) - psd).norm(), 1e-14 * psd.norm());
  }
}

TEST(SmoothProjection, ClosedFormDirichletProjectionEqualsTheEigenSolve) {
  Random r;
  for (int trial = 0; trial < 4 * kTrials; ++trial) {
    Eigen::Vector4d j;
    do j = r.vector<4>(-2, 2);
    while (j[0] * j[3] - j[1] * j[2] < 0.05);
    auto exact = symmetricDirichletOfJ(j, HessianMode::Exact);
    auto closed = symmetricDirichletOfJ(j, HessianMode::Projected, false);
    auto solved = symmetricDirichletOfJ(j, HessianMode::Projected, true);
    EXPECT_LE((closed.hessian - solved.hessian).norm(), 1e-9 * exact.hessian.norm()) << "trial " << trial;
    EXPECT_GE(minEigenvalue<4>(closed.hessian), -1e-9 * exact.hessian.norm());
  }
}

TEST(SmoothProjection, ProjectedElementHessiansArePsd) {
  Random r;
  for (int trial = 0; trial < kTrials; ++trial) {
    TriangleRest rest = r.triangle();
    Vector6d x6 = r.mappedCorners(0.05);
    Vector8d x8 = r.edgePair();
    double phi = r.uniform(-kPi, kPi);
    auto sd = symmetricDirichlet(rest, x6, HessianMode::Projected);
    auto dir = directionPenalty(rest, Eigen::Vector2d(std::cos(phi), std::sin(phi)), x6, HessianMode::Projected);
    auto ang = anglePenalty(x8, HessianMode::Projected);
    auto len = lengthPenalty(x8, HessianMode::Projected);
    auto tra = translationPenalty(x8, trial % 4, HessianMode::Projected);
    auto sing = integerPointPenalty(r.vector<2>(-2, 2), HessianMode::Projected);
    EXPECT_GE(minEigenvalue<6>(sd.hessian), -1e-10 * sd.hessian.norm());
    EXPECT_GE(minEigenvalue<6>(dir.hessian), -1e-10 * (1 + dir.hessian.norm()));
    EXPECT_GE(minEigenvalue<8>(ang.hessian), -1e-10 * (1 + ang.hessian.norm()));
    EXPECT_GE(minEigenvalue<8>(len.hessian), -1e-10 * (1 + len.hessian.norm()));
    EXPECT_GE(minEigenvalue<8>(tra.hessian), -1e-10 * (1 + tra.hessian.norm()));
    EXPECT_GE(minEigenvalue<2>(sing.hessian), 0.0);
    // Gradients are unchanged by the projection.
    EXPECT_LE((sd.gradient - symmetricDirichlet(rest, x6, HessianMode::Exact).gradient).norm(), 1e-14 * (1 + sd.gradient.norm()));
  }
}

// ---------------------------------------------------------------------------------
// Flip-free maximal step.

TEST(SmoothStep, FlipFreeBoundMatchesBruteForceSampling) {
  Random r;
  int finite = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix2d X, D;
    do X << r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1), r.uniform(-1, 1);
    while (X.determinant() < 0.05);
    D << r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-2, 2), r.uniform(-2, 2);
    if (trial % 10 == 0) D.col(1) = 0.7 * D.col(0);  // det D = 0: the linear case
    const double t = flipFreeStep(X, D);
    const double T = 8.0;
    const int N = 400000;
    double first = std::numeric_limits<double>::infinity();
    for (int k = 1; k <= N; ++k) {
      double s = T * k / N;
      if ((X + s * D).determinant() <= 0) {
        first = s;
        break;
      }
    }
    if (std::isfinite(first)) {
      ++finite;
      EXPECT_LE(t, first + 1e-12) << "trial " << trial;
      EXPECT_GE(t, first - T / N - 1e-12) << "trial " << trial;
      EXPECT_NEAR((X + t * D).determinant(), 0.0, 1e-9 * (1 + D.norm() * D.norm())) << "trial " << trial;
    } else {
      EXPECT_GT(t, T - T / N) << "trial " << trial;
    }
    // Strictly positive before the bound.
    if (std::isfinite(t)) {
      for (double f : {0.0, 0.25, 0.5, 0.9, 0.999}) EXPECT_GT((X + f * t * D).determinant(), 0.0) << "trial " << trial;
    }
  }
  EXPECT_GT(finite, 50);  // both cases were exercised
  // No root: a pure scaling up.
  Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  EXPECT_TRUE(std::isinf(flipFreeStep(I, I)));
  // Shrinking to a point: the root at t = 1.
  EXPECT_NEAR(flipFreeStep(I, Eigen::Matrix2d(-I)), 1.0, 1e-14);
}

// ---------------------------------------------------------------------------------
// The parametrizer.

namespace {

double totalGridArea(const TriMesh& mesh, double h) {
  double area = 0;
  for (auto f : mesh.faces()) {
    auto hh = f.halfedge();
    Vec3 p0 = mesh.point(hh.from()), p1 = mesh.point(hh.to()), p2 = mesh.point(hh.next().to());
    area += 0.5 * OpenMesh::cross(p1 - p0, p2 - p0).norm();
  }
  return area / (h * h);
}

// Every accepted iterate has only positive triangles; within a stage the energy never
// rises.
void expectMonotoneAndFlipFree(const SmoothResult& result) {
  for (size_t i = 0; i < result.history.size(); ++i) {
    const SmoothIteration& it = result.history[i];
    EXPECT_EQ(it.flipped, 0) << "stage " << it.stage << " iteration " << it.iteration;
    EXPECT_GT(it.minDet, 0.0) << "stage " << it.stage << " iteration " << it.iteration;
    double before = it.iteration == 1 ? result.stages[it.summary].startEnergy : result.history[i - 1].energy;
    EXPECT_LE(it.energy, before * (1 + 1e-12)) << "stage " << it.stage << " iteration " << it.iteration;
    // Newton directions of the projected Hessian are descent directions.
    EXPECT_GE(it.decrement, 0.0) << "stage " << it.stage << " iteration " << it.iteration;
  }
}

}  // namespace

TEST(SmoothParametrizer, TreeLayoutIsIsometricAndFlipFree) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("torus.obj")).mesh;
  SmoothOptions options;
  options.targetFaces = 1000;
  SmoothParametrizer p(mesh, options);
  SmoothResult r = p.result();
  // Closed, one component: the tree has F - 1 edges, the rest is cut.
  EXPECT_EQ(r.cutEdges, static_cast<int>(mesh.n_edges() - (mesh.n_faces() - 1)));
  EXPECT_EQ(r.instances, static_cast<int>(mesh.n_faces()) + 2);  // sum of the cut degrees = 2 (F/2 + 1)
  SmoothTerms raw = p.rawTerms();
  const double area = totalGridArea(mesh, r.edgeLength);
  EXPECT_NEAR(raw.dirichlet / (4 * area), 1.0, 1e-9);
  EXPECT_LE(raw.length, 1e-18 * mesh.n_edges());
  for (auto f : mesh.faces()) EXPECT_GT(uvSignedArea(mesh, r.map, f), 0.0);
}

class SmoothDisk : public ::testing::TestWithParam<SmoothOptions::LinearSolver> {};

TEST_P(SmoothDisk, NewtonReachesTheIsometryMonotonicallyWithoutFlips) {
  // A flat 10 x 10 patch with a jittered interior; the initial map is the regular grid,
  // so the minimum of SD alone is the identity (E = 4 * area), up to a rigid motion.
  const int n = 10;
  TriMesh mesh = quadcage::test::makeGridPatch(n, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.3 / n, 0.3 / n);
  std::vector<Vec3> regular(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    regular[v.idx()] = mesh.point(v);
    if (!v.is_boundary()) mesh.point(v) += Vec3(jitter(rng), jitter(rng), 0.0);
  }
  const double h = 1.0 / n;
  std::vector<Uv> cornerUv(mesh.n_halfedges(), Uv{0, 0});
  for (auto hh : mesh.halfedges())
    if (!hh.is_boundary()) cornerUv[hh.idx()] = {regular[hh.to().idx()][0] / h, regular[hh.to().idx()][1] / h};
  CutGraph none;
  none.edgeKind.assign(mesh.n_edges(), CutKind::None);
  SmoothOptions options;
  options.edgeLength = h;
  options.decrementTolerance = 1e-14;
  options.linearSolver = GetParam();
  options.stages = {SmoothStage{"dirichlet", SmoothWeights{1, 0, 0, 0, 0, 0}, 100}};
  SmoothParametrizer p(mesh, none, cornerUv, options);
  const double area = totalGridArea(mesh, h);
  const double start = p.energy();
  EXPECT_GT(start / (4 * area), 1.01);  // really distorted
  SmoothResult r = p.run();
  expectMonotoneAndFlipFree(r);
  ASSERT_EQ(r.stages.size(), 1u);
  EXPECT_TRUE(r.stages[0].converged);
  EXPECT_LE(r.stages[0].iterations, 30);
  EXPECT_NEAR(r.stages[0].endEnergy / (4 * area), 1.0, 1e-8);
  // Isometric: every Jacobian a rotation.
  double worst = 0;
  for (auto f : mesh.faces()) {
    auto uv = faceUvs(mesh, r.map, f);
    auto hh = f.halfedge();
    Vec3 p0 = mesh.point(hh.from()), p1 = mesh.point(hh.to()), p2 = mesh.point(hh.next().to());
    Eigen::Matrix2d X, U;
    X << (p1 - p0)[0] / h, (p2 - p0)[0] / h, (p1 - p0)[1] / h, (p2 - p0)[1] / h;
    U << uv[1][0] - uv[0][0], uv[2][0] - uv[0][0], uv[1][1] - uv[0][1], uv[2][1] - uv[0][1];
    Eigen::Matrix2d J = U * X.inverse();
    worst = std::max(worst, (J.transpose() * J - Eigen::Matrix2d::Identity()).norm());
  }
  EXPECT_LE(worst, 1e-6);
  std::cout << "[ smooth ] disk: E/4A " << start / (4 * area) << " -> " << r.stages[0].endEnergy / (4 * area) << " in "
            << r.stages[0].iterations << " Newton iterations\n";
}

TEST(SmoothParametrizer, BoundaryAlignmentTurnsARotatedSquareOntoTheAxes) {
  // The grid patch mapped isometrically but turned by 30 degrees: SD alone is at its
  // minimum (a rigid motion), the boundary term (1 - cos 120 deg per unit of length) is
  // not; Newton with the term on turns the map back. With the lagged factor (default)
  // and with exact Newton the same optimum is reached.
  const int n = 8;
  TriMesh mesh = quadcage::test::makeGridPatch(n, 1.0);
  const double h = 1.0 / n, phi = kPi / 6;
  std::vector<Uv> cornerUv(mesh.n_halfedges(), Uv{0, 0});
  for (auto hh : mesh.halfedges()) {
    if (hh.is_boundary()) continue;
    const Vec3 p = mesh.point(hh.to()) / h;
    cornerUv[hh.idx()] = {std::cos(phi) * p[0] - std::sin(phi) * p[1], std::sin(phi) * p[0] + std::cos(phi) * p[1]};
  }
  CutGraph none;
  none.edgeKind.assign(mesh.n_edges(), CutKind::None);
  double perimeter = 0;
  for (auto e : mesh.edges())
    if (e.is_boundary()) perimeter += mesh.calc_edge_length(e) / h;
  std::vector<double> endEnergy;
  for (int lagged : {6, 0}) {
    SmoothOptions options;
    options.edgeLength = h;
    options.alignBoundary = true;
    options.maxLaggedIterations = lagged;
    options.decrementTolerance = 1e-14;
    options.stages = {SmoothStage{"aligned", SmoothWeights{1, 1, 0, 0, 0, 0}, 200}};
    SmoothParametrizer p(mesh, none, cornerUv, options);
    EXPECT_NEAR(p.rawTerms().alignment, perimeter * (1 - std::cos(4 * phi)), 1e-9 * perimeter);
    SmoothResult r = p.run();
    expectMonotoneAndFlipFree(r);
    EXPECT_TRUE(r.stages[0].converged);
    EXPECT_LE(p.rawTerms().alignment, 1e-10);
    EXPECT_NEAR(p.rawTerms().dirichlet / (4 * totalGridArea(mesh, h)), 1.0, 1e-8);
    int cg = 0;
    for (const SmoothIteration& it : r.history) cg += it.pcgIterations;
    if (lagged > 0) EXPECT_GT(cg, 0) << "the lagged factor was never used";
    else EXPECT_EQ(cg, 0);
    endEnergy.push_back(r.stages[0].endEnergy);
    std::cout << "[ smooth ] aligned square, lagged " << lagged << ": " << r.totalIterations << " iterations, " << cg
              << " CG iterations\n";
  }
  EXPECT_NEAR(endEnergy[0], endEnergy[1], 1e-9 * endEnergy[1]);
}

namespace quadcage {
// Names the solver in test listings (ctest shows the bytes of the enum otherwise).
void PrintTo(SmoothOptions::LinearSolver solver, std::ostream* os) {
  *os << (solver == SmoothOptions::LinearSolver::Cholmod ? "Cholmod" : "EigenSimplicial");
}
}  // namespace quadcage

INSTANTIATE_TEST_SUITE_P(SmoothSolvers, SmoothDisk,
                         ::testing::Values(SmoothOptions::LinearSolver::Cholmod, SmoothOptions::LinearSolver::EigenSimplicial),
                         [](const auto& info) {
                           return std::string(info.param == SmoothOptions::LinearSolver::Cholmod ? "Cholmod" : "EigenSimplicial");
                         });

namespace {

double seamRaw(const SmoothTerms& t) { return t.angle + t.length + t.translation; }

void printStages(const char* name, const SmoothResult& r) {
  std::cout << "[ smooth ] " << name << ": " << r.totalIterations << " iterations, " << r.residuals.singularVertices
            << " singular vertices, residuals angle " << r.residuals.maxAngleDegrees << " deg, length "
            << r.residuals.maxLengthRatio << ", translation " << r.residuals.maxTranslation << ", singular "
            << r.residuals.maxSingularity << "\n";
  for (const auto& s : r.stages)
    std::cout << "    " << s.name << ": " << s.iterations << " it, E " << s.startEnergy << " -> " << s.endEnergy
              << ", raw sd " << s.endRaw.dirichlet << " angle " << s.endRaw.angle << " length " << s.endRaw.length
              << " translation " << s.endRaw.translation << " singularity " << s.endRaw.singularity << "\n";
}

}  // namespace

TEST(SmoothParametrizer, SphereScheduleMakesTheSeamsSeamlessWithoutFlips) {
  // The cube projected to the unit sphere, 8 x 8 squares per side (768 triangles): the
  // curvature is spread evenly, the tree layout's seams are far from seamless.
  TriMesh mesh = quadcage::test::makeCubeSurface(8, true);
  SmoothOptions options;
  options.targetFaces = 150;
  SmoothParametrizer p(mesh, options);
  SmoothTerms start = p.rawTerms();
  SmoothResult r = p.run();
  printStages("sphere", r);
  expectMonotoneAndFlipFree(r);
  EXPECT_EQ(r.maxFlipped, 0);
  const SmoothTerms end = r.stages.back().endRaw;
  EXPECT_LE(seamRaw(end), 1e-3 * seamRaw(start));
  EXPECT_EQ(r.residuals.indexSum4, 8);
}

TEST(SmoothParametrizer, GenusOneSampleScheduleMakesTheSeamsSeamlessWithoutFlips) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("bob_small.obj")).mesh;
  SmoothOptions options;
  options.targetFaces = 300;
  SmoothParametrizer p(mesh, options);
  SmoothTerms start = p.rawTerms();
  SmoothResult r = p.run();
  printStages("bob_small", r);
  expectMonotoneAndFlipFree(r);
  EXPECT_EQ(r.maxFlipped, 0);
  EXPECT_LE(seamRaw(r.stages.back().endRaw), 1e-3 * seamRaw(start));
  EXPECT_LE(r.residuals.maxAngleDegrees, 1.0);
  EXPECT_LE(r.residuals.maxTranslation, 0.05);
  EXPECT_EQ(r.residuals.indexSum4, 0);  // 4 chi
}

TEST(SmoothParametrizer, SteppingWeightsAndStages) {
  TriMesh mesh = quadcage::test::makeCubeSurface(4, true);
  SmoothOptions options;
  options.targetFaces = 60;
  options.stages = {SmoothStage{"a", SmoothWeights{1, 0.1, 0.1, 0, 0, 0}, 3}, SmoothStage{"b", SmoothWeights{1, 1, 1, 0, 0, 0}, 5}};
  SmoothParametrizer p(mesh, options);
  EXPECT_EQ(p.stage(), 0);
  EXPECT_DOUBLE_EQ(p.weights().angle, 0.1);
  ASSERT_TRUE(p.step());
  EXPECT_EQ(p.history().size(), 1u);
  // A weight change takes effect at the next iteration, without a restart.
  SmoothWeights w = p.weights();
  w.angle = 0.5;
  p.setWeights(w);
  EXPECT_DOUBLE_EQ(p.weights().angle, 0.5);
  const double before = p.energy();
  EXPECT_NEAR(before, p.terms().total(), 1e-12 * before);
  ASSERT_TRUE(p.step());
  EXPECT_LE(p.history().back().energy, before);
  while (p.stage() == 0) ASSERT_TRUE(p.step());
  EXPECT_EQ(p.stage(), 1);
  EXPECT_LE(p.history().size(), 3u);  // the iteration limit of stage a
  p.setStage(0);                       // back, restarts the stage
  EXPECT_EQ(p.stage(), 0);
  SmoothResult r = p.run();
  EXPECT_TRUE(p.finished());
  EXPECT_FALSE(p.step());
  EXPECT_EQ(r.stages.size(), 3u);  // a, then a again and b (b had not started when we jumped back)
  EXPECT_EQ(r.maxFlipped, 0);
}
