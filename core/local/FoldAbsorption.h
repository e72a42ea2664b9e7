#pragma once
// Old folds next to a local region (issue 7, speed of large operations): a region that
// ends beside triangles the current map folds (flipped or degenerate in uv) or whose
// quads the extraction repaired fails its first attempt (it cannot unfold what it does
// not own) and a cage patch cannot keep a repair it cuts, so the operation grows and
// retries or extracts globally. Taking those triangles, with a margin, into the region
// before the first solve avoids both.
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

struct SurfaceGeometry;

struct FoldAbsorptionOptions {
  // Folds this close to the region (grid units of the map) are taken in, with a margin.
  // Farther ones are left: taking in folds the local map cannot undo makes operations
  // that would pass fail (armadillo @2000 with a reach of 4.5: a merge rolled back).
  double reachGridUnits = 1;
  double marginGridUnits = 2;
  int maxRounds = 3;             // a margin can bring further folds within reach
  double maxGrowthFactor = 3;    // never more than this many times the region's faces
};

struct FoldAbsorption {
  std::vector<int> faces;  // the region with the folds taken in, ascending
  int foldTriangles = 0;   // fold triangles in or near the region
  int addedFaces = 0;
  int reachRings = 0, marginRings = 0;  // the grid units as face rings (mean uv edge of the region)
};

// `faces`: the requested region; `extraFolds`: further triangles to treat as folds (the
// cage's repaired triangles). A fold is a triangle with 3D area whose uv area is <= 0.
FoldAbsorption absorbNearbyFolds(const TriMesh& mesh, const SurfaceGeometry& geometry, const IntegerGridMap& map,
                                 std::vector<int> faces, const std::vector<int>& extraFolds,
                                 const FoldAbsorptionOptions& options = {});

}  // namespace quadcage
