#pragma once
// The local parametrization (thesis 3.4). Combing runs from the outer ring inward:
// outer faces keep the combed frames of the current map, inner faces are turned by
// quarter turns (a BFS that stops at cut edges) so that only cut edges carry period
// jumps. The unknowns are the vertex instances of the inner faces, united across uncut
// inner and boundary edges; an instance that contains a corner of an outer face is
// fixed to that corner's current uv (the outer ring's instances; an inner instance of
// a region-boundary vertex across a cut stays free, tied to them by the seam
// constraint). Cut inner and boundary edges get the seam constraints with one integer
// translation pair per cut edge (the elimination merges the pairs along a seam),
// singularities of free instances and mesh-boundary (and feature) iso-lines are
// integer, a region component without outer faces gets one gauge instance. The same
// mixed-integer solver as the global map solves it, and a map that still folds gets the
// global map's separation of singular pairs rounded onto one grid point; the stiffening rounds and the fold
// repair touch inner faces and vertices strictly inside the region only, so every
// corner uv of a face outside the region stays bit for bit. A region of all faces is
// the global problem and runs computeMiqParametrization.
#include <string>
#include <vector>

#include "cut/CutGraph.h"
#include "field/CrossField.h"
#include "field/SurfaceGeometry.h"
#include "local/Region.h"
#include "param/FoldoverRepair.h"
#include "param/MiqParametrization.h"

namespace quadcage {

struct LocalParamOptions {
  // boundaryIsoLines, featureEdges, stiffening and solver settings as the global map;
  // the scale is the current map's (targetFaces / edgeLength are not used).
  MiqOptions miq;
  bool repairFolds = true;
  FoldoverRepairOptions repair;
  // The region's system is factored simplicially (MixedIntegerOptions::simplicialFactor);
  // a region of all faces runs the global solver with miq's options as they are.
  bool simplicialFactor = true;
  // Separation rows of a map that still folds solved on the kept solver's factor
  // (MixedIntegerSolver::appendConstraints) instead of a new solver with all rows: no
  // second elimination, reduction map and symbolic analysis (armadillo 22.8k-face region,
  // per attempt: elimination + reduction + analysis 0.19-0.21 -> 0.09-0.12 s wall; 11.5k
  // 0.057-0.065 -> 0.039-0.055). The map is the same up to round-off (spot, fertility:
  // 5e-11, 7e-14; bench_local's decision hashes unchanged at 5.8k/11.5k/22.8k), not bit
  // for bit, so it is off by default: the local results stay bit for bit as before.
  bool separationsOnKeptFactor = false;
  // The fold repair's scans for flipped faces and movable vertices restricted to the
  // region (FoldoverRepairOptions::movableVertices): the same map bit for bit, O(region)
  // instead of O(mesh) per sweep (false: the whole-mesh scans, the reference path).
  bool scopedRepair = true;
  // A first integer map that folds gets its collapsed singular pairs separated before
  // its stiffening instead of after it (the stiffened map's pairs; MiqOptions::
  // separateBeforeStiffening for the local map): the stiffening rounds of a map that the
  // separation pass replaces anyway are not solved. Without pairs, or with the pass
  // refused, the stiffening runs as without the option. The same map where the first
  // map's pairs are the stiffened map's, unless the stiffening alone would have removed
  // every fold (then the separated pass's map).
  bool separateBeforeStiffening = false;
  // A map whose singular vertices are off the grid by more than this (the validation's
  // integer residual, local/LocalResiduals.h) is not repaired: the repair keeps singular
  // vertices fixed, so the map fails validation with or without it (the attempt's
  // outcome is the same; its flip count is the unrepaired one). <= 0: always repaired.
  double repairIntegerTolerance = 0;
};

struct LocalParamResult {
  IntegerGridMap map;        // whole mesh: corners of non-inner faces copied from `currentMap`
  CrossField combed;         // whole mesh: non-inner faces and their edges copied from `currentCombed`
  int instances = 0, freeInstances = 0, fixedInstances = 0, gaugeInstances = 0;
  int variables = 0, integerVariables = 0, constraints = 0;
  // Outer corners joined into one instance (through uncut inner faces) whose current uv
  // differ: the new cut leaves an outer seam's two sides connected (not seamless).
  int conflictingFixedCorners = 0;
  int nonCutRotations = 0;   // uncut region edges left with p != 0 mod 4 (the cut misses a singularity)
  int flippedBeforeStiffening = 0, flipped = 0;  // inner faces, det J <= 1e-12 s^2
  int stiffeningRoundsUsed = 0, relaxedStiffeningRoundsUsed = 0;
  // Collapsed singular pairs separated (a map that still folded), and separation
  // passes not kept (the steps contradict the other constraints).
  int separatedSingularPairs = 0, refusedSeparations = 0;
  int separationsOnKeptFactor = 0;  // row sets solved on the kept factor (separationsOnKeptFactor)
  FoldoverRepairResult repair;
  bool repairSkipped = false;  // a folded map left unrepaired (repairIntegerTolerance)
  MixedIntegerResult solver;
  // Every map solve of the operation (bench_local's per-call breakdown): solver objects
  // built (one per integer map), calls, numeric factorisations, solves with the integers
  // fixed and, of those, the ones done on the relaxed factor (no factorisation); seconds
  // of the calls, of their factorisations and of elimination + reduction + analysis.
  int solversBuilt = 0, solverCalls = 0, solverFactorisations = 0, fixedIntegerSolves = 0, fixedOnRelaxedFactor = 0;
  double secondsSolverCalls = 0, secondsSolverFactorisation = 0, secondsSolverSetup = 0;
  bool global = false;       // solved by the global solver (region of all faces)
  double secondsCombing = 0, secondsAssembly = 0, secondsSolve = 0, secondsRepair = 0;
};

// The uncut inner / boundary edges that local combing leaves with a rotation (p != 0
// mod 4). Global combing picks every frame and never has any with a valid cut; locally
// the outer frames are given, and a seam that ran into the region from outside (its
// rotation fixed there) may find no path of the new cut that carries its rotation to
// the new singularities. The conflicts form chains between graph vertices exactly
// where that seam has to run: adding them to the cut makes combing succeed (each
// chain splits a cut-mesh disk in two, a global cycle of thesis 3.3).
std::vector<int> localCombingConflicts(const TriMesh& mesh, const Region& region, const CrossField& field,
                                       const CutGraph& cut, const CrossField& currentCombed);

// `field`: the new (local) cross field, `cut`: the new (local) cut graph with every
// singular vertex on it. Throws std::runtime_error when combing fails or the solver does.
LocalParamResult computeLocalParametrization(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                             const Region& region, const CrossField& field, const CutGraph& cut,
                                             const std::vector<int>& singularVertices,
                                             const CrossField& currentCombed, const IntegerGridMap& currentMap,
                                             const LocalParamOptions& options = {});

}  // namespace quadcage
