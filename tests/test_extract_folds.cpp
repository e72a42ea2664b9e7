// Extraction where the map folds: the face cycles a fold leaves (spurs, odd and even
// non-quads) become quads, hand-made maps with duplicate grid points and folds give a
// pure-quad manifold mesh, and the samples whose maps keep folds give valid cages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "PolygonRepair.h"
#include "QuadExtraction.h"
#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "quality/QuadMeshQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

using namespace quadcage;
using extract::quadrangulateCycles;

namespace {

// V - E + F and whether every directed edge is used once (an oriented 2-manifold with boundary).
struct CycleTopology {
  int chi = 0;
  bool manifold = true;
  bool pureQuads = true;
};
CycleTopology cycleTopology(const std::vector<std::vector<int>>& cycles) {
  CycleTopology t;
  std::map<std::pair<int, int>, int> directed;
  std::set<int> vertices;
  for (const auto& c : cycles) {
    t.pureQuads = t.pureQuads && c.size() == 4 && std::set<int>(c.begin(), c.end()).size() == 4;
    for (size_t k = 0; k < c.size(); ++k) {
      vertices.insert(c[k]);
      if (++directed[{c[k], c[(k + 1) % c.size()]}] > 1) t.manifold = false;
    }
  }
  std::set<std::pair<int, int>> undirected;
  for (const auto& [e, n] : directed) undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
  t.chi = static_cast<int>(vertices.size()) - static_cast<int>(undirected.size()) + static_cast<int>(cycles.size());
  return t;
}

// Vertex id = 10 row + column on a flat 10 x 10 lattice.
std::vector<std::array<double, 3>> lattice() {
  std::vector<std::array<double, 3>> p(100);
  for (int i = 0; i < 100; ++i) p[i] = {double(i % 10), double(i / 10), 0};
  return p;
}

}  // namespace

TEST(PolygonRepair, SpurIsCutOffAndItsTipLeft) {
  // The quad 0-1-11-10 walked with an out-and-back step 1 -> 2 -> 1 (a grid point whose
  // only edge is a dangling one): the tip goes, the quad stays.
  std::vector<std::vector<int>> cycles = {{0, 1, 2, 1, 11, 10}};
  auto stats = quadrangulateCycles(cycles, lattice());
  EXPECT_EQ(stats.removedSpurs, 1);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(cycles[0], (std::vector<int>{0, 1, 11, 10}));
  // Two spurs, one across the cycle's wrap-around.
  cycles = {{1, 11, 12, 11, 10, 0, 50, 0}};
  stats = quadrangulateCycles(cycles, lattice());
  EXPECT_EQ(stats.removedSpurs, 2);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_TRUE(cycleTopology(cycles).pureQuads);
}

TEST(PolygonRepair, AdjacentPentagonsBecomeThreeQuads) {
  // A 3 x 1 strip of quads (0 1 2 3 / 10 11 12 13) whose inner edges were traced as one
  // slanted edge 1 - 12: two pentagons sharing it. Merged and split: three quads, the
  // disk's Euler characteristic and boundary unchanged.
  std::vector<std::vector<int>> cycles = {{0, 1, 12, 11, 10}, {1, 2, 3, 13, 12}};
  const CycleTopology before = cycleTopology(cycles);
  auto stats = quadrangulateCycles(cycles, lattice());
  EXPECT_EQ(stats.mergedOddPairs, 1);
  EXPECT_EQ(stats.splitDiagonals, 2);
  EXPECT_EQ(cycles.size(), 3u);
  const CycleTopology after = cycleTopology(cycles);
  EXPECT_TRUE(after.pureQuads);
  EXPECT_TRUE(after.manifold);
  EXPECT_EQ(after.chi, before.chi);
  // The shortest diagonals are the lattice's own edges 1-11 and 2-12.
  std::set<std::set<int>> quads;
  for (const auto& c : cycles) quads.insert(std::set<int>(c.begin(), c.end()));
  EXPECT_TRUE(quads.count({0, 1, 11, 10}));
  EXPECT_TRUE(quads.count({1, 2, 12, 11}));
  EXPECT_TRUE(quads.count({2, 3, 13, 12}));
}

TEST(PolygonRepair, OddPolygonsArePairedAcrossAQuad) {
  // Pentagon - quad - pentagon in a row: the three merge into one 10-gon, split into four quads.
  std::vector<std::vector<int>> cycles = {{0, 1, 12, 11, 10}, {1, 2, 13, 12}, {2, 3, 4, 14, 13}};
  const CycleTopology before = cycleTopology(cycles);
  auto stats = quadrangulateCycles(cycles, lattice());
  EXPECT_EQ(stats.mergedOddPairs, 1);
  const CycleTopology after = cycleTopology(cycles);
  EXPECT_TRUE(after.pureQuads);
  EXPECT_TRUE(after.manifold);
  EXPECT_EQ(after.chi, before.chi);
  EXPECT_EQ(cycles.size(), 4u);
  // The quad on the path counts as changed.
  for (int v : {1, 2, 12, 13}) EXPECT_TRUE(std::count(stats.touchedVertices.begin(), stats.touchedVertices.end(), v)) << v;
}

TEST(PolygonRepair, TriangleSharingTwoEdgesWithAPentagonLeavesAQuad) {
  // The triangle 0 11 2 and the pentagon 2 11 0 20 22 share the run 0 - 11 - 2: merged,
  // the run's inner vertex 11 drops out and the quad 2 0 20 22 is left.
  std::vector<std::vector<int>> cycles = {{0, 11, 2}, {2, 11, 0, 20, 22}};
  auto stats = quadrangulateCycles(cycles, lattice());
  EXPECT_EQ(stats.mergedOddPairs, 1);
  EXPECT_EQ(stats.splitDiagonals, 0);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_EQ(std::set<int>(cycles[0].begin(), cycles[0].end()), (std::set<int>{0, 2, 20, 22}));
  EXPECT_TRUE(cycleTopology(cycles).manifold);
}

TEST(PolygonRepair, DiagonalThatIsAlreadyAnEdgeIsNeverAdded) {
  // The hexagon 0 1 2 12 11 10: its shortest diagonal 1-11 is an edge of another face
  // already (a second edge there would be non-manifold), so it is split by 0-12 or 2-10.
  std::vector<std::vector<int>> cycles = {{0, 1, 2, 12, 11, 10}, {1, 11, 50, 51}};
  auto stats = quadrangulateCycles(cycles, lattice());
  EXPECT_EQ(stats.splitDiagonals, 1);
  EXPECT_TRUE(cycleTopology(cycles).pureQuads);
  EXPECT_TRUE(cycleTopology(cycles).manifold);
  int uses = 0;
  for (const auto& c : cycles)
    for (size_t k = 0; k < c.size(); ++k) {
      const int a = c[k], b = c[(k + 1) % c.size()];
      uses += (a == 1 && b == 11) || (a == 11 && b == 1);
    }
  EXPECT_EQ(uses, 1);
}

TEST(PolygonRepair, QuadsAreLeftAlone) {
  std::vector<std::vector<int>> cycles = {{0, 1, 11, 10}, {1, 2, 12, 11}};
  const auto copy = cycles;
  auto stats = quadrangulateCycles(cycles, lattice());
  EXPECT_EQ(stats.removedSpurs + stats.mergedOddPairs + stats.splitDiagonals, 0);
  EXPECT_EQ(cycles, copy);
}

namespace {

// The 8 x 8 grid patch with uv = 4 (x, y); the vertex at `moved` (3D) gets uv `to`.
IntegerGridMap gridMapWithMovedVertex(const TriMesh& mesh, std::array<double, 2> moved, std::array<double, 2> to) {
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {4 * p[0], 4 * p[1]};
    if (std::fabs(p[0] - moved[0]) < 1e-9 && std::fabs(p[1] - moved[1]) < 1e-9) map.cornerUv[h.idx()] = {to[0], to[1]};
  }
  return map;
}

void expectUnitCells(const QuadExtractionStage& stage, const std::string& what) {
  EXPECT_EQ(stage.quads.n_faces(), 16u) << what;
  for (auto f : stage.quads.faces()) EXPECT_EQ(stage.quads.valence(f), 4u) << what;
  const MeshTopology topology = measureTopology(stage.quads);
  EXPECT_TRUE(topology.manifold) << what;
  EXPECT_EQ(topology.genus, 0) << what;
  EXPECT_EQ(topology.boundaryLoops, 1) << what;
  int irregular = 0;
  for (auto v : stage.quads.vertices())
    if (!stage.quads.is_boundary(v) && stage.quads.valence(v) != 4) ++irregular;
  EXPECT_EQ(irregular, 0) << what;
  EXPECT_EQ(stage.report.stats.unwantedHoles, 0) << what;
  // Every quad is a unit cell of the grid: side 1/4 in 3D.
  for (auto h : stage.quads.halfedges()) EXPECT_NEAR(stage.quads.calc_edge_length(h), 0.25, 1e-9) << what;
}

}  // namespace

TEST(QuadExtractionFolds, DuplicateGridPointOnADegenerateEdgeGivesTheUnitCells) {
  // The vertex at (0.625, 0.5) is put onto the uv of its neighbour (0.5, 0.5), the grid
  // point (2, 2): the edge between them has zero length, its two triangles zero area, and
  // the surface carries the grid point twice. Traces end at the wrong copy and the walks
  // around it do not close (before: 1 failed trace, 5 aborted faces, a hole); the edge
  // is collapsed first (ALGORITHMS.md 5.1 step 2) and the extraction is exact again.
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  const IntegerGridMap map = gridMapWithMovedVertex(mesh, {0.625, 0.5}, {2, 2});
  ASSERT_GT(measureMapQuality(mesh, map, {}).degenerate, 0);
  extract::ExtractionOptions raw;
  raw.quadrangulateDefects = false;
  raw.collapseDegenerateEdges = false;
  const QuadExtractionStage before = runQuadExtraction(mesh, map, raw);
  EXPECT_FALSE(before.report.clean());
  EXPECT_GT(before.report.stats.failedTraces + before.report.stats.abortedFaces, 0);
  const QuadExtractionStage after = runQuadExtraction(mesh, map);
  expectUnitCells(after, "duplicate grid point");
  EXPECT_EQ(after.report.stats.collapsedEdges, 1);
  EXPECT_EQ(after.report.repairedTriangles.size(), 2u);  // the two triangles of the edge
  EXPECT_EQ(after.report.stats.failedTraces, 0);
  EXPECT_TRUE(after.report.clean());
}

TEST(QuadExtractionFolds, VertexThrownOntoANeighbourGridPointGivesTheUnitCells) {
  // A regular vertex (0.375, 0.5), uv (1.5, 2), moved exactly onto the grid point (2, 2)
  // of its neighbour across one more edge: folded triangles and a grid point carried by
  // two mesh vertices that no edge of zero length joins.
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  const IntegerGridMap map = gridMapWithMovedVertex(mesh, {0.375, 0.5}, {2.0, 2.0});
  const QuadExtractionStage stage = runQuadExtraction(mesh, map);
  const MeshTopology topology = measureTopology(stage.quads);
  EXPECT_TRUE(topology.manifold);
  for (auto f : stage.quads.faces()) EXPECT_EQ(stage.quads.valence(f), 4u);
  EXPECT_EQ(topology.boundaryLoops, 1);
  EXPECT_EQ(topology.genus, 0);
  EXPECT_EQ(stage.report.stats.unwantedHoles, 0);
  // Whatever is not a unit cell is reported where it is.
  if (!stage.report.clean()) EXPECT_FALSE(stage.report.defectTriangles.empty());
}

// ---- the samples whose maps keep folds ----

namespace {

struct FoldedRun {
  TriMesh mesh;
  FieldStage field;
  MapStage map;
  QuadExtractionStage quads;
  QuadMeshQuality quality;
};

FoldedRun remeshSample(const std::string& file, int faces,
                       SeparationSchedule schedule = MiqOptions{}.separationSchedule, MapSizeOptions size = {}) {
  FoldedRun run;
  run.mesh = loadTriMesh(quadcage::test::samplePath(file)).mesh;
  FieldStageOptions fieldOptions;
  fieldOptions.constraints.alignToFeatures = true;
  run.field = runFieldStage(run.mesh, fieldOptions);
  MiqOptions miq;
  miq.targetFaces = faces;
  miq.separationSchedule = schedule;
  // The folds are the point: the old smoothing repair only, not the Newton untangler
  // (param/MapUntangler.h), which unfolds these maps (spot @500 and camelhead @2000 to 0).
  FoldoverRepairOptions repair;
  repair.untangle = false;
  run.map = runMapStage(run.mesh, run.field, miq, false, repair, size);
  run.quads = runQuadExtraction(run.mesh, run.map.miq.map);
  run.quality = measureQuadMeshQuality(run.quads.quads, &run.mesh, {});
  return run;
}

// Pure quads, a closed 2-manifold of the input's genus; every irregular vertex away from
// the repaired triangles is at a field singularity with valence 4 - I, and every
// singularity away from them is one.
void expectValidCage(const FoldedRun& run, const std::string& what) {
  const auto& q = run.quality;
  const auto& report = run.quads.report;
  EXPECT_EQ(q.nonQuads, 0) << what;
  EXPECT_TRUE(q.topology.manifold) << what;
  EXPECT_EQ(q.topology.genus, q.referenceTopology.genus) << what;
  EXPECT_EQ(q.topology.boundaryLoops, q.referenceTopology.boundaryLoops) << what;
  EXPECT_EQ(report.stats.unwantedHoles, 0) << what;
  EXPECT_EQ(report.stats.rejectedFaces + report.stats.abortedFaces, 0) << what;
  // Mesh vertices of the repaired triangles, grown by one ring.
  std::set<int> repairedVertices;
  for (int t : report.repairedTriangles)
    for (auto v : run.mesh.fv_range(run.mesh.face_handle(t)))
      for (auto w : run.mesh.vv_range(v)) repairedVertices.insert(w.idx()), repairedVertices.insert(v.idx());
  auto nearRepair = [&](int outputVertex) {
    const int element = report.vertexElement[outputVertex];
    switch (report.vertexKind[outputVertex]) {
      case extract::GridVertexKind::Vertex: return repairedVertices.count(element) > 0;
      default: {  // in a triangle, or on an edge (halfedge 3 t + k of triangle t)
        const int triangle = report.vertexKind[outputVertex] == extract::GridVertexKind::Edge ? element / 3 : element;
        bool near = false;
        for (auto v : run.mesh.fv_range(run.mesh.face_handle(triangle))) near = near || repairedVertices.count(v.idx());
        return near;
      }
    }
  };
  std::map<int, int> singularIndex;
  for (const auto& s : run.field.field.indices.singularities)
    if (!s.boundary) singularIndex[s.vertex] = s.index4;
  int irregularAway = 0, singularFound = 0;
  for (auto v : run.quads.quads.vertices()) {
    if (run.quads.quads.is_boundary(v) || nearRepair(v.idx())) continue;
    const int valence = static_cast<int>(run.quads.quads.valence(v));
    const bool atVertex = report.vertexKind[v.idx()] == extract::GridVertexKind::Vertex;
    auto it = atVertex ? singularIndex.find(report.vertexElement[v.idx()]) : singularIndex.end();
    if (it != singularIndex.end()) {
      EXPECT_EQ(valence, 4 - it->second) << what << ": singular vertex " << it->first;
      ++singularFound;
    } else if (valence != 4) {
      ++irregularAway;
    }
  }
  EXPECT_EQ(irregularAway, 0) << what << ": irregular vertices away from singularities and repairs";
  int singularAway = 0;
  for (const auto& [vertex, index] : singularIndex) singularAway += repairedVertices.count(vertex) == 0;
  EXPECT_EQ(singularFound, singularAway) << what;
}

}  // namespace

TEST(RemeshFolds, SamplesWithFoldedMapsGiveValidCages) {
  // Before the cycle repair: spot @500 had 2 non-quads and 2 holes (3 flipped triangles
  // around cones the map winds the wrong way), fertility @2000 2 non-quads (1 flip).
  // camelhead @2000 (an open surface): 4 non-quads (2 flips). Fertility @2000 no longer
  // folds since the singular pairs are separated before the stiffening: @1000 does (1 flip).
  for (auto [file, faces] :
       {std::pair<const char*, int>{"spot.obj", 500}, {"fertility.obj", 1000}, {"camelhead.obj", 2000}}) {
    // The input must fold: the schedule pinned to PerPass, whose map of this sample does
    // (InStiffening's, the default, does not since commit "SeparationSchedule::InStiffening").
    // camelhead @2000 pinned to the map-size correction by a second solve: h scaled from
    // its relaxed map (param/MapSize.h) gives a map without folds (0 flips instead of 2).
    MapSizeOptions size;
    if (std::string(file) == "camelhead.obj") size.relaxedTolerance = 0;
    FoldedRun run = remeshSample(file, faces, SeparationSchedule::PerPass, size);
    const std::string what = std::string(file) + " @" + std::to_string(faces);
    EXPECT_GT(run.map.miq.flipped, 0) << what << ": the map no longer folds; pick another sample";
    EXPECT_FALSE(run.quads.report.repairedTriangles.empty()) << what;
    // The same map without the repairs is not a valid cage (so the repairs are what this checks).
    extract::ExtractionOptions raw;
    raw.quadrangulateDefects = false;
    raw.collapseDegenerateEdges = false;
    const QuadExtractionStage unrepaired = runQuadExtraction(run.mesh, run.map.miq.map, raw);
    EXPECT_GT(unrepaired.report.stats.nonQuads + unrepaired.report.stats.unwantedHoles, 0) << what;
    expectValidCage(run, what);
    EXPECT_NEAR(run.quality.topology.faces, faces, 0.15 * faces) << what;
    EXPECT_LT(run.quality.hausdorff, 0.03) << what;
    std::printf("[ info ] %s: %d flipped, %d spurs cut, %d odd pairs merged, %d diagonals, %zu repaired triangles\n",
                what.c_str(), run.map.miq.flipped, run.quads.report.stats.removedSpurs,
                run.quads.report.stats.mergedOddPolygons, run.quads.report.stats.splitDiagonals,
                run.quads.report.repairedTriangles.size());
  }
}

// ---- collinear (zero-area) map triangles ----

namespace {

// The 2 x 2 cells of [0,2]^2 (uv = xy), with the cell [1,2] x [0,1] fanned around an
// extra vertex q (index 9) at 3D `qPosition` and uv `qUv`.
extract::ExtractionInput fannedCells(std::array<double, 3> qPosition, std::array<double, 2> qUv) {
  extract::ExtractionInput input;
  for (int y = 0; y <= 2; ++y)
    for (int x = 0; x <= 2; ++x) input.positions.push_back({double(x), double(y), 0});
  input.positions.push_back(qPosition);
  auto id = [](int x, int y) { return 3 * y + x; };
  const int q = 9;
  input.triangles = {{id(0, 0), id(1, 0), id(1, 1)}, {id(0, 0), id(1, 1), id(0, 1)},
                     {id(0, 1), id(1, 1), id(1, 2)}, {id(0, 1), id(1, 2), id(0, 2)},
                     {id(1, 1), id(2, 1), id(2, 2)}, {id(1, 1), id(2, 2), id(1, 2)},
                     {id(1, 0), id(2, 0), q},        {id(2, 0), id(2, 1), q},
                     {id(2, 1), id(1, 1), q},        {id(1, 1), id(1, 0), q}};
  for (const auto& t : input.triangles) {
    std::array<std::array<double, 2>, 3> uv;
    for (int k = 0; k < 3; ++k)
      uv[k] = t[k] == q ? qUv : std::array<double, 2>{input.positions[t[k]][0], input.positions[t[k]][1]};
    input.cornerUv.push_back(uv);
  }
  return input;
}

void expectFourUnitCells(const extract::QuadExtractionResult& r, const std::string& what) {
  EXPECT_TRUE(r.clean()) << what;
  ASSERT_EQ(r.faces.size(), 4u) << what;
  for (const auto& f : r.faces) {
    ASSERT_EQ(f.size(), 4u) << what;
    for (size_t k = 0; k < 4; ++k) {
      const auto &a = r.positions[f[k]], &b = r.positions[f[(k + 1) % 4]];
      EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), 1.0, 1e-12) << what;
    }
  }
  EXPECT_EQ(r.positions.size(), 9u) << what;
  EXPECT_EQ(r.stats.degenerateTriangles, 0) << what;  // after the removal
}

}  // namespace

TEST(QuadExtractionCollinear, InteriorSliverIsFlippedAway) {
  // q lies on the interior edge (1,1)-(2,1) in uv (between its ends) but off it in 3D:
  // the triangle (2,1), (1,1), q has zero area. Flipping that edge with the cell above
  // gives two positive triangles; the four unit cells come out exactly, also when every
  // triangle has its own chart (the far corner is taken across by the edge's automorphism).
  const extract::ExtractionInput input = fannedCells({1.5, 0.9, 0}, {1.5, 1.0});
  extract::ExtractionOptions keep;
  keep.removeCollinearTriangles = false;
  const auto before = extractQuads(input, keep);
  EXPECT_EQ(before.stats.degenerateTriangles, 1);
  // Kept, the sliver is traced through and its copies of (1,1)-(2,1)'s points glued
  // (ZeroAreaGluing.h): the same four cells (before that, traces stopped in it).
  EXPECT_TRUE(before.clean());
  EXPECT_EQ(before.faces.size(), 4u);
  EXPECT_EQ(before.positions.size(), 9u);
  const auto after = extractQuads(input);
  expectFourUnitCells(after, "flip");
  EXPECT_EQ(after.stats.collinearFlips, 1);
  EXPECT_EQ(after.stats.collinearDropped, 0);
  EXPECT_EQ(after.repairedTriangles, (std::vector<int>{4, 8}));  // the sliver and the cell above
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    extract::ExtractionInput scrambled = input;
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> turn(0, 3), shift(-5, 5);
    for (auto& tri : scrambled.cornerUv) {
      const int k = turn(random);
      const double tu = shift(random), tv = shift(random);
      for (auto& uv : tri) {
        std::array<double, 2> r = uv;
        for (int i = 0; i < k; ++i) r = {-r[1], r[0]};
        uv = {r[0] + tu, r[1] + tv};
      }
    }
    expectFourUnitCells(extractQuads(scrambled), "flip, seed " + std::to_string(seed));
  }
}

TEST(QuadExtractionCollinear, BoundarySliverIsDroppedAndTheBoundaryFollowsTheMap) {
  // q is interior in 3D, a tenth of a cell from the boundary edge (1,0)-(2,0), and the map
  // puts it onto that edge (as the rounding does to cones next to a hole). The sliver
  // (1,0), (2,0), q is dropped: q becomes a boundary vertex and the cells are exact.
  const extract::ExtractionInput input = fannedCells({1.5, 0.1, 0}, {1.5, 0.0});
  extract::ExtractionOptions keep;
  keep.removeCollinearTriangles = false;
  const auto before = extractQuads(input, keep);
  EXPECT_EQ(before.stats.degenerateTriangles, 1);
  const auto after = extractQuads(input);
  expectFourUnitCells(after, "drop");
  EXPECT_EQ(after.stats.collinearDropped, 1);
  EXPECT_EQ(after.repairedTriangles, (std::vector<int>{6}));
}

// ---- zero-area triangles the collinear removal leaves (ZeroAreaGluing.h) ----

namespace {

// [0,n]^2 in uv (positions = uv, z = 0) in 7 triangles around P1 = (n/2, n/2) and P2 on
// the right side, with q's uv at P1 + t (P2 - P1): the triangle P1, q, P2 has zero area
// in the map (positive in 3D, where q is off the segment).
extract::ExtractionInput sliverSquare(double n, std::array<double, 2> p2, double t) {
  const std::array<double, 2> p1{n / 2, n / 2}, d{p2[0] - p1[0], p2[1] - p1[1]};
  const std::array<double, 2> q{p1[0] + t * d[0], p1[1] + t * d[1]};
  std::vector<std::array<double, 2>> uv = {{0, 0}, {n, 0}, p2, {n, n}, {0, n}, p1, q};
  extract::ExtractionInput input;
  for (const auto& p : uv) input.positions.push_back({p[0], p[1], 0});
  input.positions[6] = {q[0] + 0.1 * d[1], q[1] - 0.1 * d[0], 0};
  const int O = 0, X = 1, P2 = 2, XY = 3, Y = 4, P1 = 5, Q = 6;
  input.triangles = {{P1, Q, P2}, {P1, P2, XY}, {P1, XY, Y}, {P1, Y, O}, {P1, O, Q}, {Q, O, X}, {Q, X, P2}};
  for (const auto& tri : input.triangles) input.cornerUv.push_back({uv[tri[0]], uv[tri[1]], uv[tri[2]]});
  return input;
}

void expectAllUnitCells(const extract::QuadExtractionResult& r, int n, bool checkUv, const std::string& what) {
  EXPECT_TRUE(r.clean()) << what << ": " << r.stats.failedTraces << " failed, " << r.stats.abortedFaces << " aborted";
  EXPECT_EQ(r.stats.failedTraces, 0) << what;
  EXPECT_EQ(r.stats.degenerateTriangles, 1) << what;  // kept, not flipped away
  ASSERT_EQ(r.faces.size(), static_cast<size_t>(n * n)) << what;
  for (const auto& f : r.faces) EXPECT_EQ(f.size(), 4u) << what;
  ASSERT_EQ(r.positions.size(), static_cast<size_t>((n + 1) * (n + 1))) << what;
  if (!checkUv) return;
  // Every integer point exactly once (the copies across the sliver are one vertex).
  std::set<std::array<long long, 2>> points(r.vertexGridUv.begin(), r.vertexGridUv.end());
  EXPECT_EQ(points.size(), static_cast<size_t>((n + 1) * (n + 1))) << what;
  for (const auto& p : points) {
    EXPECT_GE(std::min(p[0], p[1]), 0) << what;
    EXPECT_LE(std::max(p[0], p[1]), n) << what;
  }
}

void expectSliverSquareIsUnitCells(const extract::ExtractionInput& input, int n, const std::string& what) {
  extract::ExtractionOptions keep;
  keep.removeCollinearTriangles = false;  // the flip would remove the sliver here
  expectAllUnitCells(extractQuads(input, keep), n, true, what);
  for (unsigned seed : {1u, 2u, 3u}) {
    extract::ExtractionInput scrambled = input;
    std::mt19937 random(seed);
    std::uniform_int_distribution<int> turn(0, 3), shift(-5, 5);
    for (auto& tri : scrambled.cornerUv) {
      const int k = turn(random);
      const double tu = shift(random), tv = shift(random);
      for (auto& uv : tri) {
        std::array<double, 2> r = uv;
        for (int i = 0; i < k; ++i) r = {-r[1], r[0]};
        uv = {r[0] + tu, r[1] + tv};
      }
    }
    expectAllUnitCells(extractQuads(scrambled, keep), n, false, what + ", charts " + std::to_string(seed));
  }
}

}  // namespace

TEST(QuadExtractionZeroArea, IsoLineCrossesTheSliverInsideAnEdge) {
  // Long edge (2,2)-(4,3), q at (2.5,2.25): u = 3 crosses it at (3,2.5), inside the long
  // edge and the short edge q-P2, no grid point.
  expectSliverSquareIsUnitCells(sliverSquare(4, {4, 3}, 0.25), 4, "crossing inside an edge");
}

TEST(QuadExtractionZeroArea, IsoLineCrossesTheSliverAtItsMiddleCorner) {
  // q at (3,2.5): u = 3 passes through q, whose wedge in the sliver is a straight angle.
  expectSliverSquareIsUnitCells(sliverSquare(4, {4, 3}, 0.5), 4, "crossing at the middle corner");
}

TEST(QuadExtractionZeroArea, MiddleCornerOnAGridPointIsOneVertex) {
  // igea's case: q at the integer point (6,5), which is also inside the long edge
  // (4,4)-(8,6): the vertex and the edge point are glued into one grid vertex.
  const auto input = sliverSquare(8, {8, 6}, 0.5);
  expectSliverSquareIsUnitCells(input, 8, "middle corner a grid point");
  extract::ExtractionOptions keep;
  keep.removeCollinearTriangles = false;
  EXPECT_EQ(extractQuads(input, keep).stats.gluedGridPoints, 1);
}

TEST(QuadExtractionZeroArea, IsoLineRunsAlongTheSliver) {
  // The sliver on the iso-line v = 2: (2,2)-(4,2), q at (2.5,2). The iso-line runs along
  // it through q (on along the long edge) and (3,2), a point of the long edge and of the
  // short edge q-P2 (glued); u = 3 crosses there.
  const auto input = sliverSquare(4, {4, 2}, 0.25);
  expectSliverSquareIsUnitCells(input, 4, "along the sliver");
  extract::ExtractionOptions keep;
  keep.removeCollinearTriangles = false;
  EXPECT_EQ(extractQuads(input, keep).stats.gluedGridPoints, 1);
}

TEST(QuadExtractionZeroArea, TriangleCollapsedToAPointIsCollapsedFirst) {
  // [0,2]^2 (uv = xy) with a small triangle q1 q2 q3 around (1, 0.5) in 3D whose corners
  // all map to (1, 0.5), on the iso-line u = 1: its edges (and those of the three
  // triangles on them) have zero length and are collapsed before extraction
  // (DegenerateEdges.h), which gives the four cells. Not collapsed, the iso-line cannot
  // pass: a point has no wedges to glue (traces through it fail; the known limit when
  // the link condition refuses a collapse).
  extract::ExtractionInput in;
  for (int y = 0; y <= 2; ++y)
    for (int x = 0; x <= 2; ++x) in.positions.push_back({double(x), double(y), 0});
  in.positions.push_back({1.0, 0.4, 0});
  in.positions.push_back({1.1, 0.6, 0});
  in.positions.push_back({0.9, 0.6, 0});
  auto id = [](int x, int y) { return 3 * y + x; };
  in.triangles = {{9, 10, 11},
                  {id(0, 0), id(1, 0), 9},       {id(1, 0), id(2, 0), 9},       {id(2, 0), id(2, 1), 10},
                  {9, id(2, 0), 10},             {id(2, 1), id(1, 1), 10},      {id(1, 1), 11, 10},
                  {id(1, 1), id(0, 1), 11},      {id(0, 1), id(0, 0), 11},      {id(0, 0), 9, 11},
                  {id(0, 1), id(1, 1), id(1, 2)}, {id(0, 1), id(1, 2), id(0, 2)}, {id(1, 1), id(2, 1), id(2, 2)},
                  {id(1, 1), id(2, 2), id(1, 2)}};
  for (const auto& t : in.triangles) {
    std::array<std::array<double, 2>, 3> uv;
    for (int k = 0; k < 3; ++k)
      uv[k] = t[k] >= 9 ? std::array<double, 2>{1.0, 0.5}
                        : std::array<double, 2>{in.positions[t[k]][0], in.positions[t[k]][1]};
    in.cornerUv.push_back(uv);
  }
  const auto r = extractQuads(in);
  EXPECT_TRUE(r.clean());
  EXPECT_EQ(r.faces.size(), 4u);
  EXPECT_EQ(r.positions.size(), 9u);
  EXPECT_GE(r.stats.collapsedEdges, 2);
  EXPECT_EQ(r.stats.degenerateTriangles, 0);
}
