#pragma once
// What the GPU needs to draw a mesh, flattened into arrays: one position and normal
// per mesh vertex, triangles for the fill (polygons fanned), and the mesh's real edges
// for the wireframe (for a polygon mesh the polygon edges, never the fan diagonals).
// This is a copy for drawing only; the geometry itself comes from core.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

struct RenderData {
  std::vector<float> positions;       // xyz per vertex
  std::vector<float> normals;         // xyz per vertex (unit)
  std::vector<uint32_t> triangles;    // 3 indices per triangle
  std::vector<uint32_t> edges;        // 2 indices per mesh edge
  Eigen::Vector3f boxMin = Eigen::Vector3f::Zero();
  Eigen::Vector3f boxMax = Eigen::Vector3f::Zero();

  size_t vertexCount() const { return positions.size() / 3; }
  size_t triangleCount() const { return triangles.size() / 3; }
  size_t edgeCount() const { return edges.size() / 2; }
};

// Vertex normals are area-weighted averages of the fan triangles' normals, unless
// vertexNormals (one per mesh vertex, e.g. core's limit normals) is given.
RenderData makeRenderData(const TriMesh& mesh);
RenderData makeRenderData(const PolyMesh& mesh, const std::vector<Vec3>* vertexNormals = nullptr);

}  // namespace quadcage::viewer
