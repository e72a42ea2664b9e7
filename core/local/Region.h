#pragma once
// A region of the triangle mesh for local remeshing (thesis 3.1): the inner faces to
// recompute, the fixed ring of outer faces around them, inner / boundary / outer
// edges, inner / outer half-edges, and local indices for the region's matrices. Every
// special case of the thesis' figure 3.3 is a plain instance of the definition: a
// region touching a mesh boundary, looping around a handle, of higher genus, with
// several components, or covering whole mesh components (then it has no outer faces
// there, and a region of all faces behaves like the global problem).
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage {

enum class RegionRole : char { None, Inner, Outer, Boundary };

struct Region {
  // Global indices, ascending.
  std::vector<int> innerFaces, outerFaces;
  std::vector<int> vertices;                             // V_R: vertices of inner faces
  std::vector<int> innerEdges, boundaryEdges, outerEdges;
  std::vector<int> innerHalfedges, outerHalfedges;       // pointing to a region vertex

  // Roles per global element (None: not in the region). Edges use Boundary too.
  std::vector<RegionRole> faceRole, edgeRole, halfedgeRole;
  std::vector<char> isRegionVertex;

  // Local indices (thesis 3.1.2): idx_T over inner then outer faces, idx_E over inner,
  // boundary then outer edges, idx_HE over inner then outer half-edges; -1 outside.
  std::vector<int> faceIndex, edgeIndex, halfedgeIndex;
  std::vector<int> localFace, localEdge, localHalfedge;  // local -> global

  // Region components: vertices connected through inner and boundary edges.
  int components = 0;
  std::vector<int> vertexComponent;                      // per global vertex, -1 outside
  std::vector<char> componentHasOuterFaces;              // false: a whole mesh component
  bool touchesMeshBoundary = false;                      // an inner face has a mesh-boundary edge
  int eulerCharacteristic = 0;                           // of the inner faces as a surface
  int boundaryLoops = 0;                                 // region-boundary and mesh-boundary loops of it
};

// Throws std::invalid_argument for an empty set or an index outside the mesh.
Region makeRegion(const TriMesh& mesh, const std::vector<int>& innerFaces);

// The inner faces grown by `rings` rings of faces (through shared vertices), for the
// retry of a failed local operation.
std::vector<int> growFaces(const TriMesh& mesh, const std::vector<int>& faces, int rings);

}  // namespace quadcage
