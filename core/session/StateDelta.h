#pragma once
// What one local operation changed in a LocalState (from diffStates): the changed
// faces, edges and corners with their values before and after, the constraints and
// singularity list when they changed. The undo stack stores these instead of copies.
#include <vector>

#include "local/LocalState.h"

namespace quadcage {

struct StateValues {
  std::vector<double> theta, combedTheta;                 // per changed face
  std::vector<int> periodJump, combedPeriodJump;          // per changed edge
  std::vector<CutKind> edgeKind;                          // per changed edge
  std::vector<Uv> uv;                                     // per changed corner
  FieldConstraints constraints;                           // only when constraintsChanged
  std::vector<int> singularVertices;
  int diskCutEdges = 0, singularityCutEdges = 0;
  int nonQuadFaces = -1;
  bool extractionClean = false;
};

struct StateDelta {
  StateDiff where;
  StateValues before, after;
};

// Throws std::invalid_argument when a and b differ in size (not one mesh).
StateDelta makeStateDelta(const LocalState& before, const LocalState& after);
// After one local operation on `faces` (its inner faces): the same delta, by
// diffStatesNear (O(region log region)) for a region small against the mesh.
StateDelta makeStateDelta(const TriMesh& mesh, const LocalState& before, const LocalState& after,
                          const std::vector<int>& faces);
// Writes delta.before (undo) or delta.after (redo) into `state`.
void applyStateDelta(LocalState& state, const StateDelta& delta, bool forward);

}  // namespace quadcage
