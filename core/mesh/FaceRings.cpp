#include "mesh/FaceRings.h"

namespace quadcage {

std::vector<char> facesWithinVertexRings(const TriMesh& mesh, const std::vector<int>& seeds, int rings) {
  std::vector<char> inside(mesh.n_faces(), 0);
  std::vector<int> front;
  for (int f : seeds)
    if (!inside[f]) {
      inside[f] = 1;
      front.push_back(f);
    }
  for (int ring = 0; ring < rings && !front.empty(); ++ring) {
    std::vector<int> next;
    for (int fi : front)
      for (auto v : OpenMesh::make_smart(mesh.face_handle(fi), mesh).vertices())
        for (auto g : v.faces())
          if (!inside[g.idx()]) {
            inside[g.idx()] = 1;
            next.push_back(g.idx());
          }
    front.swap(next);
  }
  return inside;
}

}  // namespace quadcage
