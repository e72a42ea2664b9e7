#include "SmoothOptimizerData.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadcage::viewer {

namespace {
float logEnergy(double e) { return e > 0 && std::isfinite(e) ? std::max(kSmoothPlotFloor, static_cast<float>(std::log10(e))) : kSmoothPlotFloor; }
}  // namespace

SmoothEnergySeries smoothEnergySeries(const std::vector<SmoothIteration>& history, size_t maxPoints) {
  SmoothEnergySeries s;
  const size_t first = history.size() > maxPoints ? history.size() - maxPoints : 0;
  for (size_t i = first; i < history.size(); ++i) {
    const SmoothTerms& t = history[i].terms;
    s.total.push_back(logEnergy(history[i].energy));
    s.dirichlet.push_back(logEnergy(t.dirichlet));
    s.angle.push_back(logEnergy(t.angle));
    s.length.push_back(logEnergy(t.length));
    s.translation.push_back(logEnergy(t.translation));
    s.singularity.push_back(logEnergy(t.singularity));
    s.direction.push_back(logEnergy(t.direction));
  }
  return s;
}

SmoothSnapshot makeSmoothSnapshot(const TriMesh& mesh, const SmoothParametrizer& p, const std::vector<SmoothStage>& stages) {
  SmoothSnapshot s;
  IntegerGridMap map = p.map();
  s.draw = makeParamDrawData(mesh, map);
  s.flipped = s.draw.flipped;
  const auto& history = p.history();
  s.series = smoothEnergySeries(history);
  s.iterations = static_cast<int>(history.size());
  s.stage = p.stage();
  s.stageCount = static_cast<int>(stages.size());
  s.finished = p.finished();
  if (s.stage >= 0 && s.stage < s.stageCount) s.stageName = stages[s.stage].name;
  s.weights = p.weights();
  s.terms = p.terms();
  s.residuals = p.residuals();
  s.edgeLength = map.scale > 0 ? 1.0 / map.scale : 0.0;
  for (const auto& it : history) s.maxFlippedIterate = std::max(s.maxFlippedIterate, it.flipped);
  if (!history.empty()) {
    const SmoothIteration& it = history.back();
    s.minDet = it.minDet;
    s.msAssembly = 1e3 * it.secondsAssembly;
    s.msFactorization = 1e3 * it.secondsFactorization;
    s.msSolve = 1e3 * it.secondsSolve;
    s.msLineSearch = 1e3 * it.secondsLineSearch;
  }
  return s;
}

void showExactFinish(const TriMesh& mesh, const SmoothFinishResult& f, SmoothSnapshot& snapshot) {
  snapshot.draw = makeParamDrawData(mesh, f.map);
  snapshot.flipped = snapshot.draw.flipped;
  snapshot.exact = true;
  snapshot.exactCones = static_cast<int>(f.singularVertices.size());
  snapshot.exactFlippedBeforeRepair = f.flippedBeforeRepair;
  snapshot.exactSeamless = f.seamlessResidual;
  snapshot.exactInteger = f.integerResidual;
}

SmoothOptions smoothPanelOptions(int targetFaces, double edgeLength) {
  SmoothOptions options;
  options.targetFaces = std::max(1, targetFaces);
  options.edgeLength = edgeLength;
  options.linearSolver = SmoothOptions::LinearSolver::EigenSimplicial;
  options.stages = defaultSmoothSchedule();
  return options;
}

SmoothSnapshot computeSmoothView(const TriMesh& mesh, const SmoothViewSettings& settings) {
  const SmoothOptions options = smoothPanelOptions(settings.targetFaces);
  SmoothParametrizer p(mesh, options);
  for (int i = 0; (settings.iterations < 0 || i < settings.iterations) && p.step(); ++i) {
  }
  SmoothSnapshot snapshot = makeSmoothSnapshot(mesh, p, options.stages);
  if (settings.finish) {
    SmoothFinishResult f = finishSmoothMap(mesh, p.cut(), p.map());
    if (!f.success) throw std::runtime_error("smooth finish: " + f.message);
    showExactFinish(mesh, f, snapshot);
  }
  return snapshot;
}

}  // namespace quadcage::viewer
