// Resolution-aware pair cancellation (field/PairCancellation.h): a close opposite
// singular pair is removed, Poincare-Hopf still holds, the caller's index targets and
// the singularities they hold are untouched, same-sign close pairs and far pairs stay.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <queue>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "session/Pipeline.h"
#include "session/Session.h"
#include "field/PairCancellation.h"

using namespace quadcage;

namespace {

int vertexToward(const TriMesh& mesh, Vec3 d) {
  d.normalize();
  int best = -1;
  double bestDot = -2;
  for (auto v : mesh.vertices())
    if (dot(mesh.point(v).normalized(), d) > bestDot) bestDot = dot(mesh.point(v).normalized(), d), best = v.idx();
  return best;
}

// A vertex exactly `rings` edges from v (breadth first, smallest index).
int vertexRingsAway(const TriMesh& mesh, int v, int rings) {
  std::vector<int> depth(mesh.n_vertices(), -1);
  std::queue<int> queue;
  depth[v] = 0;
  queue.push(v);
  int best = -1;
  while (!queue.empty()) {
    const int u = queue.front();
    queue.pop();
    if (depth[u] == rings && (best < 0 || u < best)) best = u;
    if (depth[u] >= rings) continue;
    for (auto w : OpenMesh::make_smart(mesh.vertex_handle(unsigned(u)), mesh).vertices())
      if (depth[w.idx()] < 0) {
        depth[w.idx()] = depth[u] + 1;
        queue.push(w.idx());
      }
  }
  return best;
}

double distance(const TriMesh& mesh, int a, int b) {
  return (mesh.point(mesh.vertex_handle(unsigned(a))) - mesh.point(mesh.vertex_handle(unsigned(b)))).norm();
}

}  // namespace

TEST(PairCancellation, CloseOppositePairGoesCallerTargetsAndOtherConesStay) {
  TriMesh mesh = test::makeCubeSurface(16, true);
  const SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  // A field with planted singularities (index targets), besides the 8 corner cones:
  // a close +-1/4 pair to cancel (top), a close +-1/4 pair the caller holds with its
  // own targets (front), a close same-sign pair (+1/4 +1/4, back) balanced by two far
  // -1/4 (left, bottom).
  const int p = vertexToward(mesh, {0, 0, 1}), q = vertexRingsAway(mesh, p, 2);
  const int u = vertexToward(mesh, {0, -1, 0}), w = vertexRingsAway(mesh, u, 2);
  const int s1 = vertexToward(mesh, {0, 1, 0}), s2 = vertexRingsAway(mesh, s1, 2);
  const int n1 = vertexToward(mesh, {-1, 0, 0}), n2 = vertexToward(mesh, {0, 0, -1});
  // Every vertex targeted (0 but at the planted ones and the cube corners), so the
  // planted field has exactly these 16 singularities.
  std::vector<int> planted(mesh.n_vertices(), 0);
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) planted[vertexToward(mesh, {double(sx), double(sy), double(sz)})] = 1;
  planted[p] = planted[u] = planted[s1] = planted[s2] = 1;
  planted[q] = planted[w] = planted[n1] = planted[n2] = -1;
  FieldConstraints planting;
  for (size_t v = 0; v < mesh.n_vertices(); ++v) planting.indexTargets.push_back({int(v), planted[v]});
  CrossFieldResult field = computeCrossField(mesh, geometry, planting, {});
  ASSERT_EQ(field.indices.singularities.size(), 16u);

  // The caller's constraints: only the front pair is theirs.
  FieldConstraints constraints;
  constraints.indexTargets = {{std::min(u, w), u < w ? 1 : -1}, {std::max(u, w), u < w ? -1 : 1}};
  const std::vector<IndexTarget> callerTargets = constraints.indexTargets;

  PairCancellationOptions options;
  options.edgeLength = 0.15;
  options.distance = 2.5;  // reach 0.375: the planted pairs (two rings, ~0.33) are close,
                           // corners (>= 0.59 from them) and the far -1/4 are not
  ASSERT_LT(distance(mesh, p, q), options.distance * options.edgeLength);
  ASSERT_LT(distance(mesh, s1, s2), options.distance * options.edgeLength);

  for (bool local : {true, false}) {
    options.localSolve = local;
    CrossFieldResult cancelled = field;
    const PairCancellationResult r = cancelCloseSingularPairs(mesh, geometry, constraints, {}, cancelled, options);
    SCOPED_TRACE(local ? "local solve" : "global solve");
    ASSERT_TRUE(r.applied) << r.message;
    ASSERT_EQ(r.plan.pairs.size(), 1u);
    EXPECT_EQ(r.plan.pairs[0].positive, p);
    EXPECT_EQ(r.plan.pairs[0].negative, q);
    EXPECT_GE(r.plan.closeSameSignPairs, 1);
    EXPECT_GE(r.plan.closeAnchoredPairs, 1);  // the caller's pair
    EXPECT_EQ(r.singularitiesBefore, 16);
    // The global solve frees every face, and the planted cones, held by no target now,
    // relax too (a smooth field would not have them): only the local solve keeps them.
    if (local) EXPECT_EQ(r.singularitiesAfter, 14);
    const FieldIndices indices = computeFieldIndices(mesh, geometry, cancelled.field);
    EXPECT_EQ(indices.index4[p], 0);
    EXPECT_EQ(indices.index4[q], 0);
    // The caller's targets: not changed, not overwritten, still met.
    EXPECT_EQ(constraints.indexTargets.size(), callerTargets.size());
    for (const IndexTarget& t : r.plan.zeroTargets) EXPECT_EQ(findIndexTarget(callerTargets, t.vertex), nullptr);
    EXPECT_EQ(indices.index4[u], 1);
    EXPECT_EQ(indices.index4[w], -1);
    // Same-sign and far cones stay where they were.
    if (local) {
      EXPECT_EQ(indices.index4[s1], 1);
      EXPECT_EQ(indices.index4[s2], 1);
      EXPECT_EQ(indices.index4[n1], -1);
      EXPECT_EQ(indices.index4[n2], -1);
      int corners = 0;
      for (const Singularity& s : field.indices.singularities)
        if (s.index4 == 1 && s.vertex != p && s.vertex != u && s.vertex != s1 && s.vertex != s2)
          corners += indices.index4[s.vertex] == 1;
      EXPECT_EQ(corners, 8);
    }
    // Poincare-Hopf: chi = 2.
    int sum4 = 0;
    for (int i4 : indices.index4) sum4 += i4;
    EXPECT_EQ(sum4, 8);
    EXPECT_NEAR(indices.indexSum, 2.0, 1e-9);
    // The local solve changes nothing far from the pair.
    if (local) {
      int changedFar = 0;
      for (auto f : mesh.faces())
        if (!r.plan.scope.faceFree[f.idx()] && cancelled.field.theta[f.idx()] != field.field.theta[f.idx()]) ++changedFar;
      EXPECT_EQ(changedFar, 0);
    }
  }
}

TEST(PairCancellation, OffOrNothingCloseLeavesTheFieldAlone) {
  TriMesh mesh = test::makeCubeSurface(8, true);
  const SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  CrossFieldResult field = computeCrossField(mesh, geometry, {}, {});
  const CrossField before = field.field;
  PairCancellationOptions options;
  options.edgeLength = 0.2;
  options.distance = 0;  // off
  PairCancellationResult r = cancelCloseSingularPairs(mesh, geometry, {}, {}, field, options);
  EXPECT_FALSE(r.applied);
  options.distance = 2;  // the 8 corner cones are all +1/4: nothing to cancel
  r = cancelCloseSingularPairs(mesh, geometry, {}, {}, field, options);
  EXPECT_FALSE(r.applied);
  EXPECT_TRUE(r.plan.pairs.empty());
  EXPECT_EQ(field.field.theta, before.theta);
  EXPECT_EQ(field.field.periodJump, before.periodJump);
}

// The pipeline's default distance (remesh, param, the session) cancels only dipoles a
// map at 2000 quads cannot resolve: the bundled samples have none that close, so their
// fields, maps and cages are the ones without it bit for bit.
TEST(PairCancellation, DefaultDistanceLeavesTheBundledSamplesAloneAt2000) {
  EXPECT_EQ(SessionSettings{}.cancelPairs, defaultPairCancellationDistance);
  EXPECT_GT(defaultPairCancellationDistance, 0.0);
  for (const char* name : {"bob_small.obj", "torus.obj", "kitten.obj", "spot.obj", "fandisk.obj", "fertility.obj",
                           "camelhead.obj", "beetle.obj"}) {
    TriMesh mesh = loadTriMesh(quadcage::test::samplePath(name)).mesh;
    FieldStageOptions fieldOptions;
    fieldOptions.constraints.alignToFeatures = true;  // as the session
    FieldStage stage = runFieldStage(mesh, fieldOptions);
    const CrossField before = stage.field.field;
    MiqOptions miq;
    miq.targetFaces = 2000;
    PairCancellationOptions cancel;
    cancel.distance = defaultPairCancellationDistance;
    const PairCancellationResult r = cancelCloseSingularPairs(mesh, stage, fieldOptions, miq, cancel);
    EXPECT_TRUE(r.plan.pairs.empty()) << name;
    EXPECT_FALSE(r.applied) << name;
    EXPECT_EQ(stage.field.field.theta, before.theta) << name;
  }
}

// Where the default distance does cancel (spot at 1200 quads: its dipoles are closer
// than 1.5 target edges there), the session's global pipeline still gives a clean,
// pure-quad cage of the input's topology, with fewer singularities than without it,
// and every cancellation target holds in the field.
TEST(PairCancellation, DefaultDistanceWhereItCancelsGivesACleanPureQuadCage) {
  const TriMesh mesh = loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh;
  SessionSettings settings;
  settings.targetFaces = 1200;
  const Session on = createSession(mesh, settings);
  settings.cancelPairs = 0;
  const Session off = createSession(mesh, settings);
  ASSERT_FALSE(on.cancellationTargets.empty()) << "spot at 1200 quads has opposite pairs closer than 1.5 h";
  EXPECT_TRUE(off.cancellationTargets.empty());
  EXPECT_LT(on.state.singularVertices.size(), off.state.singularVertices.size());
  const FieldIndices indices = computeFieldIndices(on.mesh, on.geometry, on.state.field);
  for (const IndexTarget& t : on.cancellationTargets) EXPECT_EQ(indices.index4[t.vertex], 0) << "vertex " << t.vertex;
  EXPECT_EQ(on.state.nonQuadFaces, 0);
  EXPECT_TRUE(on.state.extractionClean);
  ASSERT_GT(on.quads.n_faces(), 0u);
  for (auto f : on.quads.faces()) EXPECT_EQ(on.quads.valence(f), 4u);
  const auto euler = [](const auto& m) {
    return static_cast<long>(m.n_vertices()) - static_cast<long>(m.n_edges()) + static_cast<long>(m.n_faces());
  };
  EXPECT_EQ(euler(on.quads), euler(on.mesh)) << "the cage keeps the input's genus (spot: closed)";
  int boundaryHalfedges = 0;
  for (auto h : on.quads.halfedges()) boundaryHalfedges += on.quads.is_boundary(h);
  EXPECT_EQ(boundaryHalfedges, 0) << "no hole in a closed input's cage";
}
