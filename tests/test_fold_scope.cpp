// The fold repair restricted to the vertices that may move (param/FoldScope.h,
// FoldoverRepairOptions::movableVertices): its scans visit those vertices' faces only,
// and the map, the counts and every decision are the ones of the whole-mesh scans with
// every other vertex fixed, bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "SampleMaps.h"
#include "param/FoldScope.h"
#include "param/FoldoverRepair.h"
#include "param/MapUntangler.h"
#include "param/VertexFan.h"

using namespace quadcage;

namespace {

struct ThrownMap : quadcage::test::SampleMap {
  std::vector<int> thrown;  // the vertices thrown (folds around each)
};

// A sample's MIQ map with `count` regular vertices, far apart, each thrown 0.8 of the
// way beyond one of its neighbours (folds around it).
ThrownMap throwVertices(const std::string& file, int faces, int count) {
  ThrownMap t;
  static_cast<quadcage::test::SampleMap&>(t) = quadcage::test::sampleMap(file, faces);
  std::vector<char> singular(t.mesh.n_vertices(), 0);
  for (int v : t.singular) singular[v] = 1;
  const int nv = static_cast<int>(t.mesh.n_vertices());
  for (int k = 0; k < nv && static_cast<int>(t.thrown.size()) < count; k += nv / (3 * count) + 1) {
    auto v = OpenMesh::make_smart(t.mesh.vertex_handle(static_cast<unsigned>(k)), t.mesh);
    MovableVertex mv;
    if (singular[k] || v.is_boundary() || !makeMovableVertex(t.mesh, t.map, v, {}, mv)) continue;
    const Uv c = mv.fan.fromReference[0].inverse().apply(t.map.cornerUv[mv.fan.out[0].idx()]);
    const Uv p = referencePoint(t.map, mv.fan);
    placeVertex(t.map, mv.fan, {c[0] + 0.8 * (c[0] - p[0]), c[1] + 0.8 * (c[1] - p[1])});
    t.thrown.push_back(k);
  }
  return t;
}

// The vertices within `rings` vertex rings of v.
std::vector<int> vertexRings(const TriMesh& mesh, int v, int rings) {
  std::vector<char> near(mesh.n_vertices(), 0);
  std::vector<int> all{v}, front{v};
  near[v] = 1;
  for (int r = 0; r < rings; ++r) {
    std::vector<int> next;
    for (int u : front)
      for (auto w : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(u)), mesh).vertices())
        if (!near[w.idx()]) {
          near[w.idx()] = 1;
          next.push_back(w.idx());
          all.push_back(w.idx());
        }
    front.swap(next);
  }
  return all;
}

}  // namespace

TEST(FoldScope, FoldedFacesAreTheWholeMeshScansAsASet) {
  ThrownMap t = throwVertices("spot.obj", 800, 3);
  ASSERT_EQ(t.thrown.size(), 3u);
  const FoldScope whole = makeFoldScope(t.mesh, t.map, {});
  EXPECT_TRUE(whole.whole);
  std::vector<int> all = foldedFaces(t.mesh, t.map, whole);
  ASSERT_GT(all.size(), 0u);
  const FoldScope scope = makeFoldScope(t.mesh, t.map, vertexRings(t.mesh, t.thrown[0], 4));
  EXPECT_FALSE(scope.whole);
  EXPECT_TRUE(std::is_sorted(scope.vertices.begin(), scope.vertices.end()));
  EXPECT_GT(scope.fixedFolded.size(), 0u);  // the other throws' folds
  std::vector<int> scoped = foldedFaces(t.mesh, t.map, scope);
  EXPECT_EQ(countFoldedFaces(t.mesh, t.map, scope), static_cast<int>(scoped.size()));
  std::sort(scoped.begin(), scoped.end());
  EXPECT_EQ(scoped, all);
  // Out-of-range and repeated vertices are ignored.
  std::vector<int> messy = vertexRings(t.mesh, t.thrown[0], 4);
  messy.push_back(-1);
  messy.push_back(static_cast<int>(t.mesh.n_vertices()));
  messy.push_back(messy.front());
  EXPECT_EQ(makeFoldScope(t.mesh, t.map, messy).vertices, scope.vertices);
}

TEST(FoldScope, RepairWithMovableVerticesIsTheRepairWithTheRestFixedBitForBit) {
  int repaired = 0;
  for (const auto& [file, faces] : {std::pair<const char*, int>{"spot.obj", 800}, {"fertility.obj", 1500}}) {
    ThrownMap t = throwVertices(file, faces, 3);
    ASSERT_EQ(t.thrown.size(), 3u) << file;
    // Around the first throw only (the others' folds stay, outside the scope), and
    // around the first two; each with and without the untangler.
    for (int around = 1; around <= 2; ++around)
      for (int untangle = 0; untangle < 2; ++untangle) {
        std::vector<int> movable;
        for (int k = 0; k < around; ++k) {
          const std::vector<int> near = vertexRings(t.mesh, t.thrown[size_t(k)], 6);
          movable.insert(movable.end(), near.begin(), near.end());
        }
        std::vector<char> inScope(t.mesh.n_vertices(), 0);
        for (int v : movable) inScope[v] = 1;
        std::vector<int> fixedAll = t.singular;
        for (int v = 0; v < static_cast<int>(t.mesh.n_vertices()); ++v)
          if (!inScope[v]) fixedAll.push_back(v);
        FoldoverRepairOptions options;
        options.untangle = untangle == 1;
        IntegerGridMap reference = t.map, scoped = t.map;
        const FoldoverRepairResult a = repairFoldovers(t.mesh, reference, fixedAll, options);
        options.movableVertices = movable;
        const FoldoverRepairResult b = repairFoldovers(t.mesh, scoped, t.singular, options);
        const std::string what = std::string(file) + " around " + std::to_string(around) + " untangle " +
                                 std::to_string(untangle);
        EXPECT_GT(a.flippedBefore, a.flippedAfter) << what;  // the repair did something
        EXPECT_EQ(a.flippedBefore, b.flippedBefore) << what;
        EXPECT_EQ(a.flippedAfter, b.flippedAfter) << what;
        EXPECT_EQ(a.rounds, b.rounds) << what;
        EXPECT_EQ(a.kernelSweeps, b.kernelSweeps) << what;
        EXPECT_EQ(a.movedVertices, b.movedVertices) << what;
        EXPECT_EQ(a.untangle.flippedAfter, b.untangle.flippedAfter) << what;
        EXPECT_EQ(a.untangle.newtonSteps, b.untangle.newtonSteps) << what;
        EXPECT_EQ(a.untangle.movableVertices, b.untangle.movableVertices) << what;
        EXPECT_TRUE(reference.cornerUv == scoped.cornerUv) << what;
        if (a.flippedAfter < a.flippedBefore) ++repaired;
      }
  }
  EXPECT_GT(repaired, 0);
}

TEST(FoldScope, UntanglerWithMovableVerticesIsTheUntanglerWithTheRestFixedBitForBit) {
  ThrownMap t = throwVertices("spot.obj", 800, 2);
  ASSERT_EQ(t.thrown.size(), 2u);
  const std::vector<int> movable = vertexRings(t.mesh, t.thrown[0], 8);
  std::vector<char> inScope(t.mesh.n_vertices(), 0);
  for (int v : movable) inScope[v] = 1;
  std::vector<int> fixedAll = t.singular;
  for (int v = 0; v < static_cast<int>(t.mesh.n_vertices()); ++v)
    if (!inScope[v]) fixedAll.push_back(v);
  IntegerGridMap reference = t.map, scoped = t.map;
  MapUntangleOptions options;
  const MapUntangleResult a = untangleMap(t.mesh, reference, fixedAll, options);
  options.movableVertices = movable;
  const MapUntangleResult b = untangleMap(t.mesh, scoped, t.singular, options);
  EXPECT_GT(a.flippedBefore, a.flippedAfter);
  EXPECT_EQ(a.flippedBefore, b.flippedBefore);
  EXPECT_EQ(a.flippedAfter, b.flippedAfter);
  EXPECT_EQ(a.rounds, b.rounds);
  EXPECT_EQ(a.newtonSteps, b.newtonSteps);
  EXPECT_EQ(a.rejectedTurning, b.rejectedTurning);
  EXPECT_TRUE(reference.cornerUv == scoped.cornerUv);
}
