#pragma once
// Exact integer-grid finish of a smooth map (issue 6 item 5): the continuous Newton
// schedule (SmoothParametrizer) ends with seams seamless and cones integral only up to
// the penalties' residuals. Here the discrete data it arrived at is rounded - every
// cut edge's quarter turn, one integer translation per seam segment (a chain of cut
// edges between nodes), the cones to integer points - and the map is re-solved as a
// small constrained least-squares problem that stays close to the smooth map's
// Jacobians (after close opposite cone pairs are cancelled, see dipoleMaxCutEdges):
//   min sum_t A_t (|grad u - grad u~|^2 + |grad v - grad v~|^2) + anchor
//   s.t. uv_right = R^r uv_left + t_s on every cut edge, t_s in Z^2, cones in Z^2,
// (u~, v~: the smooth map), solved by the project's mixed-integer solver (constraint
// elimination keeps the integers integral), so the result is seamless and integral
// exactly up to round-off. Flips left by the rounding are untangled by FoldoverRepair.
#include <string>
#include <vector>

#include "cut/CutGraph.h"
#include "mesh/MeshTypes.h"
#include "param/FoldoverRepair.h"
#include "param/IntegerGridMap.h"
#include "param/MiqParametrization.h"
#include "solve/MixedIntegerSolver.h"

namespace quadcage {

enum class FinishRounding {
  // Each integer held at the nearest integer to the smooth map's value (the seed: the
  // optimisation already placed them), one linear solve.
  Nearest,
  // Greedy mixed-integer rounding from the relaxed (exactly seamless, non-integral)
  // solution, as MIQ does with its field targets: rounds the least ambiguous integers
  // first, so cones the smooth map left between grid points are placed collectively.
  Greedy,
};

struct SmoothFinishOptions {
  FinishRounding rounding = FinishRounding::Greedy;
  // Boundary edges on iso-lines (the coordinate the smooth map varies least along the
  // edge is held at a shared integer).
  bool boundaryIsoLines = true;
  // Per edge: sharp features on iso-lines the same way (empty: none).
  std::vector<char> featureEdges;
  // Weight of sum_i |uv_i - uv~_i|^2 relative to the mean diagonal of the Jacobian
  // term: fixes the translation null space near the smooth map's absolute position
  // (where its cones are near integers) without measurably changing the optimum.
  double anchorWeight = 1e-6;
  // While the solved map folds: rounds of w_t += min(rate * d_t, max) (d_t: relative
  // distance of face t's Jacobian to the smooth one, +1 when folded), re-solved with the
  // integers kept (MIQ's stiffening, one factorisation per round).
  int stiffeningRounds = 5;
  double stiffeningRate = 1.0;
  double stiffeningMax = 5.0;
  // Opposite cones (holonomies h, -h) joined by at most this many interior cut edges
  // are cancelled before the solve by changing the quarter turns along that path (0:
  // off). The schedule leaves such dipoles one mesh edge apart; with both ends on
  // integer points the edge between them folds or collapses.
  int dipoleMaxCutEdges = 3;
  // When the result still folds: once more with this radius, kept if it folds less.
  int dipoleRetryMaxCutEdges = 8;
  // Passes of separation constraints for cones that still round onto one grid point
  // (param/SingularSeparation.h), each followed by a re-solve (0: off).
  int separationPasses = 3;
  bool repairFoldovers = true;
  FoldoverRepairOptions repair;
  // Few integers with global influence, as the MIQ map: exact updates.
  MixedIntegerOptions mixedInteger = parametrizationSolverOptions();
};

struct SmoothFinishResult {
  IntegerGridMap map;                 // exactly seamless, cones integral
  std::vector<int> singularVertices;  // interior vertices with a non-identity holonomy
  std::vector<int> singularIndex4;    // per singular vertex: round(defect / (pi/2)) of the finished map
  int indexSum4 = 0;                  // their sum (Poincare-Hopf: 4 chi on a closed surface)
  // The smooth map's cones (non-zero holonomy of its nearest quarter turns) and the sum
  // of their uv indices, before dipole cancellation; pairs cancelled; cones separated.
  int conesBeforeCancellation = 0;
  int indexSum4Before = 0;
  int cancelledDipoles = 0;
  int separatedConePairs = 0;
  int separationPasses = 0;           // re-solves with separation constraints kept
  bool dipoleRetried = false;         // the wider radius was tried (dipoleRetryMaxCutEdges)
  int cutEdges = 0;
  int seamSegments = 0;               // one integer translation pair each
  int integerVariables = 0;
  int freeIntegers = 0;               // after elimination
  // How far the rounding moved what the smooth map had (max norm, grid units): the
  // seam translations' distance to Z^2 (per segment, averaged over its edges), the
  // per-edge spread of a segment's translation, the cones' distance to Z^2.
  double translationRounding = 0;
  double translationSpread = 0;
  double coneRounding = 0;
  double maxAngleDegrees = 0;         // smooth map: largest seam angle from its quarter turn
  // After the solve (before repair): residuals measured on the result.
  double seamlessResidual = 0;        // max |uv_right - (R uv_left + t)| over cut edges
  double integerResidual = 0;         // max distance of cone corners to Z^2
  double energy = 0;                  // sum A |grad - grad~|^2 at unit weights
  double maxUvChange = 0;             // max |uv - uv~| over corners
  int flippedBeforeStiffening = 0;    // folded after the first solve
  int stiffeningRoundsUsed = 0;
  int flippedBeforeRepair = 0;        // uv signed area <= 0 after the solve and stiffening
  int flipped = 0;                    // after the repair
  FoldoverRepairResult repair;
  MixedIntegerResult solver;
  double seconds = 0;
  bool success = false;
  std::string message;
};

// `smoothMap`: corner uv in grid units on the cut `cut` (corners of one cut-mesh
// instance agree), e.g. SmoothResult::map with SmoothParametrizer::cut().
SmoothFinishResult finishSmoothMap(const TriMesh& mesh, const CutGraph& cut, const IntegerGridMap& smoothMap,
                                   const SmoothFinishOptions& options = {});

}  // namespace quadcage
