#pragma once
// Smooth cross fields: the MIQ formulation (real angles + integer period jumps,
// greedy mixed-integer rounding; thesis 2.1, BZK09) and Knoppel et al. 2013's
// smoothest field (one complex linear solve). Both take a scope of free faces so a
// local region (thesis ch. 3) reuses them; the global run is "all faces free".
#include <stdexcept>
#include <string>
#include <vector>

#include "field/CrossField.h"
#include "field/FieldConstraints.h"
#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"
#include "solve/MixedIntegerSolver.h"

namespace quadcage {

enum class FieldSolverKind { Miq, Complex };
const char* toString(FieldSolverKind kind);

struct CrossFieldOptions {
  FieldSolverKind solver = FieldSolverKind::Miq;
  MixedIntegerOptions mixedInteger;  // for the MIQ solver
  // MIQ only: start from the complex (smoothest) field and keep its period jumps
  // wherever its matching is unambiguous (|residual| below warmStartTolerance),
  // leaving the others to the greedy rounding.
  bool warmStart = false;
  double warmStartTolerance = 0.25;  // radians
};

// Which faces the solve may change. Empty faceFree = every face free (global run).
// A face that is not free keeps the angle of `current`; an edge between two faces that
// are not free keeps current's period jump.
struct FieldScope {
  std::vector<char> faceFree;
  // For a local solve (O(scope) instead of O(mesh) around the solver): the result's
  // indices are computed at the vertices of the scope's faces (and of index targets)
  // only, 0 elsewhere (the field there is current's, so is its index), and its energy
  // sums the edges of the scope's faces only.
  bool nearScopeOnly = false;
};

// Index targets (FieldConstraints::indexTargets) that cannot be met: refused before
// solving (Poincare-Hopf, a target on a vertex whose index is fixed, a mesh-boundary
// vertex, the complex solver), or found after it (the solver dropped an inconsistent
// index row, a target missed): never a field that silently ignores one.
class IndexTargetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the index targets mean for one solve (before it runs). Per free area (vertices
// joined by edges with a free face; their index sum is fixed by Poincare-Hopf, given
// the period jumps of the edges between fixed faces around them): when every vertex of
// it has a target, the targets must add up to that sum.
struct IndexTargetCheck {
  bool feasible = true;
  std::string message;         // why not (names the vertices and the sums)
  int enforced = 0;            // targets at vertices whose index the solve can change
  int alreadyMet = 0;          // targets at vertices whose index is fixed (and equal)
  int closedAreas = 0;         // free areas with a target at every vertex (sum checked)
};
IndexTargetCheck checkIndexTargets(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                   const FieldConstraints& constraints, const FieldScope& scope = {},
                                   const CrossField* current = nullptr);

// "-1/4", "1/2", "1", "-5/4": an index given in quarter units.
std::string quarterIndexString(int index4);

struct CrossFieldResult {
  CrossField field;
  FieldIndices indices;
  double energy = 0;            // sum over interior edges of (theta_f + kappa + pi/2 p - theta_g)^2
  int fixedFaces = 0;           // hard-constrained or outside the scope
  int gaugeFaces = 0;           // components without a constraint: one face fixed each
  int integerVariables = 0;     // period jumps left to the rounding (MIQ)
  int realVariables = 0;
  int indexConstraints = 0;     // index-target rows given to the mixed-integer solver
  MixedIntegerResult solver;    // MIQ statistics
  double seconds = 0;
  double secondsSetup = 0;      // fixed faces, forest, jump classification, target check (MIQ)
  double secondsAssembly = 0;   // the MIQ system (the solve is solver.seconds)
  double secondsIndices = 0;    // indices and energy of the result
};

// Throws std::invalid_argument when scope/current do not match the mesh, and
// IndexTargetError when the index targets cannot be met (see checkIndexTargets; the
// complex solver refuses any target: its field has no integer period jumps to
// constrain; its warm start for MIQ ignores them and leaves the jumps around targeted
// vertices to the MIQ solve).
CrossFieldResult computeCrossField(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                   const FieldConstraints& constraints, const CrossFieldOptions& options,
                                   const FieldScope& scope = {}, const CrossField* current = nullptr);

}  // namespace quadcage
