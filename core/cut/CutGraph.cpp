#include "cut/CutGraph.h"

#include <algorithm>

#include "cut/DualSpanningTree.h"
#include "cut/EdgePathSearch.h"
#include "mesh/UnionFind.h"

namespace quadcage {

CutGraph computeCutGraph(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<int>& singularVertices,
                         const CutGraphOptions& options) {
  const size_t ne = mesh.n_edges(), nv = mesh.n_vertices();
  CutGraph cut;
  cut.edgeKind.assign(ne, CutKind::None);
  std::vector<char> inTree = dualSpanningTree(mesh, options.seedFace);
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
  EdgePathSearch search(mesh, geometry.edgeLength);
  std::vector<int> sortedSingular = singularVertices;
  std::sort(sortedSingular.begin(), sortedSingular.end());
  for (int s : sortedSingular) {
    if (s < 0 || static_cast<size_t>(s) >= nv || onGraph[s]) continue;
    search.run({s}, [&](int e) { return !mesh.is_boundary(mesh.edge_handle(static_cast<unsigned>(e))); },
               [&](int v) { return onGraph[v] != 0; },
               [&](int e, int v) {
                 if (e >= 0) cut.edgeKind[e] = CutKind::Singularity;
                 onGraph[v] = 1;
               });
    onGraph[s] = 1;  // also when nothing was reached: it roots the graph of its component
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
