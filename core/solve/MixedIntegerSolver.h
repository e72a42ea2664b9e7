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
#include <memory>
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

// How the solution follows after a batch of integers is fixed.
enum class IntegerUpdate {
  // CoMISo: Gauss-Seidel on a growing front, else PCG, else a full solve. For many
  // integers with local influence (cross fields).
  Local,
  // Exact: the relaxed solution's dependence on the free integers, H = (A_r^-1)_II, is
  // taken once from the trailing block of a factor whose ordering puts the integers
  // last (CHOLMOD; without it, one solve per integer); fixing an integer is then a
  // rank-one update of x_I and H (a Gaussian conditional), so every step sees exactly
  // re-solved values: the same integers as a full solve after every step, at the cost
  // of one factorisation plus O(k^3). After the last integer one correction solve with
  // the same factor, checked by PCG. For few integers with global influence
  // (parametrizations); falls back to Local above integerBlockLimit free integers (H is
  // k x k, dense).
  IntegerBlock,
};

struct MixedIntegerOptions {
  RoundingStrategy rounding = RoundingStrategy::GreedyMultiple;
  IntegerUpdate update = IntegerUpdate::Local;
  int integerBlockLimit = 3000;       // IntegerBlock: at most this many free integers
  double settleTolerance = 1e-10;     // IntegerBlock: final PCG tolerance on |r_i| / A_ii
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
  // Simplicial instead of supernodal sparse Cholesky (SparseCholesky::setSimplicial):
  // for the small systems of local remeshing; the round-off differs.
  bool simplicialFactor = false;
  // Wider supernodes (SparseCholesky::setWideSupernodes): for systems whose integer
  // block, ordered last, shares its rows with many columns (parametrizations); the
  // round-off differs.
  bool wideSupernodes = false;
  // Local update: keep the candidates in a priority queue re-keyed where Gauss-Seidel
  // moved them, instead of re-sorting every free integer each step; the same batches
  // bit for bit (false is the reference path the tests compare it with).
  bool incrementalCandidates = true;
};

struct MixedIntegerResult {
  Eigen::VectorXd x;               // all n original variables, constraints satisfied
  Eigen::VectorXd relaxedX;        // the relaxed (continuous) optimum, all n variables
                                   // (empty from solveWithFixedIntegers)
  double energy = 0.0;             // 1/2 x^T A x - b^T x at x
  double relaxedEnergy = 0.0;      // same, at the relaxed (continuous) optimum
  int roundingSteps = 0;           // batches of integers fixed
  int localSolves = 0;             // rounding steps settled by Gauss-Seidel alone
  int cgSolves = 0;                // ... settled by CG after Gauss-Seidel did not converge
  int fullSolves = 0;              // numeric factorisations + solves (relaxed and final included;
                                   // a relaxed factorisation reused from solveRelaxed is not)
  int droppedConstraints = 0;      // linearly dependent rows removed (inconsistent included)
  int inconsistentConstraints = 0; // dependent rows whose constant was not zero
  int integersNotGuaranteed = 0;   // integer pivots whose expression is not integral
                                   // (pivot coefficient not +-1 after gcd division, ...)
  int eliminatedVariables = 0;     // pivots substituted away by the constraints
  long long gaussSeidelUpdates = 0; // single-variable updates over all rounding steps
  int cgIterations = 0;            // over all rounding steps (and the IntegerBlock check)
  double maxConstraintResidual = 0.0;
  int freeIntegers = 0;            // integers left to round after elimination
  bool integerBlock = false;       // rounded with IntegerUpdate::IntegerBlock
  bool reusedAnalysis = false;     // symbolic factorisation kept from an earlier solve
  double seconds = 0.0;            // total; the parts below add up to about this
  double secondsElimination = 0.0; // constraint elimination (0 when reused)
  double secondsReduction = 0.0;   // T^T A T, T^T (b - A t0) and the working system
  double secondsAnalysis = 0.0;    // symbolic factorisation (0 when reused)
  double secondsFactorization = 0.0; // numeric factorisations and their triangular solves
  double secondsIntegerBlock = 0.0;  // IntegerBlock: the solves that build (A_r^-1)_II
  double secondsRounding = 0.0;    // choosing, fixing, local updates (factorisations excluded)
  bool success = false;
  std::string message;             // why not, when success is false; warnings otherwise
};

MixedIntegerResult solveMixedInteger(const MixedIntegerProblem& problem,
                                     const MixedIntegerOptions& options = {});

// For a sequence of solves with the same constraints and integers and the same pattern
// of A (stiffening, interactive re-solves): the constraint elimination is done once,
// the reduction A -> T^T A T becomes a precomputed linear map of A's values, and the
// symbolic factorisation is kept. A with another pattern is fine (the map and the
// analysis are rebuilt). Results match solveMixedInteger up to round-off.
class MixedIntegerSolver {
 public:
  MixedIntegerSolver(int variableCount, std::vector<LinearConstraint> constraints,
                     std::vector<int> integerVariables, const MixedIntegerOptions& options = {});
  ~MixedIntegerSolver();
  MixedIntegerSolver(MixedIntegerSolver&&) noexcept;
  MixedIntegerSolver& operator=(MixedIntegerSolver&&) noexcept;

  const MixedIntegerOptions& options() const;
  void setOptions(const MixedIntegerOptions& options);  // elimination epsilon is kept

  // Greedy rounding from the relaxed solution, as solveMixedInteger.
  MixedIntegerResult solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b);

  // The continuous optimum (no rounding; integers are not integral). Its factorisation
  // is kept: a following solve() of the same A and b rounds from it directly.
  MixedIntegerResult solveRelaxed(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b);

  // The integers held at round(integerSource[i]) (integerSource: an earlier result's x,
  // n entries; only the free integers are read), the continuous variables re-solved
  // exactly: one factorisation, no rounding; none when A is the same as in the previous
  // call of this function (other integer values or b: the triangular solves only).
  // relaxedEnergy is not computed (0).
  MixedIntegerResult solveWithFixedIntegers(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                                            const Eigen::VectorXd& integerSource);

  // More rows (e.g. separation rows between integers). The rows are eliminated with all
  // the others (cheap), so every result is the one a new solver with all rows gives, up to
  // round-off. When the new rows involve free integers of the current elimination only
  // (through its substitution) and the integer block rounds, the reduction map, the
  // symbolic analysis and the factor are kept: the integers' Gaussian from that factor is
  // restricted to the rows (a dense k x k step) and the continuous part re-solved on it,
  // and a factorisation still held for the same A and b is not redone. True then; false
  // when everything was rebuilt from the new elimination (as a new solver would).
  bool appendConstraints(const std::vector<LinearConstraint>& rows);
  // Back to the first `count` constraints (undoes appendConstraints; count below the
  // constraints of the kept factor rebuilds).
  void truncateConstraints(size_t count);
  size_t constraintCount() const;
  bool onKeptFactor() const;  // appended rows are carried on the kept factor

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadcage
