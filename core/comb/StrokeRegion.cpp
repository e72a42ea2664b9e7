#include "comb/StrokeRegion.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

namespace quadcage {

StrokeRegion strokeRegion(const TriMesh& mesh, const std::vector<SurfaceSample>& samples, double radius) {
  StrokeRegion r;
  const size_t nf = mesh.n_faces();
  std::vector<Vec3> centroid(nf, Vec3(0, 0, 0));
  for (auto f : mesh.faces())
    for (auto v : f.vertices()) centroid[f.idx()] += mesh.point(v) / 3.0;
  r.distance.assign(nf, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (const SurfaceSample& s : samples)
    if (s.face >= 0 && static_cast<size_t>(s.face) < nf && r.distance[s.face] != 0) {
      r.distance[s.face] = 0;
      r.pathFaces.push_back(s.face);
      queue.push({0.0, s.face});
    }
  std::sort(r.pathFaces.begin(), r.pathFaces.end());
  while (!queue.empty()) {
    auto [d, f] = queue.top();
    queue.pop();
    if (d > r.distance[f]) continue;
    r.faces.push_back(f);
    for (auto g : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).faces()) {
      const double next = d + (centroid[f] - centroid[g.idx()]).norm();
      if (next <= radius && next < r.distance[g.idx()]) {
        r.distance[g.idx()] = next;
        queue.push({next, g.idx()});
      }
    }
  }
  std::sort(r.faces.begin(), r.faces.end());
  r.faces.erase(std::unique(r.faces.begin(), r.faces.end()), r.faces.end());
  return r;
}

}  // namespace quadcage
