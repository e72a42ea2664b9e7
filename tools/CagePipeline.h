#pragma once
// The MIQ cage pipeline the commands share (remesh, bake, report): field + cut ->
// map -> extract, with per-stage progress lines, and the scale options that choose it.
#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "mesh/MeshTypes.h"
#include "param/SizingField.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

namespace quadcage::cli {

struct CageScale {
  int faces = 2000;
  double edgeLength = 0;  // > 0 wins over faces
  bool features = false;
  // Opposite singular pairs closer than this many target edge lengths are cancelled
  // before the map (field/PairCancellation.h); 0: off.
  double cancelPairs = defaultPairCancellationDistance;
  // Curvature-adaptive quad sizes up to this ratio of the largest to the smallest edge
  // (param/SizingField.h); 1: one size.
  double adaptive = 1;
};

// --faces N | --edge-length L, --features, --adaptive R, --cancel-pairs D | --no-cancel-pairs on `cmd`.
void addCageScaleOptions(CLI::App& cmd, CageScale& scale, const std::string& featuresHelp);
// --cancel-pairs D | --no-cancel-pairs alone (param).
void addCancelPairsOptions(CLI::App& cmd, double& cancelPairs);

struct MiqCage {
  FieldStage field;
  SizingField sizing;  // uniform (empty density) unless --adaptive
  MapStage map;
  MapQuality mapQuality;
  QuadExtractionStage quads;
  double secondsField = 0;  // geometry + constraints + field + cut (+ sizing)
  double secondsMap = 0;
  double secondsExtract = 0;
};

using ProgressFunction = std::function<void(const std::string& stage, double seconds)>;

// Field + cut -> map (quads left empty).
MiqCage runMiqMap(const TriMesh& mesh, const CageScale& scale, const ProgressFunction& progress);
// runMiqMap, then the extraction. Throws std::runtime_error naming `input` when it
// produced no faces.
MiqCage runMiqCage(const std::string& input, const TriMesh& mesh, const CageScale& scale,
                   const ProgressFunction& progress);

}  // namespace quadcage::cli
