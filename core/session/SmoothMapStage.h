#pragma once
// The smooth path's map stage (issue 6): SmoothParametrizer's schedule, then the exact
// integer-grid finish. The CLI (`remesh --method smooth`), the tests and the viewer's
// optimizer panel call this instead of wiring the two twice.
#include "param/SmoothFinish.h"
#include "param/SmoothParametrizer.h"

namespace quadcage {

struct SmoothMapStageOptions {
  SmoothOptions smooth;
  SmoothFinishOptions finish;
};

struct SmoothMapStage {
  SmoothResult smooth;        // the continuous schedule (residuals before the finish)
  SmoothFinishResult finish;  // the exact map (finish.map), flips repaired
  CutGraph cut;
  double secondsSmooth = 0, secondsFinish = 0;
};

// Throws std::runtime_error when the finish solve fails.
SmoothMapStage runSmoothMapStage(const TriMesh& mesh, const SmoothMapStageOptions& options);

// The finish on a parametrizer's current state (the viewer: at any iteration).
SmoothFinishResult finishSmoothParametrizer(const TriMesh& mesh, const SmoothParametrizer& parametrizer,
                                            const SmoothFinishOptions& options = {});

}  // namespace quadcage
