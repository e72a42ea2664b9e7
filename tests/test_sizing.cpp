// Curvature-adaptive quad sizes (param/SizingField.h) and the MIQ map's per-face target
// density: normalised to the requested quad count, bounded by the ratio, denser where
// the surface bends, exact on a flat patch, and an end-to-end cage that is still clean
// and closer to the surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "field/SurfaceGeometry.h"
#include "mesh/MeshIO.h"
#include "param/SizingField.h"
#include "quality/MapQuality.h"
#include "quality/QuadMeshQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

using namespace quadcage;

namespace {

double meanSquareDensity(const SurfaceGeometry& geometry, const SizingField& sizing) {
  double area = 0, weighted = 0;
  for (size_t f = 0; f < sizing.faceDensity.size(); ++f) {
    area += geometry.frames[f].area;
    weighted += geometry.frames[f].area * sizing.faceDensity[f] * sizing.faceDensity[f];
  }
  return weighted / area;
}

}  // namespace

TEST(SizingField, FlatPatchAndRatioOneAreUniform) {
  TriMesh flat = quadcage::test::makeGridPatch(8);
  SurfaceGeometry geometry = computeSurfaceGeometry(flat);
  for (double d : curvatureSizingField(flat, geometry, 0.25).faceDensity) EXPECT_EQ(d, 1.0);
  TriMesh kitten = loadTriMesh(quadcage::test::samplePath("kitten.obj")).mesh;
  SurfaceGeometry kg = computeSurfaceGeometry(kitten);
  SizingOptions one;
  one.maxRatio = 1;
  for (double d : curvatureSizingField(kitten, kg, 5.0, one).faceDensity) EXPECT_EQ(d, 1.0);
}

TEST(SizingField, KeepsTheQuadBudgetAndTheRatioAndIsDenserWhereItBends) {
  // A torus: the inner equator (curvature 1/r + 1/(R - r) along the tube's circle
  // direction) bends more than the outer one.
  const double R = 3, r = 1;
  TriMesh torus = quadcage::test::makeTorus(R, r, 96, 48);
  SurfaceGeometry geometry = computeSurfaceGeometry(torus);
  SizingOptions options;
  options.maxRatio = 4;
  SizingField sizing = curvatureSizingField(torus, geometry, 0.5, options);
  ASSERT_EQ(sizing.faceDensity.size(), torus.n_faces());
  EXPECT_NEAR(meanSquareDensity(geometry, sizing), 1.0, 1e-12);
  const auto [lo, hi] = std::minmax_element(sizing.faceDensity.begin(), sizing.faceDensity.end());
  EXPECT_GT(*lo, 0.0);
  EXPECT_LE(*hi / *lo, options.maxRatio * (1 + 1e-12));
  EXPECT_NEAR(sizing.smallestEdgeFactor, 1 / *hi, 1e-12);
  EXPECT_NEAR(sizing.largestEdgeFactor, 1 / *lo, 1e-12);
  double inner = 0, outer = 0;
  int innerCount = 0, outerCount = 0;
  for (auto f : torus.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : f.vertices()) c += torus.point(v) / 3.0;
    const double radial = std::hypot(c[0], c[1]);
    if (radial < R - 0.8 * r) inner += sizing.faceDensity[f.idx()], ++innerCount;
    if (radial > R + 0.8 * r) outer += sizing.faceDensity[f.idx()], ++outerCount;
  }
  ASSERT_GT(innerCount, 0);
  ASSERT_GT(outerCount, 0);
  EXPECT_GT(inner / innerCount, 1.05 * (outer / outerCount));
}

TEST(SizingField, BadOptionsAreRefused) {
  TriMesh flat = quadcage::test::makeGridPatch(4);
  SurfaceGeometry geometry = computeSurfaceGeometry(flat);
  SizingOptions below;
  below.maxRatio = 0.5;
  EXPECT_THROW(curvatureSizingField(flat, geometry, 0.25, below), std::invalid_argument);
  EXPECT_THROW(curvatureSizingField(flat, geometry, 0.0), std::invalid_argument);
  MiqOptions miq;
  miq.edgeLength = 0.25;
  miq.faceDensity.assign(3, 1.0);  // not one per face
  FieldStage stage = runFieldStage(flat, {});
  EXPECT_THROW(runMiqStage(flat, stage, miq, false), std::invalid_argument);
}

TEST(MiqMap, FlatSquareWithDensityTwoIsTheIdentityAtTwiceTheScale) {
  // Density 2 everywhere on the unit square at edge length 1/2 is the map of edge length
  // 1/4: u = 4x + c, zero energy, 16 grid cells.
  TriMesh square = quadcage::test::makeGridPatch(8);
  FieldStage stage = runFieldStage(square, {});
  MiqOptions options;
  options.edgeLength = 0.5;
  options.faceDensity.assign(square.n_faces(), 2.0);
  MiqResult map = runMiqStage(square, stage, options, false);
  EXPECT_NEAR(map.energy, 0.0, 1e-12);
  EXPECT_EQ(map.flipped, 0);
  double area = 0;
  for (auto f : square.faces()) area += std::fabs(uvSignedArea(square, map.map, f));
  EXPECT_NEAR(area, 16.0, 1e-9);
  MapQuality quality = measureMapQuality(square, map.map, stage.singularVertices);
  EXPECT_LE(quality.seamlessResidual, 1e-9);
  EXPECT_LE(quality.integerResidual, 1e-9);
}

TEST(Remesh, AdaptiveKittenAt500QuadsIsCleanAndCloser) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("kitten.obj")).mesh;
  FieldStageOptions fieldOptions;
  fieldOptions.constraints.alignToFeatures = true;
  FieldStage stage = runFieldStage(mesh, fieldOptions);
  double hausdorff[2] = {0, 0};
  for (int adaptive = 0; adaptive < 2; ++adaptive) {
    MiqOptions miq;
    miq.targetFaces = 500;
    if (adaptive) miq.faceDensity = curvatureSizingField(mesh, stage.geometry, miqEdgeLength(stage.geometry, miq)).faceDensity;
    MapStage map = runMapStage(mesh, stage, miq, false);
    ASSERT_EQ(map.miq.flipped, 0);
    QuadExtractionStage quads = runQuadExtraction(mesh, map.miq.map);
    QuadMeshQuality quality = measureQuadMeshQuality(quads.quads, &mesh, {});
    EXPECT_TRUE(quads.report.clean());
    EXPECT_EQ(quality.nonQuads, 0);
    EXPECT_TRUE(quality.topology.manifold);
    EXPECT_EQ(quality.topology.genus, quality.referenceTopology.genus);
    EXPECT_NEAR(quality.topology.faces, 500, 0.15 * 500);
    EXPECT_EQ(quality.nearDegenerateQuads, 0);
    hausdorff[adaptive] = quality.hausdorff;
  }
  std::printf("[ info ] kitten @500 Hausdorff: uniform %.4f, adaptive %.4f of the diagonal\n", hausdorff[0], hausdorff[1]);
  EXPECT_LT(hausdorff[1], 0.85 * hausdorff[0]);
}
