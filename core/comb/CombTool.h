#pragma once
// The brushes of the comb tool (thesis 3.5), each one local remeshing operation
// (LocalRemesh: validate, grow, or roll back with a message) on the stroke's region:
// - comb: the stroke's per-face directions become User constraints; the region's
//   earlier User constraints are kept (and replaced only on the same face) or cleared;
// - erase: the region's User constraints are cleared, and (clearLines) the hard
//   feature lines through it: their edges stop being iso-lines, their faces' directions
//   go with them;
// - reparameterize: the region is recomputed without changing any constraint.
// Only User (and soft FeatureLine) constraints are ever cleared: boundary, feature and
// curvature constraints come from the geometry and would be asked for again by the
// next global run; the faces along a hard feature line keep their direction (a comb
// over them does not replace it either).
#include <string>
#include <vector>

#include "comb/StrokeDirections.h"
#include "comb/StrokeRegion.h"
#include "comb/StrokeSamples.h"
#include "local/LocalRemesh.h"

namespace quadcage {

enum class BrushKind { Comb, Erase, Reparameterize };
const char* toString(BrushKind kind);

struct BrushOptions {
  BrushKind kind = BrushKind::Comb;
  double radius = 0;             // <= 0: defaultStrokeRadius(1 / map scale)
  bool keepConstraints = true;   // comb: keep the region's earlier User constraints
  int k = 5;                     // regression neighbours on each side
  bool clearLines = true;        // erase: also remove the hard line edges of the region's faces
  // param.miq: the global map's options. innerFaces / directions / clearInnerConstraints
  // are set by the brush.
  LocalRemeshOptions remesh;
};

struct BrushResult {
  double radius = 0;
  StrokeRegion region;
  std::vector<SampleDirection> sampleDirections;
  std::vector<FaceDirection> directions;  // comb: the new constraints
  int clearedConstraints = 0;             // User constraints removed from the region
  int clearedLineEdges = 0;               // erase: hard line edges removed
  LocalRemeshResult remesh;               // success / rolledBack / grown / message / seconds
};

// `state` changes only when the operation succeeded. Throws std::invalid_argument for
// an empty stroke or (comb) one without a single direction.
BrushResult applyBrush(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                       const std::vector<SurfaceSample>& samples, const BrushOptions& options);

}  // namespace quadcage
