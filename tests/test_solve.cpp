// Mixed-integer quadratic solver: constraint elimination, relaxed solve, greedy rounding.
#include "solve/ConstraintElimination.h"
#include "solve/MixedIntegerSolver.h"
#include "solve/SparseCholesky.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <vector>

namespace quadcage {
namespace {

Eigen::SparseMatrix<double> toSparse(const Eigen::MatrixXd& dense) { return dense.sparseView(); }

double energyOf(const MixedIntegerProblem& problem, const Eigen::VectorXd& x) {
  return 0.5 * x.dot(problem.A * x) - problem.b.dot(x);
}

// min 1/2 x^T A x - b^T x  s.t. constraints and x_i = fixedValues[i] for the listed
// variables, by a dense KKT solve. Returns false when the equalities are infeasible.
bool denseConstrainedMinimum(const MixedIntegerProblem& problem, const std::vector<int>& fixedVariables,
                             const std::vector<double>& fixedValues, Eigen::VectorXd& x) {
  const int n = int(problem.b.size());
  const int rows = int(problem.constraints.size() + fixedVariables.size());
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + rows, n + rows);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + rows);
  kkt.topLeftCorner(n, n) = Eigen::MatrixXd(problem.A);
  rhs.head(n) = problem.b;
  int row = n;
  for (const LinearConstraint& constraint : problem.constraints) {
    for (const auto& [variable, coefficient] : constraint.terms) {
      kkt(row, variable) += coefficient;
      kkt(variable, row) += coefficient;
    }
    rhs[row++] = -constraint.constant;
  }
  for (size_t k = 0; k < fixedVariables.size(); ++k) {
    kkt(row, fixedVariables[k]) = 1.0;
    kkt(fixedVariables[k], row) = 1.0;
    rhs[row++] = fixedValues[k];
  }
  const Eigen::VectorXd solution = kkt.fullPivLu().solve(rhs);
  if ((kkt * solution - rhs).norm() > 1e-7 * (1.0 + rhs.norm())) return false;
  x = solution.head(n);
  return true;
}

// Best energy over all integer assignments within +-radius of the relaxed rounding.
double bruteForceOptimum(const MixedIntegerProblem& problem, int radius = 2) {
  Eigen::VectorXd relaxed;
  EXPECT_TRUE(denseConstrainedMinimum(problem, {}, {}, relaxed));
  const std::vector<int>& integers = problem.integerVariables;
  std::vector<double> values(integers.size());
  double best = std::numeric_limits<double>::infinity();
  std::function<void(size_t)> enumerate = [&](size_t k) {
    if (k == integers.size()) {
      Eigen::VectorXd x;
      if (denseConstrainedMinimum(problem, integers, values, x)) best = std::min(best, energyOf(problem, x));
      return;
    }
    const double center = std::round(relaxed[integers[k]]);
    for (int offset = -radius; offset <= radius; ++offset) {
      values[k] = center + offset;
      enumerate(k + 1);
    }
  };
  enumerate(0);
  return best;
}

// Random SPD problem whose relaxed optimum spreads over a few integers. Constraints
// each own a distinct continuous variable (so they are independent) and may mention
// integers when constraintsTouchIntegers.
MixedIntegerProblem randomProblem(std::mt19937& rng, double coupling, bool constraintsTouchIntegers) {
  std::uniform_int_distribution<int> sizeDist(3, 8);
  const int n = sizeDist(rng);
  const int integerCount = std::uniform_int_distribution<int>(1, std::min(4, n - 1))(rng);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);

  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = unit(rng);
  Eigen::MatrixXd dense = coupling * (M.transpose() * M);
  for (int i = 0; i < n; ++i) dense(i, i) += 1.0 + 0.5 * (unit(rng) + 1.0);
  Eigen::VectorXd target(n);
  for (int i = 0; i < n; ++i) target[i] = 3.0 * unit(rng);

  MixedIntegerProblem problem;
  problem.A = toSparse(dense);
  problem.b = dense * target;
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  problem.integerVariables.assign(order.begin(), order.begin() + integerCount);
  std::sort(problem.integerVariables.begin(), problem.integerVariables.end());
  std::vector<int> continuous(order.begin() + integerCount, order.end());

  const int constraintCount = std::uniform_int_distribution<int>(0, std::min<int>(2, int(continuous.size()) - 1))(rng);
  for (int c = 0; c < constraintCount; ++c) {
    LinearConstraint constraint;
    constraint.terms.emplace_back(continuous[c], 1.0 + unit(rng) * 0.5);
    std::vector<int> pool = constraintsTouchIntegers ? order : continuous;
    for (int extra = 0; extra < 2; ++extra) {
      const int variable = pool[std::uniform_int_distribution<int>(0, int(pool.size()) - 1)(rng)];
      if (variable != continuous[c]) constraint.terms.emplace_back(variable, unit(rng));
    }
    constraint.constant = unit(rng);
    problem.constraints.push_back(constraint);
  }
  return problem;
}

bool isExactInteger(double value) { return value == std::round(value); }

const RoundingStrategy kAllStrategies[] = {RoundingStrategy::GreedySingle, RoundingStrategy::GreedyMultiple,
                                           RoundingStrategy::Direct};

TEST(MixedIntegerSolver, NeverBeatsBruteForceAndSatisfiesConstraints) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 60; ++trial) {
    const MixedIntegerProblem problem = randomProblem(rng, 0.6, /*constraintsTouchIntegers=*/true);
    const double optimum = bruteForceOptimum(problem);
    for (RoundingStrategy strategy : kAllStrategies) {
      MixedIntegerOptions options;
      options.rounding = strategy;
      const MixedIntegerResult result = solveMixedInteger(problem, options);
      ASSERT_TRUE(result.success) << result.message;
      EXPECT_GE(result.energy, optimum - 1e-9) << "trial " << trial;
      EXPECT_LE(result.relaxedEnergy, result.energy + 1e-9) << "trial " << trial;
      EXPECT_LE(maxConstraintResidual(problem.constraints, result.x), 1e-10) << "trial " << trial;
      EXPECT_LE(result.maxConstraintResidual, 1e-10);
      for (int i : problem.integerVariables) EXPECT_NEAR(result.x[i], std::round(result.x[i]), 1e-9);
    }
  }
}

TEST(MixedIntegerSolver, GreedyFindsTheOptimumWhenCouplingIsWeak) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 60; ++trial) {
    const MixedIntegerProblem problem = randomProblem(rng, 1e-3, /*constraintsTouchIntegers=*/false);
    const double optimum = bruteForceOptimum(problem);
    for (RoundingStrategy strategy : {RoundingStrategy::GreedySingle, RoundingStrategy::GreedyMultiple}) {
      MixedIntegerOptions options;
      options.rounding = strategy;
      const MixedIntegerResult result = solveMixedInteger(problem, options);
      ASSERT_TRUE(result.success) << result.message;
      EXPECT_NEAR(result.energy, optimum, 1e-8 * (1.0 + std::abs(optimum))) << "trial " << trial;
      for (int i : problem.integerVariables) EXPECT_TRUE(isExactInteger(result.x[i]));
    }
  }
}

// Relaxed optimum (0.6, 0.45) with strong coupling: rounding both at once gives (1, 0);
// greedy rounds x0 first, which drags x1 to 0.81, and ends at the optimum (1, 1).
TEST(MixedIntegerSolver, DirectRoundingIsNoBetterThanGreedyOnCoupledPair) {
  MixedIntegerProblem problem;
  Eigen::MatrixXd dense(2, 2);
  dense << 1.0, -0.9, -0.9, 1.0;
  problem.A = toSparse(dense);
  problem.b = dense * Eigen::Vector2d(0.6, 0.45);
  problem.integerVariables = {0, 1};
  const double optimum = bruteForceOptimum(problem);

  MixedIntegerOptions options;
  options.rounding = RoundingStrategy::Direct;
  const MixedIntegerResult direct = solveMixedInteger(problem, options);
  options.rounding = RoundingStrategy::GreedySingle;
  const MixedIntegerResult single = solveMixedInteger(problem, options);
  options.rounding = RoundingStrategy::GreedyMultiple;
  const MixedIntegerResult multiple = solveMixedInteger(problem, options);

  EXPECT_EQ(direct.x, Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(single.x, Eigen::Vector2d(1.0, 1.0));
  EXPECT_EQ(multiple.x, Eigen::Vector2d(1.0, 1.0));
  EXPECT_NEAR(single.energy, optimum, 1e-12);
  EXPECT_GT(direct.energy, single.energy);
  EXPECT_NEAR(direct.relaxedEnergy, energyOf(problem, Eigen::Vector2d(0.6, 0.45)), 1e-9);
  EXPECT_EQ(direct.roundingSteps, 1);
  EXPECT_EQ(single.roundingSteps, 2);
  EXPECT_EQ(multiple.roundingSteps, 2);  // 0.4 + 0.45 exceeds the 0.5 budget
}

TEST(MixedIntegerSolver, WithoutIntegersEqualsConstrainedLeastSquares) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 12;
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) M(i, j) = unit(rng);
    const Eigen::MatrixXd dense = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
    MixedIntegerProblem problem;
    problem.A = toSparse(dense);
    problem.b = Eigen::VectorXd::NullaryExpr(n, [&]() { return unit(rng); });
    for (int c = 0; c < 4; ++c) {
      LinearConstraint constraint;
      for (int k = 0; k < 4; ++k) constraint.terms.emplace_back((c * 3 + k * 5) % n, unit(rng));
      constraint.constant = unit(rng);
      problem.constraints.push_back(constraint);
    }
    Eigen::VectorXd expected;
    ASSERT_TRUE(denseConstrainedMinimum(problem, {}, {}, expected));

    MixedIntegerOptions options;
    options.regularization = 0.0;
    const MixedIntegerResult exact = solveMixedInteger(problem, options);
    ASSERT_TRUE(exact.success) << exact.message;
    EXPECT_LE((exact.x - expected).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + expected.norm()));
    EXPECT_EQ(exact.roundingSteps, 0);
    EXPECT_EQ(exact.fullSolves, 1);
    EXPECT_EQ(exact.eliminatedVariables, 4);
    EXPECT_DOUBLE_EQ(exact.energy, exact.relaxedEnergy);
    EXPECT_LE(exact.maxConstraintResidual, 1e-10);

    const MixedIntegerResult regularised = solveMixedInteger(problem);  // default tiny shift
    EXPECT_LE((regularised.x - expected).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + expected.norm()));
  }
}

TEST(ConstraintElimination, DropsDependentRowsAndCountsInconsistentOnes) {
  MixedIntegerProblem problem;
  const int n = 4;
  problem.A = toSparse(Eigen::MatrixXd::Identity(n, n) * 2.0);
  problem.b = Eigen::VectorXd::Constant(n, 1.0);
  auto row = [](std::vector<std::pair<int, double>> terms, double constant) {
    LinearConstraint constraint;
    constraint.terms = std::move(terms);
    constraint.constant = constant;
    return constraint;
  };
  problem.constraints = {
      row({{0, 1.0}, {1, 1.0}}, -1.0),              // x0 + x1 = 1
      row({{1, 1.0}, {2, -1.0}}, -2.0),             // x1 - x2 = 2
      row({{1, 1.0}, {0, 1.0}}, -1.0),              // duplicate of the first
      row({{0, 1.0}, {1, 2.0}, {2, -1.0}}, -3.0),   // sum of the first two
      row({{0, 2.0}, {1, 1.0}, {0, -1.0}}, -5.0),   // x0 + x1 = 5 (repeated term): inconsistent
  };
  const MixedIntegerResult result = solveMixedInteger(problem);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_EQ(result.droppedConstraints, 3);
  EXPECT_EQ(result.inconsistentConstraints, 1);
  EXPECT_EQ(result.eliminatedVariables, 2);
  EXPECT_FALSE(result.message.empty());  // the warning
  std::vector<LinearConstraint> consistent(problem.constraints.begin(), problem.constraints.begin() + 4);
  EXPECT_LE(maxConstraintResidual(consistent, result.x), 1e-12);
  EXPECT_NEAR(result.maxConstraintResidual, 4.0, 1e-12);  // the inconsistent row

  Eigen::VectorXd expected;
  MixedIntegerProblem independent = problem;
  independent.constraints.resize(2);
  ASSERT_TRUE(denseConstrainedMinimum(independent, {}, {}, expected));
  EXPECT_LE((result.x - expected).lpNorm<Eigen::Infinity>(), 1e-8);
}

TEST(ConstraintElimination, SparsestRowFirstAndReverseBackSubstitution) {
  // Row 0 is dense, row 1 sparse: row 1 must be processed first; back substitution of
  // the earlier pivot then needs the later one.
  std::vector<LinearConstraint> constraints(2);
  constraints[0].terms = {{0, 1.0}, {1, 1.0}, {2, 1.0}, {3, 1.0}};
  constraints[0].constant = -10.0;
  constraints[1].terms = {{1, 3.0}, {3, -1.0}};
  constraints[1].constant = 1.0;
  const ConstraintElimination elimination = eliminateConstraints(5, constraints, {});
  ASSERT_EQ(elimination.pivots.size(), 2u);
  EXPECT_EQ(elimination.pivots[0].variable, 1);  // largest |coefficient| of the sparse row
  EXPECT_EQ(elimination.droppedConstraints, 0);
  EXPECT_EQ(elimination.T.rows(), 5);
  EXPECT_EQ(elimination.T.cols(), 3);
  const Eigen::VectorXd y = Eigen::Vector3d(0.5, -2.0, 7.0);
  const Eigen::VectorXd x = backSubstitute(elimination, y);
  EXPECT_LE(maxConstraintResidual(constraints, x), 1e-12);
  EXPECT_LE((elimination.T * y + elimination.t0 - x).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(ConstraintElimination, IntegerPivotsAndGcdNormalisation) {
  // 2a - 2b - 2t = 0 over integers: the gcd makes a's coefficient 1, a = b + t.
  std::vector<LinearConstraint> constraints(1);
  constraints[0].terms = {{0, 2.0}, {1, -2.0}, {2, -2.0}};
  ConstraintElimination elimination = eliminateConstraints(3, constraints, {0, 1, 2});
  ASSERT_EQ(elimination.pivots.size(), 1u);
  EXPECT_TRUE(elimination.pivots[0].integer);
  EXPECT_EQ(elimination.integersNotGuaranteed, 0);
  EXPECT_EQ(elimination.freeIntegers, (std::vector<int>{0, 1}));  // the pivot left the set

  // 2a + 3b = 1: no unit coefficient. A unimodular change (a, b) = U (w1, w2) with new
  // integers leaves one free auxiliary integer; every integral value of it gives
  // integral a, b on the line.
  constraints[0].terms = {{0, 2.0}, {1, 3.0}};
  constraints[0].constant = -1.0;
  elimination = eliminateConstraints(2, constraints, {0, 1});
  EXPECT_EQ(elimination.integersNotGuaranteed, 0);
  EXPECT_EQ(elimination.auxiliaries.size(), 2u);
  ASSERT_EQ(elimination.freeIntegers.size(), 1u);
  EXPECT_GE(elimination.freeToOriginal[size_t(elimination.freeIntegers[0])], 2);  // an auxiliary
  EXPECT_EQ(elimination.T.rows(), 2);
  for (double w = -3.0; w <= 3.0; w += 1.0) {
    const Eigen::VectorXd x = backSubstitute(elimination, Eigen::VectorXd::Constant(1, w));
    EXPECT_TRUE(isExactInteger(x[0]) && isExactInteger(x[1])) << x.transpose();
    EXPECT_EQ(2.0 * x[0] + 3.0 * x[1], 1.0);
    EXPECT_EQ(freeValuesOf(elimination, x)[0], w);  // the auxiliary's definition inverts it
  }
  // Three coefficients with pairwise gcds > 1 and overall gcd 1: 6a + 10b + 15c = 1.
  constraints[0].terms = {{0, 6.0}, {1, 10.0}, {2, 15.0}};
  elimination = eliminateConstraints(3, constraints, {0, 1, 2});
  EXPECT_EQ(elimination.integersNotGuaranteed, 0);
  EXPECT_EQ(elimination.freeIntegers.size(), 2u);
  for (double w0 = -2.0; w0 <= 2.0; w0 += 1.0)
    for (double w1 = -2.0; w1 <= 2.0; w1 += 1.0) {
      const Eigen::VectorXd x = backSubstitute(elimination, Eigen::Vector2d(w0, w1));
      for (int i = 0; i < 3; ++i) EXPECT_TRUE(isExactInteger(x[i]));
      EXPECT_EQ(6.0 * x[0] + 10.0 * x[1] + 15.0 * x[2], 1.0);
    }
  // 2a + 4b = 1 has no integer solution: still reported.
  constraints[0].terms = {{0, 2.0}, {1, 4.0}};
  elimination = eliminateConstraints(2, constraints, {0, 1});
  EXPECT_EQ(elimination.integersNotGuaranteed, 1);

  // A continuous variable in the row is always preferred, whatever its coefficient.
  constraints[0].terms = {{0, 1.0}, {1, 0.25}};
  constraints[0].constant = 0.0;
  elimination = eliminateConstraints(2, constraints, {0});
  EXPECT_EQ(elimination.pivots[0].variable, 1);
  EXPECT_FALSE(elimination.pivots[0].integer);
}

// x0 - x1 - t = 0, the MIQ seam shape with an integer translation t.
TEST(MixedIntegerSolver, SeamTranslationRows) {
  MixedIntegerProblem problem;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Identity(3, 3);
  dense(2, 2) = 1e-3;  // t carries almost no energy of its own
  problem.A = toSparse(dense);
  problem.b = Eigen::Vector3d(0.3, -2.4, 0.0);  // pulls x0 to 0.3, x1 to -2.4
  LinearConstraint seam;
  seam.terms = {{0, 1.0}, {1, -1.0}, {2, -1.0}};
  problem.constraints = {seam};

  problem.integerVariables = {2};  // continuous x0, x1: x0 is eliminated, t stays integer
  MixedIntegerResult result = solveMixedInteger(problem);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_TRUE(isExactInteger(result.x[2]));
  EXPECT_EQ(result.x[2], 3.0);
  EXPECT_LE(result.maxConstraintResidual, 1e-12);
  EXPECT_NEAR(result.energy, bruteForceOptimum(problem), 1e-9);

  problem.integerVariables = {0, 1, 2};  // all integer: x0 = x1 + t is integral implicitly
  result = solveMixedInteger(problem);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_EQ(result.integersNotGuaranteed, 0);
  EXPECT_EQ(result.eliminatedVariables, 1);
  EXPECT_EQ(result.roundingSteps, 2);  // x1 and t; the pivot x0 is not rounded itself
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(result.x[i], std::round(result.x[i]), 1e-12);
  EXPECT_LE(result.maxConstraintResidual, 1e-12);
  // Greedy rounds t (error 0.3) before x1 (0.4) and misses the optimum here.
  EXPECT_GE(result.energy, bruteForceOptimum(problem) - 1e-9);
}

TEST(MixedIntegerSolver, SemiDefiniteEnergy) {
  // x2 has no energy at all; only the constraint x2 = x0 + 1.5 determines it.
  MixedIntegerProblem problem;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(3, 3);
  dense.topLeftCorner(2, 2) << 2.0, -1.0, -1.0, 2.0;
  problem.A = toSparse(dense);
  problem.b = Eigen::Vector3d(1.0, 0.2, 0.0);
  LinearConstraint pin;
  pin.terms = {{2, 1.0}, {0, -1.0}};
  pin.constant = -1.5;
  problem.constraints = {pin};
  problem.integerVariables = {1};
  MixedIntegerResult result = solveMixedInteger(problem);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_LE(result.maxConstraintResidual, 1e-12);
  EXPECT_NEAR(result.energy, bruteForceOptimum(problem), 1e-8);

  // A free translation (graph Laplacian, no anchor) with a consistent right-hand side:
  // singular, settled by the tiny diagonal shift.
  const int n = 6;
  Eigen::MatrixXd laplacian = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) {
    laplacian(i, i) += 1.0;
    laplacian(i + 1, i + 1) += 1.0;
    laplacian(i, i + 1) -= 1.0;
    laplacian(i + 1, i) -= 1.0;
  }
  MixedIntegerProblem floating;
  floating.A = toSparse(laplacian);
  floating.b = Eigen::VectorXd::Zero(n);
  floating.b[0] = 1.0;
  floating.b[n - 1] = -1.0;
  floating.integerVariables = {2};
  result = solveMixedInteger(floating);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_TRUE(isExactInteger(result.x[2]));
  EXPECT_TRUE(result.x.allFinite());
  // Minimisers differ by translations; with x2 integer the energy is the relaxed one.
  EXPECT_NEAR(result.energy, result.relaxedEnergy, 1e-6);
}

TEST(MixedIntegerSolver, SingularFactorisationRetriesWithShift) {
  // x1 has no energy and no constraint; without the default shift the first
  // factorisation meets an exact zero pivot.
  MixedIntegerProblem problem;
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(3, 3);
  dense(0, 0) = 2.0;
  dense(2, 2) = 1.0;
  problem.A = toSparse(dense);
  problem.b = Eigen::Vector3d(1.4, 0.0, 0.7);
  problem.integerVariables = {0};
  MixedIntegerOptions options;
  options.regularization = 0.0;
  MixedIntegerResult result = solveMixedInteger(problem, options);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_EQ(result.x[0], 1.0);
  EXPECT_NEAR(result.x[1], 0.0, 1e-12);
  EXPECT_NEAR(result.x[2], 0.7, 1e-6);

#ifdef QUADCAGE_HAVE_CHOLMOD
  // Indefinite: no admissible shift makes it positive definite. (The SimplicialLDLT
  // fallback accepts negative pivots, so this only holds with CHOLMOD's LL^T.)
  dense(1, 1) = -1.0;
  problem.A = toSparse(dense);
  result = solveMixedInteger(problem, options);
  EXPECT_FALSE(result.success);
  EXPECT_FALSE(result.message.empty());
#endif
}

TEST(MixedIntegerSolver, RejectsMalformedProblems) {
  MixedIntegerProblem problem;
  problem.A = toSparse(Eigen::MatrixXd::Identity(3, 3));
  problem.b = Eigen::VectorXd::Zero(2);
  MixedIntegerResult result = solveMixedInteger(problem);
  EXPECT_FALSE(result.success);
  EXPECT_FALSE(result.message.empty());

  problem.b = Eigen::VectorXd::Zero(3);
  LinearConstraint bad;
  bad.terms = {{5, 1.0}};
  problem.constraints = {bad};
  result = solveMixedInteger(problem);
  EXPECT_FALSE(result.success);
  EXPECT_NE(result.message.find("variable 5"), std::string::npos);

  problem.constraints.clear();
  problem.integerVariables = {-1};
  result = solveMixedInteger(problem);
  EXPECT_FALSE(result.success);
}

// 2D grid Laplacian (45 x 45) with soft data anchors, every 10th node an integer, and
// seam-like rows x_a - x_b - t = 0 with integer translations t.
MixedIntegerProblem gridProblem(int side, int integerStride) {
  const int nodes = side * side;
  const int seams = side / 2;
  const int n = nodes + seams;
  std::vector<Eigen::Triplet<double>> triplets;
  auto edge = [&](int a, int b, double w) {
    triplets.emplace_back(a, a, w);
    triplets.emplace_back(b, b, w);
    triplets.emplace_back(a, b, -w);
    triplets.emplace_back(b, a, -w);
  };
  MixedIntegerProblem problem;
  problem.b = Eigen::VectorXd::Zero(n);
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < side; ++c) {
      const int v = r * side + c;
      if (c + 1 < side) edge(v, v + 1, 1.0);
      if (r + 1 < side) edge(v, v + side, 1.0);
      const double anchorWeight = 0.05;
      const double target = 12.0 * std::sin(0.13 * r) * std::cos(0.07 * c) + 0.37 * r;
      triplets.emplace_back(v, v, anchorWeight);
      problem.b[v] = anchorWeight * target;
    }
  for (int s = 0; s < seams; ++s) {
    const int t = nodes + s;
    triplets.emplace_back(t, t, 1e-6);  // translations carry (almost) no energy
    LinearConstraint seam;
    const int a = (2 * s) * side;             // left column
    const int b = (2 * s) * side + side - 1;  // right column
    seam.terms = {{a, 1.0}, {b, -1.0}, {t, -1.0}};
    problem.constraints.push_back(seam);
    problem.integerVariables.push_back(t);
  }
  for (int v = 3; v < nodes; v += integerStride) problem.integerVariables.push_back(v);
  problem.A.resize(n, n);
  problem.A.setFromTriplets(triplets.begin(), triplets.end());
  return problem;
}

TEST(MixedIntegerSolver, MediumGridAllStrategies) {
  const MixedIntegerProblem problem = gridProblem(45, 10);
  ASSERT_EQ(problem.b.size(), 45 * 45 + 22);
  ASSERT_GE(problem.integerVariables.size(), 200u);

  // The three strategies with CoMISo's defaults, then multiple rounding with the
  // thesis' parametrization set (no Gauss-Seidel, CG <= 20).
  std::vector<MixedIntegerOptions> configurations(4);
  configurations[0].rounding = RoundingStrategy::GreedySingle;
  configurations[1].rounding = RoundingStrategy::GreedyMultiple;
  configurations[2].rounding = RoundingStrategy::Direct;
  configurations[3].rounding = RoundingStrategy::GreedyMultiple;
  configurations[3].maxGaussSeidelUpdates = 0;
  configurations[3].maxCgIterations = 20;
  std::vector<MixedIntegerResult> results;
  for (const MixedIntegerOptions& options : configurations) {
    const MixedIntegerResult result = solveMixedInteger(problem, options);
    ASSERT_TRUE(result.success) << result.message;
    for (int i : problem.integerVariables) EXPECT_TRUE(isExactInteger(result.x[i])) << i << " " << result.x[i];
    EXPECT_LE(result.maxConstraintResidual, 1e-10);
    EXPECT_GE(result.energy, result.relaxedEnergy);
    EXPECT_EQ(result.localSolves + result.cgSolves + (result.fullSolves - 2), result.roundingSteps - 1);
    results.push_back(result);
  }
  const MixedIntegerResult& single = results[0];
  const MixedIntegerResult& multiple = results[1];
  const MixedIntegerResult& direct = results[2];
  EXPECT_EQ(single.roundingSteps, int(problem.integerVariables.size()) - 0);
  EXPECT_LT(multiple.roundingSteps, single.roundingSteps);
  EXPECT_EQ(direct.roundingSteps, 1);
  EXPECT_EQ(direct.fullSolves, 2);
  EXPECT_LE(single.energy, direct.energy + 1e-9);
  EXPECT_LE(multiple.energy, direct.energy + 1e-9);
  EXPECT_LT(results[3].roundingSteps, single.roundingSteps);
  EXPECT_EQ(results[3].localSolves, 0);
  for (size_t k = 0; k < results.size(); ++k)
    std::printf("[ configuration %zu ] steps %d local %d cg %d (iterations %d) full %d GS updates %lld "
                "energy %.6f relaxed %.6f seconds %.4f\n",
                k, results[k].roundingSteps, results[k].localSolves, results[k].cgSolves,
                results[k].cgIterations, results[k].fullSolves, results[k].gaussSeidelUpdates,
                results[k].energy, results[k].relaxedEnergy, results[k].seconds);
}

TEST(MixedIntegerSolver, UpdateStagesCanBeSwitchedOff) {
  const MixedIntegerProblem problem = gridProblem(20, 7);
  MixedIntegerOptions options;
  options.rounding = RoundingStrategy::GreedySingle;
  options.maxGaussSeidelUpdates = 0;
  options.maxCgIterations = 0;
  const MixedIntegerResult fullOnly = solveMixedInteger(problem, options);
  ASSERT_TRUE(fullOnly.success) << fullOnly.message;
  EXPECT_EQ(fullOnly.localSolves, 0);
  EXPECT_EQ(fullOnly.cgSolves, 0);
  EXPECT_EQ(fullOnly.fullSolves, fullOnly.roundingSteps + 1);

  options.maxCgIterations = 200;  // CG only, both preconditioners
  for (bool cholesky : {true, false}) {
    options.cgCholeskyPreconditioner = cholesky;
    const MixedIntegerResult cgOnly = solveMixedInteger(problem, options);
    ASSERT_TRUE(cgOnly.success) << cgOnly.message;
    EXPECT_EQ(cgOnly.localSolves, 0);
    EXPECT_GT(cgOnly.cgSolves, 0);
    for (int i : problem.integerVariables) EXPECT_TRUE(isExactInteger(cgOnly.x[i]));
  }

  options = MixedIntegerOptions{};
  options.finalFullSolve = false;
  const MixedIntegerResult noFinal = solveMixedInteger(problem, options);
  ASSERT_TRUE(noFinal.success) << noFinal.message;
  for (int i : problem.integerVariables) EXPECT_TRUE(isExactInteger(noFinal.x[i]));
  EXPECT_LE(noFinal.maxConstraintResidual, 1e-10);
}

TEST(MixedIntegerSolver, DeterministicRunToRun) {
  const MixedIntegerProblem problem = gridProblem(30, 6);
  for (RoundingStrategy strategy : kAllStrategies) {
    MixedIntegerOptions options;
    options.rounding = strategy;
    const MixedIntegerResult first = solveMixedInteger(problem, options);
    const MixedIntegerResult second = solveMixedInteger(problem, options);
    ASSERT_TRUE(first.success && second.success);
    ASSERT_EQ(first.x.size(), second.x.size());
    EXPECT_EQ(std::memcmp(first.x.data(), second.x.data(), sizeof(double) * size_t(first.x.size())), 0);
    EXPECT_EQ(std::memcmp(&first.energy, &second.energy, sizeof(double)), 0);
    EXPECT_EQ(first.roundingSteps, second.roundingSteps);
    EXPECT_EQ(first.localSolves, second.localSolves);
    EXPECT_EQ(first.cgSolves, second.cgSolves);
    EXPECT_EQ(first.fullSolves, second.fullSolves);
    EXPECT_EQ(first.gaussSeidelUpdates, second.gaussSeidelUpdates);
  }
}

// Two solves whose every output the greedy path decides are equal, bit for bit.
void expectSameRounding(const MixedIntegerResult& a, const MixedIntegerResult& b) {
  ASSERT_TRUE(a.success && b.success) << a.message << " / " << b.message;
  ASSERT_EQ(a.x.size(), b.x.size());
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * size_t(a.x.size())), 0);
  EXPECT_EQ(a.roundingSteps, b.roundingSteps);
  EXPECT_EQ(a.localSolves, b.localSolves);
  EXPECT_EQ(a.cgSolves, b.cgSolves);
  EXPECT_EQ(a.fullSolves, b.fullSolves);
  EXPECT_EQ(a.gaussSeidelUpdates, b.gaussSeidelUpdates);
  EXPECT_EQ(a.cgIterations, b.cgIterations);
}

// The incremental candidate queue makes the choices of re-sorting every candidate each
// step: on the grid (Gauss-Seidel, CG and full solves all happen), with a small and a
// large batch budget, and on a chain where every key starts tied (ties to the lower
// index) and Gauss-Seidel re-keys them step by step.
TEST(MixedIntegerSolver, IncrementalCandidatesMakeTheReferenceChoices) {
  MixedIntegerProblem tied;
  const int n = 300;
  std::vector<Eigen::Triplet<double>> triplets;
  tied.b = Eigen::VectorXd::Constant(n, 0.3);  // anchors at 0.3: every rounding error ties
  for (int v = 0; v < n; ++v) {
    triplets.emplace_back(v, v, 1.0);
    if (v + 1 < n) {
      triplets.emplace_back(v, v, 0.4);
      triplets.emplace_back(v + 1, v + 1, 0.4);
      triplets.emplace_back(v, v + 1, -0.4);
      triplets.emplace_back(v + 1, v, -0.4);
    }
    if (v % 2 == 0) tied.integerVariables.push_back(v);
  }
  tied.A.resize(n, n);
  tied.A.setFromTriplets(triplets.begin(), triplets.end());

  for (const MixedIntegerProblem& problem : {gridProblem(45, 10), gridProblem(30, 3), tied})
    for (RoundingStrategy strategy : {RoundingStrategy::GreedySingle, RoundingStrategy::GreedyMultiple})
      for (double budget : {0.5, 3.0}) {
        MixedIntegerOptions options;
        options.rounding = strategy;
        options.multipleBudget = budget;
        options.maxGaussSeidelUpdates = 2000;  // some steps need CG or a full solve
        const MixedIntegerResult incremental = solveMixedInteger(problem, options);
        options.incrementalCandidates = false;
        const MixedIntegerResult reference = solveMixedInteger(problem, options);
        SCOPED_TRACE(::testing::Message() << "integers " << problem.integerVariables.size() << " budget " << budget);
        expectSameRounding(incremental, reference);
        EXPECT_GT(incremental.roundingSteps, 1);
      }
}


// ---------------------------------------------------------------------------------------
// IntegerUpdate::IntegerBlock: exact updates through (A_r^-1)_II.

MixedIntegerOptions blockOptions(RoundingStrategy rounding) {
  MixedIntegerOptions options;
  options.update = IntegerUpdate::IntegerBlock;
  options.rounding = rounding;
  return options;
}

// Local updates that are all full solves: the exact greedy the block update must match.
MixedIntegerOptions exactLocalOptions(RoundingStrategy rounding) {
  MixedIntegerOptions options;
  options.rounding = rounding;
  options.maxGaussSeidelUpdates = 0;
  options.maxCgIterations = 0;
  return options;
}

TEST(SparseCholesky, TrailingBlockGivesTheInverseRestrictedToIt) {
  const MixedIntegerProblem problem = gridProblem(12, 5);  // SPD apart from the seam translations
  Eigen::SparseMatrix<double> A = problem.A;
  for (int j = 0; j < A.rows(); ++j) A.coeffRef(j, j) += 0.01;
  A.makeCompressed();
  const std::vector<int> last = {149, 3, 77, 60, 148};
  SparseCholesky factor;
  factor.analyze(A, last);
  ASSERT_TRUE(factor.factorize(A));
  const Eigen::MatrixXd inverse = Eigen::MatrixXd(A).inverse();
  Eigen::MatrixXd H;
#ifdef QUADCAGE_HAVE_CHOLMOD
  ASSERT_TRUE(factor.inverseOfTrailing(last, H));
  for (size_t a = 0; a < last.size(); ++a)
    for (size_t b = 0; b < last.size(); ++b)
      EXPECT_NEAR(H(Eigen::Index(a), Eigen::Index(b)), inverse(last[a], last[b]), 1e-10 * inverse.norm());
  // Another set (or the same set in a plain analysis) is refused.
  EXPECT_FALSE(factor.inverseOfTrailing({149, 3, 77, 60, 147}, H));
  factor.analyze(A);
  ASSERT_TRUE(factor.factorize(A));
  EXPECT_FALSE(factor.inverseOfTrailing(last, H));
#else
  EXPECT_FALSE(factor.inverseOfTrailing(last, H));
#endif
  // Solves are the same with either ordering.
  const Eigen::VectorXd x = factor.solve(Eigen::VectorXd(problem.b));
  EXPECT_LE((A * x - problem.b).norm(), 1e-10 * problem.b.norm());
}

// The upper triangle of an exactly symmetric matrix gives the factor of the lower one, bit
// for bit (CHOLMOD then transposes once per factorisation instead of twice).
TEST(SparseCholesky, ExactlySymmetricReadsTheUpperTriangleForTheSameFactor) {
  const MixedIntegerProblem problem = gridProblem(30, 6);
  Eigen::SparseMatrix<double> A = problem.A;
  for (int j = 0; j < A.rows(); ++j) A.coeffRef(j, j) += 0.01;
  const Eigen::SparseMatrix<double> transposed = A.transpose();
  Eigen::SparseMatrix<double> symmetric = A + transposed;  // a + b == b + a: mirrored bit for bit
  symmetric.makeCompressed();
  const std::vector<int> last = {149, 3, 77, 60, 148};
  const Eigen::VectorXd b = problem.b;
  SparseCholesky lower, upper;
  upper.setExactlySymmetric(true);
  lower.analyze(symmetric, last);
  upper.analyze(symmetric, last);
  ASSERT_TRUE(lower.factorize(symmetric) && upper.factorize(symmetric));
  const Eigen::VectorXd x = lower.solve(b);
  EXPECT_TRUE(x == upper.solve(b));
  Eigen::MatrixXd lowerH, upperH;
  EXPECT_EQ(lower.inverseOfTrailing(last, lowerH), upper.inverseOfTrailing(last, upperH));
  EXPECT_TRUE(lowerH == upperH);
#ifdef QUADCAGE_HAVE_CHOLMOD
  // It is the upper triangle that is read: one changed there changes the factor.
  Eigen::SparseMatrix<double> skewed = symmetric;
  for (int col = 0; col < skewed.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(skewed, col); it; ++it)
      if (it.row() < col) it.valueRef() *= 0.5;
  ASSERT_TRUE(lower.factorize(skewed) && upper.factorize(skewed));
  EXPECT_TRUE(lower.solve(b) == x);  // its lower triangle is the symmetric one's
  EXPECT_FALSE(upper.solve(b) == x);
#endif
}

TEST(SparseCholesky, SimplicialFactorSolvesRefusesIndefiniteAndGivesTheTrailingBlock) {
  // The simplicial factor (local remeshing's small systems) does what the supernodal one
  // does: the same solution up to round-off, a failed factorisation on an indefinite
  // matrix (the mixed-integer solver's shift retries rely on it), and the trailing block.
  const MixedIntegerProblem problem = gridProblem(12, 5);
  Eigen::SparseMatrix<double> A = problem.A;
  for (int j = 0; j < A.rows(); ++j) A.coeffRef(j, j) += 0.01;
  A.makeCompressed();
  const std::vector<int> last = {149, 3, 77, 60, 148};
  SparseCholesky supernodal, simplicial;
  simplicial.setSimplicial(true);
  supernodal.analyze(A, last);
  simplicial.analyze(A, last);
  ASSERT_TRUE(supernodal.factorize(A));
  ASSERT_TRUE(simplicial.factorize(A));
  const Eigen::VectorXd b = problem.b;
  EXPECT_LE((simplicial.solve(b) - supernodal.solve(b)).norm(), 1e-10 * supernodal.solve(b).norm());
#ifdef QUADCAGE_HAVE_CHOLMOD
  Eigen::MatrixXd H, Hs;
  ASSERT_TRUE(supernodal.inverseOfTrailing(last, H));
  ASSERT_TRUE(simplicial.inverseOfTrailing(last, Hs));
  EXPECT_LE((H - Hs).norm(), 1e-10 * H.norm());
  Eigen::SparseMatrix<double> indefinite = A;
  indefinite.coeffRef(7, 7) = -1.0;
  simplicial.analyze(indefinite);
  EXPECT_FALSE(simplicial.factorize(indefinite));
#endif
  // The mixed-integer solver with it: the same integers and x up to round-off.
  MixedIntegerOptions options;
  MixedIntegerResult plain = solveMixedInteger(problem, options);
  options.simplicialFactor = true;
  MixedIntegerResult fast = solveMixedInteger(problem, options);
  ASSERT_TRUE(plain.success && fast.success);
  for (int i : problem.integerVariables) EXPECT_EQ(plain.x[i], fast.x[i]);
  EXPECT_LE((plain.x - fast.x).norm(), 1e-8 * (1 + plain.x.norm()));
}

TEST(SparseCholesky, WideSupernodesSolveAndGiveTheTrailingBlockAsTheDefault) {
  // Wider supernodes (the parametrization's setting) store explicit zeros but compute
  // the same factor up to round-off: the same solutions and (A^-1)_II.
  const MixedIntegerProblem problem = gridProblem(40, 9);
  Eigen::SparseMatrix<double> A = problem.A;
  for (int j = 0; j < A.rows(); ++j) A.coeffRef(j, j) += 0.01;
  A.makeCompressed();
  const std::vector<int> last = problem.integerVariables;
  SparseCholesky plain, wide;
  wide.setWideSupernodes(true);
  plain.analyze(A, last);
  wide.analyze(A, last);
  ASSERT_TRUE(plain.factorize(A));
  ASSERT_TRUE(wide.factorize(A));
  const Eigen::VectorXd b = problem.b;
  EXPECT_LE((wide.solve(b) - plain.solve(b)).norm(), 1e-12 * plain.solve(b).norm());
#ifdef QUADCAGE_HAVE_CHOLMOD
  EXPECT_GT(wide.factorNonZeros(), plain.factorNonZeros());  // the setting took effect
  Eigen::MatrixXd H, Hw;
  ASSERT_TRUE(plain.inverseOfTrailing(last, H));
  ASSERT_TRUE(wide.inverseOfTrailing(last, Hw));
  EXPECT_LE((H - Hw).norm(), 1e-12 * H.norm());
  // Back to the default amalgamation on the next analysis.
  wide.setWideSupernodes(false);
  wide.analyze(A, last);
  EXPECT_EQ(wide.factorNonZeros(), plain.factorNonZeros());
#endif
  // The mixed-integer solver with it (integer block and local updates): the same
  // integers and x up to round-off.
  for (IntegerUpdate update : {IntegerUpdate::IntegerBlock, IntegerUpdate::Local}) {
    MixedIntegerOptions options;
    options.update = update;
    MixedIntegerResult reference = solveMixedInteger(problem, options);
    options.wideSupernodes = true;
    MixedIntegerResult fast = solveMixedInteger(problem, options);
    ASSERT_TRUE(reference.success && fast.success);
    for (int i : problem.integerVariables) EXPECT_EQ(reference.x[i], fast.x[i]);
    EXPECT_LE((reference.x - fast.x).norm(), 1e-9 * (1 + reference.x.norm()));
  }
}

TEST(MixedIntegerSolver, IntegerBlockIsTheExactGreedy) {
  // Same choices as rounding with a full re-solve after every batch, on random problems
  // (constraints on integers included) and on the seam grid.
  std::mt19937 rng(4242);
  std::vector<MixedIntegerProblem> problems;
  for (int trial = 0; trial < 40; ++trial) problems.push_back(randomProblem(rng, 0.6, true));
  problems.push_back(gridProblem(25, 7));
  {  // every variable an integer: no continuous part to order first, so H comes from solves
    MixedIntegerProblem pair;
    Eigen::MatrixXd dense(2, 2);
    dense << 1.0, -0.9, -0.9, 1.0;
    pair.A = toSparse(dense);
    pair.b = dense * Eigen::Vector2d(0.6, 0.45);
    pair.integerVariables = {0, 1};
    problems.push_back(pair);
  }
  for (size_t k = 0; k < problems.size(); ++k) {
    const MixedIntegerProblem& problem = problems[k];
    for (RoundingStrategy strategy : kAllStrategies) {
      const MixedIntegerResult block = solveMixedInteger(problem, blockOptions(strategy));
      const MixedIntegerResult exact = solveMixedInteger(problem, exactLocalOptions(strategy));
      ASSERT_TRUE(block.success && exact.success) << block.message << exact.message;
      EXPECT_TRUE(block.integerBlock);
      EXPECT_EQ(block.roundingSteps, exact.roundingSteps) << "problem " << k;
      for (int i : problem.integerVariables) {
        EXPECT_TRUE(isExactInteger(block.x[i]));
        EXPECT_EQ(block.x[i], exact.x[i]) << "problem " << k << " variable " << i;
      }
      EXPECT_LE((block.x - exact.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + exact.x.lpNorm<Eigen::Infinity>()));
      EXPECT_NEAR(block.energy, exact.energy, 1e-9 * (1.0 + std::abs(exact.energy)));
      EXPECT_LE(block.maxConstraintResidual, 1e-10);
      EXPECT_LE(block.fullSolves, 2);  // relaxed (+ a fallback settle at most)
    }
  }
}

TEST(MixedIntegerSolver, IntegerBlockFallsBackToLocalAboveItsLimit) {
  const MixedIntegerProblem problem = gridProblem(20, 7);
  MixedIntegerOptions options = blockOptions(RoundingStrategy::GreedyMultiple);
  options.integerBlockLimit = 10;
  const MixedIntegerResult result = solveMixedInteger(problem, options);
  ASSERT_TRUE(result.success) << result.message;
  EXPECT_FALSE(result.integerBlock);
  EXPECT_GT(result.freeIntegers, 10);
  EXPECT_GT(result.localSolves + result.cgSolves, 0);
}

// The diagonal of A and b scaled by `weight` >= 1 (same pattern, still SPD).
MixedIntegerProblem reweighted(const MixedIntegerProblem& problem, double weight) {
  MixedIntegerProblem copy = problem;
  for (int col = 0; col < copy.A.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(copy.A, col); it; ++it)
      if (it.row() == col) it.valueRef() *= weight;
  copy.b *= weight;
  return copy;
}

TEST(MixedIntegerSolverObject, RepeatedSolvesMatchTheOneShotSolver) {
  MixedIntegerProblem problem = gridProblem(30, 6);
  // A constraint with a constant, so the reduction's T^T A t0 term is exercised.
  LinearConstraint pin;
  pin.terms = {{40, 1.0}, {41, -1.0}};
  pin.constant = 0.25;
  problem.constraints.push_back(pin);
  for (IntegerUpdate update : {IntegerUpdate::Local, IntegerUpdate::IntegerBlock}) {
    MixedIntegerOptions options;
    options.update = update;
    MixedIntegerSolver solver(int(problem.b.size()), problem.constraints, problem.integerVariables, options);
    for (double weight : {1.0, 3.0, 1.5}) {  // >= 1 keeps the diagonal scaling SPD
      const MixedIntegerProblem p = reweighted(problem, weight);
      const MixedIntegerResult once = solveMixedInteger(p, options);
      const MixedIntegerResult repeated = solver.solve(p.A, p.b);
      ASSERT_TRUE(once.success && repeated.success) << once.message << repeated.message;
      EXPECT_EQ(repeated.reusedAnalysis, weight != 1.0);
      EXPECT_LE((once.x - repeated.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + once.x.lpNorm<Eigen::Infinity>()));
      EXPECT_NEAR(once.energy, repeated.energy, 1e-9 * std::abs(once.energy));
      EXPECT_NEAR(once.relaxedEnergy, repeated.relaxedEnergy, 1e-9 * std::abs(once.relaxedEnergy));
      EXPECT_LE(repeated.maxConstraintResidual, 1e-10);
      for (int i : problem.integerVariables) EXPECT_EQ(once.x[i], repeated.x[i]);
      // The relaxed optimum is reported and is what solveRelaxed returns.
      const MixedIntegerResult relaxed = solver.solveRelaxed(p.A, p.b);
      ASSERT_TRUE(relaxed.success);
      EXPECT_LE((relaxed.x - repeated.relaxedX).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + relaxed.x.norm()));
      EXPECT_NEAR(relaxed.energy, repeated.relaxedEnergy, 1e-9 * std::abs(relaxed.energy));
      EXPECT_LE(relaxed.maxConstraintResidual, 1e-10);
    }
  }
  // Another pattern: the map and the analysis are rebuilt.
  MixedIntegerSolver solver(int(problem.b.size()), problem.constraints, problem.integerVariables);
  ASSERT_TRUE(solver.solve(problem.A, problem.b).success);
  Eigen::SparseMatrix<double> wider = problem.A;
  wider.coeffRef(0, 2) += 0.01;
  wider.coeffRef(2, 0) += 0.01;
  wider.makeCompressed();
  const MixedIntegerResult rebuilt = solver.solve(wider, problem.b);
  ASSERT_TRUE(rebuilt.success);
  EXPECT_FALSE(rebuilt.reusedAnalysis);
  MixedIntegerProblem widerProblem = problem;
  widerProblem.A = wider;
  EXPECT_NEAR(rebuilt.energy, solveMixedInteger(widerProblem).energy, 1e-9 * std::abs(rebuilt.energy));
  // Malformed input is reported, not thrown.
  EXPECT_FALSE(solver.solve(problem.A, Eigen::VectorXd::Zero(3)).success);
  MixedIntegerSolver broken(3, {LinearConstraint{{{7, 1.0}}, 0.0}}, {});
  const MixedIntegerResult refused = broken.solve(toSparse(Eigen::MatrixXd::Identity(3, 3)), Eigen::VectorXd::Zero(3));
  EXPECT_FALSE(refused.success);
  EXPECT_NE(refused.message.find("variable 7"), std::string::npos);
}

// A relaxed factorisation serves another b of the same matrix (the parametrization's
// prescale changes only b): the triangular solves alone, bit for bit what a solver that
// factorises gives, and the rounding after it starts from it.
TEST(MixedIntegerSolverObject, RelaxedFactorServesAnotherRightHandSide) {
  const MixedIntegerProblem problem = gridProblem(25, 6);
  const MixedIntegerOptions options = blockOptions(RoundingStrategy::GreedySingle);
  const int n = int(problem.b.size());
  MixedIntegerSolver kept(n, problem.constraints, problem.integerVariables, options);
  const MixedIntegerResult first = kept.solveRelaxed(problem.A, problem.b);
  ASSERT_TRUE(first.success) << first.message;
  EXPECT_EQ(first.fullSolves, 1);
  const Eigen::VectorXd b2 = 1.7 * problem.b + Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  const MixedIntegerResult relaxed = kept.solveRelaxed(problem.A, b2);
  const MixedIntegerResult rounded = kept.solve(problem.A, b2);
  MixedIntegerSolver fresh(n, problem.constraints, problem.integerVariables, options);
  const MixedIntegerResult freshRelaxed = fresh.solveRelaxed(problem.A, b2);
  const MixedIntegerResult freshRounded = fresh.solve(problem.A, b2);
  ASSERT_TRUE(relaxed.success && rounded.success && freshRelaxed.success && freshRounded.success);
  EXPECT_EQ(relaxed.fullSolves, 0);  // no factorisation
  EXPECT_EQ(freshRelaxed.fullSolves, 1);
  EXPECT_TRUE(relaxed.x == freshRelaxed.x);
  EXPECT_TRUE(rounded.x == freshRounded.x);
  EXPECT_EQ(rounded.fullSolves, freshRounded.fullSolves);
  // Another matrix is factorised again.
  const MixedIntegerProblem heavier = reweighted(problem, 2.0);
  EXPECT_EQ(kept.solveRelaxed(heavier.A, heavier.b).fullSolves, 1);
}

TEST(MixedIntegerSolverObject, FixedIntegersKeepTheValuesAndReSolveTheRest) {
  const MixedIntegerProblem problem = gridProblem(25, 6);
  MixedIntegerSolver solver(int(problem.b.size()), problem.constraints, problem.integerVariables,
                            blockOptions(RoundingStrategy::GreedySingle));
  const MixedIntegerResult first = solver.solve(problem.A, problem.b);
  ASSERT_TRUE(first.success) << first.message;
  // Same system: the same answer.
  const MixedIntegerResult same = solver.solveWithFixedIntegers(problem.A, problem.b, first.x);
  ASSERT_TRUE(same.success) << same.message;
  EXPECT_TRUE(same.reusedAnalysis);
  EXPECT_EQ(same.roundingSteps, 0);
  EXPECT_LE((same.x - first.x).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + first.x.lpNorm<Eigen::Infinity>()));
  // New weights: the integers stay, the rest is the constrained optimum for them.
  const MixedIntegerProblem heavier = reweighted(problem, 4.0);
  const MixedIntegerResult kept = solver.solveWithFixedIntegers(heavier.A, heavier.b, first.x);
  ASSERT_TRUE(kept.success) << kept.message;
  std::vector<double> values;
  for (int i : problem.integerVariables) {
    EXPECT_EQ(kept.x[i], first.x[i]);
    values.push_back(first.x[i]);
  }
  Eigen::VectorXd expected;
  ASSERT_TRUE(denseConstrainedMinimum(heavier, problem.integerVariables, values, expected));
  EXPECT_LE((kept.x - expected).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + expected.lpNorm<Eigen::Infinity>()));
  EXPECT_LE(kept.maxConstraintResidual, 1e-10);
  // The same A again (other b, other integers): no factorisation, the same answer as a
  // fresh solver's.
  Eigen::VectorXd shiftedIntegers = first.x;
  for (int i : problem.integerVariables) shiftedIntegers[i] += 1.0;
  const MixedIntegerResult again = solver.solveWithFixedIntegers(heavier.A, 2.0 * heavier.b, shiftedIntegers);
  ASSERT_TRUE(again.success) << again.message;
  EXPECT_EQ(again.fullSolves, 0);
  MixedIntegerSolver fresh(int(problem.b.size()), problem.constraints, problem.integerVariables);
  const MixedIntegerResult reference = fresh.solveWithFixedIntegers(heavier.A, 2.0 * heavier.b, shiftedIntegers);
  ASSERT_TRUE(reference.success);
  EXPECT_EQ(reference.fullSolves, 1);
  EXPECT_LE((again.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + reference.x.lpNorm<Eigen::Infinity>()));
  for (int i : problem.integerVariables) EXPECT_EQ(again.x[i], first.x[i] + 1.0);
  EXPECT_FALSE(solver.solveWithFixedIntegers(heavier.A, heavier.b, Eigen::VectorXd::Zero(2)).success);
}

// Rows appended on integers (separation rows) are solved on the kept factor: every
// result equals a new solver's with all rows (the same integers, the map to round-off),
// the integers stay exactly integral, and truncating gives the base solver's results.
TEST(MixedIntegerSolverObject, AppendedIntegerRowsOnTheKeptFactorEqualANewElimination) {
  const MixedIntegerProblem problem = gridProblem(30, 6);
  const int n = int(problem.b.size());
  const int nodes = 30 * 30;
  // Node integers tied in pairs (a free pair, and one through a seam translation: node
  // 3 + 6 * 5 = 33 and the translation of seam 1, whose right column is a pivot), and a
  // chain of three.
  std::vector<LinearConstraint> rows = {
      LinearConstraint{{{15, 1.0}, {9, -1.0}}, -2.0},
      LinearConstraint{{{33, 1.0}, {nodes + 1, 1.0}}, 1.0},
      LinearConstraint{{{105, 1.0}, {99, -1.0}}, 0.0},
      LinearConstraint{{{111, 1.0}, {105, -1.0}}, 3.0},
      LinearConstraint{{{9, 1.0}, {15, -1.0}}, 2.0},  // dependent (the first one again)
  };
  for (RoundingStrategy strategy : kAllStrategies) {
    SCOPED_TRACE(int(strategy));
    MixedIntegerOptions options = blockOptions(strategy);
    // The diagonal shift lands on other variables when the elimination picks other
    // pivots, which on this nearly singular grid moves the answer by ~1e-8: tiny here, so
    // the comparison is at round-off.
    options.regularization = 1e-15;
    MixedIntegerSolver solver(n, problem.constraints, problem.integerVariables, options);
    const MixedIntegerResult base = solver.solve(problem.A, problem.b);
    ASSERT_TRUE(base.success) << base.message;
    EXPECT_TRUE(solver.appendConstraints(rows));
    EXPECT_TRUE(solver.onKeptFactor());
    std::vector<LinearConstraint> all = problem.constraints;
    all.insert(all.end(), rows.begin(), rows.end());
    MixedIntegerSolver fresh(n, all, problem.integerVariables, options);
    for (double weight : {1.0, 2.5}) {
      const MixedIntegerProblem p = reweighted(problem, weight);
      const MixedIntegerResult kept = solver.solve(p.A, p.b);
      const MixedIntegerResult reference = fresh.solve(p.A, p.b);
      ASSERT_TRUE(kept.success && reference.success) << kept.message << reference.message;
      if (weight == 1.0) EXPECT_EQ(kept.fullSolves, 0);  // the base solve's relaxed factor
      EXPECT_TRUE(kept.reusedAnalysis);
      EXPECT_EQ(kept.freeIntegers, reference.freeIntegers);
      EXPECT_EQ(kept.droppedConstraints, reference.droppedConstraints);
      EXPECT_EQ(kept.inconsistentConstraints, 0);
      EXPECT_EQ(kept.roundingSteps, reference.roundingSteps);
      for (int i : problem.integerVariables) {
        EXPECT_TRUE(isExactInteger(kept.x[i])) << i;
        EXPECT_EQ(kept.x[i], reference.x[i]) << i;
      }
      EXPECT_LE((kept.x - reference.x).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + reference.x.lpNorm<Eigen::Infinity>()));
      EXPECT_LE((kept.relaxedX - reference.relaxedX).lpNorm<Eigen::Infinity>(),
                1e-9 * (1.0 + reference.relaxedX.lpNorm<Eigen::Infinity>()));
      EXPECT_NEAR(kept.energy, reference.energy, 1e-9 * std::abs(reference.energy));
      EXPECT_NEAR(kept.relaxedEnergy, reference.relaxedEnergy, 1e-9 * std::abs(reference.relaxedEnergy));
      EXPECT_LE(kept.maxConstraintResidual, 1e-12);
      EXPECT_EQ(maxConstraintResidual(rows, kept.x), 0.0);  // integer rows on exact integers
      // The relaxed solve and a solve with fixed integers match too.
      const MixedIntegerResult relaxed = solver.solveRelaxed(p.A, p.b);
      const MixedIntegerResult relaxedReference = fresh.solveRelaxed(p.A, p.b);
      ASSERT_TRUE(relaxed.success && relaxedReference.success);
      EXPECT_LE((relaxed.x - relaxedReference.x).lpNorm<Eigen::Infinity>(),
                1e-9 * (1.0 + relaxedReference.x.lpNorm<Eigen::Infinity>()));
      EXPECT_LE(relaxed.maxConstraintResidual, 1e-9);
      Eigen::VectorXd source = reference.x;
      for (int i : problem.integerVariables) source[i] += 1.0;  // off the rows: the free ones are read
      const MixedIntegerResult fixed = solver.solveWithFixedIntegers(p.A, p.b, source);
      const MixedIntegerResult fixedReference = fresh.solveWithFixedIntegers(p.A, p.b, source);
      ASSERT_TRUE(fixed.success && fixedReference.success);
      for (int i : problem.integerVariables) EXPECT_EQ(fixed.x[i], fixedReference.x[i]) << i;
      EXPECT_LE((fixed.x - fixedReference.x).lpNorm<Eigen::Infinity>(),
                1e-9 * (1.0 + fixedReference.x.lpNorm<Eigen::Infinity>()));
      EXPECT_EQ(maxConstraintResidual(rows, fixed.x), 0.0);
    }
    // Undone: the base solver's answer again.
    solver.truncateConstraints(problem.constraints.size());
    EXPECT_FALSE(solver.onKeptFactor());
    const MixedIntegerResult undone = solver.solve(problem.A, problem.b);
    ASSERT_TRUE(undone.success);
    EXPECT_LE((undone.x - base.x).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + base.x.lpNorm<Eigen::Infinity>()));
    // A row on a continuous variable cannot ride on the factor: rebuilt, still the same as new.
    const LinearConstraint continuousRow{{{16, 1.0}, {9, -1.0}}, -0.25};
    EXPECT_FALSE(solver.appendConstraints({continuousRow}));
    std::vector<LinearConstraint> withContinuous = problem.constraints;
    withContinuous.push_back(continuousRow);
    const MixedIntegerResult rebuilt = solver.solve(problem.A, problem.b);
    const MixedIntegerResult rebuiltReference = solveMixedInteger(
        MixedIntegerProblem{problem.A, problem.b, withContinuous, problem.integerVariables}, options);
    ASSERT_TRUE(rebuilt.success && rebuiltReference.success);
    EXPECT_FALSE(rebuilt.reusedAnalysis);
    EXPECT_LE((rebuilt.x - rebuiltReference.x).lpNorm<Eigen::Infinity>(),
              1e-9 * (1.0 + rebuiltReference.x.lpNorm<Eigen::Infinity>()));
  }
  // An inconsistent appended row is counted as a new solver counts it.
  MixedIntegerSolver solver(n, problem.constraints, problem.integerVariables, blockOptions(RoundingStrategy::GreedySingle));
  ASSERT_TRUE(solver.solve(problem.A, problem.b).success);
  EXPECT_TRUE(solver.appendConstraints({rows[0], LinearConstraint{{{9, 1.0}, {15, -1.0}}, 1.0}}));
  const MixedIntegerResult inconsistent = solver.solve(problem.A, problem.b);
  ASSERT_TRUE(inconsistent.success);
  EXPECT_EQ(inconsistent.inconsistentConstraints, 1);
}

TEST(MixedIntegerSolver, ParityRelationsStayIntegral) {
  // Integer rows without a +-1 coefficient (2a + 3b - 5c = 0; 6a + 10b - 15c = 0: gcd 1
  // overall, > 1 pairwise): before the unimodular change of variables the pivot came out
  // fractional. Every strategy must now return integers on the relation, never better
  // than brute force.
  for (const std::vector<double>& coefficients : {std::vector<double>{2.0, 3.0, -5.0}, std::vector<double>{6.0, 10.0, -15.0}}) {
    MixedIntegerProblem problem;
    problem.A = toSparse(Eigen::MatrixXd::Identity(3, 3));
    problem.b = Eigen::Vector3d(0.4, 1.3, 2.7);  // pulls towards fractional values
    LinearConstraint relation;
    for (int i = 0; i < 3; ++i) relation.terms.emplace_back(i, coefficients[size_t(i)]);
    problem.constraints = {relation};
    problem.integerVariables = {0, 1, 2};
    const double optimum = bruteForceOptimum(problem, 3);
    for (IntegerUpdate update : {IntegerUpdate::Local, IntegerUpdate::IntegerBlock})
      for (RoundingStrategy strategy : kAllStrategies) {
        MixedIntegerOptions options;
        options.update = update;
        options.rounding = strategy;
        const MixedIntegerResult result = solveMixedInteger(problem, options);
        ASSERT_TRUE(result.success) << result.message;
        EXPECT_EQ(result.integersNotGuaranteed, 0);
        double value = 0.0;
        for (int i = 0; i < 3; ++i) {
          EXPECT_TRUE(isExactInteger(result.x[i])) << result.x.transpose();
          value += coefficients[size_t(i)] * result.x[i];
        }
        EXPECT_EQ(value, 0.0);
        EXPECT_GE(result.energy, optimum - 1e-9);
      }
    // Fixed integers from a result: the free auxiliary integers are recovered from x.
    MixedIntegerSolver solver(3, problem.constraints, problem.integerVariables,
                              blockOptions(RoundingStrategy::GreedySingle));
    const MixedIntegerResult first = solver.solve(problem.A, problem.b);
    ASSERT_TRUE(first.success);
    const MixedIntegerResult kept = solver.solveWithFixedIntegers(problem.A, Eigen::Vector3d(-5.0, 4.0, 1.0), first.x);
    ASSERT_TRUE(kept.success) << kept.message;
    EXPECT_EQ(kept.x, first.x);  // every variable is an integer: nothing else can move
  }
}

}  // namespace
}  // namespace quadcage
