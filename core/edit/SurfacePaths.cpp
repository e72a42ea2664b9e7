#include "edit/SurfacePaths.h"

#include <algorithm>
#include <functional>
#include <limits>
#include <queue>

#include "comb/StrokeRegion.h"

namespace quadcage {

namespace {
using Item = std::pair<double, int>;
using MinQueue = std::priority_queue<Item, std::vector<Item>, std::greater<Item>>;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Dijkstra from `sources`; stops when `stop` is settled or beyond `bound`.
void dijkstra(const TriMesh& mesh, const std::vector<int>& sources, int stop, double bound, std::vector<double>& distance,
              std::vector<int>& parent) {
  distance.assign(mesh.n_vertices(), kInfinity);
  parent.assign(mesh.n_vertices(), -1);
  MinQueue queue;
  for (int source : sources) {
    distance[source] = 0;
    queue.push({0.0, source});
  }
  while (!queue.empty()) {
    auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v]) continue;
    if (v == stop) return;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges()) {
      const int w = h.to().idx();
      const double next = d + mesh.calc_edge_length(h);
      if (next <= bound && next < distance[w]) {
        distance[w] = next;
        parent[w] = v;
        queue.push({next, w});
      }
    }
  }
}
}  // namespace

std::vector<int> shortestVertexPath(const TriMesh& mesh, int a, int b) {
  std::vector<double> distance;
  std::vector<int> parent;
  dijkstra(mesh, {a}, b, kInfinity, distance, parent);
  if (distance[b] == kInfinity) return {};
  std::vector<int> path;
  for (int v = b; v != -1; v = parent[v]) path.push_back(v);
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<double> edgeDistances(const TriMesh& mesh, int source, double bound) {
  std::vector<double> distance;
  std::vector<int> parent;
  dijkstra(mesh, {source}, -1, bound, distance, parent);
  return distance;
}

std::vector<double> edgeDistances(const TriMesh& mesh, const std::vector<int>& sources, double bound) {
  std::vector<double> distance;
  std::vector<int> parent;
  dijkstra(mesh, sources, -1, bound, distance, parent);
  return distance;
}

std::vector<int> pathCorridor(const TriMesh& mesh, const std::vector<int>& pathVertices, double radius) {
  std::vector<SurfaceSample> samples;
  for (int v : pathVertices)
    for (auto f : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).faces())
      samples.push_back({f.idx(), {1.0 / 3, 1.0 / 3, 1.0 / 3}});
  return strokeRegion(mesh, samples, radius).faces;
}

int nearestVertex(const TriMesh& mesh, const Vec3& p) {
  int best = -1;
  double bestDistance = kInfinity;
  for (auto v : mesh.vertices()) {
    const double d = (mesh.point(v) - p).sqrnorm();
    if (d < bestDistance) bestDistance = d, best = v.idx();
  }
  return best;
}

}  // namespace quadcage
