#include "solve/SparseCholesky.h"

#include "solve/ThreadPolicy.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>
#ifdef QUADCAGE_HAVE_CHOLMOD
#include <cholmod.h>
#else
#include <Eigen/SparseCholesky>
#endif

namespace quadcage {

#ifdef QUADCAGE_HAVE_CHOLMOD

// CHOLMOD directly (not through Eigen's wrapper): the analysis with a constrained
// ordering and the factor's trailing block need the cholmod_factor itself.
struct SparseCholesky::Impl {
  cholmod_common common;
  cholmod_factor* factor = nullptr;
  int trailing = 0;  // variables the analysis put last
  bool analysed = false;
  bool factored = false;
  bool simplicial = false;  // setSimplicial
  bool wide = false;        // setWideSupernodes
  bool symmetric = false;   // setExactlySymmetric

  // The factor kind for the next analysis.
  void chooseKind() {
    common.supernodal = simplicial ? CHOLMOD_SIMPLICIAL : CHOLMOD_SUPERNODAL;
    common.final_ll = simplicial ? 1 : 0;  // LL^T either way (the supernodal one always is)
    // Supernode amalgamation: CHOLMOD's defaults, or the wide setting (see the header).
    const size_t nrelax[2][3] = {{4, 16, 48}, {16, 64, 256}};
    const double zrelax[2][3] = {{0.8, 0.1, 0.05}, {0.8, 0.3, 0.1}};
    for (int k = 0; k < 3; ++k) {
      common.nrelax[k] = nrelax[wide ? 1 : 0][k];
      common.zrelax[k] = zrelax[wide ? 1 : 0][k];
    }
  }

  Impl() {
    cholmod_start(&common);
    common.print = 0;  // failures are reported through factored()
    common.supernodal = CHOLMOD_SUPERNODAL;
    common.final_asis = 1;  // keep the supernodal LL^T
  }
  ~Impl() {
    if (factor) cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }

  // A view of the lower triangle (stype -1: CHOLMOD ignores the upper entries), or of
  // the upper one (stype 1).
  static cholmod_sparse view(const Eigen::SparseMatrix<double>& A, bool upper = false) {
    cholmod_sparse s{};
    s.nrow = size_t(A.rows());
    s.ncol = size_t(A.cols());
    s.nzmax = size_t(A.nonZeros());
    s.p = const_cast<int*>(A.outerIndexPtr());
    s.i = const_cast<int*>(A.innerIndexPtr());
    s.nz = A.isCompressed() ? nullptr : const_cast<int*>(A.innerNonZeroPtr());
    s.x = const_cast<double*>(A.valuePtr());
    s.stype = upper ? 1 : -1;
    s.itype = CHOLMOD_INT;
    s.xtype = CHOLMOD_REAL;
    s.dtype = CHOLMOD_DOUBLE;
    s.sorted = 1;
    s.packed = A.isCompressed() ? 1 : 0;
    return s;
  }

  void reset() {
    if (factor) cholmod_free_factor(&factor, &common);
    factor = nullptr;
    trailing = 0;
    analysed = factored = false;
  }

  cholmod_dense* solveDense(const double* data, Eigen::Index rows, Eigen::Index cols) const {
    cholmod_dense b{};
    b.nrow = size_t(rows);
    b.ncol = size_t(cols);
    b.nzmax = size_t(rows * cols);
    b.d = size_t(rows);
    b.x = const_cast<double*>(data);
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    return cholmod_solve(CHOLMOD_A, factor, &b, const_cast<cholmod_common*>(&common));
  }
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) { applyDenseThreadPolicy(); }
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) { analyze(A, {}); }

void SparseCholesky::setSimplicial(bool simplicial) { impl_->simplicial = simplicial; }
void SparseCholesky::setWideSupernodes(bool wide) { impl_->wide = wide; }
void SparseCholesky::setExactlySymmetric(bool symmetric) { impl_->symmetric = symmetric; }

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A, const std::vector<int>& last) {
  impl_->reset();
  impl_->chooseKind();
  cholmod_sparse a = Impl::view(A);
  cholmod_common& c = impl_->common;
  const int n = int(A.rows());
  if (!last.empty() && int(last.size()) < n) {
    std::vector<int> member(size_t(n), 0), permutation(static_cast<size_t>(n), 0);
    for (int v : last) member[size_t(v)] = 1;
    if (cholmod_camd(&a, nullptr, 0, member.data(), permutation.data(), &c)) {
      // Exactly this order: a postorder of the elimination tree could move columns past
      // the constrained ones.
      const int methods = c.nmethods, ordering = c.method[0].ordering, postorder = c.postorder;
      c.nmethods = 1;
      c.method[0].ordering = CHOLMOD_GIVEN;
      c.postorder = 0;
      impl_->factor = cholmod_analyze_p(&a, permutation.data(), nullptr, 0, &c);
      c.nmethods = methods;
      c.method[0].ordering = ordering;
      c.postorder = postorder;
      if (impl_->factor) {
        const int* perm = static_cast<const int*>(impl_->factor->Perm);
        bool trailingIsLast = true;
        for (int k = n - int(last.size()); k < n && trailingIsLast; ++k) trailingIsLast = member[size_t(perm[k])] == 1;
        impl_->trailing = trailingIsLast ? int(last.size()) : 0;
      }
    }
  }
  if (!impl_->factor) impl_->factor = cholmod_analyze(&a, &c);
  impl_->analysed = impl_->factor != nullptr;
}

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  impl_->factored = false;
  if (!impl_->factor) return false;
  cholmod_sparse a = Impl::view(A, impl_->symmetric && impl_->factor->is_super);
  const SerialOpenMpRegions serial;  // see ThreadPolicy.h
  cholmod_factorize(&a, impl_->factor, &impl_->common);
  impl_->factored = impl_->common.status >= CHOLMOD_OK && impl_->factor->minor == impl_->factor->n;
  return impl_->factored;
}

bool SparseCholesky::compute(const Eigen::SparseMatrix<double>& A) {
  analyze(A);
  return factorize(A);
}

bool SparseCholesky::analysed() const { return impl_->analysed; }
bool SparseCholesky::factored() const { return impl_->factored; }

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& rhs) const {
  cholmod_dense* x = impl_->solveDense(rhs.data(), rhs.size(), 1);
  if (!x) return Eigen::VectorXd::Constant(rhs.size(), std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXd result = Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x), rhs.size());
  cholmod_free_dense(&x, &impl_->common);
  return result;
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& rhs) const {
  cholmod_dense* x = impl_->solveDense(rhs.data(), rhs.rows(), rhs.cols());
  if (!x) return Eigen::MatrixXd::Constant(rhs.rows(), rhs.cols(), std::numeric_limits<double>::quiet_NaN());
  Eigen::MatrixXd result(rhs.rows(), rhs.cols());
  for (Eigen::Index col = 0; col < rhs.cols(); ++col)
    result.col(col) =
        Eigen::Map<const Eigen::VectorXd>(static_cast<const double*>(x->x) + col * Eigen::Index(x->d), rhs.rows());
  cholmod_free_dense(&x, &impl_->common);
  return result;
}

bool SparseCholesky::inverseOfTrailing(const std::vector<int>& variables, Eigen::MatrixXd& H) const {
  const cholmod_factor* L = impl_->factor;
  const int k = int(variables.size());
  if (!impl_->factored || !L || !L->is_ll || k == 0 || impl_->trailing != k) return false;
  const int n = int(L->n), first = n - k;
  const int* perm = static_cast<const int*>(L->Perm);
  std::vector<int> position(static_cast<size_t>(n), -1);  // variable -> index into `variables`
  for (int t = 0; t < k; ++t) position[size_t(variables[size_t(t)])] = t;
  std::vector<int> order(static_cast<size_t>(k), -1);  // trailing column -> index into `variables`
  for (int t = 0; t < k; ++t) {
    order[size_t(t)] = position[size_t(perm[first + t])];
    if (order[size_t(t)] < 0) return false;  // another set was put last
  }
  // L_tt from the columns (simplicial) or supernodes that hold the trailing columns
  // (their rows are trailing too).
  Eigen::MatrixXd Ltt = Eigen::MatrixXd::Zero(k, k);
  if (!L->is_super) {
    const int* Lp = static_cast<const int*>(L->p);
    const int* Li = static_cast<const int*>(L->i);
    const int* Lnz = static_cast<const int*>(L->nz);
    const double* Lx = static_cast<const double*>(L->x);
    for (int j = first; j < n; ++j)
      for (int p = Lp[j]; p < Lp[j] + Lnz[j]; ++p) Ltt(Li[p] - first, j - first) = Lx[p];
  }
  const int* super = static_cast<const int*>(L->super);
  const int* pi = static_cast<const int*>(L->pi);
  const int* px = static_cast<const int*>(L->px);
  const int* rows = static_cast<const int*>(L->s);
  const double* x = static_cast<const double*>(L->x);
  for (size_t s = 0; L->is_super && s < L->nsuper; ++s) {
    const int k1 = super[s], k2 = super[s + 1];
    if (k2 <= first) continue;
    const int nsrow = pi[s + 1] - pi[s];
    for (int c = std::max(0, first - k1); c < k2 - k1; ++c)
      for (int r = c; r < nsrow; ++r)
        Ltt(rows[pi[s] + r] - first, k1 + c - first) = x[px[s] + r + size_t(c) * size_t(nsrow)];
  }
  // (L L^T)^-1 = L^-T L^-1.
  Eigen::MatrixXd inverseL = Eigen::MatrixXd::Identity(k, k);
  Ltt.triangularView<Eigen::Lower>().solveInPlace(inverseL);
  const Eigen::MatrixXd trailingInverse = inverseL.transpose() * inverseL;
  H.resize(k, k);
  for (int a = 0; a < k; ++a)
    for (int b = 0; b < k; ++b) H(order[size_t(a)], order[size_t(b)]) = trailingInverse(a, b);
  return true;
}

long long SparseCholesky::factorNonZeros() const {
  const cholmod_factor* L = impl_->factor;
  if (!L) return 0;
  return L->is_super ? (long long)L->xsize : (long long)L->nzmax;
}

#else  // Eigen's SimplicialLDLT

struct SparseCholesky::Impl {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> factor;
  bool analysed = false;
  bool factored = false;
};

SparseCholesky::SparseCholesky() : impl_(std::make_unique<Impl>()) { applyDenseThreadPolicy(); }
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::setSimplicial(bool) {}
void SparseCholesky::setWideSupernodes(bool) {}
void SparseCholesky::setExactlySymmetric(bool) {}

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  impl_->factor.analyzePattern(A);
  impl_->analysed = true;
  impl_->factored = false;
}

void SparseCholesky::analyze(const Eigen::SparseMatrix<double>& A, const std::vector<int>&) { analyze(A); }

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  impl_->factor.factorize(A);
  // LDL^T succeeds on indefinite matrices too; positive definiteness is what callers need.
  impl_->factored = impl_->factor.info() == Eigen::Success && (impl_->factor.vectorD().array() > 0).all();
  return impl_->factored;
}

bool SparseCholesky::compute(const Eigen::SparseMatrix<double>& A) {
  analyze(A);
  return factorize(A);
}

bool SparseCholesky::analysed() const { return impl_->analysed; }
bool SparseCholesky::factored() const { return impl_->factored; }

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& rhs) const { return impl_->factor.solve(rhs); }
Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& rhs) const { return impl_->factor.solve(rhs); }

bool SparseCholesky::inverseOfTrailing(const std::vector<int>&, Eigen::MatrixXd&) const { return false; }

long long SparseCholesky::factorNonZeros() const { return impl_->factored ? impl_->factor.matrixL().nestedExpression().nonZeros() : 0; }

#endif

}  // namespace quadcage
