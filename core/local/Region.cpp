#include "local/Region.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "mesh/UnionFind.h"

namespace quadcage {

Region makeRegion(const TriMesh& mesh, const std::vector<int>& innerFaces) {
  if (innerFaces.empty()) throw std::invalid_argument("region: no inner faces");
  Region r;
  const int nf = static_cast<int>(mesh.n_faces()), ne = static_cast<int>(mesh.n_edges()),
            nh = static_cast<int>(mesh.n_halfedges()), nv = static_cast<int>(mesh.n_vertices());
  r.faceRole.assign(nf, RegionRole::None);
  for (int f : innerFaces) {
    if (f < 0 || f >= nf) throw std::invalid_argument("region: face " + std::to_string(f) + " is not in the mesh");
    r.faceRole[f] = RegionRole::Inner;
  }
  // Everything below visits the inner faces, their vertices and the faces, edges and
  // half-edges around those (O(region)); the per-element role arrays are whole-mesh.
  r.innerFaces = innerFaces;
  std::sort(r.innerFaces.begin(), r.innerFaces.end());
  r.innerFaces.erase(std::unique(r.innerFaces.begin(), r.innerFaces.end()), r.innerFaces.end());
  r.isRegionVertex.assign(nv, 0);
  for (int f : r.innerFaces)
    for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).vertices())
      if (!r.isRegionVertex[v.idx()]) {
        r.isRegionVertex[v.idx()] = 1;
        r.vertices.push_back(v.idx());
      }
  std::sort(r.vertices.begin(), r.vertices.end());
  for (int v : r.vertices)
    for (auto f : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).faces())
      if (r.faceRole[f.idx()] == RegionRole::None) {
        r.faceRole[f.idx()] = RegionRole::Outer;
        r.outerFaces.push_back(f.idx());
      }
  std::sort(r.outerFaces.begin(), r.outerFaces.end());

  // Edges: both faces inner / both outer / any other edge of an inner face.
  r.edgeRole.assign(ne, RegionRole::None);
  auto role = [&](OpenMesh::SmartHalfedgeHandle h) {
    return h.is_boundary() ? RegionRole::None : r.faceRole[h.face().idx()];
  };
  std::vector<int> candidates;  // edges of inner and outer faces: no other edge has a role
  for (const std::vector<int>* faces : {&r.innerFaces, &r.outerFaces})
    for (int f : *faces)
      for (auto h : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).halfedges())
        candidates.push_back(h.edge().idx());
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  for (int ei : candidates) {
    auto e = OpenMesh::make_smart(mesh.edge_handle(static_cast<unsigned>(ei)), mesh);
    RegionRole a = role(e.h0()), b = role(e.h1());
    if (a == RegionRole::Inner && b == RegionRole::Inner) r.edgeRole[ei] = RegionRole::Inner;
    else if (a == RegionRole::Outer && b == RegionRole::Outer) r.edgeRole[ei] = RegionRole::Outer;
    else if (a == RegionRole::Inner || b == RegionRole::Inner) r.edgeRole[ei] = RegionRole::Boundary;
    if (e.is_boundary() && (a == RegionRole::Inner || b == RegionRole::Inner)) r.touchesMeshBoundary = true;
    if (r.edgeRole[ei] == RegionRole::Inner) r.innerEdges.push_back(ei);
    if (r.edgeRole[ei] == RegionRole::Boundary) r.boundaryEdges.push_back(ei);
    if (r.edgeRole[ei] == RegionRole::Outer) r.outerEdges.push_back(ei);
  }
  r.halfedgeRole.assign(nh, RegionRole::None);
  candidates.clear();  // half-edges pointing to a region vertex
  for (int v : r.vertices)
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).incoming_halfedges())
      if (!h.is_boundary()) candidates.push_back(h.idx());
  std::sort(candidates.begin(), candidates.end());
  for (int h : candidates) {
    r.halfedgeRole[h] = r.faceRole[mesh.face_handle(mesh.halfedge_handle(static_cast<unsigned>(h))).idx()];  // in T_R
    if (r.halfedgeRole[h] == RegionRole::Inner) r.innerHalfedges.push_back(h);
    if (r.halfedgeRole[h] == RegionRole::Outer) r.outerHalfedges.push_back(h);
  }

  // Local indices.
  auto number = [](int size, std::initializer_list<const std::vector<int>*> parts, std::vector<int>& index,
                   std::vector<int>& global) {
    index.assign(size, -1);
    for (const auto* part : parts)
      for (int g : *part) {
        index[g] = static_cast<int>(global.size());
        global.push_back(g);
      }
  };
  number(nf, {&r.innerFaces, &r.outerFaces}, r.faceIndex, r.localFace);
  number(ne, {&r.innerEdges, &r.boundaryEdges, &r.outerEdges}, r.edgeIndex, r.localEdge);
  number(nh, {&r.innerHalfedges, &r.outerHalfedges}, r.halfedgeIndex, r.localHalfedge);

  // Components through inner and boundary edges; whether each has outer faces.
  UnionFind components(nv);
  for (int e : r.innerEdges) components.unite(OpenMesh::make_smart(mesh.edge_handle(e), mesh).v0().idx(), OpenMesh::make_smart(mesh.edge_handle(e), mesh).v1().idx());
  for (int e : r.boundaryEdges) components.unite(OpenMesh::make_smart(mesh.edge_handle(e), mesh).v0().idx(), OpenMesh::make_smart(mesh.edge_handle(e), mesh).v1().idx());
  std::vector<int> componentOfRoot(nv, -1);
  r.vertexComponent.assign(nv, -1);
  for (int v : r.vertices) {
    int root = components.find(v);
    if (componentOfRoot[root] < 0) componentOfRoot[root] = r.components++;
    r.vertexComponent[v] = componentOfRoot[root];
  }
  r.componentHasOuterFaces.assign(r.components, 0);
  for (int f : r.outerFaces)
    for (auto v : OpenMesh::make_smart(mesh.face_handle(f), mesh).vertices())
      if (r.isRegionVertex[v.idx()]) r.componentHasOuterFaces[r.vertexComponent[v.idx()]] = 1;

  // Topology of the inner faces as a surface: chi = V - E + F, loops of boundary edges.
  r.eulerCharacteristic = static_cast<int>(r.vertices.size()) -
                          static_cast<int>(r.innerEdges.size() + r.boundaryEdges.size()) +
                          static_cast<int>(r.innerFaces.size());
  std::vector<char> seen(nh, 0);
  for (int e : r.boundaryEdges) {
    auto edge = OpenMesh::make_smart(mesh.edge_handle(e), mesh);
    // The halfedge whose face is not inner walks the loop with the region on its right.
    auto start = role(edge.h0()) == RegionRole::Inner ? edge.h1() : edge.h0();
    if (seen[start.idx()]) continue;
    ++r.boundaryLoops;
    auto h = start;
    do {
      seen[h.idx()] = 1;
      // The next one leaves to(h): turn around to(h) through the non-inner faces until the
      // face across is inner (it must come: h's own opposite is inner).
      auto next = h.next();
      for (int turns = 0; !(role(next) != RegionRole::Inner && role(next.opp()) == RegionRole::Inner) && turns < nh;
           ++turns)
        next = next.opp().next();
      h = next;
    } while (h != start && !seen[h.idx()]);
  }
  return r;
}

std::vector<int> growFaces(const TriMesh& mesh, const std::vector<int>& faces, int rings) {
  std::vector<char> in(mesh.n_faces(), 0);
  std::vector<int> front;
  for (int f : faces)
    if (f >= 0 && f < static_cast<int>(mesh.n_faces()) && !in[f]) {
      in[f] = 1;
      front.push_back(f);
    }
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<int> next;
    for (int f : front)
      for (auto v : OpenMesh::make_smart(mesh.face_handle(f), mesh).vertices())
        for (auto g : v.faces())
          if (!in[g.idx()]) {
            in[g.idx()] = 1;
            next.push_back(g.idx());
          }
    front.swap(next);
  }
  std::vector<int> grown;
  for (int f = 0; f < static_cast<int>(mesh.n_faces()); ++f)
    if (in[f]) grown.push_back(f);
  return grown;
}

}  // namespace quadcage
