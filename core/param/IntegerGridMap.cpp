#include "param/IntegerGridMap.h"

namespace quadcage {

Uv cornerUvOf(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::FaceHandle f, OpenMesh::VertexHandle v) {
  for (auto h : OpenMesh::make_smart(f, mesh).halfedges())
    if (h.to() == v) return map.cornerUv[h.idx()];
  return {0.0, 0.0};
}

std::array<Uv, 3> faceUvs(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::FaceHandle f) {
  auto h = OpenMesh::make_smart(f, mesh).halfedge();
  // p0 = from(h) is the corner of prev(h), p1 = to(h), p2 = to(next(h)).
  return {map.cornerUv[h.prev().idx()], map.cornerUv[h.idx()], map.cornerUv[h.next().idx()]};
}

double uvSignedArea(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::FaceHandle f) {
  auto uv = faceUvs(mesh, map, f);
  return 0.5 * ((uv[1][0] - uv[0][0]) * (uv[2][1] - uv[0][1]) - (uv[1][1] - uv[0][1]) * (uv[2][0] - uv[0][0]));
}

}  // namespace quadcage
