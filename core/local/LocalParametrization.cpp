#include "local/LocalParametrization.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <queue>
#include <stdexcept>

#include "local/LocalResiduals.h"
#include "local/SlottedMatrix.h"
#include "mesh/UnionFind.h"
#include "param/MapElement.h"
#include "param/SingularSeparation.h"
#include "solve/SolutionChecks.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using Element = MapElement;

double jacobianDet(const Element& el, const std::array<Eigen::Vector2d, 3>& uv) {
  return mapJacobian(el, uv).determinant();
}

// Combing from the outer ring inward (thesis 3.4): non-inner faces keep the current
// combed frame; p_c = p + k_from - k_to with theta_c = theta - pi/2 k.
int combLocally(const TriMesh& mesh, const Region& region, const CrossField& field, const CutGraph& cut,
                const CrossField& currentCombed, CrossField& combed, std::vector<int>* conflicts = nullptr) {
  combed = currentCombed;
  const size_t nf = mesh.n_faces();
  std::vector<int> k(nf, 0);
  auto inner = [&](int f) { return region.faceRole[f] == RegionRole::Inner; };
  for (int f : region.outerFaces) k[f] = static_cast<int>(std::lround((field.theta[f] - currentCombed.theta[f]) / M_PI_2));
  for (int f : region.innerFaces) combed.theta[f] = field.theta[f];
  auto regionEdge = [&](int e) {
    return region.edgeRole[e] == RegionRole::Inner || region.edgeRole[e] == RegionRole::Boundary;
  };
  std::vector<int> edges = region.innerEdges;
  edges.insert(edges.end(), region.boundaryEdges.begin(), region.boundaryEdges.end());
  for (int ei : edges) {
    auto e = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(ei)), mesh);
    if (e.is_boundary()) {
      combed.periodJump[ei] = 0;
      continue;
    }
    int f0 = e.h0().face().idx(), f1 = e.h1().face().idx();
    combed.periodJump[ei] = field.periodJump[ei] + (inner(f0) ? 0 : k[f0]) - (inner(f1) ? 0 : k[f1]);
  }
  // BFS (as combField) from the outer faces next to the region, then from any inner face
  // not reached (a region component without outer faces).
  std::vector<char> visited(nf, 1);
  for (int f : region.innerFaces) visited[f] = 0;
  std::queue<int> queue;
  auto run = [&]() {
    while (!queue.empty()) {
      auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(queue.front())), mesh);
      queue.pop();
      for (auto h : f.halfedges()) {
        auto g = h.opp().face();
        if (!g.is_valid() || visited[g.idx()] || cut.isCut(h.edge().idx())) continue;
        int r = acrossSign(h.opp()) * combed.periodJump[h.edge().idx()];
        combed.theta[g.idx()] -= M_PI_2 * r;
        for (auto gh : g.halfedges()) {
          if (gh.edge().is_boundary()) continue;
          int& p = combed.periodJump[gh.edge().idx()];
          if (gh.idx() == gh.edge().h0().idx()) p += r;
          else p -= r;
        }
        visited[g.idx()] = 1;
        queue.push(g.idx());
      }
    }
  };
  for (int f : region.outerFaces) queue.push(f);
  run();
  for (int f : region.innerFaces)
    if (!visited[f]) {
      visited[f] = 1;
      queue.push(f);
      run();
    }
  int bad = 0;
  for (int ei : edges) {
    auto e = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(ei)), mesh);
    if (!e.is_boundary() && regionEdge(ei) && !cut.isCut(ei) && combed.periodJump[ei] % 4 != 0) {
      ++bad;
      if (conflicts) conflicts->push_back(ei);
    }
  }
  return bad;
}

}  // namespace

std::vector<int> localCombingConflicts(const TriMesh& mesh, const Region& region, const CrossField& field,
                                       const CutGraph& cut, const CrossField& currentCombed) {
  std::vector<int> conflicts;
  if (region.innerFaces.size() == mesh.n_faces()) return conflicts;
  CrossField combed;
  combLocally(mesh, region, field, cut, currentCombed, combed, &conflicts);
  return conflicts;
}

LocalParamResult computeLocalParametrization(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                             const Region& region, const CrossField& field, const CutGraph& cut,
                                             const std::vector<int>& singularVertices,
                                             const CrossField& currentCombed, const IntegerGridMap& currentMap,
                                             const LocalParamOptions& options) {
  LocalParamResult result;
  if (region.innerFaces.size() == mesh.n_faces()) {
    // The whole mesh: the global problem (as runMapStage: map, then the fold repair).
    auto t = Clock::now();
    // At the current map's size: the global pipeline may have scaled h from the request
    // (param/MapSize.h), which the options still ask for unscaled.
    MiqOptions sized = options.miq;
    if (currentMap.scale > 0 && 1.0 / miqEdgeLength(geometry, sized) != currentMap.scale)
      sized.edgeLength = 1.0 / currentMap.scale;
    MiqResult miq = computeMiqParametrization(mesh, geometry, field, cut, singularVertices, sized);
    result.global = true;
    result.secondsSolve = since(t);
    result.map = std::move(miq.map);
    result.combed = std::move(miq.combedField);
    result.instances = result.freeInstances = miq.instances;
    result.integerVariables = miq.integerVariables;
    result.flipped = result.flippedBeforeStiffening = miq.flipped;
    result.stiffeningRoundsUsed = miq.stiffeningRoundsUsed;
    result.relaxedStiffeningRoundsUsed = miq.relaxedStiffeningRoundsUsed;
    result.solver = std::move(miq.solver);
    if (result.flipped > 0 && options.repairFolds) {
      t = Clock::now();
      FoldoverRepairOptions repair = options.repair;
      if (repair.alignedEdges.empty()) repair.alignedEdges = options.miq.featureEdges;
      result.repair = repairFoldovers(mesh, result.map, singularVertices, repair);
      result.flipped = result.repair.flippedAfter;
      result.secondsRepair = since(t);
    }
    return result;
  }

  auto t0 = Clock::now();
  result.nonCutRotations = combLocally(mesh, region, field, cut, currentCombed, result.combed);
  if (result.nonCutRotations > 0)
    throw std::runtime_error("local combing left " + std::to_string(result.nonCutRotations) +
                             " uncut region edges with a rotation: the cut misses a singularity");
  const CrossField& combed = result.combed;
  result.secondsCombing = since(t0);

  auto t1 = Clock::now();
  const double s = currentMap.scale;
  // Corners: the region's half-edges (inner, then outer), united across uncut edges
  // that have an inner face.
  const int corners = static_cast<int>(region.localHalfedge.size());
  const int innerCorners = static_cast<int>(region.innerHalfedges.size());
  UnionFind unionFind(corners);
  auto local = [&](int h) { return region.halfedgeIndex[h]; };
  auto uniteAcross = [&](int ei) {
    auto e = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(ei)), mesh);
    if (e.is_boundary() || cut.isCut(ei)) return;
    auto h0 = e.h0(), h1 = e.h1();
    unionFind.unite(local(h0.idx()), local(h1.prev().idx()));
    unionFind.unite(local(h1.idx()), local(h0.prev().idx()));
  };
  for (int e : region.innerEdges) uniteAcross(e);
  for (int e : region.boundaryEdges) uniteAcross(e);
  std::vector<int> instanceOfRoot(corners, -1), cornerInstance(corners);
  std::vector<int> instanceFixedCorner;  // outer corner giving a fixed instance its value, -1: free
  for (int c = 0; c < corners; ++c) {
    size_t root = unionFind.find(c);
    if (instanceOfRoot[root] < 0) {
      instanceOfRoot[root] = result.instances++;
      instanceFixedCorner.push_back(-1);
    }
    cornerInstance[c] = instanceOfRoot[root];
    if (c >= innerCorners) {
      int& fixedCorner = instanceFixedCorner[cornerInstance[c]];
      const int h = region.localHalfedge[c];
      if (fixedCorner < 0) fixedCorner = h;
      else if (currentMap.cornerUv[fixedCorner] != currentMap.cornerUv[h]) ++result.conflictingFixedCorners;
    }
  }
  // Region components without outer faces: one gauge instance each (a singular one if
  // possible), held at its current uv rounded to the grid.
  std::vector<char> singular(mesh.n_vertices(), 0);
  for (int v : singularVertices)
    if (v >= 0) singular[v] = 1;
  std::vector<Uv> gaugeValue(result.instances, Uv{0, 0});
  std::vector<char> isGauge(result.instances, 0);
  {
    std::vector<int> gaugeCorner(region.components, -1);
    for (int c = 0; c < innerCorners; ++c) {
      const int h = region.localHalfedge[c];
      const int v = OpenMesh::make_smart(mesh.halfedge_handle(static_cast<unsigned>(h)), mesh).to().idx();
      const int comp = region.vertexComponent[v];
      if (region.componentHasOuterFaces[comp]) continue;
      if (gaugeCorner[comp] < 0 || (singular[v] && !singular[OpenMesh::make_smart(
                                        mesh.halfedge_handle(static_cast<unsigned>(gaugeCorner[comp])), mesh).to().idx()]))
        gaugeCorner[comp] = h;
    }
    for (int h : gaugeCorner) {
      if (h < 0) continue;
      int i = cornerInstance[local(h)];
      isGauge[i] = 1;
      gaugeValue[i] = {std::round(currentMap.cornerUv[h][0]), std::round(currentMap.cornerUv[h][1])};
      ++result.gaugeInstances;
    }
  }
  std::vector<int> var(result.instances, -1);
  int n = 0;
  for (int i = 0; i < result.instances; ++i) {
    if (instanceFixedCorner[i] >= 0) {
      ++result.fixedInstances;
    } else {
      var[i] = n;
      n += 2;
      ++result.freeInstances;
    }
  }
  const int uvVariables = n;
  auto instanceOf = [&](int h) { return cornerInstance[local(h)]; };
  auto fixedValue = [&](int i) { return currentMap.cornerUv[instanceFixedCorner[i]]; };

  std::vector<LinearConstraint> constraints;
  std::vector<int> integers;
  std::vector<char> isInteger(uvVariables, 0);
  auto markInteger = [&](int v) {
    if (v < uvVariables) {
      if (isInteger[v]) return;
      isInteger[v] = 1;
    }
    integers.push_back(v);
  };
  // Adds coef * (coordinate c of corner h) to a row: a term, or a constant if fixed.
  auto addCorner = [&](LinearConstraint& row, int h, int c, double coef) {
    int i = instanceOf(h);
    if (var[i] >= 0) row.terms.push_back({var[i] + c, coef});
    else row.constant += coef * fixedValue(i)[c];
  };
  // Seams on cut inner and boundary edges: uv_right = R^{-p} uv_left + t (per edge).
  std::vector<int> regionEdges = region.innerEdges;
  regionEdges.insert(regionEdges.end(), region.boundaryEdges.begin(), region.boundaryEdges.end());
  for (int ei : regionEdges) {
    if (!cut.isCut(ei)) continue;
    auto e = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(ei)), mesh);
    if (e.is_boundary()) continue;
    const int tu = n, tv = n + 1;
    n += 2;
    markInteger(tu);
    markInteger(tv);
    auto hp = e.h0(), ho = e.h1();
    const Eigen::Matrix2d R = quarterTurns(-combed.periodJump[ei]);
    const std::pair<int, int> sides[2] = {{hp.prev().idx(), ho.idx()}, {hp.idx(), ho.prev().idx()}};
    for (auto [cf, cg] : sides)
      for (int c = 0; c < 2; ++c) {
        LinearConstraint row;
        addCorner(row, cg, c, 1.0);
        for (int d = 0; d < 2; ++d)
          if (R(c, d) != 0) addCorner(row, cf, d, -R(c, d));
        row.terms.push_back({c == 0 ? tu : tv, -1.0});
        constraints.push_back(std::move(row));
      }
  }
  // Mesh-boundary (and feature) edges of inner faces on iso-lines.
  std::vector<Element> elements(region.innerFaces.size());
  const double lengthCell =
      geometry.meanEdgeLength > 0 ? std::ldexp(1.0, std::ilogb(geometry.meanEdgeLength) - 30) : 0.0;
  for (size_t k = 0; k < region.innerFaces.size(); ++k) {
    auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(region.innerFaces[k])), mesh);
    elements[k] = makeMapElement(mesh, geometry, combed.theta[f.idx()], f, lengthCell);
  }
  for (size_t k = 0; k < region.innerFaces.size(); ++k) {
    auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(region.innerFaces[k])), mesh);
    for (auto hh : f.halfedges()) {
      const bool meshBoundary = hh.opp().is_boundary();
      const bool feature = !meshBoundary && !options.miq.featureEdges.empty() && options.miq.featureEdges[hh.edge().idx()];
      if (!((options.miq.boundaryIsoLines && meshBoundary) || feature)) continue;
      const Element& el = elements[k];
      const FaceFrame& fr = geometry.frames[f.idx()];
      Vec3 E = mesh.point(hh.to()) - mesh.point(hh.from());
      Eigen::Vector2d d(dot(E, fr.e1), dot(E, fr.e2));
      const int across = std::fabs(d.dot(el.a)) >= std::fabs(d.dot(el.b)) ? 1 : 0;
      const int from = instanceOf(hh.prev().idx()), to = instanceOf(hh.idx());
      if (from != to && (var[from] >= 0 || var[to] >= 0)) {
        LinearConstraint row;
        addCorner(row, hh.prev().idx(), across, 1.0);
        addCorner(row, hh.idx(), across, -1.0);
        constraints.push_back(std::move(row));
      }
      if (var[from] >= 0) markInteger(var[from] + across);
      else if (var[to] >= 0) markInteger(var[to] + across);
    }
  }
  // Singular vertices of free instances on integer points.
  for (int h : region.innerHalfedges) {
    auto hh = OpenMesh::make_smart(mesh.halfedge_handle(static_cast<unsigned>(h)), mesh);
    if (!singular[hh.to().idx()]) continue;
    int i = instanceOf(h);
    if (var[i] < 0) continue;
    markInteger(var[i]);
    markInteger(var[i] + 1);
  }
  for (int i = 0; i < result.instances; ++i)
    if (isGauge[i] && var[i] >= 0)
      for (int c = 0; c < 2; ++c) constraints.push_back(LinearConstraint{{{var[i] + c, 1.0}}, -gaugeValue[i][c]});
  result.variables = n;
  result.integerVariables = static_cast<int>(integers.size());
  result.constraints = static_cast<int>(constraints.size());

  // Energy of the inner faces; fixed corners move to the right-hand side. The weights
  // change, the pattern does not: A is re-assembled into its slots (SlottedMatrix.h).
  std::vector<double> weight(elements.size(), 1.0);
  // Per element what every round reads again: its corners' instances (through two
  // mesh-sized tables otherwise) and the gradient products (the same values recomputed).
  struct ElementTerms {
    std::array<int, 3> instance;
    double gradGrad[3][3], gradA[3], gradB[3];
  };
  std::vector<ElementTerms> terms(elements.size());
  for (size_t k = 0; k < elements.size(); ++k) {
    const Element& el = elements[k];
    ElementTerms& t = terms[k];
    for (int i = 0; i < 3; ++i) {
      t.instance[i] = instanceOf(el.corner[i]);
      for (int j = 0; j < 3; ++j) t.gradGrad[i][j] = el.grad[i].dot(el.grad[j]);
      t.gradA[i] = el.grad[i].dot(el.a);
      t.gradB[i] = el.grad[i].dot(el.b);
    }
  }
  SlottedMatrix slotted;
  const Eigen::SparseMatrix<double>& A = slotted.matrix();
  Eigen::VectorXd b;
  std::vector<Eigen::Triplet<double>> triplets;
  auto assemble = [&]() {
    const bool built = slotted.built();
    size_t next = 0;
    auto emit = [&](int row, int col, double value) {
      if (built) slotted.set(next++, value);
      else triplets.emplace_back(row, col, value);
    };
    triplets.clear();
    b = Eigen::VectorXd::Zero(n);
    for (size_t k = 0; k < elements.size(); ++k) {
      const Element& el = elements[k];
      if (el.area <= 0) continue;
      const ElementTerms& et = terms[k];
      const double wa = weight[k] * el.area;
      for (int i = 0; i < 3; ++i) {
        const int ii = et.instance[i];
        if (var[ii] < 0) continue;
        const int vi = var[ii];
        for (int j = 0; j < 3; ++j) {
          const double kij = 2 * wa * et.gradGrad[i][j];
          const int jj = et.instance[j];
          if (var[jj] >= 0) {
            emit(vi, var[jj], kij);
            emit(vi + 1, var[jj] + 1, kij);
          } else {
            const Uv& x = fixedValue(jj);
            b[vi] -= kij * x[0];
            b[vi + 1] -= kij * x[1];
          }
        }
        b[vi] += 2 * wa * s * et.gradA[i];
        b[vi + 1] += 2 * wa * s * et.gradB[i];
      }
    }
    // Translation variables have no energy: an explicit zero keeps the pattern square.
    for (int v = uvVariables; v < n; ++v) emit(v, v, 0.0);
    if (built) return;
    slotted.build(n, n, triplets);
    triplets.clear();
    triplets.shrink_to_fit();
  };
  std::vector<Uv> instanceUv(result.instances);
  auto extract = [&](const Eigen::VectorXd& x) {
    for (int i = 0; i < result.instances; ++i)
      instanceUv[i] = var[i] >= 0 ? Uv{x[var[i]], x[var[i] + 1]} : fixedValue(i);
  };
  auto faceUv = [&](size_t k) {
    std::array<Eigen::Vector2d, 3> uv;
    for (int i = 0; i < 3; ++i) {
      const Uv& p = instanceUv[terms[k].instance[i]];
      uv[i] = {p[0], p[1]};
    }
    return uv;
  };
  const double foldTolerance = 1e-12 * s * s;
  auto countFlips = [&]() {
    int flipped = 0;
    for (size_t k = 0; k < elements.size(); ++k)
      if (elements[k].area > 0 && jacobianDet(elements[k], faceUv(k)) <= foldTolerance) ++flipped;
    return flipped;
  };
  // The global stiffening, on the inner faces (Laplacian over inner neighbours, listed
  // once in the order the face circulator gives them).
  std::vector<int> innerSlot(mesh.n_faces(), -1);
  for (size_t k = 0; k < region.innerFaces.size(); ++k) innerSlot[region.innerFaces[k]] = static_cast<int>(k);
  std::vector<int> neighbourStart(elements.size() + 1, 0), neighbourSlots;
  for (size_t k = 0; k < elements.size(); ++k) {
    for (auto g : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(region.innerFaces[k])), mesh).faces())
      if (innerSlot[g.idx()] >= 0) neighbourSlots.push_back(innerSlot[g.idx()]);
    neighbourStart[k + 1] = static_cast<int>(neighbourSlots.size());
  }
  auto stiffen = [&]() {
    std::vector<double> distortion(elements.size(), 10.0);
    for (size_t k = 0; k < elements.size(); ++k) {
      const Element& el = elements[k];
      if (el.area <= 0) continue;
      Eigen::Matrix2d J = mapJacobian(el, faceUv(k));
      Eigen::JacobiSVD<Eigen::Matrix2d> svd(J);
      const double tau = J.determinant() <= foldTolerance ? -1.0 : 1.0;
      Eigen::Vector2d sigma = svd.singularValues();
      distortion[k] = std::fabs(tau * sigma[0] / s - 1) + std::fabs(tau * sigma[1] / s - 1);
    }
    for (size_t k = 0; k < elements.size(); ++k) {
      double laplacian = 0;
      for (int r = neighbourStart[k]; r < neighbourStart[k + 1]; ++r)
        laplacian += distortion[k] - distortion[neighbourSlots[size_t(r)]];
      const double increase = std::min(options.miq.stiffeningRate * std::fabs(laplacian), options.miq.stiffeningMax);
      weight[k] += snapToGrid(increase, std::ldexp(1.0, -20));
    }
  };
  assemble();
  result.secondsAssembly = since(t1);

  auto t2 = Clock::now();
  Eigen::VectorXd x;
  if (n > 0) {
    MixedIntegerOptions solverOptions = options.miq.mixedInteger;
    solverOptions.simplicialFactor = solverOptions.simplicialFactor || options.simplicialFactor;
    auto tally = [&](MixedIntegerResult solved) {
      ++result.solverCalls;
      result.solverFactorisations += solved.fullSolves;
      result.secondsSolverCalls += solved.seconds;
      result.secondsSolverFactorisation += solved.secondsFactorization;
      result.secondsSolverSetup += solved.secondsElimination + solved.secondsReduction + solved.secondsAnalysis;
      return solved;
    };
    auto check = [&](MixedIntegerResult solved) { return requireSolved(tally(std::move(solved)), "local parametrization"); };
    auto fixedSolve = [&](MixedIntegerSolver& solver, const Eigen::VectorXd& source) {
      MixedIntegerResult solved = tally(solver.solveWithFixedIntegers(A, b, source));
      ++result.fixedIntegerSolves;
      if (solved.fixedOnRelaxedFactor) ++result.fixedOnRelaxedFactor;
      return solved;
    };
    auto integral = [&](const MixedIntegerResult& solved) { return integralSolution(solved, integers); };
    // The first integer map of the current constraints, then the stiffening rounds (as
    // the global map): the round with the fewest flips, and its flip count.
    bool firstMap = true;
    // Kept across the separation passes when they solve on its factor (below); otherwise
    // each integer map builds its own.
    std::unique_ptr<MixedIntegerSolver> keptSolver;
    // One integer map and its stiffening: the map solved last, the round with the fewest
    // flips and its flip count.
    struct StiffenedMap {
      MixedIntegerResult solved, best;
      int bestFlips = 0;
    };
    auto solverForMap = [&]() -> MixedIntegerSolver& {
      if (!keptSolver) {
        keptSolver = std::make_unique<MixedIntegerSolver>(n, constraints, integers, solverOptions);
        ++result.solversBuilt;
      }
      return *keptSolver;
    };
    auto firstIntegerMap = [&](bool relaxedRounds) {
      MixedIntegerSolver& solver = solverForMap();
      if (relaxedRounds && options.miq.relaxedStiffeningRounds > 0) {
        MixedIntegerResult relaxed = check(solver.solveRelaxed(A, b));
        for (int round = 0; round < options.miq.relaxedStiffeningRounds; ++round) {
          extract(relaxed.x);
          if (countFlips() == 0) break;
          stiffen();
          assemble();
          relaxed = check(solver.solveRelaxed(A, b));
          ++result.relaxedStiffeningRoundsUsed;
        }
      }
      MixedIntegerResult solved = check(solver.solve(A, b));
      if (!integral(solved) && result.relaxedStiffeningRoundsUsed > 0) {
        std::fill(weight.begin(), weight.end(), 1.0);
        assemble();
        solved = check(solver.solve(A, b));
      }
      extract(solved.x);
      StiffenedMap m;
      m.bestFlips = countFlips();
      if (firstMap) result.flippedBeforeStiffening = m.bestFlips;
      firstMap = false;
      m.best = solved;
      m.solved = std::move(solved);
      return m;
    };
    auto stiffenMap = [&](StiffenedMap& m) {
      MixedIntegerSolver& solver = solverForMap();
      for (int round = 0; round < options.miq.stiffeningRounds && m.bestFlips > 0; ++round) {
        stiffen();
        assemble();
        MixedIntegerResult next = options.miq.stiffeningSolve == StiffeningSolve::Reround
                                      ? tally(solver.solve(A, b))
                                      : fixedSolve(solver, m.solved.x);
        if (!next.success) break;
        ++result.stiffeningRoundsUsed;
        if (!integral(next)) {
          next = fixedSolve(solver, m.solved.x);
          if (!next.success) break;
        }
        extract(next.x);
        const int flips = countFlips();
        if (flips < m.bestFlips) {
          m.bestFlips = flips;
          m.best = next;
        }
        m.solved = std::move(next);
      }
    };
    auto integerMap = [&](bool relaxedRounds, int* flipsOut) {
      StiffenedMap m = firstIntegerMap(relaxedRounds);
      stiffenMap(m);
      *flipsOut = m.bestFlips;
      return m.best;
    };
    // With separateBeforeStiffening the first map's stiffening waits until its collapsed
    // pairs are known: none, or a separated pass refused, and it runs as it would have.
    StiffenedMap first = firstIntegerMap(true);
    bool deferred = options.separateBeforeStiffening && first.bestFlips > 0;
    if (!deferred) stiffenMap(first);
    int flips = first.bestFlips;
    result.solver = first.best;
    // The deferred stiffening, on the constraints and weights it would have had (the
    // solver anew: the separation pass may have replaced or extended it).
    auto stiffenDeferred = [&](bool freshSolver) {
      deferred = false;
      if (freshSolver) keptSolver.reset();
      stiffenMap(first);
      flips = first.bestFlips;
      result.solver = first.best;
    };

    // A map that still folds may have put nearby singular vertices onto one grid point
    // (several cones close together, e.g. the +1 a hard loop's interior needs): as the
    // global map, such pairs get separation steps (param/SingularSeparation.h) and the
    // map is solved again from unit weights, a pass kept when it stays consistent (as
    // the global map; also keeping only passes that fold less measured 56 instead of 58
    // of 73 spot loops applied). A map without folds is left as it is, bit for bit.
    // Mesh-sized, so built only when a map still folds (most operations never need them).
    UnionFind separatedGroup(flips > 0 ? mesh.n_vertices() : 0);
    CutMeshTopology innerTopology;  // inner corners only: outer faces are never reached
    if (flips > 0) {
      innerTopology.cornerInstance.assign(mesh.n_halfedges(), -1);
      for (int h : region.innerHalfedges) innerTopology.cornerInstance[h] = instanceOf(h);
      innerTopology.instances = result.instances;
    }
    auto image = [&](int from, int to) -> Eigen::Vector2d {
      const Element& el = elements[innerSlot[mesh.face_handle(mesh.halfedge_handle(from)).idx()]];
      auto at = [&](int corner) { return el.x[std::find(el.corner.begin(), el.corner.end(), corner) - el.corner.begin()]; };
      const Eigen::Vector2d d = at(to) - at(from);
      return s * Eigen::Vector2d(d.dot(el.a), d.dot(el.b));
    };
    auto addInstance = [&](LinearConstraint& row, int i, int c, double coef) {
      if (var[i] >= 0) row.terms.push_back({var[i] + c, coef});
      else row.constant += coef * fixedValue(i)[c];
    };
    const int maxSeparationPasses = 3;
    UnionFind groupsBeforeDeferred(0);
    for (int pass = 0; pass < maxSeparationPasses && flips > 0; ++pass) {
      if (deferred) groupsBeforeDeferred = separatedGroup;
      extract(result.solver.x);
      IntegerGridMap probe = currentMap;
      for (int h : region.innerHalfedges) probe.cornerUv[h] = instanceUv[instanceOf(h)];
      SingularSeparationInput input;
      input.mesh = &mesh;
      input.topology = &innerTopology;
      input.singular = &singular;
      input.map = &probe;
      input.image = image;
      const size_t previousConstraints = constraints.size();
      for (const SingularPairStep& p : collapsedSingularPairSteps(input, separatedGroup)) {
        if (var[p.from] < 0 && var[p.to] < 0) continue;  // both on the outer ring: nothing to move
        for (int c = 0; c < 2; ++c) {
          LinearConstraint row;
          addInstance(row, p.to, c, 1.0);
          addInstance(row, p.from, c, -1.0);
          row.constant -= p.step[c];
          constraints.push_back(std::move(row));
        }
      }
      if (constraints.size() == previousConstraints) {
        if (!deferred) break;
        // No collapsed pairs in the unstiffened map: stiffen it, then look again.
        separatedGroup = groupsBeforeDeferred;
        stiffenDeferred(false);
        --pass;
        continue;
      }
      // The rows on the factor of the system without them (MixedIntegerSolver::
      // appendConstraints: no new elimination, reduction map and analysis), or a new
      // solver with all rows: the same map up to round-off (as the global map's option).
      if (options.separationsOnKeptFactor) {
        if (keptSolver->appendConstraints({constraints.begin() + std::ptrdiff_t(previousConstraints), constraints.end()}))
          ++result.separationsOnKeptFactor;
      } else {
        keptSolver.reset();
      }
      const std::vector<double> previousWeight = weight;
      std::fill(weight.begin(), weight.end(), 1.0);
      assemble();
      int separatedFlips = 0;
      MixedIntegerResult separated = integerMap(false, &separatedFlips);
      if (separated.inconsistentConstraints > result.solver.inconsistentConstraints) {
        if (options.separationsOnKeptFactor) keptSolver->truncateConstraints(previousConstraints);
        constraints.resize(previousConstraints);
        weight = previousWeight;
        assemble();
        ++result.refusedSeparations;
        if (!deferred) break;
        // The unstiffened map's pairs refused: its stiffening as without the option.
        separatedGroup = groupsBeforeDeferred;
        stiffenDeferred(true);
        --pass;
        continue;
      }
      deferred = false;
      result.separatedSingularPairs += static_cast<int>(constraints.size() - previousConstraints) / 2;
      result.solver = std::move(separated);
      flips = separatedFlips;
    }
    result.constraints = static_cast<int>(constraints.size());
    x = result.solver.x;
  }
  extract(x);
  result.flipped = countFlips();
  result.secondsSolve = since(t2);

  // Write the inner corners; every other corner keeps its bits.
  result.map = currentMap;
  for (int h : region.innerHalfedges) result.map.cornerUv[h] = instanceUv[instanceOf(h)];

  // Singular vertices off the grid stay off it through the repair (it fixes them).
  result.repairSkipped = result.flipped > 0 && options.repairFolds && options.repairIntegerTolerance > 0 &&
                         !(singularGridResidual(mesh, region, result.map, singularVertices) <=
                           options.repairIntegerTolerance);
  if (result.flipped > 0 && options.repairFolds && !result.repairSkipped) {
    auto t3 = Clock::now();
    // Only vertices strictly inside the region may move (all their corners are inner).
    std::vector<char> movable(mesh.n_vertices(), 0);
    for (int v : region.vertices) movable[v] = 1;
    for (int f : region.outerFaces)
      for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).vertices()) movable[v.idx()] = 0;
    std::vector<int> fixedVertices;
    for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v)
      if (!movable[v] || singular[v]) fixedVertices.push_back(v);
    FoldoverRepairOptions repair = options.repair;
    if (repair.alignedEdges.empty()) repair.alignedEdges = options.miq.featureEdges;
    // The repair's scans visit the region only (the faces outside keep their corners).
    if (options.scopedRepair)
      for (int v : region.vertices)
        if (movable[v]) repair.movableVertices.push_back(v);
    result.repair = repairFoldovers(mesh, result.map, fixedVertices, repair);
    for (int h : region.innerHalfedges) instanceUv[instanceOf(h)] = result.map.cornerUv[h];
    result.flipped = countFlips();
    result.secondsRepair = since(t3);
  }
  return result;
}

}  // namespace quadcage
