#include "session/StateDelta.h"

#include <stdexcept>

namespace quadcage {

namespace {
StateValues capture(const LocalState& s, const StateDiff& d) {
  StateValues v;
  for (int f : d.faces) {
    v.theta.push_back(s.field.theta[f]);
    v.combedTheta.push_back(s.combed.theta[f]);
  }
  for (int e : d.edges) {
    v.periodJump.push_back(s.field.periodJump[e]);
    v.combedPeriodJump.push_back(s.combed.periodJump[e]);
    v.edgeKind.push_back(s.cut.edgeKind[e]);
  }
  for (int h : d.halfedges) v.uv.push_back(s.map.cornerUv[h]);
  if (d.constraintsChanged) v.constraints = s.constraints;
  v.singularVertices = s.singularVertices;
  v.diskCutEdges = s.cut.diskCutEdges;
  v.singularityCutEdges = s.cut.singularityCutEdges;
  v.nonQuadFaces = s.nonQuadFaces;
  v.extractionClean = s.extractionClean;
  return v;
}
}  // namespace

namespace {
void requireSameSizes(const LocalState& before, const LocalState& after) {
  if (before.field.theta.size() != after.field.theta.size() || before.combed.theta.size() != after.combed.theta.size() ||
      before.field.periodJump.size() != after.field.periodJump.size() ||
      before.combed.periodJump.size() != after.combed.periodJump.size() ||
      before.cut.edgeKind.size() != after.cut.edgeKind.size() || before.map.cornerUv.size() != after.map.cornerUv.size())
    throw std::invalid_argument("makeStateDelta: states of different meshes");
}
StateDelta deltaOf(const LocalState& before, const LocalState& after, StateDiff where) {
  StateDelta d;
  d.where = std::move(where);
  d.before = capture(before, d.where);
  d.after = capture(after, d.where);
  return d;
}
}  // namespace

StateDelta makeStateDelta(const LocalState& before, const LocalState& after) {
  requireSameSizes(before, after);
  return deltaOf(before, after, diffStates(before, after));
}

StateDelta makeStateDelta(const TriMesh& mesh, const LocalState& before, const LocalState& after,
                          const std::vector<int>& faces) {
  requireSameSizes(before, after);
  // Both give the same diff. The whole-mesh one is a linear scan of the state arrays,
  // the near one sorts the region's edges and corners: on armadillo (86k faces) they
  // cost the same at a 2.8k-face region (~1.3 ms) and the scan wins from ~6k faces on,
  // so sort only for regions under 1/16 of the mesh (the near one then wins more the
  // larger the mesh).
  if (16 * faces.size() < mesh.n_faces()) return deltaOf(before, after, diffStatesNear(mesh, before, after, faces));
  return deltaOf(before, after, diffStates(before, after));
}

void applyStateDelta(LocalState& s, const StateDelta& delta, bool forward) {
  const StateValues& v = forward ? delta.after : delta.before;
  const StateDiff& d = delta.where;
  for (size_t i = 0; i < d.faces.size(); ++i) {
    s.field.theta[d.faces[i]] = v.theta[i];
    s.combed.theta[d.faces[i]] = v.combedTheta[i];
  }
  for (size_t i = 0; i < d.edges.size(); ++i) {
    s.field.periodJump[d.edges[i]] = v.periodJump[i];
    s.combed.periodJump[d.edges[i]] = v.combedPeriodJump[i];
    s.cut.edgeKind[d.edges[i]] = v.edgeKind[i];
  }
  for (size_t i = 0; i < d.halfedges.size(); ++i) s.map.cornerUv[d.halfedges[i]] = v.uv[i];
  if (d.constraintsChanged) s.constraints = v.constraints;
  s.singularVertices = v.singularVertices;
  s.cut.diskCutEdges = v.diskCutEdges;
  s.cut.singularityCutEdges = v.singularityCutEdges;
  s.nonQuadFaces = v.nonQuadFaces;
  s.extractionClean = v.extractionClean;
}

}  // namespace quadcage
