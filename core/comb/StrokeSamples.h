#pragma once
// A comb stroke as the thesis (3.5) stores it: a sequence of surface samples, each a
// face and barycentric coordinates in it. The viewer makes them from screen samples
// (Bresenham in between, ray casting); the CLI from world-space points near the
// surface, each projected to its closest surface point.
#include <array>
#include <vector>

#include "bake/SurfaceProjector.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

struct SurfaceSample {
  int face = -1;
  std::array<double, 3> bary{1, 0, 0};  // weights of the face frame's p0, p1, p2
};

// The point of a sample (the barycentric combination of its face's corners).
Vec3 samplePoint(const TriMesh& mesh, const SurfaceSample& sample);

// Barycentric coordinates of p (assumed on or near face f) in the face frame's order
// (p0 = from(halfedge(f)), p1, p2), clamped to the triangle.
SurfaceSample sampleInFace(const TriMesh& mesh, int face, const Vec3& p);

// Each point projected to the closest surface point (CGAL AABB tree of
// SurfaceProjector). Consecutive samples that land on the same point are merged (the
// thesis keeps consecutive samples distinct). Throws std::invalid_argument for a
// non-finite point or a mesh without area.
std::vector<SurfaceSample> projectStroke(const TriMesh& mesh, const SurfaceProjector& projector,
                                         const std::vector<Vec3>& points);

}  // namespace quadcage
