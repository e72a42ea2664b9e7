// The viewer's cross-field draw data (viewer/FieldData.cpp) without a window: which
// faces get a cross, the levels of detail, and that what is drawn matches what core
// computed. FieldData.cpp only needs core, so it is compiled into this test directly
// (the viewer is an executable, not a library).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <vector>

#include "../viewer/FieldData.cpp"  // NOLINT(bugprone-suspicious-include)
#include "TestPaths.h"
#include "mesh/MeshIO.h"

namespace {

using quadcage::Vec3;
using quadcage::viewer::chooseCrossFaces;
using quadcage::viewer::computeFieldView;
using quadcage::viewer::FieldOutput;
using quadcage::viewer::kSegmentFloats;

// Centroids of an n x n grid of unit cells in the plane z = 0 (two "faces" per cell,
// at the same spot, like the two triangles of a quad).
void grid(int n, std::vector<Vec3>* centroids, std::vector<double>* areas) {
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      for (int k = 0; k < 2; ++k) {
        centroids->push_back(Vec3(x + 0.3 + 0.4 * k, y + 0.3 + 0.4 * k, 0.0));
        areas->push_back(0.5);
      }
}

TEST(ViewerFieldData, SmallMeshesGetACrossOnEveryFace) {
  std::vector<Vec3> c;
  std::vector<double> a;
  grid(10, &c, &a);
  double cell = -1;
  const std::vector<int> faces = chooseCrossFaces(c, a, 1000, 0.0, &cell);
  ASSERT_EQ(faces.size(), c.size());
  EXPECT_EQ(cell, 0.0);
  for (size_t i = 0; i < faces.size(); ++i) EXPECT_EQ(faces[i], static_cast<int>(i));
}

TEST(ViewerFieldData, BigMeshesGetAnEvenDeterministicSubsetWithinTheBudget) {
  std::vector<Vec3> c;
  std::vector<double> a;
  grid(200, &c, &a);  // 80000 faces
  const size_t budget = 5000;
  double cell = 0;
  const std::vector<int> faces = chooseCrossFaces(c, a, budget, 0.0, &cell);
  EXPECT_LE(faces.size(), budget);
  EXPECT_GE(faces.size(), budget * 7 / 10) << "the subset should use most of the budget";
  EXPECT_GT(cell, 0.0);
  EXPECT_TRUE(std::is_sorted(faces.begin(), faces.end()));
  EXPECT_EQ(std::set<int>(faces.begin(), faces.end()).size(), faces.size());
  EXPECT_EQ(chooseCrossFaces(c, a, budget, 0.0), faces) << "not deterministic";

  // Evenly spread: every quarter of the square gets about a quarter of the crosses.
  int quarter[4] = {0, 0, 0, 0};
  for (int f : faces) quarter[(c[f][0] < 100 ? 0 : 1) + (c[f][1] < 100 ? 0 : 2)]++;
  for (int q : quarter) {
    EXPECT_GT(q, static_cast<int>(faces.size()) / 5);
    EXPECT_LT(q, static_cast<int>(faces.size()) * 3 / 10);
  }
  // ... and no two chosen crosses closer than a fraction of the cell.
  std::vector<Vec3> chosen;
  for (int f : faces) chosen.push_back(c[f]);
  std::sort(chosen.begin(), chosen.end(), [](const Vec3& p, const Vec3& q) { return p[0] < q[0]; });
  double closest = 1e30;
  for (size_t i = 0; i < chosen.size(); ++i)
    for (size_t j = i + 1; j < chosen.size() && chosen[j][0] - chosen[i][0] < closest; ++j)
      closest = std::min(closest, (chosen[j] - chosen[i]).norm());
  EXPECT_GT(closest, 0.3 * cell);
}

TEST(ViewerFieldData, SpotDrawsWhatCoreComputed) {
  const quadcage::TriMeshLoad load = quadcage::loadTriMesh(quadcage::test::samplePath("spot.obj"));
  const FieldOutput out = computeFieldView(load.mesh, {});
  ASSERT_EQ(out.faces, load.mesh.n_faces());
  EXPECT_NEAR(out.indexSum, 2.0, 1e-6);  // Euler characteristic of a sphere
  EXPECT_EQ(static_cast<int>(out.draw.singularityCount()), out.singularities);
  int counted = 0, valence3 = 0, valence5 = 0;
  for (const auto& c : out.counts) {
    counted += c.count;
    if (!c.boundary && c.index4 == 1) valence3 = c.count;
    if (!c.boundary && c.index4 == -1) valence5 = c.count;
  }
  EXPECT_EQ(counted, out.singularities);
  EXPECT_EQ(valence3 - valence5 >= 8, true) << "index sum 2 needs eight more valence-3 than valence-5";
  EXPECT_EQ(out.draw.cutSegments(), static_cast<size_t>(out.diskCutEdges + out.singularityCutEdges));
  EXPECT_GT(out.draw.cutSegments(), 0u);

  // Level 0: a cross (two segments) on every face; further levels thinner and coarser.
  ASSERT_FALSE(out.draw.crossLevels.empty());
  EXPECT_EQ(out.draw.crossFaces, out.faces);
  EXPECT_EQ(out.draw.crossLevels[0].segments, 2 * out.faces);
  for (size_t l = 1; l < out.draw.crossLevels.size(); ++l) {
    const auto& previous = out.draw.crossLevels[l - 1];
    const auto& level = out.draw.crossLevels[l];
    EXPECT_EQ(level.firstSegment, previous.firstSegment + previous.segments);
    EXPECT_LT(level.segments, previous.segments);
    EXPECT_GT(level.spacing, previous.spacing);
  }
  const auto& last = out.draw.crossLevels.back();
  EXPECT_EQ(last.firstSegment + last.segments, out.draw.crossSegments());

  // Crosses are two perpendicular segments of equal length through one point.
  const std::vector<float>& s = out.draw.crosses;
  for (size_t i = 0; i + 1 < out.draw.crossLevels[0].segments; i += 2) {
    const float* p = &s[kSegmentFloats * i];
    const float* q = &s[kSegmentFloats * (i + 1)];
    float u[3], v[3], mu[3], mv[3];
    for (int k = 0; k < 3; ++k) {
      u[k] = p[3 + k] - p[k];
      v[k] = q[3 + k] - q[k];
      mu[k] = 0.5f * (p[3 + k] + p[k]);
      mv[k] = 0.5f * (q[3 + k] + q[k]);
    }
    const float uu = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    const float vv = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    const float uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
    ASSERT_GT(uu, 0.0f);
    ASSERT_NEAR(uu, vv, 1e-3f * uu);
    ASSERT_LT(std::fabs(uv), 1e-3f * uu);
    for (int k = 0; k < 3; ++k) ASSERT_NEAR(mu[k], mv[k], 1e-5f);
  }
}

TEST(ViewerFieldData, TheCrossBudgetLimitsLevelZero) {
  const quadcage::TriMeshLoad load = quadcage::loadTriMesh(quadcage::test::samplePath("spot.obj"));
  const FieldOutput out = computeFieldView(load.mesh, {}, 1000);
  EXPECT_LE(out.draw.crossFaces, 1000u);
  EXPECT_GE(out.draw.crossFaces, 700u);
  EXPECT_EQ(out.draw.crossLevels[0].segments, 2 * out.draw.crossFaces);
}

TEST(ViewerFieldData, ConstraintSwitchesReachCore) {
  const quadcage::TriMeshLoad load = quadcage::loadTriMesh(quadcage::test::samplePath("fandisk.obj"));
  quadcage::viewer::FieldSettings settings;
  const FieldOutput with = computeFieldView(load.mesh, settings, 2000);
  settings.features = false;
  settings.curvature = false;
  const FieldOutput without = computeFieldView(load.mesh, settings, 2000);
  EXPECT_GT(with.constraintFeature, 0);
  EXPECT_GT(with.featureEdges, 0);
  EXPECT_EQ(without.constraintFeature, 0);
  EXPECT_EQ(without.constraintCurvature, 0);
  EXPECT_EQ(without.draw.featureSegments(), 0u);
}

// The field panel's "cancel close pairs": spot at 2500 quads has opposite pairs closer
// than 3 target edges; the preview shows the field core's remesh --cancel-pairs 3
// computes (fewer singularities, the same ones), the complex solver cancels nothing,
// and the map's scale is part of the settings only with cancellation on.
TEST(ViewerFieldData, CancelClosePairsReachesCore) {
  const quadcage::TriMeshLoad load = quadcage::loadTriMesh(quadcage::test::samplePath("spot.obj"));
  quadcage::viewer::FieldSettings settings;
  EXPECT_EQ(settings.cancelPairs, static_cast<float>(quadcage::defaultPairCancellationDistance));  // remesh's
  settings.mapFaces = 2500;
  settings.cancelPairs = 0;
  const FieldOutput plain = computeFieldView(load.mesh, settings, 2000);
  EXPECT_EQ(plain.cancelledPairs, 0);
  EXPECT_EQ(plain.singularitiesBeforeCancellation, plain.singularities);
  settings.cancelPairs = 3;
  const FieldOutput cancelled = computeFieldView(load.mesh, settings, 2000);
  EXPECT_GT(cancelled.cancelledPairs, 0);
  EXPECT_EQ(cancelled.singularitiesBeforeCancellation, plain.singularities);
  // Fewer, not exactly 2 per pair fewer: the re-solve may move a cone next to a ball.
  EXPECT_LT(cancelled.singularities, plain.singularities);
  EXPECT_EQ(cancelled.draw.singularityCount(), static_cast<size_t>(cancelled.singularities));
  EXPECT_TRUE(cancelled.cancellationMessage.empty()) << cancelled.cancellationMessage;
  quadcage::FieldStageOptions options = quadcage::viewer::fieldStageOptions(settings);
  quadcage::FieldStage core = quadcage::runFieldStage(load.mesh, options);
  quadcage::MiqOptions miq;
  miq.targetFaces = 2500;
  quadcage::PairCancellationOptions cancel;
  cancel.distance = 3;
  quadcage::cancelCloseSingularPairs(load.mesh, core, options, miq, cancel);
  EXPECT_EQ(cancelled.singularities, static_cast<int>(core.singularVertices.size()));
  EXPECT_EQ(cancelled.cancelledPairs, static_cast<int>(core.cancellation.plan.pairs.size()));
  EXPECT_EQ(cancelled.energy, core.field.energy);

  quadcage::viewer::FieldSettings other = settings;
  other.mapFaces = 1000;
  EXPECT_NE(other, settings) << "the scale sets h";
  other.cancelPairs = 0;
  quadcage::viewer::FieldSettings off = settings;
  off.cancelPairs = 0;
  EXPECT_EQ(other, off) << "without cancellation the scale does not matter";

  settings.solver = quadcage::FieldSolverKind::Complex;
  const FieldOutput complex = computeFieldView(load.mesh, settings, 2000);
  EXPECT_EQ(complex.cancelledPairs, 0);
  EXPECT_EQ(complex.singularitiesBeforeCancellation, complex.singularities);
}

}  // namespace
