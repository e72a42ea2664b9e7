#include "param/Combing.h"

#include <cmath>
#include <queue>

namespace quadcage {

CombingResult combField(const TriMesh& mesh, const CrossField& field, const CutGraph& cut) {
  CombingResult result;
  result.field = field;
  CrossField& combed = result.field;
  std::vector<char> visited(mesh.n_faces(), 0);
  std::queue<int> queue;
  for (auto seed : mesh.faces()) {
    if (visited[seed.idx()]) continue;
    visited[seed.idx()] = 1;
    queue.push(seed.idx());
    while (!queue.empty()) {
      auto f = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(queue.front())), mesh);
      queue.pop();
      for (auto h : f.halfedges()) {
        auto g = h.opp().face();
        if (!g.is_valid() || visited[g.idx()] || cut.isCut(h.edge().idx())) continue;
        // r = p_{f->g}; the stored orientation is face(h0) -> face(h1).
        int r = acrossSign(h.opp()) * combed.periodJump[h.edge().idx()];
        combed.theta[g.idx()] -= M_PI_2 * r;
        for (auto gh : g.halfedges()) {
          if (gh.edge().is_boundary()) continue;
          // Keeping theta_h - theta_g - kappa - pi/2 p fixed while theta_g drops by pi/2 r.
          int& p = combed.periodJump[gh.edge().idx()];
          if (gh.idx() == gh.edge().h0().idx()) p += r;  // g is the "from" face
          else p -= r;                                    // g is the "to" face
        }
        visited[g.idx()] = 1;
        queue.push(g.idx());
      }
    }
  }
  for (auto e : mesh.edges()) {
    if (e.is_boundary() || cut.isCut(e.idx())) continue;
    int p = combed.periodJump[e.idx()];
    if (p % 4 != 0) ++result.nonCutNonZeroMod4;
    else if (p != 0) ++result.nonCutNonZero;
  }
  return result;
}

}  // namespace quadcage
