#pragma once
// The input triangle mesh with its map, sanitized for exact extraction (ALGORITHMS.md
// 5.1): halfedge connectivity, one grid automorphism per interior halfedge recomputed
// from the uv, vertex fans, and fixed-point corner coordinates that are exact images of
// one reference value per vertex (singular vertices snapped to their holonomy's fixed
// point), so every interior edge satisfies its transition bit for bit.
#include <vector>

#include "GridArithmetic.h"
#include "QuadExtraction.h"

namespace quadcage::extract {

// Halfedge h = 3 t + k runs from corner k to corner k+1 of triangle t.
inline int faceOf(int h) { return h / 3; }
inline int nextOf(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
inline int prevOf(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }

struct ExtractionMesh {
  int vertexCount = 0, faceCount = 0;
  Fixed unit = 1;                         // fixed units per grid unit (a power of two)
  std::vector<int> from;                  // per halfedge
  std::vector<int> opposite;              // per halfedge, -1 on the boundary
  std::vector<Transition> across;         // chart of face(h) -> chart of face(opposite(h))
  std::vector<FixedPoint> corner;         // per halfedge: uv of its from-corner in its face's chart
  std::vector<int> orientation;           // per face: sign of the uv area
  std::vector<std::vector<int>> fan;      // per vertex: outgoing halfedges, counter-clockwise
  std::vector<char> fanOpen;              // boundary vertex: fan[0]'s edge and the last face's
                                          // incoming edge are boundary edges
  std::vector<std::vector<Transition>> fanTransition;  // reference chart (fan[0]) -> fan[k]'s chart
  std::vector<int> halfedgeFanIndex;      // position of h in fan[from(h)]
  std::vector<char> singular;             // per vertex: holonomy with a rotation

  int to(int h) const { return from[nextOf(h)]; }
  // Canonical halfedge of h's edge (the one that owns edge grid points).
  int edgeOwner(int h) const { return opposite[h] >= 0 && opposite[h] < h ? opposite[h] : h; }
  FixedPoint vertexUv(int v) const { return corner[fan[v][0]]; }  // in the reference chart
};

ExtractionMesh buildExtractionMesh(const ExtractionInput& input, const ExtractionOptions& options,
                                   ExtractionStats& stats, std::vector<std::string>& warnings);

}  // namespace quadcage::extract
