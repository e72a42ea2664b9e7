#include "solve/MixedIntegerSolver.h"

#include "solve/ConstraintElimination.h"
#include "solve/ThreadPolicy.h"
#include "solve/SparseCholesky.h"

#include <Eigen/Cholesky>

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
  std::vector<int> front;     // the Gauss-Seidel FIFO (reused: no allocation per step)
  // Which x changed since the rounding keys were last read (see RoundingQueue).
  std::vector<int> moved;
  bool allMoved = true;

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
  std::vector<int>& front = system.front;  // FIFO: [head, size) are queued
  front.clear();
  size_t head = 0;
  auto push = [&](int j) {
    if (system.fixed[j] || system.inQueue[j]) return;
    system.inQueue[j] = 1;
    front.push_back(j);
  };
  for (int j : seeds) push(j);

  IterationOutcome outcome;
  while (head < front.size() && outcome.work < maxUpdates) {
    const int j = front[head++];
    system.inQueue[j] = 0;
    const double residual = residualAt(system, j);
    if (scaledResidual(system, j, residual) <= tolerance) continue;
    const double diagonal = system.diagonal(j);
    if (diagonal <= 0.0) continue;
    system.x[j] += residual / diagonal;
    system.moved.push_back(j);
    ++outcome.work;
    for (SparseMatrix::InnerIterator it(system.A, j); it; ++it)
      if (it.row() != j && it.value() != 0.0) push(int(it.row()));
  }
  outcome.converged = head == front.size();
  for (size_t k = head; k < front.size(); ++k) system.inQueue[size_t(front[k])] = 0;
  front.clear();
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
  system.allMoved = true;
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

double roundingError(double value) { return std::abs(value - std::round(value)); }

// Order key for the rounding choice: errors that differ only by round-off compare
// equal, so ties go to the lower index and an equivalent problem (the same mesh moved
// rigidly) takes the same greedy path.
double roundingKey(double value) { return std::floor(roundingError(value) * 1e6); }

// The integers to round in this step, from the still-free ones (increasing index).
// RoundingQueue makes the same choice incrementally over many steps.
std::vector<int> chooseBatch(const std::vector<int>& candidates, const Eigen::VectorXd& x,
                             const MixedIntegerOptions& options) {
  const auto key = [&](int i) { return roundingKey(x[i]); };
  if (options.rounding == RoundingStrategy::Direct) return candidates;
  if (options.rounding == RoundingStrategy::GreedySingle) {
    int best = candidates.front();
    for (int i : candidates)
      if (key(i) < key(best)) best = i;
    return {best};
  }
  // Multiple: the longest smallest-error prefix whose summed error stays within budget.
  // Batches are usually short, so sort only a growing prefix instead of everything.
  std::vector<std::pair<double, int>> byError;
  byError.reserve(candidates.size());
  for (int i : candidates) byError.emplace_back(key(i), i);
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

// The free integers ordered as chooseBatch orders them (rounding key, then index), kept
// across rounding steps: a Gauss-Seidel step moves a small front, so re-keying the
// moved variables (O(front log n)) replaces building and partially sorting every
// candidate each step, which was O(integers) per step and most of the rounding time of
// a large field (armadillo: 7k steps over 45k integers). A min-heap with lazy deletion:
// an entry is current while its variable is a candidate and its version is the
// variable's; a re-keyed variable gets a new entry and a new version.
class RoundingQueue {
 public:
  // Every key from system.x (after a CG or full solve, or at the start); `candidates`
  // are exactly the free integers.
  void rebuild(const WorkingSystem& system, const std::vector<int>& candidates) {
    const size_t n = size_t(system.size());
    if (key_.size() != n) {
      key_.assign(n, 0.0);
      version_.assign(n, 0);
      candidate_.assign(n, 0);
    }
    heap_.clear();
    for (int i : candidates) {
      candidate_[size_t(i)] = 1;
      key_[size_t(i)] = roundingKey(system.x[i]);
      heap_.push_back({key_[size_t(i)], i, ++version_[size_t(i)]});
    }
    std::make_heap(heap_.begin(), heap_.end(), later);
    live_ = candidates.size();
  }

  // Re-keys the moved candidates (system.moved may repeat a variable).
  void update(const WorkingSystem& system, const std::vector<int>& moved) {
    for (int j : moved) {
      if (!candidate_[size_t(j)]) continue;
      const double key = roundingKey(system.x[j]);
      if (key == key_[size_t(j)]) continue;
      key_[size_t(j)] = key;
      heap_.push_back({key, j, ++version_[size_t(j)]});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
    if (heap_.size() > 4 * live_ + 1024) compact();
  }

  size_t size() const { return live_; }

  // chooseBatch's choice (GreedySingle or Multiple), taken out of the queue.
  std::vector<int> popBatch(const Eigen::VectorXd& x, const MixedIntegerOptions& options) {
    std::vector<int> batch{popCurrent().index};
    if (options.rounding == RoundingStrategy::GreedyMultiple) {
      double summedError = roundingError(x[batch.front()]);
      while (batch.size() < live_) {
        const Entry next = popCurrent();
        summedError += roundingError(x[next.index]);
        if (summedError > options.multipleBudget) {
          heap_.push_back(next);
          std::push_heap(heap_.begin(), heap_.end(), later);
          break;
        }
        batch.push_back(next.index);
      }
    }
    for (int i : batch) candidate_[size_t(i)] = 0;
    live_ -= batch.size();
    return batch;
  }

 private:
  struct Entry {
    double key;
    int index;
    unsigned version;
  };
  // Heap order: the smallest (key, index) on top.
  static bool later(const Entry& a, const Entry& b) {
    return a.key != b.key ? a.key > b.key : a.index > b.index;
  }
  bool current(const Entry& e) const {
    return candidate_[size_t(e.index)] && version_[size_t(e.index)] == e.version;
  }
  // The smallest current entry, removed; the caller ensures one exists.
  Entry popCurrent() {
    for (;;) {
      std::pop_heap(heap_.begin(), heap_.end(), later);
      const Entry top = heap_.back();
      heap_.pop_back();
      if (current(top)) return top;
    }
  }
  void compact() {
    heap_.erase(std::remove_if(heap_.begin(), heap_.end(), [&](const Entry& e) { return !current(e); }),
                heap_.end());
    std::make_heap(heap_.begin(), heap_.end(), later);
  }

  std::vector<double> key_;
  std::vector<unsigned> version_;
  std::vector<char> candidate_;
  std::vector<Entry> heap_;
  size_t live_ = 0;
};

double quadraticEnergy(const SparseMatrix& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x) {
  const Eigen::VectorXd Ax = A * x;
  return 0.5 * x.dot(Ax) - b.dot(x);
}

std::string validate(const SparseMatrix& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = b.size();
  if (A.rows() != n || A.cols() != n)
    return "A is " + std::to_string(A.rows()) + "x" + std::to_string(A.cols()) + " but b has " +
           std::to_string(n) + " entries";
  if (!b.allFinite()) return "b has non-finite entries";
  for (int col = 0; col < A.outerSize(); ++col)
    for (SparseMatrix::InnerIterator it(A, col); it; ++it)
      if (!std::isfinite(it.value())) return "A has non-finite entries";
  return {};
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Numeric refactorisation with the kept analysis, then the triangular solves.
bool fullSolve(WorkingSystem& system, SparseCholesky& factor, MixedIntegerResult& result) {
  const auto start = Clock::now();
  const bool factored = factor.factorize(system.A);
  system.allMoved = true;
  if (factored) {
    system.x = factor.solve(system.b);
    for (int j = 0; j < system.size(); ++j)
      if (system.fixed[j]) system.x[j] = system.b[j];  // exact integers, no round-off
    ++result.fullSolves;
  }
  result.secondsFactorization += since(start);
  return factored;
}

// A factorisation that fails (semi-definite beyond round-off) retries with a stronger
// diagonal shift, up to 1e-6 relative: more would change the answer.
bool shiftedFullSolve(WorkingSystem& system, SparseCholesky& factor, double shift, double diagonalScale,
                      MixedIntegerResult& result) {
  double current = shift;
  while (!fullSolve(system, factor, result)) {
    const double next = std::max(current * 1e2, 1e-10 * diagonalScale);
    if (next > 1e-6 * diagonalScale) return false;
    addToFreeDiagonal(system, next - current);
    current = next;
  }
  return true;
}

// Greedy rounding with CoMISo's local updates (Gauss-Seidel front, PCG, full solve).
bool roundLocal(WorkingSystem& system, SparseCholesky& factor, std::vector<int> candidates,
                const MixedIntegerOptions& options, MixedIntegerResult& result) {
  const bool anyIntegers = !candidates.empty();
  std::vector<int> frontSeeds;
  // Direct rounds everything at once; the queue orders candidates with ties to the
  // lower index, which is chooseBatch's order when the candidates are increasing.
  const bool queued = options.incrementalCandidates && options.rounding != RoundingStrategy::Direct &&
                      std::is_sorted(candidates.begin(), candidates.end());
  RoundingQueue queue;
  size_t remaining = candidates.size();
  system.allMoved = true;
  while (remaining > 0) {
    frontSeeds.clear();
    std::vector<int> batch;
    if (queued) {
      if (system.allMoved) {
        candidates.erase(
            std::remove_if(candidates.begin(), candidates.end(), [&](int i) { return system.fixed[i] != 0; }),
            candidates.end());
        queue.rebuild(system, candidates);
      } else {
        queue.update(system, system.moved);
      }
      batch = queue.popBatch(system.x, options);
    } else {
      batch = chooseBatch(candidates, system.x, options);
    }
    system.moved.clear();
    system.allMoved = false;
    for (int i : batch) fixVariable(system, i, std::round(system.x[i]), frontSeeds);
    if (!queued)
      candidates.erase(
          std::remove_if(candidates.begin(), candidates.end(), [&](int i) { return system.fixed[i] != 0; }),
          candidates.end());
    remaining -= batch.size();
    ++result.roundingSteps;
    const bool done = remaining == 0;
    if (done && options.finalFullSolve) break;  // the final solve settles it

    if (options.maxGaussSeidelUpdates > 0) {
      const IterationOutcome local =
          gaussSeidelFront(system, frontSeeds, options.gaussSeidelTolerance, options.maxGaussSeidelUpdates);
      result.gaussSeidelUpdates += local.work;
      if (local.converged) {
        ++result.localSolves;
        continue;
      }
    }
    if (options.maxCgIterations > 0) {
      const SparseCholesky* preconditioner =
          options.cgCholeskyPreconditioner && factor.factored() ? &factor : nullptr;
      const IterationOutcome cg = conjugateGradient(system, preconditioner, options.cgTolerance, options.maxCgIterations);
      result.cgIterations += int(cg.work);
      if (cg.converged) {
        ++result.cgSolves;
        continue;
      }
    }
    if (!fullSolve(system, factor, result)) {
      result.message = "sparse Cholesky failed after fixing integers";
      return false;
    }
  }
  if (anyIntegers && options.finalFullSolve && !fullSolve(system, factor, result)) {
    result.message = "sparse Cholesky failed in the final solve";
    return false;
  }
  return true;
}

// The relaxed integers' Gaussian (IntegerUpdate::IntegerBlock): H = (A^-1)_II and its
// LDLT. `factor` holds the relaxed factorisation of the m x m working system.
struct IntegerGaussian {
  Eigen::MatrixXd H;
  Eigen::LDLT<Eigen::MatrixXd> ldlt;
};

IntegerGaussian integerGaussian(const SparseCholesky& factor, const std::vector<int>& integers, int m) {
  const int k = int(integers.size());
  IntegerGaussian g;
  if (!factor.inverseOfTrailing(integers, g.H)) {  // else one solve per integer, in blocks
    g.H.resize(k, k);
    constexpr int kBlockColumns = 64;
    Eigen::MatrixXd rhs;
    for (int c0 = 0; c0 < k; c0 += kBlockColumns) {
      const int columns = std::min(kBlockColumns, k - c0);
      rhs.setZero(m, columns);
      for (int c = 0; c < columns; ++c) rhs(integers[size_t(c0 + c)], c) = 1.0;
      const Eigen::MatrixXd solution = factor.solve(rhs);
      for (int c = 0; c < columns; ++c)
        for (int r = 0; r < k; ++r) g.H(r, c0 + c) = solution(integers[size_t(r)], c);
    }
  }
  g.H = (0.5 * (g.H + g.H.transpose())).eval();
  g.ldlt.compute(g.H);
  return g;
}

// The free integers of the working elimination as an integral affine function of the
// free integers of an elimination with more rows (rows on integers only, see
// MixedIntegerSolver::appendConstraints): y_I = M w + m, w the outer free integers.
struct IntegerCoupling {
  std::vector<int> outerIntegers;  // y indices in the outer elimination: the rounding's candidates
  int outerSize = 0;               // the outer elimination's number of free variables
  Eigen::MatrixXd M;               // k x k_outer, integral
  Eigen::VectorXd m;               // k, integral
};

// The relaxed optimum under the coupling, in the outer integers: the integers' marginal
// energy is 1/2 (y_I - x_I)^T H^-1 (y_I - x_I), so with y_I = M w + m the covariance of w
// is P^-1, P = M^T H^-1 M, and its mean P^-1 M^T H^-1 (x_I - m). Exactly the integer block
// of the outer elimination's own relaxed solve (its A_r^-1 restricted to w), without
// factorising that system.
struct CoupledGaussian {
  Eigen::MatrixXd H;
  Eigen::VectorXd mean;
  bool valid = false;
};

CoupledGaussian coupledGaussian(const IntegerGaussian& g, const IntegerCoupling& coupling, const Eigen::VectorXd& relaxedI) {
  CoupledGaussian c;
  const Eigen::MatrixXd HinvM = g.ldlt.solve(coupling.M);
  const Eigen::MatrixXd P = coupling.M.transpose() * HinvM;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(0.5 * (P + P.transpose()));
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return c;
  const int k = int(P.rows());
  c.H = ldlt.solve(Eigen::MatrixXd::Identity(k, k));
  c.H = (0.5 * (c.H + c.H.transpose())).eval();
  c.mean = ldlt.solve(HinvM.transpose() * (relaxedI - coupling.m));
  c.valid = c.H.allFinite() && c.mean.allFinite();
  return c;
}

// The working solution with the integers at zI and the continuous part re-solved: the
// KKT system of "y_I = zI" on the relaxed factor, y = y0 + A^-1 E_I H^-1 (zI - y0_I).
Eigen::VectorXd withIntegersAt(const SparseCholesky& factor, const IntegerGaussian& g, const std::vector<int>& integers,
                               const Eigen::VectorXd& relaxed, const Eigen::VectorXd& zI) {
  Eigen::VectorXd delta(zI.size());
  for (Eigen::Index r = 0; r < zI.size(); ++r) delta[r] = zI[r] - relaxed[integers[size_t(r)]];
  const Eigen::VectorXd mu = g.ldlt.solve(delta);
  Eigen::VectorXd spread = Eigen::VectorXd::Zero(relaxed.size());
  for (Eigen::Index r = 0; r < zI.size(); ++r) spread[integers[size_t(r)]] = mu[r];
  return relaxed + factor.solve(spread);
}

// Greedy rounding with exact updates of a Gaussian (covariance H, mean xs; slot r is
// variable ids[r] of an index space of idSpace, which orders the choice as in a full
// re-solve after every batch). Fixing slot i at z conditions the rest:
// xs += (z - xs_i) H_:i / H_ii and H -= H_:i H_i: / H_ii. Fixed slots move to the back of
// H, so the updates work on the leading free block only. Returns the integers per slot.
Eigen::VectorXd greedyConditioned(Eigen::MatrixXd H, Eigen::VectorXd xs, const std::vector<int>& ids, int idSpace,
                                  const MixedIntegerOptions& options, MixedIntegerResult& result) {
  const int k = int(ids.size());
  Eigen::VectorXd values = Eigen::VectorXd::Zero(idSpace);
  std::vector<int> slotOf(size_t(idSpace), -1), atSlot(ids);
  for (int r = 0; r < k; ++r) {
    values[ids[size_t(r)]] = xs[r];
    slotOf[size_t(ids[size_t(r)])] = r;
  }
  auto swapSlots = [&](int a, int b) {
    if (a == b) return;
    H.row(a).swap(H.row(b));
    H.col(a).swap(H.col(b));
    std::swap(xs[a], xs[b]);
    std::swap(atSlot[size_t(a)], atSlot[size_t(b)]);
    slotOf[size_t(atSlot[size_t(a)])] = a;
    slotOf[size_t(atSlot[size_t(b)])] = b;
  };
  int active = k;  // slots [0, active) are still free
  std::vector<int> candidates = ids;
  std::vector<char> done(size_t(idSpace), 0);
  std::vector<std::pair<int, double>> batch;
  Eigen::VectorXd column;
  while (!candidates.empty()) {
    batch.clear();
    for (int i : chooseBatch(candidates, values, options)) batch.emplace_back(i, std::round(values[i]));
    for (const auto& [i, z] : batch) {
      const int slot = slotOf[size_t(i)];
      const double h = H(slot, slot);
      if (h > 0.0) {
        column = H.col(slot).head(active);
        xs.head(active) += ((z - xs[slot]) / h) * column;
        H.topLeftCorner(active, active).noalias() -= (column / h) * column.transpose();
      }
      xs[slot] = z;
      swapSlots(slot, active - 1);
      --active;
      done[size_t(i)] = 1;
    }
    for (int r = 0; r < k; ++r) values[atSlot[size_t(r)]] = xs[r];
    candidates.erase(std::remove_if(candidates.begin(), candidates.end(), [&](int i) { return done[size_t(i)] != 0; }),
                     candidates.end());
    ++result.roundingSteps;
  }
  Eigen::VectorXd z(k);
  for (int r = 0; r < k; ++r) z[r] = values[ids[size_t(r)]];
  return z;
}

// Greedy rounding through the integer block (IntegerUpdate::IntegerBlock): every step
// sees exactly re-solved values. With a coupling, the candidates are its outer integers
// and the Gaussian is the coupled one. Then the continuous part for the chosen integers
// on the relaxed factor, polished by PCG on the system with the integers fixed (a full
// solve if it does not converge). `factor` holds the relaxed factorisation of system.A.
bool roundIntegerBlock(WorkingSystem& system, SparseCholesky& factor, const std::vector<int>& integers,
                       const IntegerGaussian& gauss, const IntegerCoupling* coupling, const CoupledGaussian* coupled,
                       const MixedIntegerOptions& options, MixedIntegerResult& result) {
  const int k = int(integers.size());
  const int m = system.size();
  result.integerBlock = true;
  const Eigen::VectorXd relaxed = system.x;
  Eigen::VectorXd relaxedI(k);
  for (int r = 0; r < k; ++r) relaxedI[r] = relaxed[integers[size_t(r)]];
  Eigen::VectorXd zI;
  if (coupling) {
    const Eigen::VectorXd w = greedyConditioned(coupled->H, coupled->mean, coupling->outerIntegers, coupling->outerSize,
                                                options, result);
    zI = coupling->M * w + coupling->m;  // integral entries: exact
  } else {
    zI = greedyConditioned(gauss.H, relaxedI, integers, m, options, result);
  }
  const auto correctionStart = Clock::now();
  const Eigen::VectorXd corrected = withIntegersAt(factor, gauss, integers, relaxed, zI);
  result.secondsIntegerBlock += since(correctionStart);
  std::vector<int> seeds;
  for (int r = 0; r < k; ++r) fixVariable(system, integers[size_t(r)], zI[r], seeds);
  for (int j = 0; j < m; ++j)
    if (!system.fixed[j]) system.x[j] = corrected[j];
  if (corrected.allFinite()) {
    if (!options.finalFullSolve) return true;
    const IterationOutcome cg = conjugateGradient(system, &factor, options.settleTolerance, 50);
    result.cgIterations += int(cg.work);
    if (cg.converged) return true;
  }
  if (!fullSolve(system, factor, result)) {
    result.message = "sparse Cholesky failed in the final solve";
    return false;
  }
  return true;
}

// ---------------------------------------------------------------------------------------
// out[r] = sum of coefficient[k] * in[column[k]] over k in [start[r], start[r + 1]).
struct LinearMap {
  std::vector<size_t> start{0};
  std::vector<int> column;
  std::vector<double> coefficient;

  size_t rows() const { return start.size() - 1; }
  void apply(const double* in, double* out) const {
    for (size_t r = 0; r + 1 < start.size(); ++r) {
      double sum = 0.0;
      for (size_t k = start[r]; k < start[r + 1]; ++k) sum += coefficient[k] * in[column[k]];
      out[r] = sum;
    }
  }
};

// The reduction A -> T^T A T, T^T (b - A t0) as a linear map of A's stored values, for
// repeated solves with one pattern, in two stages as the sparse products do it:
// P = A T, then the lower triangle of T^T P (the upper one is copied from it, so the
// working matrix is exactly symmetric). Expanding T^T A T in one go would cost
// |T_i| |T_j| per entry of A, which is large where seam translations depend on many
// singularities (each seam instance's row of T carries its translation's expression).
struct ReductionMap {
  std::vector<int> outer, inner;  // the compressed pattern of A this map is for
  WorkingSystem pattern;          // the working system with zero values
  LinearMap toProduct;            // values of P = A T (column-major) <- values of A
  LinearMap toLower;              // lower triangle of T^T P, column by column <- values of P
  std::vector<Eigen::Index> lowerPosition;  // lower entry -> position in the working matrix
  std::vector<std::pair<Eigen::Index, Eigen::Index>> mirrors;  // (upper, lower) positions
  Eigen::SparseMatrix<double, Eigen::RowMajor> shiftMap;  // T^T A t0 <- values of A
  SparseMatrix transposedT;

  bool matches(const SparseMatrix& A) const {
    return A.isCompressed() && A.outerSize() + 1 == Eigen::Index(outer.size()) &&
           A.nonZeros() == Eigen::Index(inner.size()) &&
           std::equal(outer.begin(), outer.end(), A.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), A.innerIndexPtr());
  }
};

ReductionMap buildReductionMap(const ConstraintElimination& elimination, const SparseMatrix& A) {
  ReductionMap map;
  map.outer.assign(A.outerIndexPtr(), A.outerIndexPtr() + A.outerSize() + 1);
  map.inner.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  const int n = int(A.rows());
  const int m = int(elimination.freeToOriginal.size());
  const SparseMatrix& T = elimination.T;  // n x m, column-major
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rowsOfT = T;
  using RowIterator = Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator;
  const int* aOuter = A.outerIndexPtr();
  const int* aInner = A.innerIndexPtr();

  // Stage 1: P = A T, column q of P = sum_j A(:, j) T(j, q). A P entry (i, q) collects
  // one term per A entry (i, j) with T(j, q) != 0, never two for the same A entry.
  std::vector<int> pOuter(size_t(m) + 1, 0), pInner;
  std::vector<int> slot(size_t(n), -1);  // row -> P entry within the current column
  std::vector<int> here;
  std::vector<size_t> cursor;
  {  // Reserve the bounds (untouched reserved pages cost nothing; regrowing would).
    const int* tOuter = rowsOfT.outerIndexPtr();
    size_t terms = 0;
    for (int j = 0; j < n; ++j) terms += size_t(aOuter[j + 1] - aOuter[j]) * size_t(tOuter[j + 1] - tOuter[j]);
    map.toProduct.column.reserve(terms);
    map.toProduct.coefficient.reserve(terms);
    map.toProduct.start.reserve(terms + 1);
    pInner.reserve(terms);
  }
  for (int q = 0; q < m; ++q) {
    here.clear();
    for (SparseMatrix::InnerIterator t(T, q); t; ++t)
      for (int a = aOuter[t.row()]; a < aOuter[t.row() + 1]; ++a)
        if (slot[size_t(aInner[a])]++ < 0) {  // -1 -> 0 on first sight, then counts terms
          here.push_back(aInner[a]);
        }
    std::sort(here.begin(), here.end());
    const size_t base = pInner.size();
    cursor.resize(here.size());
    for (size_t k = 0; k < here.size(); ++k) {
      const int i = here[k];
      const size_t terms = size_t(slot[size_t(i)]) + 1;
      pInner.push_back(i);
      cursor[k] = map.toProduct.start.back();
      map.toProduct.start.push_back(map.toProduct.start.back() + terms);
      slot[size_t(i)] = int(base + k);
    }
    map.toProduct.column.resize(map.toProduct.start.back());
    map.toProduct.coefficient.resize(map.toProduct.start.back());
    for (SparseMatrix::InnerIterator t(T, q); t; ++t)
      for (int a = aOuter[t.row()]; a < aOuter[t.row() + 1]; ++a) {
        const size_t entry = size_t(slot[size_t(aInner[a])]);
        size_t& next = cursor[entry - base];
        map.toProduct.column[next] = a;
        map.toProduct.coefficient[next] = t.value();
        ++next;
      }
    for (int i : here) slot[size_t(i)] = -1;
    pOuter[size_t(q) + 1] = int(pInner.size());
  }

  // Stage 2: the lower triangle of T^T P, entry (p, q) = sum_i T(i, p) P(i, q), p >= q;
  // again one term per P entry at most.
  std::vector<int> lowerOuter(size_t(m) + 1, 0), lowerInner;
  std::vector<int> freeSlot(size_t(m), -1);
  {
    size_t terms = 0;
    for (int i : pInner) terms += size_t(rowsOfT.outerIndexPtr()[i + 1] - rowsOfT.outerIndexPtr()[i]);
    map.toLower.column.reserve(terms);
    map.toLower.coefficient.reserve(terms);
    map.toLower.start.reserve(terms + size_t(m) + 1);
    lowerInner.reserve(terms + size_t(m));
  }
  for (int q = 0; q < m; ++q) {
    here.clear();
    auto see = [&](int p) {
      if (freeSlot[size_t(p)]++ < 0) here.push_back(p);
    };
    for (int k = pOuter[size_t(q)]; k < pOuter[size_t(q) + 1]; ++k)
      for (RowIterator t(rowsOfT, pInner[size_t(k)]); t; ++t)
        if (t.col() >= q) see(int(t.col()));
    if (freeSlot[size_t(q)] < 0) here.push_back(q);  // every diagonal is explicit, maybe with no terms
    std::sort(here.begin(), here.end());
    const size_t base = lowerInner.size();
    cursor.resize(here.size());
    for (size_t k = 0; k < here.size(); ++k) {
      const int p = here[k];
      const size_t terms = size_t(freeSlot[size_t(p)] + 1);
      lowerInner.push_back(p);
      cursor[k] = map.toLower.start.back();
      map.toLower.start.push_back(map.toLower.start.back() + terms);
      freeSlot[size_t(p)] = int(base + k);
    }
    map.toLower.column.resize(map.toLower.start.back());
    map.toLower.coefficient.resize(map.toLower.start.back());
    for (int k = pOuter[size_t(q)]; k < pOuter[size_t(q) + 1]; ++k)
      for (RowIterator t(rowsOfT, pInner[size_t(k)]); t; ++t)
        if (t.col() >= q) {
          size_t& next = cursor[size_t(freeSlot[size_t(t.col())]) - base];
          map.toLower.column[next] = k;
          map.toLower.coefficient[next] = t.value();
          ++next;
        }
    for (int p : here) freeSlot[size_t(p)] = -1;
    lowerOuter[size_t(q) + 1] = int(lowerInner.size());
  }

  // The working pattern: the lower triangle and its mirror image (values zero). Column q
  // holds the mirrored entries (rows < q, in increasing order as they are generated)
  // and then its lower entries.
  std::vector<int> upperCount(size_t(m), 0);
  for (int q = 0; q < m; ++q)
    for (int k = lowerOuter[size_t(q)]; k < lowerOuter[size_t(q) + 1]; ++k)
      if (lowerInner[size_t(k)] != q) ++upperCount[size_t(lowerInner[size_t(k)])];
  WorkingSystem& system = map.pattern;
  const Eigen::Index entries = Eigen::Index(2 * lowerInner.size()) - m;
  system.A.resize(m, m);
  system.A.resizeNonZeros(entries);
  int* outer = system.A.outerIndexPtr();
  int* inner = system.A.innerIndexPtr();
  outer[0] = 0;
  for (int q = 0; q < m; ++q)
    outer[q + 1] = outer[q] + upperCount[size_t(q)] + (lowerOuter[size_t(q) + 1] - lowerOuter[size_t(q)]);
  std::vector<int> upperCursor(outer, outer + m);
  map.lowerPosition.resize(lowerInner.size());
  map.mirrors.reserve(lowerInner.size() - size_t(m));
  for (int q = 0; q < m; ++q)
    for (int k = lowerOuter[size_t(q)]; k < lowerOuter[size_t(q) + 1]; ++k) {
      const int p = lowerInner[size_t(k)];
      const Eigen::Index at = outer[q] + upperCount[size_t(q)] + (k - lowerOuter[size_t(q)]);
      map.lowerPosition[size_t(k)] = at;
      inner[at] = p;
      if (p != q) {
        const int mirror = upperCursor[size_t(p)]++;
        inner[mirror] = q;
        map.mirrors.emplace_back(mirror, at);
      }
    }
  std::fill(system.A.valuePtr(), system.A.valuePtr() + entries, 0.0);
  system.b = Eigen::VectorXd::Zero(m);
  system.x = Eigen::VectorXd::Zero(m);
  system.fixed.assign(size_t(m), 0);
  system.inQueue.assign(size_t(m), 0);
  system.diagonalPosition.resize(size_t(m));
  for (int j = 0; j < m; ++j) system.diagonalPosition[size_t(j)] = map.lowerPosition[size_t(lowerOuter[size_t(j)])];
  // T^T A t0 = T^T (A t0): entry p gets T(i, p) A(i, j) t0_j.
  std::vector<Eigen::Triplet<double>> shiftTriplets;
  for (int j = 0; j < n; ++j) {
    if (elimination.t0[j] == 0.0) continue;
    for (int a = aOuter[j]; a < aOuter[j + 1]; ++a)
      for (RowIterator t(rowsOfT, aInner[a]); t; ++t)
        shiftTriplets.emplace_back(int(t.col()), a, t.value() * elimination.t0[j]);
  }
  map.shiftMap.resize(m, A.nonZeros());
  map.shiftMap.setFromTriplets(shiftTriplets.begin(), shiftTriplets.end());
  map.transposedT = T.transpose();
  return map;
}

// The working system for A, b through the map (its pattern equals the map's), written
// into `system` (which has the map's pattern, or none yet): every value is rewritten.
void mappedWorkingSystem(const ReductionMap& map, const SparseMatrix& A, const Eigen::VectorXd& b,
                         double regularization, double& shift, double& diagonalScale, WorkingSystem& system,
                         std::vector<double>& product, std::vector<double>& lower) {
  if (system.A.nonZeros() != map.pattern.A.nonZeros() || system.size() != map.pattern.size()) {
    system = map.pattern;
  } else {
    std::fill(system.fixed.begin(), system.fixed.end(), 0);
    system.x.setZero();
  }
  const Eigen::Map<const Eigen::VectorXd> values(A.valuePtr(), A.nonZeros());
  product.resize(map.toProduct.rows());
  lower.resize(map.toLower.rows());
  map.toProduct.apply(A.valuePtr(), product.data());
  map.toLower.apply(product.data(), lower.data());
  double* out = system.A.valuePtr();
  for (size_t k = 0; k < lower.size(); ++k) out[map.lowerPosition[k]] = lower[k];
  for (const auto& [upper, low] : map.mirrors) out[upper] = out[low];
  system.b = map.transposedT * b;
  if (map.shiftMap.nonZeros() > 0) system.b -= map.shiftMap * values;
  double maxDiagonal = 0.0;
  for (int j = 0; j < system.size(); ++j) maxDiagonal = std::max(maxDiagonal, system.diagonal(j));
  diagonalScale = maxDiagonal > 0.0 ? maxDiagonal : 1.0;
  shift = regularization * diagonalScale;
  for (int j = 0; j < system.size(); ++j) out[system.diagonalPosition[j]] += shift;
}

// Back substitution, energy, residuals and warnings into result.
void finishResult(const ConstraintElimination& elimination, const Eigen::VectorXd& freeValues,
                  const std::vector<LinearConstraint>& constraints, const SparseMatrix& A, const Eigen::VectorXd& b,
                  MixedIntegerResult& result) {
  result.x = backSubstitute(elimination, freeValues);
  result.energy = quadraticEnergy(A, b, result.x);
  result.maxConstraintResidual = maxConstraintResidual(constraints, result.x);
  if (!result.x.allFinite()) {
    result.message = "solution has non-finite entries";
    return;
  }
  result.success = true;
  if (result.inconsistentConstraints > 0)
    result.message = std::to_string(result.inconsistentConstraints) + " inconsistent constraint(s) dropped";
  if (result.integersNotGuaranteed > 0)
    result.message += (result.message.empty() ? "" : "; ") + std::to_string(result.integersNotGuaranteed) +
                      " integer pivot(s) not guaranteed integral";
}

void copyEliminationCounts(const ConstraintElimination& elimination, MixedIntegerResult& result) {
  result.droppedConstraints = elimination.droppedConstraints;
  result.inconsistentConstraints = elimination.inconsistentConstraints;
  result.integersNotGuaranteed = elimination.integersNotGuaranteed;
  result.eliminatedVariables = int(elimination.pivots.size());
  result.freeIntegers = int(elimination.freeIntegers.size());
}

bool useIntegerBlock(const ConstraintElimination& elimination, const MixedIntegerOptions& options) {
  return options.update == IntegerUpdate::IntegerBlock && !elimination.freeIntegers.empty() &&
         int(elimination.freeIntegers.size()) <= options.integerBlockLimit;
}

// The variables the analysis should order last: the free integers with IntegerBlock
// (the factor's trailing block then gives (A^-1)_II), none otherwise.
std::vector<int> blockIntegers(const ConstraintElimination& elimination, const MixedIntegerOptions& options) {
  return useIntegerBlock(elimination, options) ? elimination.freeIntegers : std::vector<int>{};
}

// The system a relaxed factorisation was computed for: a following solve of the same
// system starts from it (fullSolves: the count right after it, so that a later
// refactorisation shows).
struct RelaxedSnapshot {
  std::vector<double> values;
  Eigen::VectorXd b, x;
  int fullSolves = 0;
};

// Relaxed solve, rounding, back substitution. `factor` has analysed system.A's pattern.
// With a coupling (rows appended on integers), the relaxed optimum and the rounding are
// those of the coupled problem, on this factor.
void roundAndFinish(const ConstraintElimination& elimination, WorkingSystem& system, SparseCholesky& factor,
                    double shift, double diagonalScale, const std::vector<LinearConstraint>& constraints,
                    const SparseMatrix& A, const Eigen::VectorXd& b, const MixedIntegerOptions& options,
                    MixedIntegerResult& result, bool relaxedOnly = false,
                    const Eigen::VectorXd* knownRelaxed = nullptr, const IntegerCoupling* coupling = nullptr,
                    RelaxedSnapshot* snapshot = nullptr) {
  if (knownRelaxed) {
    system.x = *knownRelaxed;  // `factor` already holds this system's factorisation
  } else if (system.size() > 0 && !shiftedFullSolve(system, factor, shift, diagonalScale, result)) {
    result.message = "sparse Cholesky failed on the relaxed system (not positive definite?)";
    return;
  }
  if (snapshot) {
    snapshot->values.assign(system.A.valuePtr(), system.A.valuePtr() + system.A.nonZeros());
    snapshot->b = system.b;
    snapshot->x = system.x;
    snapshot->fullSolves = result.fullSolves;
  }
  const std::vector<int>& integers = elimination.freeIntegers;
  const bool block = useIntegerBlock(elimination, options);
  IntegerGaussian gauss;
  CoupledGaussian coupled;
  Eigen::VectorXd relaxedY = system.x;
  if (block && !(relaxedOnly && !coupling)) {
    const auto blockStart = Clock::now();
    gauss = integerGaussian(factor, integers, system.size());
    if (coupling) {
      Eigen::VectorXd relaxedI(integers.size());
      for (size_t r = 0; r < integers.size(); ++r) relaxedI[Eigen::Index(r)] = system.x[integers[r]];
      coupled = coupledGaussian(gauss, *coupling, relaxedI);
      if (!coupled.valid) {
        result.message = "the appended rows make the integer block singular";
        return;
      }
      relaxedY = withIntegersAt(factor, gauss, integers, system.x, coupling->M * coupled.mean + coupling->m);
    }
    result.secondsIntegerBlock += since(blockStart);
  } else if (coupling) {
    result.message = "appended rows need the integer block";
    return;
  }
  result.relaxedX = backSubstitute(elimination, relaxedY);
  result.relaxedEnergy = quadraticEnergy(A, b, result.relaxedX);
  if (relaxedOnly) {
    finishResult(elimination, relaxedY, constraints, A, b, result);
    return;
  }
  const auto roundingStart = Clock::now();
  const double factorizationBefore = result.secondsFactorization, blockBefore = result.secondsIntegerBlock;
  const bool rounded = block ? roundIntegerBlock(system, factor, integers, gauss, coupling, &coupled, options, result)
                             : roundLocal(system, factor, integers, options, result);
  result.secondsRounding = since(roundingStart) - (result.secondsFactorization - factorizationBefore) -
                           (result.secondsIntegerBlock - blockBefore);
  if (rounded) finishResult(elimination, system.x, constraints, A, b, result);
}

// The coupling of `inner`'s free integers to the free integers of `outer` (the
// elimination of inner's rows plus `appended`), or false when the appended rows do not
// fit it: they must involve inner's free integers only (through its T), and every free
// integer of inner must be an integral combination of outer's free integers (no
// continuous variable, no auxiliary). Then the outer problem is the inner one restricted
// to y_I = M w + m, and a solve on inner's factor is the outer solve.
bool coupleIntegers(const ConstraintElimination& inner, const std::vector<LinearConstraint>& appended,
                    const ConstraintElimination& outer, IntegerCoupling& coupling) {
  const int n = inner.variableCount;
  std::vector<int> innerSlot(inner.freeToOriginal.size(), -1);
  for (size_t r = 0; r < inner.freeIntegers.size(); ++r) {
    if (inner.freeToOriginal[size_t(inner.freeIntegers[r])] >= n) return false;
    innerSlot[size_t(inner.freeIntegers[r])] = int(r);
  }
  using RowMajor = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  const RowMajor innerRows = inner.T;
  for (const LinearConstraint& row : appended)
    for (const auto& [variable, coefficient] : row.terms) {
      if (variable < 0 || variable >= n) return false;
      for (RowMajor::InnerIterator it(innerRows, variable); it; ++it)
        if (it.value() != 0.0 && innerSlot[size_t(it.col())] < 0) return false;
    }
  std::vector<int> outerSlot(outer.freeToOriginal.size(), -1);
  for (size_t s = 0; s < outer.freeIntegers.size(); ++s) outerSlot[size_t(outer.freeIntegers[s])] = int(s);
  const RowMajor outerRows = outer.T;
  auto integral = [](double v) { return std::abs(v - std::round(v)) <= 1e-12 * std::max(1.0, std::abs(v)); };
  const int k = int(inner.freeIntegers.size()), kOuter = int(outer.freeIntegers.size());
  coupling.M = Eigen::MatrixXd::Zero(k, kOuter);
  coupling.m = Eigen::VectorXd::Zero(k);
  for (int r = 0; r < k; ++r) {
    const int original = inner.freeToOriginal[size_t(inner.freeIntegers[size_t(r)])];
    if (!integral(outer.t0[original])) return false;
    coupling.m[r] = std::round(outer.t0[original]);
    for (RowMajor::InnerIterator it(outerRows, original); it; ++it) {
      if (it.value() == 0.0) continue;
      const int s = outerSlot[size_t(it.col())];
      if (s < 0 || !integral(it.value())) return false;
      coupling.M(r, s) = std::round(it.value());
    }
  }
  coupling.outerIntegers = outer.freeIntegers;
  coupling.outerSize = int(outer.freeToOriginal.size());
  return true;
}

}  // namespace

MixedIntegerResult solveMixedInteger(const MixedIntegerProblem& problem, const MixedIntegerOptions& options) {
  applyDenseThreadPolicy();
  const auto start = Clock::now();
  MixedIntegerResult result;
  result.message = validate(problem.A, problem.b);
  if (result.message.empty()) {
    try {
      const int n = int(problem.b.size());
      const ConstraintElimination elimination = eliminateConstraints(
          n, problem.constraints, problem.integerVariables, EliminationOptions{options.constraintEpsilon});
      copyEliminationCounts(elimination, result);
      result.secondsElimination = since(start);

      const auto reductionStart = Clock::now();
      SparseMatrix reducedA;
      Eigen::VectorXd reducedB;
      reduceQuadratic(elimination, problem.A, problem.b, reducedA, reducedB);
      double maxDiagonal = 0.0;
      for (int j = 0; j < reducedA.outerSize(); ++j) maxDiagonal = std::max(maxDiagonal, reducedA.coeff(j, j));
      const double diagonalScale = maxDiagonal > 0.0 ? maxDiagonal : 1.0;
      const double shift = options.regularization * diagonalScale;
      WorkingSystem system = makeWorkingSystem(reducedA, reducedB, shift);
      result.secondsReduction = since(reductionStart);

      SparseCholesky factor;  // one symbolic analysis for the whole run: fixing keeps the pattern
      factor.setSimplicial(options.simplicialFactor);
      factor.setWideSupernodes(options.wideSupernodes);
      factor.setExactlySymmetric(true);  // reduceQuadratic's (A + A^T) / 2; fixing zeroes both triangles
      if (system.size() > 0) {
        const auto analysisStart = Clock::now();
        factor.analyze(system.A, blockIntegers(elimination, options));
        result.secondsAnalysis = since(analysisStart);
      }
      roundAndFinish(elimination, system, factor, shift, diagonalScale, problem.constraints, problem.A, problem.b,
                     options, result);
    } catch (const std::exception& error) {
      result.success = false;
      result.message = error.what();
    }
  }
  result.seconds = since(start);
  return result;
}

// ---------------------------------------------------------------------------------------
struct MixedIntegerSolver::Impl {
  int variableCount = 0;
  std::vector<LinearConstraint> constraints;
  std::vector<int> integerVariables;
  MixedIntegerOptions options;
  // The elimination the reduction map, the analysis and the factor are for: of the first
  // baseCount constraints. Rows appended after them on integers only are carried by
  // `outer` (the elimination of all rows) through `coupling`.
  ConstraintElimination elimination;
  size_t baseCount = 0;
  bool coupled = false;
  ConstraintElimination outer;
  IntegerCoupling coupling;
  std::string eliminationError;  // the elimination threw: every solve reports it
  double secondsElimination = 0.0;
  bool eliminationReported = false;
  ReductionMap map;
  bool haveMap = false;
  SparseCholesky factor;  // analysed for map.pattern when haveMap
  bool analysedWithBlock = false;  // the analysis put the free integers last
  WorkingSystem work;              // the last working system, reused for its pattern
  // The factor holds the relaxed factorisation of `relaxed` (after solveRelaxed, or a
  // solve() that did not factorise again): a solve() of the same system rounds from it.
  bool relaxedCached = false;
  RelaxedSnapshot relaxed;
  bool fixedCached = false;  // the same after solveWithFixedIntegers (matrix with the integers fixed)
  std::vector<double> fixedValues;
  std::vector<double> productBuffer, lowerBuffer;

  const ConstraintElimination& counted() const { return coupled ? outer : elimination; }
  const IntegerCoupling* activeCoupling() const { return coupled ? &coupling : nullptr; }

  // Everything from the elimination of all constraints on: map, analysis and caches dropped.
  void rebuild() {
    const auto start = Clock::now();
    coupled = false;
    outer = ConstraintElimination{};
    eliminationError.clear();
    try {
      elimination = eliminateConstraints(variableCount, constraints, integerVariables,
                                         EliminationOptions{options.constraintEpsilon});
    } catch (const std::exception& error) {
      eliminationError = error.what();
    }
    baseCount = constraints.size();
    map = ReductionMap{};
    haveMap = false;
    factor = SparseCholesky{};
    work = WorkingSystem{};
    relaxedCached = fixedCached = false;
    secondsElimination = since(start);
    eliminationReported = false;
  }

  // The rows after baseCount as a coupling on the kept factor, when they tie free
  // integers of the base elimination only (and the integer block rounds); else rebuild().
  void reeliminate() {
    if (constraints.size() < baseCount || !eliminationError.empty()) return rebuild();
    coupled = false;
    if (constraints.size() == baseCount) return;
    const auto start = Clock::now();
    try {
      outer = eliminateConstraints(variableCount, constraints, integerVariables,
                                   EliminationOptions{options.constraintEpsilon});
    } catch (const std::exception& error) {
      return rebuild();  // reports the error
    }
    const std::vector<LinearConstraint> appended(constraints.begin() + std::ptrdiff_t(baseCount), constraints.end());
    coupled = useIntegerBlock(elimination, options) && coupleIntegers(elimination, appended, outer, coupling);
    if (!coupled) return rebuild();
    secondsElimination = since(start);
    eliminationReported = false;
  }

  // Validation, the map (rebuilt for a new pattern) and the working system.
  // anyOrdering: the kept analysis will do whatever it put last (fixed integers).
  bool prepare(const SparseMatrix& input, const Eigen::VectorXd& b, bool anyOrdering, SparseMatrix& compressed,
               const SparseMatrix*& A, double& shift, double& diagonalScale, MixedIntegerResult& result) {
    if (coupled && !useIntegerBlock(elimination, options)) rebuild();  // options changed to local updates
    result.message = !eliminationError.empty() ? eliminationError : validate(input, b);
    if (result.message.empty() && b.size() != variableCount)
      result.message = "b has " + std::to_string(b.size()) + " entries, the solver was set up for " +
                       std::to_string(variableCount) + " variables";
    if (!result.message.empty()) return false;
    copyEliminationCounts(counted(), result);
    if (!eliminationReported) {
      result.secondsElimination = secondsElimination;
      eliminationReported = true;
    }
    A = &input;
    if (!input.isCompressed()) {
      compressed = input;
      compressed.makeCompressed();
      A = &compressed;
    }
    const auto reductionStart = Clock::now();
    const bool reuse = haveMap && map.matches(*A);
    if (!reuse) {
      map = buildReductionMap(elimination, *A);
      haveMap = true;
    }
    if (!reuse) work = WorkingSystem{};
    mappedWorkingSystem(map, *A, b, options.regularization, shift, diagonalScale, work, productBuffer, lowerBuffer);
    result.secondsReduction = since(reductionStart);
    const bool block = useIntegerBlock(elimination, options);
    result.reusedAnalysis = reuse && factor.analysed() && (anyOrdering || analysedWithBlock == block);
    if (!result.reusedAnalysis && work.size() > 0) {
      const auto analysisStart = Clock::now();
      factor.setSimplicial(options.simplicialFactor);
      factor.setWideSupernodes(options.wideSupernodes);
      factor.setExactlySymmetric(true);  // the map's upper triangle mirrors its lower one
      factor.analyze(work.A, blockIntegers(elimination, options));
      analysedWithBlock = block;
      result.secondsAnalysis = since(analysisStart);
    }
    return true;
  }

  // The factor (when relaxedCached) holds the relaxed factorisation of the prepared
  // working matrix (b may differ).
  bool relaxedFactorKept(const MixedIntegerResult& prepared) const {
    return prepared.reusedAnalysis && relaxed.values.size() == size_t(work.A.nonZeros()) &&
           std::equal(relaxed.values.begin(), relaxed.values.end(), work.A.valuePtr());
  }
  // The relaxed optimum of the prepared system on that factor: the kept one for the same
  // b, else the triangular solves (what a refactorisation of the same values would give,
  // bit for bit: nothing is fixed in the relaxed system).
  Eigen::VectorXd keptRelaxedSolution() const { return work.b == relaxed.b ? relaxed.x : factor.solve(work.b); }
};

MixedIntegerSolver::MixedIntegerSolver(int variableCount, std::vector<LinearConstraint> constraints,
                                       std::vector<int> integerVariables, const MixedIntegerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  applyDenseThreadPolicy();
  impl_->variableCount = variableCount;
  impl_->constraints = std::move(constraints);
  impl_->integerVariables = std::move(integerVariables);
  impl_->options = options;
  impl_->rebuild();
}

MixedIntegerSolver::~MixedIntegerSolver() = default;
MixedIntegerSolver::MixedIntegerSolver(MixedIntegerSolver&&) noexcept = default;
MixedIntegerSolver& MixedIntegerSolver::operator=(MixedIntegerSolver&&) noexcept = default;

const MixedIntegerOptions& MixedIntegerSolver::options() const { return impl_->options; }
void MixedIntegerSolver::setOptions(const MixedIntegerOptions& options) {
  const double epsilon = impl_->options.constraintEpsilon;
  impl_->options = options;
  impl_->options.constraintEpsilon = epsilon;
}

bool MixedIntegerSolver::appendConstraints(const std::vector<LinearConstraint>& rows) {
  impl_->constraints.insert(impl_->constraints.end(), rows.begin(), rows.end());
  impl_->reeliminate();
  return impl_->coupled;
}

void MixedIntegerSolver::truncateConstraints(size_t count) {
  if (count >= impl_->constraints.size()) return;
  impl_->constraints.resize(count);
  impl_->reeliminate();
}

size_t MixedIntegerSolver::constraintCount() const { return impl_->constraints.size(); }
bool MixedIntegerSolver::onKeptFactor() const { return impl_->coupled; }

MixedIntegerResult MixedIntegerSolver::solve(const SparseMatrix& A, const Eigen::VectorXd& b) {
  const auto start = Clock::now();
  MixedIntegerResult result;
  try {
    SparseMatrix compressed;
    const SparseMatrix* matrix = nullptr;
    WorkingSystem& system = impl_->work;
    double shift = 0.0, diagonalScale = 1.0;
    const bool cached = impl_->relaxedCached;
    impl_->fixedCached = false;
    if (impl_->prepare(A, b, false, compressed, matrix, shift, diagonalScale, result)) {
      const bool sameSystem = cached && impl_->relaxedFactorKept(result);
      impl_->relaxedCached = false;
      const Eigen::VectorXd known = sameSystem ? impl_->keptRelaxedSolution() : Eigen::VectorXd();
      roundAndFinish(impl_->elimination, system, impl_->factor, shift, diagonalScale, impl_->constraints, *matrix, b,
                     impl_->options, result, false, sameSystem ? &known : nullptr, impl_->activeCoupling(),
                     &impl_->relaxed);
      // The rounding did not factorise again: the factor is still the relaxed one.
      impl_->relaxedCached = result.success && result.fullSolves == (sameSystem ? 0 : impl_->relaxed.fullSolves);
    } else {
      impl_->relaxedCached = false;
    }
  } catch (const std::exception& error) {
    impl_->relaxedCached = false;
    result.success = false;
    result.message = error.what();
  }
  result.seconds = since(start) + result.secondsElimination;
  return result;
}

MixedIntegerResult MixedIntegerSolver::solveRelaxed(const SparseMatrix& A, const Eigen::VectorXd& b) {
  const auto start = Clock::now();
  MixedIntegerResult result;
  try {
    SparseMatrix compressed;
    const SparseMatrix* matrix = nullptr;
    WorkingSystem& system = impl_->work;
    double shift = 0.0, diagonalScale = 1.0;
    const bool cached = impl_->relaxedCached;
    impl_->relaxedCached = impl_->fixedCached = false;
    if (impl_->prepare(A, b, false, compressed, matrix, shift, diagonalScale, result)) {
      // The same matrix as the last relaxed factorisation (another b): no refactorisation.
      const bool sameMatrix = cached && impl_->relaxedFactorKept(result);
      const Eigen::VectorXd known = sameMatrix ? impl_->keptRelaxedSolution() : Eigen::VectorXd();
      roundAndFinish(impl_->elimination, system, impl_->factor, shift, diagonalScale, impl_->constraints, *matrix, b,
                     impl_->options, result, true, sameMatrix ? &known : nullptr, impl_->activeCoupling(),
                     &impl_->relaxed);
      impl_->relaxedCached = result.success && system.size() > 0;
    }
  } catch (const std::exception& error) {
    impl_->relaxedCached = false;
    result.success = false;
    result.message = error.what();
  }
  result.seconds = since(start) + result.secondsElimination;
  return result;
}

MixedIntegerResult MixedIntegerSolver::solveWithFixedIntegers(const SparseMatrix& A, const Eigen::VectorXd& b,
                                                              const Eigen::VectorXd& integerSource) {
  const auto start = Clock::now();
  MixedIntegerResult result;
  impl_->relaxedCached = false;  // the factor will hold another system
  const bool fixedCached = impl_->fixedCached;
  impl_->fixedCached = false;
  try {
    SparseMatrix compressed;
    const SparseMatrix* matrix = nullptr;
    WorkingSystem& system = impl_->work;
    double shift = 0.0, diagonalScale = 1.0;
    if (integerSource.size() != impl_->variableCount) {
      result.message = "integerSource has " + std::to_string(integerSource.size()) + " entries, expected " +
                       std::to_string(impl_->variableCount);
    } else if (!integerSource.allFinite()) {
      result.message = "integerSource has non-finite entries";
    } else if (impl_->prepare(A, b, true, compressed, matrix, shift, diagonalScale, result)) {
      const ConstraintElimination& elimination = impl_->elimination;
      std::vector<int> seeds;
      const std::vector<int>& integers = elimination.freeIntegers;
      Eigen::VectorXd values(integers.size());
      if (const IntegerCoupling* coupling = impl_->activeCoupling()) {
        // The outer free integers are read; the working ones follow from them exactly.
        const Eigen::VectorXd source = freeValuesOf(impl_->outer, integerSource);
        Eigen::VectorXd w(coupling->outerIntegers.size());
        for (size_t s = 0; s < coupling->outerIntegers.size(); ++s)
          w[Eigen::Index(s)] = std::round(source[coupling->outerIntegers[s]]);
        values = coupling->M * w + coupling->m;
      } else {
        const Eigen::VectorXd source = freeValuesOf(elimination, integerSource);
        for (size_t r = 0; r < integers.size(); ++r) values[Eigen::Index(r)] = std::round(source[integers[r]]);
      }
      for (size_t r = 0; r < integers.size(); ++r) fixVariable(system, integers[r], values[Eigen::Index(r)], seeds);
      // With the integers fixed the matrix no longer depends on their values: the same
      // A as the last call needs the triangular solves only (other integers, other b).
      const bool sameMatrix = fixedCached && result.reusedAnalysis &&
                              impl_->fixedValues.size() == size_t(system.A.nonZeros()) &&
                              std::equal(impl_->fixedValues.begin(), impl_->fixedValues.end(), system.A.valuePtr());
      if (sameMatrix) {
        system.x = impl_->factor.solve(system.b);
        for (int j = 0; j < system.size(); ++j)
          if (system.fixed[size_t(j)]) system.x[j] = system.b[j];
        impl_->fixedCached = true;
        finishResult(elimination, system.x, impl_->constraints, *matrix, b, result);
      } else if (system.size() > 0 && !shiftedFullSolve(system, impl_->factor, shift, diagonalScale, result)) {
        result.message = "sparse Cholesky failed with the integers fixed (not positive definite?)";
      } else {
        impl_->fixedValues.assign(system.A.valuePtr(), system.A.valuePtr() + system.A.nonZeros());
        impl_->fixedCached = system.size() > 0;
        finishResult(elimination, system.x, impl_->constraints, *matrix, b, result);
      }
    }
  } catch (const std::exception& error) {
    result.success = false;
    result.message = error.what();
  }
  result.seconds = since(start) + result.secondsElimination;
  return result;
}

}  // namespace quadcage
