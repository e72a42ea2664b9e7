// Singularity operations on a session (issue 9): move, merge, split, delete a pair,
// pin / unpin, each a local remeshing operation with index targets. What must hold
// after each: the indices the operation set are met exactly, every vertex outside the
// region keeps its index, Poincare-Hopf, the map validates (no flips, seamless 1e-9,
// singularities on integer points, valid cut) and the cage is pure-quad and manifold
// with the irregular vertex of valence 4 - 4I at the mesh vertex. Impossible targets
// are refused with a message and the state is bit-identical; undo / redo restore the
// exact states; the session file keeps the targets.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "TestPaths.h"
#include "edit/SurfacePaths.h"
#include "field/CrossFieldSolver.h"
#include "local/LocalCutGraph.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/SessionFile.h"

using namespace quadcage;

namespace {

const Session& spotBase() {
  static const Session base = [] {
    SessionSettings settings;
    settings.targetFaces = 1200;
    return createSession(loadTriMesh(test::samplePath("spot.obj")).mesh, settings);
  }();
  return base;
}

double targetEdge(const Session& s) { return 1.0 / s.state.map.scale; }

int index4(const Session& s, int v) { return vertexIndex4(s.mesh, s.geometry, s.state.field, v); }

std::vector<int> allIndices(const Session& s) { return computeFieldIndices(s.mesh, s.geometry, s.state.field).index4; }

std::vector<int> interiorSingularities(const Session& s, int index4Wanted) {
  std::vector<int> out;
  for (int v : s.state.singularVertices)
    if (!s.geometry.boundaryVertex[v] && index4(s, v) == index4Wanted) out.push_back(v);
  return out;
}

// The pair (x from xs, y from ys) closest along edges.
std::pair<int, int> closestPair(const Session& s, const std::vector<int>& xs, const std::vector<int>& ys) {
  std::pair<int, int> best{-1, -1};
  double bestDistance = std::numeric_limits<double>::infinity();
  for (int x : xs) {
    const std::vector<double> d = edgeDistances(s.mesh, x, 8 * targetEdge(s));
    for (int y : ys)
      if (y != x && d[y] < bestDistance) bestDistance = d[y], best = {x, y};
  }
  return best;
}

// A regular interior vertex 2..3 target edges from a, as far as possible from every
// other singularity.
int moveDestination(const Session& s, int a) {
  const double h = targetEdge(s);
  const std::vector<double> d = edgeDistances(s.mesh, a, 3 * h);
  std::vector<std::vector<double>> others;
  for (int v : s.state.singularVertices)
    if (v != a) others.push_back(edgeDistances(s.mesh, v, 6 * h));
  int best = -1;
  double bestClearance = -1;
  for (auto v : s.mesh.vertices()) {
    if (!(d[v.idx()] >= 2 * h && d[v.idx()] <= 3 * h) || s.geometry.boundaryVertex[v.idx()] || index4(s, v.idx()) != 0)
      continue;
    double clearance = 6 * h;
    for (const auto& o : others) clearance = std::min(clearance, o[v.idx()]);
    if (clearance > bestClearance) bestClearance = clearance, best = v.idx();
  }
  return best;
}

// The regular interior vertex farthest (along edges, up to 8 target edges) from every singularity.
int quietVertex(const Session& s) {
  std::vector<double> clearance(s.mesh.n_vertices(), 8 * targetEdge(s));
  for (int v : s.state.singularVertices) {
    const std::vector<double> d = edgeDistances(s.mesh, v, 8 * targetEdge(s));
    for (size_t w = 0; w < d.size(); ++w) clearance[w] = std::min(clearance[w], d[w]);
  }
  int best = -1;
  for (auto v : s.mesh.vertices())
    if (!s.geometry.boundaryVertex[v.idx()] && (best < 0 || clearance[v.idx()] > clearance[best])) best = v.idx();
  return best;
}

// Everything the state must satisfy after any operation.
void expectValid(const Session& s, const std::string& what) {
  FieldIndices indices = computeFieldIndices(s.mesh, s.geometry, s.state.field);
  const int euler = static_cast<int>(s.mesh.n_vertices()) - static_cast<int>(s.mesh.n_edges()) +
                    static_cast<int>(s.mesh.n_faces());
  EXPECT_NEAR(indices.indexSum, euler, 1e-9) << what << ": Poincare-Hopf";
  std::vector<int> singular;
  for (const Singularity& x : indices.singularities) singular.push_back(x.vertex);
  EXPECT_EQ(singular, s.state.singularVertices) << what;
  for (const IndexTarget& t : s.state.constraints.indexTargets)
    EXPECT_EQ(indices.index4[t.vertex], t.index4) << what << ": stored target at " << t.vertex;
  CutValidity cut = checkCutGraph(s.mesh, s.state.cut, s.state.singularVertices);
  EXPECT_TRUE(cut.valid) << what << ": " << cut.message;
  MapQuality q = measureMapQuality(s.mesh, s.state.map, s.state.singularVertices);
  EXPECT_LE(q.seamlessResidual, 1e-9) << what;
  EXPECT_LE(q.integerResidual, 1e-9) << what;
  EXPECT_EQ(q.flipped, 0) << what;
  EXPECT_EQ(s.state.nonQuadFaces, 0) << what;
  for (auto f : s.quads.faces()) ASSERT_EQ(s.quads.valence(f), 4u) << what << ": pure quads";
  for (auto v : s.quads.vertices()) EXPECT_TRUE(s.quads.is_manifold(v)) << what << ": manifold at quad vertex " << v.idx();
  for (auto e : s.quads.edges()) EXPECT_FALSE(s.quads.is_boundary(e)) << what << ": spot is closed";
}

// Valence of the cage vertex at mesh vertex v's position (-1: none there).
int cageValenceAt(const Session& s, int v) {
  const Vec3 p = s.mesh.point(s.mesh.vertex_handle(v));
  for (auto q : s.quads.vertices())
    if ((s.quads.point(q) - p).norm() < 1e-9) return static_cast<int>(s.quads.valence(q));
  return -1;
}

// Indices outside the region (vertices of no inner face) are exactly as before.
void expectOutsideIndicesUnchanged(const Session& s, const std::vector<int>& before, const std::vector<int>& innerFaces,
                                   const std::string& what) {
  std::vector<char> inRegion(s.mesh.n_vertices(), 0);
  for (int f : innerFaces)
    for (auto v : s.mesh.fv_range(s.mesh.face_handle(f))) inRegion[v.idx()] = 1;
  const std::vector<int> after = allIndices(s);
  int changed = 0;
  for (size_t v = 0; v < after.size(); ++v) changed += !inRegion[v] && after[v] != before[v];
  EXPECT_EQ(changed, 0) << what << ": indices outside the region changed";
}

void expectUndoRedoExact(Session& s, const LocalState& before, const std::string& what) {
  const LocalState after = s.state;
  ASSERT_TRUE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, before)) << what << ": undo";
  ASSERT_TRUE(redo(s));
  EXPECT_TRUE(identicalStates(s.state, after)) << what << ": redo";
}

void report(const char* what, const SingularityEditResult& r) {
  std::cout << "[edit] " << what << ": " << (r.remesh.success ? "ok" : "FAILED") << ", region " << r.remesh.regionFaces
            << " faces, grown " << r.remesh.grown << ", " << r.remesh.seconds.total << " s: " << r.remesh.message << "\n";
}

}  // namespace

TEST(Edit, MoveSingularity) {
  Session s = spotBase();
  ASSERT_TRUE(s.state.extractionClean);
  expectValid(s, "initial");
  std::vector<int> candidates = interiorSingularities(s, -1);
  if (candidates.empty()) candidates = interiorSingularities(s, 1);
  ASSERT_FALSE(candidates.empty());
  const int a = candidates.front(), i4 = index4(s, a);
  const int b = moveDestination(s, a);
  ASSERT_GE(b, 0);
  const LocalState before = s.state;
  const std::vector<int> indicesBefore = allIndices(s);
  SingularityEditOptions o;
  o.kind = SingularityEditKind::Move;
  o.vertices = {a, b};
  SingularityEditResult r = editSingularities(s, o);
  report("move", r);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  EXPECT_EQ(index4(s, b), i4);
  EXPECT_EQ(index4(s, a), 0);
  EXPECT_EQ(s.state.singularVertices.size(), before.singularVertices.size());
  expectOutsideIndicesUnchanged(s, indicesBefore, r.remesh.innerFaces, "move");
  // Inside the region too: only a and b changed (the corridor keeps the other indices).
  const std::vector<int> after = allIndices(s);
  for (size_t v = 0; v < after.size(); ++v)
    if (static_cast<int>(v) != a && static_cast<int>(v) != b) {
      ASSERT_EQ(after[v], indicesBefore[v]) << v;
    }
  expectValid(s, "move");
  EXPECT_EQ(cageValenceAt(s, b), valenceOfIndex4(i4)) << "the irregular cage vertex sits on mesh vertex b";
  EXPECT_NE(cageValenceAt(s, a), valenceOfIndex4(i4));
  expectUndoRedoExact(s, before, "move");
}

TEST(Edit, MergeTwoValenceFiveThenSplit) {
  Session s = spotBase();
  const std::vector<int> fives = interiorSingularities(s, -1);
  ASSERT_GE(fives.size(), 2u) << "spot has at least two valence-5 singularities";
  const auto [x, y] = closestPair(s, fives, fives);
  ASSERT_GE(x, 0) << "two valence-5 singularities within 8 target edges";
  const LocalState start = s.state;
  SingularityEditOptions merge;
  merge.kind = SingularityEditKind::Merge;
  merge.vertices = {x, y};
  SingularityEditResult m = editSingularities(s, merge);
  report("merge", m);
  ASSERT_TRUE(m.remesh.success) << m.remesh.message;
  const int at = m.mergeAt;
  EXPECT_EQ(index4(s, at), -2);
  for (int v : {x, y}) {
    if (v != at) EXPECT_EQ(index4(s, v), 0);
  }
  EXPECT_EQ(s.state.singularVertices.size(), start.singularVertices.size() - 1);
  expectValid(s, "merge");
  EXPECT_EQ(cageValenceAt(s, at), 6) << "one valence-6 cage vertex";
  expectUndoRedoExact(s, start, "merge");

  const LocalState merged = s.state;
  SingularityEditOptions split;
  split.kind = SingularityEditKind::Split;
  split.vertices = {at};
  SingularityEditResult sp = editSingularities(s, split);
  report("split", sp);
  ASSERT_TRUE(sp.remesh.success) << sp.remesh.message;
  ASSERT_EQ(sp.splitTo.size(), 2u);
  for (int v : sp.splitTo) {
    EXPECT_EQ(index4(s, v), -1);
    EXPECT_EQ(cageValenceAt(s, v), 5) << "valence-5 cage vertex at " << v;
  }
  if (std::find(sp.splitTo.begin(), sp.splitTo.end(), at) == sp.splitTo.end()) {
    EXPECT_EQ(index4(s, at), 0);
  }
  EXPECT_EQ(s.state.singularVertices.size(), start.singularVertices.size());
  expectValid(s, "split");
  expectUndoRedoExact(s, merged, "split");
  // Undo both: the session is back at the start, bit for bit.
  ASSERT_TRUE(undo(s));
  ASSERT_TRUE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, start));
}

TEST(Edit, DeletePair) {
  Session s = spotBase();
  const auto [x, y] = closestPair(s, interiorSingularities(s, 1), interiorSingularities(s, -1));
  ASSERT_GE(x, 0) << "a +-1/4 pair within 8 target edges";
  const LocalState before = s.state;
  SingularityEditOptions o;
  o.kind = SingularityEditKind::DeletePair;
  o.vertices = {x, y};
  SingularityEditResult r = editSingularities(s, o);
  report("delete-pair", r);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  EXPECT_EQ(index4(s, x), 0);
  EXPECT_EQ(index4(s, y), 0);
  EXPECT_EQ(s.state.singularVertices.size(), before.singularVertices.size() - 2);
  expectValid(s, "delete-pair");
  expectUndoRedoExact(s, before, "delete-pair");
}

TEST(Edit, ImpossibleTargetRefusedStateUnchanged) {
  Session s = spotBase();
  const int a = interiorSingularities(s, -1).front();
  const int b = quietVertex(s);
  ASSERT_EQ(index4(s, b), 0);
  const LocalState before = s.state;
  // A single +1/4 at a regular vertex, every other vertex of the region keeping its
  // index: the region's index sum cannot change, so the target is refused.
  LocalRemeshOptions o;
  o.param.miq = sessionMiqOptions(s);
  o.innerFaces = pathCorridor(s.mesh, {b}, 3 * targetEdge(s));
  o.indexTargets = {{b, 1}};
  o.keepOtherIndices = true;
  LocalRemeshResult r = localRemesh(s.mesh, s.geometry, s.state, o);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.rolledBack);
  EXPECT_EQ(r.attempts.size(), 1u) << "not retried: growing cannot fix the sum";
  EXPECT_NE(r.message.find("Poincare-Hopf"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("sum to 1/4 but the area's index sum is fixed at 0"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("vertex " + std::to_string(b) + " (1/4)"), std::string::npos) << r.message;
  EXPECT_TRUE(identicalStates(s.state, before));
  // Bad requests are refused before anything runs.
  SingularityEditOptions bad;
  bad.kind = SingularityEditKind::Move;
  bad.vertices = {b, a};  // b is regular
  EXPECT_THROW(editSingularities(s, bad), std::invalid_argument);
  bad.vertices = {a, static_cast<int>(s.mesh.n_vertices())};
  EXPECT_THROW(editSingularities(s, bad), std::invalid_argument);
  bad.kind = SingularityEditKind::Split;
  bad.vertices = {a};  // index -1/4 does not split
  EXPECT_THROW(editSingularities(s, bad), std::invalid_argument);
  EXPECT_TRUE(identicalStates(s.state, before));
  EXPECT_TRUE(s.undo.empty());
}

TEST(Edit, PinKeepsSingularitiesUnderACombUnpinClears) {
  Session s = spotBase();
  const LocalState before = s.state;
  SingularityEditOptions pin;
  pin.kind = SingularityEditKind::Pin;
  SingularityEditResult p = editSingularities(s, pin);
  ASSERT_TRUE(p.remesh.success);
  EXPECT_EQ(p.pinned + p.boundarySingularities, static_cast<int>(before.singularVertices.size()));
  // The stored targets: the pins and the pair cancellation's zero targets (not pins).
  const std::vector<IndexTarget> cancellation = standingCancellationTargets(s);
  EXPECT_EQ(userIndexTargets(s).size(), static_cast<size_t>(p.pinned));
  EXPECT_EQ(s.state.constraints.indexTargets.size(), p.pinned + cancellation.size());
  expectUndoRedoExact(s, before, "pin");
  // A comb stroke across a singularity: it stays where it is with its index.
  const int a = interiorSingularities(s, -1).front();
  const double h = targetEdge(s);
  auto v = OpenMesh::make_smart(s.mesh.vertex_handle(a), s.mesh);
  Vec3 n(0, 0, 0);
  for (auto f : v.faces()) n += s.geometry.frames[f.idx()].n;
  n.normalize();
  Vec3 t = s.mesh.point(v.outgoing_halfedges().begin()->to()) - s.mesh.point(v);
  t = (t - dot(t, n) * n).normalized();
  std::vector<Vec3> points;
  for (int j = -12; j <= 12; ++j) points.push_back(s.mesh.point(v) + t * (0.25 * h * j) + n * (0.05 * h));
  SurfaceProjector projector(s.mesh);
  const std::vector<SurfaceSample> stroke = projectStroke(s.mesh, projector, points);
  // The same stroke without pins, for comparison.
  Session free = spotBase();
  BrushResult unpinnedComb = applyBrush(free, stroke, {});
  std::cout << "[edit] comb without pins: " << unpinnedComb.remesh.message << "; singularity at " << a
            << " now of index " << index4(free, a) << "\n";
  EXPECT_NE(index4(free, a), -1) << "the control: without the pin this stroke moves the singularity";
  const LocalState pinned = s.state;
  BrushResult comb = applyBrush(s, stroke, {});
  std::cout << "[edit] comb over a pinned singularity: " << comb.remesh.message << "\n";
  EXPECT_EQ(index4(s, a), -1);
  int kept = 0;
  for (const IndexTarget& target : pinned.constraints.indexTargets) kept += index4(s, target.vertex) == target.index4;
  EXPECT_EQ(kept, static_cast<int>(pinned.constraints.indexTargets.size())) << "every pinned singularity in place";
  // Free vertices may still become singular (a pin holds the pinned ones only).
  for (int v : pinned.singularVertices)
    EXPECT_TRUE(std::binary_search(s.state.singularVertices.begin(), s.state.singularVertices.end(), v)) << v;
  if (comb.remesh.success) expectValid(s, "comb with pins");
  // Save / load keeps the targets bit for bit.
  const std::string bytes = serializeSession(s);
  Session loaded = deserializeSession(bytes, "pinned.qcs");
  EXPECT_TRUE(identicalStates(loaded.state, s.state));
  EXPECT_EQ(loaded.state.constraints.indexTargets.size(), pinned.constraints.indexTargets.size());
  EXPECT_EQ(serializeSession(loaded), bytes);
  std::string old = bytes;
  old[8] = 1;  // a version-1 file (before index targets): refused with the versions named
  try {
    deserializeSession(old, "old.qcs");
    ADD_FAILURE() << "a version-1 file loaded";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("version 1, this build reads versions 2 to 3"), std::string::npos) << e.what();
  }
  // Unpin clears them (and undoes exactly).
  const LocalState beforeUnpin = s.state;
  SingularityEditOptions unpin;
  unpin.kind = SingularityEditKind::Unpin;
  SingularityEditResult u = editSingularities(s, unpin);
  EXPECT_EQ(u.unpinned, p.pinned);
  EXPECT_TRUE(userIndexTargets(s).empty());
  EXPECT_EQ(s.state.constraints.indexTargets.size(), cancellation.size()) << "the pairs stay cancelled";
  expectUndoRedoExact(s, beforeUnpin, "unpin");
}

TEST(Edit, MovingAPinnedSingularityTakesItsPin) {
  Session s = spotBase();
  const int a = interiorSingularities(s, -1).front();
  const int b = moveDestination(s, a);
  SingularityEditOptions pin;
  pin.kind = SingularityEditKind::Pin;
  pin.vertices = {a};
  editSingularities(s, pin);
  ASSERT_NE(findIndexTarget(s.state.constraints.indexTargets, a), nullptr);
  SingularityEditOptions move;
  move.kind = SingularityEditKind::Move;
  move.vertices = {a, b};
  SingularityEditResult r = editSingularities(s, move);
  report("move pinned", r);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  EXPECT_EQ(findIndexTarget(s.state.constraints.indexTargets, a), nullptr);
  const IndexTarget* moved = findIndexTarget(s.state.constraints.indexTargets, b);
  ASSERT_NE(moved, nullptr);
  EXPECT_EQ(moved->index4, -1);
  expectValid(s, "move pinned");
}
