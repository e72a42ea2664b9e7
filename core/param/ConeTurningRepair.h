#pragma once
// Repair of cones the rounded map turns around a full turn short (quality/ConeTurning.h):
// the cone's integer point lies outside its own fan, a fold that no continuous move
// (stiffening, untangler, fold repair) undoes where the integers that place the cone
// (its grid point, the translations of the seams around it) are wrong. Each such cone
// gets rows pinning its point to a nearby grid point, chosen where the
// relaxed map had it; the map is solved again with the rows (the caller's solve: the
// other integers round anew) and the new map kept only when it has fewer flips and
// fewer wrong cones. Cones still wrong try their next point.
// What it can and cannot do (armadillo @2000): of the 26 cones wrong after the fold
// repair, 15 are wrong already in a relaxed (continuous) map of the same constraints, so
// no integers make them right (a field with same-sign cones a fraction of h apart);
// the kept trials mostly help through the other integers' new rounding, the pinned
// cone itself rarely turns right.
#include <functional>
#include <vector>

#include "cut/CutGraph.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"
#include "solve/MixedIntegerSolver.h"

namespace quadcage {

struct ConeTurningRepairOptions {
  int maxSolves = 4;           // trial solves in all (armadillo @2000: about 0.17 s each)
  int candidatesPerCone = 2;   // grid points tried per cone
  // Cones pinned in one trial. One: in the dense cone clusters where they fail, pins of
  // many cones at once move the whole cluster and fold more (armadillo @2000, 36 pins:
  // 134 -> 261..707 flips; one pin per trial: 134 -> 122).
  int conesPerSolve = 1;
};

// One trial map: the caller's solve with extra rows.
struct ConeTurningTrial {
  bool solved = false;      // seamless and integral (else the rows are refused)
  IntegerGridMap map;
  int flips = 0;            // the caller's flip count of `map`
  MixedIntegerResult solution;
};

// The map's solve with `rows` added to its constraints (replacing the rows of the
// previous call).
using ConeTurningSolve = std::function<ConeTurningTrial(const std::vector<LinearConstraint>& rows)>;

struct ConeTurningRepairInput {
  const TriMesh* mesh = nullptr;
  const CutMeshTopology* topology = nullptr;  // uv variables 2 * instance + c
  std::vector<int> cones;                      // singular vertices (boundary ones skipped)
  std::vector<int> index4;                     // per vertex: 4 x the field's index
  ConeTurningSolve solve;
  // Cones tied to each other by rows (separated pairs): one pin per group and trial, the
  // others follow (two pins would contradict the rows). Empty: every cone alone.
  std::function<int(int vertex)> group;
  std::vector<char> pinned;  // per vertex, empty for none: held by a row (the gauge), never moved
};

struct ConeTurningRepairResult {
  int wrongBefore = 0;   // cones a full turn (or more) off in the map given
  int wrongAfter = 0;    // ... in the map kept
  int repaired = 0;      // of wrongBefore, right in the map kept
  int refused = 0;       // of wrongBefore, still wrong (no point tried made them right with fewer flips)
  int solves = 0;        // trial solves
  int acceptedSolves = 0;
  int flipsBefore = 0, flipsAfter = 0;
  double seconds = 0;
};

// `current`: the map to repair (with its flips and solution); replaced by the best trial.
ConeTurningRepairResult repairConeTurning(const ConeTurningRepairInput& input, ConeTurningTrial& current,
                                          const ConeTurningRepairOptions& options = {});

// The grid points (in the chart of the cone's corner `out[0].prev()` of its vertex fan,
// param/VertexFan.h) a cone is tried at, best first: with `relaxed` (the cone's point in
// the relaxed map, same chart) the other corners of its cell, nearest first (the greedy
// rounding can move a cone more than a cell away from it); then the neighbours of its
// point around which its ring in `map` turns by the index (index4), then the others,
// each by distance from the ring's centroid. Empty when the fan is unusable.
std::vector<Uv> coneTurningCandidates(const TriMesh& mesh, const IntegerGridMap& map, int cone, int index4,
                                      const Uv* relaxed = nullptr);

}  // namespace quadcage
