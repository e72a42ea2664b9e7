// MIQ integer-grid map: seamless to round-off, singularities and boundaries on the
// grid, no flips after stiffening, the requested size, and known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "param/Combing.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"

using namespace quadcage;

namespace {

struct MapRun {
  TriMesh mesh;
  FieldStage stage;
  MiqResult map;
  MapQuality quality;
  double mapArea = 0;
};

MapRun runMap(TriMesh mesh, MiqOptions options = {}) {
  MapRun run;
  run.mesh = std::move(mesh);
  run.stage = runFieldStage(run.mesh, {});
  run.map = runMiqStage(run.mesh, run.stage, options, false);
  run.quality = measureMapQuality(run.mesh, run.map.map, run.stage.singularVertices);
  for (auto f : run.mesh.faces()) run.mapArea += std::fabs(uvSignedArea(run.mesh, run.map.map, f));
  return run;
}

struct SampleExpectation {
  const char* file;
  int maxFlipped;  // 0 except where stiffening is known not to reach zero (see the issue note)
};

class SampleMap : public ::testing::TestWithParam<SampleExpectation> {};

TEST_P(SampleMap, SeamlessIntegralFlipFreeAndSized) {
  const SampleExpectation& expected = GetParam();
  MiqOptions options;
  options.targetFaces = 2000;
  MapRun run = runMap(loadTriMesh(quadcage::test::samplePath(expected.file)).mesh, options);
  EXPECT_LE(run.quality.seamlessResidual, 1e-9);
  EXPECT_LE(run.quality.integerResidual, 1e-9);
  EXPECT_LE(run.quality.flipped + run.quality.degenerate, expected.maxFlipped)
      << "flipped or degenerate faces after stiffening";
  if (expected.maxFlipped > 0) {
    std::cout << "[ known ] " << expected.file << ": " << run.quality.flipped << " flipped and "
              << run.quality.degenerate << " degenerate faces remain (bound " << expected.maxFlipped << ")\n";
  }
  // The map's area in grid cells is the future quad count: within 15% of the request.
  EXPECT_NEAR(run.mapArea, 2000.0, 0.15 * 2000.0);
  // Combing moved every rotation onto the cut.
  CombingResult combed = combField(run.mesh, run.stage.field.field, run.stage.cut);
  EXPECT_EQ(combed.nonCutNonZeroMod4, 0);
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleMap,
                         ::testing::Values(SampleExpectation{"bob_small.obj", 0}, SampleExpectation{"torus.obj", 0},
                                           SampleExpectation{"kitten.obj", 0}, SampleExpectation{"spot.obj", 0},
                                           SampleExpectation{"fandisk.obj", 0},
                                           // After the fold repair (runMapStage: the Newton untangler,
                                           // param/MapUntangler.h) and at the corrected size
                                           // (param/MapSize.h: camelhead's first map is 14% small):
                                           SampleExpectation{"fertility.obj", 0},
                                           SampleExpectation{"camelhead.obj", 0},
                                           // Beetle's small holes: sides and interior cones that round
                                           // onto one iso-line leave zero-width slivers (degenerate) and
                                           // folds beside them that no vertex move undoes (20 flipped +
                                           // 51 degenerate of 38.7k faces; issue 5's note).
                                           SampleExpectation{"beetle.obj", 75}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           return name.substr(0, name.find('.'));
                         });

// Two singular vertices joined by an edge must not share a grid point: the edge and its
// triangles would collapse (fertility at 3000 quads has such a pair, 4.2 mesh units long
// at a grid spacing of 4.5). Checked on every sample at a coarse and a fine grid.
TEST(MiqMap, AdjacentSingularitiesNeverShareAGridPoint) {
  int separated = 0;
  for (const char* file : {"fertility.obj", "spot.obj", "kitten.obj", "fandisk.obj", "camelhead.obj"}) {
    for (int faces : {500, 3000}) {
      MiqOptions options;
      options.targetFaces = faces;
      MapRun run = runMap(loadTriMesh(quadcage::test::samplePath(file)).mesh, options);
      separated += run.map.separatedSingularPairs;
      std::vector<char> singular(run.mesh.n_vertices(), 0);
      for (int v : run.stage.singularVertices) singular[v] = 1;
      for (auto hh : run.mesh.halfedges()) {
        if (hh.is_boundary() || !singular[hh.from().idx()] || !singular[hh.to().idx()]) continue;
        const Uv a = run.map.map.cornerUv[hh.prev().idx()], b = run.map.map.cornerUv[hh.idx()];
        EXPECT_GE(std::fabs(b[0] - a[0]) + std::fabs(b[1] - a[1]), 1.0 - 1e-9)
            << file << " @" << faces << ": singular vertices " << hh.from().idx() << " and " << hh.to().idx();
      }
      EXPECT_LE(run.quality.integerResidual, 1e-9) << file;
      EXPECT_LE(run.quality.seamlessResidual, 1e-9) << file;
      if (std::string(file) == "fertility.obj" && faces == 3000) {
        EXPECT_GE(run.map.separatedSingularPairs, 1);
        EXPECT_EQ(run.quality.flipped + run.quality.degenerate, 0);
      }
    }
  }
  std::printf("[ info ] %d singular pairs separated over the runs\n", separated);
}

// Separating collapsed pairs inside the one stiffening (the default) instead of a pass
// per separation: still seamless and integral, adjacent singularities apart, one
// stiffening in all, and no more flips than the per-pass schedule on these samples.
TEST(MiqMap, SeparationInStiffeningIsOnePassAndNoWorseThanPerPass) {
  struct Case {
    const char* file;
    int faces;
  };
  int separated = 0;
  for (const Case& c : {Case{"fertility.obj", 3000}, Case{"spot.obj", 500}, Case{"camelhead.obj", 2000}}) {
    SCOPED_TRACE(std::string(c.file) + " @" + std::to_string(c.faces));
    const TriMesh mesh = loadTriMesh(quadcage::test::samplePath(c.file)).mesh;
    MiqOptions options;
    options.targetFaces = c.faces;
    options.separationSchedule = SeparationSchedule::PerPass;
    MapRun perPass = runMap(mesh, options);
    options.separationSchedule = SeparationSchedule::InStiffening;
    MapRun inStiffening = runMap(mesh, options);
    separated += inStiffening.map.separatedSingularPairs;
    EXPECT_LE(inStiffening.quality.seamlessResidual, 1e-9);
    EXPECT_LE(inStiffening.quality.integerResidual, 1e-9);
    EXPECT_LE(inStiffening.map.seconds.passStiffening.size(), 1u);
    EXPECT_LE(inStiffening.quality.flipped + inStiffening.quality.degenerate,
              perPass.quality.flipped + perPass.quality.degenerate);
    std::vector<char> singular(inStiffening.mesh.n_vertices(), 0);
    for (int v : inStiffening.stage.singularVertices) singular[v] = 1;
    for (auto hh : inStiffening.mesh.halfedges()) {
      if (hh.is_boundary() || !singular[hh.from().idx()] || !singular[hh.to().idx()]) continue;
      const Uv a = inStiffening.map.map.cornerUv[hh.prev().idx()], b = inStiffening.map.map.cornerUv[hh.idx()];
      EXPECT_GE(std::fabs(b[0] - a[0]) + std::fabs(b[1] - a[1]), 1.0 - 1e-9);
    }
  }
  EXPECT_GE(separated, 1);
}

// Separation rows solved on the factor of the system without them give the map a new
// elimination and factorisation give: the same integers and the map to 1e-9. The
// diagonal shift (MixedIntegerOptions::regularization) lands on other variables when the
// elimination picks other pivots, and the greedy rounding can amplify a 1e-10 change
// into other integers, so both run with a negligible shift (and the final PCG polish to
// round-off instead of 1e-10).
TEST(MiqMap, SeparationsOnTheKeptFactorGiveTheReEliminatedMap) {
  struct Case {
    const char* file;
    int faces;
  };
  int onKeptFactor = 0, separated = 0;
  for (const Case& c : {Case{"spot.obj", 500}, Case{"fertility.obj", 3000}, Case{"camelhead.obj", 2000}}) {
    SCOPED_TRACE(std::string(c.file) + " @" + std::to_string(c.faces));
    const TriMesh mesh = loadTriMesh(quadcage::test::samplePath(c.file)).mesh;
    MiqOptions options;
    options.targetFaces = c.faces;
    options.mixedInteger.regularization = 1e-15;
    options.mixedInteger.settleTolerance = 1e-14;
    MapRun kept = runMap(mesh, options);
    options.separationsOnKeptFactor = false;
    MapRun rebuilt = runMap(mesh, options);
    EXPECT_EQ(rebuilt.map.separationsOnKeptFactor, 0);
    onKeptFactor += kept.map.separationsOnKeptFactor;
    separated += kept.map.separatedSingularPairs + kept.map.separatedBoundaryPieces;
    EXPECT_EQ(kept.map.separatedSingularPairs, rebuilt.map.separatedSingularPairs);
    EXPECT_EQ(kept.map.separatedBoundaryPieces, rebuilt.map.separatedBoundaryPieces);
    EXPECT_EQ(kept.map.refusedSeparations, rebuilt.map.refusedSeparations);
    EXPECT_EQ(kept.map.flipped, rebuilt.map.flipped);
    ASSERT_EQ(kept.map.map.cornerUv.size(), rebuilt.map.map.cornerUv.size());
    double difference = 0, extent = 1;
    for (size_t k = 0; k < kept.map.map.cornerUv.size(); ++k)
      for (int d = 0; d < 2; ++d) {
        difference = std::max(difference, std::fabs(kept.map.map.cornerUv[k][d] - rebuilt.map.map.cornerUv[k][d]));
        extent = std::max(extent, std::fabs(rebuilt.map.map.cornerUv[k][d]));
      }
    // Relative to the map's extent: stiffening rounds carry the round-off on (spot @500,
    // five rounds after three row sets: 1.3e-9 at an extent of tens of grid units).
    EXPECT_LE(difference, 1e-9 * extent);
    std::printf("[ info ] %s @%d: %d row sets on the kept factor, map difference %.2g (extent %.3g), energy %.17g vs %.17g, rounds %d\n", c.file, c.faces,
                kept.map.separationsOnKeptFactor, difference, extent, kept.map.energy, rebuilt.map.energy, kept.map.stiffeningRoundsUsed);
    EXPECT_NEAR(kept.map.energy, rebuilt.map.energy, 1e-9 * rebuilt.map.energy);
    EXPECT_LE(kept.quality.seamlessResidual, 1e-9);
    EXPECT_EQ(kept.quality.integerResidual, 0.0);
  }
  EXPECT_GE(separated, 1);
  EXPECT_GE(onKeptFactor, 1);
}

// Wider supernodes in the factorisation (the default, MixedIntegerOptions::wideSupernodes)
// only change the round-off: the same integers, flips and separations, the map to 1e-9
// of its extent, as the default amalgamation.
TEST(MiqMap, WideSupernodesGiveTheSameMap) {
  struct Case {
    const char* file;
    int faces;
  };
  for (const Case& c : {Case{"spot.obj", 500}, Case{"camelhead.obj", 2000}}) {
    SCOPED_TRACE(std::string(c.file) + " @" + std::to_string(c.faces));
    const TriMesh mesh = loadTriMesh(quadcage::test::samplePath(c.file)).mesh;
    MiqOptions options;
    options.targetFaces = c.faces;
    ASSERT_TRUE(options.mixedInteger.wideSupernodes);
    MapRun wide = runMap(mesh, options);
    options.mixedInteger.wideSupernodes = false;
    MapRun plain = runMap(mesh, options);
    EXPECT_EQ(wide.map.flippedBeforeStiffening, plain.map.flippedBeforeStiffening);
    EXPECT_EQ(wide.map.stiffeningFlips, plain.map.stiffeningFlips);
    EXPECT_EQ(wide.map.flipped, plain.map.flipped);
    EXPECT_EQ(wide.map.separatedSingularPairs, plain.map.separatedSingularPairs);
    EXPECT_EQ(wide.map.separatedBoundaryPieces, plain.map.separatedBoundaryPieces);
    ASSERT_EQ(wide.map.map.cornerUv.size(), plain.map.map.cornerUv.size());
    double difference = 0, extent = 1;
    for (size_t k = 0; k < wide.map.map.cornerUv.size(); ++k)
      for (int d = 0; d < 2; ++d) {
        difference = std::max(difference, std::fabs(wide.map.map.cornerUv[k][d] - plain.map.map.cornerUv[k][d]));
        extent = std::max(extent, std::fabs(plain.map.map.cornerUv[k][d]));
      }
    EXPECT_LE(difference, 1e-9 * extent);
    std::printf("[ info ] %s @%d: wide supernodes, map difference %.2g (extent %.3g)\n", c.file, c.faces, difference,
                extent);
    EXPECT_EQ(wide.quality.integerResidual, 0.0);
  }
}

TEST(MiqMap, FlatSquareIsTheScaledIdentity) {
  // A unit square, boundary-aligned field, edge length 1/4: u = 4x + c, v = 4y + c'
  // up to a quarter turn, zero energy, every corner on the grid. Tolerances 1e-7:
  // the solver's relative diagonal shift (1e-10, for the translation variables that
  // carry no energy) perturbs the exact answer at that level.
  MiqOptions options;
  options.edgeLength = 0.25;
  MapRun run = runMap(quadcage::test::makeGridPatch(8), options);
  EXPECT_NEAR(run.map.energy, 0.0, 1e-12);
  EXPECT_EQ(run.quality.flipped, 0);
  EXPECT_NEAR(run.mapArea, 16.0, 1e-9);
  EXPECT_NEAR(run.quality.conformal.max, 1.0, 1e-7);
  EXPECT_NEAR(run.quality.area.max, 1.0, 1e-7);
  // Grid vertices at multiples of 1/8 map to multiples of 1/2; the corners to integers.
  for (auto h : run.mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = run.mesh.point(h.to());
    const Uv& uv = run.map.map.cornerUv[h.idx()];
    double x = p[0] * 4, y = p[1] * 4;
    // The map is R^k (x, y) + t for one k and t: check via distances to the corner (0,0).
    const Uv& origin = cornerUvOf(run.mesh, run.map.map, run.mesh.face_handle(0), run.mesh.vertex_handle(0));
    double du = uv[0] - origin[0], dv = uv[1] - origin[1];
    EXPECT_NEAR(du * du + dv * dv, x * x + y * y, 1e-7 * std::max(1.0, x * x + y * y));
  }
}

TEST(MiqMap, RigidMotionChangesNothing) {
  // kitten: stiffening of the relaxed map only; spot: of the integer map too.
  for (const char* file : {"kitten.obj", "spot.obj"}) {
    SCOPED_TRACE(file);
    TriMesh mesh = loadTriMesh(quadcage::test::samplePath(file)).mesh;
    MapRun a = runMap(mesh);
    quadcage::test::applyRigidMotion(mesh, Vec3(0.36, 0.48, 0.8), 1.1, Vec3(3, -2, 5));
    MapRun b = runMap(mesh);
    // The first integer map: the same system up to round-off, the same rounding.
    EXPECT_EQ(a.map.flippedRelaxed, b.map.flippedRelaxed);
    EXPECT_EQ(a.map.relaxedStiffeningRoundsUsed, b.map.relaxedStiffeningRoundsUsed);
    EXPECT_EQ(a.map.flippedBeforeStiffening, b.map.flippedBeforeStiffening);
    EXPECT_NEAR(a.map.energyBeforeStiffening, b.map.energyBeforeStiffening, 1e-8 * a.map.energyBeforeStiffening);
    // Stiffening: fold tests with a tolerance and snapped weights keep the rounds equal.
    EXPECT_EQ(a.map.stiffeningFlips, b.map.stiffeningFlips);
    EXPECT_EQ(a.quality.flipped, b.quality.flipped);
    EXPECT_EQ(a.quality.degenerate, b.quality.degenerate);
    EXPECT_NEAR(a.map.energy, b.map.energy, 1e-8 * a.map.energy);
    EXPECT_NEAR(a.mapArea, b.mapArea, 1e-8 * a.mapArea);
    EXPECT_LE(b.quality.seamlessResidual, 1e-9);
    EXPECT_LE(b.quality.integerResidual, 1e-9);
  }
}

TEST(MiqMap, StiffeningWithKeptIntegersOnlyMovesTheContinuousPart) {
  // spot folds after rounding at unit weights; keeping the integers, the rounds are
  // linear solves and the seam translations stay what the first solve chose.
  MiqOptions options;
  options.relaxedStiffeningRounds = 0;
  options.stiffeningSolve = StiffeningSolve::KeepIntegers;
  MapRun run = runMap(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, options);
  ASSERT_GT(run.map.flippedBeforeStiffening, 0);
  ASSERT_GT(run.map.stiffeningRoundsUsed, 0);
  EXPECT_EQ(run.map.stiffeningReroundings, 0);
  EXPECT_EQ(run.map.solver.roundingSteps, 0);
  EXPECT_LT(run.map.flipped, run.map.flippedBeforeStiffening);
  const Eigen::Index translations = 2 * run.map.seamSegments;
  ASSERT_EQ(run.map.solver.x.size(), run.map.firstSolver.x.size());
  EXPECT_EQ(run.map.solver.x.tail(translations), run.map.firstSolver.x.tail(translations));
  EXPECT_LE(run.quality.seamlessResidual, 1e-9);
  EXPECT_LE(run.quality.integerResidual, 1e-9);
}

TEST(MiqMap, OpenMeshBoundaryLoopsLieOnIsoLines) {
  MapRun run = runMap(loadTriMesh(quadcage::test::samplePath("camelhead.obj")).mesh);
  int boundaryEdges = 0;
  for (auto h : run.mesh.halfedges()) {
    if (h.is_boundary() || !h.opp().is_boundary()) continue;
    ++boundaryEdges;
    const Uv& a = run.map.map.cornerUv[h.prev().idx()];
    const Uv& b = run.map.map.cornerUv[h.idx()];
    // One coordinate is constant along the edge and integral.
    bool uConstant = std::fabs(a[0] - b[0]) <= 1e-9 && std::fabs(a[0] - std::round(a[0])) <= 1e-9;
    bool vConstant = std::fabs(a[1] - b[1]) <= 1e-9 && std::fabs(a[1] - std::round(a[1])) <= 1e-9;
    EXPECT_TRUE(uConstant || vConstant) << "boundary halfedge " << h.idx();
  }
  EXPECT_EQ(boundaryEdges, 56);
}

TEST(MiqMap, TransitionsAreGridAutomorphismsOnEveryCutEdge) {
  MapRun run = runMap(loadTriMesh(quadcage::test::samplePath("fertility.obj")).mesh);
  int cutEdges = 0;
  for (auto e : run.mesh.edges()) {
    if (e.is_boundary()) continue;
    EdgeTransition t = edgeTransition(run.mesh, run.map.map, e);
    EXPECT_LE(t.residual, 1e-9);
    if (!run.stage.cut.isCut(e.idx())) {
      EXPECT_EQ(t.rotation, 0);
      EXPECT_EQ(t.translation[0], 0);
      EXPECT_EQ(t.translation[1], 0);
    } else {
      ++cutEdges;
      // An edge collapsed to a point in uv (two singularities on one grid point) has no
      // measurable rotation; it is counted as degenerate by the map quality instead.
      const Uv& a = run.map.map.cornerUv[e.h0().prev().idx()];
      const Uv& b = run.map.map.cornerUv[e.h0().idx()];
      if (a == b) continue;
      // The rotation is minus the combed period jump.
      int p = run.map.combedField.periodJump[e.idx()];
      EXPECT_EQ(t.rotation, ((-p % 4) + 4) % 4) << "edge " << e.idx();
    }
  }
  EXPECT_GT(cutEdges, 0);
}

}  // namespace
