#pragma once
// How good an integer-grid map is: flips, seamlessness, integrality, distortion.
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

struct DistributionStats {
  double mean = 0, p95 = 0, max = 0;
};

struct MapQuality {
  int flipped = 0;             // uv signed area < 0 (faces with 3D area)
  int degenerate = 0;          // uv area 0, or no 3D area
  std::vector<int> flippedFaces;
  double seamlessResidual = 0; // max over interior edges of the deviation from a grid automorphism
  double integerResidual = 0;  // max over singular vertices and boundary iso-lines of the distance to the grid
  DistributionStats conformal; // sigma1 / sigma2
  DistributionStats area;      // sigma1 sigma2 / scale^2
};

MapQuality measureMapQuality(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& singularVertices);

// The grid automorphism across interior edge e from face(h0)'s chart to face(h1)'s:
// uv_g = R^rotation uv_f + translation; residual = its largest misfit at the endpoints.
struct EdgeTransition {
  int rotation = 0;
  std::array<double, 2> translation{0, 0};
  double residual = 0;
};
EdgeTransition edgeTransition(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::EdgeHandle e);

}  // namespace quadcage
