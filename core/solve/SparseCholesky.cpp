#include "solve/SparseCholesky.h"

#include <Eigen/SparseCholesky>
#ifdef QUADCAGE_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace quadcage {

struct SparseCholesky::Impl {
#ifdef QUADCAGE_HAVE_CHOLMOD
  Impl() { factor.cholmod().print = 0; }  // failures are reported through factored()
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> factor;
#else
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> factor;
#endif
  bool factored = false;
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) {}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  impl_->factor.analyzePattern(A);
  impl_->factored = false;
}

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  impl_->factor.factorize(A);
  impl_->factored = impl_->factor.info() == Eigen::Success;
#ifndef QUADCAGE_HAVE_CHOLMOD
  // LDL^T succeeds on indefinite matrices too; positive definiteness is what callers need.
  impl_->factored = impl_->factored && (impl_->factor.vectorD().array() > 0).all();
#endif
  return impl_->factored;
}

bool SparseCholesky::compute(const Eigen::SparseMatrix<double>& A) {
  analyze(A);
  return factorize(A);
}

bool SparseCholesky::factored() const { return impl_->factored; }

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& rhs) const { return impl_->factor.solve(rhs); }
Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& rhs) const { return impl_->factor.solve(rhs); }

}  // namespace quadcage
