#include "local/LocalField.h"

#include <algorithm>
#include <iterator>

namespace quadcage {

LocalFieldResult computeLocalCrossField(const TriMesh& mesh, const SurfaceGeometry& geometry, const Region& region,
                                        const FieldConstraints& constraints, const CrossField& current,
                                        const LocalFieldOptions& options,
                                        const std::vector<int>* currentSingularVertices) {
  LocalFieldResult result;
  const bool whole = region.innerFaces.size() == mesh.n_faces();
  FieldScope scope;
  if (!whole) {
    scope.faceFree.assign(mesh.n_faces(), 0);
    for (int f : region.innerFaces) scope.faceFree[f] = 1;
    scope.nearScopeOnly = currentSingularVertices != nullptr;
  }
  // The whole mesh: exactly the global call (its gauge face gets angle 0, as globally).
  CrossFieldOptions local = options.field;
  local.mixedInteger.simplicialFactor = local.mixedInteger.simplicialFactor || options.simplicialFactor;
  result.solve = whole ? computeCrossField(mesh, geometry, constraints, options.field)
                       : computeCrossField(mesh, geometry, constraints, local, scope, &current);
  if (scope.nearScopeOnly) {
    // The current singularities off the region, the new ones on it, both ascending.
    std::vector<int> outside, inside;
    for (int v : *currentSingularVertices)
      if (!region.isRegionVertex[v]) outside.push_back(v);
    for (const Singularity& s : result.solve.indices.singularities)
      if (region.isRegionVertex[s.vertex]) inside.push_back(s.vertex);
    std::merge(outside.begin(), outside.end(), inside.begin(), inside.end(), std::back_inserter(result.singularVertices));
  } else {
    for (const Singularity& s : result.solve.indices.singularities) result.singularVertices.push_back(s.vertex);
  }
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
