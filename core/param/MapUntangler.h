#pragma once
// Untangling of an integer-grid map by Newton's method on the regularised energy of
// param/UntangleEnergy.h, in the space of maps that keep every constraint the MIQ map
// was solved with: each free vertex moves as one point of its reference chart and its
// corners follow through the fixed seam transitions (param/VertexFan.h), so the map stays
// seamless bit for bit; singularities and grid corners stay put and vertices on
// boundary or aligned iso-lines slide along them. Only a region around the folded
// triangles moves (grown while folds remain). Unlike smoothing towards a Tutte
// embedding, the energy is defined on folded triangles and its barrier limit keeps
// the unfolded ones unfolded, while its shape term keeps the quads square.
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

struct MapUntangleOptions {
  int rings = 3;         // region: the folded triangles grown by this many vertex rings,
  int growthRounds = 3;  // doubled each round while folds remain
  int outerIterations = 40;  // updates of the regularisation eps
  int newtonSteps = 5;       // per eps, at most
  int patience = 3;          // eps updates without fewer folds before giving up on a group
  double theta = 1.0 / 128;  // weight of the area term (the rest: shape)
  std::vector<char> alignedEdges;  // per edge: sharp features that keep their iso-line
  // Per vertex: 4 x the field's index (empty: unknown). A fixed interior vertex left
  // unfolded must turn by (4 - index4) quarter turns, as its cone in the cage has.
  std::vector<int> vertexIndex4;
  // The only vertices that may move (empty: every vertex), as FoldoverRepairOptions'.
  std::vector<int> movableVertices;
};

struct MapUntangleResult {
  int flippedBefore = 0, flippedAfter = 0;  // uv signed area <= 0 (faces with 3D area)
  int rounds = 0;
  int outerIterations = 0;
  int newtonSteps = 0;
  int movableVertices = 0;  // in the last round
  int rejectedTurning = 0;  // groups undone because a fixed vertex's turning changed
  double seconds = 0;
};

// `fixedVertices`: vertices that must not move (singularities). The map is changed only
// where folds decrease; otherwise it is left exactly as it was.
MapUntangleResult untangleMap(const TriMesh& mesh, IntegerGridMap& map, const std::vector<int>& fixedVertices,
                              const MapUntangleOptions& options = {});

}  // namespace quadcage
