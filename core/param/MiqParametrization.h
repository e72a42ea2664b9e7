#pragma once
// The MIQ integer-grid map (thesis 2.3, BZK09): a seamless parametrization aligned
// with the combed cross field, singularities on integer points, boundaries on
// iso-lines, solved with the mixed-integer solver and stiffened against flips.
#include <vector>

#include "cut/CutGraph.h"
#include "field/CrossField.h"
#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"
#include "param/BoundarySeparation.h"
#include "param/ConeTurningRepair.h"
#include "param/IntegerGridMap.h"
#include "param/Stiffening.h"
#include "solve/MixedIntegerSolver.h"

namespace quadcage {

// How a stiffening round re-solves with the raised weights.
enum class StiffeningSolve {
  Reround,       // a whole mixed-integer solve (libigl)
  KeepIntegers,  // the integers of the previous round kept: one linear solve
};

// The solver settings for the parametrization: few integers (the singularities and the
// seam translations left after elimination) with global influence, so exact updates.
inline MixedIntegerOptions parametrizationSolverOptions() {
  MixedIntegerOptions options;
  options.update = IntegerUpdate::IntegerBlock;
  options.rounding = RoundingStrategy::GreedySingle;
  options.wideSupernodes = true;  // the integer block's rows are shared by many columns
  return options;
}

// When collapsed singular pairs (param/SingularSeparation.h) of the rounded maps are
// separated.
enum class SeparationSchedule {
  // After each stiffening, the pairs of the kept map: a new pass (first integer map from
  // unit weights, whole stiffening) per separation, up to maxSeparations passes.
  PerPass,
  // Within the one stiffening: any round's map (the first integer map included) with
  // collapsed pairs gets their rows and is solved again at that round's weights, up to
  // maxSeparations times; the rounds go on from those weights.
  InStiffening,
};

struct MiqOptions {
  // Scale: target quad edge length in mesh units, or (when <= 0) from targetFaces:
  // h = sqrt(total area / targetFaces).
  double edgeLength = 0.0;
  int targetFaces = 2000;
  // Per face h / h_f (param/SizingField.h): the target gradient is scaled by it, so the
  // quads are smaller where it is above 1; empty: one size h everywhere.
  std::vector<double> faceDensity;
  bool boundaryIsoLines = true;
  // Sharp feature edges (per edge flags) on iso-lines too; empty = none.
  std::vector<char> featureEdges;
  // Before rounding: stiffening rounds on the relaxed (continuous) map while it folds,
  // so that the integers are rounded in a metric where the continuous map is fold-free
  // (0: round at unit weights, as libigl).
  int relaxedStiffeningRounds = 5;
  // Singular pairs on one grid point already in the (stiffened) relaxed map separated
  // before the first rounding (param/SingularSeparation.h).
  bool separateOnRelaxedMap = true;
  // Collapsed pairs of the first integer map separated before its stiffening (faster:
  // one stiffening instead of one per pass) or only after it, each pass stiffened.
  // (PerPass only.)
  bool separateBeforeStiffening = false;
  SeparationSchedule separationSchedule = SeparationSchedule::InStiffening;
  // Re-eliminations with separation rows after the relaxed map's: passes (PerPass) or
  // attempts (InStiffening).
  int maxSeparations = 3;
  // Separation rows (singular and boundary) solved on the factor of the system without
  // them (MixedIntegerSolver::appendConstraints: no new reduction, analysis and
  // factorisation); false: a new solver for every row set. The same map up to round-off
  // and the diagonal shift (MixedIntegerOptions::regularization, 1e-10 relative), which
  // lands on other variables when the new elimination picks other pivots; the greedy
  // rounding can turn that into other integers (armadillo @2000: 66 instead of 72 flips
  // after the repair, igea 242 instead of 217). InStiffening only: PerPass, the slower
  // comparison schedule whose samples are pinned (camelhead @2000 in RemeshFolds), keeps
  // the re-elimination and its maps.
  bool separationsOnKeptFactor = true;
  // Boundary chains facing each other on one iso-line (the two sides of a small hole, or
  // of a thin strip) constrained a grid step apart in the same passes
  // (param/BoundarySeparation.h).
  bool separateBoundaryPieces = true;
  BoundarySeparationOptions boundarySeparation;
  // The map's size from the relaxed map (param/MapSize.h): when the (stiffened) relaxed
  // map's area misses the request (requestedMapArea) by more than this, h is scaled
  // before the rounding so that it lands on the request. The relaxed map is linear in
  // 1/h (the constraints are homogeneous, the weights scale-free), so its area scales
  // exactly with 1/h^2: no solve is repeated, only the triangular solves on the kept
  // factor. <= 0: never (h stays as asked).
  double relaxedSizeTolerance = 0;
  int stiffeningRounds = 5;   // then: solves with raised weights while triangles are flipped
  double stiffeningRate = 1.0;   // c in w += min(c |L|, d)
  double stiffeningMax = 5.0;    // d
  StiffeningSolve stiffeningSolve = StiffeningSolve::Reround;
  // Where and by how much the rounds after the first integer map raise the weights
  // (param/Stiffening.h); the relaxed rounds keep the Laplacian rule (its global raise
  // shapes the metric the first rounding works in: FoldNeighbourhood there gave armadillo
  // 309 instead of 267 flips in the first integer map, beetle 201 instead of 109).
  // FoldNeighbourhood, all meshes @2000: flips after the repair 126 -> 112 in total
  // (armadillo 28 -> 11, bunny 24 -> 18) but camelhead 0 -> 1, beetle 71 -> 79: not
  // the default.
  StiffeningRule stiffeningRule = StiffeningRule::DistortionLaplacian;
  // Stop the rounds after this many in a row without fewer flips than the best so far
  // (0: all stiffeningRounds). 2, all meshes @2000: armadillo stops after 138 164 401
  // (2 of 5 re-roundings saved) and, the cone turning repair then working at that
  // round's weights, 28 -> 14 flips after the repair; the other meshes equal (igea 33).
  // But the adaptive kitten @500 (Remesh.AdaptiveKittenAt500QuadsIsCleanAndCloser)
  // loses the later round it kept and is no closer than the uniform one: off.
  int stiffeningPatience = 0;
  // After the stiffening, while flips remain: cones the kept map turns around a full turn
  // short pinned to nearby grid points and the map solved again (param/ConeTurningRepair.h).
  // Whole-mesh maps, InStiffening only (under PerPass a kept trial cost beetle @2000 its
  // small hole).
  // armadillo @2000: 41 -> 33 flipped after the fold repair; spot @1000: 1 -> 0.
  bool repairConeTurning = true;
  ConeTurningRepairOptions coneTurning;
  MixedIntegerOptions mixedInteger = parametrizationSolverOptions();
};

struct MiqTimings {
  double combing = 0, assembly = 0;
  double solve = 0;       // the first integer map, relaxed stiffening rounds included
  double stiffening = 0;  // the rounds after it
  // Per pass (a pass re-solves after separating collapsed singular pairs): the solver
  // setup (elimination, reduction map, analysis), the first integer map, the stiffening.
  std::vector<double> passSetup, passSolve, passStiffening;
  double stiffenWeights = 0;  // stiffen() + assemble() + countFlips() over all rounds
};

struct MiqResult {
  IntegerGridMap map;
  CrossField combedField;
  double edgeLength = 0;         // h used
  double energyBeforeStiffening = 0; // the same energy (unit weights) of the first integer map
  double energy = 0;             // sum_t A_t (|grad u - s a|^2 + |grad v - s b|^2) at weight 1
  int instances = 0;
  int integerVariables = 0;
  int seamSegments = 0;          // one integer translation pair each
  int stiffeningRoundsUsed = 0;
  double relaxedArea = 0;        // the (stiffened) relaxed map's signed area in cells at h, before any prescale
  double prescaledFrom = 0;      // h asked for, when the relaxed map scaled it to edgeLength (else 0)
  int flippedRelaxed = 0;        // folded or degenerate in the relaxed map at unit weights
  int relaxedStiffeningRoundsUsed = 0;
  int flippedBeforeStiffening = 0;  // in the first integer map
  int flipped = 0;               // in the kept map (det J <= 1e-12 s^2: folded or degenerate)
  int droppedConstraints = 0;
  // Pairs of nearby singular vertices (up to three rings apart in the cut mesh) that
  // rounded onto one grid point and were constrained a grid step apart (then re-solved).
  int separatedSingularPairs = 0;
  // Pairs of facing boundary chains that rounded onto one iso-line, constrained apart.
  int separatedBoundaryPieces = 0;
  int refusedBoundarySeparations = 0;  // passes tried again without their boundary rows
  int refusedSeparations = 0;   // separation passes undone (they made a constraint row inconsistent)
  int separationsOnKeptFactor = 0;  // row sets solved on the factor without them (not re-eliminated)
  std::vector<int> stiffeningFlips;  // flipped triangles after each stiffening round
  ConeTurningRepairResult coneTurning;  // flipped counts it before the fold repair
  // Solves whose integers came out fractional (integer pivots the elimination could not
  // guarantee integral), replaced: the first by rounding at unit weights, a stiffening
  // round's by a solve with the last integral map's integers.
  int rejectedSolves = 0;
  int stiffeningReroundings = 0; // stiffening rounds that rounded the integers again
  // The first solve at unit weights: the relaxed one when the relaxed map folded (and
  // was stiffened before rounding), else the first integer solve.
  MixedIntegerResult firstSolver;
  MixedIntegerResult solver;     // the solve whose map is kept
  MiqTimings seconds;
};

// h: options.edgeLength, or sqrt(total area / targetFaces) (the area snapped so that a
// rigid motion of the mesh gives the same h). Throws std::invalid_argument if not positive.
double miqEdgeLength(const SurfaceGeometry& geometry, const MiqOptions& options);

// `field` is the smooth cross field (uncombed is fine), `cut` its cut graph, with every
// singular vertex on it. Throws std::runtime_error if combing fails (a field/cut bug).
MiqResult computeMiqParametrization(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field,
                                    const CutGraph& cut, const std::vector<int>& singularVertices,
                                    const MiqOptions& options = {});

}  // namespace quadcage
