#pragma once
// The global pipeline stages chained: geometry -> constraints -> cross field -> cut
// graph -> MIQ map. The CLI and the viewer call these instead of wiring stages twice.
#include <vector>

#include "cut/CutGraph.h"
#include "field/CrossFieldSolver.h"
#include "field/FieldConstraints.h"
#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"
#include "param/FoldoverRepair.h"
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
};

FieldStage runFieldStage(const TriMesh& mesh, const FieldStageOptions& options);

// MIQ map on top of a field stage; with options.featureEdges empty and `features`
// set, the stage's detected feature edges are used. Triangles the stiffening left
// flipped are then untangled locally (the map's `flipped` counts what remains).
struct MapStage {
  MiqResult miq;
  FoldoverRepairResult repair;
};
MapStage runMapStage(const TriMesh& mesh, const FieldStage& stage, MiqOptions options, bool features,
                     const FoldoverRepairOptions& repair = {});
MiqResult runMiqStage(const TriMesh& mesh, const FieldStage& stage, MiqOptions options, bool features);

}  // namespace quadcage
