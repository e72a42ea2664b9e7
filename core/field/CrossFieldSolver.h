#pragma once
// Smooth cross fields: the MIQ formulation (real angles + integer period jumps,
// greedy mixed-integer rounding; thesis 2.1, BZK09) and Knoppel et al. 2013's
// smoothest field (one complex linear solve). Both take a scope of free faces so a
// local region (thesis ch. 3) reuses them; the global run is "all faces free".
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
};

struct CrossFieldResult {
  CrossField field;
  FieldIndices indices;
  double energy = 0;            // sum over interior edges of (theta_f + kappa + pi/2 p - theta_g)^2
  int fixedFaces = 0;           // hard-constrained or outside the scope
  int gaugeFaces = 0;           // components without a constraint: one face fixed each
  int integerVariables = 0;     // period jumps left to the rounding (MIQ)
  int realVariables = 0;
  MixedIntegerResult solver;    // MIQ statistics
  double seconds = 0;
};

// Throws std::invalid_argument when scope/current do not match the mesh.
CrossFieldResult computeCrossField(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                   const FieldConstraints& constraints, const CrossFieldOptions& options,
                                   const FieldScope& scope = {}, const CrossField* current = nullptr);

}  // namespace quadcage
