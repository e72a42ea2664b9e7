#pragma once
// Local untangling of an integer-grid map: around flipped triangles, free vertices are
// moved to the uniform average of their neighbours (Gauss-Seidel towards the local
// Tutte embedding, which is fold-free when the region's rim is convex), region grown
// while flips remain; then vertices of the remaining flipped faces are moved into the
// kernel of their link (all their faces positive), which never adds a flip. A vertex moves as one point in its own chart and every corner
// follows through the seam transitions, so the map stays seamless bit for bit;
// singular vertices, grid corners and boundary iso-lines keep their integer values.
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"
#include "param/MapUntangler.h"

namespace quadcage {

struct FoldoverRepairOptions {
  // First the Newton untangler (param/MapUntangler.h; its alignedEdges are these); the
  // smoothing and kernel moves below then work on the folds it leaves.
  bool untangle = true;
  MapUntangleOptions untangler;
  int growthRounds = 5;   // region = flipped triangles grown by 2, 3, ... rings
  int sweeps = 200;       // Gauss-Seidel sweeps per round
  int kernelSweeps = 20;  // then: sweeps moving vertices of flipped faces into their link's kernel
  // Per edge: must stay on its iso-line (sharp features); boundary edges always do.
  std::vector<char> alignedEdges;
  // Per vertex: 4 x the field's index, for the untangler (empty: unknown).
  std::vector<int> vertexIndex4;
  // The only vertices that may move (any order; empty: every vertex). With them the
  // scans for flipped faces and movable vertices visit these vertices' faces only
  // (param/FoldScope.h; O(region) for a local map): the same result, bit for bit, as
  // listing every other vertex in fixedVertices.
  std::vector<int> movableVertices;
};

struct FoldoverRepairResult {
  int flippedBefore = 0, flippedAfter = 0;  // uv signed area <= 0 (faces with 3D area)
  MapUntangleResult untangle;
  int rounds = 0;
  int kernelSweeps = 0;
  int movedVertices = 0;  // by the smoothing and kernel moves
  double seconds = 0;
};

// `fixedVertices`: vertices that must not move (singularities), besides the ones this
// function pins itself (grid points, corners of iso-line chains, vertices next to
// degenerate edges); vertices on boundary or aligned edges slide along their iso-line.
FoldoverRepairResult repairFoldovers(const TriMesh& mesh, IntegerGridMap& map, const std::vector<int>& fixedVertices,
                                     const FoldoverRepairOptions& options = {});

}  // namespace quadcage
