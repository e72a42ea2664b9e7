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
  FieldIndices before = computeFieldIndices(mesh, geometry, current);
  for (int v : region.vertices) {
    if (before.index4[v] != 0) ++result.regionSingularitiesBefore, result.regionIndex4Before += before.index4[v];
    if (result.solve.indices.index4[v] != 0)
      ++result.regionSingularitiesAfter, result.regionIndex4After += result.solve.indices.index4[v];
  }
  return result;
}

}  // namespace quadcage
