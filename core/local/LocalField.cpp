#include "local/LocalField.h"

namespace quadcage {

LocalFieldResult computeLocalCrossField(const TriMesh& mesh, const SurfaceGeometry& geometry, const Region& region,
                                        const FieldConstraints& constraints, const CrossField& current,
                                        const LocalFieldOptions& options) {
  LocalFieldResult result;
  const bool whole = region.innerFaces.size() == mesh.n_faces();
  FieldScope scope;
  if (!whole) {
    scope.faceFree.assign(mesh.n_faces(), 0);
    for (int f : region.innerFaces) scope.faceFree[f] = 1;
  }
  // The whole mesh: exactly the global call (its gauge face gets angle 0, as globally).
  result.solve = whole ? computeCrossField(mesh, geometry, constraints, options.field)
                       : computeCrossField(mesh, geometry, constraints, options.field, scope, &current);
  for (const Singularity& s : result.solve.indices.singularities) result.singularVertices.push_back(s.vertex);
  // Counts over the region's vertices; the index sum over its interior vertices
  // (4 I = 4 I0 - sum p, summed without building the whole mesh's indices again).
  auto index4 = [&](const CrossField& field, int v) {
    int sum = 0;
    for (auto h : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(v)), mesh).outgoing_halfedges())
      sum += acrossSign(h) * field.periodJump[h.edge().idx()];
    return geometry.baseIndex4[v] - sum;
  };
  for (int v : region.vertices) {
    if (geometry.boundaryVertex[v]) continue;
    const int before = index4(current, v), after = result.solve.indices.index4[v];
    if (before != 0) ++result.regionSingularitiesBefore, result.regionIndex4Before += before;
    if (after != 0) ++result.regionSingularitiesAfter, result.regionIndex4After += after;
  }
  return result;
}

}  // namespace quadcage
