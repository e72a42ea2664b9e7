#pragma once
// Sparse symmetric positive-definite factorisation with the symbolic analysis kept:
// CHOLMOD's supernodal LL^T when built with it, Eigen's SimplicialLDLT otherwise.
// The heavy headers stay in the .cpp.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <vector>

namespace quadcage {

class SparseCholesky {
 public:
  SparseCholesky();
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  // Analyses from now on make a simplicial factor (CHOLMOD's up-looking LL^T) instead of
  // the supernodal one. On the small, very sparse systems of local remeshing (4k-17k
  // unknowns on armadillo) its numeric factorisation is about 9x faster: the supernodes
  // there are a few columns each, so BLAS calls and CHOLMOD's per-supernode OpenMP
  // regions cost more than the arithmetic. The round-off differs from the supernodal
  // factor. Without CHOLMOD (Eigen's SimplicialLDLT) there is nothing to switch.
  void setSimplicial(bool simplicial);

  // A: symmetric, both triangles or the lower one stored (only the lower is read).
  void analyze(const Eigen::SparseMatrix<double>& A);
  // The same with the fill-reducing ordering constrained to put `last` (distinct
  // variables) after all others (CHOLMOD: CAMD), so that the factor's trailing block is
  // the Schur complement onto them (see inverseOfTrailing). Without CHOLMOD: analyze(A).
  void analyze(const Eigen::SparseMatrix<double>& A, const std::vector<int>& last);
  bool factorize(const Eigen::SparseMatrix<double>& A);  // numeric only, after analyze
  bool compute(const Eigen::SparseMatrix<double>& A);    // analyze + factorize
  bool analysed() const;  // analyze() was called
  bool factored() const;
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;

  // (A^-1) restricted to `variables` (rows and columns in that order), from the trailing
  // block L_tt of the factor: A^-1 restricted = (L_tt L_tt^T)^-1. Needs a factor whose
  // analysis put exactly this set last; false (H untouched) otherwise, and always
  // without CHOLMOD.
  bool inverseOfTrailing(const std::vector<int>& variables, Eigen::MatrixXd& H) const;

  long long factorNonZeros() const;  // entries stored for L (0 if unknown)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadcage
