// Boundary pieces facing each other across a narrow hole must not round onto one
// iso-line (param/BoundarySeparation.h): the hole would have zero width in the map and
// the extraction would lose its boundary loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "quality/QuadMeshQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

using namespace quadcage;

namespace {

// The unit square (40 x 40 cells) with a slot of one cell's width (0.025) along y = 0.5
// from x = 0.25 to 0.75: a hole of two boundary loops' worth, far narrower than a quad.
TriMesh slottedSquare() {
  TriMesh mesh = quadcage::test::makeGridPatch(40);
  for (auto f : mesh.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : f.vertices()) c += mesh.point(v) / 3.0;
    if (c[0] > 0.25 && c[0] < 0.75 && c[1] > 0.5 && c[1] < 0.525) mesh.delete_face(f, true);
  }
  mesh.garbage_collection();
  return mesh;
}

struct SlotRun {
  TriMesh mesh;
  FieldStage field;
  MiqResult map;
  QuadMeshQuality quality;
  double slotWidth = 0;  // in grid units: the smallest across-distance of its two long sides
};

SlotRun remeshSlot(bool separate) {
  SlotRun run;
  run.mesh = slottedSquare();
  run.field = runFieldStage(run.mesh, {});
  MiqOptions options;
  options.edgeLength = 0.125;  // the slot is 0.2 grid steps wide
  options.separateBoundaryPieces = separate;
  run.map = runMiqStage(run.mesh, run.field, options, false);
  // The slot's long sides: boundary edges inside the slot's x range, below and above.
  double lowest = 1e300, highest = -1e300;
  int across = -1;
  for (auto hh : run.mesh.halfedges()) {
    if (hh.is_boundary() || !hh.opp().is_boundary()) continue;
    const Vec3 a = run.mesh.point(hh.from()), b = run.mesh.point(hh.to());
    if (std::fabs(a[1] - b[1]) > 1e-9 || a[0] < 0.3 || a[0] > 0.7 || a[1] < 0.4 || a[1] > 0.6) continue;
    const Uv& ua = run.map.map.cornerUv[hh.prev().idx()];
    const Uv& ub = run.map.map.cornerUv[hh.idx()];
    if (across < 0) across = std::fabs(ub[0] - ua[0]) < std::fabs(ub[1] - ua[1]) ? 0 : 1;
    // Oriented by y: one side at y = 0.5, the other at y = 0.525.
    const double value = ua[across] * (a[1] < 0.51 ? 1.0 : -1.0);
    lowest = std::min(lowest, value);
    highest = std::max(highest, value);
  }
  // Both sides in one chart: |v(top) - v(bottom)| is the width; with the signs above,
  // lowest + highest = v(bottom) - v(top) for constant values.
  run.slotWidth = std::fabs(lowest + highest);
  QuadExtractionStage quads = runQuadExtraction(run.mesh, run.map.map);
  run.quality = measureQuadMeshQuality(quads.quads, &run.mesh, {});
  return run;
}

}  // namespace

// A straight slot's end corners are boundary cones one edge apart, which the singular
// separation already keeps apart (so the slot survives with or without this one); the
// test holds the result: the slot one grid step wide, its loop kept, pure quads.
TEST(BoundarySeparation, NarrowSlotKeepsItsWidthAndItsBoundaryLoop) {
  const SlotRun run = remeshSlot(true);
  ASSERT_EQ(run.quality.referenceTopology.boundaryLoops, 2);
  EXPECT_NEAR(run.slotWidth, 1.0, 1e-6);
  EXPECT_EQ(run.quality.topology.boundaryLoops, 2);
  EXPECT_EQ(run.quality.nonQuads, 0);
  EXPECT_TRUE(run.quality.topology.manifold);
  EXPECT_EQ(run.quality.topology.genus, 0);
  EXPECT_EQ(run.map.flipped, 0);
}

// Golden: beetle (an open car body, 11 boundary loops) at 2000 quads. Without the
// boundary separation one small hole (40 boundary edges, a perimeter of about 9 grid
// steps) rounds flat and its loop is lost (10 loops); with it every loop is kept.
// Non-quads (pentagons within a grid step of the boundary, not at collapsed holes)
// remain: at most the 9 measured. Measured with SeparationSchedule::PerPass; with the
// default InStiffening schedule 4 boundary rows are added but the hole still collapses
// (10 loops, 7 non-quads; at 10000 quads all 11 loops and pure quads): printed below.
TEST(BoundarySeparation, BeetleKeepsEveryBoundaryLoopAt2000) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("beetle.obj")).mesh;
  const FieldStage field = runFieldStage(mesh, {});
  auto remesh = [&](bool separate, SeparationSchedule schedule = SeparationSchedule::PerPass,
                    const extract::ExtractionOptions& extraction = {}) {
    MiqOptions options;
    options.targetFaces = 2000;
    options.separationSchedule = schedule;
    options.separateBoundaryPieces = separate;
    const MiqResult map = runMiqStage(mesh, field, options, false);
    const QuadExtractionStage quads = runQuadExtraction(mesh, map.map, extraction);
    return std::make_pair(map, measureQuadMeshQuality(quads.quads, &mesh, {}));
  };
  // Without the separation the hole's sides fold onto one iso-line. The extraction's
  // zero-length contraction (extract/ZeroLengthEdges.h) now builds the faces there and
  // keeps the hole; without it (the extraction this test was written against) the hole
  // merges with the outer boundary, which is what the separation prevents in the map.
  extract::ExtractionOptions withoutContraction;
  withoutContraction.contractZeroLengthEdges = false;
  const auto [mapBefore, before] = remesh(false, SeparationSchedule::PerPass, withoutContraction);
  ASSERT_EQ(before.referenceTopology.boundaryLoops, 11);
  EXPECT_EQ(before.topology.boundaryLoops, 10) << "beetle no longer loses a hole without the separation";
  const auto [mapContracted, contracted] = remesh(false);
  EXPECT_EQ(contracted.topology.boundaryLoops, 11) << "the zero-length contraction keeps the hole";
  EXPECT_TRUE(contracted.topology.manifold);
  const auto [mapAfter, after] = remesh(true);
  EXPECT_GE(mapAfter.separatedBoundaryPieces, 1);
  EXPECT_EQ(after.topology.boundaryLoops, 11);
  EXPECT_LE(after.nonQuads, 9);
  EXPECT_TRUE(after.topology.manifold);
  EXPECT_EQ(after.topology.genus, 0);
  EXPECT_LT(after.hausdorff, 0.02);
  const auto [mapDefault, byDefault] = remesh(true, MiqOptions{}.separationSchedule);
  EXPECT_TRUE(byDefault.topology.manifold);
  std::printf("[ known ] beetle @2000, default schedule: %d of 11 boundary loops, %d non-quads, %d boundary rows\n",
              byDefault.topology.boundaryLoops, byDefault.nonQuads, mapDefault.separatedBoundaryPieces);
}

// Golden: the default (in-stiffening) schedule on beetle at 3000 quads. The small hole's
// two sides were kept apart, then an interior cone rounded onto the hole's boundary edge
// (a seam of the cone ends there): a zero-width sliver between the cone and the hole the
// extraction cannot build, so the hole merged with the outer boundary (10 of 11 loops).
// The cone rows (opt-in for now) keep such cones a grid step inside.
TEST(BoundarySeparation, BeetleDefaultScheduleWithConeRowsKeepsEveryBoundaryLoopAt3000) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("beetle.obj")).mesh;
  const FieldStage field = runFieldStage(mesh, {});
  MiqOptions options;
  options.targetFaces = 3000;
  options.boundarySeparation.separateCones = true;
  ASSERT_EQ(options.separationSchedule, SeparationSchedule::InStiffening);
  const MiqResult map = runMiqStage(mesh, field, options, false);
  const QuadMeshQuality quality = measureQuadMeshQuality(runQuadExtraction(mesh, map.map).quads, &mesh, {});
  ASSERT_EQ(quality.referenceTopology.boundaryLoops, 11);
  EXPECT_EQ(quality.topology.boundaryLoops, 11);
  EXPECT_LE(quality.nonQuads, 5);
  EXPECT_TRUE(quality.topology.manifold);
  EXPECT_EQ(quality.topology.genus, 0);
  EXPECT_LT(quality.hausdorff, 0.02);
}

// Golden: at 2000 quads the small hole's sides (at an angle, about 2.3 grid steps apart,
// outside the 2-step ball) round onto one iso-line under the default schedule; searching
// loops shorter than 12 target edges whole finds the pair, and with the cone rows the
// hole is kept (10 of 11 loops without the whole-loop search, the default for now: under
// PerPass it loses the hole again).
TEST(BoundarySeparation, BeetleWholeLoopSearchKeepsTheSmallHoleAt2000) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("beetle.obj")).mesh;
  const FieldStage field = runFieldStage(mesh, {});
  MiqOptions options;
  options.targetFaces = 2000;
  options.boundarySeparation.wholeLoopPerimeter = 12.0;
  options.boundarySeparation.separateCones = true;
  const MiqResult map = runMiqStage(mesh, field, options, false);
  const QuadMeshQuality quality = measureQuadMeshQuality(runQuadExtraction(mesh, map.map).quads, &mesh, {});
  ASSERT_EQ(quality.referenceTopology.boundaryLoops, 11);
  EXPECT_EQ(quality.topology.boundaryLoops, 11);
  EXPECT_LE(quality.nonQuads, 9);
  EXPECT_TRUE(quality.topology.manifold);
  EXPECT_EQ(quality.topology.genus, 0);
  EXPECT_LT(quality.hausdorff, 0.02);
}
