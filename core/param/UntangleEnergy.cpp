#include "param/UntangleEnergy.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

namespace quadcage {

namespace {

// chi(det, eps) with root = sqrt(eps^2 + det^2); for det < 0 as eps^2 / (2 (root - det))
// (the same number: (root + det)(root - det) = eps^2), which does not cancel.
double chiOf(double det, double eps, double root) {
  return det >= 0 ? 0.5 * (det + root) : 0.5 * eps * eps / (root - det);
}

}  // namespace

double regularizedDeterminant(double det, double eps) { return chiOf(det, eps, std::sqrt(eps * eps + det * det)); }

JacobianEnergy untangleEnergy(const Eigen::Matrix2d& J, double eps, double theta, bool withHessian) {
  const double a = J(0, 0), b = J(0, 1), c = J(1, 0), d = J(1, 1);
  const double trace = a * a + b * b + c * c + d * d;  // tr(J^T J)
  const double det = a * d - b * c;
  const double root = std::sqrt(eps * eps + det * det);
  const double chi = chiOf(det, eps, root);
  const double chi1 = chi / root;                        // d chi / d det
  const double chi2 = eps * eps / (2 * root * root * root);  // d^2 chi / d det^2
  const double numerator = (1 - theta) * trace + theta * (det * det + 1);

  JacobianEnergy e;
  e.value = numerator / chi;
  const Eigen::Vector4d gradTrace(2 * a, 2 * b, 2 * c, 2 * d);
  const Eigen::Vector4d gradDet(d, -c, -b, a);
  const double fT = (1 - theta) / chi;
  const double fD = 2 * theta * det / chi - numerator * chi1 / (chi * chi);
  e.gradient = fT * gradTrace + fD * gradDet;
  if (!withHessian) return e;
  const double fTD = -(1 - theta) * chi1 / (chi * chi);
  const double fDD = 2 * theta / chi - 4 * theta * det * chi1 / (chi * chi) - numerator * chi2 / (chi * chi) +
                     2 * numerator * chi1 * chi1 / (chi * chi * chi);
  Eigen::Matrix4d hessDet = Eigen::Matrix4d::Zero();
  hessDet(0, 3) = hessDet(3, 0) = 1;
  hessDet(1, 2) = hessDet(2, 1) = -1;
  e.hessian = 2 * fT * Eigen::Matrix4d::Identity() + fD * hessDet +
              fTD * (gradTrace * gradDet.transpose() + gradDet * gradTrace.transpose()) +
              fDD * gradDet * gradDet.transpose();
  return e;
}

Eigen::Matrix4d projectToPositiveSemidefinite(const Eigen::Matrix4d& H) {
  if (Eigen::LLT<Eigen::Matrix4d> llt(H); llt.info() == Eigen::Success) return H;  // already definite: cheap test
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(H);
  Eigen::Vector4d values = eigen.eigenvalues().cwiseMax(0.0);
  return eigen.eigenvectors() * values.asDiagonal() * eigen.eigenvectors().transpose();
}

Eigen::Matrix<double, 4, 6> jacobianOfCorners(const Eigen::Matrix2d& referenceInverse) {
  // J_ij = sum_k (uv_{k+1} - uv_0)_i Binv_kj: corner m's coefficient in column j.
  double coefficient[3][2];
  for (int j = 0; j < 2; ++j) {
    coefficient[1][j] = referenceInverse(0, j);
    coefficient[2][j] = referenceInverse(1, j);
    coefficient[0][j] = -coefficient[1][j] - coefficient[2][j];
  }
  Eigen::Matrix<double, 4, 6> G = Eigen::Matrix<double, 4, 6>::Zero();
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int m = 0; m < 3; ++m) G(2 * i + j, 2 * m + i) = coefficient[m][j];
  return G;
}

}  // namespace quadcage
