#pragma once
// One local remeshing operation (thesis ch. 3) that never leaves a broken result
// (beyond the thesis, 4.2): field, cut graph and map are recomputed in the region, the
// result validated (no flipped inner face, seamless to 1e-9 across the region's edges,
// singularities on integer points, the extraction pure quads in and around the region).
// A failed attempt is retried on the region grown by rings (the thesis' failures are
// regions without the freedom the change needs); when all attempts fail the state is
// left exactly as it was and the message says why (e.g. Peng et al. 2011: a region with
// a single singularity cannot move it; two singularities in a region cannot cancel).
#include <functional>
#include <string>
#include <vector>

#include "QuadExtraction.h"
#include "local/FoldAbsorption.h"
#include "local/LocalCutGraph.h"
#include "local/LocalField.h"
#include "local/LocalParametrization.h"
#include "local/LocalState.h"
#include "session/CageStitching.h"
#include "session/QuadExtractionStage.h"

namespace quadcage {

struct LocalRemeshOptions {
  std::vector<int> innerFaces;
  // The constraint change: these directions replace any on the same face; with
  // clearInnerConstraints, the state's constraints on inner faces are dropped first.
  std::vector<FaceDirection> directions;
  bool clearInnerConstraints = false;
  // Index targets. The state's targets (constraints.indexTargets, e.g. pinned
  // singularities) bind every operation. `indexTargets` replace them on the same
  // vertices for this solve only; with keepOtherIndices every other interior region
  // vertex (of each attempt's region) keeps its current index, so the operation changes
  // exactly the given indices. The state's targets after success: `storedIndexTargets`
  // when replaceStoredIndexTargets, else the state's own.
  std::vector<IndexTarget> indexTargets;
  bool keepOtherIndices = false;
  // With keepSingularIndices every current singularity among the region's interior
  // vertices keeps its index, except where indexMayChange (per vertex; empty: nowhere)
  // says the operation may move or cancel it. Regular vertices stay free (unlike
  // keepOtherIndices), so a changed direction constraint can still make singularities.
  bool keepSingularIndices = false;
  std::vector<char> indexMayChange;
  bool replaceStoredIndexTargets = false;
  std::vector<IndexTarget> storedIndexTargets;
  // Edges that become hard feature-line edges (FieldConstraints::lineEdge). The
  // state's line edges (old and new) are iso-lines of the map (added to
  // param.miq.featureEdges).
  std::vector<int> lineEdges;
  // Old folds of state.map (and the cage's repaired triangles) near the region are taken
  // into it before each attempt (local/FoldAbsorption.h).
  bool absorbFolds = true;
  FoldAbsorptionOptions folds;
  int maxGrowRounds = 3;    // retries on a grown region
  int ringWidth = 2;        // face rings added per retry
  LocalFieldOptions field;
  LocalParamOptions param;  // param.miq must be the global map's options (scale, iso-lines, features)
  bool extract = true;      // re-extract the quad mesh (globally) and validate it
  extract::ExtractionOptions extraction;
  // The current quad cage (of state.map): when given, the extraction is local and
  // stitched into it (session/CageStitching.h) instead of global.
  const StitchableCage* cage = nullptr;
  StitchOptions stitch;  // its extraction options are `extraction`
  double seamlessTolerance = 1e-9;
  double integerTolerance = 1e-9;
  // Cooperative cancel (the viewer's live previews): asked before every attempt and
  // between its stages; true stops the operation with `cancelled` set, state untouched.
  std::function<bool()> cancel;
};

// What one attempt gave.
struct LocalValidation {
  bool valid = false;
  int flippedInner = 0;
  std::vector<int> flippedFaces;  // ... themselves, ascending (diagnostics of a rolled-back operation)
  double seamlessResidual = 0;  // over inner and boundary edges
  double integerResidual = 0;   // singular vertices of the region
  // Hard feature line edges of inner faces: how far from an integer iso-line (per edge
  // and inner face, the better coordinate: |difference along the edge| + off the grid).
  double lineResidual = 0;
  bool cutValid = true;         // singularities of the region on the cut
  int regionDefects = 0;        // extraction defect triangles in inner or outer faces
  int nonQuads = -1;            // of the whole extraction (-1: not extracted)
  bool extractionClean = false;
  std::string failure;          // empty when valid
};

struct LocalRemeshTimings {
  double region = 0, field = 0, cut = 0, param = 0, extraction = 0, validation = 0, total = 0;
  // The attempt's map solves (LocalParamResult's breakdown): kept per attempt, since
  // result.param is the last attempt's only.
  int mapSolversBuilt = 0, mapSolverCalls = 0, mapFactorisations = 0, mapFixedOnRelaxedFactor = 0;
  double mapSecondsFactorisation = 0, mapSecondsSetup = 0;
  double mapSecondsRepair = 0;  // the fold repair of the attempt's map
};

struct LocalRemeshResult {
  bool success = false;
  bool rolledBack = false;
  bool cancelled = false;   // options.cancel stopped it (not success, not rolled back)
  int grown = 0;            // grow rounds used (0: the requested region worked)
  int regionFaces = 0;      // inner faces of the last attempt
  int absorbedFaces = 0;    // of them, faces added around old folds (all attempts)
  std::vector<int> innerFaces;  // ... themselves, ascending
  std::string message;
  LocalValidation validation;   // of the last attempt
  LocalFieldResult field;       // of the last attempt
  LocalCutResult cut;
  LocalParamResult param;
  QuadExtractionStage quads;    // the new quad mesh on success (when extracted); with
                                // options.cage only the report: the mesh is the cage after
                                // applyCagePatch(cagePatch)
  CagePatch cagePatch;          // with options.cage: the change of the cage
  std::vector<LocalRemeshTimings> attempts;  // per attempt
  std::vector<std::string> failures;         // why each failed attempt failed
  LocalRemeshTimings seconds;   // summed over the attempts
};

// `state` is replaced on success and untouched otherwise.
LocalRemeshResult localRemesh(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                              const LocalRemeshOptions& options);

// The constraints the field solve of one attempt honours: `stored` (the state's after
// the change) with the operation's index targets (see LocalRemeshOptions).
FieldConstraints constraintsForSolve(const TriMesh& mesh, const SurfaceGeometry& geometry, const Region& region,
                                     const FieldConstraints& stored, const LocalState& state,
                                     const LocalRemeshOptions& options);

// The constraints after the change of `options` (inner faces of `region`).
FieldConstraints changedConstraints(const FieldConstraints& current, const Region& region,
                                    const LocalRemeshOptions& options);

}  // namespace quadcage
