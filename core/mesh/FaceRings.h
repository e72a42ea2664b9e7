#pragma once
// Faces within k vertex rings of a set of faces (a face is one ring from another when
// they share a vertex): the regions the fold repairs work in.
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

// Per face: 1 if within `rings` vertex rings of a face of `seeds` (seeds included).
std::vector<char> facesWithinVertexRings(const TriMesh& mesh, const std::vector<int>& seeds, int rings);

}  // namespace quadcage
