#pragma once
// The cross field of a triangle mesh as the viewer shows it. Core computes everything
// (surface frames, constraints, the field, its singularities, the cut graph); this file
// only turns what comes back into coloured line segments and points for FieldRenderer
// (cross centroids and arm lengths are drawing positions, like the fan triangulation
// of RenderData, not geometry the pipeline uses).
#include <cstddef>
#include <string>
#include <vector>

#include "OverlayData.h"
#include "field/CrossFieldSolver.h"
#include "field/FieldConstraints.h"
#include "field/PairCancellation.h"
#include "mesh/MeshTypes.h"
#include "local/LocalState.h"
#include "session/Pipeline.h"

namespace quadcage::viewer {

// What the panel and the command line choose; the defaults are core's.
struct FieldSettings {
  FieldSolverKind solver = CrossFieldOptions{}.solver;
  bool boundary = FieldConstraintOptions{}.alignToBoundary;
  bool features = FieldConstraintOptions{}.alignToFeatures;
  float featureAngleDegrees = static_cast<float>(FieldConstraintOptions{}.featureAngleDegrees);
  bool curvature = FieldConstraintOptions{}.useCurvature;
  float curvatureThreshold = static_cast<float>(FieldConstraintOptions{}.curvatureThreshold);
  // Opposite singular pairs closer than this many target edge lengths cancelled
  // (field/PairCancellation.h; MIQ solver only); 0: off. The target edge is the map's:
  // mapFaces / mapEdgeLength as ParamSettings (the Parametrization panel's values).
  // Default: remesh's, so the viewer's Remesh button gives the CLI's cage.
  float cancelPairs = static_cast<float>(defaultPairCancellationDistance);
  int mapFaces = 2000;
  double mapEdgeLength = 0.0;
  bool operator==(const FieldSettings& o) const {
    // The map's scale matters only with cancellation on.
    const bool sameScale = cancelPairs == 0.0f || (mapFaces == o.mapFaces && mapEdgeLength == o.mapEdgeLength);
    return solver == o.solver && boundary == o.boundary && features == o.features &&
           featureAngleDegrees == o.featureAngleDegrees && curvature == o.curvature &&
           curvatureThreshold == o.curvatureThreshold && cancelPairs == o.cancelPairs && sameScale;
  }
  bool operator!=(const FieldSettings& o) const { return !(*this == o); }
};

// What FieldRenderer uploads. Segments are kSegmentFloats floats each (a.xyz, b.xyz,
// rgb, width factor), points kPointFloats floats each (xyz, rgb, shape: 0 disc =
// interior, 1 square = boundary); see OverlayData.h.

// The crosses come in levels of detail: level 0 has a cross on every face (at most
// the budget), each further level one per hash cell of sqrt(2) times the side. The renderer
// draws the finest level whose spacing is wide enough on screen.
struct CrossLevel {
  size_t firstSegment = 0;
  size_t segments = 0;
  float spacing = 0;  // world units between neighbouring crosses (about)
};

struct FieldDrawData {
  std::vector<float> crosses;          // two segments per cross, all levels one after the other
  std::vector<CrossLevel> crossLevels;
  std::vector<float> cut;              // one segment per cut edge
  std::vector<float> featureEdges;     // one segment per sharp feature edge (core's featureEdge)
  std::vector<float> singularities;
  float meanEdgeLength = 0;            // core's; sets how far overlays are lifted toward the eye
  size_t crossFaces = 0;               // faces with a cross at level 0
  size_t crossSegments() const { return crosses.size() / kSegmentFloats; }
  size_t cutSegments() const { return cut.size() / kSegmentFloats; }
  size_t featureSegments() const { return featureEdges.size() / kSegmentFloats; }
  size_t singularityCount() const { return singularities.size() / kPointFloats; }
};

struct SingularityCount {
  int index4 = 0;        // 4 * index
  bool boundary = false;
  int count = 0;
};

struct FieldOutput {
  FieldSettings settings;
  FieldDrawData draw;
  size_t faces = 0;
  double energy = 0;
  double indexSum = 0;
  int singularities = 0;
  std::vector<SingularityCount> counts;  // interior by falling index (valence 3, 5, ...), then boundary
  int constraintBoundary = 0, constraintFeature = 0, constraintCurvature = 0, constraintUser = 0;
  int featureEdges = 0;
  int diskCutEdges = 0, singularityCutEdges = 0;
  int integerVariables = 0;
  int cancelledPairs = 0;                  // by settings.cancelPairs (0 when off)
  int singularitiesBeforeCancellation = 0; // = singularities when nothing was cancelled
  std::string cancellationMessage;         // why core refused the cancellation, if it did
  double fieldSeconds = 0;  // core's CrossFieldResult::seconds
  double totalSeconds = 0;  // geometry + constraints + field + cut graph + draw data
};

// Core's pipeline options for these settings (the rest are core's defaults).
FieldStageOptions fieldStageOptions(const FieldSettings& settings);

// runFieldStage, then the pair cancellation of settings.cancelPairs measured in the
// target edge of a map of targetFaces quads (or edgeLength when > 0), as remesh
// --cancel-pairs does. The map and cage views pass their own scale.
FieldStage runFieldStageWithCancellation(const TriMesh& mesh, const FieldSettings& settings, int targetFaces,
                                         double edgeLength);

// The draw data and summary of a field stage core has already computed (the MIQ map
// view builds its overlay from the stage under the map). totalSeconds = the stage's
// seconds + this.
FieldOutput makeFieldView(const TriMesh& mesh, const FieldSettings& settings, const FieldStage& stage,
                          size_t crossBudget = 20000);

// The overlay of an editing session's state (its field, cut graph, singularities and
// constraints), e.g. of a live brush preview: makeFieldView of a stage holding them.
FieldDrawData makeSessionFieldDraw(const TriMesh& mesh, const SurfaceGeometry& geometry, const LocalState& state,
                                   size_t crossBudget = 20000);

// Synchronous (runFieldStageWithCancellation at settings.mapFaces / mapEdgeLength, then
// makeFieldView); throws what core throws. Level 0 of the crosses has at most crossBudget:
// all faces on small meshes, else one face per cell of a spatial hash over the
// centroids (the face nearest the cell centre), the cell size grown until the budget
// holds, so the subset is deterministic and evenly spread.
FieldOutput computeFieldView(const TriMesh& mesh, const FieldSettings& settings, size_t crossBudget = 20000);

// The faces that get a cross (sorted), one per hash cell of side at least minCell,
// grown until at most budget remain (budget 0: no limit); *cellSize gets the side
// used. minCell 0 and a budget of at least the face count: every face, *cellSize 0.
std::vector<int> chooseCrossFaces(const std::vector<Vec3>& centroids, const std::vector<double>& areas,
                                  size_t budget, double minCell = 0, double* cellSize = nullptr);

}  // namespace quadcage::viewer
