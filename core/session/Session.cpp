#include "session/Session.h"

#include <stdexcept>
#include <string>

#include "session/QuadExtractionStage.h"

namespace quadcage {

TriMesh buildSessionMesh(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles) {
  TriMesh mesh;
  for (const Vec3& p : points) mesh.add_vertex(p);
  const int n = static_cast<int>(points.size());
  for (size_t t = 0; t < triangles.size(); ++t) {
    const auto& tri = triangles[t];
    for (int v : tri)
      if (v < 0 || v >= n) throw std::invalid_argument("triangle " + std::to_string(t) + " has a vertex index out of range");
    auto f = mesh.add_face(mesh.vertex_handle(tri[0]), mesh.vertex_handle(tri[1]), mesh.vertex_handle(tri[2]));
    if (!f.is_valid()) throw std::invalid_argument("triangle " + std::to_string(t) + " is not manifold");
  }
  return mesh;
}

MiqOptions sessionMiqOptions(const Session& s) {
  MiqOptions miq;
  miq.targetFaces = s.settings.targetFaces;
  miq.edgeLength = s.settings.edgeLength;
  miq.boundaryIsoLines = s.settings.boundaryIsoLines;
  if (s.settings.features) miq.featureEdges = s.state.constraints.featureEdge;
  return miq;
}

Session createSession(const TriMesh& input, const SessionSettings& settings) {
  Session s;
  s.settings = settings;
  for (auto v : input.vertices()) s.points.push_back(input.point(v));
  for (auto f : input.faces()) {
    auto h = f.halfedge();
    s.triangles.push_back({h.from().idx(), h.to().idx(), h.next().to().idx()});
  }
  s.mesh = buildSessionMesh(s.points, s.triangles);
  FieldStageOptions fieldOptions;
  fieldOptions.constraints.alignToFeatures = true;
  FieldStage field = runFieldStage(s.mesh, fieldOptions);
  MiqOptions miq;
  miq.targetFaces = settings.targetFaces;
  miq.edgeLength = settings.edgeLength;
  miq.boundaryIsoLines = settings.boundaryIsoLines;
  MapStage map = runMapStage(s.mesh, field, miq, settings.features);
  s.geometry = std::move(field.geometry);
  s.state = makeLocalState(field, map);
  QuadExtractionStage quads = runQuadExtraction(s.mesh, s.state.map);
  s.state.nonQuadFaces = quads.report.stats.nonQuads;
  s.state.extractionClean = quads.report.clean();
  s.quads = std::move(quads.quads);
  return s;
}

BrushResult applyBrush(Session& s, const std::vector<SurfaceSample>& samples, BrushOptions options) {
  options.remesh.param.miq = sessionMiqOptions(s);
  options.remesh.extract = true;  // the session's quad mesh follows every operation
  const LocalState before = s.state;
  BrushResult r = applyBrush(s.mesh, s.geometry, s.state, samples, options);
  if (!r.remesh.success) return r;
  SessionEdit edit;
  edit.kind = options.kind;
  edit.delta = makeStateDelta(before, s.state);
  edit.quads = std::move(s.quads);
  s.quads = std::move(r.remesh.quads.quads);
  s.undo.push_back(std::move(edit));
  s.redo.clear();
  return r;
}

bool undo(Session& s) {
  if (s.undo.empty()) return false;
  SessionEdit edit = std::move(s.undo.back());
  s.undo.pop_back();
  applyStateDelta(s.state, edit.delta, false);
  std::swap(s.quads, edit.quads);
  s.redo.push_back(std::move(edit));
  return true;
}

bool redo(Session& s) {
  if (s.redo.empty()) return false;
  SessionEdit edit = std::move(s.redo.back());
  s.redo.pop_back();
  applyStateDelta(s.state, edit.delta, true);
  std::swap(s.quads, edit.quads);
  s.undo.push_back(std::move(edit));
  return true;
}

}  // namespace quadcage
