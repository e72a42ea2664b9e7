#pragma once
// The region of a brush stroke (thesis 3.5): the faces holding a sample are the roots
// of a Dijkstra over the dual graph (edge cost: distance between the two face
// centroids, a rough geodesic distance); a dual path stops growing at length r.
#include <vector>

#include "comb/StrokeSamples.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

struct StrokeRegion {
  std::vector<int> pathFaces;   // faces with a sample, ascending
  std::vector<int> faces;       // all faces at dual distance <= radius, ascending
  std::vector<double> distance; // per face: dual distance to the path (infinity: not reached)
};

StrokeRegion strokeRegion(const TriMesh& mesh, const std::vector<SurfaceSample>& samples, double radius);

// The thesis' default radius: 12 times the target edge length.
inline double defaultStrokeRadius(double targetEdgeLength) { return 12.0 * targetEdgeLength; }

}  // namespace quadcage
