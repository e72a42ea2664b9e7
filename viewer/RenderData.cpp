#include "RenderData.h"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace quadcage::viewer {

namespace {

template <class Mesh>
RenderData build(const Mesh& mesh, const std::vector<Vec3>* vertexNormals) {
  RenderData data;
  const size_t nv = mesh.n_vertices();
  data.positions.resize(3 * nv);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  bool any = false;
  for (auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    const size_t i = static_cast<size_t>(vh.idx());
    for (int k = 0; k < 3; ++k) data.positions[3 * i + k] = static_cast<float>(p[k]);
    if (mesh.is_isolated(vh)) continue;  // the box frames what is drawn
    const Eigen::Vector3f q(data.positions[3 * i], data.positions[3 * i + 1], data.positions[3 * i + 2]);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    any = true;
  }
  if (any) {
    data.boxMin = lo;
    data.boxMax = hi;
  }

  std::vector<uint32_t> corners;
  for (auto fh : mesh.faces()) {
    corners.clear();
    for (auto vh : mesh.fv_range(fh)) corners.push_back(static_cast<uint32_t>(vh.idx()));
    for (size_t k = 1; k + 1 < corners.size(); ++k) {
      data.triangles.push_back(corners[0]);
      data.triangles.push_back(corners[k]);
      data.triangles.push_back(corners[k + 1]);
    }
  }
  data.edges.reserve(2 * mesh.n_edges());
  for (auto eh : mesh.edges()) {
    auto heh = mesh.halfedge_handle(eh, 0);
    data.edges.push_back(static_cast<uint32_t>(mesh.from_vertex_handle(heh).idx()));
    data.edges.push_back(static_cast<uint32_t>(mesh.to_vertex_handle(heh).idx()));
  }

  data.normals.assign(3 * nv, 0.0f);
  if (vertexNormals && vertexNormals->size() == nv) {
    for (size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 3; ++k) data.normals[3 * i + k] = static_cast<float>((*vertexNormals)[i][k]);
  } else {
    const auto& P = data.positions;
    for (size_t t = 0; t < data.triangles.size(); t += 3) {
      const uint32_t a = data.triangles[t], b = data.triangles[t + 1], c = data.triangles[t + 2];
      const Eigen::Vector3f pa(P[3 * a], P[3 * a + 1], P[3 * a + 2]);
      const Eigen::Vector3f pb(P[3 * b], P[3 * b + 1], P[3 * b + 2]);
      const Eigen::Vector3f pc(P[3 * c], P[3 * c + 1], P[3 * c + 2]);
      const Eigen::Vector3f n = (pb - pa).cross(pc - pa);  // length = 2 * area
      for (uint32_t v : {a, b, c})
        for (int k = 0; k < 3; ++k) data.normals[3 * v + k] += n[k];
    }
  }
  for (size_t i = 0; i < nv; ++i) {
    float* n = &data.normals[3 * i];
    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0.0f && std::isfinite(len)) {
      n[0] /= len; n[1] /= len; n[2] /= len;
    } else {
      n[0] = 0.0f; n[1] = 0.0f; n[2] = 1.0f;
    }
  }
  return data;
}

}  // namespace

RenderData makeRenderData(const TriMesh& mesh) { return build(mesh, nullptr); }

RenderData makeRenderData(const PolyMesh& mesh, const std::vector<Vec3>* vertexNormals) {
  return build(mesh, vertexNormals);
}

}  // namespace quadcage::viewer
