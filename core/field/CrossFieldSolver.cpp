#include "field/CrossFieldSolver.h"

#include <Eigen/SparseCore>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>

#include "solve/SparseCholesky.h"

namespace quadcage {

const char* toString(FieldSolverKind kind) { return kind == FieldSolverKind::Miq ? "miq" : "complex"; }

namespace {

constexpr double kFree = std::numeric_limits<double>::quiet_NaN();
bool isFixed(double value) { return !std::isnan(value); }

// What every solver needs before it runs: fixed angles (constraints, faces outside the
// scope, one gauge face per unconstrained component) and the Dijkstra forest grown
// from the fixed faces over the free ones (thesis 2.1 "Voronoi" gauge reduction).
struct FieldSetup {
  std::vector<double> fixedTheta;  // per face: NaN when free
  std::vector<char> outside;       // per face: outside the scope
  std::vector<int> parentEdge;     // per face: forest edge through which it was reached, -1 for roots
  std::vector<int> reachOrder;     // faces in Dijkstra order
  int fixedFaces = 0;
  int gaugeFaces = 0;
};

FieldSetup prepare(const TriMesh& mesh, const SurfaceGeometry& geometry, const FieldConstraints& constraints,
                   const FieldScope& scope, const CrossField* current) {
  const size_t nf = mesh.n_faces();
  FieldSetup s;
  s.fixedTheta.assign(nf, kFree);
  s.outside.assign(nf, 0);
  if (!scope.faceFree.empty()) {
    if (scope.faceFree.size() != nf) throw std::invalid_argument("field scope: one flag per face expected");
    if (!current || current->theta.size() != nf || current->periodJump.size() != mesh.n_edges())
      throw std::invalid_argument("field scope: a current field for the fixed faces is required");
    for (size_t f = 0; f < nf; ++f)
      if (!scope.faceFree[f]) {
        s.outside[f] = 1;
        s.fixedTheta[f] = current->theta[f];
      }
  }
  for (const FaceDirection& d : constraints.directions)
    if (!s.outside[d.face]) s.fixedTheta[d.face] = d.theta;
  // A face without area has no frame: it follows its neighbours; never fix it.
  s.parentEdge.assign(nf, -1);
  std::vector<double> distance(nf, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  // Only fixed faces next to a free one can root a forest edge; the others (most of
  // the mesh for a local scope) are done at once instead of passing the queue, which
  // pops equal distances by face index, so the forest is the same.
  std::vector<char> done(nf, 0);
  for (size_t f = 0; f < nf; ++f)
    if (isFixed(s.fixedTheta[f])) {
      ++s.fixedFaces;
      bool freeNeighbour = false;
      for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
        auto g = h.opp().face();
        freeNeighbour = freeNeighbour || (g.is_valid() && !isFixed(s.fixedTheta[g.idx()]));
      }
      distance[f] = 0;
      if (freeNeighbour) queue.push({0.0, static_cast<int>(f)});
      else done[f] = 1;
    }
  size_t nextSeed = 0;
  while (true) {
    while (!queue.empty()) {
      auto [d, f] = queue.top();
      queue.pop();
      if (done[f]) continue;
      done[f] = 1;
      s.reachOrder.push_back(f);
      for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
        auto g = h.opp().face();
        if (!g.is_valid() || done[g.idx()] || isFixed(s.fixedTheta[g.idx()])) continue;
        double nd = d + geometry.dualLength[h.edge().idx()];
        if (nd < distance[g.idx()]) {
          distance[g.idx()] = nd;
          s.parentEdge[g.idx()] = h.edge().idx();
          queue.push({nd, g.idx()});
        }
      }
    }
    // A component no constraint reached: fix one face (the gauge).
    while (nextSeed < nf && done[nextSeed]) ++nextSeed;
    if (nextSeed >= nf) break;
    s.fixedTheta[nextSeed] = current && current->theta.size() == nf ? current->theta[nextSeed] : 0.0;
    ++s.gaugeFaces;
    distance[nextSeed] = 0;
    queue.push({0.0, static_cast<int>(nextSeed)});
  }
  return s;
}

// Period jump that every solver must keep on edges between two fixed faces.
int fixedPairJump(const SurfaceGeometry& geometry, const FieldSetup& setup, const CrossField* current, int edge,
                  int f, int g) {
  if (current && setup.outside[f] && setup.outside[g]) return current->periodJump[edge];
  return static_cast<int>(std::lround((setup.fixedTheta[g] - setup.fixedTheta[f] - geometry.kappa[edge]) / M_PI_2));
}

// Rotates every free face's angle by quarter turns so that forest edges have p = 0
// (the gauge the MIQ solve uses), then takes the principal matching elsewhere.
void combAlongForest(const TriMesh& mesh, const SurfaceGeometry& geometry, const FieldSetup& setup,
                     CrossField& field) {
  for (int f : setup.reachOrder) {
    int e = setup.parentEdge[f];
    if (e < 0) continue;
    auto edge = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(e)), mesh);
    int a = edge.h0().face().idx(), b = edge.h1().face().idx();
    if (b == f) {  // parent a -> f: want theta_f ~ theta_a + kappa
      double k = std::round((field.theta[f] - field.theta[a] - geometry.kappa[e]) / M_PI_2);
      field.theta[f] -= M_PI_2 * k;
    } else {  // parent b, f = a: want theta_b ~ theta_f + kappa
      double k = std::round((field.theta[b] - field.theta[f] - geometry.kappa[e]) / M_PI_2);
      field.theta[f] += M_PI_2 * k;
    }
  }
  principalMatching(mesh, geometry, field);
}

struct Triplets {
  std::vector<Eigen::Triplet<double>> entries;
  void add(int i, int j, double v) { entries.emplace_back(i, j, v); }
};

CrossField solveComplex(const TriMesh& mesh, const SurfaceGeometry& geometry, const FieldSetup& setup) {
  const size_t nf = mesh.n_faces();
  std::vector<int> var(nf, -1);
  int n = 0;
  for (size_t f = 0; f < nf; ++f)
    if (!isFixed(setup.fixedTheta[f])) var[f] = n++;
  CrossField field;
  field.theta.assign(nf, 0.0);
  for (size_t f = 0; f < nf; ++f)
    if (isFixed(setup.fixedTheta[f])) field.theta[f] = setup.fixedTheta[f];
  const bool unconstrained = setup.fixedFaces == 0;
  if (unconstrained) {
    // Smallest eigenvector of the connection Laplacian: all faces are unknowns.
    n = 0;
    for (size_t f = 0; f < nf; ++f) var[f] = n++;
  }
  if (n > 0) {
    // Real embedding of u = a + ib per face: unknowns (a_f, b_f) at 2 var, 2 var + 1.
    Triplets t;
    t.entries.reserve(18 * mesh.n_edges());
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
    for (auto e : mesh.edges()) {
      if (e.is_boundary()) continue;
      int f = e.h0().face().idx(), g = e.h1().face().idx();
      double c = std::cos(4 * geometry.kappa[e.idx()]), s = std::sin(4 * geometry.kappa[e.idx()]);
      // Residual u_g - r u_f: rows (a_g - c a_f + s b_f) and (b_g - s a_f - c b_f).
      struct Term { int face; int part; double coef; };
      const Term rows[2][3] = {{{g, 0, 1.0}, {f, 0, -c}, {f, 1, s}}, {{g, 1, 1.0}, {f, 0, -s}, {f, 1, -c}}};
      for (const auto& row : rows) {
        double constant = 0;
        for (const Term& term : row) {
          if (var[term.face] >= 0) continue;
          double theta = setup.fixedTheta[term.face];
          constant += term.coef * (term.part == 0 ? std::cos(4 * theta) : std::sin(4 * theta));
        }
        for (const Term& x : row) {
          if (var[x.face] < 0) continue;
          int ix = 2 * var[x.face] + x.part;
          for (const Term& y : row) {
            if (var[y.face] < 0) continue;
            t.add(ix, 2 * var[y.face] + y.part, x.coef * y.coef);
          }
          rhs[ix] -= x.coef * constant;
        }
      }
    }
    Eigen::SparseMatrix<double> A(2 * n, 2 * n);
    A.setFromTriplets(t.entries.begin(), t.entries.end());
    Eigen::VectorXd mass(2 * n);
    for (size_t f = 0; f < nf; ++f)
      if (var[f] >= 0) mass[2 * var[f]] = mass[2 * var[f] + 1] = std::max(geometry.frames[f].area, 1e-300);
    Eigen::VectorXd x;
    SparseCholesky cholesky;
    if (unconstrained) {
      // Inverse power iteration with a tiny shift: A is singular when a parallel field exists.
      double shift = 1e-9 * A.diagonal().sum() / mass.sum();
      Eigen::SparseMatrix<double> shifted = A;
      for (int i = 0; i < 2 * n; ++i) shifted.coeffRef(i, i) += shift * mass[i];
      if (!cholesky.compute(shifted)) throw std::runtime_error("complex field: factorisation failed");
      x = Eigen::VectorXd::Ones(2 * n);
      for (int iteration = 0; iteration < 300; ++iteration) {
        x = cholesky.solve(Eigen::VectorXd(mass.cwiseProduct(x)));
        x /= std::sqrt(x.dot(mass.cwiseProduct(x)));
      }
    } else {
      for (int i = 0; i < 2 * n; ++i) A.coeffRef(i, i) += 1e-12 * mass[i];  // faces cut off from every constraint
      if (!cholesky.compute(A)) throw std::runtime_error("complex field: factorisation failed");
      x = cholesky.solve(rhs);
    }
    for (size_t f = 0; f < nf; ++f)
      if (var[f] >= 0) field.theta[f] = std::atan2(x[2 * var[f] + 1], x[2 * var[f]]) / 4.0;
  }
  return field;
}

CrossField solveMiq(const TriMesh& mesh, const SurfaceGeometry& geometry, const FieldSetup& setup,
                    const CrossField* current, const CrossFieldOptions& options, const CrossField* warm,
                    CrossFieldResult& result) {
  const size_t nf = mesh.n_faces(), ne = mesh.n_edges();
  std::vector<int> thetaVar(nf, -1), jumpVar(ne, -1);
  std::vector<int> jumpValue(ne, 0);
  std::vector<char> isForest(ne, 0);
  for (size_t f = 0; f < nf; ++f)
    if (setup.parentEdge[f] >= 0) isForest[setup.parentEdge[f]] = 1;
  int n = 0;
  for (size_t f = 0; f < nf; ++f)
    if (!isFixed(setup.fixedTheta[f])) thetaVar[f] = n++;
  result.realVariables = n;
  std::vector<int> integers;
  for (auto e : mesh.edges()) {
    if (e.is_boundary()) continue;
    int f = e.h0().face().idx(), g = e.h1().face().idx();
    if (isFixed(setup.fixedTheta[f]) && isFixed(setup.fixedTheta[g])) {
      jumpValue[e.idx()] = fixedPairJump(geometry, setup, current, e.idx(), f, g);
    } else if (isForest[e.idx()]) {
      jumpValue[e.idx()] = 0;
    } else if (warm && std::fabs(matchingResidual(geometry, *warm, e.idx(), mesh)) < options.warmStartTolerance) {
      jumpValue[e.idx()] = warm->periodJump[e.idx()];
    } else {
      jumpVar[e.idx()] = n;
      integers.push_back(n++);
    }
  }
  result.integerVariables = static_cast<int>(integers.size());

  // One residual row per interior edge: theta_f + kappa + pi/2 p - theta_g.
  // E = sum r^2 = x^T (B^T B) x + 2 c^T B x + c^T c  ->  A = 2 B^T B, b = -2 B^T c.
  Triplets t;
  t.entries.reserve(9 * ne);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (auto e : mesh.edges()) {
    if (e.is_boundary()) continue;
    int f = e.h0().face().idx(), g = e.h1().face().idx();
    int vars[3] = {thetaVar[f], thetaVar[g], jumpVar[e.idx()]};
    double coefs[3] = {1.0, -1.0, M_PI_2};
    double constant = geometry.kappa[e.idx()];
    if (vars[0] < 0) constant += setup.fixedTheta[f];
    if (vars[1] < 0) constant -= setup.fixedTheta[g];
    if (vars[2] < 0) constant += M_PI_2 * jumpValue[e.idx()];
    for (int i = 0; i < 3; ++i) {
      if (vars[i] < 0) continue;
      for (int j = 0; j < 3; ++j)
        if (vars[j] >= 0) t.add(vars[i], vars[j], 2 * coefs[i] * coefs[j]);
      b[vars[i]] -= 2 * coefs[i] * constant;
    }
  }
  CrossField field;
  field.theta.assign(nf, 0.0);
  field.periodJump = jumpValue;
  for (size_t f = 0; f < nf; ++f)
    if (isFixed(setup.fixedTheta[f])) field.theta[f] = setup.fixedTheta[f];
  if (n == 0) return field;
  MixedIntegerProblem problem;
  problem.A.resize(n, n);
  problem.A.setFromTriplets(t.entries.begin(), t.entries.end());
  problem.b = b;
  problem.integerVariables = integers;
  result.solver = solveMixedInteger(problem, options.mixedInteger);
  if (!result.solver.success) throw std::runtime_error("cross field: mixed-integer solve failed: " + result.solver.message);
  const Eigen::VectorXd& x = result.solver.x;
  for (size_t f = 0; f < nf; ++f)
    if (thetaVar[f] >= 0) field.theta[f] = x[thetaVar[f]];
  for (size_t e = 0; e < ne; ++e)
    if (jumpVar[e] >= 0) field.periodJump[e] = static_cast<int>(std::lround(x[jumpVar[e]]));
  return field;
}

}  // namespace

CrossFieldResult computeCrossField(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                   const FieldConstraints& constraints, const CrossFieldOptions& options,
                                   const FieldScope& scope, const CrossField* current) {
  auto start = std::chrono::steady_clock::now();
  CrossFieldResult result;
  FieldSetup setup = prepare(mesh, geometry, constraints, scope, current);
  result.fixedFaces = setup.fixedFaces;
  result.gaugeFaces = setup.gaugeFaces;
  auto keepOutsideJumps = [&](CrossField& field) {
    if (!current) return;
    for (auto e : mesh.edges()) {
      if (e.is_boundary()) continue;
      if (setup.outside[e.h0().face().idx()] && setup.outside[e.h1().face().idx()])
        field.periodJump[e.idx()] = current->periodJump[e.idx()];
    }
  };
  if (options.solver == FieldSolverKind::Complex) {
    result.field = solveComplex(mesh, geometry, setup);
    combAlongForest(mesh, geometry, setup, result.field);
    keepOutsideJumps(result.field);
  } else {
    CrossField warm;
    if (options.warmStart) {
      warm = solveComplex(mesh, geometry, setup);
      combAlongForest(mesh, geometry, setup, warm);
    }
    result.field = solveMiq(mesh, geometry, setup, current, options, options.warmStart ? &warm : nullptr, result);
  }
  result.indices = computeFieldIndices(mesh, geometry, result.field);
  result.energy = fieldEnergy(mesh, geometry, result.field);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace quadcage
