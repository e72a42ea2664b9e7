#include "CagePipeline.h"

#include <chrono>
#include <cstdio>
#include <stdexcept>

namespace quadcage::cli {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

void addCageScaleOptions(CLI::App& cmd, CageScale& scale, const std::string& featuresHelp) {
  auto faces = cmd.add_option("--faces", scale.faces, "Target number of quads (default 2000)")->check(CLI::PositiveNumber);
  cmd.add_option("--edge-length", scale.edgeLength, "Target quad edge length in mesh units")
      ->check(CLI::PositiveNumber)
      ->excludes(faces);
  cmd.add_flag("--features", scale.features, featuresHelp);
  cmd.add_option("--adaptive", scale.adaptive,
                 "Smaller quads where the surface bends, larger where it is flat, the largest edge up to R times "
                 "the smallest (default 1: one size)")
      ->check(CLI::Range(1.0, 100.0));
  addCancelPairsOptions(cmd, scale.cancelPairs);
}

void addCancelPairsOptions(CLI::App& cmd, double& cancelPairs) {
  char current[32];
  std::snprintf(current, sizeof current, "%g", cancelPairs);
  auto cancel = cmd.add_option("--cancel-pairs", cancelPairs,
                               std::string("Cancel opposite singularity pairs closer than D target edge lengths (default ") +
                                   current + ", 0 off)")
                    ->check(CLI::NonNegativeNumber);
  cmd.add_flag_callback("--no-cancel-pairs", [&cancelPairs] { cancelPairs = 0; }, "Keep every singularity of the field")
      ->excludes(cancel);
}

MiqCage runMiqMap(const TriMesh& mesh, const CageScale& scale, const ProgressFunction& progress) {
  MiqCage cage;
  FieldStageOptions fieldOptions;
  fieldOptions.constraints.alignToFeatures = true;
  cage.field = runFieldStage(mesh, fieldOptions);
  MiqOptions miq;
  miq.targetFaces = scale.faces;
  miq.edgeLength = scale.edgeLength;
  if (scale.cancelPairs > 0) {
    PairCancellationOptions cancel;
    cancel.distance = scale.cancelPairs;
    cancelCloseSingularPairs(mesh, cage.field, fieldOptions, miq, cancel);
  }
  if (scale.adaptive > 1) {
    SizingOptions sizing;
    sizing.maxRatio = scale.adaptive;
    cage.sizing = curvatureSizingField(mesh, cage.field.geometry, miqEdgeLength(cage.field.geometry, miq), sizing);
    miq.faceDensity = cage.sizing.faceDensity;
  }
  const FieldStage& field = cage.field;
  cage.secondsField = field.secondsGeometry + field.secondsConstraints + field.secondsField + field.secondsCut +
                      field.cancellation.seconds + cage.sizing.seconds;
  std::string cancelled;
  if (field.cancellation.plan.pairs.size() > 0)
    cancelled = ", " + std::to_string(field.cancellation.plan.pairs.size()) + " close pairs cancelled";
  progress("field + cut (" + std::to_string(field.singularVertices.size()) + " singularities" + cancelled + ")",
           cage.secondsField);

  auto t = Clock::now();
  cage.map = runMapStage(mesh, field, miq, scale.features);
  cage.mapQuality = measureMapQuality(mesh, cage.map.miq.map, field.singularVertices);
  cage.secondsMap = since(t);
  progress("map (" + std::to_string(cage.mapQuality.flipped) + " flipped)", cage.secondsMap);
  return cage;
}

MiqCage runMiqCage(const std::string& input, const TriMesh& mesh, const CageScale& scale,
                   const ProgressFunction& progress) {
  MiqCage cage = runMiqMap(mesh, scale, progress);
  auto t = Clock::now();
  cage.quads = runQuadExtraction(mesh, cage.map.miq.map);
  cage.secondsExtract = since(t);
  progress("extract (" + std::to_string(cage.quads.quads.n_faces()) + " faces)", cage.secondsExtract);
  if (cage.quads.quads.n_faces() == 0)
    throw std::runtime_error(input + ": extraction produced no faces (" +
                             std::to_string(cage.quads.report.defectTriangles.size()) + " defect triangles)");
  // The cage remesh writes: near-degenerate quads relaxed, sliding along the features
  // the map aligned to.
  CageRelaxationOptions relax;
  if (scale.features) relax.featureEdges = cage.field.constraints.featureEdge;
  const CageRelaxationResult& relaxed = relaxQuadExtraction(mesh, cage.quads, relax);
  if (relaxed.ran)
    progress("relax (" + std::to_string(relaxed.nearDegenerateBefore) + " -> " +
                 std::to_string(relaxed.nearDegenerateAfter) + " near-degenerate quads)",
             relaxed.seconds);
  return cage;
}

}  // namespace quadcage::cli
