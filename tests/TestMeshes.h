#pragma once
// Small meshes made in code for tests with known answers.
#include "mesh/MeshTypes.h"

namespace quadcage::test {

// n x n squares of side `size` / n in the z = 0 plane, each split into two triangles.
TriMesh makeGridPatch(int n, double size = 1.0);
// Torus of revolution around z: major radius R, minor radius r, nu x nv quads split in two.
TriMesh makeTorus(double R, double r, int nu, int nv);
// The surface of the cube [-1,1]^3, n x n quads per side split in two; projected to the
// unit sphere when `sphere`.
TriMesh makeCubeSurface(int n, bool sphere);
// Rigid motion of every vertex: rotation about axis (unit) by angle, then translation.
void applyRigidMotion(TriMesh& mesh, const Vec3& axis, double angle, const Vec3& translation);

}  // namespace quadcage::test
