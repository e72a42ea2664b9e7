#pragma once
// A cross field on a triangle mesh: one angle per face (main axis in the face frame),
// one integer period jump per edge (for the edge orientation face(h0) -> face(h1)),
// and what follows from them: the index of every vertex.
#include <vector>

#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

struct CrossField {
  std::vector<double> theta;     // per face
  std::vector<int> periodJump;   // per edge; 0 on boundary edges
};

struct Singularity {
  int vertex;
  int index4;  // 4 * index: +1 -> valence 3, -1 -> valence 5 (interior)
  bool boundary;
};

struct FieldIndices {
  std::vector<int> index4;           // per vertex: 4 * I(v), rounded for boundary vertices
  std::vector<double> boundaryIndex; // per vertex: the exact (real) I_b(v) on boundary vertices, 0 elsewhere
  std::vector<Singularity> singularities;
  double indexSum = 0;               // sum of I over all vertices (real, exact for any field)
};

// Index per vertex (ALGORITHMS.md 1.4-1.5): interior I = I0 - sum_ccw p / 4,
// boundary I_b = (pi - Theta + theta_m - theta_1 - sum kappa - pi/2 sum p) / 2pi.
FieldIndices computeFieldIndices(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field);

// The same at `vertices` only (ascending, distinct): index4 / boundaryIndex are 0
// elsewhere, singularities and indexSum cover those vertices. O(their fans).
FieldIndices computeFieldIndicesAt(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field,
                                   const std::vector<int>& vertices);

// Residual of edge e: theta_g - theta_f - kappa - pi/2 p (f = face(h0), g = face(h1)).
double matchingResidual(const SurfaceGeometry& geometry, const CrossField& field, int edge, const TriMesh& mesh);

// Smoothness energy sum_e w_e (theta_f + kappa + pi/2 p - theta_g)^2, w_e = 1.
double fieldEnergy(const TriMesh& mesh, const SurfaceGeometry& geometry, const CrossField& field);

// p = round((theta_g - theta_f - kappa) / (pi/2)) on every interior edge.
void principalMatching(const TriMesh& mesh, const SurfaceGeometry& geometry, CrossField& field);

// Quad-mesh valence of an interior singularity of 4*index i4: 4 - i4.
inline int valenceOfIndex4(int index4) { return 4 - index4; }

}  // namespace quadcage
