#pragma once
// Sparse mixed-integer quadratic minimisation with linear equality constraints, by
// constraint elimination and adaptive greedy rounding (Bommes et al. 2009/2012,
// "CoMISo"-style; see shared ALGORITHMS.md section 2). The engine of the MIQ cross
// field, the MIQ parametrization and local remeshing.
//
//   minimise  1/2 x^T A x - b^T x
//   subject to  C x + c0 = 0   (one LinearConstraint per row)
//               x_i integer for i in integerVariables
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <utility>
#include <vector>

namespace quadcage {

struct LinearConstraint {
  std::vector<std::pair<int, double>> terms;  // (variable, coefficient); repeated variables add up
  double constant = 0.0;                      // sum coeff * x + constant = 0
};

struct MixedIntegerProblem {
  Eigen::SparseMatrix<double> A;  // n x n, symmetric positive semi-definite, both triangles stored
  Eigen::VectorXd b;              // n
  std::vector<LinearConstraint> constraints;
  std::vector<int> integerVariables;
};

enum class RoundingStrategy {
  GreedySingle,    // round the one integer with the smallest rounding error, update, repeat
  GreedyMultiple,  // round the smallest-error prefix whose summed error <= multipleBudget
  Direct,          // round all integers of the relaxed solution at once, one final solve
};

struct MixedIntegerOptions {
  RoundingStrategy rounding = RoundingStrategy::GreedyMultiple;
  double multipleBudget = 0.5;        // tau: summed rounding error allowed in one batch
  double gaussSeidelTolerance = 1e-3; // on |r_i| / A_ii, in the variable's own units
  int maxGaussSeidelUpdates = 100000; // per rounding step, 0 disables the local update
  int maxCgIterations = 50;           // 0 disables CG
  double cgTolerance = 1e-3;          // on max |r_i| / A_ii
  double constraintEpsilon = 1e-8;    // pivot / dependency threshold during elimination
  double regularization = 1e-10;      // diagonal shift relative to the largest reduced diagonal,
                                      // always added (raised up to 1e-6 if Cholesky still fails)
  bool finalFullSolve = true;         // one exact solve after the last integer is fixed
  bool cgCholeskyPreconditioner = true; // PCG with the last full factor; false: Jacobi
};

struct MixedIntegerResult {
  Eigen::VectorXd x;               // all n original variables, constraints satisfied
  double energy = 0.0;             // 1/2 x^T A x - b^T x at x
  double relaxedEnergy = 0.0;      // same, at the relaxed (continuous) optimum
  int roundingSteps = 0;           // batches of integers fixed
  int localSolves = 0;             // rounding steps settled by Gauss-Seidel alone
  int cgSolves = 0;                // ... settled by CG after Gauss-Seidel did not converge
  int fullSolves = 0;              // numeric factorisations + solves (relaxed and final included)
  int droppedConstraints = 0;      // linearly dependent rows removed (inconsistent included)
  int inconsistentConstraints = 0; // dependent rows whose constant was not zero
  int integersNotGuaranteed = 0;   // integer pivots whose expression is not integral
                                   // (pivot coefficient not +-1 after gcd division, ...)
  int eliminatedVariables = 0;     // pivots substituted away by the constraints
  long long gaussSeidelUpdates = 0; // single-variable updates over all rounding steps
  int cgIterations = 0;            // over all rounding steps
  double maxConstraintResidual = 0.0;
  double seconds = 0.0;
  bool success = false;
  std::string message;             // why not, when success is false; warnings otherwise
};

MixedIntegerResult solveMixedInteger(const MixedIntegerProblem& problem,
                                     const MixedIntegerOptions& options = {});

}  // namespace quadcage
