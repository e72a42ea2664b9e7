#pragma once
// A closed hard feature line (a loop, e.g. around an eye) and the singularities its
// interior needs (issue 9). In the map a hard loop is a rectilinear polygon: at loop
// vertex v its corner inside the interior D spans q_v quarter turns (2: straight, 1: a
// convex grid corner, 3: a concave one). Gauss-Bonnet for the map's flat metric with
// cones (cone angle 2 pi (1 - I)), or Poincare-Hopf with the boundary indices of
// ALGORITHMS.md 1.5 ((2 - q) / 4), gives
//     4 sum_{v inside D} I(v) = 4 chi(D) - sum_{v on the loop} (2 - q_v):
// a smooth loop around a disc (q = 2 everywhere) needs +1 inside, a loop with four
// convex corners (a grid square) needs 0.
// +1 is never one vertex (valence 0), and a field solver left alone puts the quarters
// next to the line, where rounding the map collapses them onto it. So the loop's
// targets place the quarters themselves, spread over the interior (on a circle around
// its deepest vertex, as far from each other as from the loop), and forbid every other
// singularity inside D and on a band along both sides of the line. A small interior
// (a few target edges across) often folds with that placement: the quarters end up
// less than a grid unit apart or next to the line. loopTargetAlternatives gives the
// placements to try in turn before rolling back: the circle, the cones spread by
// farthest-point ascent, and fewer cones of higher index (+-1/2, valence 2 or 6), as
// an artist would accept in a small eye socket.
// A vertex all of whose faces hold fixed directions (the line's, or earlier
// constraints: on the loop or next to it, where the fan around it is two faces a side)
// has its index already, whatever the solve does: the line's directions turn by a
// quarter there when the path zigzags sharply or the surface is curved. Such a vertex
// is targeted with that index (a target 0 would be refused by the field solver), and
// inside D it counts toward the index sum, so the cones carry only the rest.
#include <string>
#include <vector>

#include "comb/FeatureLine.h"
#include "comb/LoopPlacement.h"

namespace quadcage {

// The side of a loop with fewer faces.
struct LoopInterior {
  bool valid = false;
  std::string why;            // when not valid
  bool onLeft = false;        // D lies left of the path (the faces of halfedges v_i -> v_i+1)
  std::vector<int> faces;     // ascending
  std::vector<int> vertices;  // D's vertices not on the loop, ascending
  int euler = 0;              // V - E + F of D with the loop
};

// Not valid for an open path, a loop through a vertex twice, one that does not split
// its component in two, or an interior with mesh-boundary vertices.
LoopInterior loopInterior(const TriMesh& mesh, const FeatureLinePath& path);

// Per loop vertex (path order): q_v for the field `theta` (per face; what matters are
// the faces along the path, where the line's directions hold): the corner angle inside
// D corrected by how far the field is off the two path edges, rounded to quarters
// (the field turns the least it can across D's fan).
std::vector<int> loopCornerQuarters(const TriMesh& mesh, const SurfaceGeometry& geometry, const FeatureLinePath& path,
                                    const LoopInterior& interior, const std::vector<double>& theta);

// 4 * the index sum D's vertices need (the formula above).
int loopInteriorIndex4(const LoopInterior& interior, const std::vector<int>& cornerQuarters);

// Circle: |index4| quarters on the circle above. Spread: the same quarters moved by
// farthest-point ascent (each in turn to the free vertex farthest from the line and the
// others; one quarter: the free vertex nearest D's centroid). Merged: +-1/2 cones (and
// one quarter for an odd index) spread alike: half as many cones, so each has twice
// the room; refused for an index of +-1/4.
// Inset: Spread with the band widened by half (no singularity within 1.5 band of the
// line, on both sides): for cones or a field that fold next to the line.
// (LoopPlacement: comb/LoopPlacement.h.)

struct LoopTargetOptions {
  double edgeLength = 0;  // the map's target edge length (> 0)
  double band = 0;        // no singularity within this edge distance of the loop (<= 0: one edge length)
  LoopPlacement placement = LoopPlacement::Circle;
  // Per face: its direction is fixed in the solve (the line's and the kept constraints);
  // null: none (then no vertex has its index already).
  const std::vector<char>* fixedFaces = nullptr;
  // The placements loopTargetAlternatives / LoopPlacements try, in this order (Circle
  // is always computed, for the refusal message). A loop whose interior needs no cone
  // has one placement, whatever the list.
  std::vector<LoopPlacement> tryOrder = {LoopPlacement::Circle, LoopPlacement::Spread, LoopPlacement::Merged,
                                         LoopPlacement::Inset};
};

// The index (times 4) of interior vertex v when every face around it has the direction
// `theta` fixed (the MIQ jumps of fixed pairs: the nearest quarter turn); ALGORITHMS.md 1.4.
int fixedVertexIndex4(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<double>& theta, int v);

struct LoopTargets {
  LoopInterior interior;
  std::vector<int> cornerQuarters;
  int index4 = 0;                     // 4 * index sum inside
  int fixedIndex4 = 0;                // 4 * the part of it D's vertices with every face fixed already have
  std::vector<int> fixedSingular;     // vertices (D or band) with every face fixed and an index != 0, ascending
  LoopPlacement placement = LoopPlacement::Circle;
  std::vector<int> singularVertices;  // the interior's cones (Circle, Spread: |index4| quarters)
  std::vector<int> singularIndex4;    // 4 * the index of each (sum index4)
  double spacing = 0;                 // least edge distance between them and from them to the loop
  double band = 0;                    // the band used (mesh units)
  int bandVertices = 0;               // vertices with target 0 within the band (both sides, loop included)
  std::vector<IndexTarget> targets;   // sorted: the quarters, 0 on every other vertex of D and the band
  bool valid = false;
  std::string message;                // what was placed, or why nothing could be
};

LoopTargets loopIndexTargets(const TriMesh& mesh, const SurfaceGeometry& geometry, const FeatureLinePath& path,
                             const std::vector<double>& theta, const LoopTargetOptions& options);

// The placements in the order to try them, computed one at a time: most loops apply
// with the circle, and the spread ones cost a few distance sweeps each.
class LoopPlacements {
 public:
  LoopPlacements(const TriMesh& mesh, const SurfaceGeometry& geometry, const FeatureLinePath& path,
                 const std::vector<double>& theta, const LoopTargetOptions& options);
  const LoopTargets& circle() const { return circle_; }  // valid or saying why not
  // The next valid placement whose cones and band no earlier one has (the circle
  // first); false when none is left.
  bool next(LoopTargets& out);

 private:
  const TriMesh& mesh_;
  const SurfaceGeometry& geometry_;
  const FeatureLinePath& path_;
  const std::vector<double>& theta_;
  LoopTargetOptions options_;
  LoopTargets circle_;
  size_t kind_ = 0;                   // the next entry of options_.tryOrder to compute
  std::vector<LoopTargets> given_;    // for the duplicate check (without their targets)
};

// The valid placements in the order to try them (options.tryOrder; options.placement
// is ignored), each with a set of cones and band none of the earlier ones has. Empty
// when none is valid: then `refusal` (when given) is the Circle's result, saying why.
std::vector<LoopTargets> loopTargetAlternatives(const TriMesh& mesh, const SurfaceGeometry& geometry,
                                                const FeatureLinePath& path, const std::vector<double>& theta,
                                                const LoopTargetOptions& options, LoopTargets* refusal = nullptr);

}  // namespace quadcage
