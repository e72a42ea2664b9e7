#pragma once
// How far a local map's singular vertices are off the integer grid: the validation's
// integer residual (local/LocalRemesh.h), also read by the local parametrization before
// its fold repair, which keeps singular vertices where they are and so cannot lower it.
#include <vector>

#include "local/Region.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

// Over the corners of inner faces at the region's singular vertices: the largest
// distance (max norm) of a corner's uv from the nearest integer point.
double singularGridResidual(const TriMesh& mesh, const Region& region, const IntegerGridMap& map,
                            const std::vector<int>& singularVertices);

}  // namespace quadcage
