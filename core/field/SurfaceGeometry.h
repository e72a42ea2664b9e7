#pragma once
// Per-face frames, per-edge transport angles and per-vertex angle sums: the discrete
// connection every cross-field computation is written in (ALGORITHMS.md section 1).
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

struct FaceFrame {
  Vec3 origin;      // p0 of the face
  Vec3 e1, e2, n;   // e1 = unit(p1 - p0), n = unit normal, e2 = n x e1
  double area = 0;
};

struct SurfaceGeometry {
  std::vector<FaceFrame> frames;     // per face
  std::vector<double> kappa;         // per edge: transport face(h0) -> face(h1); 0 on boundary edges
  std::vector<double> angleSum;      // per vertex: sum of corner angles
  std::vector<char> boundaryVertex;  // per vertex
  std::vector<int> baseIndex4;       // per interior vertex: 4 * I0(v) (an integer multiple of 4); 0 on boundary
  std::vector<double> edgeLength;    // per edge
  std::vector<double> dualLength;    // per interior edge: distance between the two face centroids
  double meanEdgeLength = 0;
  double maxBaseIndexError = 0;      // largest |I0 - round(I0)|: must be round-off only
};

SurfaceGeometry computeSurfaceGeometry(const TriMesh& mesh);

// Angle of a 3D vector projected into face f's frame.
double angleInFace(const FaceFrame& frame, const Vec3& direction);
// Unit tangent direction of angle theta in face f.
Vec3 directionInFace(const FaceFrame& frame, double theta);

double wrapAngle(double angle);  // to (-pi, pi]

// Rounds to a fixed grid (2^-32 rad for angles). The field problem's data are snapped
// so that a rigidly moved copy of a mesh, whose coordinates differ only by round-off,
// gives a bit-identical problem, hence the same greedy rounding path.
double snapAngle(double angle);
double snapToGrid(double value, double cell);

// +1 if halfedge h is halfedge 1 of its edge (so face(h) is the "to" face of the
// edge's stored orientation face(h0) -> face(h1)), -1 otherwise. Quantities stored
// per edge for the orientation h0 -> h1 are read across h (from face(opposite h) to
// face(h)) as sign * value.
inline int acrossSign(OpenMesh::SmartHalfedgeHandle h) { return (h.idx() & 1) ? 1 : -1; }

// Outgoing halfedges of v in counter-clockwise order (seen from the normal side),
// starting, for a boundary vertex, at the outgoing boundary-adjacent one whose face
// holds the boundary edge (v, a).
std::vector<OpenMesh::SmartHalfedgeHandle> outgoingCcw(const TriMesh& mesh, OpenMesh::SmartVertexHandle v);

}  // namespace quadcage
