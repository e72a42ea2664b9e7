#include "local/LocalState.h"

#include <algorithm>
#include <cstring>

namespace quadcage {

LocalState makeLocalState(const FieldStage& field, const MapStage& map) {
  LocalState s;
  s.constraints = field.constraints;
  s.field = field.field.field;
  s.singularVertices = field.singularVertices;
  std::sort(s.singularVertices.begin(), s.singularVertices.end());
  s.cut = field.cut;
  s.combed = map.miq.combedField;
  s.map = map.miq.map;
  return s;
}

namespace {
// Bitwise: -0.0 != 0.0 and NaN == NaN, as a memcmp sees them.
bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameConstraints(const FieldConstraints& a, const FieldConstraints& b) {
  if (a.directions.size() != b.directions.size() || a.featureEdge != b.featureEdge || a.lineEdge != b.lineEdge)
    return false;
  if (a.indexTargets.size() != b.indexTargets.size()) return false;
  for (size_t i = 0; i < a.indexTargets.size(); ++i)
    if (a.indexTargets[i].vertex != b.indexTargets[i].vertex || a.indexTargets[i].index4 != b.indexTargets[i].index4)
      return false;
  for (size_t i = 0; i < a.directions.size(); ++i)
    if (a.directions[i].face != b.directions[i].face || !sameBits(a.directions[i].theta, b.directions[i].theta) ||
        a.directions[i].source != b.directions[i].source)
      return false;
  return true;
}
}  // namespace

namespace {
// Per element: whether a and b agree on it (an index outside either is a difference).
bool sameFace(const LocalState& a, const LocalState& b, size_t f) {
  return f < a.field.theta.size() && f < b.field.theta.size() && sameBits(a.field.theta[f], b.field.theta[f]) &&
         f < a.combed.theta.size() && f < b.combed.theta.size() && sameBits(a.combed.theta[f], b.combed.theta[f]);
}
bool sameEdge(const LocalState& a, const LocalState& b, size_t e) {
  return e < a.field.periodJump.size() && e < b.field.periodJump.size() &&
         a.field.periodJump[e] == b.field.periodJump[e] && e < a.combed.periodJump.size() &&
         e < b.combed.periodJump.size() && a.combed.periodJump[e] == b.combed.periodJump[e] &&
         e < a.cut.edgeKind.size() && e < b.cut.edgeKind.size() && a.cut.edgeKind[e] == b.cut.edgeKind[e];
}
bool sameCorner(const LocalState& a, const LocalState& b, size_t h) {
  return h < a.map.cornerUv.size() && h < b.map.cornerUv.size() &&
         sameBits(a.map.cornerUv[h][0], b.map.cornerUv[h][0]) && sameBits(a.map.cornerUv[h][1], b.map.cornerUv[h][1]);
}
}  // namespace

StateDiff diffStates(const LocalState& a, const LocalState& b) {
  StateDiff d;
  d.constraintsChanged = !sameConstraints(a.constraints, b.constraints);
  const size_t nf = std::max(a.field.theta.size(), b.field.theta.size());
  for (size_t f = 0; f < nf; ++f)
    if (!sameFace(a, b, f)) d.faces.push_back(static_cast<int>(f));
  const size_t ne = std::max(a.field.periodJump.size(), b.field.periodJump.size());
  for (size_t e = 0; e < ne; ++e)
    if (!sameEdge(a, b, e)) d.edges.push_back(static_cast<int>(e));
  const size_t nh = std::max(a.map.cornerUv.size(), b.map.cornerUv.size());
  for (size_t h = 0; h < nh; ++h)
    if (!sameCorner(a, b, h)) d.halfedges.push_back(static_cast<int>(h));
  return d;
}

StateDiff diffStatesNear(const TriMesh& mesh, const LocalState& a, const LocalState& b, const std::vector<int>& faces) {
  StateDiff d;
  d.constraintsChanged = !sameConstraints(a.constraints, b.constraints);
  std::vector<int> candidateFaces = faces, edges, corners;
  edges.reserve(3 * faces.size());
  corners.reserve(3 * faces.size());
  for (int f : faces) {
    // A face's half-edges: h, next(h), prev(h).
    const int h = mesh.halfedge_handle(mesh.face_handle(static_cast<unsigned>(f))).idx();
    const int n = mesh.next_halfedge_handle(OpenMesh::HalfedgeHandle(h)).idx();
    const int p = mesh.prev_halfedge_handle(OpenMesh::HalfedgeHandle(h)).idx();
    for (int k : {h, n, p}) {
      corners.push_back(k);
      edges.push_back(mesh.edge_handle(OpenMesh::HalfedgeHandle(k)).idx());
    }
  }
  for (std::vector<int>* list : {&candidateFaces, &edges, &corners}) {
    if (!std::is_sorted(list->begin(), list->end())) std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  for (int f : candidateFaces)
    if (!sameFace(a, b, size_t(f))) d.faces.push_back(f);
  for (int e : edges)
    if (!sameEdge(a, b, size_t(e))) d.edges.push_back(e);
  for (int h : corners)
    if (!sameCorner(a, b, size_t(h))) d.halfedges.push_back(h);
  return d;
}

bool identicalStates(const LocalState& a, const LocalState& b) {
  StateDiff d = diffStates(a, b);
  return d.faces.empty() && d.edges.empty() && d.halfedges.empty() && !d.constraintsChanged &&
         a.singularVertices == b.singularVertices && sameBits(a.map.scale, b.map.scale) &&
         a.cut.diskCutEdges == b.cut.diskCutEdges && a.cut.singularityCutEdges == b.cut.singularityCutEdges &&
         a.nonQuadFaces == b.nonQuadFaces && a.extractionClean == b.extractionClean;
}

}  // namespace quadcage
