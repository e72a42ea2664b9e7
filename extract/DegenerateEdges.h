#pragma once
// Collapse of degenerate edges before extraction (ALGORITHMS.md 5.1, step 2): an edge
// whose two corners have the same uv (in both adjacent triangles) puts one grid point
// onto two mesh vertices; traces ending there find the wrong copy and the local edges
// are split between the two. Each such edge is collapsed when the link condition allows
// it (the endpoints' one-rings share only the edge's opposite vertices, and an interior
// edge does not join two boundary vertices), so the mesh stays a 2-manifold.
#include <vector>

#include "QuadExtraction.h"

namespace quadcage::extract {

struct DegenerateEdgeCollapse {
  ExtractionInput input;                 // same vertices (collapsed ones unreferenced), fewer triangles
  std::vector<int> originalTriangle;     // per triangle of `input`
  std::vector<int> removedTriangles;     // original indices of the triangles removed
  int collapsedEdges = 0;
};

DegenerateEdgeCollapse collapseDegenerateEdges(const ExtractionInput& input);

}  // namespace quadcage::extract
