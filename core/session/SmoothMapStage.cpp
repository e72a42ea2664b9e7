#include "session/SmoothMapStage.h"

#include <chrono>
#include <stdexcept>

namespace quadcage {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

SmoothFinishResult finishSmoothParametrizer(const TriMesh& mesh, const SmoothParametrizer& parametrizer,
                                            const SmoothFinishOptions& options) {
  return finishSmoothMap(mesh, parametrizer.cut(), parametrizer.map(), options);
}

SmoothMapStage runSmoothMapStage(const TriMesh& mesh, const SmoothMapStageOptions& options) {
  SmoothMapStage stage;
  auto t = Clock::now();
  SmoothParametrizer parametrizer(mesh, options.smooth);
  stage.smooth = parametrizer.run();
  stage.cut = parametrizer.cut();
  stage.secondsSmooth = since(t);
  t = Clock::now();
  stage.finish = finishSmoothMap(mesh, stage.cut, stage.smooth.map, options.finish);
  stage.secondsFinish = since(t);
  if (!stage.finish.success) throw std::runtime_error("smooth map: " + stage.finish.message);
  return stage;
}

}  // namespace quadcage
