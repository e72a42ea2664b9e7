#pragma once
// Tracing one unit iso-segment from a grid point through the triangles, across edges
// (applying their transitions) and through mesh vertices, to the grid point where it
// ends (ALGORITHMS.md 5.4). Every decision is an exact orientation test.
#include "GridVertices.h"

namespace quadcage::extract {

struct TraceResult {
  TraceFailure failure = TraceFailure::None;
  int targetVertex = -1;   // grid vertex reached
  int targetEdge = -1;     // its local edge pointing back
  int failedFace = -1;     // triangle where the trace stopped, on failure
  // The path turned back an odd number of times at fold-overs and ended where it began
  // in the map: the target is another copy of the start's grid point (zero length).
  bool returned = false;
};

TraceResult traceLocalEdge(const ExtractionMesh& mesh, const GridVertexSet& grid, int vertex, int localEdge,
                           int maxSteps);

}  // namespace quadcage::extract
