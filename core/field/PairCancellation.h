#pragma once
// Resolution-aware cross field: opposite-sign interior singularity pairs closer than a
// few target quad edges (D h) are cancelled. At the map's resolution such a dipole is
// not a feature of the field but noise: the two cones round onto one or two grid
// points, the faces between them fold, and no stiffening undoes it (armadillo at 2000
// quads: 123 flipped or degenerate triangles left with 220 singularities, 9 with the
// pairs closer than 3 h cancelled, 90 left). The price: fewer cones where the surface
// curves a lot, so the cage deviates more (its Hausdorff distance doubled there, and on
// spot and fertility it grew too), which is why the default is below 2 h (see below).
//
// Cancelling a pair puts index target 0 (FieldConstraints::indexTargets) on every
// interior vertex of the ball around it (centre the midpoint, radius max(d, h)):
// forbidding only the two vertices just moves the pair one vertex further. Then the
// field is solved again on the faces near the balls (the rest keeps its angles and
// period jumps), and the index sum of that area, fixed by Poincare-Hopf, stays as it
// was (0 for the pair).
//
// What is never touched: targets the caller already set (their vertices get no target
// and pairs at them are skipped), boundary singularities (their index follows the
// boundary alignment), singularities at a vertex next to a hard direction other than a
// curvature one (boundary, feature, user, feature line: there the cone is where the
// input puts it). Same-sign close pairs cannot cancel and are left: merging +1/4 +1/4
// into one +1/2 (valence 2) would be a worse quad vertex than two valence-3 ones.
// Singularities inside a ball that are not in its pair are left free (no target).
#include <string>
#include <vector>

#include "field/CrossFieldSolver.h"
#include "field/FieldConstraints.h"
#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

// The pipeline's default distance (remesh, param, bench_param, the session; in target
// edge lengths). Version-2 session files load with it off (their build had none); the
// session keeps its targets apart from the user's pins (Session::cancellationTargets).
// Below 2 h only dipoles the map cannot resolve go, and the cage gets closer, not
// further (@2000, D = 1.5 vs off, repair on: armadillo 33 -> 28 flipped after the fold
// repair, Hausdorff 0.0131 -> 0.0111; igea 123 -> 32, 0.0139 -> 0.0118; bunny 28 -> 11,
// 0.0141 -> 0.0133; the bundled samples, spot and fertility unchanged bit for bit: no
// pair that close). At 2 h armadillo's Hausdorff doubles and spot's grows 27%.
// Every mesh of the test set at 2000 and 10000 quads: 0 non-quads, genus and boundary
// loops kept, Hausdorff lower or equal; flips lower or equal at 2000, but at 10000
// igea 3 -> 16 and max-planck 0 -> 1 (the flips left after the fold repair are chaotic
// in the field there: igea @10000 with margins 1, 2, 3, 5 h or a global re-solve gives
// 16, 4, 8, 13, 6; margin 2 is worse at 2000: armadillo 28 -> 31, igea 33 -> 46).
inline constexpr double defaultPairCancellationDistance = 1.5;

struct PairCancellationOptions {
  double distance = 0.0;    // pairs closer than distance * edgeLength (straight line); <= 0: off
  double edgeLength = 0.0;  // h, the target quad edge length (mesh units)
  // Re-solve only the faces within the balls grown by marginEdgeLengths * h (faster,
  // and the field elsewhere is exactly the one the user saw); false: every face free.
  bool localSolve = true;
  double marginEdgeLengths = 1.0;
};

struct CancelledPair {
  int positive = -1, negative = -1;  // vertices
  double distance = 0;               // straight-line, mesh units
};

// Which pairs to cancel and the index targets and scope that do it.
struct PairCancellationPlan {
  std::vector<CancelledPair> pairs;     // closest first, each vertex in at most one pair
  std::vector<IndexTarget> zeroTargets; // sorted by vertex; none at a vertex the caller targeted
  FieldScope scope;                     // faces the re-solve may change (empty: all)
  int closeSameSignPairs = 0;           // left (cannot cancel)
  int closeAnchoredPairs = 0;           // left: boundary, hard direction, or a caller's target
};

PairCancellationPlan planPairCancellation(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                          const FieldConstraints& constraints, const CrossFieldResult& field,
                                          const PairCancellationOptions& options);

struct PairCancellationResult {
  PairCancellationPlan plan;
  bool applied = false;         // the field was re-solved with the plan's targets
  std::string message;          // why not, when a plan was refused (IndexTargetError)
  int singularitiesBefore = 0;
  int singularitiesAfter = 0;
  double seconds = 0;
};

// Plans, then re-solves `field` in place (options.field's solver must be MIQ; with the
// complex solver nothing is done). `constraints` keeps the caller's targets: the zero
// targets are merged into a copy for the solve only.
PairCancellationResult cancelCloseSingularPairs(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                const FieldConstraints& constraints,
                                                const CrossFieldOptions& fieldOptions, CrossFieldResult& field,
                                                const PairCancellationOptions& options);

}  // namespace quadcage
