#include "param/MiqParametrization.h"

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>

#include "mesh/UnionFind.h"
#include "param/BoundarySeparation.h"
#include "param/Combing.h"
#include "param/ConeTurningRepair.h"
#include "param/MapElement.h"
#include "param/MapSize.h"
#include "param/SingularSeparation.h"
#include "solve/SolutionChecks.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Jacobian {
  Eigen::Matrix2d J;
  double det;
};

Jacobian faceJacobian(const MapElement& el, const std::array<Eigen::Vector2d, 3>& uv) {
  Jacobian j;
  j.J = mapJacobian(el, uv);
  j.det = j.J.determinant();
  return j;
}


// One cut edge of a seam segment, oriented along the segment's walk: the left side is
// face(alongHalfedge), periodJump is p(left -> right).
struct SeamEdge {
  int alongHalfedge;
  int periodJump;
  int segment;
};

// Seam segments: maximal chains of cut edges through vertices that are regular, interior
// and of cut degree 2 (there the transition cannot change), walked from the nodes; loops
// without a node form one segment each. A change of period jump inside a chain (cannot
// happen after combing, but cheap to respect) starts a new segment.
std::vector<SeamEdge> seamSegments(const TriMesh& mesh, const CutGraph& cut, const CrossField& combed,
                                   const std::vector<char>& singularVertex) {
  std::vector<int> cutDegree(mesh.n_vertices(), 0);
  for (auto e : mesh.edges())
    if (cut.isCut(e.idx())) {
      ++cutDegree[e.v0().idx()];
      ++cutDegree[e.v1().idx()];
    }
  auto isNode = [&](OpenMesh::SmartVertexHandle v) {
    return cutDegree[v.idx()] != 2 || singularVertex[v.idx()] || v.is_boundary();
  };
  auto jumpAlong = [&](OpenMesh::SmartHalfedgeHandle h) {
    int p = combed.periodJump[h.edge().idx()];
    return h == h.edge().h0() ? p : -p;
  };
  std::vector<SeamEdge> seams;
  std::vector<char> done(mesh.n_edges(), 0);
  int segments = 0;
  auto walk = [&](OpenMesh::SmartHalfedgeHandle h) {
    const int p = jumpAlong(h);
    const int segment = segments++;
    while (!done[h.edge().idx()] && jumpAlong(h) == p) {
      done[h.edge().idx()] = 1;
      seams.push_back({h.idx(), p, segment});
      auto v = h.to();
      if (isNode(v)) return;
      OpenMesh::SmartHalfedgeHandle next;
      for (auto out : v.outgoing_halfedges())
        if (out.edge() != h.edge() && cut.isCut(out.edge().idx())) next = out;
      if (!next.is_valid()) return;
      h = next;
    }
  };
  for (int pass = 0; pass < 2; ++pass)
    for (auto v : mesh.vertices()) {
      if (pass == 0 && !isNode(v)) continue;
      for (auto out : v.outgoing_halfedges())
        if (cut.isCut(out.edge().idx()) && !done[out.edge().idx()]) walk(out);
    }
  // Edges left over by a period-jump change mid-chain.
  for (auto e : mesh.edges())
    if (cut.isCut(e.idx()) && !done[e.idx()]) walk(e.h0());
  return seams;
}
}  // namespace

double miqEdgeLength(const SurfaceGeometry& geometry, const MiqOptions& options) {
  double totalArea = 0;
  for (const auto& fr : geometry.frames) totalArea += fr.area;
  totalArea = snapToGrid(totalArea, std::ldexp(1.0, std::ilogb(std::max(totalArea, 1e-300)) - 30));
  const double h = options.edgeLength > 0 ? options.edgeLength
                                          : std::sqrt(totalArea / std::max(1, options.targetFaces));
  if (!(h > 0)) throw std::invalid_argument("parametrization: the target edge length must be positive");
  return h;
}

MiqResult computeMiqParametrization(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field,
                                    const CutGraph& cut, const std::vector<int>& singularVertices,
                                    const MiqOptions& options) {
  MiqResult result;
  auto t0 = Clock::now();
  CombingResult combing = combField(mesh, field, cut);
  if (combing.nonCutNonZeroMod4 > 0)
    throw std::runtime_error("combing left " + std::to_string(combing.nonCutNonZeroMod4) +
                             " uncut edges with a rotation: the cut misses a singularity");
  result.combedField = combing.field;
  const CrossField& combed = result.combedField;
  CutMeshTopology topo = cutMeshTopology(mesh, cut);
  result.instances = topo.instances;
  result.seconds.combing = since(t0);

  auto t1 = Clock::now();
  double h = miqEdgeLength(geometry, options);  // changed once by the relaxed map's size (prescale)
  result.edgeLength = h;
  double s = 1.0 / h;
  result.map.scale = s;

  std::vector<MapElement> elements;
  elements.reserve(mesh.n_faces());
  const double lengthCell =
      geometry.meanEdgeLength > 0 ? std::ldexp(1.0, std::ilogb(geometry.meanEdgeLength) - 30) : 0.0;
  for (auto f : mesh.faces()) elements.push_back(makeMapElement(mesh, geometry, combed.theta[f.idx()], f, lengthCell));
  if (!options.faceDensity.empty()) {
    if (options.faceDensity.size() != mesh.n_faces())
      throw std::invalid_argument("parametrization: the size field has " + std::to_string(options.faceDensity.size()) +
                                  " values for " + std::to_string(mesh.n_faces()) + " faces");
    for (auto f : mesh.faces()) setTargetDensity(elements[f.idx()], options.faceDensity[f.idx()]);
  }

  const int uvVariables = 2 * topo.instances;
  auto uVar = [&](int halfedge) { return 2 * topo.cornerInstance[halfedge]; };
  int n = uvVariables;
  std::vector<LinearConstraint> constraints;
  std::vector<int> integers;
  std::vector<char> isInteger(uvVariables, 0);
  auto markInteger = [&](int var) {
    if (var < uvVariables && isInteger[var]) return;
    if (var < uvVariables) isInteger[var] = 1;
    integers.push_back(var);
  };

  // Seams: uv_right(q) = R^{-p} uv_left(q) + t_s at both endpoints of every cut edge,
  // one integer pair per seam segment (a chain of cut edges between nodes), so the
  // rounding has few integers and a whole segment moves by one grid translation.
  std::vector<char> singularVertex(mesh.n_vertices(), 0);
  for (int v : singularVertices)
    if (v >= 0) singularVertex[v] = 1;
  for (const SeamEdge& seam : seamSegments(mesh, cut, combed, singularVertex)) {
    if (seam.segment >= result.seamSegments) {
      result.seamSegments = seam.segment + 1;
      n += 2;
      markInteger(n - 2);
      markInteger(n - 1);
    }
    const int tu = uvVariables + 2 * seam.segment, tv = tu + 1;
    auto hp = OpenMesh::make_smart(mesh.halfedge_handle(seam.alongHalfedge), mesh);
    auto ho = hp.opp();
    const Eigen::Matrix2d R = quarterTurns(-seam.periodJump);
    // Endpoint from(hp): corner prev(hp) on the left, corner ho on the right. Endpoint
    // to(hp): corner hp on the left, corner prev(ho) on the right.
    const std::pair<int, int> sides[2] = {{hp.prev().idx(), ho.idx()}, {hp.idx(), ho.prev().idx()}};
    for (auto [cf, cg] : sides) {
      for (int c = 0; c < 2; ++c) {
        LinearConstraint row;
        row.terms.push_back({uVar(cg) + c, 1.0});
        for (int d = 0; d < 2; ++d)
          if (R(c, d) != 0) row.terms.push_back({uVar(cf) + d, -R(c, d)});
        row.terms.push_back({c == 0 ? tu : tv, -1.0});
        constraints.push_back(std::move(row));
      }
    }
  }
  // Boundary (and feature) edges on iso-lines: the coordinate across the edge is a
  // constant integer, chosen by which axis of the combed frame the edge follows.
  auto alignEdge = [&](OpenMesh::SmartHalfedgeHandle hh) {
    const MapElement& el = elements[hh.face().idx()];
    const FaceFrame& fr = geometry.frames[hh.face().idx()];
    Vec3 E = mesh.point(hh.to()) - mesh.point(hh.from());
    Eigen::Vector2d d(dot(E, fr.e1), dot(E, fr.e2));
    int across = std::fabs(d.dot(el.a)) >= std::fabs(d.dot(el.b)) ? 1 : 0;  // along u: v is constant
    int from = uVar(hh.prev().idx()) + across, to = uVar(hh.idx()) + across;
    if (from != to) constraints.push_back(LinearConstraint{{{from, 1.0}, {to, -1.0}}, 0.0});
    markInteger(from);
  };
  for (auto hh : mesh.halfedges()) {
    if (hh.is_boundary()) continue;
    if (options.boundaryIsoLines && hh.opp().is_boundary()) alignEdge(hh);
    else if (!options.featureEdges.empty() && options.featureEdges[hh.edge().idx()] && !hh.edge().is_boundary())
      alignEdge(hh);
  }
  // Singular vertices on integer points (one instance each; the others follow).
  std::vector<int> anyCorner(mesh.n_vertices(), -1);
  for (auto hh : mesh.halfedges())
    if (!hh.is_boundary() && anyCorner[hh.to().idx()] < 0) anyCorner[hh.to().idx()] = hh.idx();
  for (int v : singularVertices) {
    if (v < 0 || anyCorner[v] < 0) continue;
    markInteger(uVar(anyCorner[v]));
    markInteger(uVar(anyCorner[v]) + 1);
  }
  // Gauge: one instance per component at the origin, a singular one where possible.
  {
    std::vector<int> component(mesh.n_faces(), -1);
    std::vector<char> componentHasGauge;
    std::vector<char> singular(mesh.n_vertices(), 0);
    for (int v : singularVertices)
      if (v >= 0) singular[v] = 1;
    int components = 0;
    std::vector<int> stack;
    for (auto seed : mesh.faces()) {
      if (component[seed.idx()] >= 0) continue;
      int gaugeCorner = seed.halfedge().idx();
      component[seed.idx()] = components;
      stack.assign(1, seed.idx());
      bool foundSingular = false;
      while (!stack.empty()) {
        auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(stack.back())), mesh);
        stack.pop_back();
        for (auto hh : f.halfedges()) {
          if (!foundSingular && singular[hh.to().idx()]) {
            gaugeCorner = anyCorner[hh.to().idx()];
            foundSingular = true;
          }
          auto g = hh.opp().face();
          if (g.is_valid() && component[g.idx()] < 0) {
            component[g.idx()] = components;
            stack.push_back(g.idx());
          }
        }
      }
      ++components;
      for (int c = 0; c < 2; ++c) constraints.push_back(LinearConstraint{{{uVar(gaugeCorner) + c, 1.0}}, 0.0});
    }
  }
  result.integerVariables = static_cast<int>(integers.size());

  std::vector<double> weight(mesh.n_faces(), 1.0);
  // A's pattern is the same for every weight: built once, then the element entries are
  // added at positions found once (the same summation order in every round).
  std::vector<std::array<int, 18>> entryPosition(mesh.n_faces());
  MixedIntegerProblem problem;
  {
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(18 * mesh.n_faces());
    for (auto f : mesh.faces()) {
      const MapElement& el = elements[f.idx()];
      if (el.area <= 0) continue;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          triplets.emplace_back(uVar(el.corner[i]), uVar(el.corner[j]), 0.0);
          triplets.emplace_back(uVar(el.corner[i]) + 1, uVar(el.corner[j]) + 1, 0.0);
        }
    }
    problem.A.resize(n, n);
    problem.A.setFromTriplets(triplets.begin(), triplets.end());
    problem.A.makeCompressed();
    const int* outer = problem.A.outerIndexPtr();
    const int* inner = problem.A.innerIndexPtr();
    auto position = [&](int row, int col) {
      return int(std::lower_bound(inner + outer[col], inner + outer[col + 1], row) - inner);
    };
    for (auto f : mesh.faces()) {
      const MapElement& el = elements[f.idx()];
      if (el.area <= 0) continue;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
          const int vi = uVar(el.corner[i]), vj = uVar(el.corner[j]);
          entryPosition[f.idx()][2 * (3 * i + j)] = position(vi, vj);
          entryPosition[f.idx()][2 * (3 * i + j) + 1] = position(vi + 1, vj + 1);
        }
    }
    problem.constraints = std::move(constraints);
    problem.integerVariables = integers;
  }
  auto assemble = [&]() {
    double* values = problem.A.valuePtr();
    std::fill(values, values + problem.A.nonZeros(), 0.0);
    problem.b = Eigen::VectorXd::Zero(n);
    for (auto f : mesh.faces()) {
      const MapElement& el = elements[f.idx()];
      if (el.area <= 0) continue;
      const double wa = weight[f.idx()] * el.area;
      const std::array<int, 18>& at = entryPosition[f.idx()];
      for (int i = 0; i < 3; ++i) {
        const int vi = uVar(el.corner[i]);
        for (int j = 0; j < 3; ++j) {
          const double k = 2 * wa * el.grad[i].dot(el.grad[j]);
          values[at[2 * (3 * i + j)]] += k;
          values[at[2 * (3 * i + j) + 1]] += k;
        }
        problem.b[vi] += 2 * wa * s * el.grad[i].dot(el.a);
        problem.b[vi + 1] += 2 * wa * s * el.grad[i].dot(el.b);
      }
    }
  };
  auto extract = [&](const Eigen::VectorXd& x) {
    result.map.cornerUv.assign(mesh.n_halfedges(), Uv{0.0, 0.0});
    for (auto hh : mesh.halfedges())
      if (!hh.is_boundary()) result.map.cornerUv[hh.idx()] = {x[uVar(hh.idx())], x[uVar(hh.idx()) + 1]};
  };
  auto faceUv = [&](const MapElement& el) {
    std::array<Eigen::Vector2d, 3> uv;
    for (int i = 0; i < 3; ++i) uv[i] = {result.map.cornerUv[el.corner[i]][0], result.map.cornerUv[el.corner[i]][1]};
    return uv;
  };
  // Folded or degenerate: det J <= a round-off level of the target det s^2. A tolerance
  // rather than the sign, because triangles collapsed to a point or a segment (two
  // singularities on one grid point) have det 0 up to round-off, and the stiffening
  // treats flipped ones very differently: a sign decided by round-off would steer the
  // rounds differently for the same mesh moved rigidly.
  double foldTolerance = 1e-12 * s * s;
  auto countFlips = [&]() {
    int flipped = 0;
    for (auto f : mesh.faces())
      if (elements[f.idx()].area > 0 && faceJacobian(elements[f.idx()], faceUv(elements[f.idx()])).det <= foldTolerance)
        ++flipped;
    return flipped;
  };
  // Energy at unit weights, in the units of the thesis' E = sum A (|h grad u - u_t|^2 ...) / h^2.
  auto unitEnergy = [&]() {
    double energy = 0;
    for (auto f : mesh.faces()) {
      const MapElement& el = elements[f.idx()];
      if (el.area <= 0) continue;
      auto uv = faceUv(el);
      Eigen::Vector2d gu(0, 0), gv(0, 0);
      for (int i = 0; i < 3; ++i) {
        gu += uv[i][0] * el.grad[i];
        gv += uv[i][1] * el.grad[i];
      }
      energy += el.area * ((gu - s * el.a).squaredNorm() + (gv - s * el.b).squaredNorm());
    }
    return energy;
  };
  // Stiffening (BZK09 section 5, param/Stiffening.h): raise the weight of distorted
  // triangles; `rule` says which and by what.
  auto stiffen = [&](StiffeningRule rule) {
    std::vector<double> distortion(mesh.n_faces(), 10.0);
    std::vector<char> folded(mesh.n_faces(), 0);
    for (auto f : mesh.faces()) {
      const MapElement& el = elements[f.idx()];
      if (el.area <= 0) continue;
      Jacobian j = faceJacobian(el, faceUv(el));
      Eigen::JacobiSVD<Eigen::Matrix2d> svd(j.J);
      folded[f.idx()] = j.det <= foldTolerance;
      const Eigen::Vector2d sigma = svd.singularValues();
      distortion[f.idx()] = stiffeningDistortion(sigma[0], sigma[1], s * el.density, folded[f.idx()]);
    }
    const std::vector<double> increment = stiffeningIncrements(mesh, distortion, folded, rule, options.stiffeningRate,
                                                               options.stiffeningMax);
    for (size_t f = 0; f < increment.size(); ++f) weight[f] += increment[f];
  };
  assemble();
  result.seconds.assembly = since(t1);

  // Nearby singular vertices that rounded onto one grid point get a separation
  // constraint (param/SingularSeparation.h; fertility at 3000 quads: an edge of 4.2
  // units at a grid spacing of 4.5; spot at 500: pairs three rings apart), with the
  // frame's image of a -> b as the step, and the map is solved again (a few passes).
  auto cornerImage = [&](int from, int to) -> Eigen::Vector2d {
    const MapElement& el = elements[mesh.face_handle(mesh.halfedge_handle(from)).idx()];
    auto local = [&](int corner) { return el.x[std::find(el.corner.begin(), el.corner.end(), corner) - el.corner.begin()]; };
    const Eigen::Vector2d d = local(to) - local(from);
    return s * Eigen::Vector2d(d.dot(el.a), d.dot(el.b));
  };
  UnionFind separatedGroup(mesh.n_vertices());
  auto collapsedSingularPairs = [&]() {
    SingularSeparationInput input;
    input.mesh = &mesh;
    input.topology = &topo;
    input.singular = &singularVertex;
    input.map = &result.map;
    input.image = cornerImage;
    return collapsedSingularPairSeparations(input, separatedGroup);
  };
  // Boundary chains facing each other on one iso-line (a small hole or a thin strip
  // collapsed; param/BoundarySeparation.h), separated in the same passes.
  std::unique_ptr<BoundarySeparation> boundarySeparation;
  auto makeBoundarySeparation = [&]() {
    if (options.boundaryIsoLines && options.separateBoundaryPieces)
      boundarySeparation = std::make_unique<BoundarySeparation>(
          BoundarySeparationInput{&mesh, &cut, &topo, h, cornerImage, &singularVertex}, options.boundarySeparation);
  };
  makeBoundarySeparation();

  auto check = [](MixedIntegerResult solved) { return requireSolved(std::move(solved), "parametrization"); };
  auto integral = [&](const MixedIntegerResult& solved) { return integralSolution(solved, integers); };  // else not kept

  // The first integer map of the current constraints: one elimination, reduction map
  // and symbolic analysis, kept in `solver` for the stiffening rounds. With
  // relaxedRounds, where the relaxed (continuous) map already folds, the weights are
  // stiffened on it first, so that the rounding works in a metric in which the
  // continuous map is fold-free; flips left after rounding come from the integers.
  std::unique_ptr<MixedIntegerSolver> solver;
  auto newSolver = [&]() {
    solver = std::make_unique<MixedIntegerSolver>(n, problem.constraints, problem.integerVariables, options.mixedInteger);
  };
  // Rows for the solver (moved into problem.constraints): on its kept factor, or a new
  // solver. Returns the constraint count before them and the solver they replaced (null
  // on the kept factor), for undoRows.
  // PerPass keeps the re-elimination (see MiqOptions::separationsOnKeptFactor).
  const bool keptFactor =
      options.separationsOnKeptFactor && options.separationSchedule == SeparationSchedule::InStiffening;
  auto appendRows = [&](std::vector<LinearConstraint> rows) {
    const size_t before = problem.constraints.size();
    for (auto& row : rows) problem.constraints.push_back(std::move(row));
    std::unique_ptr<MixedIntegerSolver> replaced;
    if (keptFactor && solver) {
      if (solver->appendConstraints({problem.constraints.begin() + std::ptrdiff_t(before), problem.constraints.end()}))
        ++result.separationsOnKeptFactor;
    } else {
      replaced = std::move(solver);
      newSolver();
    }
    return std::make_pair(before, std::move(replaced));
  };
  auto undoRows = [&](std::pair<size_t, std::unique_ptr<MixedIntegerSolver>> appended) {
    problem.constraints.resize(appended.first);
    if (appended.second) solver = std::move(appended.second);
    else solver->truncateConstraints(appended.first);
  };
  auto firstIntegerMap = [&](bool relaxedRounds, bool freshSolver = true) {
    const auto tPass = Clock::now();
    if (freshSolver || !solver) newSolver();
    result.seconds.passSetup.push_back(since(tPass));
    Eigen::VectorXd lastRelaxed;
    if (relaxedRounds && options.relaxedStiffeningRounds > 0) {
      // The relaxed solves leave their factorisation in the solver: the rounding below
      // starts from the last one without factorising again.
      MixedIntegerResult relaxed = check(solver->solveRelaxed(problem.A, problem.b));
      result.firstSolver = relaxed;  // replaced by the integer solve if no round follows
      for (int round = 0; round < options.relaxedStiffeningRounds; ++round) {
        extract(relaxed.x);
        const int flips = countFlips();
        if (round == 0) result.flippedRelaxed = flips;
        if (flips == 0) break;
        stiffen(StiffeningRule::DistortionLaplacian);
        assemble();
        relaxed = check(solver->solveRelaxed(problem.A, problem.b));
        ++result.relaxedStiffeningRoundsUsed;
      }
      // The map's size from the relaxed map: everything that depends on h moves to the
      // new one; the relaxed map at it is the triangular solves on the kept factor (the
      // matrix and the weights do not depend on h).
      extract(relaxed.x);
      result.relaxedArea = mapAreaInCells(mesh, result.map);
      const double requested = requestedMapArea(geometry, options);
      if (options.relaxedSizeTolerance > 0 && result.prescaledFrom == 0 &&
          mapSizeMisses(result.relaxedArea, requested, MapSizeOptions{options.relaxedSizeTolerance})) {
        result.prescaledFrom = h;
        h = edgeLengthForArea(h, result.relaxedArea, requested);
        const double ratio = (1.0 / h) / s;
        s = 1.0 / h;
        result.edgeLength = h;
        result.map.scale = s;
        foldTolerance = 1e-12 * s * s;
        makeBoundarySeparation();
        assemble();
        relaxed = check(solver->solveRelaxed(problem.A, problem.b));
        // The unit-weight relaxed solve (kept for the boundary separation's search) is
        // linear in 1/h as well.
        if (result.relaxedStiffeningRoundsUsed > 0) {
          result.firstSolver.x *= ratio;
          result.firstSolver.relaxedX *= ratio;
          result.firstSolver.energy *= ratio * ratio;
          result.firstSolver.relaxedEnergy *= ratio * ratio;
        } else {
          result.firstSolver = relaxed;
        }
      }
      lastRelaxed = std::move(relaxed.x);
    }
    if (lastRelaxed.size() > 0 && options.separateOnRelaxedMap) {
      // Pairs already on one point in the relaxed map will round onto it: separated
      // before the first rounding (one elimination instead of a pass per rounding).
      extract(lastRelaxed);
      std::vector<LinearConstraint> separations = collapsedSingularPairs();
      if (!separations.empty()) {
        result.separatedSingularPairs += int(separations.size()) / 2;
        appendRows(std::move(separations));
      }
    }
    result.solver = check(solver->solve(problem.A, problem.b));
    if (!integral(result.solver) && result.relaxedStiffeningRoundsUsed > 0) {  // round at unit weights instead
      ++result.rejectedSolves;
      std::fill(weight.begin(), weight.end(), 1.0);
      assemble();
      result.solver = check(solver->solve(problem.A, problem.b));
    }
    if (result.relaxedStiffeningRoundsUsed == 0) result.firstSolver = result.solver;
    extract(result.solver.x);
    result.flipped = result.flippedBeforeStiffening = countFlips();
    result.energyBeforeStiffening = unitEnergy();
    result.seconds.solve += since(tPass);
    result.seconds.passSolve.push_back(since(tPass) - result.seconds.passSetup.back());
  };

  // One stiffening round: raised weights, then a solve that re-rounds (or keeps the
  // integers); a re-rounding that comes out fractional is replaced by a solve with the
  // last integral map's integers. Empty when a solve fails.
  auto stiffeningRound = [&]() -> std::optional<MixedIntegerResult> {
    const auto tWeights = Clock::now();
    stiffen(options.stiffeningRule);
    assemble();
    result.seconds.stiffenWeights += since(tWeights);
    const bool reround = options.stiffeningSolve == StiffeningSolve::Reround;
    MixedIntegerResult solved = reround ? solver->solve(problem.A, problem.b)
                                        : solver->solveWithFixedIntegers(problem.A, problem.b, result.solver.x);
    if (!solved.success) return std::nullopt;
    if (reround) ++result.stiffeningReroundings;
    ++result.stiffeningRoundsUsed;
    if (!integral(solved)) {
      ++result.rejectedSolves;
      solved = solver->solveWithFixedIntegers(problem.A, problem.b, result.solver.x);
      if (!solved.success) return std::nullopt;
    }
    return solved;
  };

  // Rounds that stopped helping (MiqOptions::stiffeningPatience): each costs a solve.
  auto stopStiffening = [&](int roundsSinceBest) {
    return options.stiffeningPatience > 0 && roundsSinceBest >= options.stiffeningPatience;
  };

  // Stiffening of the integer map: re-solve with raised weights while triangles fold,
  // keep the round with the fewest.
  auto stiffenIntegerMap = [&]() {
    const auto t3 = Clock::now();
    result.stiffeningFlips.clear();
    result.stiffeningRoundsUsed = 0;
    result.stiffeningReroundings = 0;
    IntegerGridMap bestMap = result.map;
    MixedIntegerResult bestSolver = result.solver;
    int bestFlips = result.flipped;
    int roundsSinceBest = 0;
    for (int round = 0; round < options.stiffeningRounds && bestFlips > 0 && !stopStiffening(roundsSinceBest); ++round) {
      std::optional<MixedIntegerResult> next = stiffeningRound();
      if (!next) break;
      MixedIntegerResult solved = std::move(*next);
      extract(solved.x);
      const int flips = countFlips();
      result.stiffeningFlips.push_back(flips);
      ++roundsSinceBest;
      if (flips < bestFlips) {
        bestFlips = flips;
        bestMap = result.map;
        bestSolver = solved;
        roundsSinceBest = 0;
      }
      result.solver = std::move(solved);
    }
    result.map = std::move(bestMap);
    result.solver = std::move(bestSolver);
    result.flipped = bestFlips;
    result.seconds.stiffening += since(t3);
    result.seconds.passStiffening.push_back(since(t3));
  };

  // Separation constraints for the singular pairs the kept map put on one grid point,
  // then the first integer map again (fromUnitWeights: the stiffening weights dropped,
  // as after a stiffening they belong to the old integers). A separation that
  // contradicts the other constraints (e.g. two boundary singularities on one iso-line)
  // makes the elimination drop a row: that pass is undone. True when a pass was kept.
  auto resolveWith = [&](std::vector<LinearConstraint> separations, int singularRows, bool fromUnitWeights) {
    MiqResult previous = result;
    const std::vector<double> previousWeight = weight;
    result.separatedSingularPairs += singularRows / 2;
    result.separatedBoundaryPieces += int(separations.size()) - singularRows;
    auto appended = appendRows(std::move(separations));
    if (fromUnitWeights) {
      std::fill(weight.begin(), weight.end(), 1.0);
      assemble();
    }
    firstIntegerMap(false, false);
    if (result.solver.inconsistentConstraints <= previous.solver.inconsistentConstraints) return true;
    const MiqTimings seconds = result.seconds;
    result = std::move(previous);
    result.seconds = seconds;
    ++result.refusedSeparations;
    undoRows(std::move(appended));
    weight = previousWeight;
    assemble();
    return false;
  };
  // A pass whose boundary rows contradict the constraints (the chains can be tied through
  // seams and boundary cones in ways the search does not see) is tried again with the
  // singular rows alone; cone rows first with all of them, then without (as below).
  auto separateAndResolve = [&](bool fromUnitWeights) {
    std::vector<LinearConstraint> separations = collapsedSingularPairs();
    const int singularRows = int(separations.size());
    std::vector<LinearConstraint> withBoundary = separations, withCones;
    if (boundarySeparation) {
      BoundarySeparationResult found =
          boundarySeparation->separations({&result.solver.x, &result.firstSolver.relaxedX, &result.solver.relaxedX});
      for (auto& row : found.rows) withBoundary.push_back(std::move(row));
      if (!found.coneRows.empty()) withCones = withBoundary;
      for (auto& row : found.coneRows) withCones.push_back(std::move(row));
    }
    if (!withCones.empty() && resolveWith(std::move(withCones), singularRows, fromUnitWeights)) return true;
    if (int(withBoundary.size()) > singularRows) {
      if (resolveWith(std::move(withBoundary), singularRows, fromUnitWeights)) return true;
      ++result.refusedBoundarySeparations;
    }
    return !separations.empty() && resolveWith(std::move(separations), singularRows, fromUnitWeights);
  };

  // SeparationSchedule::InStiffening: the collapsed pairs of the current map (result.map,
  // from result.solver) get their rows and the map is solved again at the same weights.
  // Each attempt counts against maxSeparations; undone like a refused pass when the rows make a constraint inconsistent or the solve
  // fails or comes out fractional. True when the map was replaced.
  auto separateInPlace = [&](int& attempts) {
    if (attempts >= options.maxSeparations) return false;
    std::vector<LinearConstraint> separations = collapsedSingularPairs();
    const int singularRows = int(separations.size());
    std::vector<LinearConstraint> withBoundary = separations, withCones;
    if (boundarySeparation) {
      BoundarySeparationResult found =
          boundarySeparation->separations({&result.solver.x, &result.firstSolver.relaxedX, &result.solver.relaxedX});
      for (auto& row : found.rows) withBoundary.push_back(std::move(row));
      if (!found.coneRows.empty()) withCones = withBoundary;
      for (auto& row : found.coneRows) withCones.push_back(std::move(row));
    }
    auto attempt = [&](std::vector<LinearConstraint> rows) {
      ++attempts;
      const auto tSetup = Clock::now();
      const int boundaryRows = int(rows.size()) - singularRows;
      auto appended = appendRows(std::move(rows));
      result.seconds.passSetup.push_back(since(tSetup));
      MixedIntegerResult solved = solver->solve(problem.A, problem.b);
      result.seconds.passSolve.push_back(since(tSetup) - result.seconds.passSetup.back());
      if (solved.success && integral(solved) && solved.inconsistentConstraints <= result.solver.inconsistentConstraints) {
        result.separatedSingularPairs += singularRows / 2;
        result.separatedBoundaryPieces += boundaryRows;
        result.solver = std::move(solved);
        extract(result.solver.x);
        return true;
      }
      ++result.refusedSeparations;
      undoRows(std::move(appended));
      return false;
    };
    // Boundary rows that contradict the constraints (chains tied through seams and
    // boundary cones in ways the search does not see): tried again with the singular
    // rows alone. Rows moving interior cones off a boundary iso-line go first with all
    // the others, then the others without them (a cone's offset to the boundary can be
    // tied through its seams).
    if (!withCones.empty() && attempt(std::move(withCones))) return true;
    if (int(withBoundary.size()) > singularRows && attempts < options.maxSeparations) {
      if (attempt(std::move(withBoundary))) return true;
      ++result.refusedBoundarySeparations;
    }
    return singularRows > 0 && attempts < options.maxSeparations && attempt(std::move(separations));
  };

  // One stiffening for every separation (SeparationSchedule::InStiffening): the weights
  // grow on through the separations instead of a new pass from unit weights for each,
  // and the map kept is the one with the fewest flips of all rounds (each is seamless
  // and integral; the separation rows only steer the rounding off collapses).
  auto stiffenAndSeparate = [&]() {
    const auto t3 = Clock::now();
    int separations = 0;
    if (separateInPlace(separations)) result.flipped = countFlips();
    IntegerGridMap bestMap = result.map;
    MixedIntegerResult bestSolver = result.solver;
    int bestFlips = result.flipped;
    int roundsSinceBest = 0;
    for (int round = 0; round < options.stiffeningRounds && bestFlips > 0 && !stopStiffening(roundsSinceBest); ++round) {
      std::optional<MixedIntegerResult> next = stiffeningRound();
      if (!next) break;
      MixedIntegerResult solved = std::move(*next);
      result.solver = std::move(solved);
      extract(result.solver.x);
      const int boundaryPiecesBefore = result.separatedBoundaryPieces;
      separateInPlace(separations);
      const int flips = countFlips();
      result.stiffeningFlips.push_back(flips);
      // The maps before a boundary separation had a hole or strip collapsed, which the
      // flip count does not see (the foldover repair can fix flips, not a lost hole).
      ++roundsSinceBest;
      if (flips < bestFlips || result.separatedBoundaryPieces > boundaryPiecesBefore) {
        bestFlips = flips;
        bestMap = result.map;
        bestSolver = result.solver;
        roundsSinceBest = 0;
      }
    }
    result.map = std::move(bestMap);
    result.solver = std::move(bestSolver);
    result.flipped = bestFlips;
    result.seconds.stiffening += since(t3);
    result.seconds.passStiffening.push_back(since(t3));
  };

  firstIntegerMap(true);
  if (options.separationSchedule == SeparationSchedule::InStiffening) {
    stiffenAndSeparate();
  } else {
    // Most collapses show in the first integer map: separated before the stiffening, whose
    // rounds would otherwise be spent on a map about to be replaced; the stiffening's
    // re-roundings may collapse other pairs, separated (and stiffened again) after it.
    int passes = 0;
    while (options.separateBeforeStiffening && passes < options.maxSeparations && separateAndResolve(false)) ++passes;
    stiffenIntegerMap();
    while (passes < options.maxSeparations && separateAndResolve(true)) {
      ++passes;
      stiffenIntegerMap();
    }
  }
  // Whole-mesh maps only: a local problem's outer faces (no instance) are left alone.
  bool everyCornerSolved = true;
  for (auto hh : mesh.halfedges())
    if (!hh.is_boundary() && topo.cornerInstance[hh.idx()] < 0) everyCornerSolved = false;
  // And InStiffening only: PerPass, the comparison schedule, keeps its pinned maps
  // (beetle @2000: a kept trial, 100 -> 99 flips, cost the small hole, which neither
  // separation search sees in the trial).
  const bool inStiffening = options.separationSchedule == SeparationSchedule::InStiffening;
  if (options.repairConeTurning && result.flipped > 0 && everyCornerSolved && inStiffening) {
    // Cones a full turn short (param/ConeTurningRepair.h): trial rows on the kept factor,
    // at the last round's weights; the counters of the separations are not theirs.
    ConeTurningRepairInput input{&mesh, &topo, singularVertices, {}, {}};
    std::vector<int> cones;
    for (int v : singularVertices)
      if (v >= 0) cones.push_back(v);
    std::sort(cones.begin(), cones.end());
    cones.erase(std::unique(cones.begin(), cones.end()), cones.end());
    input.index4 = computeFieldIndicesAt(mesh, geometry, field, cones).index4;
    input.group = [&](int v) { return int(separatedGroup.find(size_t(v))); };
    input.pinned.assign(mesh.n_vertices(), 0);
    std::vector<char> pinnedInstance(size_t(topo.instances), 0);
    for (const LinearConstraint& row : problem.constraints)  // the gauge: a variable alone in a row
      if (row.terms.size() == 1 && row.terms[0].first >= 0 && row.terms[0].first < uvVariables)
        pinnedInstance[size_t(row.terms[0].first / 2)] = 1;
    for (auto hh : mesh.halfedges())
      if (!hh.is_boundary() && topo.cornerInstance[hh.idx()] >= 0 && pinnedInstance[size_t(topo.cornerInstance[hh.idx()])])
        input.pinned[size_t(hh.to().idx())] = 1;
    const int separationsOnKeptFactor = result.separationsOnKeptFactor;
    std::optional<std::pair<size_t, std::unique_ptr<MixedIntegerSolver>>> appended;
    input.solve = [&](const std::vector<LinearConstraint>& rows) {
      if (appended) undoRows(std::move(*appended));
      appended = appendRows(rows);
      ConeTurningTrial trial;
      trial.solution = solver->solve(problem.A, problem.b);
      trial.solved = trial.solution.success && integral(trial.solution) &&
                     trial.solution.inconsistentConstraints <= result.solver.inconsistentConstraints;
      if (trial.solved) {
        extract(trial.solution.x);
        trial.map = result.map;
        trial.flips = countFlips();
      }
      return trial;
    };
    ConeTurningTrial kept{true, result.map, result.flipped, result.solver};
    result.coneTurning = repairConeTurning(input, kept, options.coneTurning);
    result.map = std::move(kept.map);
    result.solver = std::move(kept.solution);
    result.flipped = kept.flips;
    if (appended) undoRows(std::move(*appended));
    result.separationsOnKeptFactor = separationsOnKeptFactor;
  }
  result.droppedConstraints = result.solver.droppedConstraints;

  result.energy = unitEnergy();
  return result;
}

}  // namespace quadcage
