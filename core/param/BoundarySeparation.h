#pragma once
// Separation of boundary pieces that a rounded map put onto one iso-line. Every boundary
// chain (maximal run of boundary edges along one frame axis) gets one integer for the
// coordinate across it. Two chains facing each other closer than a grid step (the two
// sides of a small hole, or the two borders of a thin strip between nearby holes) can
// round to the same integer: the hole or the strip then has zero width in the map and
// the extraction loses its faces (and a boundary loop). Each such pair gets
//   across_b - across_a = s * max(1, round(|d|)),
// s the facing direction (a hole or a strip between, from the 3D geometry), d the relaxed
// map's offset (1 where its sign disagrees: the relaxed map folds at some small holes),
// for the caller to add and re-solve, as for collapsed singular pairs
// (param/SingularSeparation.h). Pairs are searched in a 3D ball of a few target edge
// lengths around each boundary edge, without crossing a cut, where all corners share
// one chart and their coordinates compare directly; only pieces straight across each
// other count (on a thin curved part the ball also reaches pieces that are near in 3D
// but do not face each other in the map). Small loops (a few target edges around) are
// searched whole, as a small hole can collapse with sides at an angle, further apart than
// the ball. Interior cones that round onto a boundary edge (on its iso-line, within its
// extent) leave a zero-width sliver the extraction cannot build: they get
//   across_cone - across_edge = (interior side of the edge),
// returned apart (coneRows), as they can contradict the constraints through the cone's
// seams where the pair rows do not.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "cut/CutGraph.h"
#include "mesh/MeshTypes.h"
#include "mesh/UnionFind.h"
#include "solve/MixedIntegerSolver.h"

namespace quadcage {

struct BoundarySeparationOptions {
  double radius = 2.0;       // search ball around a boundary edge, in target edge lengths
  // Boundary loops shorter than this (in target edge lengths) are searched whole: their
  // edges' ball holds the loop (a small hole can collapse with sides further apart than
  // the ball, e.g. two sides at an angle). Off by default: at 12 beetle @2000 keeps its
  // small hole under the in-stiffening schedule but loses it under PerPass (the other
  // rows move the rounding; see the beetle tests).
  double wholeLoopPerimeter = 0.0;
  // Interior cones rounded onto a boundary edge get cone rows (see above). Off by default:
  // on, beetle @3000 keeps all 11 loops (10 off) but camelhead @2000 keeps 3 flips
  // instead of 1 under the default schedule (worse than PerPass).
  bool separateCones = false;
  double facing = 0.5;       // b faces a where its offset across a's border is at least this fraction of the distance
  double minimumStep = 0.5;  // facing pieces closer than this (in grid units, along the facing direction) are collapsed
  int maxBallFaces = 4000;   // a ball is cut off beyond this many faces (very fine meshes)
};

// The target map's uv offset from corner `from` to corner `to` of one face (halfedges;
// the corner at to(h)), as in SingularSeparation.
using BoundaryCornerImage = std::function<Eigen::Vector2d(int from, int to)>;

struct BoundarySeparationInput {
  const TriMesh* mesh = nullptr;
  const CutGraph* cut = nullptr;
  const CutMeshTopology* topology = nullptr;  // uv variables: 2 * instance + c
  double edgeLength = 1.0;                    // h, the target grid step in mesh units
  BoundaryCornerImage image;
  // Per vertex (may be null): interior cones near a boundary edge that round onto its
  // iso-line are kept a grid step inside too (a cone on the boundary line leaves a
  // zero-width sliver between it and the boundary, which the extraction cannot build).
  const std::vector<char>* singular = nullptr;
};

// The solutions to inspect, all over the map's variables (2 * instance + c first).
struct BoundarySeparationMaps {
  const Eigen::VectorXd* rounded = nullptr;       // the integer map
  const Eigen::VectorXd* firstRelaxed = nullptr;  // the relaxed map before any separation: the steps
  // The relaxed map of the rounded one's constraints (may be empty): an offset it has
  // exactly as the rounded map is fixed by the constraints, e.g. by an earlier
  // separation, and is not constrained again.
  const Eigen::VectorXd* relaxed = nullptr;
};

struct BoundarySeparationResult {
  std::vector<LinearConstraint> rows;  // one per separated pair of chains
  std::vector<LinearConstraint> coneRows;  // one per interior cone moved off a boundary edge
  int collapsedPairs = 0;              // facing edge pairs found collapsed (before merging per chain pair)
  int impliedPairs = 0;                // skipped: already tied (by an earlier row or the constraints)
  int disagreeingPairs = 0;            // the relaxed map disagrees with the 3D direction (folded there): step 1
  int collapsedCones = 0;              // interior cones found on a boundary edge
};

// Built once per map problem (the candidate pairs do not depend on the map); each call
// of separations() inspects one rounded map and returns rows only for chain pairs not
// yet tied by an earlier row, so the rows never contradict each other.
class BoundarySeparation {
 public:
  explicit BoundarySeparation(const BoundarySeparationInput& input, const BoundarySeparationOptions& options = {});
  BoundarySeparationResult separations(const BoundarySeparationMaps& maps);
  int boundaryEdges() const { return int(edges_.size()); }
  int candidatePairs() const { return int(pairs_.size()); }

 private:
  struct Edge {
    int halfedge;  // the non-boundary halfedge; its corners prev(halfedge), halfedge
    int across;    // the coordinate constant along the edge (0: u, 1: v)
    int from, to;  // 2 * instance of the corners prev(halfedge), halfedge
  };
  struct Pair {
    int a, b;  // edges, a < b
    int sign;  // across_b - across_a should have this sign (3D: a hole or a strip between)
  };
  const TriMesh& mesh_;
  std::vector<Edge> edges_;
  std::vector<Pair> pairs_;
  struct Cone {
    int edge;      // the boundary edge
    int variable;  // 2 * instance of the cone's corner in the edge's chart
    int side;      // the interior side of the edge: across(cone) - across(edge) should have this sign
  };
  std::vector<Cone> cones_;
  bool pairCollapsed(const Pair& pair, const Eigen::VectorXd& x) const;
  bool coneCollapsed(const Cone& cone, const Eigen::VectorXd& x) const;
  // Over the across variables: united when one chain (the map's own equalities) or tied
  // by a row. A pair already in one group is left, so rows never form a cycle whose
  // steps might not add up.
  UnionFind groups_;
  BoundarySeparationOptions options_;
};

}  // namespace quadcage
