#include "solve/ConstraintElimination.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>

namespace quadcage {
namespace {

using SparseRow = std::vector<std::pair<int, double>>;  // sorted by variable, no zeros

struct WorkingRow {
  SparseRow terms;
  double constant = 0.0;
  double scale = 1.0;  // magnitude of the original row, for the inconsistency test
  bool processed = false;
};

// Sorts, sums repeated variables and drops coefficients at or below epsilon.
SparseRow canonicalRow(const LinearConstraint& constraint, int variableCount, double epsilon) {
  SparseRow row = constraint.terms;
  for (const auto& [variable, coefficient] : row) {
    if (variable < 0 || variable >= variableCount)
      throw std::invalid_argument("constraint mentions variable " + std::to_string(variable) +
                                  " outside [0, " + std::to_string(variableCount) + ")");
  }
  std::stable_sort(row.begin(), row.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  SparseRow merged;
  for (const auto& term : row) {
    if (!merged.empty() && merged.back().first == term.first)
      merged.back().second += term.second;
    else
      merged.push_back(term);
  }
  merged.erase(std::remove_if(merged.begin(), merged.end(),
                              [&](const auto& t) { return std::abs(t.second) <= epsilon; }),
               merged.end());
  return merged;
}

bool isIntegral(double value, double epsilon) {
  return std::abs(value - std::round(value)) <= epsilon * std::max(1.0, std::abs(value));
}

// Divides an all-integer row by the gcd of its (integral) coefficients, so that an
// integer pivot gets a +-1 coefficient where the row allows one.
void divideByCoefficientGcd(WorkingRow& row, double epsilon) {
  long long divisor = 0;
  for (const auto& term : row.terms) {
    if (!isIntegral(term.second, epsilon) || std::abs(term.second) > 1e15) return;
    divisor = std::gcd(divisor, std::llabs(std::llround(term.second)));
  }
  if (divisor <= 1) return;
  const double inverse = 1.0 / static_cast<double>(divisor);
  for (auto& term : row.terms) term.second *= inverse;
  row.constant *= inverse;
}

// Index into row.terms of the pivot: the continuous variable with the largest
// |coefficient|, else the integer whose |coefficient| is closest to 1. Ties go to the
// lowest variable index (terms are sorted), which keeps the result deterministic.
size_t choosePivot(const WorkingRow& row, const std::vector<char>& isInteger, bool& pivotIsInteger) {
  size_t best = row.terms.size();
  for (size_t k = 0; k < row.terms.size(); ++k) {
    if (isInteger[row.terms[k].first]) continue;
    if (best == row.terms.size() ||
        std::abs(row.terms[k].second) > std::abs(row.terms[best].second))
      best = k;
  }
  pivotIsInteger = best == row.terms.size();
  if (!pivotIsInteger) return best;
  best = 0;
  for (size_t k = 1; k < row.terms.size(); ++k) {
    if (std::abs(std::abs(row.terms[k].second) - 1.0) <
        std::abs(std::abs(row.terms[best].second) - 1.0))
      best = k;
  }
  return best;
}

// row := row with x_pivot replaced by its expression; returns the variables that are
// new to the row (fill), so the caller can index them.
std::vector<int> substitutePivot(WorkingRow& row, const EliminatedPivot& pivot, double epsilon) {
  auto found = std::lower_bound(row.terms.begin(), row.terms.end(), pivot.variable,
                                [](const auto& t, int v) { return t.first < v; });
  const double pivotCoefficient = found->second;
  row.terms.erase(found);
  row.constant += pivotCoefficient * pivot.constant;

  SparseRow merged;
  merged.reserve(row.terms.size() + pivot.terms.size());
  std::vector<int> fill;
  size_t a = 0, b = 0;
  while (a < row.terms.size() || b < pivot.terms.size()) {
    if (b == pivot.terms.size() ||
        (a < row.terms.size() && row.terms[a].first < pivot.terms[b].first)) {
      merged.push_back(row.terms[a++]);
      continue;
    }
    const int variable = pivot.terms[b].first;
    double value = pivotCoefficient * pivot.terms[b].second;
    if (a < row.terms.size() && row.terms[a].first == variable)
      value += row.terms[a++].second;
    else
      fill.push_back(variable);
    ++b;
    // Cancellation leaves round-off; treat it as an exact zero.
    if (std::abs(value) >= epsilon) merged.emplace_back(variable, value);
  }
  row.terms = std::move(merged);
  return fill;
}

// g = gcd(a, b) > 0 and p a + q b = g.
void extendedGcd(long long a, long long b, long long& g, long long& p, long long& q) {
  long long oldR = a, r = b, oldS = 1, sCoef = 0, oldT = 0, t = 1;
  while (r != 0) {
    const long long quotient = oldR / r;
    long long next = oldR - quotient * r;
    oldR = r, r = next;
    next = oldS - quotient * sCoef;
    oldS = sCoef, sCoef = next;
    next = oldT - quotient * t;
    oldT = t, t = next;
  }
  if (oldR < 0) oldR = -oldR, oldS = -oldS, oldT = -oldT;
  g = oldR, p = oldS, q = oldT;
}

bool hasUnitCoefficient(const WorkingRow& row, double epsilon) {
  for (const auto& term : row.terms)
    if (std::abs(std::abs(term.second) - 1.0) <= epsilon) return true;
  return false;
}

bool allIntegral(const WorkingRow& row, double epsilon) {
  if (!isIntegral(row.constant, epsilon)) return false;
  for (const auto& term : row.terms)
    if (!isIntegral(term.second, epsilon) || std::abs(term.second) > 1e9) return false;
  return true;
}

}  // namespace

ConstraintElimination eliminateConstraints(int variableCount,
                                           const std::vector<LinearConstraint>& constraints,
                                           const std::vector<int>& integerVariables,
                                           const EliminationOptions& options) {
  const double epsilon = options.epsilon;
  ConstraintElimination result;
  result.variableCount = variableCount;

  std::vector<char> isInteger(variableCount, 0);
  for (int variable : integerVariables) {
    if (variable < 0 || variable >= variableCount)
      throw std::invalid_argument("integer variable " + std::to_string(variable) +
                                  " outside [0, " + std::to_string(variableCount) + ")");
    isInteger[variable] = 1;
  }

  std::vector<WorkingRow> rows(constraints.size());
  std::vector<std::vector<int>> rowsOfVariable(variableCount);  // may hold stale entries
  for (size_t r = 0; r < constraints.size(); ++r) {
    rows[r].terms = canonicalRow(constraints[r], variableCount, epsilon);
    rows[r].constant = constraints[r].constant;
    double scale = std::max(1.0, std::abs(constraints[r].constant));
    for (const auto& term : constraints[r].terms) scale = std::max(scale, std::abs(term.second));
    rows[r].scale = scale;
    for (const auto& term : rows[r].terms) rowsOfVariable[term.first].push_back(int(r));
  }

  // Sparsest row first; keys follow the fill. (nnz, row) pairs give a total order.
  std::set<std::pair<int, int>> queue;
  for (size_t r = 0; r < rows.size(); ++r) queue.emplace(int(rows[r].terms.size()), int(r));

  std::vector<char> isPivot(variableCount, 0);
  std::vector<int> workingCount{variableCount};  // original + auxiliary variables so far

  // x_p := its expression in all rows not processed yet (and `alsoIn`, if given).
  auto substituteEverywhere = [&](const EliminatedPivot& pivot, WorkingRow* alsoIn) {
    isPivot[size_t(pivot.variable)] = 1;
    std::vector<int> touchedRows = std::move(rowsOfVariable[size_t(pivot.variable)]);
    rowsOfVariable[size_t(pivot.variable)].clear();
    for (int other : touchedRows) {
      WorkingRow& otherRow = rows[size_t(other)];
      if (otherRow.processed) continue;
      const bool contains = std::binary_search(
          otherRow.terms.begin(), otherRow.terms.end(), std::make_pair(pivot.variable, 0.0),
          [](const auto& a, const auto& b) { return a.first < b.first; });
      if (!contains) continue;  // stale or duplicate entry
      queue.erase({int(otherRow.terms.size()), other});
      for (int variable : substitutePivot(otherRow, pivot, epsilon)) rowsOfVariable[size_t(variable)].push_back(other);
      queue.emplace(int(otherRow.terms.size()), other);
    }
    if (alsoIn) substitutePivot(*alsoIn, pivot, epsilon);
  };
  auto newAuxiliary = [&](std::vector<std::pair<int, double>> definition) {
    const int variable = workingCount[0]++;
    isInteger.push_back(1);
    isPivot.push_back(0);
    rowsOfVariable.emplace_back();
    result.auxiliaries.push_back({variable, std::move(definition)});
    return variable;
  };

  while (!queue.empty()) {
    const int r = queue.begin()->second;
    queue.erase(queue.begin());
    WorkingRow& row = rows[r];
    row.processed = true;

    if (row.terms.empty()) {
      ++result.droppedConstraints;
      if (std::abs(row.constant) > epsilon * row.scale) ++result.inconsistentConstraints;
      continue;
    }

    bool pivotIsInteger = false;
    size_t pivotIndex = choosePivot(row, isInteger, pivotIsInteger);
    if (pivotIsInteger) {
      divideByCoefficientGcd(row, epsilon);
      // An all-integer row with coefficients of gcd 1 but none +-1 (2a + 3b = c: a
      // parity relation) has no integral pivot among its variables. A unimodular change
      // of two of them, (x, y) = U (w1, w2) with new integers w1, w2 and
      // a x + b y = gcd(a, b) w1, reduces the coefficients until one is +-1. x and y
      // become pivots in w1, w2, integral for every integral w.
      while (row.terms.size() >= 2 && !hasUnitCoefficient(row, epsilon) && allIntegral(row, epsilon)) {
        size_t first = 0, second = 1;
        long long best = -1;
        for (size_t i = 0; i < row.terms.size(); ++i)
          for (size_t j = i + 1; j < row.terms.size(); ++j) {
            const long long g = std::gcd(std::llabs(std::llround(row.terms[i].second)),
                                         std::llabs(std::llround(row.terms[j].second)));
            if (best < 0 || g < best) best = g, first = i, second = j;
          }
        const int x = row.terms[first].first, y = row.terms[second].first;
        const long long a = std::llround(row.terms[first].second), b = std::llround(row.terms[second].second);
        long long g = 1, p = 0, q = 0;
        extendedGcd(a, b, g, p, q);
        // U = [p, -b/g; q, a/g] (det 1); U^-1 = [a/g, b/g; -q, p] defines w1, w2.
        const int w1 = newAuxiliary({{x, double(a / g)}, {y, double(b / g)}});
        const int w2 = newAuxiliary({{x, double(-q)}, {y, double(p)}});
        EliminatedPivot px, py;
        px.variable = x;
        px.integer = py.integer = true;
        px.terms = {{w1, double(p)}, {w2, double(-b / g)}};
        py.variable = y;
        py.terms = {{w1, double(q)}, {w2, double(a / g)}};
        for (EliminatedPivot* pivot : {&px, &py}) {
          auto& terms = pivot->terms;
          terms.erase(std::remove_if(terms.begin(), terms.end(), [](const auto& t) { return t.second == 0.0; }),
                      terms.end());
          substituteEverywhere(*pivot, &row);
          result.pivots.push_back(std::move(*pivot));
        }
        divideByCoefficientGcd(row, epsilon);
      }
      if (row.terms.empty()) {  // cannot happen for a row of gcd 1, but stay safe
        ++result.droppedConstraints;
        if (std::abs(row.constant) > epsilon * row.scale) ++result.inconsistentConstraints;
        continue;
      }
      pivotIndex = choosePivot(row, isInteger, pivotIsInteger);
    }

    EliminatedPivot pivot;
    pivot.variable = row.terms[pivotIndex].first;
    pivot.integer = pivotIsInteger;
    const double pivotCoefficient = row.terms[pivotIndex].second;
    pivot.constant = -row.constant / pivotCoefficient;
    for (size_t k = 0; k < row.terms.size(); ++k) {
      if (k != pivotIndex)
        pivot.terms.emplace_back(row.terms[k].first, -row.terms[k].second / pivotCoefficient);
    }
    if (pivotIsInteger) {
      // x_p is integral for every integral assignment iff all coefficients and the
      // constant of its expression are integers (the other terms are all integers).
      bool integral = isIntegral(pivot.constant, epsilon);
      for (const auto& term : pivot.terms) integral = integral && isIntegral(term.second, epsilon);
      if (!integral) ++result.integersNotGuaranteed;
    }
    substituteEverywhere(pivot, nullptr);
    result.pivots.push_back(std::move(pivot));
  }

  // Free variables: the original ones, then the auxiliary integers (indices from
  // variableCount on), so freeToOriginal stays increasing.
  const int totalCount = workingCount[0];
  std::vector<int> toFree(size_t(totalCount), -1);
  for (int v = 0; v < totalCount; ++v) {
    if (isPivot[size_t(v)]) continue;
    toFree[size_t(v)] = int(result.freeToOriginal.size());
    result.freeToOriginal.push_back(v);
    if (isInteger[size_t(v)]) result.freeIntegers.push_back(toFree[size_t(v)]);
  }
  result.originalToFree.assign(toFree.begin(), toFree.begin() + variableCount);

  // Express every pivot in free variables only, latest pivot first: a pivot's terms
  // may only mention pivots eliminated after it.
  const int freeCount = int(result.freeToOriginal.size());
  std::vector<int> pivotPosition(size_t(totalCount), -1);
  for (size_t i = 0; i < result.pivots.size(); ++i) pivotPosition[result.pivots[i].variable] = int(i);
  std::vector<SparseRow> expressions(result.pivots.size());
  std::vector<double> expressionConstants(result.pivots.size(), 0.0);
  std::vector<double> accumulator(freeCount, 0.0);
  std::vector<char> touched(freeCount, 0);
  std::vector<int> touchedList;
  for (size_t i = result.pivots.size(); i-- > 0;) {
    const EliminatedPivot& pivot = result.pivots[i];
    double constant = pivot.constant;
    auto add = [&](int freeIndex, double value) {
      if (!touched[freeIndex]) {
        touched[freeIndex] = 1;
        touchedList.push_back(freeIndex);
      }
      accumulator[freeIndex] += value;
    };
    for (const auto& [variable, coefficient] : pivot.terms) {
      if (toFree[size_t(variable)] >= 0) {
        add(toFree[size_t(variable)], coefficient);
      } else {
        const int later = pivotPosition[variable];
        constant += coefficient * expressionConstants[later];
        for (const auto& [freeIndex, value] : expressions[later]) add(freeIndex, coefficient * value);
      }
    }
    std::sort(touchedList.begin(), touchedList.end());
    for (int freeIndex : touchedList) {
      if (accumulator[freeIndex] != 0.0) expressions[i].emplace_back(freeIndex, accumulator[freeIndex]);
      accumulator[freeIndex] = 0.0;
      touched[freeIndex] = 0;
    }
    touchedList.clear();
    expressionConstants[i] = constant;
  }

  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(freeCount);
  result.t0 = Eigen::VectorXd::Zero(variableCount);
  for (int y = 0; y < freeCount; ++y)
    if (result.freeToOriginal[size_t(y)] < variableCount) triplets.emplace_back(result.freeToOriginal[size_t(y)], y, 1.0);
  for (size_t i = 0; i < result.pivots.size(); ++i) {
    const int variable = result.pivots[i].variable;
    if (variable >= variableCount) continue;  // an auxiliary: only its expression is used
    result.t0[variable] = expressionConstants[i];
    for (const auto& [freeIndex, value] : expressions[i]) triplets.emplace_back(variable, freeIndex, value);
  }
  result.T.resize(variableCount, freeCount);
  result.T.setFromTriplets(triplets.begin(), triplets.end());
  return result;
}

Eigen::VectorXd backSubstitute(const ConstraintElimination& elimination,
                               const Eigen::VectorXd& freeValues) {
  const Eigen::Index total = elimination.variableCount + Eigen::Index(elimination.auxiliaries.size());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(total);
  for (size_t y = 0; y < elimination.freeToOriginal.size(); ++y)
    x[elimination.freeToOriginal[y]] = freeValues[Eigen::Index(y)];
  for (size_t i = elimination.pivots.size(); i-- > 0;) {
    const EliminatedPivot& pivot = elimination.pivots[i];
    double value = pivot.constant;
    for (const auto& [variable, coefficient] : pivot.terms) value += coefficient * x[variable];
    x[pivot.variable] = value;
  }
  if (total == elimination.variableCount) return x;
  return x.head(elimination.variableCount);
}

Eigen::VectorXd freeValuesOf(const ConstraintElimination& elimination, const Eigen::VectorXd& x) {
  Eigen::VectorXd all(elimination.variableCount + Eigen::Index(elimination.auxiliaries.size()));
  all.head(elimination.variableCount) = x;
  for (const AuxiliaryInteger& auxiliary : elimination.auxiliaries) {
    double value = 0.0;
    for (const auto& [variable, coefficient] : auxiliary.definition) value += coefficient * all[variable];
    all[auxiliary.variable] = value;
  }
  Eigen::VectorXd free(Eigen::Index(elimination.freeToOriginal.size()));
  for (size_t y = 0; y < elimination.freeToOriginal.size(); ++y) free[Eigen::Index(y)] = all[elimination.freeToOriginal[y]];
  return free;
}

void reduceQuadratic(const ConstraintElimination& elimination,
                     const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                     Eigen::SparseMatrix<double>& reducedA, Eigen::VectorXd& reducedB) {
  Eigen::SparseMatrix<double> product;
  Eigen::VectorXd shiftedB;
  if (elimination.pivots.empty()) {
    product = A;  // T = I, t0 = 0
    shiftedB = b;
  } else {
    const Eigen::SparseMatrix<double> AT = A * elimination.T;
    product = Eigen::SparseMatrix<double>(elimination.T.transpose()) * AT;
    shiftedB = elimination.T.transpose() * (b - A * elimination.t0);
  }
  // The two triangles of T^T A T round differently; the solver relies on exact symmetry.
  const Eigen::SparseMatrix<double> transposed = product.transpose();
  reducedA = 0.5 * (product + transposed);
  reducedA.makeCompressed();
  reducedB = shiftedB;
}

double maxConstraintResidual(const std::vector<LinearConstraint>& constraints,
                             const Eigen::VectorXd& x) {
  double worst = 0.0;
  for (const LinearConstraint& constraint : constraints) {
    double value = constraint.constant;
    for (const auto& [variable, coefficient] : constraint.terms) value += coefficient * x[variable];
    worst = std::max(worst, std::abs(value));
  }
  return worst;
}

}  // namespace quadcage
