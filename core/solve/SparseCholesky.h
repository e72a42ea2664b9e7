#pragma once
// Sparse symmetric positive-definite factorisation with the symbolic analysis kept:
// CHOLMOD's supernodal LL^T when built with it, Eigen's SimplicialLDLT otherwise.
// The heavy headers stay in the .cpp.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>

namespace quadcage {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  // A: symmetric, both triangles or the lower one stored (only the lower is read).
  void analyze(const Eigen::SparseMatrix<double>& A);
  bool factorize(const Eigen::SparseMatrix<double>& A);  // numeric only, after analyze
  bool compute(const Eigen::SparseMatrix<double>& A);    // analyze + factorize
  bool factored() const;
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadcage
