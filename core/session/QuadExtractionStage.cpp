#include "session/QuadExtractionStage.h"

namespace quadcage {

namespace {
// Triangle f as the extractor gets it: corner k at from(k-th halfedge from f's halfedge).
void appendTriangle(const TriMesh& mesh, const IntegerGridMap& map, OpenMesh::SmartFaceHandle f,
                    const std::vector<int>* vertexIndex, extract::ExtractionInput& input) {
  auto h = f.halfedge();
  std::array<int, 3> tri;
  std::array<std::array<double, 2>, 3> uv;
  for (int k = 0; k < 3; ++k, h = h.next()) {
    tri[k] = vertexIndex ? (*vertexIndex)[h.from().idx()] : h.from().idx();
    const Uv& c = map.cornerUv[h.prev().idx()];  // corner at from(h) = to(prev(h))
    uv[k] = {c[0], c[1]};
  }
  input.triangles.push_back(tri);
  input.cornerUv.push_back(uv);
}
}  // namespace

extract::ExtractionInput makeExtractionInput(const TriMesh& mesh, const IntegerGridMap& map) {
  extract::ExtractionInput input;
  input.positions.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    input.positions.push_back({p[0], p[1], p[2]});
  }
  input.triangles.reserve(mesh.n_faces());
  input.cornerUv.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) appendTriangle(mesh, map, f, nullptr, input);
  return input;
}

extract::ExtractionInput makePatchExtractionInput(const TriMesh& mesh, const IntegerGridMap& map,
                                                  const std::vector<int>& faces, std::vector<int>& patchVertices,
                                                  std::vector<int>& vertexIndex) {
  extract::ExtractionInput input;
  patchVertices.clear();
  if (vertexIndex.size() != mesh.n_vertices()) vertexIndex.assign(mesh.n_vertices(), -1);
  for (int f : faces)
    for (auto v : OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh).vertices())
      if (vertexIndex[v.idx()] < 0) {
        vertexIndex[v.idx()] = static_cast<int>(patchVertices.size());
        patchVertices.push_back(v.idx());
        const Vec3& p = mesh.point(v);
        input.positions.push_back({p[0], p[1], p[2]});
      }
  input.triangles.reserve(faces.size());
  input.cornerUv.reserve(faces.size());
  for (int f : faces) appendTriangle(mesh, map, OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(f)), mesh),
                                     &vertexIndex, input);
  for (int v : patchVertices) vertexIndex[v] = -1;  // left all -1 for the next call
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
