#pragma once
// Output guard: a vertex whose faces form more than one fan (groups of faces joined
// through edges at the vertex) is non-manifold; it becomes one vertex per fan. The face
// builder already refuses non-manifold edges, so afterwards the mesh is a 2-manifold.
#include <vector>

namespace quadcage::extract {

// Rewrites `faces` in place; returns, for every new vertex (numbered from vertexCount
// on), the vertex it was split from.
std::vector<int> splitNonManifoldVertices(std::vector<std::vector<int>>& faces, int vertexCount);

}  // namespace quadcage::extract
