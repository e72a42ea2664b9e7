#pragma once
// Turning the face cycles a folded map leaves into quads (the post-process of
// ALGORITHMS.md 5.6). Where the map winds the wrong way around a cone or puts several
// grid points on one point, the face walk still closes, but into cycles that go out and
// back along a dangling edge (a-b-c-b-d: "spurs") or into pentagons and hexagons. Spurs
// are cut off (their tip is left in no face), each odd polygon is merged with the nearest
// other one (across the quads between them), and even polygons are split by diagonals
// three corners apart. Without folds
// every cycle is a simple quad and nothing changes.
#include <array>
#include <vector>

namespace quadcage::extract {

struct PolygonRepairStats {
  int removedSpurs = 0;       // out-and-back steps cut off a cycle
  int mergedOddPairs = 0;     // pairs of odd polygons merged, with the polygons between them
  int splitDiagonals = 0;     // diagonals added to split even polygons into quads
  std::vector<int> touchedVertices;  // corners of every cycle changed (quads merged on a path too)
};

// `cycles`: closed face walks over vertex ids (counter-clockwise), rewritten in place;
// `positions`: per vertex id, for choosing the shortest diagonals. A diagonal that is
// already an edge of another cycle is never added (it would be a non-manifold edge).
// Odd polygons are paired across at most `maxPath` shared edges.
PolygonRepairStats quadrangulateCycles(std::vector<std::vector<int>>& cycles,
                                       const std::vector<std::array<double, 3>>& positions, int maxPath = 8);

}  // namespace quadcage::extract
