#pragma once
// The mesh-level state a local remeshing operation reads and writes: constraints,
// cross field, cut graph, the map and the combed frames it was solved with. A local
// operation replaces it as a whole only when it succeeded, so a failure leaves it
// untouched bit for bit; the session's undo can store what changed (see diffFaces).
#include <vector>

#include "cut/CutGraph.h"
#include "field/CrossField.h"
#include "field/FieldConstraints.h"
#include "param/IntegerGridMap.h"
#include "session/Pipeline.h"

namespace quadcage {

struct LocalState {
  FieldConstraints constraints;
  CrossField field;                  // theta per face, period jump per edge (uncombed)
  std::vector<int> singularVertices; // of `field`, ascending
  CutGraph cut;
  // The map and the frames it is aligned with: combed.theta is field.theta rotated by
  // quarter turns, combed.periodJump is non-zero only on cut edges. Local combing starts
  // from the outer faces' combed frames, so they are part of the state.
  CrossField combed;
  IntegerGridMap map;
  int nonQuadFaces = -1;             // of the last extraction of `map` (-1: not extracted)
  bool extractionClean = false;      // ... and whether it was clean
};

// The state after the global pipeline (field stage + map stage).
LocalState makeLocalState(const FieldStage& field, const MapStage& map);

// Bitwise comparison (for tests and the rollback guarantee).
bool identicalStates(const LocalState& a, const LocalState& b);

// Faces / edges / halfedges whose state differs between a and b (for undo diffs and the
// "outside unchanged" checks).
struct StateDiff {
  std::vector<int> faces;      // theta or combed theta
  std::vector<int> edges;      // period jump, combed period jump or cut kind
  std::vector<int> halfedges;  // corner uv
  bool constraintsChanged = false;
};
StateDiff diffStates(const LocalState& a, const LocalState& b);

// The same, looking only at `faces` (a local operation's inner faces), their edges and
// corners: everything a local operation writes (field and combed frames of inner faces,
// jumps and cut kinds of inner and region-boundary edges, corners of inner faces), so
// for a's and b's around one localRemesh it equals diffStates in O(region).
StateDiff diffStatesNear(const TriMesh& mesh, const LocalState& a, const LocalState& b, const std::vector<int>& faces);

}  // namespace quadcage
