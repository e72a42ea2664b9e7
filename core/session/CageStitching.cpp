#include "session/CageStitching.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "session/QuadExtractionStage.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The extractor's fixed-point exponent for a coordinate bound (ExtractionMesh.cpp).
int fixedPointExponent(double largest) { return 40 - static_cast<int>(std::ceil(std::log2(4 * largest + 4))); }

double largestCornerCoordinate(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& faces) {
  double largest = 1;
  for (int f : faces)
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges())
      largest = std::max({largest, std::fabs(map.cornerUv[h.idx()][0]), std::fabs(map.cornerUv[h.idx()][1])});
  return largest;
}

double largestCornerCoordinate(const TriMesh& mesh, const IntegerGridMap& map) {
  double largest = 1;
  for (auto h : mesh.halfedges())
    if (!h.is_boundary()) largest = std::max({largest, std::fabs(map.cornerUv[h.idx()][0]), std::fabs(map.cornerUv[h.idx()][1])});
  return largest;
}

// A set of ids below a known bound: a flag per id and the ids in insertion order (the
// sets here hold thousands of cage faces or vertices; hashing them cost more than the
// flags).
class IdSet {
 public:
  explicit IdSet(size_t bound) : in_(bound, 0) {}
  bool insert(int id) {
    if (in_[size_t(id)]) return false;
    in_[size_t(id)] = 1;
    list_.push_back(id);
    return true;
  }
  size_t count(int id) const { return in_[size_t(id)]; }
  size_t size() const { return list_.size(); }
  std::vector<int>::const_iterator begin() const { return list_.begin(); }
  std::vector<int>::const_iterator end() const { return list_.end(); }

 private:
  std::vector<char> in_;
  std::vector<int> list_;
};

// Distances along mesh edges, each edge as long as in the map's uv (the shorter of its
// two sides: the same when seamless, a fold or seam mismatch only widens the reach). A
// bounded multi-source Dijkstra: it touches only the vertices within reach and resets
// those, so repeated calls cost their own size.
class UvReach {
 public:
  UvReach(const TriMesh& mesh, const IntegerGridMap& map) : mesh_(mesh), map_(map) {}

  // The vertices within `reach` of `sources` (distance 0), in the order they settle.
  const std::vector<int>& within(const std::vector<int>& sources, double reach) {
    if (distance_.empty()) distance_.assign(mesh_.n_vertices(), kFar);
    for (int v : touched_) distance_[size_t(v)] = kFar;
    touched_.clear();
    settled_.clear();
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    for (int s : sources) {
      if (distance_[size_t(s)] == kFar) touched_.push_back(s);
      distance_[size_t(s)] = 0;
      heap.push({0.0, s});
    }
    while (!heap.empty()) {
      const auto [d, v] = heap.top();
      heap.pop();
      if (d > distance_[size_t(v)]) continue;
      settled_.push_back(v);
      for (auto h : OpenMesh::make_smart(mesh_.vertex_handle(static_cast<unsigned>(v)), mesh_).outgoing_halfedges()) {
        const double nd = d + uvLength(h);
        const int w = h.to().idx();
        if (!(nd <= reach) || !(nd < distance_[size_t(w)])) continue;
        if (distance_[size_t(w)] == kFar) touched_.push_back(w);
        distance_[size_t(w)] = nd;
        heap.push({nd, w});
      }
    }
    return settled_;
  }

 private:
  static constexpr double kFar = std::numeric_limits<double>::infinity();
  double uvLength(OpenMesh::SmartHalfedgeHandle h) const {
    double length = kFar;
    for (auto side : {h, h.opp()})
      if (!side.is_boundary()) {
        const Uv &a = map_.cornerUv[size_t(side.prev().idx())], &b = map_.cornerUv[size_t(side.idx())];
        const double du = b[0] - a[0], dv = b[1] - a[1];
        length = std::min(length, std::sqrt(du * du + dv * dv));
      }
    return length;
  }
  const TriMesh& mesh_;
  const IntegerGridMap& map_;
  std::vector<double> distance_;
  std::vector<int> touched_, settled_;
};

using EdgeKey = std::pair<long long, long long>;
struct EdgeKeyHash {
  size_t operator()(const EdgeKey& e) const { return std::hash<long long>()(e.first * 1000003LL ^ e.second); }
};

// Whether a quad of an old fold repair is kept while another quad of the same repair is
// removed. A repair (PolygonRepair: spurs cut, odd polygons merged across the quads
// between them, diagonals) rewrites connected quads whose corners lie on its repaired
// triangles, so its quads are the faces with a corner whose ball holds a repaired
// triangle, connected through shared corners; a patch must replace such a group whole.
bool oldRepairCut(const StitchableCage& cage, const IdSet& removedFaces) {
  std::vector<char> repairVertex(cage.key.size(), 0);
  for (int t : cage.repairedTriangles)
    if (t >= 0 && t < static_cast<int>(cage.ballsOnTriangle.size()))
      for (int v : cage.ballsOnTriangle[t]) repairVertex[v] = 1;
  auto repairFace = [&](int f) {
    for (int v : cage.faces[f])
      if (repairVertex[v]) return true;
    return false;
  };
  std::vector<char> seen(cage.faces.size(), 0);
  std::vector<int> queue;
  for (int f : removedFaces)
    if (repairFace(f)) seen[f] = 1, queue.push_back(f);
  for (size_t k = 0; k < queue.size(); ++k)
    for (int v : cage.faces[queue[k]])
      for (int g : cage.vertexFaces[v])
        if (!seen[g] && repairFace(g)) {
          if (!removedFaces.count(g)) return true;
          seen[g] = 1;
          queue.push_back(g);
        }
  return false;
}

// Whether a quad of an old repair on unchanged triangles lies within `steps` quads
// (through shared corners) of the removed ones. The repair that made it may reach that
// far (odd polygons are paired across at most 8 quads), so such a repair could come
// out differently next to the new quads; farther away it is the same in a global
// extraction and the patch may hold its (unrepaired) triangles.
bool repairNear(const StitchableCage& cage, const IdSet& removedFaces,
                const std::vector<char>& changed, int steps) {
  std::vector<char> keptRepairVertex(cage.key.size(), 0);
  for (int t : cage.repairedTriangles)
    if (t >= 0 && t < static_cast<int>(cage.ballsOnTriangle.size()) && !changed[t])
      for (int v : cage.ballsOnTriangle[t]) keptRepairVertex[v] = 1;
  std::vector<char> seen(cage.faces.size(), 0);
  std::vector<int> front(removedFaces.begin(), removedFaces.end());
  for (int f : front) seen[f] = 1;
  for (int step = 0; step <= steps && !front.empty(); ++step) {
    std::vector<int> next;
    for (int f : front) {
      for (int v : cage.faces[f])
        if (keptRepairVertex[v]) return true;
      if (step == steps) continue;
      for (int v : cage.faces[f])
        for (int g : cage.vertexFaces[v])
          if (!seen[g]) seen[g] = 1, next.push_back(g);
    }
    front.swap(next);
  }
  return false;
}

}  // namespace

std::vector<int> changedTriangles(const TriMesh& mesh, const IntegerGridMap& before, const IntegerGridMap& after,
                                  const std::vector<int>& candidates) {
  std::vector<int> changed;
  for (int f : candidates)
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
      const Uv &a = before.cornerUv[h.idx()], &b = after.cornerUv[h.idx()];
      if (std::memcmp(&a, &b, sizeof a) != 0) {
        changed.push_back(f);
        break;
      }
    }
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

CagePatch computeCagePatch(const TriMesh& mesh, const IntegerGridMap& oldMap, const IntegerGridMap& newMap,
                           const std::vector<int>& changed, const StitchableCage& cage, const StitchOptions& options) {
  CagePatch patch;
  const int triangles = static_cast<int>(mesh.n_faces());
  auto global = [&](std::string why) {
    auto t = Clock::now();
    CagePatch diagnostics = std::move(patch);
    patch = CagePatch{};
    patch.changedTriangles = diagnostics.changedTriangles;
    patch.dirtyTriangles = diagnostics.dirtyTriangles;
    patch.patchTriangles = diagnostics.patchTriangles;
    patch.rings = diagnostics.rings;
    patch.rounds = diagnostics.rounds;
    patch.retries = diagnostics.retries;
    patch.global = true;
    patch.fallbackReason = std::move(why);
    patch.globalExtraction = extract::extractQuads(makeExtractionInput(mesh, newMap), options.extraction);
    patch.largestCoordinate = patch.globalExtraction.stats.largestCoordinate;
    patch.secondsGlobal = since(t);
    return patch;
  };
  if (options.forceGlobal) return global("global extraction forced");
  if (!cage.valid() || static_cast<int>(cage.ballsOnTriangle.size()) != triangles)
    return global("no stitchable cage of this mesh");
  patch.largestCoordinate = cage.largestCoordinate;
  patch.changedTriangles = static_cast<int>(changed.size());
  if (changed.empty()) return patch;
  auto t0 = Clock::now();

  // The fixed-point unit must stay (else every grid point moves by round-off). The
  // largest coordinate is the cage's unless a changed triangle held or exceeds it.
  double largest = cage.largestCoordinate;
  if (largestCornerCoordinate(mesh, newMap, changed) > largest ||
      !(largestCornerCoordinate(mesh, oldMap, changed) < largest))
    largest = largestCornerCoordinate(mesh, newMap);
  if (fixedPointExponent(largest) != fixedPointExponent(cage.largestCoordinate))
    return global("the map's coordinate range changed the fixed-point unit");
  patch.largestCoordinate = largest;

  // D: the triangles sharing a vertex with a changed one.
  std::vector<char> dirty(triangles, 0);
  std::vector<int> dirtyList;
  for (int f : changed)
    for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).vertices())
      for (auto g : v.faces())
        if (!dirty[g.idx()]) {
          dirty[g.idx()] = 1;
          dirtyList.push_back(g.idx());
        }
  patch.dirtyTriangles = static_cast<int>(dirtyList.size());
  std::vector<char> changedSet(triangles, 0);
  for (int f : changed) changedSet[f] = 1;

  // Old quads with a corner ball meeting D.
  IdSet touchedOld(cage.key.size());
  for (int f : dirtyList)
    for (int v : cage.ballsOnTriangle[f]) touchedOld.insert(v);
  IdSet removedFaces(cage.faces.size());
  for (int v : touchedOld)
    for (int f : cage.vertexFaces[v]) removedFaces.insert(f);
  for (int f : removedFaces)
    if (cage.faces[f].size() != 4) return global("the old cage has a non-quad near the change");
  bool repairTouched = false;  // a removed quad comes from an old fold repair
  for (int t : cage.repairedTriangles)
    if (t >= 0 && t < triangles && changedSet[t]) repairTouched = true;
  // Vertices of removed faces, by key; the seam ones also have a kept face.
  std::unordered_map<CageVertexKey, int, CageVertexKeyHash> oldByKey;
  oldByKey.reserve(4 * removedFaces.size());
  std::vector<int> seam, keptSeamFaces;
  {
    IdSet keptSet(cage.faces.size());
    for (int f : removedFaces)
      for (int v : cage.faces[f]) {
        if (!oldByKey.emplace(cage.key[v], v).second) continue;
        bool kept = false;
        for (int g : cage.vertexFaces[v])
          if (!removedFaces.count(g)) {
            kept = true;
            keptSet.insert(g);
          }
        if (kept) seam.push_back(v);
      }
    keptSeamFaces.assign(keptSet.begin(), keptSet.end());
  }
  IdSet seamSet(cage.key.size());
  for (int v : seam) seamSet.insert(v);

  // Patch rings from the mean uv edge length in D.
  double edgeSum = 0;
  int edgeCount = 0;
  for (int f : dirtyList)
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
      const Uv &a = newMap.cornerUv[h.prev().idx()], &b = newMap.cornerUv[h.idx()];
      edgeSum += std::hypot(b[0] - a[0], b[1] - a[1]);
      ++edgeCount;
    }
  const double meanEdge = std::max(edgeSum / std::max(1, edgeCount), 1e-6);
  const bool uvReach = options.reach == PatchReach::UvDistance;
  int rings = uvReach ? options.extraRings
                      : static_cast<int>(std::ceil(options.marginGridUnits / meanEdge)) + options.extraRings;
  double reach = options.marginGridUnits;
  std::vector<char> inPatch(triangles, 0), exact(triangles, 0);
  std::vector<char> vertexChecked(mesh.n_vertices(), 0);  // reset through checkedVertices
  std::vector<int> patchList, vertexScratch, patchVertices, checkedVertices;
  UvReach uvDistance(mesh, newMap);
  std::vector<int> dirtyVertices;
  if (uvReach) {
    for (int f : dirtyList)
      for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).vertices())
        if (!vertexChecked[v.idx()]) vertexChecked[v.idx()] = 1, dirtyVertices.push_back(v.idx());
    for (int v : dirtyVertices) vertexChecked[v] = 0;
  }
  std::string lastProblem;
  patch.secondsPatch += since(t0);

  for (int round = 0; round <= options.maxGrowRounds; ++round) {
    auto t1 = Clock::now();
    patch.rounds = round + 1;
    patch.rings = rings;
    patch.reachGridUnits = uvReach ? reach : rings * meanEdge;
    // P: D grown by vertex rings.
    for (int v : checkedVertices) vertexChecked[v] = 0;
    checkedVertices.clear();
    for (int f : patchList) inPatch[f] = exact[f] = 0;
    patchList = dirtyList;
    for (int f : patchList) inPatch[f] = 1;
    if (uvReach) {
      // The fans of the vertices within reach (D's own included), then the rings below
      // from the whole patch (a vertex whose fan is in already adds nothing).
      const std::vector<int>& within = uvDistance.within(dirtyVertices, reach);
      patch.reachedVertices = static_cast<int>(within.size());
      for (int v : within) {
        vertexChecked[v] = 1;
        checkedVertices.push_back(v);
        for (auto g : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).faces())
          if (!inPatch[g.idx()]) {
            inPatch[g.idx()] = 1;
            patchList.push_back(g.idx());
          }
      }
    }
    // A vertex's fan is walked once: walked again it adds nothing (all its faces are in
    // the patch then), so the faces come in the same order as walking every one.
    std::vector<int> frontier = patchList;
    for (int r = 0; r < rings && !frontier.empty(); ++r) {
      std::vector<int> next;
      for (int f : frontier)
        for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).vertices()) {
          if (vertexChecked[v.idx()]) continue;
          vertexChecked[v.idx()] = 1;
          checkedVertices.push_back(v.idx());
          for (auto g : v.faces())
            if (!inPatch[g.idx()]) {
              inPatch[g.idx()] = 1;
              next.push_back(g.idx());
            }
        }
      patchList.insert(patchList.end(), next.begin(), next.end());
      frontier.swap(next);
    }
    // The patch must be a manifold mesh: a vertex it meets in more than one fan
    // (pinched between two arms of the patch) gets all its faces. A vertex is looked at
    // again only after a face of it joined the patch (nothing else changes its fan).
    for (int v : checkedVertices) vertexChecked[v] = 0;
    checkedVertices.clear();
    for (size_t k = 0; k < patchList.size(); ++k)
      for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(patchList[k])), mesh).vertices()) {
        if (vertexChecked[v.idx()]) continue;
        vertexChecked[v.idx()] = 1;
        checkedVertices.push_back(v.idx());
        int entries = 0;
        bool previous = false, first = true, firstIn = false;
        for (auto h : v.outgoing_halfedges()) {
          const bool in = !h.is_boundary() && inPatch[h.face().idx()];
          if (first) firstIn = in, first = false;
          else if (in && !previous) ++entries;
          previous = in;
        }
        if (firstIn && !previous) ++entries;  // the cyclic step from the last to the first
        if (entries <= 1) continue;
        for (auto g : v.faces())
          if (!inPatch[g.idx()]) {
            inPatch[g.idx()] = 1;
            patchList.push_back(g.idx());
            for (auto w : g.vertices()) vertexChecked[w.idx()] = 0;
          }
      }
    if (patchList.size() > options.maxPatchFraction * triangles) return global("the patch would be most of the mesh");
    std::sort(patchList.begin(), patchList.end());
    for (int f : cage.defectTriangles)
      if (f >= 0 && f < triangles && inPatch[f]) return global("the old cage has extraction defects near the change");
    // Old fold repairs in the patch: on changed triangles (the new map there is
    // extracted without repairs below, so a fold left shows as a non-quad) their quads
    // must all be removed (oldRepairCut); on unchanged ones they must be out of any
    // repair's reach of the removed quads (repairNear).
    bool keptRepairInPatch = false;
    for (int f : cage.repairedTriangles)
      if (f >= 0 && f < triangles && inPatch[f] && !changedSet[f]) keptRepairInPatch = true;
    if (keptRepairInPatch && repairNear(cage, removedFaces, changedSet, options.repairClearance))
      return global("the old cage was repaired near the change");
    if (repairTouched && oldRepairCut(cage, removedFaces))
      return global("an old repair reaches beyond the removed quads");
    // E: patch triangles whose three vertices have their whole fan in the patch (per
    // vertex once: 1 whole fan, 2 not).
    int exactCount = 0;
    for (int v : checkedVertices) vertexChecked[v] = 0;
    checkedVertices.clear();
    auto wholeFan = [&](OpenMesh::SmartVertexHandle v) {
      char& known = vertexChecked[v.idx()];
      if (!known) {
        bool all = true;
        for (auto g : v.faces()) all = all && inPatch[g.idx()];
        known = all ? 1 : 2;
        checkedVertices.push_back(v.idx());
      }
      return known == 1;
    };
    for (int f : patchList) {
      bool all = true;
      for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).vertices()) {
        all = all && wholeFan(v);
        if (!all) break;
      }
      exact[f] = all;
      exactCount += all;
    }
    for (int v : checkedVertices) vertexChecked[v] = 0;
    checkedVertices.clear();
    patch.patchTriangles = static_cast<int>(patchList.size());
    patch.exactTriangles = exactCount;
    patch.secondsPatch += since(t1);

    auto t2 = Clock::now();
    extract::ExtractionOptions xo = options.extraction;
    xo.coordinateBound = largest;
    // Fold repairs (PolygonRepair, degenerate-edge collapse) look beyond a quad's own
    // triangles, so a patch must not make them: a fold near the change then shows as a
    // non-quad or a missing face below and the global extraction takes over. The
    // zero-length contraction stays on (off, the copies it merges are dissolved into
    // other quads: no defect shows) and is checked below.
    xo.quadrangulateDefects = false;
    xo.collapseDegenerateEdges = false;
    extract::QuadExtractionResult x;
    try {
      x = extract::extractQuads(makePatchExtractionInput(mesh, newMap, patchList, patchVertices, vertexScratch), xo);
    } catch (const std::exception& e) {
      return global(std::string("the patch could not be extracted: ") + e.what());
    }
    patch.secondsExtraction += since(t2);

    auto t3 = Clock::now();
    // The patch's own defects (traces and faces cut by its border) are not looked at: a
    // real defect near D shows as a vertex meeting D without all its faces (below).
    const int nv = static_cast<int>(x.positions.size());
    std::vector<CageVertexKey> keys(nv);
    for (int v = 0; v < nv; ++v) {
      int e = x.vertexElement[v];
      switch (x.vertexKind[v]) {
        case extract::GridVertexKind::Face: e = patchList[e]; break;
        case extract::GridVertexKind::Edge: e = 3 * patchList[e / 3] + e % 3; break;
        case extract::GridVertexKind::Vertex: e = patchVertices[e]; break;
      }
      keys[v] = {x.vertexKind[v], e, x.vertexGridUv[v][0], x.vertexGridUv[v][1]};
    }
    // Balls of the patch vertices on the new map, computed when a face asks.
    std::vector<GridPointBall> balls(nv);
    std::vector<char> ballDone(nv, 0);
    // A point the cage has whose ball holds no dirty triangle has that ball on the new
    // map as well: the search reads the corners of its triangles and of their edge
    // neighbours only, none of them changed (a changed one would make the ball's
    // triangle next to it dirty). So its ball is looked up instead of searched again.
    auto ballOf = [&](int v) -> const GridPointBall& {
      if (!ballDone[v]) {
        ballDone[v] = 1;
        const int old = options.reuseCageBalls ? findCageVertex(mesh, cage, keys[v]) : -1;
        bool kept = old >= 0;
        if (kept)
          for (int t : cage.ball[size_t(old)])
            if (dirty[size_t(t)]) {
              kept = false;
              break;
            }
        if (kept) {
          ++patch.reusedBalls;
          GridPointBall& b = balls[v];
          b.triangles = cage.ball[size_t(old)];
          b.touches = false;
          b.inside = true;
          for (int t : b.triangles) b.inside = b.inside && exact[size_t(t)];
        } else {
          ++patch.searchedBalls;
          balls[v] = gridPointBall(mesh, newMap, keys[v], &exact, &dirty);
        }
      }
      return balls[v];
    };
    // Candidate faces: a corner ball meets D.
    std::vector<int> candidates;
    std::vector<int> candidateCount(nv, 0);
    std::string problem;
    for (int f = 0; f < static_cast<int>(x.faces.size()) && problem.empty(); ++f) {
      bool touches = false;
      for (int v : x.faces[f]) touches = touches || ballOf(v).touches;
      if (!touches) continue;
      if (x.faces[f].size() != 4) return global("the new map gives a non-quad near the change");
      for (int v : x.faces[f])
        if (!ballOf(v).inside) problem = "a new quad reaches the patch border";
      candidates.push_back(f);
      for (int v : x.faces[f]) ++candidateCount[v];
    }
    // A new quad at a contracted or one-sidedly repaired point of the patch (its ball
    // holds a triangle the patch lists as repaired): the global extraction makes it and
    // lists the repair, which the cage must know of. (The patch contracts wherever the
    // global extraction does, and maybe more at its border, so no other new quad is one.)
    const extract::ExtractionStats& xs = x.stats;
    if (problem.empty() && xs.contractedZeroLengthEdges + xs.removedZeroLengthLoops + xs.selfReturningTraces +
                                   xs.pairedOneSidedTraces > 0) {
      std::vector<char> repairedInPatch(triangles, 0);
      for (int t : x.repairedTriangles) repairedInPatch[size_t(patchList[size_t(t)])] = 1;
      for (int f : candidates)
        for (int v : x.faces[f])
          for (int t : ballOf(v).triangles)
            if (repairedInPatch[size_t(t)]) return global("the new map needs a zero-length contraction near the change");
    }
    // Every vertex meeting D gets all its faces.
    for (int v = 0; v < nv && problem.empty(); ++v)
      if (ballDone[v] && balls[v].touches) {
        if (!balls[v].inside) problem = "a vertex near the change reaches the patch border";
        else if (candidateCount[v] != x.vertexDirections[v] - (x.vertexOnInputBoundary[v] ? 1 : 0))
          problem = "a vertex near the change misses faces";
      }
    // Every dirty triangle covered by a ball of a vertex meeting D.
    if (problem.empty()) {
      IdSet covered{size_t(triangles)};
      for (int f : candidates)
        for (int v : x.faces[f])
          if (balls[v].touches)
            for (int t : balls[v].triangles)
              if (dirty[t]) covered.insert(t);
      if (covered.size() != dirtyList.size()) problem = "a changed triangle is covered by no new quad";
    }
    // Resolve the new faces' corners against the old vertices and check the seam.
    std::vector<long long> ref(nv, 0);
    std::vector<int> newIndex(nv, -1);
    std::vector<CagePatch::NewVertex> newVertices;
    IdSet reused(cage.key.size());
    int seamMatched = 0;
    if (problem.empty()) {
      for (int f : candidates)
        for (int v : x.faces[f]) {
          if (newIndex[v] >= 0 || ref[v] != 0) continue;
          auto it = oldByKey.find(keys[v]);
          if (it != oldByKey.end() && seamSet.count(it->second)) {
            ref[v] = it->second + 1;  // > 0: old id + 1
            ++seamMatched;
            continue;
          }
          CagePatch::NewVertex nvx;
          nvx.key = keys[v];
          nvx.position = x.positions[v];
          nvx.directions = x.vertexDirections[v];
          nvx.onBoundary = x.vertexOnInputBoundary[v];
          nvx.ball = ballOf(v).triangles;
          if (it != oldByKey.end()) {
            nvx.reuse = it->second;
            reused.insert(it->second);
          }
          newIndex[v] = static_cast<int>(newVertices.size());
          ref[v] = -1 - newIndex[v];
          newVertices.push_back(std::move(nvx));
        }
      auto id = [&](long long r) { return r > 0 ? r - 1 : r; };  // old id >= 0, new < 0
      std::unordered_map<EdgeKey, int, EdgeKeyHash> newEdges, keptEdges;
      newEdges.reserve(4 * candidates.size());
      keptEdges.reserve(4 * keptSeamFaces.size());
      for (int f : candidates) {
        const auto& face = x.faces[f];
        for (size_t k = 0; k < face.size(); ++k) {
          EdgeKey e{id(ref[face[k]]), id(ref[face[(k + 1) % face.size()]])};
          if (!newEdges.emplace(e, f).second) problem = "two new faces share a directed edge";
        }
      }
      for (int g : keptSeamFaces) {
        const auto& face = cage.faces[g];
        for (size_t k = 0; k < face.size(); ++k) keptEdges.emplace(EdgeKey{face[k], face[(k + 1) % face.size()]}, g);
      }
      // Of every patch face, in patch numbering; built when an unmatched edge asks.
      std::unordered_set<EdgeKey, EdgeKeyHash> patchEdges;
      auto patchEdge = [&](const EdgeKey& e) {
        if (patchEdges.empty())
          for (const auto& face : x.faces)
            for (size_t k = 0; k < face.size(); ++k) patchEdges.insert({face[k], face[(k + 1) % face.size()]});
        return patchEdges.count(e) != 0;
      };
      for (int f : candidates) {
        const auto& face = x.faces[f];
        for (size_t k = 0; k < face.size() && problem.empty(); ++k) {
          const int a = face[k], b = face[(k + 1) % face.size()];
          const EdgeKey back{id(ref[b]), id(ref[a])};
          if (newEdges.count(back) || keptEdges.count(back)) continue;
          // Unmatched: only along the input boundary, with no patch face beyond.
          if (!(x.vertexOnInputBoundary[a] && x.vertexOnInputBoundary[b]) || patchEdge({b, a}))
            problem = "the new quads do not close up with the kept ones";
        }
      }
      // Every edge a kept face shared with a removed face is shared with a new one.
      for (int f : removedFaces) {
        const auto& face = cage.faces[f];
        for (size_t k = 0; k < face.size() && problem.empty(); ++k) {
          const EdgeKey e{face[k], face[(k + 1) % face.size()]};
          if (keptEdges.count({e.second, e.first}) && !newEdges.count(e))
            problem = "a kept quad lost its neighbour";
        }
      }
      // A kept quad's edge may not be claimed by a new quad in its own direction.
      for (const auto& [e, g] : keptEdges)
        if (problem.empty() && newEdges.count(e)) problem = "a new quad overlaps a kept one";
    }
    patch.secondsBalls += since(t3);
    if (problem.empty()) {
      patch.removedFaces.assign(removedFaces.begin(), removedFaces.end());
      std::sort(patch.removedFaces.begin(), patch.removedFaces.end());
      for (const auto& [k, v] : oldByKey)
        if (!seamSet.count(v) && !reused.count(v)) patch.removedVertices.push_back(v);
      std::sort(patch.removedVertices.begin(), patch.removedVertices.end());
      patch.newVertices = std::move(newVertices);
      for (int f : candidates) {
        std::vector<int> face;
        for (int v : x.faces[f]) face.push_back(static_cast<int>(ref[v] > 0 ? ref[v] - 1 : ref[v]));
        patch.newFaces.push_back(std::move(face));
      }
      patch.seamVertices = seamMatched;
      for (int t : cage.repairedTriangles)
        if (t >= 0 && t < triangles && changedSet[t]) patch.replacedRepairs.push_back(t);
      return patch;
    }
    lastProblem = problem;
    patch.retries.push_back(problem);
    if (uvReach) reach *= options.growFactor;
    else rings = static_cast<int>(std::ceil(rings * options.growFactor));
  }
  return global("no consistent patch after " + std::to_string(options.maxGrowRounds + 1) + " rounds (" + lastProblem + ")");
}

namespace {
void eraseValue(std::vector<int>& list, int value) {
  auto it = std::find(list.begin(), list.end(), value);
  if (it != list.end()) {
    *it = list.back();
    list.pop_back();
  }
}
}  // namespace

void applyCagePatch(const TriMesh& mesh, const IntegerGridMap& newMap, const CagePatch& patch, StitchableCage& cage) {
  if (patch.global) {
    cage = makeStitchableCage(mesh, newMap, patch.globalExtraction);
    return;
  }
  for (int f : patch.removedFaces) {
    for (int v : cage.faces[f]) eraseValue(cage.vertexFaces[v], f);
    cage.faces[f].clear();
    cage.freeFaces.push_back(f);
    --cage.aliveFaces;
  }
  auto dropBall = [&](int v) {
    for (int t : cage.ball[v]) eraseValue(cage.ballsOnTriangle[t], v);
    cage.ball[v].clear();
  };
  for (int v : patch.removedVertices) {
    dropBall(v);
    cage.alive[v] = 0;
    cage.vertexFaces[v].clear();
    cage.freeVertices.push_back(v);
  }
  // Lowest free slots first, so that the order of the cage stays close to what it was.
  std::sort(cage.freeVertices.begin(), cage.freeVertices.end(), std::greater<int>());
  std::sort(cage.freeFaces.begin(), cage.freeFaces.end(), std::greater<int>());
  std::vector<int> newId(patch.newVertices.size());
  for (size_t k = 0; k < patch.newVertices.size(); ++k) {
    const auto& n = patch.newVertices[k];
    int v = n.reuse;
    if (v >= 0) {
      dropBall(v);
    } else if (!cage.freeVertices.empty()) {
      v = cage.freeVertices.back();
      cage.freeVertices.pop_back();
    } else {
      v = static_cast<int>(cage.key.size());
      cage.key.emplace_back();
      cage.position.emplace_back();
      cage.directions.push_back(0);
      cage.onBoundary.push_back(0);
      cage.alive.push_back(0);
      cage.ball.emplace_back();
      cage.vertexFaces.emplace_back();
    }
    cage.key[v] = n.key;
    cage.position[v] = n.position;
    cage.directions[v] = n.directions;
    cage.onBoundary[v] = n.onBoundary;
    cage.alive[v] = 1;
    cage.ball[v] = n.ball;
    for (int t : n.ball) cage.ballsOnTriangle[t].push_back(v);
    newId[k] = v;
  }
  for (const auto& face : patch.newFaces) {
    int f;
    if (!cage.freeFaces.empty()) {
      f = cage.freeFaces.back();
      cage.freeFaces.pop_back();
    } else {
      f = static_cast<int>(cage.faces.size());
      cage.faces.emplace_back();
    }
    auto& slot = cage.faces[f];
    for (int r : face) slot.push_back(r >= 0 ? r : newId[-1 - r]);
    for (int v : slot) cage.vertexFaces[v].push_back(f);
    ++cage.aliveFaces;
  }
  // The repairs the patch replaced are gone (its quads were extracted without any).
  if (!patch.replacedRepairs.empty()) {
    std::vector<int> kept;
    std::set_difference(cage.repairedTriangles.begin(), cage.repairedTriangles.end(), patch.replacedRepairs.begin(),
                        patch.replacedRepairs.end(), std::back_inserter(kept));
    cage.repairedTriangles = std::move(kept);
  }
  cage.largestCoordinate = patch.largestCoordinate;
  cage.stats.faces = cage.aliveFaces;
}

}  // namespace quadcage
