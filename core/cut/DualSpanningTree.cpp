#include "cut/DualSpanningTree.h"

#include <limits>
#include <queue>

namespace quadcage {

std::vector<char> dualSpanningTree(const TriMesh& mesh, int seedFace) {
  const size_t nf = mesh.n_faces();
  std::vector<char> inTree(mesh.n_edges(), 0);
  std::vector<int> component(nf, -1);
  // Components first (to pick central seeds).
  int components = 0;
  std::vector<int> stack;
  for (size_t s = 0; s < nf; ++s) {
    if (component[s] >= 0) continue;
    component[s] = components;
    stack.assign(1, static_cast<int>(s));
    while (!stack.empty()) {
      int f = stack.back();
      stack.pop_back();
      for (auto g : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).faces())
        if (component[g.idx()] < 0) {
          component[g.idx()] = components;
          stack.push_back(g.idx());
        }
    }
    ++components;
  }
  std::vector<Vec3> centroidSum(components, Vec3(0, 0, 0));
  std::vector<int> count(components, 0);
  std::vector<Vec3> faceCentroid(nf);
  for (auto f : mesh.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : f.vertices()) c += mesh.point(v);
    faceCentroid[f.idx()] = c / 3.0;
    centroidSum[component[f.idx()]] += c / 3.0;
    ++count[component[f.idx()]];
  }
  std::vector<int> seed(components, -1);
  std::vector<double> best(components, std::numeric_limits<double>::infinity());
  for (size_t f = 0; f < nf; ++f) {
    int c = component[f];
    double d = (faceCentroid[f] - centroidSum[c] / count[c]).sqrnorm();
    if (d < best[c]) {
      best[c] = d;
      seed[c] = static_cast<int>(f);
    }
  }
  if (seedFace >= 0 && static_cast<size_t>(seedFace) < nf) seed[component[seedFace]] = seedFace;
  std::vector<char> visited(nf, 0);
  std::queue<int> queue;
  for (int c = 0; c < components; ++c) {
    visited[seed[c]] = 1;
    queue.push(seed[c]);
  }
  while (!queue.empty()) {
    int f = queue.front();
    queue.pop();
    for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges()) {
      auto g = h.opp().face();
      if (!g.is_valid() || visited[g.idx()]) continue;
      visited[g.idx()] = 1;
      inTree[h.edge().idx()] = 1;
      queue.push(g.idx());
    }
  }
  return inTree;
}

}  // namespace quadcage
