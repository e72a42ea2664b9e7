#include "param/SmoothEnergies.h"

#include <cmath>
#include <complex>
#include <limits>

namespace quadcage::smooth {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector2d rot90(const Eigen::Vector2d& v) { return {-v[1], v[0]}; }

// Features of an edge pair: (e_i, e_j) from x = (a_i, b_i, a_j, b_j).
Eigen::Vector4d edgeFeatures(const Vector8d& x) {
  Eigen::Vector4d e;
  e.head<2>() = x.segment<2>(2) - x.segment<2>(0);
  e.tail<2>() = x.segment<2>(6) - x.segment<2>(4);
  return e;
}

// x-space gradient/Hessian from feature-space ones for e = D x (D = [-I I 0 0; 0 0 -I I]).
ElementEval<8> liftEdgePair(double value, const Eigen::Vector4d& g, const Eigen::Matrix4d& H, HessianMode mode) {
  ElementEval<8> out;
  out.value = value;
  for (int s = 0; s < 2; ++s) {
    out.gradient.segment<2>(4 * s) = -g.segment<2>(2 * s);
    out.gradient.segment<2>(4 * s + 2) = g.segment<2>(2 * s);
  }
  if (mode == HessianMode::None) return out;
  // D^T H D: block (s, t) of H appears with signs (-,-), (-,+), (+,-), (+,+).
  for (int s = 0; s < 2; ++s)
    for (int t = 0; t < 2; ++t) {
      Eigen::Matrix2d block = H.block<2, 2>(2 * s, 2 * t);
      out.hessian.block<2, 2>(4 * s, 4 * t) = block;
      out.hessian.block<2, 2>(4 * s, 4 * t + 2) = -block;
      out.hessian.block<2, 2>(4 * s + 2, 4 * t) = -block;
      out.hessian.block<2, 2>(4 * s + 2, 4 * t + 2) = block;
    }
  return out;
}

// theta(e) = atan2(e_y, e_x): gradient and Hessian.
Eigen::Vector2d angleGradient(const Eigen::Vector2d& e) { return rot90(e) / e.squaredNorm(); }
Eigen::Matrix2d angleHessian(const Eigen::Vector2d& e) {
  const double n4 = e.squaredNorm() * e.squaredNorm();
  Eigen::Matrix2d H;
  H << 2 * e[0] * e[1], e[1] * e[1] - e[0] * e[0], e[1] * e[1] - e[0] * e[0], -2 * e[0] * e[1];
  return H / n4;
}

// exp(4 i theta(z)) without atan2.
std::complex<double> unitPower4(std::complex<double> z) {
  std::complex<double> z2 = z * z;
  std::complex<double> z4 = z2 * z2;
  return z4 / std::abs(z4);
}

}  // namespace

TriangleRest makeTriangleRest(const Eigen::Vector2d& x0, const Eigen::Vector2d& x1, const Eigen::Vector2d& x2) {
  TriangleRest rest;
  const std::array<Eigen::Vector2d, 3> x{x0, x1, x2};
  Eigen::Vector2d a = x1 - x0, b = x2 - x0;
  rest.area = 0.5 * (a[0] * b[1] - a[1] * b[0]);
  if (!(rest.area > 0)) {
    rest.area = 0;
    for (auto& g : rest.grad) g.setZero();
    return rest;
  }
  for (int i = 0; i < 3; ++i) {
    rest.grad[i] = rot90(x[(i + 2) % 3] - x[(i + 1) % 3]) / (2 * rest.area);
    rest.B(0, 2 * i) = rest.grad[i][0];
    rest.B(1, 2 * i) = rest.grad[i][1];
    rest.B(2, 2 * i + 1) = rest.grad[i][0];
    rest.B(3, 2 * i + 1) = rest.grad[i][1];
  }
  return rest;
}

Eigen::Matrix2d triangleJacobian(const TriangleRest& rest, const Vector6d& x) {
  Eigen::Vector4d j = rest.B * x;
  Eigen::Matrix2d J;
  J << j[0], j[1], j[2], j[3];
  return J;
}

ElementEval<4> symmetricDirichletOfJ(const Eigen::Vector4d& j, HessianMode mode, bool projectByEigenSolve) {
  ElementEval<4> out;
  const double d = j[0] * j[3] - j[1] * j[2];
  if (!(d > 0)) {
    out.value = std::numeric_limits<double>::infinity();
    return out;
  }
  const double I1 = j.squaredNorm();
  const double id = 1.0 / d, id2 = id * id, id3 = id2 * id, id4 = id2 * id2;
  const Eigen::Vector4d gd(j[3], -j[2], -j[1], j[0]);
  out.value = I1 * (1 + id2);
  out.gradient = 2 * (1 + id2) * j - 2 * I1 * id3 * gd;
  if (mode == HessianMode::None) return out;
  Eigen::Matrix4d P;
  P << 0, 0, 0, 1, 0, 0, -1, 0, 0, -1, 0, 0, 1, 0, 0, 0;
  out.hessian = 2 * (1 + id2) * Eigen::Matrix4d::Identity() - 4 * id3 * (j * gd.transpose() + gd * j.transpose()) +
                6 * I1 * id4 * gd * gd.transpose() - 2 * I1 * id3 * P;
  if (mode == HessianMode::Projected) {
    if (projectByEigenSolve) {
      out.hessian = projectPsd<4>(out.hessian);
    } else {
      // Closed form (ALGORITHMS 6.3): only the twist eigenvalue 2 - 2 (I1 - d) / d^3 can
      // be negative; its eigenvector is R90 times the polar rotation of J.
      const double twist = 2 - 2 * (I1 - d) * id3;
      if (twist < 0) {
        const double phi = std::atan2(j[2] - j[1], j[0] + j[3]);
        const double s = std::sin(phi), c = std::cos(phi);
        const Eigen::Vector4d q = Eigen::Vector4d(-s, -c, c, -s) / std::sqrt(2.0);
        out.hessian -= twist * q * q.transpose();
      }
    }
  }
  return out;
}

ElementEval<6> symmetricDirichlet(const TriangleRest& rest, const Vector6d& x, HessianMode mode,
                                  bool projectByEigenSolve) {
  ElementEval<6> out;
  if (!(rest.area > 0)) return out;
  const Eigen::Vector4d j = rest.B * x;
  ElementEval<4> inJ = symmetricDirichletOfJ(j, mode, projectByEigenSolve);
  out.value = rest.area * inJ.value;
  if (!std::isfinite(out.value)) return out;
  out.gradient = rest.area * rest.B.transpose() * inJ.gradient;
  if (mode != HessianMode::None) out.hessian = rest.area * rest.B.transpose() * inJ.hessian * rest.B;
  return out;
}

ElementEval<8> anglePenalty(const Vector8d& x, HessianMode mode) {
  const Eigen::Vector4d e = edgeFeatures(x);
  const Eigen::Vector2d ei = e.head<2>(), ej = e.tail<2>();
  if (ei.squaredNorm() == 0 || ej.squaredNorm() == 0) return {};
  // exp(4 i Delta) with Delta = theta_i - theta_j.
  std::complex<double> w = std::complex<double>(ei[0], ei[1]) * std::conj(std::complex<double>(ej[0], ej[1]));
  std::complex<double> z = unitPower4(w);
  const double c4 = z.real(), s4 = z.imag();
  Eigen::Vector4d gamma;
  gamma.head<2>() = angleGradient(ei);
  gamma.tail<2>() = -angleGradient(ej);
  const double value = 1 - c4;
  Eigen::Vector4d g = 4 * s4 * gamma;
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  if (mode != HessianMode::None) {
    H = 16 * c4 * gamma * gamma.transpose();
    H.block<2, 2>(0, 0) += 4 * s4 * angleHessian(ei);
    H.block<2, 2>(2, 2) -= 4 * s4 * angleHessian(ej);
    if (mode == HessianMode::Projected) H = projectPsd<4>(H);
  }
  return liftEdgePair(value, g, H, mode);
}

ElementEval<8> lengthPenalty(const Vector8d& x, HessianMode mode) {
  const Eigen::Vector4d e = edgeFeatures(x);
  const Eigen::Vector2d ei = e.head<2>(), ej = e.tail<2>();
  const double s = ei.squaredNorm() - ej.squaredNorm();
  Eigen::Vector4d g;
  g.head<2>() = 4 * s * ei;
  g.tail<2>() = -4 * s * ej;
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  if (mode != HessianMode::None) {
    Eigen::Vector4d a;
    a.head<2>() = ei;
    a.tail<2>() = -ej;
    H = 8 * a * a.transpose();
    H.block<2, 2>(0, 0) += 4 * s * Eigen::Matrix2d::Identity();
    H.block<2, 2>(2, 2) -= 4 * s * Eigen::Matrix2d::Identity();
    if (mode == HessianMode::Projected) H = projectPsd<4>(H);
  }
  return liftEdgePair(s * s, g, H, mode);
}

int nearestQuarterTurn(const Eigen::Vector2d& ei, const Eigen::Vector2d& ej) {
  // arg(e_j conj(e_i)) = theta_j - theta_i.
  std::complex<double> w = std::complex<double>(ej[0], ej[1]) * std::conj(std::complex<double>(ei[0], ei[1]));
  if (w == 0.0) return 0;
  int k = static_cast<int>(std::lround(std::arg(w) / (0.5 * kPi)));
  return ((k % 4) + 4) % 4;
}

ElementEval<8> translationPenalty(const Vector8d& x, int k, HessianMode mode) {
  const Eigen::Matrix2d R = quarterTurns(k);
  // t = T x: t_a = a_j - R a_i, t_b = b_j - R b_i.
  Eigen::Matrix<double, 4, 8> T = Eigen::Matrix<double, 4, 8>::Zero();
  T.block<2, 2>(0, 0) = -R;
  T.block<2, 2>(0, 4) = Eigen::Matrix2d::Identity();
  T.block<2, 2>(2, 2) = -R;
  T.block<2, 2>(2, 6) = Eigen::Matrix2d::Identity();
  const Eigen::Vector4d t = T * x;
  ElementEval<8> out;
  Eigen::Vector4d g, h;
  for (int c = 0; c < 4; ++c) {
    const double a = 2 * kPi * t[c];
    out.value += 0.5 * (1 - std::cos(a));
    g[c] = kPi * std::sin(a);
    h[c] = 2 * kPi * kPi * std::cos(a);
    if (mode == HessianMode::Projected) h[c] = std::max(h[c], 0.0);
  }
  out.gradient = T.transpose() * g;
  if (mode != HessianMode::None) out.hessian = T.transpose() * h.asDiagonal() * T;
  return out;
}

ElementEval<2> integerPointPenalty(const Eigen::Vector2d& x, HessianMode mode) {
  ElementEval<2> out;
  for (int c = 0; c < 2; ++c) {
    const double a = 2 * kPi * x[c];
    out.value += 1 - std::cos(a);
    out.gradient[c] = 2 * kPi * std::sin(a);
    if (mode != HessianMode::None) {
      double h = 4 * kPi * kPi * std::cos(a);
      out.hessian(c, c) = mode == HessianMode::Projected ? std::max(h, 0.0) : h;
    }
  }
  return out;
}

namespace {
// weight * (1 - cos 4 theta(e)) of the linear image e = M x: zero when e is parallel to
// a grid axis (the comb's direction term and the boundary / feature alignment).
ElementEval<6> axisPenaltyOfLinear(const Eigen::Matrix<double, 2, 6>& M, double weight, const Vector6d& x,
                                   HessianMode mode) {
  ElementEval<6> out;
  const Eigen::Vector2d e = M * x;
  if (e.squaredNorm() == 0) return out;
  std::complex<double> z = unitPower4(std::complex<double>(e[0], e[1]));
  const double c4 = z.real(), s4 = z.imag();
  const Eigen::Vector2d gt = angleGradient(e);
  out.value = weight * (1 - c4);
  out.gradient = weight * 4 * s4 * M.transpose() * gt;
  if (mode != HessianMode::None) {
    Eigen::Matrix2d H = weight * (16 * c4 * gt * gt.transpose() + 4 * s4 * angleHessian(e));
    if (mode == HessianMode::Projected) H = projectPsd<2>(H);
    out.hessian = M.transpose() * H * M;
  }
  return out;
}
}  // namespace

ElementEval<6> directionPenalty(const TriangleRest& rest, const Eigen::Vector2d& d, const Vector6d& x, HessianMode mode) {
  if (!(rest.area > 0)) return {};
  // e = J d = M x.
  Eigen::Matrix<double, 2, 6> M = Eigen::Matrix<double, 2, 6>::Zero();
  for (int i = 0; i < 3; ++i) {
    M(0, 2 * i) = rest.grad[i].dot(d);
    M(1, 2 * i + 1) = rest.grad[i].dot(d);
  }
  return axisPenaltyOfLinear(M, rest.area, x, mode);
}

ElementEval<6> edgeAlignmentPenalty(int from, int to, const Vector6d& x, HessianMode mode) {
  // e = x_to - x_from.
  Eigen::Matrix<double, 2, 6> M = Eigen::Matrix<double, 2, 6>::Zero();
  M.block<2, 2>(0, 2 * from) = -Eigen::Matrix2d::Identity();
  M.block<2, 2>(0, 2 * to) += Eigen::Matrix2d::Identity();
  return axisPenaltyOfLinear(M, 1.0, x, mode);
}

double flipFreeStep(const Eigen::Matrix2d& X, const Eigen::Matrix2d& D) {
  const double inf = std::numeric_limits<double>::infinity();
  const double a = D.determinant();
  const double c = X.determinant();
  const double b = X(0, 0) * D(1, 1) + D(0, 0) * X(1, 1) - X(0, 1) * D(1, 0) - D(0, 1) * X(1, 0);
  if (!(c > 0)) return 0.0;
  if (std::fabs(a) <= 1e-12 * (std::fabs(b) + std::fabs(c))) {
    if (b < 0) return -c / b;
    return inf;
  }
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return inf;
  const double q = -0.5 * (b + (b >= 0 ? 1.0 : -1.0) * std::sqrt(disc));
  double best = inf;
  for (double r : {q / a, q != 0 ? c / q : inf})
    if (r > 0 && r < best) best = r;
  return best;
}

double flipFreeStep(const Vector6d& x, const Vector6d& d) {
  Eigen::Matrix2d X, D;
  X.col(0) = x.segment<2>(2) - x.segment<2>(0);
  X.col(1) = x.segment<2>(4) - x.segment<2>(0);
  D.col(0) = d.segment<2>(2) - d.segment<2>(0);
  D.col(1) = d.segment<2>(4) - d.segment<2>(0);
  return flipFreeStep(X, D);
}

}  // namespace quadcage::smooth
