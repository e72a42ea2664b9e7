#pragma once
// Spanning tree of the dual graph (faces joined across interior edges): its complement
// is the disk cut of thesis 2.2 (cut graph) and the smooth method's seam set.
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

// One BFS per connected component, from the face nearest to the component's centroid
// (or from seedFace in its component); per edge, whether the tree crosses it.
std::vector<char> dualSpanningTree(const TriMesh& mesh, int seedFace = -1);

}  // namespace quadcage
