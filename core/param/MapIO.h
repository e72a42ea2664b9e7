#pragma once
// Writing a mesh with its integer-grid map as OBJ texture coordinates (one vt per
// face corner), atomically.
#include <string>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

// Throws MeshError(WriteFailed) on failure; the target is untouched then.
void writeMapObj(const TriMesh& mesh, const IntegerGridMap& map, const std::string& path);

}  // namespace quadcage
