#include "quality/ConeTurning.h"

#include <cmath>

#include "param/VertexFan.h"

namespace quadcage {

ConeTurning measureConeTurning(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& singularVertices,
                               const std::vector<int>& index4) {
  ConeTurning result;
  const double quarter = 0.5 * M_PI;
  for (int c : singularVertices) {
    if (c < 0 || size_t(c) >= index4.size()) continue;
    auto v = OpenMesh::make_smart(mesh.vertex_handle(unsigned(c)), mesh);
    if (v.is_boundary()) continue;
    ++result.cones;
    const double error = cornerAngleSum(map, v) / quarter - (4 - index4[size_t(c)]);
    // A seamless map is off by whole turns (4 quarters); anything else is round-off or
    // a map that is not seamless at the cone, and counts too.
    if (std::fabs(error) > 1e-6) {
      result.wrongTurning.push_back(c);
      result.turningError.push_back(error);
    }
  }
  return result;
}

}  // namespace quadcage
