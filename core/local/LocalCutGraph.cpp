#include "local/LocalCutGraph.h"

#include <algorithm>

#include "cut/EdgePathSearch.h"
#include "mesh/UnionFind.h"

namespace quadcage {

namespace {

// The region's path edges: inner and boundary, not on the mesh boundary.
bool isRegionPathEdge(const TriMesh& mesh, const Region& region, int e) {
  if (mesh.is_boundary(mesh.edge_handle(static_cast<unsigned>(e)))) return false;
  const RegionRole role = region.edgeRole[e];
  return role == RegionRole::Inner || role == RegionRole::Boundary;
}

}  // namespace

LocalCutResult computeLocalCutGraph(const TriMesh& mesh, const SurfaceGeometry& geometry, const Region& region,
                                    const CutGraph& current, const std::vector<int>& singularVertices) {
  LocalCutResult result;
  result.cut = current;
  CutGraph& cut = result.cut;
  const int nv = static_cast<int>(mesh.n_vertices());
  // 1. Keep disk cuts, clear singularity cuts on inner and boundary edges.
  auto clear = [&](int e) {
    if (cut.edgeKind[e] == CutKind::Singularity) {
      cut.edgeKind[e] = CutKind::None;
      ++result.clearedEdges;
    }
  };
  for (int e : region.innerEdges) clear(e);
  for (int e : region.boundaryEdges) clear(e);

  // Region vertices on the graph: on a cut edge (any role) or on the mesh boundary.
  std::vector<char> onGraph(nv, 0);
  for (int v : region.vertices) {
    bool entry = false;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges()) {
      const int e = h.edge().idx();
      if (h.edge().is_boundary() || cut.isCut(e)) onGraph[v] = 1;
      if (cut.isCut(e) && region.edgeRole[e] == RegionRole::Outer) entry = true;
    }
    result.entryPoints += entry;
  }

  // 2. Singularities at region vertices, in ascending order (as computeCutGraph).
  EdgePathSearch search(mesh, geometry.edgeLength);
  // The path edges as flags: the searches ask once per relaxation (thousands of times
  // per edge over a region's singularities), the mesh-boundary test reads two faces.
  std::vector<char> isPathEdge(mesh.n_edges(), 0);
  for (const std::vector<int>* edges : {&region.innerEdges, &region.boundaryEdges})
    for (int e : *edges) isPathEdge[e] = isRegionPathEdge(mesh, region, e);
  auto pathEdge = [&](int e) { return isPathEdge[e] != 0; };
  std::vector<int> sorted;
  for (int s : singularVertices)
    if (s >= 0 && s < nv && region.isRegionVertex[s]) sorted.push_back(s);
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  for (int s : sorted) {
    if (onGraph[s]) continue;
    int reached = search.run({s}, pathEdge, [&](int v) { return onGraph[v] != 0; }, [&](int e, int v) {
      if (e >= 0) {
        cut.edgeKind[e] = CutKind::Singularity;
        ++result.singularityPathEdges;
      }
      onGraph[v] = 1;
    });
    if (reached < 0) ++result.rootedComponents;
    onGraph[s] = 1;  // also when nothing was reached: it roots the graph of its component
  }

  // 2b. Entry points where a cleared cut path ended: the cut now stops there (a tip), and
  // the uncut inner fan around it would join the two sides of the outer seam, whose
  // rotation is fixed outside. Each such tip is continued into the region to the
  // nearest other graph vertex (this may close a global cycle, thesis fig. 3.8e).
  auto graphDegree = [&](int v) {
    int degree = 0;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges())
      degree += h.edge().is_boundary() || cut.isCut(h.edge().idx());
    return degree;
  };
  for (int a : region.vertices) {
    if (graphDegree(a) != 1) continue;
    bool entry = false;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(a)), mesh).outgoing_halfedges())
      entry = entry || (cut.isCut(h.edge().idx()) && region.edgeRole[h.edge().idx()] == RegionRole::Outer);
    if (!entry) continue;
    search.run({a}, pathEdge, [&](int v) { return v != a && onGraph[v] != 0; }, [&](int e, int v) {
      if (e >= 0 && !cut.isCut(e)) {
        cut.edgeKind[e] = CutKind::Singularity;
        ++result.entryPathEdges;
      }
      onGraph[v] = 1;
    });
  }

  // 3. Graph components inside the region: union-find over graph edges (cut or mesh
  // boundary) whose endpoints are both region vertices.
  UnionFind components(nv);
  auto graphEdge = [&](OpenMesh::SmartEdgeHandle e) { return e.is_boundary() || cut.isCut(e.idx()); };
  auto uniteEdges = [&](const std::vector<int>& edges) {
    for (int ei : edges) {
      auto e = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(ei)), mesh);
      if (!graphEdge(e)) continue;
      int a = e.v0().idx(), b = e.v1().idx();
      if (region.isRegionVertex[a] && region.isRegionVertex[b]) components.unite(a, b);
    }
  };
  uniteEdges(region.innerEdges);
  uniteEdges(region.boundaryEdges);
  uniteEdges(region.outerEdges);
  // Mesh-boundary edges of outer faces between region vertices are outer-role-less
  // (edgeRole None); include them too.
  for (int v : region.vertices)
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges())
      if (h.edge().is_boundary() && region.isRegionVertex[h.to().idx()]) components.unite(v, h.to().idx());

  // Per region component: discovered = the graph component of its smallest graph vertex;
  // join the nearest undiscovered graph vertex until none is left.
  std::vector<std::vector<int>> graphVertices(region.components);
  for (int v : region.vertices)
    if (onGraph[v]) graphVertices[region.vertexComponent[v]].push_back(v);
  std::vector<char> discovered(nv, 0);
  for (int c = 0; c < region.components; ++c) {
    const std::vector<int>& vertices = graphVertices[c];
    if (vertices.empty()) continue;
    const int anchor = vertices.front();
    std::vector<int> sources;
    auto absorb = [&]() {  // graph vertices now connected to the anchor
      for (int v : vertices)
        if (!discovered[v] && components.find(v) == components.find(anchor)) {
          discovered[v] = 1;
          sources.push_back(v);
        }
    };
    absorb();
    while (true) {
      int left = 0;
      for (int v : vertices) left += !discovered[v];
      if (left == 0) break;
      std::vector<int> pathVertices;
      int reached = search.run(sources, pathEdge, [&](int v) { return onGraph[v] && !discovered[v]; }, [&](int e, int v) {
        if (e >= 0 && !cut.isCut(e)) {
          cut.edgeKind[e] = CutKind::Singularity;
          ++result.connectionEdges;
        }
        pathVertices.push_back(v);
      });
      if (reached < 0) {  // cannot happen inside one region component; counted, not looped on
        std::vector<size_t> roots;
        for (int v : vertices)
          if (!discovered[v]) roots.push_back(components.find(v));
        std::sort(roots.begin(), roots.end());
        result.unreachedComponents += static_cast<int>(std::unique(roots.begin(), roots.end()) - roots.begin());
        break;
      }
      ++result.joinedComponents;
      for (int v : pathVertices) {
        components.unite(v, anchor);
        onGraph[v] = 1;
        if (!discovered[v]) {
          discovered[v] = 1;
          sources.push_back(v);
        }
      }
      components.unite(reached, anchor);
      absorb();
    }
  }

  cut.diskCutEdges = cut.singularityCutEdges = 0;
  for (auto kind : cut.edgeKind) {
    if (kind == CutKind::Disk) ++cut.diskCutEdges;
    if (kind == CutKind::Singularity) ++cut.singularityCutEdges;
  }
  return result;
}

CutValidity checkCutGraph(const TriMesh& mesh, const CutGraph& cut, const std::vector<int>& singularVertices) {
  CutValidity validity;
  CutMeshTopology topo = cutMeshTopology(mesh, cut);
  validity.cutMeshComponents = topo.components;
  // Per cut-mesh component: chi = instances - edges + faces, edges counted per side.
  UnionFind faces(mesh.n_faces());
  for (auto e : mesh.edges())
    if (!e.is_boundary() && !cut.isCut(e.idx())) faces.unite(e.h0().face().idx(), e.h1().face().idx());
  std::vector<int> rootIndex(mesh.n_faces(), -1);
  std::vector<long long> chi;
  auto component = [&](int f) {
    size_t root = faces.find(f);
    if (rootIndex[root] < 0) {
      rootIndex[root] = static_cast<int>(chi.size());
      chi.push_back(0);
    }
    return rootIndex[root];
  };
  std::vector<char> instanceSeen(topo.instances, 0);
  // Twice chi = 2 V + 2 F - 2 E; a face side of an uncut interior edge counts half an edge.
  for (auto f : mesh.faces()) {
    int c = component(f.idx());
    chi[c] += 2;
    for (auto h : f.halfedges()) {
      int i = topo.cornerInstance[h.idx()];
      if (!instanceSeen[i]) instanceSeen[i] = 1, chi[c] += 2;
      chi[c] -= (h.edge().is_boundary() || cut.isCut(h.edge().idx())) ? 2 : 1;
    }
  }
  for (long long& x : chi) x /= 2;
  validity.diskComponents = 0;
  for (long long x : chi) validity.diskComponents += x == 1;
  for (int s : singularVertices) {
    auto v = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(s)), mesh);
    bool on = v.is_boundary();
    for (auto h : v.outgoing_halfedges()) on = on || cut.isCut(h.edge().idx());
    validity.singularitiesOffCut += !on;
  }
  validity.valid = validity.diskComponents == static_cast<int>(chi.size()) && validity.singularitiesOffCut == 0;
  if (!validity.valid)
    validity.message = std::to_string(static_cast<int>(chi.size()) - validity.diskComponents) +
                       " cut-mesh components are not disks, " + std::to_string(validity.singularitiesOffCut) +
                       " singularities are off the cut";
  return validity;
}

}  // namespace quadcage
