#pragma once
// Removal of collinear (zero-area) map triangles before extraction. A cone one ring
// from the boundary that the rounding put onto the boundary's iso-line (beetle and bunny
// at 2000 quads: most interior cones next to a hole) leaves triangles whose three
// distinct corners lie on one iso-line: one corner (the middle one) sits on the opposite
// edge. No iso-line can be traced through them, so the quads there are lost or become
// non-quads. The map itself is right: the cone belongs on the boundary (a 90 degree
// corner of the hole with one quad); only the triangulation is in the way. Each such
// triangle is removed locally, decided by exact fixed-point orientation:
// - the long edge is interior: it is flipped (the neighbour's far corner taken into the
//   triangle's chart by the edge's grid automorphism), which gives two triangles of the
//   neighbour's orientation;
// - the long edge is a boundary edge and the middle corner is interior: the triangle is
//   dropped, so the boundary runs through the middle corner, as the map already does.
// Both keep the mesh a 2-manifold with the same boundary loops and every uv unchanged.
#include <vector>

#include "ExtractionMesh.h"
#include "QuadExtraction.h"

namespace quadcage::extract {

struct CollinearTriangleRemoval {
  ExtractionInput input;              // corner uv replaced by the exact fixed-point values
  std::vector<int> originalTriangle;  // per triangle of `input`, the triangle of the caller's input
  std::vector<int> changedTriangles;  // caller's triangles flipped or dropped
  int flippedEdges = 0;
  int droppedTriangles = 0;
};

// `mesh` is `input` sanitized (buildExtractionMesh). Does nothing (returns input as it
// is, identity numbering) when no triangle can be fixed.
CollinearTriangleRemoval removeCollinearTriangles(const ExtractionInput& input, const ExtractionMesh& mesh);

}  // namespace quadcage::extract
