#pragma once
// The local cross field (thesis 3.2) as a scope of the global solver: inner faces free,
// outer faces keep their angle, outer edges (both faces fixed) keep their period jump,
// boundary edges (an inner face on one side) are free. What the thesis lists beyond
// that is what computeCrossField already does for a scope: the Dijkstra ("Voronoi")
// forest grown from all fixed faces (outer ring and inner constraints) sets p = 0 on
// its edges, and a region component without outer faces and constraints gets one gauge
// face. A region of all faces is the global problem.
#include "field/CrossFieldSolver.h"
#include "local/Region.h"

namespace quadcage {

struct LocalFieldOptions {
  CrossFieldOptions field;
  // A region smaller than the mesh factors its (small) system simplicially
  // (MixedIntegerOptions::simplicialFactor); a region of all faces is the global call.
  bool simplicialFactor = true;
};

struct LocalFieldResult {
  CrossFieldResult solve;  // field on the whole mesh: outside bit-identical to `current`
  std::vector<int> singularVertices;  // of the new field, ascending (whole mesh)
  // At the region's interior (not mesh-boundary) vertices: singularities and 4 * index sum.
  int regionSingularitiesBefore = 0, regionSingularitiesAfter = 0;
  int regionIndex4Before = 0, regionIndex4After = 0;
};

// `constraints`: the direction constraints to honour (those on faces outside the region
// are ignored: the faces are fixed anyway). `currentSingularVertices` (optional): the
// singular vertices of `current` (ascending, all of them, as LocalState holds them);
// with it the indices are recomputed at the region's vertices only (O(region): every
// other vertex keeps its faces and edges, so its index), and solve.indices hold only
// those (FieldScope::nearScopeOnly). The result is the same either way.
LocalFieldResult computeLocalCrossField(const TriMesh& mesh, const SurfaceGeometry& geometry, const Region& region,
                                        const FieldConstraints& constraints, const CrossField& current,
                                        const LocalFieldOptions& options = {},
                                        const std::vector<int>* currentSingularVertices = nullptr);

}  // namespace quadcage
