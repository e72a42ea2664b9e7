#pragma once
// Separation of nearby singular vertices that a rounded map put onto one grid point
// (shared by the MIQ map and the smooth path's exact finish). When the grid is about as
// coarse as the mesh, two cones a few edges apart can round onto the same integer
// point; the faces between them then collapse or fold, and no stiffening undoes an
// integer coincidence. Each such pair gets a separation constraint
//   uv_b - uv_a = the nearest non-zero integer step to the target's image of a -> b
// for the caller to add and re-solve. Pairs are searched within a few rings in the cut
// mesh (no cut edge crossed), where all corners are in one chart and compare directly.
#include <Eigen/Core>
#include <functional>
#include <vector>

#include "cut/CutGraph.h"
#include "mesh/MeshTypes.h"
#include "mesh/UnionFind.h"
#include "param/IntegerGridMap.h"
#include "solve/MixedIntegerSolver.h"

namespace quadcage {

struct SingularSeparationOptions {
  int rings = 3;              // search depth in the cut mesh
  double coincidence = 0.5;   // |uv_b - uv_a|_1 at most this: "on one grid point"
};

// The target map's uv offset from corner `from` to corner `to`, two corners (halfedges,
// the corner at to(h)) of one face.
using CornerImage = std::function<Eigen::Vector2d(int from, int to)>;

struct SingularSeparationInput {
  const TriMesh* mesh = nullptr;
  // cornerInstance < 0: a corner outside the problem (the local map's outer faces),
  // never reached.
  const CutMeshTopology* topology = nullptr;
  const std::vector<char>* singular = nullptr;  // per vertex
  const IntegerGridMap* map = nullptr;          // the rounded map to inspect
  CornerImage image;
};

// One separated pair: uv(instance to) - uv(instance from) = step (integers).
struct SingularPairStep {
  int from = -1, to = -1;
  Eigen::Vector2d step = Eigen::Vector2d::Zero();
};

// The steps for pairs not yet in one group of `groups` (per vertex; united here, so a
// cluster of three on one point gets a chain, not a triangle of steps that need not
// add up). The caller turns them into constraints on its own unknowns.
std::vector<SingularPairStep> collapsedSingularPairSteps(const SingularSeparationInput& input, UnionFind& groups,
                                                         const SingularSeparationOptions& options = {});

// The steps as constraint rows (two per pair) on uv variables 2 * instance + c.
std::vector<LinearConstraint> collapsedSingularPairSeparations(const SingularSeparationInput& input, UnionFind& groups,
                                                               const SingularSeparationOptions& options = {});

}  // namespace quadcage
