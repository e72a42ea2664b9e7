#include "param/SmoothFinish.h"

#include <Eigen/SparseCore>
#include <chrono>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mesh/UnionFind.h"
#include "param/MapElement.h"  // quarterTurns
#include "param/SingularSeparation.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
constexpr double kPi = 3.14159265358979323846;

int mod4(int k) { return ((k % 4) + 4) % 4; }

Eigen::Vector2d vec(const Uv& p) { return {p[0], p[1]}; }

// The transition across the cut edge of halfedge h from the chart of face(h) to the
// chart of face(opp h), read off the smooth map: uv_right ~ R^rotation uv_left + t.
struct SmoothTransition {
  int rotation = 0;
  double angleDeviation = 0;            // radians from the quarter turn
  Eigen::Vector2d translationFrom{0, 0}, translationTo{0, 0};  // at from(h), to(h)
};

// rotation >= 0: that quarter turn instead of the nearest one (a cancelled dipole's path).
SmoothTransition smoothTransition(const IntegerGridMap& map, OpenMesh::SmartHalfedgeHandle h, int rotation = -1) {
  auto o = h.opp();
  Eigen::Vector2d l0 = vec(map.cornerUv[h.prev().idx()]), l1 = vec(map.cornerUv[h.idx()]);
  Eigen::Vector2d r0 = vec(map.cornerUv[o.idx()]), r1 = vec(map.cornerUv[o.prev().idx()]);
  Eigen::Vector2d el = l1 - l0, er = r1 - r0;
  SmoothTransition t;
  const double angle = std::atan2(el[0] * er[1] - el[1] * er[0], el.dot(er));
  const long k = std::lround(angle / (kPi / 2));
  t.rotation = rotation >= 0 ? mod4(rotation) : mod4(static_cast<int>(k));
  t.angleDeviation = std::fabs(angle - k * (kPi / 2));
  const Eigen::Matrix2d R = quarterTurns(t.rotation);
  t.translationFrom = r0 - R * l0;
  t.translationTo = r1 - R * l1;
  return t;
}

double distanceToGrid(const Eigen::Vector2d& p) {
  return std::max(std::fabs(p[0] - std::round(p[0])), std::fabs(p[1] - std::round(p[1])));
}

// round(defect / (pi/2)) of interior vertex v in `map` (defect = 2 pi - its uv corner angles).
int uvIndex4(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartVertexHandle v) {
  double angleSum = 0;
  for (auto hh : v.incoming_halfedges()) {
    if (hh.is_boundary()) continue;
    const Eigen::Vector2d c = vec(map.cornerUv[hh.idx()]);
    const Eigen::Vector2d a = vec(map.cornerUv[hh.next().idx()]) - c;
    const Eigen::Vector2d p = vec(map.cornerUv[hh.prev().idx()]) - c;
    angleSum += std::atan2(std::fabs(a[0] * p[1] - a[1] * p[0]), a.dot(p));
  }
  (void)mesh;
  return static_cast<int>(std::lround((2 * kPi - angleSum) / (kPi / 2)));
}

// Dipole cancellation: opposite cones (holonomies h and -h mod 4) joined by a short
// path of interior cut edges. Adding d to the quarter turn of every path edge (walked
// from a to b; -d on the opposite halfedge) changes the holonomy of a by +d and of b by
// -d and leaves the inner vertices' unchanged (each has one path edge in, one out), so
// d = -h removes both and the index sum is unchanged. Shortest paths first, each cone
// in one pair at most. Returns the number of pairs cancelled.
int cancelDipoles(const TriMesh& mesh, const CutGraph& cut, std::vector<int>& rotation, int maxCutEdges,
                  std::vector<char>* changedEdge) {
  if (maxCutEdges <= 0) return 0;
  auto holonomy = [&](OpenMesh::SmartVertexHandle v) {
    int h = 0;
    for (auto out : v.outgoing_halfedges()) h += rotation[out.idx()];
    return mod4(h);
  };
  std::vector<int> hol(mesh.n_vertices(), 0);
  std::vector<int> cones;
  for (auto v : mesh.vertices())
    if (!v.is_boundary() && (hol[v.idx()] = holonomy(v)) != 0) cones.push_back(v.idx());
  struct Candidate {
    int length, a, b;
    std::vector<int> path;  // halfedges from a to b
  };
  std::vector<Candidate> candidates;
  std::vector<int> depth(mesh.n_vertices(), -1), via(mesh.n_vertices(), -1);
  for (int a : cones) {
    std::vector<int> queue{a}, seen{a};
    depth[a] = 0;
    for (size_t q = 0; q < queue.size(); ++q) {
      auto v = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(queue[q])), mesh);
      const int b = v.idx();
      if (b != a && !v.is_boundary() && hol[b] != 0 && mod4(hol[a] + hol[b]) == 0 && a < b) {
        Candidate c{depth[b], a, b, {}};
        for (int x = b; x != a; x = mesh.from_vertex_handle(mesh.halfedge_handle(via[x])).idx()) c.path.push_back(via[x]);
        std::reverse(c.path.begin(), c.path.end());
        candidates.push_back(std::move(c));
      }
      if (depth[b] == maxCutEdges || (b != a && v.is_boundary())) continue;
      for (auto out : v.outgoing_halfedges()) {
        if (!cut.isCut(out.edge().idx()) || out.edge().is_boundary()) continue;
        const int w = out.to().idx();
        if (depth[w] >= 0) continue;
        depth[w] = depth[b] + 1;
        via[w] = out.idx();
        queue.push_back(w);
        seen.push_back(w);
      }
    }
    for (int w : seen) depth[w] = -1;
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.length < y.length; });
  std::vector<char> used(mesh.n_vertices(), 0);
  int cancelled = 0;
  for (const Candidate& c : candidates) {
    if (used[c.a] || used[c.b]) continue;
    const int d = mod4(-hol[c.a]);
    for (int h : c.path) {
      auto hh = OpenMesh::make_smart(mesh.halfedge_handle(static_cast<unsigned>(h)), mesh);
      rotation[h] = mod4(rotation[h] + d);
      rotation[hh.opp().idx()] = mod4(rotation[hh.opp().idx()] - d);
      if (changedEdge) (*changedEdge)[hh.edge().idx()] = 1;
    }
    used[c.a] = used[c.b] = 1;
    ++cancelled;
  }
  return cancelled;
}

// A cut edge of a seam segment, walked along `along` (left side face(along)).
struct SeamEdge {
  int along;
  int segment;
};

}  // namespace

namespace {
SmoothFinishResult finishOnce(const TriMesh& mesh, const CutGraph& cut, const IntegerGridMap& smoothMap,
                              const SmoothFinishOptions& options) {
  auto t0 = Clock::now();
  SmoothFinishResult result;
  result.map.scale = smoothMap.scale;
  if (smoothMap.cornerUv.size() != mesh.n_halfedges()) {
    result.message = "the smooth map has no corner per halfedge";
    return result;
  }
  const CutMeshTopology topo = cutMeshTopology(mesh, cut);
  const int uvVariables = 2 * topo.instances;
  auto uVar = [&](int halfedge) { return 2 * topo.cornerInstance[halfedge]; };
  Eigen::VectorXd smoothX = Eigen::VectorXd::Zero(uvVariables);
  for (auto hh : mesh.halfedges())
    if (!hh.is_boundary()) smoothX.segment<2>(uVar(hh.idx())) = vec(smoothMap.cornerUv[hh.idx()]);

  // 1. The quarter turn of every cut edge, per halfedge (from face(h) to face(opp h)).
  std::vector<int> rotation(mesh.n_halfedges(), 0);
  std::vector<int> cutDegree(mesh.n_vertices(), 0);
  for (auto e : mesh.edges()) {
    if (!cut.isCut(e.idx()) || e.is_boundary()) continue;
    ++result.cutEdges;
    ++cutDegree[e.v0().idx()];
    ++cutDegree[e.v1().idx()];
    SmoothTransition t = smoothTransition(smoothMap, e.h0());
    rotation[e.h0().idx()] = t.rotation;
    rotation[e.h1().idx()] = mod4(-t.rotation);
    result.maxAngleDegrees = std::max(result.maxAngleDegrees, t.angleDeviation * 180 / kPi);
  }
  // 2a. The smooth map's cones (holonomy of the nearest quarter turns), then the
  // cancellation of close opposite pairs: the schedule leaves dipoles one mesh edge
  // apart (spot, kitten, fandisk at 3000 quads), and both ends on integer points fold
  // or collapse the edge between them.
  for (auto v : mesh.vertices()) {
    if (v.is_boundary()) continue;
    int holonomy = 0;
    for (auto out : v.outgoing_halfedges()) holonomy += rotation[out.idx()];
    if (mod4(holonomy) != 0) {
      ++result.conesBeforeCancellation;
      result.indexSum4Before += uvIndex4(mesh, smoothMap, v);
    }
  }
  std::vector<char> changedEdge(mesh.n_edges(), 0);
  result.cancelledDipoles = cancelDipoles(mesh, cut, rotation, options.dipoleMaxCutEdges, &changedEdge);
  // 2b. Cones: interior vertices whose holonomy (the quarter turns crossed going once
  // around, each outgoing spoke crossed from its left face to its right) is not zero.
  std::vector<char> singular(mesh.n_vertices(), 0);
  for (auto v : mesh.vertices()) {
    if (v.is_boundary()) continue;
    int holonomy = 0;
    for (auto out : v.outgoing_halfedges()) holonomy += rotation[out.idx()];
    if (mod4(holonomy) != 0) {
      singular[v.idx()] = 1;
      result.singularVertices.push_back(v.idx());
    }
  }
  // 3. Seam segments: chains of cut edges through regular interior vertices of cut
  // degree 2 (there the transition cannot change); one integer translation each.
  auto isNode = [&](OpenMesh::SmartVertexHandle v) {
    return cutDegree[v.idx()] != 2 || singular[v.idx()] || v.is_boundary();
  };
  std::vector<SeamEdge> seams;
  {
    std::vector<char> done(mesh.n_edges(), 0);
    auto walk = [&](OpenMesh::SmartHalfedgeHandle h) {
      const int r = rotation[h.idx()];
      const int segment = result.seamSegments++;
      while (!done[h.edge().idx()] && rotation[h.idx()] == r) {
        done[h.edge().idx()] = 1;
        seams.push_back({h.idx(), segment});
        auto v = h.to();
        if (isNode(v)) return;
        OpenMesh::SmartHalfedgeHandle next;
        for (auto out : v.outgoing_halfedges())
          if (out.edge() != h.edge() && cut.isCut(out.edge().idx()) && !out.edge().is_boundary()) next = out;
        if (!next.is_valid()) return;
        h = next;
      }
    };
    auto isSeam = [&](OpenMesh::SmartEdgeHandle e) { return cut.isCut(e.idx()) && !e.is_boundary(); };
    for (int pass = 0; pass < 2; ++pass)
      for (auto v : mesh.vertices()) {
        if (pass == 0 && !isNode(v)) continue;
        for (auto out : v.outgoing_halfedges())
          if (isSeam(out.edge()) && !done[out.edge().idx()]) walk(out);
      }
    for (auto e : mesh.edges())
      if (isSeam(e) && !done[e.idx()]) walk(e.h0());
  }

  // 4. Variables (u, v per instance, then t per segment), constraints, integers.
  const int n = uvVariables + 2 * result.seamSegments;
  std::vector<LinearConstraint> constraints;
  std::vector<int> integers;
  std::vector<char> isInteger(n, 0);
  auto markInteger = [&](int var) {
    if (!isInteger[var]) integers.push_back(var);
    isInteger[var] = 1;
  };
  Eigen::VectorXd source = Eigen::VectorXd::Zero(n);
  source.head(uvVariables) = smoothX;
  std::vector<Eigen::Vector2d> segmentSum(result.seamSegments, Eigen::Vector2d::Zero());
  std::vector<int> segmentCount(result.seamSegments, 0);
  // Segments on a cancelled dipole's path: the smooth map is a quarter turn off its new
  // rotation there, so their translations say nothing about the rounding.
  std::vector<char> segmentChanged(result.seamSegments, 0);
  std::vector<SmoothTransition> seamTransition;
  seamTransition.reserve(seams.size());
  for (const SeamEdge& seam : seams) {
    auto hp = OpenMesh::make_smart(mesh.halfedge_handle(seam.along), mesh);
    seamTransition.push_back(smoothTransition(smoothMap, hp, rotation[hp.idx()]));
    segmentSum[seam.segment] += seamTransition.back().translationFrom + seamTransition.back().translationTo;
    segmentCount[seam.segment] += 2;
    if (changedEdge[hp.edge().idx()]) segmentChanged[seam.segment] = 1;
  }
  for (int s = 0; s < result.seamSegments; ++s) {
    const int tu = uvVariables + 2 * s;
    markInteger(tu);
    markInteger(tu + 1);
    source.segment<2>(tu) = segmentSum[s] / std::max(1, segmentCount[s]);
    if (!segmentChanged[s])
      result.translationRounding = std::max(result.translationRounding, distanceToGrid(source.segment<2>(tu)));
  }
  for (size_t i = 0; i < seams.size(); ++i) {
    const SeamEdge& seam = seams[i];
    const Eigen::Vector2d mean = source.segment<2>(uvVariables + 2 * seam.segment);
    if (!segmentChanged[seam.segment])
      result.translationSpread = std::max({result.translationSpread, (seamTransition[i].translationFrom - mean).lpNorm<Eigen::Infinity>(),
                                         (seamTransition[i].translationTo - mean).lpNorm<Eigen::Infinity>()});
    auto hp = OpenMesh::make_smart(mesh.halfedge_handle(seam.along), mesh);
    auto ho = hp.opp();
    const int tu = uvVariables + 2 * seam.segment;
    const Eigen::Matrix2d R = quarterTurns(rotation[hp.idx()]);
    // from(hp): corner prev(hp) on the left, ho on the right; to(hp): hp and prev(ho).
    const std::pair<int, int> sides[2] = {{hp.prev().idx(), ho.idx()}, {hp.idx(), ho.prev().idx()}};
    for (auto [left, right] : sides)
      for (int c = 0; c < 2; ++c) {
        LinearConstraint row;
        row.terms.push_back({uVar(right) + c, 1.0});
        for (int d = 0; d < 2; ++d)
          if (R(c, d) != 0) row.terms.push_back({uVar(left) + d, -R(c, d)});
        row.terms.push_back({tu + c, -1.0});
        constraints.push_back(std::move(row));
      }
  }
  if (!options.featureEdges.empty() && options.featureEdges.size() != mesh.n_edges())
    throw std::invalid_argument("smooth finish: one feature flag per edge expected");
  auto onIsoLine = [&](OpenMesh::SmartHalfedgeHandle hh) {
    if (hh.is_boundary()) return false;
    if (hh.opp().is_boundary()) return options.boundaryIsoLines;
    return !options.featureEdges.empty() && options.featureEdges[hh.edge().idx()] != 0;
  };
  if (options.boundaryIsoLines || !options.featureEdges.empty())
    for (auto hh : mesh.halfedges()) {
      if (!onIsoLine(hh)) continue;
      const Eigen::Vector2d d = vec(smoothMap.cornerUv[hh.idx()]) - vec(smoothMap.cornerUv[hh.prev().idx()]);
      const int across = std::fabs(d[0]) >= std::fabs(d[1]) ? 1 : 0;  // along u: v is constant
      const int from = uVar(hh.prev().idx()) + across, to = uVar(hh.idx()) + across;
      if (from != to) constraints.push_back(LinearConstraint{{{from, 1.0}, {to, -1.0}}, 0.0});
      markInteger(from);
    }
  std::vector<int> anyCorner(mesh.n_vertices(), -1);
  for (auto hh : mesh.halfedges())
    if (!hh.is_boundary() && anyCorner[hh.to().idx()] < 0) anyCorner[hh.to().idx()] = hh.idx();
  for (int v : result.singularVertices) {
    markInteger(uVar(anyCorner[v]));
    markInteger(uVar(anyCorner[v]) + 1);
    for (auto hh : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).incoming_halfedges())
      if (!hh.is_boundary())
        result.coneRounding = std::max(result.coneRounding, distanceToGrid(vec(smoothMap.cornerUv[hh.idx()])));
  }
  result.integerVariables = static_cast<int>(integers.size());

  // 5. Energy: per face w_t A_t |grad uv - grad uv~|^2 (a Laplacian per coordinate with
  // the smooth map's gradients as targets; w_t = 1 until stiffening), plus the anchor.
  struct Element {
    std::array<int, 3> corner;
    std::array<Eigen::Vector2d, 3> grad;
    double area = 0;
    Eigen::Vector2d gu, gv;  // the smooth map's gradients
  };
  std::vector<Element> elements(mesh.n_faces());
  for (auto f : mesh.faces()) {
    Element& el = elements[f.idx()];
    auto h = f.halfedge();
    el.corner = {h.prev().idx(), h.idx(), h.next().idx()};
    const Vec3 p0 = mesh.point(h.from()), p1 = mesh.point(h.to()), p2 = mesh.point(h.next().to());
    const double l01 = (p1 - p0).norm();
    if (!(l01 > 0)) continue;
    const Vec3 e1 = (p1 - p0) / l01;
    const double x2 = dot(p2 - p0, e1), y2 = cross(p1 - p0, p2 - p0).norm() / l01;
    const double area = 0.5 * l01 * y2;
    if (!(area > 0)) continue;
    el.area = area;
    const std::array<Eigen::Vector2d, 3> x = {Eigen::Vector2d(0, 0), Eigen::Vector2d(l01, 0), Eigen::Vector2d(x2, y2)};
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector2d d = x[(i + 2) % 3] - x[(i + 1) % 3];
      el.grad[i] = Eigen::Vector2d(-d[1], d[0]) / (2 * area);
    }
    el.gu = el.gv = Eigen::Vector2d(0, 0);
    for (int i = 0; i < 3; ++i) {
      el.gu += smoothX[uVar(el.corner[i])] * el.grad[i];
      el.gv += smoothX[uVar(el.corner[i]) + 1] * el.grad[i];
    }
  }
  std::vector<double> weight(mesh.n_faces(), 1.0);
  Eigen::SparseMatrix<double> A(n, n);
  Eigen::VectorXd b(n);
  auto assemble = [&]() {
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(18 * mesh.n_faces() + uvVariables);
    b.setZero();
    double trace = 0;
    for (const Element& el : elements) {
      if (el.area <= 0) continue;
      const double wa = weight[&el - elements.data()] * el.area;
      for (int i = 0; i < 3; ++i) {
        const int vi = uVar(el.corner[i]);
        for (int j = 0; j < 3; ++j) {
          const double k = 2 * wa * el.grad[i].dot(el.grad[j]);
          triplets.emplace_back(vi, uVar(el.corner[j]), k);
          triplets.emplace_back(vi + 1, uVar(el.corner[j]) + 1, k);
          if (i == j) trace += 2 * k;
        }
        b[vi] += 2 * wa * el.grad[i].dot(el.gu);
        b[vi + 1] += 2 * wa * el.grad[i].dot(el.gv);
      }
    }
    const double mu = options.anchorWeight * trace / std::max(1, uvVariables);
    for (int i = 0; i < uvVariables; ++i) {
      triplets.emplace_back(i, i, 2 * mu);
      b[i] += 2 * mu * smoothX[i];
    }
    A.setFromTriplets(triplets.begin(), triplets.end());
  };
  auto uvOf = [&](const Eigen::VectorXd& X, int corner) -> Eigen::Vector2d { return X.segment<2>(uVar(corner)); };
  // Folded or degenerate in uv, and how far each face's Jacobian is from the smooth one.
  auto faceState = [&](const Eigen::VectorXd& X, std::vector<double>* distortion) {
    int flipped = 0;
    for (size_t f = 0; f < elements.size(); ++f) {
      const Element& el = elements[f];
      if (el.area <= 0) continue;
      const Eigen::Vector2d a = uvOf(X, el.corner[1]) - uvOf(X, el.corner[0]);
      const Eigen::Vector2d c = uvOf(X, el.corner[2]) - uvOf(X, el.corner[0]);
      const bool folded = a[0] * c[1] - a[1] * c[0] <= 0;
      flipped += folded ? 1 : 0;
      if (!distortion) continue;
      Eigen::Vector2d gu(0, 0), gv(0, 0);
      for (int i = 0; i < 3; ++i) {
        gu += X[uVar(el.corner[i])] * el.grad[i];
        gv += X[uVar(el.corner[i]) + 1] * el.grad[i];
      }
      const double target = std::sqrt(el.gu.squaredNorm() + el.gv.squaredNorm());
      (*distortion)[f] = std::sqrt((gu - el.gu).squaredNorm() + (gv - el.gv).squaredNorm()) / std::max(target, 1e-300) +
                         (folded ? 1.0 : 0.0);
    }
    return flipped;
  };

  // 6. Solve: integers rounded (nearest: held at the smooth map's values; greedy: from
  // the relaxed solution), then the continuous variables exactly. While the result
  // folds, stiffening rounds raise the weight of distorted faces and re-solve with the
  // integers kept (one factorisation each), as the MIQ map does.
  // Cones that still round onto one grid point (same-sign pairs, and opposite pairs no
  // short cut path joins) get separation constraints from the smooth map's offsets
  // (param/SingularSeparation.h, as the MIQ map), and the map is solved again.
  UnionFind separatedGroup(mesh.n_vertices());
  auto mapOf = [&](const Eigen::VectorXd& X) {
    IntegerGridMap m;
    m.scale = smoothMap.scale;
    m.cornerUv.assign(mesh.n_halfedges(), Uv{0.0, 0.0});
    for (auto hh : mesh.halfedges())
      if (!hh.is_boundary()) m.cornerUv[hh.idx()] = {X[uVar(hh.idx())], X[uVar(hh.idx()) + 1]};
    return m;
  };
  Eigen::VectorXd X;
  struct Kept {
    Eigen::VectorXd X;
    MixedIntegerResult solver;
    int flippedBeforeStiffening = 0, stiffeningRoundsUsed = 0, separatedPairs = 0;
  } previous;
  for (int pass = 0;; ++pass) {
    std::fill(weight.begin(), weight.end(), 1.0);
    assemble();
    MixedIntegerSolver solver(n, constraints, integers, options.mixedInteger);
    MixedIntegerResult solved = options.rounding == FinishRounding::Nearest ? solver.solveWithFixedIntegers(A, b, source)
                                                                             : solver.solve(A, b);
    const bool worse = pass > 0 && (!solved.success || solved.inconsistentConstraints > previous.solver.inconsistentConstraints);
    if (worse) {  // a separation that contradicts the other constraints: not kept
      X = previous.X;
      result.solver = previous.solver;
      result.flippedBeforeStiffening = previous.flippedBeforeStiffening;
      result.stiffeningRoundsUsed = previous.stiffeningRoundsUsed;
      --result.separationPasses;
      result.separatedConePairs = previous.separatedPairs;
      break;
    }
    if (!solved.success) {
      result.message = "finish solve failed: " + solved.message;
      return result;
    }
    result.solver = solved;
    X = solved.x;
    std::vector<double> distortion(mesh.n_faces(), 0.0);
    int flipped = faceState(X, &distortion);
    result.flippedBeforeStiffening = flipped;
    result.stiffeningRoundsUsed = 0;
    for (int round = 0; round < options.stiffeningRounds && flipped > 0; ++round) {
      for (size_t f = 0; f < weight.size(); ++f)
        weight[f] += std::min(options.stiffeningRate * distortion[f], options.stiffeningMax);
      assemble();
      MixedIntegerResult r = solver.solveWithFixedIntegers(A, b, X);
      if (!r.success) break;
      std::vector<double> d(mesh.n_faces(), 0.0);
      const int now = faceState(r.x, &d);
      ++result.stiffeningRoundsUsed;
      if (now <= flipped) {  // keep the best map
        X = r.x;
        result.solver = r;
        flipped = now;
      }
      distortion = d;
    }
    if (pass >= options.separationPasses) break;
    const IntegerGridMap rounded = mapOf(X);
    SingularSeparationInput input;
    input.mesh = &mesh;
    input.topology = &topo;
    input.singular = &singular;
    input.map = &rounded;
    input.image = [&](int from, int to) -> Eigen::Vector2d {
      return smoothX.segment<2>(uVar(to)) - smoothX.segment<2>(uVar(from));
    };
    std::vector<LinearConstraint> separations = collapsedSingularPairSeparations(input, separatedGroup);
    if (separations.empty()) break;
    previous = Kept{X, result.solver, result.flippedBeforeStiffening, result.stiffeningRoundsUsed, result.separatedConePairs};
    ++result.separationPasses;
    result.separatedConePairs += static_cast<int>(separations.size()) / 2;
    for (auto& row : separations) constraints.push_back(std::move(row));
  }
  result.freeIntegers = result.solver.freeIntegers;
  result.map.cornerUv.assign(mesh.n_halfedges(), Uv{0.0, 0.0});
  for (auto hh : mesh.halfedges())
    if (!hh.is_boundary()) {
      result.map.cornerUv[hh.idx()] = {X[uVar(hh.idx())], X[uVar(hh.idx()) + 1]};
      result.maxUvChange = std::max(result.maxUvChange, (X.segment<2>(uVar(hh.idx())) - smoothX.segment<2>(uVar(hh.idx()))).lpNorm<Eigen::Infinity>());
    }
  // The energy at unit weights (0 at the smooth map, the unconstrained optimum).
  for (const Element& el : elements) {
    if (el.area <= 0) continue;
    Eigen::Vector2d gu(0, 0), gv(0, 0);
    for (int i = 0; i < 3; ++i) {
      gu += X[uVar(el.corner[i])] * el.grad[i];
      gv += X[uVar(el.corner[i]) + 1] * el.grad[i];
    }
    result.energy += el.area * ((gu - el.gu).squaredNorm() + (gv - el.gv).squaredNorm());
  }

  // 7. Residuals of the result, from its own corners.
  for (size_t i = 0; i < seams.size(); ++i) {
    auto hp = OpenMesh::make_smart(mesh.halfedge_handle(seams[i].along), mesh);
    auto ho = hp.opp();
    const Eigen::Matrix2d R = quarterTurns(rotation[hp.idx()]);
    const Eigen::Vector2d t = X.segment<2>(uvVariables + 2 * seams[i].segment);
    result.seamlessResidual = std::max(
        {result.seamlessResidual, distanceToGrid(t),
         (vec(result.map.cornerUv[ho.idx()]) - R * vec(result.map.cornerUv[hp.prev().idx()]) - t).lpNorm<Eigen::Infinity>(),
         (vec(result.map.cornerUv[ho.prev().idx()]) - R * vec(result.map.cornerUv[hp.idx()]) - t).lpNorm<Eigen::Infinity>()});
  }
  for (int v : result.singularVertices) {
    auto vh = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh);
    for (auto hh : vh.incoming_halfedges())
      if (!hh.is_boundary())
        result.integerResidual = std::max(result.integerResidual, distanceToGrid(vec(result.map.cornerUv[hh.idx()])));
  }
  for (auto f : mesh.faces())
    if (mesh.calc_face_area(f) > 0 && uvSignedArea(mesh, result.map, f) <= 0) ++result.flippedBeforeRepair;
  result.flipped = result.flippedBeforeRepair;
  if (result.flipped > 0 && options.repairFoldovers) {
    result.repair = repairFoldovers(mesh, result.map, result.singularVertices, options.repair);
    result.flipped = result.repair.flippedAfter;
  }
  // Indices from the repaired map's corner angles (a fold next to a cone miscounts them).
  for (int v : result.singularVertices) {
    result.singularIndex4.push_back(uvIndex4(mesh, result.map, OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh)));
    result.indexSum4 += result.singularIndex4.back();
  }
  result.success = true;
  result.seconds = since(t0);
  return result;
}
}  // namespace

SmoothFinishResult finishSmoothMap(const TriMesh& mesh, const CutGraph& cut, const IntegerGridMap& smoothMap,
                                   const SmoothFinishOptions& options) {
  SmoothFinishResult result = finishOnce(mesh, cut, smoothMap, options);
  // Folds left: the dipoles the short radius did not reach (torus at 500 quads: one
  // pair 4-8 cut edges apart) may be what folds. Once more with the wider radius, kept
  // only if it folds less (a wider radius everywhere costs distortion: spot, kitten
  // and fandisk are clean at 3 and lose angle quality at 8).
  if (result.success && result.flipped > 0 && options.dipoleRetryMaxCutEdges > options.dipoleMaxCutEdges) {
    SmoothFinishOptions wider = options;
    wider.dipoleMaxCutEdges = options.dipoleRetryMaxCutEdges;
    SmoothFinishResult retry = finishOnce(mesh, cut, smoothMap, wider);
    retry.seconds += result.seconds;
    retry.dipoleRetried = true;
    if (retry.success && retry.flipped < result.flipped) return retry;
    result.seconds = retry.seconds;
    result.dipoleRetried = true;
  }
  return result;
}

}  // namespace quadcage
