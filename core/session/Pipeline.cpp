#include "session/Pipeline.h"

#include <chrono>
#include <cmath>

namespace quadcage {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

FieldStage runFieldStage(const TriMesh& mesh, const FieldStageOptions& options) {
  FieldStage stage;
  auto t = Clock::now();
  stage.geometry = computeSurfaceGeometry(mesh);
  stage.secondsGeometry = since(t);
  t = Clock::now();
  stage.constraints = collectFieldConstraints(mesh, stage.geometry, options.constraints);
  stage.secondsConstraints = since(t);
  t = Clock::now();
  stage.field = computeCrossField(mesh, stage.geometry, stage.constraints, options.field);
  stage.secondsField = since(t);
  t = Clock::now();
  for (const auto& s : stage.field.indices.singularities) stage.singularVertices.push_back(s.vertex);
  stage.cut = computeCutGraph(mesh, stage.geometry, stage.singularVertices);
  stage.secondsCut = since(t);
  stage.cancellation.singularitiesBefore = stage.cancellation.singularitiesAfter = int(stage.singularVertices.size());
  return stage;
}

PairCancellationResult cancelCloseSingularPairs(const TriMesh& mesh, FieldStage& stage, const FieldStageOptions& options,
                                                const MiqOptions& map, PairCancellationOptions cancel) {
  if (!(cancel.edgeLength > 0)) cancel.edgeLength = miqEdgeLength(stage.geometry, map);
  stage.cancellation = cancelCloseSingularPairs(mesh, stage.geometry, stage.constraints, options.field, stage.field, cancel);
  if (stage.cancellation.applied) {
    auto t = Clock::now();
    stage.singularVertices.clear();
    for (const auto& s : stage.field.indices.singularities) stage.singularVertices.push_back(s.vertex);
    stage.cut = computeCutGraph(mesh, stage.geometry, stage.singularVertices);
    stage.secondsCut += since(t);
  }
  return stage.cancellation;
}

namespace {

// The map, then the fold repair of what the stiffening left flipped.
MapStage solveMapStage(const TriMesh& mesh, const FieldStage& stage, const MiqOptions& options,
                       const FoldoverRepairOptions& repair) {
  MapStage result;
  result.miq = computeMiqParametrization(mesh, stage.geometry, stage.field.field, stage.cut, stage.singularVertices,
                                         options);
  if (result.miq.flipped > 0) {
    // Singularities stay; vertices on feature iso-lines slide along them.
    FoldoverRepairOptions repairOptions = repair;
    if (repairOptions.alignedEdges.empty()) repairOptions.alignedEdges = options.featureEdges;
    if (repairOptions.vertexIndex4.empty() && stage.field.indices.index4.size() == mesh.n_vertices())
      repairOptions.vertexIndex4 = stage.field.indices.index4;
    result.repair = repairFoldovers(mesh, result.miq.map, stage.singularVertices, repairOptions);
    result.miq.flipped = result.repair.flippedAfter;
  }
  return result;
}

}  // namespace

MapStage runMapStage(const TriMesh& mesh, const FieldStage& stage, MiqOptions options, bool features,
                     const FoldoverRepairOptions& repair, const MapSizeOptions& size) {
  if (features && options.featureEdges.empty()) options.featureEdges = stage.constraints.featureEdge;
  if (!features) options.featureEdges.clear();
  options.relaxedSizeTolerance = size.relaxedTolerance;
  MapStage result = solveMapStage(mesh, stage, options, repair);
  MapSizeCorrection correction;
  correction.requestedArea = requestedMapArea(stage.geometry, options);
  correction.relaxedArea = result.miq.relaxedArea;
  correction.prescaled = result.miq.prescaledFrom > 0;
  correction.firstArea = mapAreaInCells(mesh, result.miq.map);
  correction.firstEdgeLength = result.miq.edgeLength;
  if (mapSizeMisses(correction.firstArea, correction.requestedArea, size)) {
    // The area scales with 1/h^2 up to the rounding: one more solve at the edge length
    // that moves the first map's area onto the request.
    const auto t = Clock::now();
    MiqOptions corrected = options;
    corrected.edgeLength = edgeLengthForArea(result.miq.edgeLength, correction.firstArea, correction.requestedArea);
    corrected.relaxedSizeTolerance = 0;  // its request is the scaled h, not the asked one
    MapStage second = solveMapStage(mesh, stage, corrected, repair);
    correction.solved = true;
    correction.correctedArea = mapAreaInCells(mesh, second.miq.map);
    correction.correctedEdgeLength = second.miq.edgeLength;
    correction.kept = std::fabs(correction.correctedArea - correction.requestedArea) <
                      std::fabs(correction.firstArea - correction.requestedArea);
    correction.seconds = since(t);
    if (correction.kept) result = std::move(second);
  }
  result.size = correction;
  return result;
}

MiqResult runMiqStage(const TriMesh& mesh, const FieldStage& stage, MiqOptions options, bool features) {
  return runMapStage(mesh, stage, std::move(options), features).miq;
}

}  // namespace quadcage
