// Quad extraction: exact small cases, grid automorphisms, folds, bad input, and the
// whole pipeline on the samples (pure quads, manifold, topology and singularities kept).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>

#include "QuadExtraction.h"
#include "VertexSplitting.h"
#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "quality/QuadMeshQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

using namespace quadcage;
using extract::ExtractionInput;
using extract::extractQuads;

namespace {

// Grid patch with the map uv = scale * R(angle) (x, y) + offset.
ExtractionInput affineMap(const TriMesh& mesh, double scale, double angle, std::array<double, 2> offset) {
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  const double c = std::cos(angle), s = std::sin(angle);
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {scale * (c * p[0] - s * p[1]) + offset[0], scale * (s * p[0] + c * p[1]) + offset[1]};
  }
  return makeExtractionInput(mesh, map);
}

// R^k uv + t applied to each triangle's chart independently: the same map, other charts.
void scrambleCharts(ExtractionInput& input, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> turn(0, 3), shift(-5, 5);
  for (auto& tri : input.cornerUv) {
    int k = turn(random);
    double tu = shift(random), tv = shift(random);
    for (auto& uv : tri) {
      std::array<double, 2> r = uv;
      for (int i = 0; i < k; ++i) r = {-r[1], r[0]};
      uv = {r[0] + tu, r[1] + tv};
    }
  }
}

std::set<std::array<long, 3>> roundedPositions(const extract::QuadExtractionResult& r, double cell) {
  std::set<std::array<long, 3>> out;
  for (const auto& p : r.positions)
    out.insert({std::lround(p[0] / cell), std::lround(p[1] / cell), std::lround(p[2] / cell)});
  return out;
}

}  // namespace

TEST(QuadExtraction, FlatGridGivesExactlyTheUnitCells) {
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  auto r = extractQuads(affineMap(mesh, 4.0, 0.0, {0, 0}));
  EXPECT_TRUE(r.clean());
  ASSERT_EQ(r.faces.size(), 16u);
  EXPECT_EQ(r.positions.size(), 25u);
  for (const auto& f : r.faces) EXPECT_EQ(f.size(), 4u);
  for (const auto& p : r.positions) {
    EXPECT_NEAR(p[0] * 4, std::round(p[0] * 4), 1e-12);
    EXPECT_NEAR(p[1] * 4, std::round(p[1] * 4), 1e-12);
  }
  EXPECT_EQ(r.stats.unwantedHoles, 0);
  // Counter-clockwise like the input: every quad's normal is +z.
  for (const auto& f : r.faces) {
    const auto &a = r.positions[f[0]], &b = r.positions[f[1]], &c = r.positions[f[2]];
    EXPECT_GT((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]), 0);
  }
}

TEST(QuadExtraction, GridAutomorphismsPerTriangleChangeNothing) {
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  auto reference = extractQuads(affineMap(mesh, 4.0, 0.0, {0, 0}));
  for (unsigned seed : {1u, 2u, 3u}) {
    ExtractionInput input = affineMap(mesh, 4.0, 0.0, {0, 0});
    scrambleCharts(input, seed);
    auto r = extractQuads(input);
    EXPECT_TRUE(r.clean()) << "seed " << seed;
    EXPECT_EQ(r.faces.size(), 16u);
    EXPECT_EQ(roundedPositions(r, 1e-9), roundedPositions(reference, 1e-9));
  }
}

TEST(QuadExtraction, GridPointsInsideTrianglesAndOnEdges) {
  // Rotated by 30 degrees and shifted: grid points fall inside triangles and on edges;
  // the boundary is not an iso-line, so quads stop short of it (and that is reported).
  TriMesh mesh = quadcage::test::makeGridPatch(16);
  auto r = extractQuads(affineMap(mesh, 6.0, M_PI / 6, {0.3, 0.1}));
  EXPECT_GT(r.stats.gridVerticesInFaces, 0);
  EXPECT_GT(r.faces.size(), 12u);
  for (const auto& f : r.faces) EXPECT_EQ(f.size(), 4u);
  EXPECT_GT(r.stats.failedAtBoundary, 0);
  EXPECT_GT(r.stats.abortedFaces, 0);  // the cut-off cells along the boundary
  EXPECT_EQ(r.stats.asymmetricTraces, 0);
  EXPECT_EQ(r.stats.rejectedFaces, 0);
  // Every quad is a unit square of the map: side 1/6 in 3D.
  for (const auto& f : r.faces)
    for (size_t k = 0; k < 4; ++k) {
      const auto &a = r.positions[f[k]], &b = r.positions[f[(k + 1) % 4]];
      EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), 1.0 / 6, 1e-9);
    }
}

TEST(QuadExtraction, FoldOverNoGridPointIsTracedThrough) {
  // The moved vertex's two inverted triangles cover no grid point: the iso-lines run
  // back and forth through the fold and the extraction is the 16 unit cells.
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  OpenMesh::VertexHandle moved;
  for (auto v : mesh.vertices())
    if (std::fabs(mesh.point(v)[0] - 0.5) < 1e-9 && std::fabs(mesh.point(v)[1] - 0.5) < 1e-9) moved = v;
  ASSERT_TRUE(moved.is_valid());
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {4 * p[0], 4 * p[1]};
    if (h.to() == moved) map.cornerUv[h.idx()] = {2.9, 2.2};  // beyond its neighbours: folds
  }
  MapQuality quality = measureMapQuality(mesh, map, {});
  ASSERT_GT(quality.flipped, 0);
  QuadExtractionStage stage = runQuadExtraction(mesh, map);
  EXPECT_TRUE(stage.report.clean());
  EXPECT_EQ(stage.report.stats.flippedTriangles, 2);
  EXPECT_TRUE(stage.report.defectTriangles.empty());
  MeshTopology topology = measureTopology(stage.quads);
  EXPECT_TRUE(topology.manifold);
  EXPECT_EQ(stage.quads.n_faces(), 16u);
  for (auto f : stage.quads.faces()) EXPECT_EQ(stage.quads.valence(f), 4u);
}

namespace {

// The 8 x 8 grid patch with uv = 4 (x, y) + offset, and the vertex at (0.5, 0.5) moved to
// `moved` in uv: beyond its neighbours, so that two of its triangles fold over.
ExtractionInput foldedGrid(std::array<double, 2> moved, std::array<double, 2> offset) {
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {4 * p[0] + offset[0], 4 * p[1] + offset[1]};
    if (std::fabs(p[0] - 0.5) < 1e-9 && std::fabs(p[1] - 0.5) < 1e-9) map.cornerUv[h.idx()] = {moved[0], moved[1]};
  }
  return makeExtractionInput(mesh, map);
}

// Euler characteristic, boundary loops, valences of the extracted polygons.
struct PolygonTopology {
  int chi = 0, boundaryLoops = 0, interiorIrregular = 0;
  bool manifoldEdges = true;
};
PolygonTopology polygonTopology(const extract::QuadExtractionResult& r) {
  PolygonTopology t;
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : r.faces)
    for (size_t k = 0; k < f.size(); ++k)
      if (++directed[{f[k], f[(k + 1) % f.size()]}] > 1) t.manifoldEdges = false;
  std::map<std::pair<int, int>, int> undirected;
  for (const auto& [e, c] : directed) undirected[{std::min(e.first, e.second), std::max(e.first, e.second)}] += c;
  std::map<int, int> boundaryNext, valence;
  for (const auto& [e, c] : undirected) {
    ++valence[e.first];
    ++valence[e.second];
  }
  for (const auto& [e, c] : directed)
    if (!directed.count({e.second, e.first})) boundaryNext[e.second] = e.first;  // boundary runs reversed
  std::set<int> seen;
  for (const auto& [v, w] : boundaryNext) {
    if (seen.count(v)) continue;
    ++t.boundaryLoops;
    for (int x = v; !seen.count(x); x = boundaryNext[x]) seen.insert(x);
  }
  for (const auto& [v, k] : valence)
    if (!seen.count(v) && k != 4) ++t.interiorIrregular;
  t.chi = static_cast<int>(r.positions.size()) - static_cast<int>(undirected.size()) + static_cast<int>(r.faces.size());
  return t;
}

}  // namespace

TEST(QuadExtraction, FoldPocketAroundAGridPointCollapsesToTheUnitCells) {
  // The moved vertex's two inverted triangles and one positive triangle of its fan lie over
  // the grid point (3, 2), which is also a mesh vertex: the surface carries (3, 2) three
  // times (+, -, +). The inverted pocket is bounded by fold edges on all sides, so from its
  // copy three of the four iso-segments go and return to the same positive copy (2-gons of
  // zero area), the fourth to the mesh vertex. Dropping one edge per 2-gon leaves both
  // copies with two edges on one iso-line; dissolving them gives back the 16 unit cells.
  // (The zero-length contraction, ZeroLengthEdges.h, off: this is the 2-gon mechanism;
  // on, the copies are merged instead, checked at the end.)
  extract::ExtractionOptions apart;
  apart.contractZeroLengthEdges = false;
  auto r = extractQuads(foldedGrid({3.4, 1.9}, {0, 0}), apart);
  EXPECT_EQ(r.stats.flippedTriangles, 2);
  EXPECT_EQ(r.stats.gridVerticesInFaces, 3);  // (2, 2) and the two copies of (3, 2)
  EXPECT_EQ(r.stats.failedTraces, 0);
  EXPECT_EQ(r.stats.removedDigons, 2);
  EXPECT_EQ(r.stats.dissolvedVertices, 2);
  EXPECT_TRUE(r.clean()) << r.stats.failedTraces << " failed, " << r.stats.abortedFaces << " aborted, "
                         << r.stats.rejectedFaces << " rejected, " << r.stats.nonQuads << " non-quads";
  EXPECT_EQ(r.positions.size(), 25u);
  EXPECT_EQ(r.faces.size(), 16u);
  for (const auto& f : r.faces) EXPECT_EQ(f.size(), 4u);
  PolygonTopology t = polygonTopology(r);
  EXPECT_TRUE(t.manifoldEdges);
  EXPECT_EQ(t.chi, 1);
  EXPECT_EQ(t.boundaryLoops, 1);
  EXPECT_EQ(t.interiorIrregular, 0);
  EXPECT_EQ(r.stats.unwantedHoles, 0);
  const auto merged = extractQuads(foldedGrid({3.4, 1.9}, {0, 0}));
  EXPECT_TRUE(merged.clean());
  EXPECT_EQ(merged.faces.size(), 16u);
  for (const auto& f : merged.faces) EXPECT_EQ(f.size(), 4u);
  PolygonTopology m = polygonTopology(merged);
  EXPECT_TRUE(m.manifoldEdges);
  EXPECT_EQ(m.chi, 1);
  EXPECT_EQ(m.boundaryLoops, 1);
}

TEST(QuadExtraction, PleatGivesThreeSheetsOfQuads) {
  // uv = 4 (x, y) + (-0.2, 0.1) with the vertex column x = 5/8 pushed from u = 2.3 to 3.4:
  // the strip between it and the column u = 2.8 is inverted, a pleat along v whose three
  // sheets all carry the grid line u = 3. QEx keeps the three copies (3a, 3b, 3c) and the
  // iso-lines u = const run back and forth through the pleat: the grid columns are
  // 0, 1, 2, 3a, 3b, 3c over the rows v = 1..4, so 24 vertices and 5 x 3 quads (the two
  // strips inside the pleat have zero parametric width). The boundary is no iso-line.
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {4 * p[0] - 0.2, 4 * p[1] + 0.1};
    if (std::fabs(p[0] - 0.625) < 1e-9) map.cornerUv[h.idx()][0] = 3.4;
  }
  // QEx's sheets: with the zero-length contraction (ZeroLengthEdges.h) off. On, the
  // zero-width strips' copies are merged (checked at the end).
  extract::ExtractionOptions apart;
  apart.contractZeroLengthEdges = false;
  auto r = extractQuads(makeExtractionInput(mesh, map), apart);
  EXPECT_EQ(r.stats.flippedTriangles, 16);
  EXPECT_EQ(r.stats.failedAtFold, 0);
  EXPECT_EQ(r.stats.failedAtDegeneracy, 0);
  EXPECT_EQ(r.stats.failedNoTarget, 0);
  EXPECT_EQ(r.stats.asymmetricTraces, 0);
  EXPECT_EQ(r.stats.rejectedFaces, 0);
  EXPECT_EQ(r.stats.nonQuads, 0);
  EXPECT_EQ(r.stats.gridVerticesInFaces + r.stats.gridVerticesOnEdges + r.stats.gridVerticesOnVertices, 24);
  EXPECT_EQ(r.positions.size(), 24u);
  EXPECT_EQ(r.faces.size(), 15u);
  PolygonTopology t = polygonTopology(r);
  EXPECT_TRUE(t.manifoldEdges);
  EXPECT_EQ(t.chi, 1);
  EXPECT_EQ(t.boundaryLoops, 1);
  EXPECT_EQ(t.interiorIrregular, 0);
  // The fold quads lie over the pleat: x between the pushed column and the next.
  int foldQuads = 0;
  for (const auto& f : r.faces) {
    bool inside = true;
    for (int v : f) inside = inside && r.positions[v][0] > 0.5 + 0.125 * 0.5 / 1.6 - 1e-9;
    foldQuads += inside;
  }
  EXPECT_EQ(foldQuads, 6);
  const auto merged = extractQuads(makeExtractionInput(mesh, map));
  for (const auto& f : merged.faces) EXPECT_EQ(f.size(), 4u);
  PolygonTopology m = polygonTopology(merged);
  EXPECT_TRUE(m.manifoldEdges);
  EXPECT_EQ(m.chi, 1);
  EXPECT_EQ(m.boundaryLoops, 1);
  EXPECT_EQ(merged.stats.rejectedFaces, 0);
  std::printf("[ info ] pleat, copies merged: %zu vertices, %zu quads, %d contracted\n", merged.positions.size(),
              merged.faces.size(), merged.stats.contractedZeroLengthEdges);
}

TEST(QuadExtraction, RepairUntanglesALocalFoldAndKeepsTheGrid) {
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {4 * p[0], 4 * p[1]};
    if (std::fabs(p[0] - 0.375) < 1e-9 && std::fabs(p[1] - 0.375) < 1e-9) map.cornerUv[h.idx()] = {2.3, 2.2};
  }
  ASSERT_GT(measureMapQuality(mesh, map, {}).flipped, 0);
  FoldoverRepairResult repair = repairFoldovers(mesh, map, {});
  EXPECT_GT(repair.flippedBefore, 0);
  EXPECT_EQ(repair.flippedAfter, 0);
  MapQuality after = measureMapQuality(mesh, map, {});
  EXPECT_EQ(after.flipped, 0);
  EXPECT_LE(after.seamlessResidual, 1e-12);
  // Grid points (multiples of 1/4 in 3D) are pinned: the extraction is the unit cells.
  QuadExtractionStage stage = runQuadExtraction(mesh, map);
  EXPECT_TRUE(stage.report.clean());
  EXPECT_EQ(stage.quads.n_faces(), 16u);
}

TEST(QuadExtraction, KernelMovesUntangleWithoutEverAddingAFlip) {
  // A vertex of the 8x8 patch (not a grid point) thrown across its neighbour: with no
  // Laplacian sweeps at all, moving vertices of flipped faces into their link's kernel
  // untangles it, and every face ends with a positive area.
  TriMesh mesh = quadcage::test::makeGridPatch(8);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {2.5 * p[0], 2.5 * p[1]};  // no vertex but the corner on a grid point
    if (std::fabs(p[0] - 0.5) < 1e-9 && std::fabs(p[1] - 0.5) < 1e-9) map.cornerUv[h.idx()] = {1.25 + 0.45, 1.25 + 0.1};
  }
  const int before = measureMapQuality(mesh, map, {}).flipped;
  ASSERT_GT(before, 0);
  FoldoverRepairOptions options;
  options.untangle = false;  // the kernel moves alone
  options.sweeps = 0;
  FoldoverRepairResult repair = repairFoldovers(mesh, map, {}, options);
  EXPECT_EQ(repair.flippedBefore, before);
  EXPECT_EQ(repair.flippedAfter, 0);
  EXPECT_GE(repair.kernelSweeps, 1);
  MapQuality after = measureMapQuality(mesh, map, {});
  EXPECT_EQ(after.flipped + after.degenerate, 0);
  for (auto f : mesh.faces()) EXPECT_GT(uvSignedArea(mesh, map, f), 0.0);
}

TEST(QuadExtraction, MalformedInputIsRejected) {
  TriMesh mesh = quadcage::test::makeGridPatch(2);
  ExtractionInput good = affineMap(mesh, 2.0, 0.0, {0, 0});
  ExtractionInput badIndex = good;
  badIndex.triangles[0][1] = 1000;
  EXPECT_THROW(extractQuads(badIndex), std::invalid_argument);
  ExtractionInput nonFinite = good;
  nonFinite.cornerUv[1][2][0] = std::nan("");
  EXPECT_THROW(extractQuads(nonFinite), std::invalid_argument);
  ExtractionInput sizes = good;
  sizes.cornerUv.pop_back();
  EXPECT_THROW(extractQuads(sizes), std::invalid_argument);
  ExtractionInput twice = good;
  twice.triangles.push_back(twice.triangles[0]);
  twice.cornerUv.push_back(twice.cornerUv[0]);
  EXPECT_THROW(extractQuads(twice), std::invalid_argument);
  EXPECT_NO_THROW(extractQuads(good));
}

namespace {

struct RemeshRun {
  TriMesh mesh;
  FieldStage field;
  MapStage map;
  QuadExtractionStage quads;
  QuadMeshQuality quality;
};

RemeshRun remesh(const std::string& file, int faces, bool features = false,
                 SeparationSchedule schedule = MiqOptions{}.separationSchedule, bool untangle = true) {
  RemeshRun run;
  run.mesh = loadTriMesh(quadcage::test::samplePath(file)).mesh;
  FieldStageOptions fieldOptions;
  fieldOptions.constraints.alignToFeatures = true;
  run.field = runFieldStage(run.mesh, fieldOptions);
  MiqOptions miq;
  miq.targetFaces = faces;
  miq.separationSchedule = schedule;
  FoldoverRepairOptions repair;
  repair.untangle = untangle;
  run.map = runMapStage(run.mesh, run.field, miq, features, repair);
  run.quads = runQuadExtraction(run.mesh, run.map.miq.map);
  run.quality = measureQuadMeshQuality(run.quads.quads, &run.mesh, {});
  return run;
}

// Pure quads, manifold, same genus and boundary loops, face count near the request, and
// every irregular vertex exactly at a field singularity with valence 4 - 4I.
void expectCleanCage(const RemeshRun& run, int faces, const std::string& what) {
  const auto& q = run.quality;
  EXPECT_TRUE(run.quads.report.clean()) << what;
  EXPECT_EQ(q.nonQuads, 0) << what;
  EXPECT_TRUE(q.topology.manifold) << what;
  EXPECT_EQ(q.topology.genus, q.referenceTopology.genus) << what;
  EXPECT_EQ(q.topology.boundaryLoops, q.referenceTopology.boundaryLoops) << what;
  EXPECT_NEAR(q.topology.faces, faces, 0.15 * faces) << what;
  EXPECT_EQ(q.nearDegenerateQuads, 0) << what;
  std::map<int, int> singularIndex;
  for (const auto& s : run.field.field.indices.singularities)
    if (!s.boundary) singularIndex[s.vertex] = s.index4;
  int irregularAtSingularities = 0;
  const auto& report = run.quads.report;
  for (auto v : run.quads.quads.vertices()) {
    if (run.quads.quads.is_boundary(v)) continue;
    const int valence = static_cast<int>(run.quads.quads.valence(v));
    const bool atVertex = report.vertexKind[v.idx()] == extract::GridVertexKind::Vertex;
    auto it = atVertex ? singularIndex.find(report.vertexElement[v.idx()]) : singularIndex.end();
    if (it != singularIndex.end()) {
      EXPECT_EQ(valence, 4 - it->second) << what << ": singular vertex " << it->first;
      ++irregularAtSingularities;
    } else {
      EXPECT_EQ(valence, 4) << what << ": irregular vertex away from the singularities";
    }
  }
  EXPECT_EQ(irregularAtSingularities, static_cast<int>(singularIndex.size())) << what;
}

}  // namespace

// Hausdorff distance at about 500 quads. Below 1% of the diagonal only for the torus: a
// uniform grid of 500 quads is about 6% of the diagonal wide, and a flat quad across a
// part whose curvature radius is about 5% of the diagonal (kitten's ears and paws,
// fandisk's fillets and creases, bob's horns) is 1.5-2.5% off the surface at its centre.
// 1% there needs adaptive quad sizes, which a single-h MIQ map does not give. These are
// the samples that cannot, with their bound (measured: bob 1.58%, kitten 2.15%, fandisk
// 2.46%); at 3000 quads all are below 1% (below).
const std::map<std::string, double> kHausdorffBoundAt500 = {
    {"torus.obj", 0.01}, {"bob_small.obj", 0.02}, {"kitten.obj", 0.025}, {"fandisk.obj", 0.03}};

TEST(Remesh, FlipFreeSamplesGiveCleanCagesAt500And3000Quads) {
  for (const char* file : {"bob_small.obj", "torus.obj", "kitten.obj", "fandisk.obj"})
    for (int faces : {500, 3000}) {
      RemeshRun run = remesh(file, faces);
      ASSERT_EQ(run.map.miq.flipped, 0) << file;
      expectCleanCage(run, faces, std::string(file) + " @" + std::to_string(faces));
      if (faces == 3000) EXPECT_LT(run.quality.hausdorff, 0.01) << file;
      if (faces == 500) EXPECT_LT(run.quality.hausdorff, kHausdorffBoundAt500.at(file)) << file;
    }
}

TEST(Remesh, SpotAndFertilityAt3000Quads) {
  for (const char* file : {"spot.obj", "fertility.obj"}) {
    RemeshRun run = remesh(file, 3000);
    ASSERT_EQ(run.map.miq.flipped, 0) << file;
    expectCleanCage(run, 3000, file);
    EXPECT_LT(run.quality.hausdorff, 0.01) << file;
  }
}

TEST(Remesh, FoldedMapsGiveManifoldQuadsAndReportTheRest) {
  // At 500 quads spot's 50 singularities are closer than the grid spacing allows and the
  // map keeps folds. The extractor traces through them (no trace stops at a fold, no face
  // walk aborts); the cycles left next to the cones the fold winds around (spurs,
  // pentagons) are made quads, so it is pure-quad and closed, and says where it repaired.
  // (Before the fold handling: 15 traces stopped at folds, 22 faces aborted, 4 holes;
  // before the cycle repair: 2 non-quads and 2 holes.)
  // The input must fold: the schedule pinned to PerPass, whose map of this sample does
  // (InStiffening's, the default, does not since commit "SeparationSchedule::InStiffening").
  // Without the Newton untangler (param/MapUntangler.h), which unfolds this map.
  RemeshRun run = remesh("spot.obj", 500, false, SeparationSchedule::PerPass, false);
  const auto& report = run.quads.report;
  ASSERT_GT(run.map.miq.flipped, 0);
  EXPECT_TRUE(run.quality.topology.manifold);
  EXPECT_EQ(report.stats.failedAtFold, 0);
  EXPECT_EQ(report.stats.failedTraces, 0);
  EXPECT_EQ(report.stats.abortedFaces, 0);
  EXPECT_EQ(report.stats.nonQuads, 0);
  EXPECT_EQ(report.stats.unwantedHoles, 0);
  EXPECT_EQ(run.quality.topology.boundaryLoops, 0);
  EXPECT_FALSE(report.repairedTriangles.empty());
  EXPECT_EQ(report.clean(), report.defectTriangles.empty());
  std::printf("[ known ] spot @500: %d flipped triangles, %d non-quads, %d rejected faces, %d holes\n",
              run.map.miq.flipped, report.stats.nonQuads, report.stats.rejectedFaces, report.stats.unwantedHoles);
}

TEST(QuadExtraction, CubeCornersAreValenceThreeThroughEverySector) {
  // Surface of [-1,1]^3 with one axis-aligned chart per side: transitions are quarter
  // turns, the 8 corners singular (holonomy a quarter turn). Grid lines reach each corner
  // along the cube's edges, including the edge that closes its fan (the holonomy step).
  const int n = 3;
  TriMesh mesh = quadcage::test::makeCubeSurface(n, false);
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto f : mesh.faces()) {
    Vec3 normal = mesh.calc_face_normal(f);
    int axis = 0;
    for (int k = 1; k < 3; ++k)
      if (std::fabs(normal[k]) > std::fabs(normal[axis])) axis = k;
    Vec3 N(0, 0, 0);
    N[axis] = normal[axis] > 0 ? 1 : -1;
    Vec3 t1(0, 0, 0);
    t1[(axis + 1) % 3] = 1;
    Vec3 t2 = N % t1;  // t1 x t2 = N: counter-clockwise seen from outside
    for (auto h : f.halfedges()) {
      const Vec3& p = mesh.point(h.to());
      map.cornerUv[h.idx()] = {n * dot(p, t1), n * dot(p, t2)};
    }
  }
  QuadExtractionStage stage = runQuadExtraction(mesh, map);
  EXPECT_TRUE(stage.report.clean());
  EXPECT_EQ(stage.report.stats.singularVertices, 8);
  EXPECT_EQ(stage.quads.n_faces(), static_cast<size_t>(6 * (2 * n) * (2 * n)));
  int valence3 = 0;
  for (auto v : stage.quads.vertices()) {
    if (stage.quads.valence(v) == 3) ++valence3;
    else EXPECT_EQ(stage.quads.valence(v), 4u);
  }
  EXPECT_EQ(valence3, 8);
  EXPECT_TRUE(measureTopology(stage.quads).manifold);
  EXPECT_EQ(measureTopology(stage.quads).genus, 0);
}

TEST(QuadExtraction, BowTieVerticesAreSplitIntoOnePerFan) {
  // Two quads touching at vertex 0 only, and a strip of two quads sharing an edge.
  std::vector<std::vector<int>> faces = {{0, 1, 2, 3}, {0, 4, 5, 6}, {7, 8, 9, 10}, {8, 11, 12, 9}};
  std::vector<int> copies = extract::splitNonManifoldVertices(faces, 13);
  ASSERT_EQ(copies.size(), 1u);
  EXPECT_EQ(copies[0], 0);
  EXPECT_NE(faces[0][0], faces[1][0]);
  EXPECT_TRUE(faces[0][0] == 13 || faces[1][0] == 13);
  EXPECT_EQ(faces[2], (std::vector<int>{7, 8, 9, 10}));
  EXPECT_EQ(faces[3], (std::vector<int>{8, 11, 12, 9}));
}

TEST(Remesh, FandiskFeatureEdgesBecomeEdgeLoops) {
  RemeshRun run = remesh("fandisk.obj", 3000, true);
  const auto& featureEdge = run.field.constraints.featureEdge;
  int features = 0;
  for (auto e : run.mesh.edges()) {
    if (!featureEdge[e.idx()]) continue;
    ++features;
    // In either adjacent face, one coordinate is the same integer at both endpoints.
    for (auto h : {e.h0(), e.h1()}) {
      if (h.is_boundary()) continue;
      const Uv& a = run.map.miq.map.cornerUv[h.prev().idx()];
      const Uv& b = run.map.miq.map.cornerUv[h.idx()];
      const bool onU = a[0] == b[0] && a[0] == std::round(a[0]);
      const bool onV = a[1] == b[1] && a[1] == std::round(a[1]);
      EXPECT_TRUE(onU || onV) << "feature edge " << e.idx() << " is not on an iso-line";
    }
  }
  EXPECT_GT(features, 100);
  EXPECT_TRUE(run.quality.topology.manifold);
  EXPECT_EQ(run.quality.topology.genus, 0);
  EXPECT_NEAR(run.quality.topology.faces, 3000, 450);
  // Known limitation: the iso-line constraints pin the vertices at feature corners, and
  // the map keeps a few folds there (untangling may only slide vertices along the lines).
  EXPECT_LE(run.map.miq.flipped, 15);
  EXPECT_LE(run.quality.nonQuads, 8);
  std::printf("[ known ] fandisk --features @3000: %d flipped, %d non-quads, %d holes\n", run.map.miq.flipped,
              run.quality.nonQuads, run.quads.report.stats.unwantedHoles);
}
