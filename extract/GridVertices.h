#pragma once
// The integer points of the map, each found exactly once (in a triangle, on an edge or
// on a vertex, with one owning chart each), and their outgoing unit iso-segments
// ("local edges", QEx's LEIs) in counter-clockwise order around the point.
#include <array>
#include <vector>

#include "ExtractionMesh.h"

namespace quadcage::extract {

// A wedge of the surface around a grid point inside one triangle, in that triangle's
// chart: directions from s0 counter-clockwise on the surface to s1 (s1 included only at a
// boundary). In an inverted triangle (sign -1) that is clockwise in the chart.
struct Sector {
  int face = -1;
  int sign = 1;           // orientation of the face's uv triangle (+1, -1 if inverted, 0 if
                          // zero-area: such a wedge holds no directions, ZeroAreaGluing.h)
  Transition fromOwner;   // owner chart -> this face's chart
  FixedPoint apex;        // the grid point in this face's chart
  FixedPoint s0, s1;      // edge directions (zero for a point inside the face: full turn)
  bool full = false;
  bool closedEnd = false;
  // Quarter turns from this chart to the next sector's, across the edge they share (at a
  // singular vertex the last-to-first step carries the holonomy, so it is stored, not
  // derived from fromOwner).
  int rotationToNext = 0;
  bool contains(const FixedPoint& d) const;
};

struct LocalEdge {
  int sector = 0;
  FixedPoint direction;   // unit grid step in the sector's chart
};

struct GridVertex {
  GridVertexKind kind = GridVertexKind::Face;
  int element = -1;       // triangle, owning halfedge, or mesh vertex
  FixedPoint uv;          // in the element's owner chart (the owning halfedge's face; fan[0]'s)
  std::array<double, 3> position{0, 0, 0};
  std::vector<Sector> sectors;  // counter-clockwise around the point (on the surface)
  bool open = false;      // sectors do not close up (the point is on the mesh boundary)
  std::vector<LocalEdge> edges;  // counter-clockwise on the surface
  // A copy of another grid point across a zero-area triangle (ZeroAreaGluing.h): it has
  // no sectors and no edges, lookups that find it mean grid vertex `alias`.
  int alias = -1;
};

struct GridVertexSet {
  std::vector<GridVertex> vertices;
  std::vector<std::vector<int>> inFace;   // per triangle: its interior grid points
  std::vector<std::vector<int>> onEdge;   // per owning halfedge
  std::vector<int> atVertex;              // per mesh vertex, -1 if not a grid point
};

GridVertexSet findGridVertices(const ExtractionMesh& mesh, const ExtractionInput& input,
                               const ExtractionOptions& options, ExtractionStats& stats,
                               std::vector<int>& defectTriangles);

// The grid vertex a lookup result stands for (following aliases).
inline int resolveAlias(const GridVertexSet& set, int id) {
  while (id >= 0 && set.vertices[id].alias >= 0) id = set.vertices[id].alias;
  return id;
}

// Rebuilds gv.edges from its sectors: the unit steps inside each, counter-clockwise.
void addLocalEdges(GridVertex& gv, Fixed unit);

// The local edge of `vertex` that leaves into `face` (one of its sectors' faces) with
// `direction` in that face's chart; -1 if there is none.
int findLocalEdge(const GridVertex& vertex, int face, const FixedPoint& direction);

}  // namespace quadcage::extract
