#pragma once
// The MIQ integer-grid map (thesis 2.3, BZK09): a seamless parametrization aligned
// with the combed cross field, singularities on integer points, boundaries on
// iso-lines, solved with the mixed-integer solver and stiffened against flips.
#include <vector>

#include "cut/CutGraph.h"
#include "field/CrossField.h"
#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"
#include "solve/MixedIntegerSolver.h"

namespace quadcage {

struct MiqOptions {
  // Scale: target quad edge length in mesh units, or (when <= 0) from targetFaces:
  // h = sqrt(total area / targetFaces).
  double edgeLength = 0.0;
  int targetFaces = 2000;
  bool boundaryIsoLines = true;
  // Sharp feature edges (per edge flags) on iso-lines too; empty = none.
  std::vector<char> featureEdges;
  int stiffeningRounds = 5;   // extra solves with raised weights while triangles are flipped
  double stiffeningRate = 1.0;   // c in w += min(c |L|, d)
  double stiffeningMax = 5.0;    // d
  MixedIntegerOptions mixedInteger;
};

struct MiqTimings {
  double combing = 0, assembly = 0, solve = 0, stiffening = 0;
};

struct MiqResult {
  IntegerGridMap map;
  CrossField combedField;
  double edgeLength = 0;         // h used
  double energy = 0;             // sum_t A_t (|grad u - s a|^2 + |grad v - s b|^2) at weight 1
  int instances = 0;
  int integerVariables = 0;
  int stiffeningRoundsUsed = 0;
  int flippedBeforeStiffening = 0;
  int flipped = 0;               // after the last round (det <= 0)
  int droppedConstraints = 0;
  MixedIntegerResult solver;     // last solve
  MiqTimings seconds;
};

// `field` is the smooth cross field (uncombed is fine), `cut` its cut graph, with every
// singular vertex on it. Throws std::runtime_error if combing fails (a field/cut bug).
MiqResult computeMiqParametrization(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field,
                                    const CutGraph& cut, const std::vector<int>& singularVertices,
                                    const MiqOptions& options = {});

}  // namespace quadcage
