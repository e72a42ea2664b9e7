// The viewer's smooth optimizer panel without a window: the snapshot data (map draw
// data, energy curves, flipped count, weights) and the worker thread's protocol (a
// single step is one iteration, a weight change takes effect at the next one).
// SmoothOptimizerData.cpp and SmoothOptimizer.cpp only need core and ParamData.cpp
// (compiled into viewer_param_data.cpp), so they are compiled in here directly.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "../viewer/SmoothOptimizer.cpp"      // NOLINT(bugprone-suspicious-include)
#include "../viewer/SmoothOptimizerData.cpp"  // NOLINT(bugprone-suspicious-include)
#include "TestPaths.h"
#include "mesh/MeshIO.h"

using namespace quadcage;
using namespace quadcage::viewer;

namespace {

TriMesh bob() { return loadTriMesh(quadcage::test::samplePath("bob_small.obj")).mesh; }

// Polls until a snapshot with at least `iterations` iterations arrived (or 60 s).
bool waitFor(SmoothOptimizer& o, int iterations) {
  auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    o.poll();
    if (o.snapshot() && o.snapshot()->iterations >= iterations && !o.busy()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

}  // namespace

TEST(ViewerSmoothData, SnapshotMatchesTheParametrizer) {
  TriMesh mesh = bob();
  SmoothOptions options;
  options.targetFaces = 200;
  SmoothParametrizer p(mesh, options);
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(p.step());
  SmoothSnapshot s = makeSmoothSnapshot(mesh, p, defaultSmoothSchedule());
  EXPECT_EQ(s.draw.triangleCount(), mesh.n_faces());
  EXPECT_EQ(s.flipped, 0);
  EXPECT_EQ(s.maxFlippedIterate, 0);
  EXPECT_GT(s.minDet, 0.0);
  EXPECT_EQ(s.iterations, 3);
  ASSERT_EQ(s.series.size(), 3u);
  EXPECT_NEAR(s.series.total.back(), std::log10(p.history().back().energy), 1e-5);
  EXPECT_EQ(s.series.angle.front(), kSmoothPlotFloor);  // the plain stage: seam terms off
  EXPECT_EQ(s.stageCount, static_cast<int>(defaultSmoothSchedule().size()));
  EXPECT_EQ(s.stageName, defaultSmoothSchedule()[p.stage()].name);
  // The drawn uvs are the parametrizer's map.
  IntegerGridMap map = p.map();
  auto h = mesh.face_handle(0).is_valid() ? OpenMesh::make_smart(mesh.halfedge_handle(mesh.face_handle(0)), mesh)
                                          : OpenMesh::SmartHalfedgeHandle();
  EXPECT_FLOAT_EQ(s.draw.uvs[0], static_cast<float>(map.cornerUv[h.prev().idx()][0]));
  EXPECT_FLOAT_EQ(s.draw.uvs[3], static_cast<float>(map.cornerUv[h.idx()][1]));
  // At most maxPoints of the history.
  EXPECT_EQ(smoothEnergySeries(p.history(), 2).size(), 2u);
}

TEST(ViewerSmoothData, WorkerStepsOnceAndAppliesWeightsAtTheNextIteration) {
  auto mesh = std::make_shared<const TriMesh>(bob());
  SmoothOptimizer o(mesh);
  o.restart({200, 0.0});
  ASSERT_TRUE(waitFor(o, 0));
  EXPECT_EQ(o.snapshot()->iterations, 0);
  o.step();
  ASSERT_TRUE(waitFor(o, 1));
  EXPECT_EQ(o.snapshot()->iterations, 1);  // one step, then paused
  SmoothWeights w = o.snapshot()->weights;
  w.angle = 0.25;
  w.length = 0.5;
  o.setWeights(w);
  o.step();
  ASSERT_TRUE(waitFor(o, 2));
  EXPECT_EQ(o.snapshot()->iterations, 2);
  EXPECT_DOUBLE_EQ(o.snapshot()->weights.angle, 0.25);
  EXPECT_DOUBLE_EQ(o.snapshot()->weights.length, 0.5);
  EXPECT_EQ(o.snapshot()->flipped, 0);
  // Run, pause: iterations only grow, never a flipped iterate.
  o.run();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  o.pause();
  ASSERT_TRUE(waitFor(o, 2));
  EXPECT_GE(o.snapshot()->iterations, 2);
  EXPECT_EQ(o.snapshot()->maxFlippedIterate, 0);
  // The exact finish of the current state is drawn instead.
  o.finish();
  auto start = std::chrono::steady_clock::now();
  while ((!o.snapshot() || !o.snapshot()->exact) && std::chrono::steady_clock::now() - start < std::chrono::seconds(60)) {
    o.poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(o.snapshot()->exact) << o.error();
  EXPECT_LE(o.snapshot()->exactSeamless, 1e-9);
  EXPECT_LE(o.snapshot()->exactInteger, 1e-9);
}
