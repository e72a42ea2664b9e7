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

const CageRelaxationResult& relaxQuadExtraction(const TriMesh& mesh, QuadExtractionStage& stage,
                                                const CageRelaxationOptions& options) {
  restoreGridPositions(stage.quads, stage.relaxation);
  stage.relaxation = relaxCage(mesh, stage.quads, extractionKeys(stage.report), stage.report.vertexOnInputBoundary,
                               options);
  return stage.relaxation;
}

IrregularVertexOrigin classifyIrregularVertices(const TriMesh& mesh, const QuadExtractionStage& quads,
                                                const std::vector<int>& singularVertices) {
  std::vector<char> singular(mesh.n_vertices(), 0), repaired(mesh.n_faces(), 0);
  for (int v : singularVertices)
    if (v >= 0 && v < static_cast<int>(mesh.n_vertices())) singular[v] = 1;
  for (int t : quads.report.repairedTriangles)
    if (t >= 0 && t < static_cast<int>(mesh.n_faces())) repaired[t] = 1;
  // Triangles of the element a cage vertex lies on.
  auto nearRepair = [&](extract::GridVertexKind kind, int element) {
    if (kind == extract::GridVertexKind::Face) return repaired[element] != 0;
    if (kind == extract::GridVertexKind::Edge) {
      auto h = OpenMesh::make_smart(mesh.face_handle(static_cast<unsigned>(element / 3)), mesh).halfedge();
      bool any = repaired[element / 3] != 0;
      for (auto g : {h, h.next(), h.prev()})
        if (!g.opp().is_boundary()) any = any || repaired[g.opp().face().idx()] != 0;
      return any;
    }
    for (auto f : OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(element)), mesh).faces())
      if (repaired[f.idx()]) return true;
    return false;
  };
  IrregularVertexOrigin origin;
  const auto& report = quads.report;
  for (auto v : quads.quads.vertices()) {
    if (quads.quads.is_boundary(v) || quads.quads.valence(v) == 4 || v.idx() >= static_cast<int>(report.vertexKind.size()))
      continue;
    const auto kind = report.vertexKind[v.idx()];
    const int element = report.vertexElement[v.idx()];
    if (kind == extract::GridVertexKind::Vertex && singular[element]) ++origin.atSingularities;
    else if (nearRepair(kind, element)) ++origin.nearRepairs;
    else ++origin.elsewhere;
  }
  return origin;
}

}  // namespace quadcage
