#include "edit/SingularityEdit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "edit/SurfacePaths.h"
#include "field/CrossFieldSolver.h"

namespace quadcage {

const char* toString(SingularityEditKind kind) {
  switch (kind) {
    case SingularityEditKind::Move: return "move";
    case SingularityEditKind::Merge: return "merge";
    case SingularityEditKind::Split: return "split";
    case SingularityEditKind::DeletePair: return "delete-pair";
    case SingularityEditKind::Pin: return "pin";
    case SingularityEditKind::Unpin: return "unpin";
  }
  return "?";
}

int vertexIndex4(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field, int v) {
  auto vh = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh);
  if (geometry.boundaryVertex[v]) {
    FieldIndices all = computeFieldIndices(mesh, geometry, field);
    return all.index4[v];
  }
  int sum = 0;
  for (auto h : vh.outgoing_halfedges()) sum += acrossSign(h) * field.periodJump[h.edge().idx()];
  return geometry.baseIndex4[v] - sum;
}

namespace {

using Clock = std::chrono::steady_clock;

struct Context {
  const TriMesh& mesh;
  const SurfaceGeometry& geometry;
  const LocalState& state;
  std::string what;  // "move", ... for messages

  [[noreturn]] void refuse(const std::string& why) const { throw std::invalid_argument(what + ": " + why); }
  void checkVertex(int v, const char* role) const {
    if (v < 0 || v >= static_cast<int>(mesh.n_vertices()))
      refuse(std::string(role) + " vertex " + std::to_string(v) + " is not a vertex of the mesh (0.." +
             std::to_string(mesh.n_vertices() - 1) + ")");
    if (geometry.boundaryVertex[v])
      refuse(std::string(role) + " vertex " + std::to_string(v) + " is on the mesh boundary (only interior vertices take index targets)");
  }
  int index4(int v) const { return vertexIndex4(mesh, geometry, state.field, v); }
  int singular(int v, const char* role) const {
    checkVertex(v, role);
    const int i4 = index4(v);
    if (i4 == 0) refuse(std::string(role) + " vertex " + std::to_string(v) + " is not a singularity (index 0)");
    return i4;
  }
  void regular(int v, const char* role) const {
    checkVertex(v, role);
    const int i4 = index4(v);
    if (i4 != 0)
      refuse(std::string(role) + " vertex " + std::to_string(v) + " is already a singularity (index " +
             quarterIndexString(i4) + ")");
  }
  std::vector<int> path(int a, int b) const {
    std::vector<int> p = shortestVertexPath(mesh, a, b);
    if (p.empty()) refuse("vertices " + std::to_string(a) + " and " + std::to_string(b) + " are not connected");
    return p;
  }
};

void appendPath(std::vector<int>& spine, const std::vector<int>& path) { spine.insert(spine.end(), path.begin(), path.end()); }

// Merge: the vertex minimising the largest edge distance to the sources (then the sum),
// among interior vertices that are regular or one of the sources.
int geodesicCentre(const Context& c, const std::vector<int>& sources) {
  double bound = 0;
  const std::vector<double> first = edgeDistances(c.mesh, sources[0], std::numeric_limits<double>::infinity());
  for (int s : sources) bound = std::max(bound, first[s]);
  std::vector<std::vector<double>> d;
  for (int s : sources) d.push_back(s == sources[0] ? first : edgeDistances(c.mesh, s, bound));
  int best = -1;
  double bestMax = std::numeric_limits<double>::infinity(), bestSum = bestMax;
  for (int v = 0; v < static_cast<int>(c.mesh.n_vertices()); ++v) {
    if (d[0][v] > bound || c.geometry.boundaryVertex[v]) continue;
    double mx = 0, sum = 0;
    for (const auto& di : d) mx = std::max(mx, di[v]), sum += di[v];
    if (!(mx <= bound)) continue;
    const bool source = std::find(sources.begin(), sources.end(), v) != sources.end();
    if (!source && c.index4(v) != 0) continue;
    if (mx < bestMax - 1e-12 || (mx <= bestMax + 1e-12 && sum < bestSum)) best = v, bestMax = mx, bestSum = sum;
  }
  if (best < 0) c.refuse("no regular interior vertex between the singularities to merge into");
  return best;
}

// Split: the regular interior vertices nearest v + d t and v - d t, t the field's
// direction at v (a face of its fan).
std::vector<int> splitTargets(const Context& c, int v, double distance) {
  auto vh = OpenMesh::make_smart(c.mesh.vertex_handle(static_cast<unsigned>(v)), c.mesh);
  const int f = vh.faces().begin()->idx();
  const Vec3 t = directionInFace(c.geometry.frames[f], c.state.field.theta[f]);
  const std::vector<double> near = edgeDistances(c.mesh, v, 3 * distance);
  std::vector<int> chosen;
  for (double side : {1.0, -1.0}) {
    const Vec3 goal = c.mesh.point(vh) + side * distance * t;
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (int w = 0; w < static_cast<int>(c.mesh.n_vertices()); ++w) {
      if (!(near[w] <= 3 * distance) || w == v || c.geometry.boundaryVertex[w] || c.index4(w) != 0) continue;
      if (std::find(chosen.begin(), chosen.end(), w) != chosen.end()) continue;
      const double d = (c.mesh.point(c.mesh.vertex_handle(static_cast<unsigned>(w))) - goal).norm();
      if (d < bestDistance) bestDistance = d, best = w;
    }
    if (best < 0) c.refuse("no regular interior vertex near vertex " + std::to_string(v) + " to split it to");
    chosen.push_back(best);
  }
  return chosen;
}

// The stored targets after the operation: a vertex that had one gets the operation's
// value; when a source singularity was pinned, its pin goes to the destinations.
std::vector<IndexTarget> storedTargetsAfter(const std::vector<IndexTarget>& stored, const std::vector<int>& sources,
                                            const std::vector<IndexTarget>& targets, bool& changed) {
  bool pinnedSource = false;
  for (int s : sources) {
    const IndexTarget* t = findIndexTarget(stored, s);
    pinnedSource = pinnedSource || (t && t->index4 != 0);
  }
  std::vector<IndexTarget> changes;
  std::set<int> removed;
  for (const IndexTarget& t : targets) {
    const bool had = findIndexTarget(stored, t.vertex) != nullptr;
    const bool source = std::find(sources.begin(), sources.end(), t.vertex) != sources.end();
    if (pinnedSource && source && t.index4 == 0) removed.insert(t.vertex);  // the pin moved away
    else if (had || (pinnedSource && t.index4 != 0)) changes.push_back(t);
  }
  std::vector<IndexTarget> next = mergeIndexTargets(stored, changes);
  next.erase(std::remove_if(next.begin(), next.end(), [&](const IndexTarget& t) { return removed.count(t.vertex) > 0; }),
             next.end());
  changed = !changes.empty() || !removed.empty();
  return next;
}

}  // namespace

SingularityEditResult editSingularities(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                                        const SingularityEditOptions& options) {
  const auto start = Clock::now();
  Context c{mesh, geometry, state, toString(options.kind)};
  SingularityEditResult result;
  const std::vector<int>& v = options.vertices;
  const double h = state.map.scale > 0 ? 1.0 / state.map.scale : geometry.meanEdgeLength;

  if (options.kind == SingularityEditKind::Pin || options.kind == SingularityEditKind::Unpin) {
    std::vector<IndexTarget> stored = state.constraints.indexTargets;
    if (options.kind == SingularityEditKind::Pin) {
      std::vector<int> which = v;
      if (which.empty()) which = state.singularVertices;
      else for (int u : which) c.singular(u, "pinned");
      std::vector<IndexTarget> pins;
      for (int u : which) {
        if (geometry.boundaryVertex[u]) {
          ++result.boundarySingularities;
          continue;
        }
        const IndexTarget* had = findIndexTarget(stored, u);
        const int i4 = c.index4(u);
        if (had && had->index4 == i4) continue;
        pins.push_back({u, i4});
      }
      result.pinned = static_cast<int>(pins.size());
      result.targets = pins;
      stored = mergeIndexTargets(stored, pins);
    } else {
      for (int u : v) c.checkVertex(u, "unpinned");
      const size_t before = stored.size();
      auto listed = [](const std::vector<int>& list, int u) { return std::find(list.begin(), list.end(), u) != list.end(); };
      stored.erase(std::remove_if(stored.begin(), stored.end(),
                                  [&](const IndexTarget& t) {
                                    return v.empty() ? !listed(options.keepOnUnpinAll, t.vertex) : listed(v, t.vertex);
                                  }),
                   stored.end());
      result.unpinned = static_cast<int>(before - stored.size());
    }
    state.constraints.indexTargets = stored;
    result.remesh.success = true;
    result.remesh.message = options.kind == SingularityEditKind::Pin
                                ? std::to_string(result.pinned) + " singularities pinned" +
                                      (result.boundarySingularities
                                           ? " (" + std::to_string(result.boundarySingularities) +
                                                 " on the mesh boundary left free)"
                                           : std::string())
                                : std::to_string(result.unpinned) + " index targets cleared";
    result.remesh.seconds.total = std::chrono::duration<double>(Clock::now() - start).count();
    return result;
  }

  std::vector<int> sources;  // the singularities that go away from where they are
  switch (options.kind) {
    case SingularityEditKind::Move: {
      if (v.size() != 2) c.refuse("give two vertices: the singularity and where it goes");
      const int i4 = c.singular(v[0], "source");
      c.regular(v[1], "destination");
      if (v[0] == v[1]) c.refuse("source and destination are the same vertex");
      result.targets = {{v[0], 0}, {v[1], i4}};
      result.path = c.path(v[0], v[1]);
      sources = {v[0]};
      break;
    }
    case SingularityEditKind::Merge: {
      if (v.size() < 2) c.refuse("give at least two singularities");
      std::set<int> distinct(v.begin(), v.end());
      if (distinct.size() != v.size()) c.refuse("a singularity is listed twice");
      int sum4 = 0;
      for (int u : v) sum4 += c.singular(u, "merged");
      int at = options.mergeAt;
      if (at >= 0) {
        c.checkVertex(at, "merge-at");
        if (!distinct.count(at)) c.regular(at, "merge-at");
      } else {
        at = geodesicCentre(c, v);
      }
      result.mergeAt = at;
      for (int u : v)
        if (u != at) result.targets.push_back({u, 0});
      result.targets.push_back({at, sum4});
      for (int u : v)
        if (u != at) appendPath(result.path, c.path(u, at));
      if (result.path.empty()) result.path = {at};
      sources = v;
      break;
    }
    case SingularityEditKind::Split: {
      if (v.size() != 1) c.refuse("give one singularity");
      const int k = c.singular(v[0], "split");
      if (std::abs(k) < 2) c.refuse("vertex " + std::to_string(v[0]) + " has index " + quarterIndexString(k) + ": only |index| >= 1/2 splits");
      std::vector<int> to = options.splitTo;
      if (to.empty()) to = splitTargets(c, v[0], options.splitDistance > 0 ? options.splitDistance : h);
      if (to.size() != 2 || to[0] == to[1]) c.refuse("give two distinct vertices to split to");
      for (int u : to)
        if (u != v[0]) c.regular(u, "split-to");
      result.splitTo = to;
      const int k1 = k / 2, k2 = k - k1;  // -1/2 -> -1/4 + -1/4; 3/4 -> 1/4 + 1/2
      if (to[0] != v[0] && to[1] != v[0]) result.targets.push_back({v[0], 0});
      result.targets.push_back({to[0], k1});
      result.targets.push_back({to[1], k2});
      appendPath(result.path, c.path(to[0], v[0]));
      appendPath(result.path, c.path(v[0], to[1]));
      sources = {v[0]};
      break;
    }
    case SingularityEditKind::DeletePair: {
      if (v.size() != 2 || v[0] == v[1]) c.refuse("give two singularities");
      const int a = c.singular(v[0], "first"), b = c.singular(v[1], "second");
      if (a + b != 0)
        c.refuse("indices " + quarterIndexString(a) + " and " + quarterIndexString(b) + " do not cancel (their sum must be 0)");
      result.targets = {{v[0], 0}, {v[1], 0}};
      result.path = c.path(v[0], v[1]);
      sources = v;
      break;
    }
    default: break;
  }
  std::sort(result.targets.begin(), result.targets.end(), [](const IndexTarget& a, const IndexTarget& b) { return a.vertex < b.vertex; });

  LocalRemeshOptions remesh = options.remesh;
  const double radius = options.corridorRadius > 0 ? options.corridorRadius : 2.5 * h;
  remesh.innerFaces = pathCorridor(mesh, result.path, radius);
  remesh.directions.clear();
  remesh.clearInnerConstraints = false;
  remesh.indexTargets = result.targets;
  remesh.keepOtherIndices = true;
  bool storedChanged = false;
  remesh.storedIndexTargets = storedTargetsAfter(state.constraints.indexTargets, sources, result.targets, storedChanged);
  remesh.replaceStoredIndexTargets = storedChanged;
  const double setup = std::chrono::duration<double>(Clock::now() - start).count();
  result.remesh = localRemesh(mesh, geometry, state, remesh);
  result.remesh.seconds.region += setup;  // the paths and the corridor
  result.remesh.seconds.total += setup;
  return result;
}

}  // namespace quadcage
