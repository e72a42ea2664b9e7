#pragma once
// An integer-grid map: a uv per face corner of the uncut mesh. Corner of halfedge h =
// the corner at to(h) in face(h) (OpenMesh's halfedge texcoord convention). Across a
// cut edge the two sides differ by a grid automorphism (quarter turn + integer shift).
#include <array>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

using Uv = std::array<double, 2>;

struct IntegerGridMap {
  std::vector<Uv> cornerUv;  // per halfedge; unused on boundary halfedges
  double scale = 1.0;        // grid units per mesh unit (1 / target edge length)
};

// Corner uv of vertex `v` in face `f` (the halfedge of f that points to v).
Uv cornerUvOf(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::FaceHandle f, OpenMesh::VertexHandle v);

// The three corner uvs of f in the order of the face frame (p0 = from(halfedge(f)), p1, p2).
std::array<Uv, 3> faceUvs(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::FaceHandle f);

// Signed area of face f in uv space (> 0: orientation kept).
double uvSignedArea(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::FaceHandle f);

}  // namespace quadcage
