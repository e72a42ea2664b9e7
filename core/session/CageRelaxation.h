#pragma once
// Relaxation of near-degenerate quads (issue 5): after extraction, the vertices of quads
// with a corner below 10 or above 170 degrees (QuadMeshQuality::nearDegenerateQuads) and
// their one-ring move tangentially and are projected back onto the input surface; a
// cage without such quads is not touched (bit for bit).
//  - A move is accepted only when it lowers the badness of the quads around the vertex
//    (sum of (fineAngle - score)^2 over quads below fineAngle; score: the smallest of the
//    corner angle, 180 - angle and 90 x scaled Jacobian) and no quad around it gets worse
//    (a quad below fineAngle may not lose score, one above may not drop below it); or,
//    when that finds nothing and a quad around the vertex is near-degenerate, when the
//    worst quad around it gets better while no other drops to a near-degenerate score
//    (a tangle needs a good quad to give a little). Either way no quad around it may
//    stray farther from the surface than the active quads did before (sampled at its
//    centre and edge midpoints): the Hausdorff distance does not grow.
//  - Vertices on the input boundary or on feature edges (the map's iso-line edges) slide
//    along their polyline; at its ends, junctions and corners they stay.
//  - The result depends on the cage's combinatorics, its vertices' grid identities
//    (keys) and positions only, never on how vertices and faces are numbered: vertices
//    are visited in key order and every sum runs in key order. That is what keeps a
//    stitched cage equal to the global extraction's after relaxation (the same grid
//    cage, numbered differently, relaxes to the same positions).
// The keys stay the grid point each vertex came from (its identity for stitching and
// for the extraction report's vertexKind / vertexElement / vertexGridUv), while its
// position may have moved: the result lists the moved vertices with their grid points.
#include <array>
#include <vector>

#include "bake/SharedSurfaceProjector.h"
#include "mesh/MeshTypes.h"
#include "session/StitchableCage.h"

namespace quadcage {

struct CageRelaxationOptions {
  bool enabled = true;
  double degenerateAngle = 10;  // degrees: corners below it or above 180 - it are near-degenerate
  double fineAngle = 30;        // quads scoring above this may change freely while they stay above
  // A boundary / feature polyline turning by more than this (degrees) at a mesh vertex
  // has a corner there: vertices on it stay, sliding vertices do not pass it.
  double cornerAngle = 30;
  int rounds = 6;               // near-degenerate quads looked for again, active vertices rebuilt
  // Rings of quads around the near-degenerate ones whose vertices move: 1, grown by one
  // after each round that left their number as it was (a tangle needs room), up to this.
  int maxRings = 3;
  int sweeps = 10;              // passes over the active vertices per round (stops early when still)
  // Per mesh edge (empty: none): edges the cage follows (sharp features aligned to
  // iso-lines, the user's feature lines). Vertices on them slide along them or stay.
  std::vector<char> featureEdges;
  // The surface's closest-point search, built only when there is a near-degenerate quad;
  // null: built for this call. Must be of the `surface` passed to relaxCage.
  const SharedSurfaceProjector* projector = nullptr;
};

struct CageRelaxationResult {
  bool ran = false;  // there were near-degenerate quads (else nothing was looked at further)
  int nearDegenerateBefore = 0, nearDegenerateAfter = 0;
  int activeVertices = 0;   // vertices that were allowed to move, summed over rounds
  int slidingVertices = 0;  // of those, on the boundary or a feature polyline
  int fixedVertices = 0;    // kept in place: polyline ends and junctions, next to non-quads
  int acceptedMoves = 0;
  std::vector<int> movedVertices;                   // ascending ids of the quad mesh
  std::vector<std::array<double, 3>> gridPositions;  // their positions before (the grid points)
  // Largest sampled distance of the active quads to the surface (mesh units), before
  // and after (the largest over the rounds).
  double largestDeviationBefore = 0, largestDeviationAfter = 0;
  double seconds = 0;
};

// keys / onBoundary per vertex of `quads` (vertex ids). `surface` is the input the cage
// was extracted from (keys refer to its elements).
CageRelaxationResult relaxCage(const TriMesh& surface, PolyMesh& quads, const std::vector<CageVertexKey>& keys,
                               const std::vector<char>& onBoundary, const CageRelaxationOptions& options);

// Puts the moved vertices back on their grid points.
void restoreGridPositions(PolyMesh& quads, const CageRelaxationResult& relaxation);

// The vertices' keys from an extraction report (vertexKind / vertexElement / vertexGridUv).
std::vector<CageVertexKey> extractionKeys(const extract::QuadExtractionResult& report);

// The cage's mesh (cagePolyMesh) relaxed.
PolyMesh relaxedCagePolyMesh(const TriMesh& surface, const StitchableCage& cage, const CageRelaxationOptions& options,
                             CageRelaxationResult* result = nullptr);

}  // namespace quadcage
