#pragma once
// Whether the map turns around each interior cone as its field index asks: (4 - n) pi / 2
// at a cone of index n / 4. Mod 2 pi this holds for any seamless map (the seams'
// rotations give it); a full turn short means the cone's integer point lies outside
// the polygon of its ring's images, a fold no vertex move with the cone fixed undoes
// (armadillo @2000: every fold the repair leaves is at such a cone).
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

struct ConeTurning {
  int cones = 0;                     // interior cones measured
  std::vector<int> wrongTurning;     // cones whose turning is not their index's (vertex ids)
  std::vector<double> turningError;  // per wrong cone: turning - expected, in quarter turns
};

// index4: per vertex 4 * I(v) (FieldIndices::index4); boundary vertices are skipped.
ConeTurning measureConeTurning(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& singularVertices,
                               const std::vector<int>& index4);

}  // namespace quadcage
