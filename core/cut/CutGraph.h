#pragma once
// The cut graph (thesis 2.2, 3.3): edges along which the mesh is cut open so that
// each component becomes a topological disk with every singularity on its boundary.
// Disk cuts (from the pruned dual spanning tree) and singularity cuts (Dijkstra paths
// that connect singularities) are told apart, as local remeshing needs.
#include <cstdint>
#include <vector>

#include "field/SurfaceGeometry.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

enum class CutKind : uint8_t { None = 0, Disk = 1, Singularity = 2 };

struct CutGraph {
  std::vector<CutKind> edgeKind;  // per edge
  int diskCutEdges = 0;
  int singularityCutEdges = 0;
  bool isCut(int edge) const { return edgeKind[edge] != CutKind::None; }
  int cutEdges() const { return diskCutEdges + singularityCutEdges; }
};

struct CutGraphOptions {
  int seedFace = -1;  // -1: per component, the face nearest to the component's centroid
};

// singularVertices: vertices that must lie on the cut (or on a mesh boundary).
CutGraph computeCutGraph(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<int>& singularVertices,
                         const CutGraphOptions& options = {});

// Topology of the mesh cut open along the graph, from corner union-find (ALGORITHMS 3.4).
struct CutMeshTopology {
  std::vector<int> cornerInstance;  // per halfedge with a face: the vertex instance of its "to" corner
  std::vector<int> instanceVertex;  // per instance: the mesh vertex
  int instances = 0;
  int64_t eulerCharacteristic = 0;  // of the cut mesh: instances - (E + cut edges) + F
  int components = 0;               // face components after cutting
};
CutMeshTopology cutMeshTopology(const TriMesh& mesh, const CutGraph& cut);

}  // namespace quadcage
