#pragma once
// A vertex of an integer-grid map as one movable point: its counter-clockwise fan of
// faces with the grid automorphism from a reference chart (the first face's) into each
// face's chart, read off the map's corners. Moving the point and every corner through
// these maps keeps the map seamless bit for bit with the same transitions. Shared by
// the fold repairs (param/FoldoverRepair.h, param/MapUntangler.h).
#include <array>
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

Uv rotateUv(const Uv& p, int quarterTurns);

// x -> R^rotation x + translation (integer translation).
struct GridMap {
  int rotation = 0;
  Uv translation{0, 0};
  Uv apply(const Uv& p) const {
    Uv r = rotateUv(p, rotation);
    return {r[0] + translation[0], r[1] + translation[1]};
  }
  GridMap after(const GridMap& first) const {
    Uv t = apply(first.translation);
    return {(rotation + first.rotation) & 3, t};
  }
  GridMap inverse() const {
    Uv t = rotateUv(translation, -rotation);
    return {(4 - (rotation & 3)) & 3, {-t[0], -t[1]}};
  }
};

// Corner of v in face k: cornerUv[out[k].prev()], in chart fromReference[k].
struct VertexFan {
  std::vector<OpenMesh::SmartHalfedgeHandle> out;  // v -> a, face (v, a, b)
  std::vector<GridMap> fromReference;
  bool open = false;
  bool usable = true;  // false: a degenerate edge leaves a transition undetermined
};

VertexFan makeVertexFan(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartVertexHandle v);

// A vertex a repair may move, with the coordinates (of its reference chart) it must keep.
struct MovableVertex {
  OpenMesh::SmartVertexHandle v;
  VertexFan fan;
  std::array<bool, 2> keep{false, false};
};

// Whether v may move: boundary and aligned (feature) edges at v keep their iso-line
// (the shared integer coordinate, in v's reference chart, stays); an aligned edge on
// no iso-line or two families meeting at v pin it, and so does an interior grid point
// when `pinGridPoints` (not a constraint of the map, but where a smoothing repair should
// leave collapsed vertices rather than guess). `alignedEdges`: per edge, empty for none
// besides the boundary.
bool makeMovableVertex(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartVertexHandle v,
                       const std::vector<char>& alignedEdges, MovableVertex& out, bool pinGridPoints = true);

// The vertex's point in its reference chart, and moving it there (every corner follows).
Uv referencePoint(const IntegerGridMap& map, const VertexFan& fan);
void placeVertex(IntegerGridMap& map, const VertexFan& fan, const Uv& p);

// Sum of v's corner angles in the map, each signed by its triangle's orientation: the
// map's turning around v (2 pi at a regular interior vertex, (4 - n) pi / 2 at a cone of
// index n / 4). It changes by a full turn only when a neighbour passes over v.
double cornerAngleSum(const IntegerGridMap& map, OpenMesh::SmartVertexHandle v);

double cornerSignedArea(const IntegerGridMap& map, OpenMesh::SmartFaceHandle f);  // uv area, > 0 kept
bool faceHasArea(const TriMesh& mesh, OpenMesh::SmartFaceHandle f);               // non-zero 3D area

}  // namespace quadcage
