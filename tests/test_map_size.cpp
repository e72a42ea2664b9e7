// The map's size against the request (param/MapSize.h, runMapStage): h scaled from the
// relaxed map's area before the rounding, and a map that still misses the requested
// quad count by more than the tolerance solved once more at a corrected edge length.
#include <gtest/gtest.h>

#include <cmath>

#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"

using namespace quadcage;

namespace {

struct SizedRun {
  TriMesh mesh;
  FieldStage stage;
  MapStage map;
};

SizedRun runSized(const char* file, int faces, MapSizeOptions size, bool features = false) {
  SizedRun run;
  run.mesh = loadTriMesh(quadcage::test::samplePath(file)).mesh;
  run.stage = runFieldStage(run.mesh, {});  // features: the field follows them anyway
  MiqOptions options;
  options.targetFaces = faces;
  run.map = runMapStage(run.mesh, run.stage, options, features, {}, size);
  return run;
}

MapSizeOptions noPrescale() {
  MapSizeOptions size;
  size.relaxedTolerance = 0;
  return size;
}

void expectIntegerGridMap(const SizedRun& run) {
  const MapQuality quality = measureMapQuality(run.mesh, run.map.miq.map, run.stage.singularVertices);
  EXPECT_LE(quality.seamlessResidual, 1e-9);
  EXPECT_LE(quality.integerResidual, 1e-9);
}

}  // namespace

TEST(MapSize, RequestedAreaIsTheFaceCountAndScalesWithDensity) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh;
  const SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  MiqOptions options;
  options.targetFaces = 1234;
  EXPECT_NEAR(requestedMapArea(geometry, options), 1234.0, 1e-6);
  options.faceDensity.assign(mesh.n_faces(), 2.0);  // quads half as long: four times as many
  EXPECT_NEAR(requestedMapArea(geometry, options), 4 * 1234.0, 1e-5);
  // The edge length that scales an area onto the request: area ~ 1 / h^2.
  EXPECT_NEAR(edgeLengthForArea(2.0, 81.0, 100.0), 1.8, 1e-12);
  EXPECT_DOUBLE_EQ(edgeLengthForArea(2.0, 0.0, 100.0), 2.0);  // nothing to scale
  MapSizeOptions size;
  EXPECT_TRUE(mapSizeMisses(850, 1000, size));
  EXPECT_FALSE(mapSizeMisses(950, 1000, size));
  EXPECT_TRUE(mapSizeMisses(1150, 1000, size));
  size.tolerance = 0;
  EXPECT_FALSE(mapSizeMisses(500, 1000, size));  // off
}

// camelhead's map comes out 14% small at 2000 quads (its field turns a lot around the
// eyes and the open neck); without the prescale from the relaxed map, the second solve
// (the fallback) brings it within the tolerance.
TEST(MapSize, SmallMapIsSolvedAgainNearTheRequest) {
  MapSizeOptions off = noPrescale();
  off.tolerance = 0;
  const SizedRun first = runSized("camelhead.obj", 2000, off);
  EXPECT_FALSE(first.map.size.solved);
  EXPECT_FALSE(first.map.size.prescaled);
  EXPECT_GT(std::fabs(first.map.size.firstArea / 2000.0 - 1), 0.1) << first.map.size.firstArea;

  const SizedRun sized = runSized("camelhead.obj", 2000, noPrescale());
  const MapSizeCorrection& size = sized.map.size;
  EXPECT_TRUE(size.solved);
  EXPECT_TRUE(size.kept);
  EXPECT_DOUBLE_EQ(size.firstArea, first.map.size.firstArea);  // the same first map
  EXPECT_LT(size.correctedEdgeLength, size.firstEdgeLength);     // smaller quads for a small map
  EXPECT_LE(std::fabs(size.correctedArea / 2000.0 - 1), 0.1) << size.correctedArea;
  EXPECT_NEAR(mapAreaInCells(sized.mesh, sized.map.miq.map), size.correctedArea, 1e-9 * size.correctedArea);
  EXPECT_DOUBLE_EQ(sized.map.miq.map.scale, 1.0 / size.correctedEdgeLength);
  EXPECT_DOUBLE_EQ(sized.map.miq.edgeLength, size.correctedEdgeLength);
  expectIntegerGridMap(sized);  // still an integer-grid map
}

// The same miss is already in camelhead's relaxed map (15% small): h scaled from it
// before the rounding brings the first map within the tolerance, no second solve.
TEST(MapSize, RelaxedMapScalesTheEdgeLengthBeforeTheRounding) {
  const SizedRun sized = runSized("camelhead.obj", 2000, {});
  const MapSizeCorrection& size = sized.map.size;
  EXPECT_TRUE(size.prescaled);
  EXPECT_FALSE(size.solved);
  EXPECT_GT(std::fabs(size.relaxedArea / size.requestedArea - 1), 0.1) << size.relaxedArea;
  EXPECT_LE(std::fabs(size.firstArea / size.requestedArea - 1), 0.05) << size.firstArea;
  EXPECT_EQ(sized.map.miq.prescaledFrom, size.firstEdgeLength * std::sqrt(size.requestedArea / size.relaxedArea))
      << "h asked for";
  EXPECT_DOUBLE_EQ(size.firstEdgeLength,
                   edgeLengthForArea(sized.map.miq.prescaledFrom, size.relaxedArea, size.requestedArea));
  EXPECT_DOUBLE_EQ(sized.map.miq.map.scale, 1.0 / size.firstEdgeLength);
  EXPECT_NEAR(mapAreaInCells(sized.mesh, sized.map.miq.map), size.firstArea, 1e-9 * size.firstArea);
  expectIntegerGridMap(sized);
}

// The prescale is exact: the relaxed map is linear in 1/h and the stiffening weights are
// scale-free, so the map prescaled from the h asked for is the map asked at the scaled h
// directly, bit for bit.
TEST(MapSize, PrescaledMapIsTheMapAtTheScaledEdgeLength) {
  MapSizeOptions prescaleOnly;
  prescaleOnly.tolerance = 0;
  const SizedRun prescaled = runSized("camelhead.obj", 2000, prescaleOnly);
  ASSERT_TRUE(prescaled.map.size.prescaled);

  SizedRun direct;
  direct.mesh = prescaled.mesh;
  direct.stage = prescaled.stage;
  MiqOptions options;
  options.edgeLength = prescaled.map.miq.edgeLength;
  MapSizeOptions off = noPrescale();
  off.tolerance = 0;
  direct.map = runMapStage(direct.mesh, direct.stage, options, false, {}, off);
  EXPECT_FALSE(direct.map.size.prescaled);
  EXPECT_EQ(direct.map.miq.edgeLength, prescaled.map.miq.edgeLength);
  EXPECT_EQ(direct.map.miq.flipped, prescaled.map.miq.flipped);
  EXPECT_EQ(direct.map.miq.stiffeningFlips, prescaled.map.miq.stiffeningFlips);
  ASSERT_EQ(direct.map.miq.map.cornerUv.size(), prescaled.map.miq.map.cornerUv.size());
  EXPECT_TRUE(direct.map.miq.map.cornerUv == prescaled.map.miq.map.cornerUv);
}

// fandisk with its feature edges on iso-lines: the relaxed map is 13% small at 2000
// quads (deckel's, not bundled: 26%); the prescale alone lands the rounded map within
// the tolerance.
TEST(MapSize, PrescaleBringsTheFeatureMapWithinTolerance) {
  const SizedRun sized = runSized("fandisk.obj", 2000, {}, true);
  const MapSizeCorrection& size = sized.map.size;
  EXPECT_TRUE(size.prescaled);
  EXPECT_FALSE(size.solved);
  EXPECT_GT(std::fabs(size.relaxedArea / size.requestedArea - 1), 0.1) << size.relaxedArea;
  EXPECT_LE(std::fabs(size.firstArea / size.requestedArea - 1), 0.1) << size.firstArea;
  expectIntegerGridMap(sized);
}

// A map within the tolerance is the map of one solve, bit for bit.
TEST(MapSize, MapWithinToleranceIsNotSolvedAgain) {
  MapSizeOptions off = noPrescale();
  off.tolerance = 0;
  const SizedRun plain = runSized("spot.obj", 2000, off);
  const SizedRun sized = runSized("spot.obj", 2000, {});
  EXPECT_FALSE(sized.map.size.solved);
  EXPECT_FALSE(sized.map.size.prescaled);  // its relaxed map is 6% small
  EXPECT_LE(std::fabs(sized.map.size.firstArea / sized.map.size.requestedArea - 1), 0.1);
  ASSERT_EQ(plain.map.miq.map.cornerUv.size(), sized.map.miq.map.cornerUv.size());
  EXPECT_TRUE(plain.map.miq.map.cornerUv == sized.map.miq.map.cornerUv);
  EXPECT_DOUBLE_EQ(plain.map.miq.map.scale, sized.map.miq.map.scale);
}
