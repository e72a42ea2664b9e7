#pragma once
// Internal: the full result of analysing a polygon soup, used by validation (the
// report) and by the mesh builders (triangles, orientation repair, vertex remap).
//
// Topology (duplicate faces, non-manifold edges and vertices, orientation) is checked
// on the polygons' own edges. Triangulation is a separate step, only needed for a
// TriMesh: it is chosen so that it adds no duplicate triangle and no non-manifold edge.
#include <array>
#include <cstdint>
#include <vector>

#include "mesh/PolygonSoup.h"
#include "mesh/Validation.h"

namespace quadcage {

struct SoupTriangle {
  std::array<int64_t, 3> v;
  int64_t sourceFace;  // index of the face in the file
};

struct SoupAnalysis {
  ValidationReport report;
  // Polygons triangulated, in file order. When the polygon topology is valid this is a
  // manifold triangulation (no diagonal is an edge of the mesh or of another polygon's
  // triangulation) unless untriangulableFace >= 0.
  std::vector<SoupTriangle> triangles;
  std::vector<char> faceFlipped;           // per file face: reverse it for a consistent orientation
  std::vector<int64_t> vertexRemap;        // file vertex -> compact index, -1 when unreferenced
  int64_t usedVertices = 0;
  // A valid polygon that no choice of diagonals (among the candidates tried) splits
  // without a duplicate triangle or a non-manifold edge; -1 when there is none.
  int64_t untriangulableFace = -1;
};

SoupAnalysis analyzeSoup(const PolygonSoup& soup, const ValidationOptions& options);

// Triangulates one polygon (indices into positions) without adding vertices: for
// quads the diagonal inside the polygon (both triangles facing the polygon's Newell
// normal), the shorter one when both are; ear clipping in the best-fit plane
// otherwise, a fan as the last resort. Output triangles keep the polygon's orientation.
std::vector<std::array<int64_t, 3>> triangulatePolygon(const std::vector<int64_t>& polygon,
                                                       const std::vector<std::array<double, 3>>& positions);

}  // namespace quadcage
