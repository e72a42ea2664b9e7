// Stiffening weights (param/Stiffening.h) and the stiffening rounds of the MIQ map:
// the distortion measure, which faces each rule raises, and the early stop.
#include <gtest/gtest.h>

#include <algorithm>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "param/Stiffening.h"
#include "session/Pipeline.h"

using namespace quadcage;

TEST(Stiffening, DistortionIsZeroOnTheTargetAndAtLeastTwoWhenFolded) {
  EXPECT_EQ(stiffeningDistortion(0.5, 0.5, 0.5, false), 0.0);
  EXPECT_DOUBLE_EQ(stiffeningDistortion(1.0, 0.25, 0.5, false), 1.0 + 0.5);
  // Folded: tau = -1, so even a map of the target's size is 2 + its stretch away.
  EXPECT_DOUBLE_EQ(stiffeningDistortion(0.5, 0.5, 0.5, true), 4.0);
  EXPECT_DOUBLE_EQ(stiffeningDistortion(0.0, 0.0, 0.5, true), 2.0);
  EXPECT_GE(stiffeningDistortion(3.0, 1e-9, 0.5, true), 2.0);
}

// A patch whose distortion varies smoothly (as around a cone) with one folded face in a
// corner: the Laplacian rule raises faces all over the patch, the fold-neighbourhood rule
// exactly the folded face and its edge neighbours, by their distortion (capped).
TEST(Stiffening, FoldNeighbourhoodRaisesTheFoldAndItsRingOnly) {
  const TriMesh mesh = quadcage::test::makeGridPatch(6);
  std::vector<double> distortion(mesh.n_faces());
  std::vector<char> folded(mesh.n_faces(), 0);
  for (auto f : mesh.faces()) {
    const Vec3 c = (mesh.point(f.halfedge().from()) + mesh.point(f.halfedge().to()) +
                    mesh.point(f.halfedge().next().to())) / 3.0;
    distortion[f.idx()] = 0.8 * c[0] * c[0] + 0.3 * c[1];
  }
  const int fold = 14;
  folded[fold] = 1;
  distortion[fold] = 6.5;  // above the cap
  const double rate = 1.0, cap = 5.0;

  const std::vector<double> local =
      stiffeningIncrements(mesh, distortion, folded, StiffeningRule::FoldNeighbourhood, rate, cap);
  std::vector<char> ring(mesh.n_faces(), 0);
  ring[fold] = 1;
  for (auto g : OpenMesh::make_smart(mesh.face_handle(fold), mesh).faces()) ring[g.idx()] = 1;
  int raised = 0;
  for (auto f : mesh.faces()) {
    const size_t i = size_t(f.idx());
    if (!ring[i]) {
      EXPECT_EQ(local[i], 0.0) << "face " << i << " is neither folded nor next to a fold";
      continue;
    }
    ++raised;
    EXPECT_NEAR(local[i], std::min(rate * distortion[i], cap), 1e-6) << "face " << i;
  }
  EXPECT_EQ(local[size_t(fold)], cap);
  EXPECT_GE(raised, 3);

  const std::vector<double> laplacian =
      stiffeningIncrements(mesh, distortion, folded, StiffeningRule::DistortionLaplacian, rate, cap);
  int raisedAway = 0;
  for (auto f : mesh.faces())
    if (!ring[size_t(f.idx())] && laplacian[size_t(f.idx())] > 0) ++raisedAway;
  EXPECT_GT(raisedAway, int(mesh.n_faces()) / 2) << "the Laplacian rule raises faces far from any fold";
  // Both snap to 2^-20 (round-off in the map must not reach the weights).
  for (double w : local) EXPECT_EQ(w, std::ldexp(std::round(std::ldexp(w, 20)), -20));
}

namespace {
MiqResult camelheadMap(MiqOptions options) {
  const TriMesh mesh = loadTriMesh(quadcage::test::samplePath("camelhead.obj")).mesh;
  const FieldStage stage = runFieldStage(mesh, {});
  options.targetFaces = 2000;
  options.repairConeTurning = false;  // the stiffening's own map
  return runMiqStage(mesh, stage, options, false);
}
std::string roundsText(const std::vector<int>& flips) {
  std::string text;
  for (int f : flips) text += " " + std::to_string(f);
  return text;
}
}  // namespace

// camelhead @2000 folds after the first rounding; with the Laplacian rule its rounds go
// up and down (28 12 20 5 6 when this was written: the raise lands mostly on faces that
// do not fold and re-shapes the metric everywhere), with the fold-neighbourhood rule no
// round folds more than the one before it.
TEST(MiqMap, FoldNeighbourhoodStiffeningRoundsDoNotFoldMore) {
  MiqOptions options;
  options.stiffeningRule = StiffeningRule::FoldNeighbourhood;
  const MiqResult local = camelheadMap(options);
  ASSERT_GT(local.flippedBeforeStiffening, 0);
  ASSERT_GE(local.stiffeningFlips.size(), 3u);
  int previous = local.flippedBeforeStiffening;
  for (int flips : local.stiffeningFlips) {
    EXPECT_LE(flips, previous) << "rounds:" << roundsText(local.stiffeningFlips);
    previous = flips;
  }
  EXPECT_LE(local.flipped, std::min(local.flippedBeforeStiffening,
                                    *std::min_element(local.stiffeningFlips.begin(), local.stiffeningFlips.end())));
  const MiqResult laplacian = camelheadMap(MiqOptions{});
  std::printf("[ info ] camelhead @2000 flips per round: Laplacian rule%s, fold-neighbourhood rule%s\n",
              roundsText(laplacian.stiffeningFlips).c_str(), roundsText(local.stiffeningFlips).c_str());
}

// The early stop: the rounds are those of the full run up to the stop, which comes right
// after `patience` rounds in a row without fewer flips than the best before them; the
// kept map is the best of them.
TEST(MiqMap, StiffeningPatienceStopsWhenRoundsStopHelping) {
  MiqOptions allRounds;
  allRounds.stiffeningPatience = 0;
  const MiqResult full = camelheadMap(allRounds);
  ASSERT_EQ(full.stiffeningFlips.size(), size_t(allRounds.stiffeningRounds));
  for (int patience : {1, 2}) {
    SCOPED_TRACE("patience " + std::to_string(patience));
    MiqOptions options;
    options.stiffeningPatience = patience;
    const MiqResult stopped = camelheadMap(options);
    // Where the full run's rounds say it must stop.
    size_t expectedRounds = full.stiffeningFlips.size();
    int best = full.flippedBeforeStiffening, since = 0;
    for (size_t r = 0; r < full.stiffeningFlips.size(); ++r) {
      ++since;
      if (full.stiffeningFlips[r] < best) {
        best = full.stiffeningFlips[r];
        since = 0;
      }
      if (since >= patience || best == 0) {
        expectedRounds = r + 1;
        break;
      }
    }
    ASSERT_EQ(stopped.stiffeningFlips.size(), expectedRounds) << "full rounds:" << roundsText(full.stiffeningFlips);
    EXPECT_TRUE(std::equal(stopped.stiffeningFlips.begin(), stopped.stiffeningFlips.end(), full.stiffeningFlips.begin()));
    int kept = stopped.flippedBeforeStiffening;
    for (int flips : stopped.stiffeningFlips) kept = std::min(kept, flips);
    EXPECT_LE(stopped.flipped, kept);
    EXPECT_EQ(stopped.stiffeningRoundsUsed, int(expectedRounds));
  }
}
