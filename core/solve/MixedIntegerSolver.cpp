#include "solve/MixedIntegerSolver.h"

#include "solve/ConstraintElimination.h"
#include "solve/SparseCholesky.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <exception>
#include <string>
#include <vector>

namespace quadcage {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, sorted, compressed

// ---------------------------------------------------------------------------------------
// The reduced system being rounded: A y = b with fixed variables turned into identity
// rows (explicit zeros keep the pattern). A stores both triangles and every diagonal.
struct WorkingSystem {
  SparseMatrix A;
  Eigen::VectorXd b;
  Eigen::VectorXd x;
  std::vector<Eigen::Index> diagonalPosition;  // into A.valuePtr()
  std::vector<char> fixed;
  std::vector<char> inQueue;  // Gauss-Seidel front membership, all 0 between steps

  int size() const { return int(b.size()); }
  double diagonal(int j) const { return A.valuePtr()[diagonalPosition[j]]; }
};

WorkingSystem makeWorkingSystem(const SparseMatrix& reducedA, const Eigen::VectorXd& reducedB,
                                double shift) {
  const int m = int(reducedB.size());
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(size_t(reducedA.nonZeros()) + size_t(m));
  for (int col = 0; col < reducedA.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(reducedA, col); it; ++it)
      triplets.emplace_back(int(it.row()), col, it.value());
  for (int j = 0; j < m; ++j) triplets.emplace_back(j, j, shift);  // also makes every diagonal explicit

  WorkingSystem system;
  system.A.resize(m, m);
  system.A.setFromTriplets(triplets.begin(), triplets.end());
  system.A.makeCompressed();
  system.b = reducedB;
  system.x = Eigen::VectorXd::Zero(m);
  system.fixed.assign(m, 0);
  system.inQueue.assign(m, 0);
  system.diagonalPosition.resize(m);
  const int* outer = system.A.outerIndexPtr();
  const int* inner = system.A.innerIndexPtr();
  for (int j = 0; j < m; ++j)
    system.diagonalPosition[j] = std::lower_bound(inner + outer[j], inner + outer[j + 1], j) - inner;
  return system;
}

void addToFreeDiagonal(WorkingSystem& system, double delta) {
  for (int j = 0; j < system.size(); ++j)
    if (!system.fixed[j]) system.A.valuePtr()[system.diagonalPosition[j]] += delta;
}

// r_j = b_j - (A x)_j through column j (A is symmetric).
double residualAt(const WorkingSystem& system, int j) {
  double value = system.b[j];
  for (SparseMatrix::InnerIterator it(system.A, j); it; ++it) value -= it.value() * system.x[it.row()];
  return value;
}

double scaledResidual(const WorkingSystem& system, int j, double residual) {
  const double diagonal = system.diagonal(j);
  return std::abs(residual) / (diagonal > 0.0 ? diagonal : 1.0);
}

// x_i := value for good, keeping the pattern: move value * A_{:,i} to the right-hand
// side, zero row and column i, A_ii = 1, b_i = value. The former neighbours that are
// still free are appended to frontSeeds.
void fixVariable(WorkingSystem& system, int i, double value, std::vector<int>& frontSeeds) {
  double* values = system.A.valuePtr();
  const int* outer = system.A.outerIndexPtr();
  const int* inner = system.A.innerIndexPtr();
  for (int p = outer[i]; p < outer[i + 1]; ++p) {
    const int k = inner[p];
    if (k == i || values[p] == 0.0) continue;
    system.b[k] -= values[p] * value;
    values[p] = 0.0;
    const int q = int(std::lower_bound(inner + outer[k], inner + outer[k + 1], i) - inner);
    values[q] = 0.0;  // the symmetric entry (i, k)
    if (!system.fixed[k]) frontSeeds.push_back(k);
  }
  values[system.diagonalPosition[i]] = 1.0;
  system.b[i] = value;
  system.x[i] = value;
  system.fixed[i] = 1;
}

struct IterationOutcome {
  bool converged = false;
  long long work = 0;  // single updates (Gauss-Seidel) or iterations (CG)
};

// Gauss-Seidel on a FIFO front that grows from the seeds through every variable whose
// scaled residual was above tolerance. Converged when the front empties.
IterationOutcome gaussSeidelFront(WorkingSystem& system, const std::vector<int>& seeds,
                                  double tolerance, long long maxUpdates) {
  std::deque<int> front;
  auto push = [&](int j) {
    if (system.fixed[j] || system.inQueue[j]) return;
    system.inQueue[j] = 1;
    front.push_back(j);
  };
  for (int j : seeds) push(j);

  IterationOutcome outcome;
  while (!front.empty() && outcome.work < maxUpdates) {
    const int j = front.front();
    front.pop_front();
    system.inQueue[j] = 0;
    const double residual = residualAt(system, j);
    if (scaledResidual(system, j, residual) <= tolerance) continue;
    const double diagonal = system.diagonal(j);
    if (diagonal <= 0.0) continue;
    system.x[j] += residual / diagonal;
    ++outcome.work;
    for (SparseMatrix::InnerIterator it(system.A, j); it; ++it)
      if (it.row() != j && it.value() != 0.0) push(int(it.row()));
  }
  outcome.converged = front.empty();
  for (int j : front) system.inQueue[j] = 0;
  return outcome;
}

double maxScaledResidual(const WorkingSystem& system, const Eigen::VectorXd& residual) {
  double worst = 0.0;
  for (int j = 0; j < system.size(); ++j)
    if (!system.fixed[j]) worst = std::max(worst, scaledResidual(system, j, residual[j]));
  return worst;
}

// Preconditioned CG on the free variables (fixed ones have zero residual and zero
// search direction). With the last full factor of an earlier matrix as preconditioner,
// m fixes since that factorisation leave a rank <= m difference on the free block, so
// PCG needs about m + 1 iterations.
IterationOutcome conjugateGradient(WorkingSystem& system, const SparseCholesky* factor,
                                   double tolerance, int maxIterations) {
  const int m = system.size();
  auto precondition = [&](const Eigen::VectorXd& r) {
    Eigen::VectorXd z(m);
    if (factor) {
      z = factor->solve(r);
    } else {
      for (int j = 0; j < m; ++j) z[j] = system.diagonal(j) > 0.0 ? r[j] / system.diagonal(j) : r[j];
    }
    for (int j = 0; j < m; ++j)
      if (system.fixed[j]) z[j] = 0.0;
    return z;
  };

  IterationOutcome outcome;
  Eigen::VectorXd r = system.b - system.A * system.x;
  for (int j = 0; j < m; ++j)
    if (system.fixed[j]) r[j] = 0.0;
  if (maxScaledResidual(system, r) <= tolerance) {
    outcome.converged = true;
    return outcome;
  }
  Eigen::VectorXd z = precondition(r);
  Eigen::VectorXd p = z;
  double rz = r.dot(z);
  while (outcome.work < maxIterations) {
    const Eigen::VectorXd q = system.A * p;
    const double curvature = p.dot(q);
    if (!(curvature > 0.0) || !(rz > 0.0)) break;  // breakdown: let a full solve settle it
    const double alpha = rz / curvature;
    system.x += alpha * p;
    r -= alpha * q;
    ++outcome.work;
    if (maxScaledResidual(system, r) <= tolerance) {
      outcome.converged = true;
      break;
    }
    z = precondition(r);
    const double rzNext = r.dot(z);
    p = z + (rzNext / rz) * p;
    rz = rzNext;
  }
  return outcome;
}

// Numeric refactorisation with the kept analysis, then the triangular solves.
bool fullSolve(WorkingSystem& system, SparseCholesky& factor) {
  if (!factor.factorize(system.A)) return false;
  system.x = factor.solve(system.b);
  for (int j = 0; j < system.size(); ++j)
    if (system.fixed[j]) system.x[j] = system.b[j];  // exact integers, no round-off
  return true;
}

double roundingError(double value) { return std::abs(value - std::round(value)); }

// Order key for the rounding choice: errors that differ only by round-off compare
// equal, so ties go to the lower index and an equivalent problem (the same mesh moved
// rigidly) takes the same greedy path.
double roundingKey(double value) { return std::floor(roundingError(value) * 1e6); }

// The integers to round in this step, from the still-free ones (increasing index).
std::vector<int> chooseBatch(const std::vector<int>& candidates, const Eigen::VectorXd& x,
                             const MixedIntegerOptions& options) {
  if (options.rounding == RoundingStrategy::Direct) return candidates;
  if (options.rounding == RoundingStrategy::GreedySingle) {
    int best = candidates.front();
    for (int i : candidates)
      if (roundingKey(x[i]) < roundingKey(x[best])) best = i;
    return {best};
  }
  // Multiple: the longest smallest-error prefix whose summed error stays within budget.
  // Batches are usually short, so sort only a growing prefix instead of everything.
  std::vector<std::pair<double, int>> byError;
  byError.reserve(candidates.size());
  for (int i : candidates) byError.emplace_back(roundingKey(x[i]), i);
  size_t sortedCount = std::min<size_t>(16, byError.size());
  for (;;) {
    std::partial_sort(byError.begin(), byError.begin() + std::ptrdiff_t(sortedCount), byError.end());
    std::vector<int> batch{byError.front().second};
    double summedError = roundingError(x[byError.front().second]);
    size_t k = 1;
    for (; k < sortedCount; ++k) {
      summedError += roundingError(x[byError[k].second]);
      if (summedError > options.multipleBudget) break;
      batch.push_back(byError[k].second);
    }
    if (k < sortedCount || sortedCount == byError.size()) return batch;
    sortedCount = std::min(2 * sortedCount, byError.size());
  }
}

double quadraticEnergy(const SparseMatrix& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  const Eigen::VectorXd Ax = A * x;
  return 0.5 * x.dot(Ax) - b.dot(x);
}

std::string validate(const MixedIntegerProblem& problem) {
  const Eigen::Index n = problem.b.size();
  if (problem.A.rows() != n || problem.A.cols() != n)
    return "A is " + std::to_string(problem.A.rows()) + "x" + std::to_string(problem.A.cols()) +
           " but b has " + std::to_string(n) + " entries";
  if (!problem.b.allFinite()) return "b has non-finite entries";
  for (int col = 0; col < problem.A.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(problem.A, col); it; ++it)
      if (!std::isfinite(it.value())) return "A has non-finite entries";
  return {};
}

// Relaxed solve. A factorisation that fails (semi-definite beyond round-off) retries
// with a stronger diagonal shift, up to 1e-6 relative: more would change the answer.
bool relaxedSolve(WorkingSystem& system, SparseCholesky& factor, double shift, double diagonalScale,
                  int& fullSolves) {
  double current = shift;
  while (!fullSolve(system, factor)) {
    const double next = std::max(current * 1e2, 1e-10 * diagonalScale);
    if (next > 1e-6 * diagonalScale) return false;
    addToFreeDiagonal(system, next - current);
    current = next;
  }
  ++fullSolves;
  return true;
}

}  // namespace

MixedIntegerResult solveMixedInteger(const MixedIntegerProblem& problem,
                                     const MixedIntegerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  MixedIntegerResult result;
  auto finish = [&]() -> MixedIntegerResult& {
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  };
  result.message = validate(problem);
  if (!result.message.empty()) return finish();

  try {
    const int n = int(problem.b.size());
    const ConstraintElimination elimination = eliminateConstraints(
        n, problem.constraints, problem.integerVariables, EliminationOptions{options.constraintEpsilon});
    result.droppedConstraints = elimination.droppedConstraints;
    result.inconsistentConstraints = elimination.inconsistentConstraints;
    result.integersNotGuaranteed = elimination.integersNotGuaranteed;
    result.eliminatedVariables = int(elimination.pivots.size());

    SparseMatrix reducedA;
    Eigen::VectorXd reducedB;
    reduceQuadratic(elimination, problem.A, problem.b, reducedA, reducedB);

    double maxDiagonal = 0.0;
    for (int j = 0; j < reducedA.outerSize(); ++j) maxDiagonal = std::max(maxDiagonal, reducedA.coeff(j, j));
    const double diagonalScale = maxDiagonal > 0.0 ? maxDiagonal : 1.0;
    const double shift = options.regularization * diagonalScale;
    WorkingSystem system = makeWorkingSystem(reducedA, reducedB, shift);

    SparseCholesky factor;  // one symbolic analysis for the whole run: fixing keeps the pattern
    if (system.size() > 0) {
      factor.analyze(system.A);
      if (!relaxedSolve(system, factor, shift, diagonalScale, result.fullSolves)) {
        result.message = "sparse Cholesky failed on the relaxed system (not positive definite?)";
        return finish();
      }
    }
    result.relaxedEnergy = quadraticEnergy(problem.A, problem.b, backSubstitute(elimination, system.x));

    std::vector<int> candidates = elimination.freeIntegers;
    std::vector<int> frontSeeds;
    while (!candidates.empty()) {
      frontSeeds.clear();
      for (int i : chooseBatch(candidates, system.x, options))
        fixVariable(system, i, std::round(system.x[i]), frontSeeds);
      candidates.erase(std::remove_if(candidates.begin(), candidates.end(),
                                      [&](int i) { return system.fixed[i] != 0; }),
                       candidates.end());
      ++result.roundingSteps;
      if (candidates.empty() && options.finalFullSolve) break;  // the final solve settles it

      if (options.maxGaussSeidelUpdates > 0) {
        const IterationOutcome local = gaussSeidelFront(system, frontSeeds, options.gaussSeidelTolerance,
                                                        options.maxGaussSeidelUpdates);
        result.gaussSeidelUpdates += local.work;
        if (local.converged) {
          ++result.localSolves;
          continue;
        }
      }
      if (options.maxCgIterations > 0) {
        const SparseCholesky* preconditioner =
            options.cgCholeskyPreconditioner && factor.factored() ? &factor : nullptr;
        const IterationOutcome cg =
            conjugateGradient(system, preconditioner, options.cgTolerance, options.maxCgIterations);
        result.cgIterations += int(cg.work);
        if (cg.converged) {
          ++result.cgSolves;
          continue;
        }
      }
      if (!fullSolve(system, factor)) {
        result.message = "sparse Cholesky failed after fixing integers";
        return finish();
      }
      ++result.fullSolves;
    }
    if (!elimination.freeIntegers.empty() && options.finalFullSolve) {
      if (!fullSolve(system, factor)) {
        result.message = "sparse Cholesky failed in the final solve";
        return finish();
      }
      ++result.fullSolves;
    }

    result.x = backSubstitute(elimination, system.x);
    result.energy = quadraticEnergy(problem.A, problem.b, result.x);
    result.maxConstraintResidual = maxConstraintResidual(problem.constraints, result.x);
    if (!result.x.allFinite()) {
      result.message = "solution has non-finite entries";
      return finish();
    }
    result.success = true;
    if (result.inconsistentConstraints > 0)
      result.message = std::to_string(result.inconsistentConstraints) + " inconsistent constraint(s) dropped";
    if (result.integersNotGuaranteed > 0)
      result.message += (result.message.empty() ? "" : "; ") + std::to_string(result.integersNotGuaranteed) +
                        " integer pivot(s) not guaranteed integral";
  } catch (const std::exception& error) {
    result.success = false;
    result.message = error.what();
  }
  return finish();
}

}  // namespace quadcage
