#include "param/UntangleEnergy.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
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
  e.fT = fT;
  e.fD = fD;
  e.fTD = fTD;
  e.fDD = fDD;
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

Eigen::Matrix4d projectedUntangleHessian(const Eigen::Matrix2d& J, const JacobianEnergy& e) {
  const double a = J(0, 0), b = J(0, 1), c = J(1, 0), d = J(1, 1);
  // Orthonormal eigenvectors of K: e1, e3 (+1) and e2, e4 (-1), scaled by 1/sqrt 2 below.
  // v + w = sqrt2 ((a + d) e1 + (b - c) e3) and v - w = sqrt2 ((a - d) e2 + (b + c) e4):
  // pHat, qHat their directions, wPlus, wMinus the rest of each eigenspace (any
  // orthonormal completion when v + w or v - w is zero).
  const double s = std::sqrt(0.5);
  const Eigen::Vector4d e1(s, 0, 0, s), e3(0, s, -s, 0), e2(s, 0, 0, -s), e4(0, s, s, 0);
  const double rPlus = std::hypot(a + d, b - c), rMinus = std::hypot(a - d, b + c);
  const double cp = rPlus > 0 ? (a + d) / rPlus : 1.0, sp = rPlus > 0 ? (b - c) / rPlus : 0.0;
  const double cm = rMinus > 0 ? (a - d) / rMinus : 1.0, sm = rMinus > 0 ? (b + c) / rMinus : 0.0;
  const Eigen::Vector4d pHat = cp * e1 + sp * e3, wPlus = -sp * e1 + cp * e3;
  const Eigen::Vector4d qHat = cm * e2 + sm * e4, wMinus = -sm * e2 + cm * e4;
  // On span{pHat, qHat}: v = (rPlus, rMinus) / sqrt2, w = (rPlus, -rMinus) / sqrt2, K = diag(1, -1).
  const Eigen::Vector2d v(s * rPlus, s * rMinus), w(s * rPlus, -s * rMinus);
  Eigen::Matrix2d block = 2 * e.fT * Eigen::Matrix2d::Identity() + e.fDD * w * w.transpose() +
                          2 * e.fTD * (v * w.transpose() + w * v.transpose());
  block(0, 0) += e.fD;
  block(1, 1) -= e.fD;
  const double alpha = block(0, 0), beta = 0.5 * (block(0, 1) + block(1, 0)), gamma = block(1, 1);
  const double mean = 0.5 * (alpha + gamma), radius = std::hypot(0.5 * (alpha - gamma), beta);
  const double lambda[4] = {mean + radius, mean - radius, 2 * e.fT + e.fD, 2 * e.fT - e.fD};
  if (std::min({lambda[0], lambda[1], lambda[2], lambda[3]}) > 0) return e.hessian;
  const double angle = 0.5 * std::atan2(2 * beta, alpha - gamma);  // eigenvector of mean + radius
  const double ca = std::cos(angle), sa = std::sin(angle);
  const Eigen::Vector4d u[4] = {ca * pHat + sa * qHat, -sa * pHat + ca * qHat, wPlus, wMinus};
  Eigen::Matrix4d projected = Eigen::Matrix4d::Zero();
  for (int k = 0; k < 4; ++k)
    if (lambda[k] > 0) projected.noalias() += lambda[k] * u[k] * u[k].transpose();
  return projected;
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
