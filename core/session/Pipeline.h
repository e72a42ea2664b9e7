#pragma once
// The global pipeline stages chained: geometry -> constraints -> cross field -> cut
// graph -> MIQ map. The CLI and the viewer call these instead of wiring stages twice.
#include <vector>

#include "cut/CutGraph.h"
#include "field/CrossFieldSolver.h"
#include "field/FieldConstraints.h"
#include "field/PairCancellation.h"
#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"
#include "param/FoldoverRepair.h"
#include "param/MapSize.h"
#include "param/MiqParametrization.h"

namespace quadcage {

struct FieldStageOptions {
  FieldConstraintOptions constraints;
  CrossFieldOptions field;
};

struct FieldStage {
  SurfaceGeometry geometry;
  FieldConstraints constraints;
  CrossFieldResult field;
  CutGraph cut;
  std::vector<int> singularVertices;
  double secondsGeometry = 0, secondsConstraints = 0, secondsField = 0, secondsCut = 0;
  PairCancellationResult cancellation;  // cancelCloseSingularPairs (its seconds: re-solve; cut in secondsCut)
};

FieldStage runFieldStage(const TriMesh& mesh, const FieldStageOptions& options);

// The map's resolution known (cancel.edgeLength, when <= 0, is the h of `map`):
// opposite singular pairs closer than cancel.distance h cancelled in stage.field
// (field/PairCancellation.h) and the cut graph recomputed when the field changed.
// stage.constraints is not changed (the zero targets are the map's, not the user's).
PairCancellationResult cancelCloseSingularPairs(const TriMesh& mesh, FieldStage& stage, const FieldStageOptions& options,
                                                const MiqOptions& map, PairCancellationOptions cancel);

// MIQ map on top of a field stage; with options.featureEdges empty and `features`
// set, the stage's detected feature edges are used. Triangles the stiffening left
// flipped are then untangled locally (the map's `flipped` counts what remains).
// When the map's area misses the request by more than size.tolerance, the map is solved
// once more at a corrected edge length and the one closer to the request is kept
// (param/MapSize.h); `size` says what was done.
struct MapStage {
  MiqResult miq;
  FoldoverRepairResult repair;
  MapSizeCorrection size;
};
MapStage runMapStage(const TriMesh& mesh, const FieldStage& stage, MiqOptions options, bool features,
                     const FoldoverRepairOptions& repair = {}, const MapSizeOptions& size = {});
MiqResult runMiqStage(const TriMesh& mesh, const FieldStage& stage, MiqOptions options, bool features);

}  // namespace quadcage
