#include "field/CrossFieldSolver.h"

#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <stdexcept>

#include "mesh/UnionFind.h"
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
  std::vector<char> done(nf, 0), freeNeighbour(nf, 0);
  for (size_t f = 0; f < nf; ++f)  // circulates the free faces only
    if (!isFixed(s.fixedTheta[f]))
      for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
        auto g = h.opp().face();
        if (g.is_valid()) freeNeighbour[g.idx()] = 1;
      }
  for (size_t f = 0; f < nf; ++f)
    if (isFixed(s.fixedTheta[f])) {
      ++s.fixedFaces;
      distance[f] = 0;
      if (freeNeighbour[f]) queue.push({0.0, static_cast<int>(f)});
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

// Calls fn(edge) for `edges` (ascending) or, when null, for every edge of the mesh.
template <class Fn>
void forEachEdge(const TriMesh& mesh, const std::vector<int>* edges, Fn fn) {
  if (!edges) {
    for (auto e : mesh.edges()) fn(e);
    return;
  }
  for (int e : *edges) fn(OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(e)), mesh));
}

// How the MIQ solve treats each edge's period jump.
enum class JumpKind : char { MeshBoundary, FixedPair, Forest, Free };
struct EdgeJumps {
  std::vector<JumpKind> kind;  // per edge
  std::vector<int> fixed;      // per edge: the jump of FixedPair edges (0 otherwise)
};

// scopeEdges (optional, with `current`): ascending, every edge of a face in the scope;
// every other edge lies between faces outside it and keeps current's jump (a mesh
// boundary edge among them is FixedPair with current's jump, 0, which acts as
// MeshBoundary does everywhere the kinds are read).
EdgeJumps classifyJumps(const TriMesh& mesh, const SurfaceGeometry& geometry, const FieldSetup& setup,
                        const CrossField* current, const std::vector<int>* scopeEdges = nullptr) {
  EdgeJumps j;
  std::vector<char> isForest(mesh.n_edges(), 0);
  for (int e : setup.parentEdge)
    if (e >= 0) isForest[e] = 1;
  if (scopeEdges && current) {
    j.kind.assign(mesh.n_edges(), JumpKind::FixedPair);
    j.fixed = current->periodJump;
  } else {
    j.kind.assign(mesh.n_edges(), JumpKind::MeshBoundary);
    j.fixed.assign(mesh.n_edges(), 0);
  }
  forEachEdge(mesh, scopeEdges && current ? scopeEdges : nullptr, [&](OpenMesh::SmartEdgeHandle e) {
    if (e.is_boundary()) {
      j.kind[e.idx()] = JumpKind::MeshBoundary;
      j.fixed[e.idx()] = 0;
      return;
    }
    int f = e.h0().face().idx(), g = e.h1().face().idx();
    if (isFixed(setup.fixedTheta[f]) && isFixed(setup.fixedTheta[g])) {
      j.kind[e.idx()] = JumpKind::FixedPair;
      j.fixed[e.idx()] = fixedPairJump(geometry, setup, current, e.idx(), f, g);
    } else {
      j.kind[e.idx()] = isForest[e.idx()] ? JumpKind::Forest : JumpKind::Free;
      j.fixed[e.idx()] = 0;
    }
  });
  return j;
}

bool canChange(JumpKind k) { return k == JumpKind::Forest || k == JumpKind::Free; }

IndexTargetCheck checkTargets(const TriMesh& mesh, const SurfaceGeometry& geometry,
                              const std::vector<IndexTarget>& targets, const EdgeJumps& jumps) {
  IndexTargetCheck check;
  auto refuse = [&](const std::string& why) {
    check.feasible = false;
    check.message = why;
    return check;
  };
  const int nv = static_cast<int>(mesh.n_vertices());
  for (size_t i = 0; i < targets.size(); ++i) {
    const IndexTarget& t = targets[i];
    if (t.vertex < 0 || t.vertex >= nv)
      return refuse("index target at vertex " + std::to_string(t.vertex) + ": not a vertex of the mesh");
    if (i > 0 && targets[i - 1].vertex >= t.vertex)
      return refuse("index targets must be sorted by vertex, one per vertex (vertex " + std::to_string(t.vertex) + ")");
    if (geometry.boundaryVertex[t.vertex])
      return refuse("index target at vertex " + std::to_string(t.vertex) +
                    ": a mesh-boundary vertex (its index follows the boundary alignment; only interior vertices take targets)");
  }
  if (targets.empty()) return check;
  // Free areas: vertices joined by edges whose jump the solve may change.
  UnionFind areas(nv);
  std::vector<char> changeable(nv, 0);
  for (auto e : mesh.edges()) {
    if (!canChange(jumps.kind[e.idx()])) continue;
    const int a = e.v0().idx(), b = e.v1().idx();
    changeable[a] = changeable[b] = 1;
    areas.unite(a, b);
  }
  // 4 I(v) = 4 I0(v) - sum p; the free jumps cancel in an area's sum (both ends inside).
  auto fixedPart4 = [&](int v) {
    int sum = 0;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges())
      if (jumps.kind[h.edge().idx()] == JumpKind::FixedPair) sum += acrossSign(h) * jumps.fixed[h.edge().idx()];
    return geometry.baseIndex4[v] - sum;
  };
  struct Area {
    int vertices = 0, targeted = 0, targetSum4 = 0, total4 = 0;
    bool meshBoundary = false;
    std::vector<int> singularTargets;
  };
  std::map<int, Area> byRoot;
  for (int v = 0; v < nv; ++v) {
    if (!changeable[v]) continue;
    Area& a = byRoot[areas.find(v)];
    ++a.vertices;
    if (geometry.boundaryVertex[v]) a.meshBoundary = true;
    else a.total4 += fixedPart4(v);
  }
  for (const IndexTarget& t : targets) {
    if (!changeable[t.vertex]) {
      const int fixed4 = fixedPart4(t.vertex);
      if (fixed4 != t.index4)
        return refuse("index target " + quarterIndexString(t.index4) + " at vertex " + std::to_string(t.vertex) +
                      ": its index cannot change in this solve (every face around it is fixed) and is " +
                      quarterIndexString(fixed4));
      ++check.alreadyMet;
      continue;
    }
    ++check.enforced;
    Area& a = byRoot[areas.find(t.vertex)];
    ++a.targeted;
    a.targetSum4 += t.index4;
    if (t.index4 != 0) a.singularTargets.push_back(t.vertex);
  }
  for (const auto& [root, a] : byRoot) {
    if (a.meshBoundary || a.targeted < a.vertices) continue;
    ++check.closedAreas;
    if (a.targetSum4 == a.total4) continue;
    std::ostringstream why;
    why << "index targets violate Poincare-Hopf: every one of the " << a.vertices
        << " vertices whose index can change in this area (around vertex " << root << ") has a target, the targets sum to "
        << quarterIndexString(a.targetSum4) << " but the area's index sum is fixed at " << quarterIndexString(a.total4)
        << " (chi minus the fixed indices); non-zero targets at";
    if (a.singularTargets.empty()) why << " no vertex";
    for (size_t i = 0; i < a.singularTargets.size() && i < 12; ++i) {
      const int v = a.singularTargets[i];
      why << (i ? ", " : " ") << "vertex " << v << " (" << quarterIndexString(findIndexTarget(targets, v)->index4) << ")";
    }
    if (a.singularTargets.size() > 12) why << ", ...";
    return refuse(why.str());
  }
  return check;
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

// scopeEdges (null: all): ascending, holding every edge with a free face; the others
// have only fixed unknowns, so they add no variable and no energy term.
CrossField solveMiq(const TriMesh& mesh, const SurfaceGeometry& geometry, const FieldSetup& setup,
                    const EdgeJumps& jumps, const std::vector<IndexTarget>& targets, const CrossFieldOptions& options,
                    const CrossField* warm, const std::vector<int>* scopeEdges, CrossFieldResult& result) {
  const auto assemblyStart = std::chrono::steady_clock::now();
  const size_t nf = mesh.n_faces(), ne = mesh.n_edges();
  std::vector<int> thetaVar(nf, -1), jumpVar(ne, -1);
  std::vector<int> jumpValue = jumps.fixed;  // FixedPair edges keep theirs, every other starts at 0
  // Jumps around a targeted vertex are left to the solve (not taken from the warm start).
  std::vector<char> nearTarget(ne, 0);
  for (const IndexTarget& t : targets)
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(t.vertex)), mesh).outgoing_halfedges())
      nearTarget[h.edge().idx()] = 1;
  int n = 0;
  for (size_t f = 0; f < nf; ++f)
    if (!isFixed(setup.fixedTheta[f])) thetaVar[f] = n++;
  result.realVariables = n;
  std::vector<int> integers;
  forEachEdge(mesh, scopeEdges, [&](OpenMesh::SmartEdgeHandle e) {
    if (jumps.kind[e.idx()] != JumpKind::Free) return;
    if (warm && !nearTarget[e.idx()] &&
        std::fabs(matchingResidual(geometry, *warm, e.idx(), mesh)) < options.warmStartTolerance) {
      jumpValue[e.idx()] = warm->periodJump[e.idx()];
    } else {
      jumpVar[e.idx()] = n;
      integers.push_back(n++);
    }
  });
  result.integerVariables = static_cast<int>(integers.size());

  // One row per enforced target: sum_fan sign * p = 4 I0 - target4 (ALGORITHMS.md 1.4).
  std::vector<LinearConstraint> rows;
  for (const IndexTarget& t : targets) {
    LinearConstraint row;
    row.constant = -(geometry.baseIndex4[t.vertex] - t.index4);
    bool changes = false;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(t.vertex)), mesh).outgoing_halfedges()) {
      const int e = h.edge().idx();
      changes = changes || canChange(jumps.kind[e]);
      if (jumpVar[e] >= 0) row.terms.push_back({jumpVar[e], static_cast<double>(acrossSign(h))});
      else row.constant += acrossSign(h) * jumpValue[e];
    }
    if (changes) rows.push_back(std::move(row));
  }
  result.indexConstraints = static_cast<int>(rows.size());

  // One residual row per interior edge: theta_f + kappa + pi/2 p - theta_g.
  // E = sum r^2 = x^T (B^T B) x + 2 c^T B x + c^T c  ->  A = 2 B^T B, b = -2 B^T c.
  Triplets t;
  t.entries.reserve(9 * (scopeEdges ? scopeEdges->size() : ne));
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  forEachEdge(mesh, scopeEdges, [&](OpenMesh::SmartEdgeHandle e) {
    if (e.is_boundary()) return;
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
  });
  CrossField field;
  field.theta.assign(nf, 0.0);
  field.periodJump = jumpValue;
  for (size_t f = 0; f < nf; ++f)
    if (isFixed(setup.fixedTheta[f])) field.theta[f] = setup.fixedTheta[f];
  result.secondsAssembly = std::chrono::duration<double>(std::chrono::steady_clock::now() - assemblyStart).count();
  if (n == 0) return field;
  MixedIntegerProblem problem;
  problem.A.resize(n, n);
  problem.A.setFromTriplets(t.entries.begin(), t.entries.end());
  problem.b = b;
  problem.integerVariables = integers;
  problem.constraints = std::move(rows);
  result.solver = solveMixedInteger(problem, options.mixedInteger);
  if (!result.solver.success) throw std::runtime_error("cross field: mixed-integer solve failed: " + result.solver.message);
  if (result.solver.inconsistentConstraints > 0)
    throw IndexTargetError("index targets inconsistent with the fixed period jumps: the solver had to drop " +
                           std::to_string(result.solver.inconsistentConstraints) + " of " +
                           std::to_string(result.indexConstraints) + " index constraints");
  const Eigen::VectorXd& x = result.solver.x;
  for (size_t f = 0; f < nf; ++f)
    if (thetaVar[f] >= 0) field.theta[f] = x[thetaVar[f]];
  for (size_t e = 0; e < ne; ++e)
    if (jumpVar[e] >= 0) field.periodJump[e] = static_cast<int>(std::lround(x[jumpVar[e]]));
  return field;
}

std::vector<IndexTarget> sortedTargets(std::vector<IndexTarget> targets) {
  std::stable_sort(targets.begin(), targets.end(), [](const IndexTarget& a, const IndexTarget& b) { return a.vertex < b.vertex; });
  return targets;
}

}  // namespace

std::string quarterIndexString(int q) {
  if (q % 4 == 0) return std::to_string(q / 4);
  const int g = q % 2 == 0 ? 2 : 1;
  return std::to_string(q / g) + "/" + std::to_string(4 / g);
}

IndexTargetCheck checkIndexTargets(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                   const FieldConstraints& constraints, const FieldScope& scope,
                                   const CrossField* current) {
  if (constraints.indexTargets.empty()) return {};
  FieldSetup setup = prepare(mesh, geometry, constraints, scope, current);
  return checkTargets(mesh, geometry, sortedTargets(constraints.indexTargets),
                      classifyJumps(mesh, geometry, setup, current));
}

CrossFieldResult computeCrossField(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                   const FieldConstraints& constraints, const CrossFieldOptions& options,
                                   const FieldScope& scope, const CrossField* current) {
  using Clock = std::chrono::steady_clock;
  auto seconds = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  auto start = Clock::now();
  CrossFieldResult result;
  FieldSetup setup = prepare(mesh, geometry, constraints, scope, current);
  // With nearScopeOnly: the faces in the scope, their edges and vertices (ascending).
  const bool nearScope = scope.nearScopeOnly && !scope.faceFree.empty();
  std::vector<int> scopeEdges, scopeVertices;
  if (nearScope) {
    // Each edge and vertex once (flags), then sorted: sorting the three-fold repeats
    // cost more than the rest of the setup on a large region.
    std::vector<char> edgeIn(mesh.n_edges(), 0), vertexIn(mesh.n_vertices(), 0);
    auto addVertex = [&](int v) {
      if (!vertexIn[v]) vertexIn[v] = 1, scopeVertices.push_back(v);
    };
    for (size_t f = 0; f < mesh.n_faces(); ++f) {
      if (setup.outside[f]) continue;
      for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
        if (!edgeIn[h.edge().idx()]) edgeIn[h.edge().idx()] = 1, scopeEdges.push_back(h.edge().idx());
        addVertex(h.to().idx());
      }
    }
    for (const IndexTarget& t : constraints.indexTargets)
      if (t.vertex >= 0 && t.vertex < static_cast<int>(mesh.n_vertices())) addVertex(t.vertex);
    std::sort(scopeEdges.begin(), scopeEdges.end());
    std::sort(scopeVertices.begin(), scopeVertices.end());
  }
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
    if (!constraints.indexTargets.empty())
      throw IndexTargetError("the complex (Knoppel) field solver cannot honour index targets (" +
                             std::to_string(constraints.indexTargets.size()) +
                             " given): it has no period jumps to constrain; use the MIQ solver");
    result.field = solveComplex(mesh, geometry, setup);
    combAlongForest(mesh, geometry, setup, result.field);
    keepOutsideJumps(result.field);
  } else {
    const EdgeJumps jumps = classifyJumps(mesh, geometry, setup, current, nearScope ? &scopeEdges : nullptr);
    const std::vector<IndexTarget> targets = sortedTargets(constraints.indexTargets);
    const IndexTargetCheck check = checkTargets(mesh, geometry, targets, jumps);
    if (!check.feasible) throw IndexTargetError(check.message);
    CrossField warm;
    if (options.warmStart) {
      warm = solveComplex(mesh, geometry, setup);
      combAlongForest(mesh, geometry, setup, warm);
    }
    result.secondsSetup = seconds(start);
    result.field = solveMiq(mesh, geometry, setup, jumps, targets, options, options.warmStart ? &warm : nullptr,
                            nearScope ? &scopeEdges : nullptr, result);
  }
  const auto indicesStart = Clock::now();
  result.indices = nearScope ? computeFieldIndicesAt(mesh, geometry, result.field, scopeVertices)
                             : computeFieldIndices(mesh, geometry, result.field);
  for (const IndexTarget& t : constraints.indexTargets)
    if (result.indices.index4[t.vertex] != t.index4)
      throw IndexTargetError("index target " + quarterIndexString(t.index4) + " at vertex " + std::to_string(t.vertex) +
                             " missed: the field has " + quarterIndexString(result.indices.index4[t.vertex]) + " there");
  if (nearScope) {
    result.energy = 0;
    for (int e : scopeEdges) {
      if (mesh.is_boundary(mesh.edge_handle(static_cast<unsigned>(e)))) continue;
      const double r = matchingResidual(geometry, result.field, e, mesh);
      result.energy += r * r;
    }
  } else {
    result.energy = fieldEnergy(mesh, geometry, result.field);
  }
  result.secondsIndices = seconds(indicesStart);
  result.seconds = seconds(start);
  return result;
}

}  // namespace quadcage
