#include "cut/CutGraph.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include "mesh/UnionFind.h"

namespace quadcage {

namespace {

// Dual spanning tree by BFS from one seed per component; returns per edge whether the
// tree crosses it.
std::vector<char> dualSpanningTree(const TriMesh& mesh, const CutGraphOptions& options) {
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
  if (options.seedFace >= 0 && static_cast<size_t>(options.seedFace) < nf) seed[component[options.seedFace]] = options.seedFace;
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

}  // namespace

CutGraph computeCutGraph(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<int>& singularVertices,
                         const CutGraphOptions& options) {
  const size_t ne = mesh.n_edges(), nv = mesh.n_vertices();
  CutGraph cut;
  cut.edgeKind.assign(ne, CutKind::None);
  std::vector<char> inTree = dualSpanningTree(mesh, options);
  std::vector<int> degree(nv, 0);
  for (auto e : mesh.edges()) {
    if (e.is_boundary()) {
      ++degree[e.v0().idx()];
      ++degree[e.v1().idx()];
    } else if (!inTree[e.idx()]) {
      cut.edgeKind[e.idx()] = CutKind::Disk;
      ++degree[e.v0().idx()];
      ++degree[e.v1().idx()];
    }
  }
  // Prune dangling cut edges; boundary edges stay.
  std::vector<int> queue;
  for (size_t v = 0; v < nv; ++v)
    if (degree[v] == 1) queue.push_back(static_cast<int>(v));
  while (!queue.empty()) {
    int v = queue.back();
    queue.pop_back();
    if (degree[v] != 1) continue;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges()) {
      auto e = h.edge();
      if (cut.edgeKind[e.idx()] == CutKind::None) continue;
      cut.edgeKind[e.idx()] = CutKind::None;
      --degree[v];
      int w = h.to().idx();
      if (--degree[w] == 1) queue.push_back(w);
      break;
    }
  }
  // Vertices on the graph: cut or boundary.
  std::vector<char> onGraph(nv, 0);
  for (size_t v = 0; v < nv; ++v) onGraph[v] = degree[v] > 0;
  // Connect each singularity by a shortest path (edge lengths) to the graph. In a
  // component with no graph yet (a sphere), the first singularity starts it.
  std::vector<double> distance(nv, std::numeric_limits<double>::infinity());
  std::vector<int> parentHalfedge(nv, -1);
  std::vector<int> touched;
  std::vector<int> sortedSingular = singularVertices;
  std::sort(sortedSingular.begin(), sortedSingular.end());
  for (int s : sortedSingular) {
    if (s < 0 || static_cast<size_t>(s) >= nv || onGraph[s]) continue;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    distance[s] = 0;
    touched.assign(1, s);
    heap.push({0.0, s});
    int reached = -1;
    while (!heap.empty()) {
      auto [d, v] = heap.top();
      heap.pop();
      if (d > distance[v]) continue;
      if (onGraph[v]) {
        reached = v;
        break;
      }
      for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges()) {
        if (h.edge().is_boundary()) continue;
        int w = h.to().idx();
        double nd = d + geometry.edgeLength[h.edge().idx()];
        if (nd < distance[w]) {
          if (std::isinf(distance[w])) touched.push_back(w);
          distance[w] = nd;
          parentHalfedge[w] = h.idx();
          heap.push({nd, w});
        }
      }
    }
    if (reached >= 0) {
      for (int v = reached; v != s;) {
        auto h = OpenMesh::make_smart(mesh.halfedge_handle(static_cast<unsigned>(parentHalfedge[v])), mesh);
        cut.edgeKind[h.edge().idx()] = CutKind::Singularity;
        onGraph[v] = 1;
        v = h.from().idx();
      }
    }
    onGraph[s] = 1;  // also when nothing was reached: it roots the graph of its component
    for (int v : touched) {
      distance[v] = std::numeric_limits<double>::infinity();
      parentHalfedge[v] = -1;
    }
  }
  for (auto kind : cut.edgeKind) {
    if (kind == CutKind::Disk) ++cut.diskCutEdges;
    if (kind == CutKind::Singularity) ++cut.singularityCutEdges;
  }
  return cut;
}

CutMeshTopology cutMeshTopology(const TriMesh& mesh, const CutGraph& cut) {
  CutMeshTopology topo;
  const size_t nh = mesh.n_halfedges();
  UnionFind corners(nh);
  UnionFind faces(mesh.n_faces());
  for (auto e : mesh.edges()) {
    if (e.is_boundary() || cut.isCut(e.idx())) continue;
    auto h0 = e.h0(), h1 = e.h1();
    faces.unite(static_cast<size_t>(h0.face().idx()), static_cast<size_t>(h1.face().idx()));
    // Corner at to(h0) in face(h0) is the corner at from(h1) in face(h1), i.e. to(prev(h1)).
    corners.unite(static_cast<size_t>(h0.idx()), static_cast<size_t>(h1.prev().idx()));
    corners.unite(static_cast<size_t>(h1.idx()), static_cast<size_t>(h0.prev().idx()));
  }
  topo.cornerInstance.assign(nh, -1);
  std::vector<int> rootInstance(nh, -1);
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    size_t root = corners.find(static_cast<size_t>(h.idx()));
    if (rootInstance[root] < 0) {
      rootInstance[root] = topo.instances++;
      topo.instanceVertex.push_back(h.to().idx());
    }
    topo.cornerInstance[h.idx()] = rootInstance[root];
  }
  std::vector<char> seen(mesh.n_faces(), 0);
  for (auto f : mesh.faces()) {
    size_t root = faces.find(static_cast<size_t>(f.idx()));
    if (!seen[root]) {
      seen[root] = 1;
      ++topo.components;
    }
  }
  int64_t edges = static_cast<int64_t>(mesh.n_edges()) + cut.cutEdges();
  topo.eulerCharacteristic = topo.instances - edges + static_cast<int64_t>(mesh.n_faces());
  return topo;
}

}  // namespace quadcage
