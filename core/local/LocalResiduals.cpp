#include "local/LocalResiduals.h"

#include <algorithm>
#include <cmath>

namespace quadcage {

namespace {
double gridDistance(const Uv& p) { return std::max(std::fabs(p[0] - std::round(p[0])), std::fabs(p[1] - std::round(p[1]))); }
}  // namespace

double singularGridResidual(const TriMesh& mesh, const Region& region, const IntegerGridMap& map,
                            const std::vector<int>& singularVertices) {
  double residual = 0;
  for (int v : singularVertices) {
    if (v < 0 || !region.isRegionVertex[v]) continue;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).incoming_halfedges())
      if (!h.is_boundary() && region.faceRole[h.face().idx()] == RegionRole::Inner)
        residual = std::max(residual, gridDistance(map.cornerUv[h.idx()]));
  }
  return residual;
}

}  // namespace quadcage
