#pragma once
// Elimination of linear equality constraints by substitution (ALGORITHMS.md 2.2):
// every constraint row picks one pivot variable, which becomes an affine function of
// the remaining (free) variables, x = T y + t0. The reduced energy stays SPD, so the
// solver can keep using Cholesky and cheap "fix a variable" updates.
//
// Kept separate from the solver so a caller can reuse one elimination for several
// solves that only change b or the constraint constants' effect on t0.
#include "solve/MixedIntegerSolver.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace quadcage {

struct EliminationOptions {
  double epsilon = 1e-8;  // coefficients below this are zero; pivot / dependency threshold
};

// One processed row: x_variable = sum coefficient * x_k + constant, where the x_k are
// free variables or pivots eliminated later (never earlier ones).
struct EliminatedPivot {
  int variable = -1;
  std::vector<std::pair<int, double>> terms;  // sorted by variable
  double constant = 0.0;
  bool integer = false;
};

// An integer variable the elimination introduced (index >= variableCount), defined as an
// integral combination of earlier variables (original or auxiliary).
struct AuxiliaryInteger {
  int variable = -1;
  std::vector<std::pair<int, double>> definition;
};

struct ConstraintElimination {
  int variableCount = 0;
  std::vector<EliminatedPivot> pivots;  // in elimination order
  // y index -> variable, increasing: the original free variables, then the free
  // auxiliary integers (>= variableCount; they have no x entry).
  std::vector<int> freeToOriginal;
  std::vector<int> originalToFree;      // x index -> y index, -1 for pivots
  // Integer rows whose coefficients have gcd 1 but none is +-1 (parity relations such
  // as 2a + 3b = c) get a unimodular change of variables with new integers, so that
  // every integer pivot stays integral.
  std::vector<AuxiliaryInteger> auxiliaries;
  std::vector<int> freeIntegers;        // y indices of the integers that stay integers
  Eigen::SparseMatrix<double> T;        // n x m (original variables only)
  Eigen::VectorXd t0;                   // n
  int droppedConstraints = 0;           // dependent rows (consistent or not)
  int inconsistentConstraints = 0;      // dependent rows with a nonzero constant
  int integersNotGuaranteed = 0;        // integer pivots whose substitution is not integral
                                        // (rows with fractional coefficients)
};

// Throws std::invalid_argument for a variable index outside [0, variableCount).
ConstraintElimination eliminateConstraints(int variableCount,
                                           const std::vector<LinearConstraint>& constraints,
                                           const std::vector<int>& integerVariables,
                                           const EliminationOptions& options = {});

// x from the free variables y, pivots evaluated in reverse elimination order.
Eigen::VectorXd backSubstitute(const ConstraintElimination& elimination,
                               const Eigen::VectorXd& freeValues);

// y from a full x that satisfies the constraints (auxiliaries from their definitions).
Eigen::VectorXd freeValuesOf(const ConstraintElimination& elimination, const Eigen::VectorXd& x);

// A_r = T^T A T and b_r = T^T (b - A t0), with A_r symmetrised exactly.
void reduceQuadratic(const ConstraintElimination& elimination,
                     const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                     Eigen::SparseMatrix<double>& reducedA, Eigen::VectorXd& reducedB);

// max over rows of |sum coeff * x + constant|; 0 for no constraints.
double maxConstraintResidual(const std::vector<LinearConstraint>& constraints,
                             const Eigen::VectorXd& x);

}  // namespace quadcage
