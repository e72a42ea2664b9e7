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

  // Analyses from now on amalgamate supernodes more aggressively (CHOLMOD's nrelax
  // 16/64/256, zrelax 0.8/0.3/0.1 instead of 4/16/48, 0.8/0.1/0.05): explicit zeros in
  // exchange for fewer, wider supernodes. For the parametrization's reduced systems,
  // where thousands of columns share the long row pattern of the integer block ordered
  // last: on armadillo @2000 (86k unknowns, 436 integers) 9.5k supernodes become 3k and
  // a numeric factorisation takes about 0.6x the CPU (fewer BLAS calls, and fewer of
  // CHOLMOD's per-supernode OpenMP regions, each of which ends on a futex system call
  // even when inactive). The round-off differs from the default amalgamation.
  void setWideSupernodes(bool wide);

  // Factorisations from now on read the upper triangle instead of the lower one: for
  // matrices that store both triangles, exactly symmetric (values mirrored bit for bit).
  // With a fill-reducing ordering CHOLMOD's supernodal factorisation then transposes A
  // once per call (A(p,p)^T from the upper triangle) instead of twice (from the lower
  // one: A(p,p)^T, then its transpose); the permuted matrix, so the factor, is the same
  // bit for bit. The analysis still reads the lower triangle (the same ordering).
  // Simplicial factors and Eigen's fallback keep reading the lower one.
  void setExactlySymmetric(bool symmetric);

  // A: symmetric, both triangles or the lower one stored (only the lower is read, unless
  // setExactlySymmetric).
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
