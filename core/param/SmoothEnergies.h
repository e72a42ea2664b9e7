#pragma once
// Per-element energies of the smooth direct parametrization (seed 000, ALGORITHMS.md 6):
// value, analytic gradient and Hessian, each in the element's own variables, plus
// the per-element PSD projection and the flip-free step bound of Smith & Schaefer.
//
// Variables are uv coordinates in grid units, packed (u, v) per vertex:
//   triangle   x = (uv0, uv1, uv2)                       (6)
//   edge pair  x = (a_i, b_i, a_j, b_j)                  (8)  e_i = b_i - a_i, e_j = b_j - a_j
//   point      x = (u, v)                                (2)
// Every Hessian is returned either exact (for finite-difference tests) or projected
// to be positive semi-definite, in the term's small feature space (4x4 Jacobian for
// the symmetric Dirichlet term, the two edge vectors for the seam terms, diagonal
// for the periodic terms) before it is mapped to the element's variables.
#include <Eigen/Dense>
#include <array>

#include "param/MapElement.h"  // quarterTurns

namespace quadcage::smooth {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;

enum class HessianMode { None, Exact, Projected };

template <int N>
struct ElementEval {
  double value = 0;
  Eigen::Matrix<double, N, 1> gradient = Eigen::Matrix<double, N, 1>::Zero();
  Eigen::Matrix<double, N, N> hessian = Eigen::Matrix<double, N, N>::Zero();
};

// Symmetric clamp of the eigenvalues below `floor` to `floor` (0: nearest PSD matrix
// in the Frobenius norm). Leaves a PSD input unchanged (to round-off).
template <int N>
Eigen::Matrix<double, N, N> projectPsd(const Eigen::Matrix<double, N, N>& H, double floor = 0.0) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(0.5 * (H + H.transpose()));
  Eigen::Matrix<double, N, 1> lambda = eig.eigenvalues();
  if (lambda.minCoeff() >= floor) return 0.5 * (H + H.transpose());
  for (int i = 0; i < N; ++i) lambda[i] = std::max(lambda[i], floor);
  return eig.eigenvectors() * lambda.asDiagonal() * eig.eigenvectors().transpose();
}

// ---------------------------------------------------------------------------------
// Symmetric Dirichlet: A * (|J|_F^2 + |J^-1|_F^2), J = d(uv)/d(rest) per triangle.

// Rest data of one triangle: local 2D corners (CCW, any rigid placement) in grid
// units. vec_row(J) = B x.
struct TriangleRest {
  Eigen::Matrix<double, 4, 6> B = Eigen::Matrix<double, 4, 6>::Zero();
  std::array<Eigen::Vector2d, 3> grad;  // basis gradients g_i
  double area = 0;                      // rest area (> 0 unless degenerate)
};
TriangleRest makeTriangleRest(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, const Eigen::Vector2d& x2);

// Jacobian (row-major 4-vector j = (J00, J01, J10, J11)) and its determinant.
Eigen::Matrix2d triangleJacobian(const TriangleRest& rest, const Vector6d& x);

// psi(J) = I1 (1 + det^-2); +inf when det <= 0. With `mode` Projected the 4x4
// Hessian in J is projected by its closed-form eigensystem (only the twist mode can
// be negative); `projectByEigenSolve` selects the numerical 4x4 eigen-solve instead.
ElementEval<6> symmetricDirichlet(const TriangleRest& rest, const Vector6d& x, HessianMode mode,
                                  bool projectByEigenSolve = false);
// The same in the Jacobian's 4 coordinates (psi only, not area weighted).
ElementEval<4> symmetricDirichletOfJ(const Eigen::Vector4d& j, HessianMode mode, bool projectByEigenSolve = false);

// ---------------------------------------------------------------------------------
// Seam penalties on the two images e_i, e_j of one cut surface edge (same
// orientation a -> b on both sides).

// sin(4 (theta(e_i) - theta(e_j)) - pi/2) + 1 = 1 - cos 4 Delta.
ElementEval<8> anglePenalty(const Vector8d& x, HessianMode mode);
// (|e_i|^2 - |e_j|^2)^2.
ElementEval<8> lengthPenalty(const Vector8d& x, HessianMode mode);
// Nearest quarter turn k (0..3) with e_j ~ R^k e_i.
int nearestQuarterTurn(const Eigen::Vector2d& ei, const Eigen::Vector2d& ej);
// With t_a = a_j - R^k a_i and t_b = b_j - R^k b_i (k frozen):
// 1/2 sum over {a, b} of sum over {u, v} of (sin(2 pi t_c - pi/2) + 1) = 1 - cos 2 pi t_c.
ElementEval<8> translationPenalty(const Vector8d& x, int k, HessianMode mode);

// Periodic integer penalty of one point: sum_c (1 - cos 2 pi x_c) (the seed's
// singularity term for one instance, unweighted).
ElementEval<2> integerPointPenalty(const Eigen::Vector2d& x, HessianMode mode);

// Direction term for the comb: A * (1 - cos 4 theta(J d)), d a unit direction in the
// triangle's rest frame; zero when the image of d is parallel to a grid axis.
ElementEval<6> directionPenalty(const TriangleRest& rest, const Eigen::Vector2d& d, const Vector6d& x, HessianMode mode);
// Boundary / feature alignment of one triangle edge: 1 - cos 4 theta(x_to - x_from)
// (corners 0..2 of x), zero when the edge's image runs along u or v.
ElementEval<6> edgeAlignmentPenalty(int from, int to, const Vector6d& x, HessianMode mode);

// ---------------------------------------------------------------------------------
// Largest t such that det(X + s D) > 0 on [0, t): the smallest positive root of the
// quadratic det(X + t D) = 0 (Smith & Schaefer 2015), +inf when there is none.
// X = [uv1 - uv0, uv2 - uv0] (det X > 0), D the same for the search direction.
double flipFreeStep(const Eigen::Matrix2d& X, const Eigen::Matrix2d& D);
// For one triangle from its corner values and direction.
double flipFreeStep(const Vector6d& x, const Vector6d& d);

}  // namespace quadcage::smooth
