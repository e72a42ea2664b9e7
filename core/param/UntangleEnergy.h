#pragma once
// The regularised untangling energy of Garanzha, Kaporin, Kudryavtseva, Protais, Ray and
// Sokolov ("Foldover-free maps in 50 lines of code", SIGGRAPH 2021) for one 2x2
// Jacobian J:
//   f(J) = ((1 - theta) tr(J^T J) + theta (det^2 J + 1)) / chi(det J, eps),
//   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2.
// chi > 0 for every D, so f is finite and smooth on folded Jacobians too; as eps -> 0
// it becomes the barrier of a shape (MIPS) plus area energy, infinite at det = 0. The
// first term is minimal for similarities, the second for det = 1.
#include <Eigen/Core>

namespace quadcage {

double regularizedDeterminant(double det, double eps);  // chi(det, eps)

struct JacobianEnergy {
  double value = 0;
  Eigen::Vector4d gradient = Eigen::Vector4d::Zero();  // w.r.t. (J00, J01, J10, J11)
  Eigen::Matrix4d hessian = Eigen::Matrix4d::Zero();   // exact (not projected)
  // The Hessian's coefficients: with v = vec J and w = vec cof J = (d, -c, -b, a),
  // hessian = 2 fT I + fD K + 2 fTD (v w^T + w v^T) + fDD w w^T, K = d^2 det / dJ^2.
  double fT = 0, fD = 0, fTD = 0, fDD = 0;
};

JacobianEnergy untangleEnergy(const Eigen::Matrix2d& J, double eps, double theta, bool withHessian);

// The nearest positive semi-definite matrix (negative eigenvalues clamped to zero), so a
// Newton step on a sum of such terms is a descent direction.
Eigen::Matrix4d projectToPositiveSemidefinite(const Eigen::Matrix4d& H);

// The same projection of untangleEnergy(J, ...).hessian (e, with the Hessian) in closed
// form: K swaps v and w, so span{v, w} and its complement are invariant; on the
// complement the eigenvalues are 2 fT +- fD, on the span a 2x2 block. About 10x cheaper
// than the 4x4 eigensolver, which was most of the untangler's Newton assembly. Returns
// e.hessian itself when it is positive definite, like projectToPositiveSemidefinite.
Eigen::Matrix4d projectedUntangleHessian(const Eigen::Matrix2d& J, const JacobianEnergy& e);

// The linear map from a triangle's corner uvs (u0, v0, u1, v1, u2, v2) to its Jacobian
// (row-major) relative to a reference triangle: J = [uv1 - uv0, uv2 - uv0] B^-1, where
// the columns of B are the reference edges p1 - p0, p2 - p0 in a 2D frame.
Eigen::Matrix<double, 4, 6> jacobianOfCorners(const Eigen::Matrix2d& referenceInverse);

}  // namespace quadcage
