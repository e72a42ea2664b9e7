#pragma once
// Grid points across zero-area map triangles. A triangle whose uv corners are collinear
// (the collinear removal, CollinearTriangles.h, leaves those next to folds, in runs or at
// the boundary) maps to a segment: each point of that segment has a copy on two of its
// edges (long edge and short edge), or on an edge and the middle corner, which are
// different points of the surface but one point of the map. Found once per edge, an
// integer point there was two grid vertices, each with a wedge in the zero-area triangle
// that no iso-line can leave. Such copies are glued into one grid vertex: the zero-area
// wedges are cut out of both cyclic orders and the copy's wedges are spliced into the
// survivor's in their place (the surface around the point, with the triangle's zero
// width closed), the transitions composed; the copy becomes an alias of the survivor.
// A mesh vertex survives over an edge point. A splice that would give a point two gaps
// (a non-manifold fan) is not made. Traces through such triangles: IsoLineTracer.cpp.
#include "GridVertices.h"

namespace quadcage::extract {

struct ZeroAreaGluingStats {
  int gluedPairs = 0;    // copies merged into a survivor
  int skippedPairs = 0;  // copies left apart (the splice would be non-manifold)
};

ZeroAreaGluingStats glueAcrossZeroAreaTriangles(const ExtractionMesh& mesh, GridVertexSet& grid);

}  // namespace quadcage::extract
