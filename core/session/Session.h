#pragma once
// An editing session (issue 7): the triangle mesh, its constraints, field, cut graph
// and map (LocalState), the quad mesh extracted from the map, and an undo / redo stack
// of brush operations. The mesh is kept as the vertex / triangle lists it was built
// from, so that a loaded session rebuilds the same OpenMesh indices (edges and
// halfedges are numbered by the order of add_face) that the state refers to.
#include <array>
#include <string>
#include <vector>

#include "bake/SharedSurfaceProjector.h"
#include "comb/CombTool.h"
#include "edit/SingularityEdit.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"
#include "session/StitchableCage.h"
#include "session/StateDelta.h"

namespace quadcage {

struct SessionSettings {
  int targetFaces = 2000;       // the global map's scale, when edgeLength <= 0
  double edgeLength = 0;
  bool features = false;        // feature edges on iso-lines
  // The quad mesh's near-degenerate quads relaxed (session/CageRelaxation.h); the cage
  // that stitching works on keeps the grid points. Not saved: a loaded session relaxes.
  bool relaxCage = true;
  bool boundaryIsoLines = true;
  // Opposite singular pairs closer than this many target edge lengths are cancelled in
  // the global field before the map (field/PairCancellation.h); 0: off (remesh --cancel-pairs).
  double cancelPairs = defaultPairCancellationDistance;
};

// What an entry of the undo stack did (for the history display and replay logs).
enum class EditKind { Comb, Erase, Reparameterize, MoveSingularity, MergeSingularities, SplitSingularity,
                      DeletePair, PinSingularities, UnpinSingularities, FeatureLine };
const char* toString(EditKind kind);
EditKind editKindOf(BrushKind kind);
EditKind editKindOf(SingularityEditKind kind);

struct SessionEdit {
  EditKind kind = EditKind::Comb;
  StateDelta delta;
  PolyMesh quads;  // the quad mesh of the other side (before on the undo stack, after on redo)
};

struct Session {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> triangles;
  TriMesh mesh;                 // built from points / triangles
  SurfaceGeometry geometry;     // of mesh
  SessionSettings settings;
  // The zero index targets the pair cancellation put (sorted by vertex; empty when off
  // or nothing was cancelled). They are also in state.constraints.indexTargets, so every
  // local operation keeps the pairs cancelled, until an operation replaces one there.
  // They are not the user's: pin counts and unpin-all leave them (userIndexTargets).
  std::vector<IndexTarget> cancellationTargets;
  LocalState state;
  PolyMesh quads;
  // quads with what local re-extraction stitches into (not saved; rebuilt by the next
  // global extraction when missing: after loading, undo or redo).
  StitchableCage cage;
  bool stitch = true;           // false: every brush extracts globally
  // Closest points on mesh, built when first needed (cage relaxation, stroke projection;
  // not saved). Copies of the session share it.
  SharedSurfaceProjector projector;
  std::vector<SessionEdit> undo, redo;  // back() is the next to undo / redo
};

// The mesh of the lists, built in triangle order. Throws std::invalid_argument for an
// index out of range or a triangle OpenMesh refuses (non-manifold).
TriMesh buildSessionMesh(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& triangles);

// The vertex / triangle lists of a mesh; for a mesh built face by face, building them
// again gives the same numbering of edges and halfedges.
void sessionMeshLists(const TriMesh& mesh, std::vector<Vec3>& points, std::vector<std::array<int, 3>>& triangles);

// Global pipeline (field stage with feature alignment, as `quadcage remesh`, the pair
// cancellation of settings.cancelPairs, map stage, extraction) on a copy of `mesh`
// rebuilt from its lists.
Session createSession(const TriMesh& mesh, const SessionSettings& settings);

// A session from pipeline results computed elsewhere (quadcage remesh): `mesh` must be
// buildSessionMesh(points, triangles) and the stages computed on it. An applied pair
// cancellation of the field stage (field.cancellation) gives cancellationTargets.
Session sessionFromStages(std::vector<Vec3> points, std::vector<std::array<int, 3>> triangles, TriMesh mesh,
                          const SessionSettings& settings, const FieldStage& field, const MapStage& map,
                          QuadExtractionStage quads);

// The global map's options for local operations.
MiqOptions sessionMiqOptions(const Session& session);

// The stored index targets that are the pair cancellation's (a cancellation target
// whose vertex still has target 0; an operation that set another index there made it
// the user's), and the others: the user's pins and operation targets. Both sorted by
// vertex; together they are state.constraints.indexTargets.
std::vector<IndexTarget> standingCancellationTargets(const Session& session);
std::vector<IndexTarget> userIndexTargets(const Session& session);

// Applies a brush; on success the change goes on the undo stack (redo is cleared) and
// the quad mesh is replaced. `options.remesh.param.miq` is set from the session.
BrushResult applyBrush(Session& session, const std::vector<SurfaceSample>& samples, BrushOptions options);

// Applies a singularity operation (edit/SingularityEdit.h), recorded as applyBrush does.
// Throws std::invalid_argument as editSingularities.
SingularityEditResult editSingularities(Session& session, SingularityEditOptions options);

// Puts one successful operation on the undo stack (redo is cleared): `before` is the
// state before it (session.state is the state after); `remesh`, when given, brings the
// new quad mesh: its cage patch stitched into session.cage when `stitched` (the
// operation ran with options.remesh.cage = &session.cage), else its global extraction
// (nullptr: the quad mesh did not change). For every operation that changes
// session.state (brushes, singularity operations, feature lines).
void recordSessionEdit(Session& session, EditKind kind, const LocalState& before, LocalRemeshResult* remesh,
                       bool stitched);

// The relaxation of the session's quad mesh: vertices on the map's iso-line edges
// (sharp features with settings.features, the user's feature lines) slide along them.
// The overloads with a session reuse its closest-point search (session.projector).
CageRelaxationOptions sessionRelaxationOptions(const SessionSettings& settings, const LocalState& state);
CageRelaxationOptions sessionRelaxationOptions(const Session& session, const LocalState& state);
CageRelaxationOptions sessionRelaxationOptions(const Session& session);
// The session's quad mesh of a cage or of a global extraction (the stage is relaxed in
// place and its mesh moved out): every path that sets session.quads goes through these,
// so a stitched cage and the global extraction of the same map relax alike.
PolyMesh sessionQuads(const Session& session, const StitchableCage& cage);
PolyMesh sessionQuads(const Session& session, QuadExtractionStage& stage);

bool undo(Session& session);  // false: nothing to undo
bool redo(Session& session);

}  // namespace quadcage
