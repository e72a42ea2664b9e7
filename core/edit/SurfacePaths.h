#pragma once
// Paths and distances along mesh edges for the singularity operations: the shortest
// edge path between two vertices (the spine of a move's corridor), geodesic distances
// from a vertex up to a bound (the centre of a merge), and the corridor of faces
// around a path.
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

// Vertices of a shortest path from a to b over mesh edges (Dijkstra, edge lengths),
// a first and b last; empty when b cannot be reached.
std::vector<int> shortestVertexPath(const TriMesh& mesh, int a, int b);

// Distance along edges from `source` to every vertex within `bound` (infinity beyond).
std::vector<double> edgeDistances(const TriMesh& mesh, int source, double bound);
// ... from the nearest of `sources` (e.g. the vertices of a line).
std::vector<double> edgeDistances(const TriMesh& mesh, const std::vector<int>& sources, double bound);

// Faces within dual (centroid-to-centroid) distance `radius` of the faces around the
// path's vertices, ascending.
std::vector<int> pathCorridor(const TriMesh& mesh, const std::vector<int>& pathVertices, double radius);

// The vertex closest to p (Euclidean; the lowest index on a tie).
int nearestVertex(const TriMesh& mesh, const Vec3& p);

}  // namespace quadcage
