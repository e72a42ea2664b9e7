#include "session/QuadExtractionStage.h"

namespace quadcage {

extract::ExtractionInput makeExtractionInput(const TriMesh& mesh, const IntegerGridMap& map) {
  extract::ExtractionInput input;
  input.positions.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    input.positions.push_back({p[0], p[1], p[2]});
  }
  input.triangles.reserve(mesh.n_faces());
  input.cornerUv.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    auto h = f.halfedge();
    std::array<int, 3> tri;
    std::array<std::array<double, 2>, 3> uv;
    for (int k = 0; k < 3; ++k, h = h.next()) {
      tri[k] = h.from().idx();
      const Uv& c = map.cornerUv[h.prev().idx()];  // corner at from(h) = to(prev(h))
      uv[k] = {c[0], c[1]};
    }
    input.triangles.push_back(tri);
    input.cornerUv.push_back(uv);
  }
  return input;
}

QuadExtractionStage runQuadExtraction(const TriMesh& mesh, const IntegerGridMap& map,
                                      const extract::ExtractionOptions& options) {
  QuadExtractionStage stage;
  stage.report = extract::extractQuads(makeExtractionInput(mesh, map), options);
  std::vector<PolyMesh::VertexHandle> handles;
  handles.reserve(stage.report.positions.size());
  for (const auto& p : stage.report.positions) handles.push_back(stage.quads.add_vertex(Vec3(p[0], p[1], p[2])));
  std::vector<PolyMesh::VertexHandle> corners;
  for (const auto& face : stage.report.faces) {
    corners.clear();
    for (int v : face) corners.push_back(handles[v]);
    stage.quads.add_face(corners);  // the extractor built the same faces manifold already
  }
  stage.report.positions.clear();
  stage.report.faces.clear();
  return stage;
}

}  // namespace quadcage
