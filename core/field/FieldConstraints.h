#pragma once
// Where the cross field is told its direction: mesh boundaries, sharp features,
// reliable principal curvature directions and the user's strokes. Each constraint
// fixes one face's angle (mod pi/2).
#include <string>
#include <vector>

#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

// FeatureLine: a face next to a line the user drew (comb/FeatureLine.h), parallel to
// the line's mesh edge; brushes clear it like User (not next to a hard line edge).
enum class ConstraintSource { Boundary, Feature, Curvature, User, FeatureLine };
const char* toString(ConstraintSource source);

struct FaceDirection {
  int face;
  double theta;  // angle of the direction in the face frame
  ConstraintSource source;
};

struct UserDirection {
  int face;
  Vec3 direction;  // any 3D vector; projected to the face plane
};

struct FieldConstraintOptions {
  bool alignToBoundary = true;
  bool alignToFeatures = true;
  double featureAngleDegrees = 50.0;   // dihedral angle (between normals) above which an edge is sharp
  int featureMinChainEdges = 6;        // shorter connected runs of sharp edges are noise
  bool useCurvature = true;
  // A face's curvature direction is used when its anisotropy |k1 - k2| times the
  // smoothing radius (a dimensionless bend across the neighbourhood) exceeds this,
  // and it is also strongly anisotropic (|k1 - k2| > 0.5 max(|k1|, |k2|)).
  double curvatureThreshold = 0.5;
  int curvatureRings = 2;              // face rings of the smoothing neighbourhood
  double curvatureMaxFraction = 0.02;  // at most this fraction of the faces becomes constrained
  std::vector<UserDirection> user;
};

// A prescribed cross-field index at an interior vertex (thesis ch. 3, "index
// constraints"): 4 * I(v) = target4, i.e. the period jumps around v sum to
// 4 I0(v) - target4 (ALGORITHMS.md 1.4). A target of 0 forbids a singularity there.
struct IndexTarget {
  int vertex;
  int index4;  // target index in quarter units
};

struct FieldConstraints {
  std::vector<FaceDirection> directions;  // at most one per face (priority: user, boundary, feature, curvature)
  std::vector<char> featureEdge;          // per edge: sharp feature
  std::vector<IndexTarget> indexTargets;  // sorted by vertex, at most one per vertex (MIQ solver only)
  // Per edge: on a hard feature line the user drew (empty: none). Unlike featureEdge
  // (used only with the session's --features) always an iso-line of the map.
  std::vector<char> lineEdge;
  int count(ConstraintSource source) const;
  int lineEdges() const;
};

// `base` with the targets of `changes` replacing any on the same vertex; sorted.
std::vector<IndexTarget> mergeIndexTargets(const std::vector<IndexTarget>& base,
                                           const std::vector<IndexTarget>& changes);
// The target of v, or nullptr (targets sorted by vertex).
const IndexTarget* findIndexTarget(const std::vector<IndexTarget>& targets, int vertex);
// Faces with an edge on a hard feature line (their directions hold the line's iso-line).
std::vector<char> hardLineFaces(const TriMesh& mesh, const FieldConstraints& constraints);

// Removes the User and FeatureLine directions of the given faces that a brush may clear
// (not those next to a hard line); returns how many.
int clearBrushConstraints(const TriMesh& mesh, FieldConstraints& constraints, const std::vector<int>& faces);

// The flags `base` (per edge, or empty) or-ed with the hard line edges of `constraints`
// (the edges a map must put on iso-lines).
std::vector<char> withLineEdges(const std::vector<char>& base, const FieldConstraints& constraints);

FieldConstraints collectFieldConstraints(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                         const FieldConstraintOptions& options);

// Sharp edges: dihedral angle above the threshold, in chains of at least
// featureMinChainEdges edges. All zero when alignToFeatures is off.
std::vector<char> detectFeatureEdges(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                     const FieldConstraintOptions& options);

// Per face: principal direction (angle of the k1 direction in the face frame) and
// anisotropy measure used for curvature constraints.
struct CurvatureDirections {
  std::vector<double> theta;
  std::vector<double> anisotropy;  // |k1 - k2| * radius
  std::vector<double> ratio;       // |k1 - k2| / max(|k1|, |k2|)
};
CurvatureDirections estimateCurvatureDirections(const TriMesh& mesh, const SurfaceGeometry& geometry, int rings);

}  // namespace quadcage
