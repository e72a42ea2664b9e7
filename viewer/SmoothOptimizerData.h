#pragma once
// What the viewer's smooth optimizer panel shows of a SmoothParametrizer (issue 6 item
// 6), without GL: the map as per-corner draw data (ParamData.h: the checkerboard
// shader), the energy curves for ImGui::PlotLines, the flipped-triangle count and the
// stage. Built on the optimizer's worker thread after every iteration.
#include <string>
#include <vector>

#include "ParamData.h"
#include "param/SmoothFinish.h"
#include "param/SmoothParametrizer.h"

namespace quadcage::viewer {

// log10 of the weighted energies per iteration (PlotLines wants floats; the terms span
// many decades). Terms that are zero are drawn at kSmoothPlotFloor.
inline constexpr float kSmoothPlotFloor = -12.0f;
struct SmoothEnergySeries {
  std::vector<float> total, dirichlet, angle, length, translation, singularity, direction;
  size_t size() const { return total.size(); }
};
// The last `maxPoints` iterations of `history`.
SmoothEnergySeries smoothEnergySeries(const std::vector<SmoothIteration>& history, size_t maxPoints = 1000);

struct SmoothSnapshot {
  ParamDrawData draw;          // the current map (or the finished one when `exact`)
  SmoothEnergySeries series;
  int iterations = 0;          // all step()s so far
  int stage = 0, stageCount = 0;
  std::string stageName;
  bool finished = false;       // schedule done
  SmoothWeights weights;       // in effect for the next iteration
  SmoothTerms terms;           // weighted, current
  SmoothResiduals residuals;
  int flipped = 0;             // triangles with det J <= 0 in the drawn map (the iterates: always 0)
  int maxFlippedIterate = 0;   // over all accepted iterates
  double minDet = 0;           // of the last iterate
  double edgeLength = 0;
  // Last iteration's split (ms).
  double msAssembly = 0, msFactorization = 0, msSolve = 0, msLineSearch = 0;
  // The exact finish, when asked for.
  bool exact = false;
  int exactCones = 0, exactFlippedBeforeRepair = 0;
  double exactSeamless = 0, exactInteger = 0;
};

// Pure (no GL): the snapshot of the parametrizer's current state.
SmoothSnapshot makeSmoothSnapshot(const TriMesh& mesh, const SmoothParametrizer& parametrizer,
                                  const std::vector<SmoothStage>& stages);

// The exact finish's map drawn instead of the iterate (the panel's "Finish" button).
void showExactFinish(const TriMesh& mesh, const SmoothFinishResult& finish, SmoothSnapshot& snapshot);

// The parametrizer options the panel uses (default schedule, Eigen's simplicial LL^T).
SmoothOptions smoothPanelOptions(int targetFaces, double edgeLength = 0.0);

// What --smooth shows: the panel's optimizer after `iterations` Newton steps (< 0: the
// whole schedule), then optionally the exact finish. Synchronous, no GL.
struct SmoothViewSettings {
  int targetFaces = 2000;
  int iterations = -1;
  bool finish = false;
};
SmoothSnapshot computeSmoothView(const TriMesh& mesh, const SmoothViewSettings& settings);

}  // namespace quadcage::viewer
