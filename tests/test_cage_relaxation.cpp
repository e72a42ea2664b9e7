// Relaxation of near-degenerate quads (session/CageRelaxation.h). What must hold: a
// hand-made near-degenerate quad gets fixed with its vertices on the surface; a cage
// without such quads is left bit for bit; boundary vertices slide along the boundary
// and feature vertices along their feature line (polyline corners stay); the result does
// not depend on how the cage is numbered, so a stitched cage relaxes exactly like the
// global extraction of the same map; the session's quad mesh is the relaxed one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <thread>
#include <tuple>

#include "TestPaths.h"
#include "bake/SharedSurfaceProjector.h"
#include "bake/SurfaceProjector.h"
#include "local/LocalRemesh.h"
#include "mesh/MeshIO.h"
#include "quality/QuadMeshQuality.h"
#include "session/BrushPreview.h"
#include "session/CageRelaxation.h"
#include "session/CageStitching.h"
#include "session/QuadExtractionStage.h"

using namespace quadcage;

namespace {

// n x n unit squares on [0, n]^2 (two triangles each), lifted by `height`; the cage is
// the n x n quads on the same grid, each vertex keyed to its mesh vertex.
struct GridCase {
  TriMesh surface;
  PolyMesh quads;
  std::vector<CageVertexKey> keys;
  std::vector<char> onBoundary;
  int n = 4;
  int at(int i, int j) const { return j * (n + 1) + i; }
};

template <class Height>
GridCase gridCase(int n, Height height) {
  GridCase g;
  g.n = n;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Vec3 p(i, j, height(double(i), double(j)));
      g.surface.add_vertex(p);
      g.quads.add_vertex(p);
      g.keys.push_back({extract::GridVertexKind::Vertex, g.at(i, j), i, j});
      g.onBoundary.push_back(i == 0 || j == 0 || i == n || j == n);
    }
  auto tv = [&](int i, int j) { return g.surface.vertex_handle(static_cast<unsigned>(g.at(i, j))); };
  auto qv = [&](int i, int j) { return g.quads.vertex_handle(static_cast<unsigned>(g.at(i, j))); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      g.surface.add_face(tv(i, j), tv(i + 1, j), tv(i + 1, j + 1));
      g.surface.add_face(tv(i, j), tv(i + 1, j + 1), tv(i, j + 1));
      g.quads.add_face(std::vector<PolyMesh::VertexHandle>{qv(i, j), qv(i + 1, j), qv(i + 1, j + 1), qv(i, j + 1)});
    }
  return g;
}
GridCase flatGrid(int n) {
  return gridCase(n, [](double, double) { return 0.0; });
}

void place(GridCase& g, int i, int j, const Vec3& p) { g.quads.set_point(g.quads.vertex_handle(g.at(i, j)), p); }
Vec3 pointAt(const GridCase& g, int i, int j) { return g.quads.point(g.quads.vertex_handle(g.at(i, j))); }

int nearDegenerate(const PolyMesh& quads) {
  QuadMeshQualityOptions o;
  o.measureDistance = false;
  return measureQuadMeshQuality(quads, nullptr, o).nearDegenerateQuads;
}

double largestDistance(const PolyMesh& quads, const TriMesh& surface) {
  SurfaceProjector projector(surface);
  double d = 0;
  for (auto v : quads.vertices()) d = std::max(d, std::sqrt(projector.closest(quads.point(v)).squaredDistance));
  return d;
}

bool samePositions(const PolyMesh& a, const PolyMesh& b) {
  if (a.n_vertices() != b.n_vertices()) return false;
  for (auto v : a.vertices())
    if (std::memcmp(&a.point(v), &b.point(b.vertex_handle(v.idx())), sizeof(Vec3)) != 0) return false;
  return true;
}

QuadExtractionStage sampleCage(const char* name, int faces, TriMesh& mesh, IntegerGridMap& map) {
  mesh = loadTriMesh(quadcage::test::samplePath(name)).mesh;
  FieldStage stage = runFieldStage(mesh, {});
  MiqOptions miq;
  miq.targetFaces = faces;
  map = runMapStage(mesh, stage, miq, false).miq.map;
  return runQuadExtraction(mesh, map);
}

// Positions by key (the relaxation's identity of a vertex).
using KeyTuple = std::tuple<int, int, long long, long long>;
KeyTuple tupleOf(const CageVertexKey& k) { return {static_cast<int>(k.kind), k.element, k.u, k.v}; }
std::map<KeyTuple, Vec3> positionsByKey(const PolyMesh& quads, const std::vector<CageVertexKey>& keys) {
  std::map<KeyTuple, Vec3> byKey;
  for (auto v : quads.vertices()) byKey[tupleOf(keys[v.idx()])] = quads.point(v);
  return byKey;
}

}  // namespace

TEST(CageRelaxation, HandMadeNearDegenerateQuadIsFixedOnTheSurface) {
  // A bump, so that the tangential moves have to be projected back.
  GridCase g = gridCase(4, [](double x, double y) { return 0.3 * std::exp(-((x - 2) * (x - 2) + (y - 2) * (y - 2))); });
  const Vec3 grid = pointAt(g, 2, 2);
  place(g, 2, 2, Vec3(2.95, 2.95, g.surface.point(g.surface.vertex_handle(g.at(3, 3)))[2]));
  const int before = nearDegenerate(g.quads);
  ASSERT_GT(before, 0);
  const Vec3 moved = pointAt(g, 2, 2);
  const CageRelaxationResult r = relaxCage(g.surface, g.quads, g.keys, g.onBoundary, {});
  EXPECT_TRUE(r.ran);
  EXPECT_EQ(r.nearDegenerateBefore, before);
  EXPECT_EQ(r.nearDegenerateAfter, 0);
  EXPECT_EQ(nearDegenerate(g.quads), 0);
  EXPECT_LT((pointAt(g, 2, 2) - grid).norm(), (moved - grid).norm());
  EXPECT_LT(largestDistance(g.quads, g.surface), 1e-9);  // every vertex on the surface
  EXPECT_LE(r.largestDeviationAfter, r.largestDeviationBefore + 1e-12);
  // The result lists exactly the moved vertices, with where they were.
  ASSERT_EQ(r.movedVertices.size(), r.gridPositions.size());
  EXPECT_TRUE(std::is_sorted(r.movedVertices.begin(), r.movedVertices.end()));
  for (size_t k = 0; k < r.movedVertices.size(); ++k)
    if (r.movedVertices[k] == g.at(2, 2)) EXPECT_EQ(r.gridPositions[k][0], moved[0]);
  PolyMesh restored = g.quads;
  restoreGridPositions(restored, r);
  EXPECT_EQ(restored.point(restored.vertex_handle(g.at(2, 2))), moved);
}

TEST(CageRelaxation, CleanCageIsLeftBitForBit) {
  GridCase g = flatGrid(4);
  place(g, 2, 2, Vec3(2.3, 1.8, 0));  // uneven but far from degenerate
  const PolyMesh before = g.quads;
  const CageRelaxationResult r = relaxCage(g.surface, g.quads, g.keys, g.onBoundary, {});
  EXPECT_FALSE(r.ran);
  EXPECT_TRUE(r.movedVertices.empty());
  EXPECT_TRUE(samePositions(before, g.quads));
  // And a real extraction without near-degenerate quads.
  TriMesh mesh;
  IntegerGridMap map;
  QuadExtractionStage stage = sampleCage("spot.obj", 1200, mesh, map);
  ASSERT_EQ(nearDegenerate(stage.quads), 0);
  const PolyMesh extracted = stage.quads;
  EXPECT_FALSE(relaxQuadExtraction(mesh, stage, {}).ran);
  EXPECT_TRUE(samePositions(extracted, stage.quads));
}

TEST(CageRelaxation, SharedProjectorIsBuiltOnlyWhenNeededAndGivesTheSameCage) {
  auto bump = [](double x, double y) { return 0.3 * std::exp(-((x - 2) * (x - 2) + (y - 2) * (y - 2))); };
  // A clean cage never builds it.
  GridCase clean = gridCase(4, bump);
  SharedSurfaceProjector shared;
  CageRelaxationOptions withShared;
  withShared.projector = &shared;
  EXPECT_FALSE(relaxCage(clean.surface, clean.quads, clean.keys, clean.onBoundary, withShared).ran);
  EXPECT_FALSE(shared.built());
  // A near-degenerate one relaxes to the same positions, bit for bit, with or without it.
  GridCase own = gridCase(4, bump);
  place(own, 2, 2, Vec3(2.95, 2.95, own.surface.point(own.surface.vertex_handle(own.at(3, 3)))[2]));
  GridCase reused = own;
  const CageRelaxationResult a = relaxCage(own.surface, own.quads, own.keys, own.onBoundary, {});
  const CageRelaxationResult b = relaxCage(reused.surface, reused.quads, reused.keys, reused.onBoundary, withShared);
  ASSERT_TRUE(a.ran);
  EXPECT_TRUE(shared.built());
  EXPECT_GT(a.acceptedMoves, 0);
  EXPECT_EQ(a.acceptedMoves, b.acceptedMoves);
  EXPECT_EQ(a.movedVertices, b.movedVertices);
  EXPECT_TRUE(samePositions(own.quads, reused.quads));
}

TEST(SharedSurfaceProjector, CopiesShareOneProjectorBuiltOnceAcrossThreads) {
  const GridCase g = flatGrid(3);
  SharedSurfaceProjector shared;
  const SharedSurfaceProjector copy = shared;
  std::vector<const SurfaceProjector*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (size_t k = 0; k < seen.size(); ++k)
    threads.emplace_back([&, k] { seen[k] = &(k % 2 ? copy : shared).of(g.surface); });
  for (auto& t : threads) t.join();
  for (const SurfaceProjector* p : seen) EXPECT_EQ(p, seen[0]);
  EXPECT_TRUE(copy.built());
  const ClosestPoint c = shared.of(g.surface).closest(Vec3(1.25, 1.5, 2));
  EXPECT_NEAR(c.squaredDistance, 4, 1e-12);
  // A new holder is a new projector.
  EXPECT_NE(&SharedSurfaceProjector().of(g.surface), seen[0]);
}

TEST(CageRelaxation, OffLeavesNearDegenerateQuads) {
  GridCase g = flatGrid(4);
  place(g, 2, 2, Vec3(2.95, 2.95, 0));
  const PolyMesh before = g.quads;
  CageRelaxationOptions off;
  off.enabled = false;
  EXPECT_FALSE(relaxCage(g.surface, g.quads, g.keys, g.onBoundary, off).ran);
  EXPECT_TRUE(samePositions(before, g.quads));
}

TEST(CageRelaxation, BoundaryVerticesSlideAlongTheBoundaryCornersStay) {
  GridCase g = flatGrid(4);
  place(g, 2, 0, Vec3(2.9, 0, 0));  // pushed along the boundary: 46 degree corners beside it
  place(g, 4, 0, Vec3(4, 0, 0));
  CageRelaxationOptions o;
  o.degenerateAngle = 50;  // makes those quads the relaxation's business
  o.fineAngle = 60;
  const CageRelaxationResult r = relaxCage(g.surface, g.quads, g.keys, g.onBoundary, o);
  ASSERT_TRUE(r.ran);
  EXPECT_GT(r.slidingVertices, 0);
  const Vec3 slid = pointAt(g, 2, 0);
  EXPECT_LT(std::fabs(slid[0] - 2), 0.9) << "the boundary vertex did not slide back";
  for (auto v : g.quads.vertices()) {
    if (!g.onBoundary[v.idx()]) continue;
    const Vec3& p = g.quads.point(v);
    // Exactly on one of the four sides (a closest point on a boundary segment).
    const bool onSide = p[0] == 0 || p[1] == 0 || p[0] == 4 || p[1] == 4;
    EXPECT_TRUE(onSide) << "boundary vertex " << v.idx() << " left the boundary: " << p;
    EXPECT_EQ(p[2], 0);
  }
  for (auto [i, j] : {std::pair{0, 0}, std::pair{4, 0}, std::pair{4, 4}, std::pair{0, 4}})
    EXPECT_EQ(pointAt(g, i, j), Vec3(i, j, 0)) << "a boundary corner moved";
}

TEST(CageRelaxation, FeatureVerticesStayOnTheirFeatureLine) {
  // A roof with its ridge along x = 2 (a sharp feature, marked as feature edges).
  GridCase g = gridCase(4, [](double x, double) { return 1 - 0.8 * std::fabs(x - 2); });
  std::vector<char> feature(g.surface.n_edges(), 0);
  for (auto e : g.surface.edges())
    if (g.surface.point(e.v0())[0] == 2 && g.surface.point(e.v1())[0] == 2) feature[e.idx()] = 1;
  place(g, 2, 2, Vec3(2, 2.9, 1));    // along the ridge
  place(g, 1, 2, Vec3(1.9, 2.9, 1 - 0.8 * 0.1));  // and its neighbour off it
  ASSERT_GT(nearDegenerate(g.quads), 0);
  CageRelaxationOptions o;
  o.featureEdges = feature;
  {
    GridCase plain = g;  // the default thresholds fix the 10-degree quads
    const CageRelaxationResult r = relaxCage(plain.surface, plain.quads, plain.keys, plain.onBoundary, o);
    EXPECT_EQ(r.nearDegenerateAfter, 0);
    for (int j = 0; j <= 4; ++j) EXPECT_EQ(pointAt(plain, 2, j)[0], 2) << "ridge vertex " << j << " left the ridge";
  }
  o.degenerateAngle = 50;  // the quads beside the pushed ridge vertex too (46 degrees)
  o.fineAngle = 60;
  const CageRelaxationResult r = relaxCage(g.surface, g.quads, g.keys, g.onBoundary, o);
  ASSERT_TRUE(r.ran);
  EXPECT_GT(r.acceptedMoves, 0);
  EXPECT_GT(r.slidingVertices, 0);
  EXPECT_LT(r.nearDegenerateAfter, r.nearDegenerateBefore);
  for (int j = 0; j <= 4; ++j) {
    const Vec3 p = pointAt(g, 2, j);
    EXPECT_EQ(p[0], 2) << "ridge vertex " << j << " left the ridge";
    EXPECT_EQ(p[2], 1) << "ridge vertex " << j;
  }
  EXPECT_LT(pointAt(g, 2, 2)[1], 2.9);
  EXPECT_LT(largestDistance(g.quads, g.surface), 1e-9);
  // Relaxing the relaxed cage again finds nothing to do.
  const PolyMesh relaxed = g.quads;
  EXPECT_FALSE(relaxCage(g.surface, g.quads, g.keys, g.onBoundary, o).ran);
  EXPECT_TRUE(samePositions(relaxed, g.quads));
}

TEST(CageRelaxation, ResultDoesNotDependOnTheNumbering) {
  TriMesh mesh;
  IntegerGridMap map;
  QuadExtractionStage stage = sampleCage("spot.obj", 1200, mesh, map);
  const std::vector<CageVertexKey> keys = extractionKeys(stage.report);
  CageRelaxationOptions o;
  o.degenerateAngle = 45;  // many active quads
  o.fineAngle = 60;
  PolyMesh a = stage.quads;
  const CageRelaxationResult ra = relaxCage(mesh, a, keys, stage.report.vertexOnInputBoundary, o);
  ASSERT_TRUE(ra.ran);
  ASSERT_GT(ra.acceptedMoves, 10);
  EXPECT_LT(ra.nearDegenerateAfter, ra.nearDegenerateBefore);
  // The same cage with shuffled vertices, shuffled faces and rotated face corners.
  const int nv = static_cast<int>(stage.quads.n_vertices());
  std::vector<int> perm(nv);
  for (int v = 0; v < nv; ++v) perm[v] = v;
  std::mt19937 random(3);
  std::shuffle(perm.begin(), perm.end(), random);  // new id k holds old vertex perm[k]
  std::vector<int> newId(nv);
  PolyMesh b;
  std::vector<CageVertexKey> keysB(nv);
  std::vector<char> boundaryB(nv);
  for (int k = 0; k < nv; ++k) {
    newId[perm[k]] = k;
    b.add_vertex(stage.quads.point(stage.quads.vertex_handle(perm[k])));
    keysB[k] = keys[perm[k]];
    boundaryB[k] = stage.report.vertexOnInputBoundary[perm[k]];
  }
  std::vector<std::vector<int>> faces;
  for (auto f : stage.quads.faces()) {
    std::vector<int> c;
    for (auto v : f.vertices()) c.push_back(newId[v.idx()]);
    std::rotate(c.begin(), c.begin() + (f.idx() % 4) % c.size(), c.end());
    faces.push_back(c);
  }
  std::shuffle(faces.begin(), faces.end(), random);
  for (const auto& c : faces) {
    std::vector<PolyMesh::VertexHandle> h;
    for (int v : c) h.push_back(b.vertex_handle(v));
    ASSERT_TRUE(b.add_face(h).is_valid());
  }
  const CageRelaxationResult rb = relaxCage(mesh, b, keysB, boundaryB, o);
  EXPECT_EQ(rb.acceptedMoves, ra.acceptedMoves);
  EXPECT_EQ(rb.nearDegenerateAfter, ra.nearDegenerateAfter);
  EXPECT_EQ(rb.movedVertices.size(), ra.movedVertices.size());
  const auto pa = positionsByKey(a, keys), pb = positionsByKey(b, keysB);
  int different = 0;
  for (const auto& [k, p] : pa) different += std::memcmp(&p, &pb.at(k), sizeof(Vec3)) != 0;
  EXPECT_EQ(different, 0) << "relaxed positions differ bitwise between numberings";
}

TEST(CageRelaxation, StitchedCageRelaxesAsTheGlobalExtraction) {
  TriMesh mesh;
  IntegerGridMap map;
  FieldStage field;
  {
    mesh = loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh;
    field = runFieldStage(mesh, {});
  }
  MiqOptions miq;
  miq.targetFaces = 1200;
  MapStage mapStage = runMapStage(mesh, field, miq, false);
  LocalState state = makeLocalState(field, mapStage);
  QuadExtractionStage quads = runQuadExtraction(mesh, state.map);
  state.nonQuadFaces = quads.report.stats.nonQuads;
  state.extractionClean = quads.report.clean();
  CageRelaxationOptions o;
  o.degenerateAngle = 45;  // many active quads, also across the patch border
  o.fineAngle = 60;
  // A relaxed stage gives the stitchable cage its grid points back.
  relaxQuadExtraction(mesh, quads, o);
  ASSERT_FALSE(quads.relaxation.movedVertices.empty());
  StitchableCage cage = makeStitchableCage(mesh, state.map, quads);
  const QuadExtractionStage raw = runQuadExtraction(mesh, state.map);
  ASSERT_EQ(cage.position.size(), raw.quads.n_vertices());
  for (auto v : raw.quads.vertices()) {
    const Vec3& p = raw.quads.point(v);
    ASSERT_EQ(cage.position[v.idx()], (std::array<double, 3>{p[0], p[1], p[2]})) << "vertex " << v.idx();
  }
  int stitched = 0;
  std::mt19937 random(5);
  for (int op = 0; op < 3; ++op) {
    LocalRemeshOptions lo;
    const int center = std::uniform_int_distribution<int>(0, static_cast<int>(mesh.n_faces()) - 1)(random);
    lo.innerFaces = growFaces(mesh, {center}, 6);
    for (int f : growFaces(mesh, {center}, 2)) lo.directions.push_back({f, state.field.theta[f] + 0.4, ConstraintSource::User});
    lo.param.miq = miq;
    lo.cage = &cage;
    LocalState next = state;
    LocalRemeshResult r = localRemesh(mesh, field.geometry, next, lo);
    if (!r.success) continue;
    stitched += !r.cagePatch.global;
    applyCagePatch(mesh, next.map, r.cagePatch, cage);
    QuadExtractionStage global = runQuadExtraction(mesh, next.map);
    relaxQuadExtraction(mesh, global, o);
    CageRelaxationResult rs;
    const PolyMesh relaxedStitch = relaxedCagePolyMesh(mesh, cage, o, &rs);
    EXPECT_EQ(rs.acceptedMoves, global.relaxation.acceptedMoves) << "op " << op;
    std::vector<CageVertexKey> stitchKeys;
    for (size_t v = 0; v < cage.key.size(); ++v)
      if (cage.alive[v]) stitchKeys.push_back(cage.key[v]);
    const auto ps = positionsByKey(relaxedStitch, stitchKeys);
    const auto pg = positionsByKey(global.quads, extractionKeys(global.report));
    ASSERT_EQ(ps.size(), pg.size()) << "op " << op;
    double scale = 1;
    for (const auto& [k, p] : pg) scale = std::max({scale, std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])});
    int far = 0;
    for (const auto& [k, p] : ps) {
      auto it = pg.find(k);
      ASSERT_NE(it, pg.end()) << "op " << op << ": a stitched vertex the global extraction does not have";
      far += (it->second - p).norm() > 1e-12 * scale;
    }
    EXPECT_EQ(far, 0) << "op " << op << ": relaxed stitched vertices away from the relaxed global ones";
    state = std::move(next);
  }
  EXPECT_GT(stitched, 0) << "no operation was stitched";
}

TEST(CageRelaxation, SessionQuadsAreTheRelaxedCage) {
  SessionSettings settings;
  settings.targetFaces = 1500;
  Session s = createSession(loadTriMesh(quadcage::test::samplePath("kitten.obj")).mesh, settings);
  ASSERT_TRUE(s.cage.valid());
  // The session's quads are its cage (grid points) relaxed, and the cage kept its grid points.
  PolyMesh expected = relaxedCagePolyMesh(s.mesh, s.cage, sessionRelaxationOptions(s));
  EXPECT_TRUE(samePositions(expected, s.quads));
  const QuadExtractionStage raw = runQuadExtraction(s.mesh, s.state.map);
  for (auto v : raw.quads.vertices()) {
    const Vec3& p = raw.quads.point(v);
    ASSERT_EQ(s.cage.position[v.idx()], (std::array<double, 3>{p[0], p[1], p[2]}));
  }
  settings.relaxCage = false;
  Session off = createSession(loadTriMesh(quadcage::test::samplePath("kitten.obj")).mesh, settings);
  EXPECT_TRUE(samePositions(off.quads, raw.quads));
  EXPECT_LE(nearDegenerate(s.quads), nearDegenerate(off.quads));
}
