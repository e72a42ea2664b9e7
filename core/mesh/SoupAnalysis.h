#pragma once
// Internal: the full result of analysing a polygon soup, used by validation (the
// report) and by the mesh builders (triangles, orientation repair, vertex remap).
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
  std::vector<SoupTriangle> triangles;     // polygons triangulated, in file order
  std::vector<char> faceFlipped;           // per file face: reverse it for a consistent orientation
  std::vector<int64_t> vertexRemap;        // file vertex -> compact index, -1 when unreferenced
  int64_t usedVertices = 0;
};

SoupAnalysis analyzeSoup(const PolygonSoup& soup, const ValidationOptions& options);

// Triangulates one polygon (indices into positions) without adding vertices: the
// shorter diagonal for quads, ear clipping in the best-fit plane otherwise, a fan as
// the last resort. Output triangles keep the polygon's orientation.
std::vector<std::array<int64_t, 3>> triangulatePolygon(const std::vector<int64_t>& polygon,
                                                       const std::vector<std::array<double, 3>>& positions);

}  // namespace quadcage
