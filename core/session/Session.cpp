#include "session/Session.h"

#include <stdexcept>
#include <string>
#include <utility>

#include "session/BrushPreview.h"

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
  miq.featureEdges = withLineEdges(miq.featureEdges, s.state.constraints);  // the user's hard lines, always
  return miq;
}

std::vector<IndexTarget> standingCancellationTargets(const Session& s) {
  std::vector<IndexTarget> standing;
  for (const IndexTarget& t : s.cancellationTargets) {
    const IndexTarget* stored = findIndexTarget(s.state.constraints.indexTargets, t.vertex);
    if (stored && stored->index4 == 0) standing.push_back(*stored);
  }
  return standing;
}

std::vector<IndexTarget> userIndexTargets(const Session& s) {
  const std::vector<IndexTarget> cancellation = standingCancellationTargets(s);
  std::vector<IndexTarget> user;
  for (const IndexTarget& t : s.state.constraints.indexTargets)
    if (!findIndexTarget(cancellation, t.vertex)) user.push_back(t);
  return user;
}

void sessionMeshLists(const TriMesh& mesh, std::vector<Vec3>& points, std::vector<std::array<int, 3>>& triangles) {
  points.clear();
  triangles.clear();
  for (auto v : mesh.vertices()) points.push_back(mesh.point(v));
  // Each triangle in the order add_face was given it, so that a mesh that was built
  // face by face (as the loaders do) is rebuilt with the same edge and halfedge numbers:
  // add_face makes the face's halfedge start at a fixed position of its vertex list.
  static const int start = [] {
    TriMesh probe;
    auto a = probe.add_vertex(Vec3(0, 0, 0)), b = probe.add_vertex(Vec3(1, 0, 0)), c = probe.add_vertex(Vec3(0, 1, 0));
    auto f = probe.add_face(a, b, c);
    return probe.from_vertex_handle(probe.halfedge_handle(f)).idx();
  }();
  for (auto f : mesh.faces()) {
    auto h = f.halfedge();
    std::array<int, 3> tri;
    tri[start] = h.from().idx();
    tri[(start + 1) % 3] = h.to().idx();
    tri[(start + 2) % 3] = h.next().to().idx();
    triangles.push_back(tri);
  }
}

Session sessionFromStages(std::vector<Vec3> points, std::vector<std::array<int, 3>> triangles, TriMesh mesh,
                          const SessionSettings& settings, const FieldStage& field, const MapStage& map,
                          QuadExtractionStage quads) {
  Session s;
  s.settings = settings;
  s.points = std::move(points);
  s.triangles = std::move(triangles);
  s.mesh = std::move(mesh);
  s.geometry = field.geometry;
  s.state = makeLocalState(field, map);
  if (field.cancellation.applied) {
    // The field was solved with these targets: the caller's win on a common vertex, as in the solve.
    s.cancellationTargets = field.cancellation.plan.zeroTargets;
    s.state.constraints.indexTargets = mergeIndexTargets(s.cancellationTargets, s.state.constraints.indexTargets);
  }
  s.state.nonQuadFaces = quads.report.stats.nonQuads;
  s.state.extractionClean = quads.report.clean();
  s.cage = makeStitchableCage(s.mesh, s.state.map, quads);  // at the grid points
  s.quads = sessionQuads(s, quads);
  return s;
}

Session createSession(const TriMesh& input, const SessionSettings& settings) {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
  sessionMeshLists(input, points, triangles);
  TriMesh mesh = buildSessionMesh(points, triangles);
  FieldStageOptions fieldOptions;
  fieldOptions.constraints.alignToFeatures = true;
  FieldStage field = runFieldStage(mesh, fieldOptions);
  MiqOptions miq;
  miq.targetFaces = settings.targetFaces;
  miq.edgeLength = settings.edgeLength;
  miq.boundaryIsoLines = settings.boundaryIsoLines;
  if (settings.cancelPairs > 0) {
    PairCancellationOptions cancel;
    cancel.distance = settings.cancelPairs;
    cancelCloseSingularPairs(mesh, field, fieldOptions, miq, cancel);
  }
  MapStage map = runMapStage(mesh, field, miq, settings.features);
  QuadExtractionStage quads = runQuadExtraction(mesh, map.miq.map);
  return sessionFromStages(std::move(points), std::move(triangles), std::move(mesh), settings, field, map,
                           std::move(quads));
}

CageRelaxationOptions sessionRelaxationOptions(const SessionSettings& settings, const LocalState& state) {
  CageRelaxationOptions relax;
  relax.enabled = settings.relaxCage;
  // The edges sessionMiqOptions puts on iso-lines.
  if (settings.features) relax.featureEdges = state.constraints.featureEdge;
  relax.featureEdges = withLineEdges(relax.featureEdges, state.constraints);
  return relax;
}

CageRelaxationOptions sessionRelaxationOptions(const Session& s, const LocalState& state) {
  CageRelaxationOptions relax = sessionRelaxationOptions(s.settings, state);
  relax.projector = &s.projector;
  return relax;
}

CageRelaxationOptions sessionRelaxationOptions(const Session& s) { return sessionRelaxationOptions(s, s.state); }

PolyMesh sessionQuads(const Session& s, const StitchableCage& cage) {
  return relaxedCagePolyMesh(s.mesh, cage, sessionRelaxationOptions(s));
}

PolyMesh sessionQuads(const Session& s, QuadExtractionStage& stage) {
  relaxQuadExtraction(s.mesh, stage, sessionRelaxationOptions(s));
  return std::move(stage.quads);
}

const char* toString(EditKind kind) {
  switch (kind) {
    case EditKind::Comb: return "comb";
    case EditKind::Erase: return "erase";
    case EditKind::Reparameterize: return "reparameterize";
    case EditKind::MoveSingularity: return "move-singularity";
    case EditKind::MergeSingularities: return "merge";
    case EditKind::SplitSingularity: return "split";
    case EditKind::DeletePair: return "delete-pair";
    case EditKind::PinSingularities: return "pin";
    case EditKind::UnpinSingularities: return "unpin";
    case EditKind::FeatureLine: return "feature-line";
  }
  return "?";
}

EditKind editKindOf(BrushKind kind) {
  return kind == BrushKind::Erase ? EditKind::Erase : kind == BrushKind::Reparameterize ? EditKind::Reparameterize : EditKind::Comb;
}

EditKind editKindOf(SingularityEditKind kind) {
  switch (kind) {
    case SingularityEditKind::Move: return EditKind::MoveSingularity;
    case SingularityEditKind::Merge: return EditKind::MergeSingularities;
    case SingularityEditKind::Split: return EditKind::SplitSingularity;
    case SingularityEditKind::DeletePair: return EditKind::DeletePair;
    case SingularityEditKind::Pin: return EditKind::PinSingularities;
    case SingularityEditKind::Unpin: return EditKind::UnpinSingularities;
  }
  return EditKind::MoveSingularity;
}

void recordSessionEdit(Session& s, EditKind kind, const LocalState& before, LocalRemeshResult* remesh, bool stitched) {
  SessionEdit edit;
  edit.kind = kind;
  // A local operation changes its inner faces' elements only: diff those (O(region)).
  edit.delta = remesh ? makeStateDelta(s.mesh, before, s.state, remesh->innerFaces) : makeStateDelta(before, s.state);
  if (!remesh) {
    edit.quads = s.quads;
  } else if (stitched) {
    edit.quads = std::move(s.quads);
    applyCagePatch(s.mesh, s.state.map, remesh->cagePatch, s.cage);
    s.quads = sessionQuads(s, s.cage);
  } else {
    edit.quads = std::move(s.quads);
    if (s.stitch) s.cage = makeStitchableCage(s.mesh, s.state.map, remesh->quads);
    s.quads = sessionQuads(s, remesh->quads);
  }
  s.undo.push_back(std::move(edit));
  s.redo.clear();
}

BrushResult applyBrush(Session& s, const std::vector<SurfaceSample>& samples, BrushOptions options) {
  // The same path as a live preview that is committed (BrushPreview.h): one code path,
  // so a committed preview is exactly this.
  return commitBrushPreview(s, previewBrush(s, samples, std::move(options)));
}

SingularityEditResult editSingularities(Session& s, SingularityEditOptions options) {
  options.remesh.param.miq = sessionMiqOptions(s);
  options.remesh.extract = true;
  options.remesh.cage = s.stitch && s.cage.valid() ? &s.cage : nullptr;
  for (const IndexTarget& t : standingCancellationTargets(s)) options.keepOnUnpinAll.push_back(t.vertex);
  const LocalState before = s.state;
  SingularityEditResult r = editSingularities(s.mesh, s.geometry, s.state, options);
  if (!r.remesh.success) return r;
  const bool remeshed = options.kind != SingularityEditKind::Pin && options.kind != SingularityEditKind::Unpin;
  recordSessionEdit(s, editKindOf(options.kind), before, remeshed ? &r.remesh : nullptr, options.remesh.cage != nullptr);
  return r;
}

bool undo(Session& s) {
  if (s.undo.empty()) return false;
  SessionEdit edit = std::move(s.undo.back());
  s.undo.pop_back();
  applyStateDelta(s.state, edit.delta, false);
  std::swap(s.quads, edit.quads);
  s.cage = StitchableCage{};  // rebuilt by the next brush
  s.redo.push_back(std::move(edit));
  return true;
}

bool redo(Session& s) {
  if (s.redo.empty()) return false;
  SessionEdit edit = std::move(s.redo.back());
  s.redo.pop_back();
  applyStateDelta(s.state, edit.delta, true);
  std::swap(s.quads, edit.quads);
  s.cage = StitchableCage{};
  s.undo.push_back(std::move(edit));
  return true;
}

}  // namespace quadcage
