// Local re-extraction and stitching (session/CageStitching.h). What must hold: after a
// local operation the stitched cage is exactly the cage a global extraction of the new
// map gives (the same quads: vertex positions to round-off, the same connectivity, the
// same defect accounting), the old quads outside the patch are kept as they were, and
// the forced global fallback gives the same. Several samples and regions: random
// disks, a region at a singularity, a region touching the mesh boundary, and chains of
// operations (each stitch builds on the last).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <map>
#include <random>
#include <set>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "local/LocalRemesh.h"
#include "mesh/MeshIO.h"
#include "session/CageStitching.h"

using namespace quadcage;

namespace {

struct Fixture {
  TriMesh mesh;
  FieldStage stage;
  MiqOptions miq;
  LocalState state;
  StitchableCage cage;
};

Fixture setup(TriMesh mesh, int targetFaces, SeparationSchedule schedule = MiqOptions{}.separationSchedule,
              bool untangle = true, MapSizeOptions size = {}) {
  Fixture s;
  s.mesh = std::move(mesh);
  s.stage = runFieldStage(s.mesh, {});
  s.miq.targetFaces = targetFaces;
  s.miq.separationSchedule = schedule;
  FoldoverRepairOptions repair;
  repair.untangle = untangle;
  MapStage map = runMapStage(s.mesh, s.stage, s.miq, false, repair, size);
  s.state = makeLocalState(s.stage, map);
  QuadExtractionStage quads = runQuadExtraction(s.mesh, s.state.map);
  s.state.nonQuadFaces = quads.report.stats.nonQuads;
  s.state.extractionClean = quads.report.clean();
  s.cage = makeStitchableCage(s.mesh, s.state.map, quads);
  return s;
}
Fixture setup(const char* name, int targetFaces, SeparationSchedule schedule = MiqOptions{}.separationSchedule,
              bool untangle = true, MapSizeOptions size = {}) {
  return setup(loadTriMesh(quadcage::test::samplePath(name)).mesh, targetFaces, schedule, untangle, size);
}

double scaleOf(const PolyMesh& m) {
  double extent = 0;
  for (auto v : m.vertices())
    for (int c = 0; c < 3; ++c) extent = std::max(extent, std::fabs(m.point(v)[c]));
  return std::max(extent, 1.0);
}

// The two quad meshes hold the same faces: every vertex of `a` has one of `b` at the
// same position (1e-12 relative), and the faces map to the same cycles.
void expectSameQuads(const PolyMesh& a, const PolyMesh& b, const std::string& what) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices()) << what;
  ASSERT_EQ(a.n_faces(), b.n_faces()) << what;
  const double tolerance = 1e-12 * scaleOf(b);
  std::map<std::array<double, 3>, int> byPosition;
  for (auto v : b.vertices()) byPosition[{b.point(v)[0], b.point(v)[1], b.point(v)[2]}] = v.idx();
  std::vector<int> toB(a.n_vertices(), -1);
  int inexact = 0;
  for (auto v : a.vertices()) {
    const Vec3& p = a.point(v);
    auto it = byPosition.find({p[0], p[1], p[2]});
    if (it != byPosition.end()) {
      toB[v.idx()] = it->second;
      continue;
    }
    ++inexact;
    for (auto w : b.vertices())
      if ((b.point(w) - p).norm() <= tolerance) toB[v.idx()] = w.idx();
    ASSERT_GE(toB[v.idx()], 0) << what << ": vertex " << v.idx() << " of the stitched cage is not in the global one";
  }
  std::set<int> distinct(toB.begin(), toB.end());
  EXPECT_EQ(distinct.size(), a.n_vertices()) << what << ": two vertices at one position";
  auto canonical = [](std::vector<int> cycle) {
    auto smallest = std::min_element(cycle.begin(), cycle.end());
    std::rotate(cycle.begin(), smallest, cycle.end());
    return cycle;
  };
  std::set<std::vector<int>> facesB;
  for (auto f : b.faces()) {
    std::vector<int> c;
    for (auto v : f.vertices()) c.push_back(v.idx());
    facesB.insert(canonical(c));
  }
  int missing = 0;
  for (auto f : a.faces()) {
    std::vector<int> c;
    for (auto v : f.vertices()) c.push_back(toB[v.idx()]);
    missing += !facesB.count(canonical(c));
  }
  EXPECT_EQ(missing, 0) << what << ": stitched faces that the global extraction does not have";
  if (inexact) std::cout << "[ stitch ] " << what << ": " << inexact << " vertices equal to round-off only\n";
}

bool manifoldQuads(const PolyMesh& m) {
  for (auto v : m.vertices())
    if (!m.is_manifold(v)) return false;
  for (auto f : m.faces())
    if (m.valence(f) != 4) return false;
  return true;
}

// One local operation with the cage; the patch applied; compared with the global
// extraction of the new map. Returns whether it stitched (false: the fallback ran).
bool operateAndCompare(Fixture& s, const std::vector<int>& faces, const std::vector<FaceDirection>& directions,
                       const std::string& what, bool forceGlobal = false) {
  LocalRemeshOptions o;
  o.innerFaces = faces;
  o.param.miq = s.miq;
  o.directions = directions;
  o.cage = &s.cage;
  o.stitch.forceGlobal = forceGlobal;
  LocalState state = s.state;
  LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, o);
  if (!r.success) {
    std::cout << "[ stitch ] " << what << ": operation rolled back (" << r.message << ")\n";
    return false;
  }
  const CagePatch& p = r.cagePatch;
  std::cout << "[ stitch ] " << what << ": " << (p.global ? "global (" + p.fallbackReason + ")" : "stitched")
            << ", changed " << p.changedTriangles << ", dirty " << p.dirtyTriangles << ", patch " << p.patchTriangles
            << " (" << p.rings << " rings, " << p.rounds << " rounds), -" << p.removedFaces.size() << " +"
            << p.newFaces.size() << " quads, " << p.seamVertices << " seam vertices";
  for (const auto& why : p.retries) std::cout << "; grown: " << why;
  std::cout << "\n";
  const StitchableCage before = s.cage;
  applyCagePatch(s.mesh, state.map, p, s.cage);
  QuadExtractionStage global = runQuadExtraction(s.mesh, state.map);
  PolyMesh stitched = cagePolyMesh(s.cage);
  expectSameQuads(stitched, global.quads, what);
  EXPECT_EQ(s.cage.clean, global.report.clean()) << what;
  EXPECT_EQ(r.quads.report.clean(), global.report.clean()) << what;
  EXPECT_EQ(r.quads.report.stats.nonQuads, global.report.stats.nonQuads) << what;
  EXPECT_EQ(r.quads.report.stats.faces, global.report.stats.faces) << what;
  EXPECT_EQ(r.quads.report.defectTriangles, global.report.defectTriangles) << what;
  EXPECT_EQ(s.cage.repairedTriangles, global.report.repairedTriangles) << what;
  if (global.report.clean()) EXPECT_TRUE(manifoldQuads(stitched)) << what;
  if (!p.global) {
    // Outside the patch the old quads are kept: same slots, same vertices, same positions.
    std::set<int> removed(p.removedFaces.begin(), p.removedFaces.end());
    int changedKept = 0;
    for (size_t f = 0; f < before.faces.size(); ++f) {
      if (before.faces[f].empty() || removed.count(static_cast<int>(f))) continue;
      changedKept += s.cage.faces[f] != before.faces[f];
      for (int v : before.faces[f]) changedKept += s.cage.position[v] != before.position[v];
    }
    EXPECT_EQ(changedKept, 0) << what << ": kept quads moved";
    // And the stitched cage's index is what a fresh global one gives.
    StitchableCage fresh = makeStitchableCage(s.mesh, state.map, global);
    EXPECT_EQ(fresh.aliveFaces, s.cage.aliveFaces) << what;
  }
  s.state = std::move(state);
  return !p.global;
}

std::vector<FaceDirection> turned(const Fixture& s, int center, int rings, double angle) {
  std::vector<FaceDirection> d;
  for (int f : growFaces(s.mesh, {center}, rings)) d.push_back({f, s.state.field.theta[f] + angle, ConstraintSource::User});
  return d;
}

void randomOperations(const char* name, int targetFaces, int operations, unsigned seed) {
  Fixture s = setup(name, targetFaces);
  ASSERT_TRUE(s.cage.valid());
  std::mt19937 random(seed);
  int stitched = 0;
  for (int k = 0; k < operations; ++k) {
    const int center = std::uniform_int_distribution<int>(0, static_cast<int>(s.mesh.n_faces()) - 1)(random);
    const int rings = std::uniform_int_distribution<int>(4, 10)(random);
    const double angle = std::uniform_real_distribution<double>(-0.6, 0.6)(random);
    stitched += operateAndCompare(s, growFaces(s.mesh, {center}, rings), k % 3 == 2 ? std::vector<FaceDirection>{}
                                                                                     : turned(s, center, 2, angle),
                                  std::string(name) + " op " + std::to_string(k));
  }
  EXPECT_GT(stitched, 0) << name << ": no operation was stitched";
}

}  // namespace

TEST(Stitch, RandomRegionsSpotEqualGlobal) { randomOperations("spot.obj", 1200, 4, 7); }
TEST(Stitch, RandomRegionsKittenEqualGlobal) { randomOperations("kitten.obj", 1200, 3, 11); }
TEST(Stitch, RandomRegionsFertilityEqualGlobal) { randomOperations("fertility.obj", 1500, 3, 5); }

TEST(Stitch, RegionAroundASingularityEqualsGlobal) {
  Fixture s = setup("kitten.obj", 1200);
  ASSERT_FALSE(s.state.singularVertices.empty());
  int done = 0;
  for (size_t k = 0; k < s.state.singularVertices.size() && done < 2; k += 3) {
    auto v = s.mesh.vertex_handle(s.state.singularVertices[k]);
    int face = -1;
    for (auto f : OpenMesh::make_smart(v, s.mesh).faces()) face = f.idx();
    // Reparameterize (a singularity at an integer point inside the region), then turn.
    operateAndCompare(s, growFaces(s.mesh, {face}, 8), {}, "kitten singularity reparameterize");
    operateAndCompare(s, growFaces(s.mesh, {face}, 8), turned(s, face, 3, 0.4), "kitten singularity turn");
    ++done;
  }
}

TEST(Stitch, RegionTouchingTheMeshBoundaryEqualsGlobal) {
  // A square patch (camelhead's global cage has defects all along its boundary, and
  // stitching falls back to the global extraction near old defects).
  Fixture s = setup(quadcage::test::makeGridPatch(40, 1.0), 150);
  ASSERT_TRUE(s.state.extractionClean);
  int stitched = 0;
  for (int corner : {0, 40 * 20 * 2 + 1}) {  // a face at the patch's corner, one at the middle of an edge
    std::vector<int> faces = growFaces(s.mesh, {corner}, 8);
    ASSERT_TRUE(makeRegion(s.mesh, faces).touchesMeshBoundary);
    std::vector<FaceDirection> d;
    for (const FaceDirection& x : turned(s, growFaces(s.mesh, {corner}, 4).back(), 1, 0.3))
      if (!s.mesh.is_boundary(s.mesh.face_handle(x.face))) d.push_back(x);
    stitched += operateAndCompare(s, faces, {}, "grid boundary reparameterize");
    stitched += operateAndCompare(s, faces, d, "grid boundary turn");
  }
  EXPECT_GT(stitched, 0) << "no boundary operation was stitched";
}

TEST(Stitch, NearOldDefectsFallsBackToTheGlobalResult) {
  // 1000 quads: at 1200 the cage has been clean since collinear map triangles are
  // removed before extraction (extract/CollinearTriangles.h); 1000 still has defects.
  // The global cage must have defects: the schedule pinned to PerPass, whose camelhead
  // @1000 cage has them (InStiffening's, the default, is clean since commit
  // "SeparationSchedule::InStiffening").
  // Without the Newton untangler (param/MapUntangler.h), which leaves a clean cage here,
  // and at the first map's size: its area misses 1000 by more than 10%, and the second
  // solve (param/MapSize.h) at a smaller edge length gives a clean cage too.
  MapSizeOptions firstMap;
  firstMap.tolerance = 0;
  Fixture s = setup("camelhead.obj", 1000, SeparationSchedule::PerPass, false, firstMap);
  ASSERT_FALSE(s.cage.clean);
  int boundaryFace = -1;
  for (auto f : s.mesh.faces())
    if (s.mesh.is_boundary(f)) boundaryFace = f.idx();
  operateAndCompare(s, growFaces(s.mesh, {boundaryFace}, 8), {}, "camelhead boundary reparameterize");
}

TEST(Stitch, ForcedFallbackEqualsGlobal) {
  Fixture s = setup("spot.obj", 1200);
  const int center = static_cast<int>(s.mesh.n_faces()) / 3;
  EXPECT_FALSE(operateAndCompare(s, growFaces(s.mesh, {center}, 8), turned(s, center, 2, 0.5), "spot forced", true));
  // After the fallback the cage is rebuilt and stitching works again.
  EXPECT_TRUE(operateAndCompare(s, growFaces(s.mesh, {center}, 8), turned(s, center, 2, -0.4), "spot after fallback"));
}

TEST(Stitch, OldRepairsInTheRegionAreReplacedAsTheGlobalExtraction) {
  // Maps that fold under PerPass (test_extract_folds.cpp), so their cages have fold
  // repairs. A reparameterization of a region holding a repair gives a map without the
  // fold there: the repaired quads are replaced by the patch (was: always the global
  // fallback), the rest of the cage is kept, and the result is the global extraction's.
  // Every region starts from the first cage: one operation that unfolds the map (by a
  // stitch or the global fallback) takes every repair of its fold with it, and since the
  // zero-length contraction fertility's one fold is a single repair of two triangles.
  int stitched = 0;
  // (Measured: fertility 1 of 2 regions of 8 rings stitched, replacing both repaired
  // triangles, the other's patch is most of the mesh; spot's 4 regions of 12 rings roll
  // back.)
  struct Case {
    const char* file;
    int faces, rings;
  };
  for (const Case& c : {Case{"fertility.obj", 1000, 8}, Case{"spot.obj", 500, 12}}) {
    const char* file = c.file;
    const int rings = c.rings;
    const Fixture first = setup(file, c.faces, SeparationSchedule::PerPass);
    ASSERT_FALSE(first.cage.repairedTriangles.empty()) << file << " no longer repairs; pick another sample";
    const std::vector<int> repaired = first.cage.repairedTriangles;
    for (size_t k = 0; k < repaired.size(); k += std::max<size_t>(1, repaired.size() / 3)) {
      Fixture s = first;
      const size_t before = s.cage.repairedTriangles.size();
      const bool ok = operateAndCompare(s, growFaces(s.mesh, {repaired[k]}, rings), {},
                                        std::string(file) + " repaired " + std::to_string(repaired[k]) + " rings " +
                                            std::to_string(rings));
      if (ok && s.cage.repairedTriangles.size() < before) ++stitched;
    }
  }
  EXPECT_GT(stitched, 0) << "no region holding an old repair was stitched";
}

TEST(Stitch, ZeroLengthContractionNearTheChangeIsTheGlobalExtractions) {
  // A change that folds the map around a grid point (the pocket of
  // QuadExtraction.FoldPocketAroundAGridPointCollapsesToTheUnitCells, on a larger grid):
  // the global extraction contracts the zero-length connections there and lists the
  // triangles as repaired. The contraction reads face walks beyond a quad's corner balls,
  // so a patch must not make it: the stitched cage, its repairs and its cleanliness are
  // the global extraction's.
  TriMesh mesh = quadcage::test::makeGridPatch(40, 1.0);
  IntegerGridMap before, after;
  before.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges())
    if (!h.is_boundary()) before.cornerUv[h.idx()] = {20 * mesh.point(h.to())[0], 20 * mesh.point(h.to())[1]};
  after = before;
  std::vector<int> all;
  for (auto f : mesh.faces()) all.push_back(f.idx());
  for (auto h : mesh.halfedges())
    if (!h.is_boundary() && (mesh.point(h.to()) - Vec3(0.5, 0.5, 0)).norm() < 1e-9) after.cornerUv[h.idx()] = {11.4, 9.9};
  QuadExtractionStage old = runQuadExtraction(mesh, before);
  ASSERT_TRUE(old.report.clean());
  StitchableCage cage = makeStitchableCage(mesh, before, old);
  const QuadExtractionStage global = runQuadExtraction(mesh, after);
  ASSERT_GT(global.report.stats.contractedZeroLengthEdges, 0);  // the premise: the contraction is needed
  ASSERT_TRUE(global.report.clean());
  const std::vector<int> changed = changedTriangles(mesh, before, after, all);
  const CagePatch patch = computeCagePatch(mesh, before, after, changed, cage);
  std::cout << "[ stitch ] fold pocket: " << (patch.global ? "global (" + patch.fallbackReason + ")" : "stitched") << "\n";
  applyCagePatch(mesh, after, patch, cage);
  expectSameQuads(cagePolyMesh(cage), global.quads, "fold pocket");
  EXPECT_EQ(cage.repairedTriangles, global.report.repairedTriangles);
  EXPECT_EQ(cage.defectTriangles, global.report.defectTriangles);
  EXPECT_EQ(cage.clean, global.report.clean());
}

namespace {
// samePatch without the patch's extent (triangles, rounds): the change of the cage.
bool sameCageChange(const CagePatch& a, const CagePatch& b) {
  if (a.global != b.global || a.removedFaces != b.removedFaces || a.removedVertices != b.removedVertices ||
      a.newFaces != b.newFaces || a.replacedRepairs != b.replacedRepairs || a.newVertices.size() != b.newVertices.size() ||
      a.seamVertices != b.seamVertices)
    return false;
  for (size_t k = 0; k < a.newVertices.size(); ++k) {
    const auto &x = a.newVertices[k], &y = b.newVertices[k];
    if (!(x.key == y.key) || std::memcmp(&x.position, &y.position, sizeof x.position) != 0 ||
        x.directions != y.directions || x.onBoundary != y.onBoundary || x.ball != y.ball || x.reuse != y.reuse)
      return false;
  }
  return true;
}

bool samePatch(const CagePatch& a, const CagePatch& b) {
  return sameCageChange(a, b) && a.patchTriangles == b.patchTriangles && a.rounds == b.rounds;
}

// Every alive cage vertex is found by its key, and its ball is the one a search on
// `map` gives (what the stitch's ball reuse relies on).
void expectCageIndexExact(const TriMesh& mesh, const IntegerGridMap& map, const StitchableCage& cage,
                          const std::string& what) {
  int wrongKey = 0, wrongBall = 0;
  for (size_t v = 0; v < cage.key.size(); ++v) {
    if (!cage.alive[v]) continue;
    wrongKey += findCageVertex(mesh, cage, cage.key[v]) != static_cast<int>(v);
    wrongBall += gridPointBall(mesh, map, cage.key[v]).triangles != cage.ball[v];
  }
  EXPECT_EQ(wrongKey, 0) << what;
  EXPECT_EQ(wrongBall, 0) << what;
}
}  // namespace

TEST(Stitch, CageBallReuseGivesTheSamePatchBitForBit) {
  // A chain of operations (each stitch builds on the last, so later ones reuse balls of
  // vertices earlier stitches made): the patch with the balls taken from the cage is
  // the patch with every ball searched, field by field.
  Fixture s = setup("spot.obj", 1200);
  ASSERT_TRUE(s.cage.valid());
  expectCageIndexExact(s.mesh, s.state.map, s.cage, "spot fresh cage");
  std::mt19937 random(3);
  int stitched = 0;
  for (int k = 0; k < 4; ++k) {
    const int center = std::uniform_int_distribution<int>(0, static_cast<int>(s.mesh.n_faces()) - 1)(random);
    LocalRemeshOptions o;
    o.innerFaces = growFaces(s.mesh, {center}, 6 + k);
    o.param.miq = s.miq;
    o.directions = turned(s, center, 2, 0.3 - 0.2 * k);
    o.extract = false;  // the patches are computed below
    LocalState state = s.state;
    LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, o);
    if (!r.success) continue;
    const std::vector<int> changed = changedTriangles(s.mesh, s.state.map, state.map, r.innerFaces);
    StitchOptions with, without;
    without.reuseCageBalls = false;
    const CagePatch a = computeCagePatch(s.mesh, s.state.map, state.map, changed, s.cage, with);
    const CagePatch b = computeCagePatch(s.mesh, s.state.map, state.map, changed, s.cage, without);
    EXPECT_TRUE(samePatch(a, b)) << "operation " << k;
    if (a.global) continue;
    ++stitched;
    EXPECT_GT(a.reusedBalls, 0) << "operation " << k;
    EXPECT_EQ(b.reusedBalls, 0) << "operation " << k;
    EXPECT_EQ(a.reusedBalls + a.searchedBalls, b.searchedBalls) << "operation " << k;
    applyCagePatch(s.mesh, state.map, a, s.cage);
    expectCageIndexExact(s.mesh, state.map, s.cage, "spot after operation " + std::to_string(k));
    s.state = std::move(state);
  }
  EXPECT_GT(stitched, 1);
}

TEST(Stitch, UvDistanceReachGivesTheRingReachsCageChangeBitForBit) {
  // The patch reaching its margin by uv distance (default) or by rings from the mean uv
  // edge length (the old reach): other patches, the same change of the cage, field by
  // field and in the same order, over chains of operations on three samples (each
  // stitch builds on the last). The uv reach starts at
  // the margin and finds vertices within it. Where only one of them stitches (the other
  // fell back to the global extraction), its stitch must be the global extraction.
  struct Case {
    const char* file;
    int faces, operations;
    unsigned seed;
  };
  int stitched = 0, roundsUv = 0, roundsRings = 0, oneFellBack = 0;
  for (const Case& c : {Case{"spot.obj", 1200, 4, 5}, Case{"kitten.obj", 1200, 3, 2}, Case{"fertility.obj", 1500, 3, 9}}) {
    Fixture s = setup(c.file, c.faces);
    ASSERT_TRUE(s.cage.valid()) << c.file;
    std::mt19937 random(c.seed);
    for (int k = 0; k < c.operations; ++k) {
      const std::string what = std::string(c.file) + " operation " + std::to_string(k);
      const int center = std::uniform_int_distribution<int>(0, static_cast<int>(s.mesh.n_faces()) - 1)(random);
      LocalRemeshOptions o;
      o.innerFaces = growFaces(s.mesh, {center}, 5 + 2 * k);
      o.param.miq = s.miq;
      if (k % 2 == 0) o.directions = turned(s, center, 2, 0.4 - 0.3 * k);
      o.extract = false;  // the patches are computed below
      LocalState state = s.state;
      LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, o);
      if (!r.success) continue;
      const std::vector<int> changed = changedTriangles(s.mesh, s.state.map, state.map, r.innerFaces);
      StitchOptions uv, rings;
      rings.reach = PatchReach::MeanEdgeRings;
      ASSERT_EQ(uv.reach, PatchReach::UvDistance);
      const CagePatch a = computeCagePatch(s.mesh, s.state.map, state.map, changed, s.cage, uv);
      const CagePatch b = computeCagePatch(s.mesh, s.state.map, state.map, changed, s.cage, rings);
      std::cout << "[ stitch ] " << what << ": uv reach " << a.reachGridUnits << " (" << a.reachedVertices
                << " vertices), patch " << a.patchTriangles << ", " << a.rounds << " rounds" << (a.global ? ", global" : "")
                << "; rings " << b.rings << ", patch " << b.patchTriangles << ", " << b.rounds << " rounds"
                << (b.global ? ", global (" + b.fallbackReason + ")" : "") << "\n";
      if (a.global == b.global) {
        EXPECT_TRUE(sameCageChange(a, b)) << what;
      } else {
        // One reach fell back to the global extraction (its grown patch was most of the
        // mesh, say): the other's stitch must give the global extraction's cage.
        const CagePatch& stitchedPatch = a.global ? b : a;
        StitchableCage cage = s.cage;
        applyCagePatch(s.mesh, state.map, stitchedPatch, cage);
        QuadExtractionStage global = runQuadExtraction(s.mesh, state.map);
        expectSameQuads(cagePolyMesh(cage), global.quads, what);
        EXPECT_EQ(cage.repairedTriangles, global.report.repairedTriangles) << what;
        ++oneFellBack;
      }
      if (!a.global) {
        EXPECT_GT(a.reachedVertices, 0) << what;
        if (a.rounds == 1) EXPECT_EQ(a.reachGridUnits, uv.marginGridUnits) << what;
      }
      if (!a.global && !b.global) {
        ++stitched;
        roundsUv += a.rounds;
        roundsRings += b.rounds;
      }
      applyCagePatch(s.mesh, state.map, a, s.cage);
      s.state = std::move(state);
    }
  }
  std::cout << "[ stitch ] " << stitched << " stitched by both, rounds: uv reach " << roundsUv << ", rings "
            << roundsRings << "; " << oneFellBack << " stitched by one reach only\n";
  EXPECT_GT(stitched, 3);
}
