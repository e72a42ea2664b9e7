#pragma once
// Manual feature lines (thesis ch. 3, opening section; issue 9): a polyline drawn on
// the surface (the comb's stroke format), snapped to a path of mesh edges, whose faces
// get field directions parallel to the path edge they touch (soft), and whose edges,
// optionally, lie on iso-lines of the map: one coordinate constant and integer along
// each edge, as MIQ does for boundaries and sharp features (hard). Where two hard lines
// cross, both coordinates are integer: the vertex is a grid point (a cage vertex).
// Applied as one local remeshing operation on the faces within a radius of the path.
#include <string>
#include <vector>

#include "comb/LoopPlacement.h"
#include "comb/StrokeRegion.h"
#include "comb/StrokeSamples.h"
#include "field/FieldConstraints.h"
#include "local/LocalRemesh.h"

namespace quadcage {

struct FeatureLinePath {
  std::vector<int> vertices;        // in order; a loop does not repeat its first vertex
  std::vector<int> edges;           // edges[i] joins vertices[i] and vertices[i + 1] (a loop: the last one back to the first)
  bool closed = false;
  std::vector<int> sampleVertices;  // per sample: its nearest vertex (the path passes them in order)
};

struct FeatureLineSnapOptions {
  // First and last sample closer than this (in mesh units): a loop. <= 0: never.
  double closeDistance = 0;
};

// Each point projected to the closest surface point. Throws std::invalid_argument for
// no point, a non-finite point, or one farther than maxSurfaceDistance from the surface
// (> 0; <= 0: no limit), naming the point.
std::vector<SurfaceSample> projectFeatureLine(const TriMesh& mesh, const SurfaceProjector& projector,
                                              const std::vector<Vec3>& points, double maxSurfaceDistance);

// The nearest mesh vertex of a surface sample: the closest corner of its face, then
// steepest descent over vertex neighbours.
int nearestVertex(const TriMesh& mesh, const SurfaceSample& sample);

// The shortest edge path (Dijkstra on edge lengths) through the nearest vertices of the
// samples, in order; closed when the first and last samples lie within closeDistance.
// Repeated vertices in a row and back-tracking (a, b, a) are removed. Throws
// std::invalid_argument for no sample, a path that cannot be made (samples on
// different mesh components), or one of no edge (every sample on one vertex).
FeatureLinePath snapFeatureLine(const TriMesh& mesh, const std::vector<SurfaceSample>& samples,
                                const FeatureLineSnapOptions& options = {});

// Per face along the path (the faces of its edges): the direction of its first path
// edge (in path order), stored as FieldConstraints does (mod pi/2 in [0, pi/2),
// snapped). Ascending by face; zero-area faces are left out. With smoothing k > 0 the
// direction is the chord from path vertex i - k to vertex i + 1 + k instead (clamped at
// the ends of a line, around a loop): a shortest edge path zigzags (consecutive edges
// up to 60 degrees apart on a regular triangulation), and a cross field that follows
// each edge takes the zigzag as turns of the other axis, so a hard line would get a
// grid corner at each zig. The chord keeps every path edge within 45 degrees of one
// axis, so the iso-line keeps one coordinate along the whole line.
std::vector<FaceDirection> featureLineDirections(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                 const FeatureLinePath& path, int smoothing = 0);

// For a hard line on a fine mesh: each path edge's faces get the tangent of the path
// smoothed over +-smoothingLength of arc length (the chord between those two points of
// the path), turned toward the edge where they are more than maxEdgeOffset apart. Every
// path edge is then within maxEdgeOffset (< 45 degrees) of its faces' direction, so
// the map puts every edge on the same family of iso-lines: a zigzag more than 45
// degrees off the smooth tangent would otherwise switch coordinate and make a step
// of two grid corners less than a grid unit apart (collapsed, flipped triangles).
std::vector<FaceDirection> smoothedFeatureLineDirections(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                         const FeatureLinePath& path, double smoothingLength,
                                                         double maxEdgeOffset);

struct FeatureLineOptions {
  bool hard = false;
  double radius = 0;            // <= 0: defaultStrokeRadius(1 / map scale), as the comb
  bool keepConstraints = true;  // keep the region's earlier User / soft line constraints (else cleared)
  // featureLineDirections' chord half-width; < 0: 0 (each edge's own direction) for a
  // soft line, 2 for a hard one.
  int smoothing = -1;
  // A hard loop: smoothedFeatureLineDirections over this arc length (<= 0: one target
  // edge length), edges at most maxEdgeOffsetDegrees off their faces' direction.
  double loopSmoothingLength = 0;
  double maxEdgeOffsetDegrees = 40;
  // A hard line (not a loop that places cones) with the default smoothing that rolls
  // back is tried once more with the other directions: the smoothed tangent for a line
  // (the chord for a loop solved as a line). Which one fits depends on how the snapped
  // path zigzags against the grid, not on the line's size: on a mesh whose edges are a
  // good part of a target edge (armadillo @2000, 0.15-0.6 h), a long edge 43 degrees off
  // the chord folds its two faces, while the smoothed tangent turns it to 40 and the
  // line applies. The first directions are kept wherever they apply (nothing changes
  // there); the second try costs a second local remeshing only for a line that
  // rolled back.
  bool retryOtherDirections = true;
  // Singularities of the region farther than keepBeyond (edge distance; <= 0: one target
  // edge length) from the path keep their index: a line moves or cancels only the ones
  // next to it, never an unrelated pair a grown region happens to reach.
  bool keepSingularities = true;
  double keepBeyond = 0;
  // A hard loop: its interior gets the singularities it needs as index targets, none
  // within loopBand of the line (<= 0: one target edge length); comb/FeatureLoop.h.
  double loopBand = 0;
  // The placements of a hard loop's cones to try, in order (comb/LoopPlacement.h); the
  // default leaves out Merged (valence-2 / valence-6 cage vertices).
  std::vector<LoopPlacement> loopPlacements = defaultLoopPlacements();
  // param.miq: the global map's options; innerFaces / directions / lineEdges are set here.
  LocalRemeshOptions remesh;
};

struct FeatureLineResult {
  double radius = 0;
  StrokeRegion region;                    // pathFaces: the faces along the path
  std::vector<FaceDirection> directions;  // the new constraints
  std::string directionsKind;             // "chord" (featureLineDirections) or "smoothed" (smoothedFeatureLineDirections)
  int directionTries = 0;                 // direction sets solved (not a placed loop: 1, or 2 after a retry)
  int clearedConstraints = 0;
  int newLineEdges = 0;                   // hard: path edges that were not line edges yet
  bool loop = false;                      // a closed hard line: loopTargets / loopMessage hold
  std::vector<IndexTarget> loopTargets;   // the interior's quarters, 0 inside and on the band
  std::vector<int> loopSingularities;     // where the cones were put (the last placement tried)
  std::vector<int> loopSingularIndex4;    // 4 * the index of each
  int loopIndex4 = 0;                     // 4 * the index sum the interior needs
  int loopPlacements = 0;                 // placements tried (loopTargetAlternatives; the last one applied, if any)
  std::string loopPlacement;              // the last one's kind (toString(LoopPlacement))
  std::string loopMessage;                // what was placed, or why not (then nothing was solved)
  LocalRemeshResult remesh;
};

// `state` changes only when the operation succeeded. A hard loop tries the placements
// of options.loopPlacements in turn (each a full local remeshing with its growing) and
// keeps the first that applies; any other hard line tries its two directions in turn
// (retryOtherDirections). Throws std::invalid_argument for an empty path.
FeatureLineResult applyFeatureLine(const TriMesh& mesh, const SurfaceGeometry& geometry, LocalState& state,
                                   const FeatureLinePath& path, const FeatureLineOptions& options);

}  // namespace quadcage
