// The editing session: undo / redo of brush operations from stored deltas (undo after
// N strokes is the initial state bit for bit, redo the final one), and the session
// file: save -> load -> save is byte-identical, a loaded session edits exactly as the
// saved one, and a truncated, corrupted, foreign or other-version file is refused with
// a message naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>

#include "TestPaths.h"
#include "io/InputFileError.h"
#include "mesh/MeshIO.h"
#include "session/BrushPreview.h"
#include "session/SessionFile.h"

using namespace quadcage;

namespace {

std::vector<SurfaceSample> strokeAt(const Session& s, int vertex, double turn, double length) {
  const double h = 1.0 / s.state.map.scale;
  auto v = OpenMesh::make_smart(s.mesh.vertex_handle(vertex), s.mesh);
  Vec3 n(0, 0, 0);
  for (auto f : v.faces()) n += s.geometry.frames[f.idx()].n;
  n.normalize();
  Vec3 a = s.mesh.point(v.outgoing_halfedges().begin()->to()) - s.mesh.point(v);
  a = (a - dot(a, n) * n).normalized();
  Vec3 t = std::cos(turn) * a + std::sin(turn) * cross(n, a);
  std::vector<Vec3> points;
  const int m = static_cast<int>(std::ceil(4 * length / h));
  for (int j = 0; j <= m; ++j) points.push_back(s.mesh.point(v) + t * (length * j / m));
  SurfaceProjector projector(s.mesh);
  return projectStroke(s.mesh, projector, points);
}

bool sameQuads(const PolyMesh& a, const PolyMesh& b) {
  if (a.n_vertices() != b.n_vertices() || a.n_faces() != b.n_faces()) return false;
  for (auto v : a.vertices())
    if (std::memcmp(&a.point(v), &b.point(b.vertex_handle(v.idx())), sizeof(Vec3)) != 0) return false;
  for (auto f : a.faces()) {
    std::vector<int> fa, fb;
    for (auto v : f.vertices()) fa.push_back(v.idx());
    for (auto v : OpenMesh::make_smart(b.face_handle(f.idx()), b).vertices()) fb.push_back(v.idx());
    if (fa != fb) return false;
  }
  return true;
}

Session spotSession() {
  SessionSettings settings;
  settings.targetFaces = 2500;
  return createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
}

void expectRefused(const std::string& path, const std::string& bytes, const std::string& why) {
  quadcage::test::writeFile(path, bytes);
  try {
    loadSession(path);
    ADD_FAILURE() << why << ": loaded";
  } catch (const InputFileError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), path);
  }
}

}  // namespace

TEST(Session, UndoAfterStrokesRestoresTheInitialStateRedoReapplies) {
  Session s = spotSession();
  ASSERT_TRUE(s.state.extractionClean);
  const LocalState initial = s.state;
  const PolyMesh initialQuads = s.quads;
  const int n = static_cast<int>(s.mesh.n_vertices());
  const double h = 1.0 / s.state.map.scale;
  std::vector<std::vector<SurfaceSample>> strokes = {strokeAt(s, n / 2, 0.5, 6 * h), strokeAt(s, n / 5, 0.3, 5 * h),
                                                     strokeAt(s, n / 2, 1.2, 4 * h)};
  std::vector<LocalState> after;
  for (const auto& stroke : strokes) {
    BrushResult r = applyBrush(s, stroke, {});
    ASSERT_TRUE(r.remesh.success) << r.remesh.message;
    after.push_back(s.state);
  }
  EXPECT_EQ(s.undo.size(), 3u);
  const PolyMesh finalQuads = s.quads;
  // The stack holds what changed, not copies of the state.
  for (const SessionEdit& e : s.undo) EXPECT_LT(e.delta.where.halfedges.size(), s.mesh.n_halfedges() / 2);
  for (int i = 2; i >= 0; --i) {
    EXPECT_TRUE(identicalStates(s.state, after[i])) << "before undo " << i;
    ASSERT_TRUE(undo(s));
  }
  EXPECT_FALSE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, initial));
  EXPECT_TRUE(sameQuads(s.quads, initialQuads));
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(redo(s));
    EXPECT_TRUE(identicalStates(s.state, after[i])) << "redo " << i;
  }
  EXPECT_FALSE(redo(s));
  EXPECT_TRUE(sameQuads(s.quads, finalQuads));
  // A new operation after an undo drops the redo branch.
  ASSERT_TRUE(undo(s));
  BrushOptions re;
  re.kind = BrushKind::Reparameterize;
  re.radius = 3 * h;
  ASSERT_TRUE(applyBrush(s, strokes[0], re).remesh.success);
  EXPECT_TRUE(s.redo.empty());
  // A rolled-back operation records nothing.
  BrushOptions failing;
  failing.remesh.seamlessTolerance = -1;
  failing.remesh.maxGrowRounds = 0;
  const LocalState beforeFailure = s.state;
  BrushResult r = applyBrush(s, strokes[1], failing);
  EXPECT_TRUE(r.remesh.rolledBack);
  EXPECT_EQ(s.undo.size(), 3u);
  EXPECT_TRUE(identicalStates(s.state, beforeFailure));
}

// Live update (viewer): previews of a growing stroke leave the session untouched bit for
// bit; committing the last one is exactly applyBrush of the same samples (state, quad
// mesh, one undo entry that restores the state before).
TEST(Session, BrushPreviewLeavesTheSessionAndItsCommitEqualsApplyBrush) {
  Session live = spotSession();
  Session direct = spotSession();
  ASSERT_TRUE(identicalStates(live.state, direct.state));
  const LocalState initial = live.state;
  const PolyMesh initialQuads = live.quads;
  const double h = 1.0 / live.state.map.scale;
  const std::vector<SurfaceSample> stroke = strokeAt(live, static_cast<int>(live.mesh.n_vertices() / 2), 0.5, 6 * h);
  ASSERT_GE(stroke.size(), 8u);
  BrushPreview last;
  for (size_t n : {stroke.size() / 2, stroke.size()}) {
    last = previewBrush(live, std::vector<SurfaceSample>(stroke.begin(), stroke.begin() + std::ptrdiff_t(n)), {});
    ASSERT_TRUE(last.result.remesh.success) << last.result.remesh.message;
    EXPECT_TRUE(identicalStates(live.state, initial));
    EXPECT_TRUE(sameQuads(live.quads, initialQuads));
    EXPECT_TRUE(live.undo.empty());
  }
  const std::optional<PolyMesh> previewed = previewQuads(live, last);
  ASSERT_TRUE(previewed.has_value());
  const BrushResult committed = commitBrushPreview(live, std::move(last));
  const BrushResult applied = applyBrush(direct, stroke, {});
  ASSERT_TRUE(committed.remesh.success);
  ASSERT_TRUE(applied.remesh.success);
  EXPECT_EQ(committed.remesh.regionFaces, applied.remesh.regionFaces);
  EXPECT_TRUE(identicalStates(live.state, direct.state));
  EXPECT_TRUE(sameQuads(live.quads, direct.quads));
  EXPECT_TRUE(sameQuads(live.quads, *previewed));
  ASSERT_EQ(live.undo.size(), 1u);
  ASSERT_TRUE(undo(live));
  EXPECT_TRUE(identicalStates(live.state, initial));
  EXPECT_TRUE(sameQuads(live.quads, initialQuads));
}

// Live update cancel (viewer): a preview cancelled at any of its checks (before every
// attempt and between the stages of each) gives no result and leaves the session
// byte-identical; committing it changes nothing.
TEST(Session, CancelledBrushPreviewGivesNoResultAndLeavesTheSession) {
  Session s = spotSession();
  const std::string bytes = serializeSession(s);
  const double h = 1.0 / s.state.map.scale;
  const std::vector<SurfaceSample> stroke = strokeAt(s, static_cast<int>(s.mesh.n_vertices() / 2), 0.5, 6 * h);
  int checks = 0;
  const BrushPreview full = previewBrush(s, stroke, {}, [&] {
    ++checks;
    return false;
  });
  ASSERT_TRUE(full.result.remesh.success) << full.result.remesh.message;
  EXPECT_FALSE(full.cancelled);
  // Before the brush, before the attempt, after field, cut and map, before the
  // extraction and before the result is kept.
  ASSERT_GE(checks, 7);
  for (int at = 1; at <= checks; ++at) {
    int calls = 0;
    BrushPreview p = previewBrush(s, stroke, {}, [&] { return ++calls >= at; });
    const std::string what = "cancelled at check " + std::to_string(at);
    EXPECT_EQ(calls, at) << what << ": the preview went on after the cancel";
    EXPECT_TRUE(p.cancelled) << what;
    EXPECT_TRUE(p.result.remesh.cancelled) << what;
    EXPECT_FALSE(p.result.remesh.success) << what;
    EXPECT_FALSE(p.result.remesh.rolledBack) << what;
    EXPECT_TRUE(p.result.remesh.cagePatch.newFaces.empty()) << what;
    EXPECT_EQ(p.result.remesh.quads.quads.n_faces(), 0u) << what;
    EXPECT_FALSE(previewQuads(s, p).has_value()) << what;
    commitBrushPreview(s, std::move(p));
    EXPECT_TRUE(s.undo.empty()) << what;
    EXPECT_EQ(serializeSession(s), bytes) << what << ": the session changed";
  }
  // The same session then brushes as before.
  const BrushResult applied = applyBrush(s, stroke, {});
  ASSERT_TRUE(applied.remesh.success);
  EXPECT_TRUE(identicalStates(s.state, full.state));
}

TEST(SessionFile, SaveLoadSaveIsByteIdenticalAndEditsTheSame) {
  Session s = spotSession();
  const double h = 1.0 / s.state.map.scale;
  ASSERT_TRUE(applyBrush(s, strokeAt(s, static_cast<int>(s.mesh.n_vertices() / 2), 0.5, 6 * h), {}).remesh.success);
  const std::string dir = quadcage::test::scratchDir("SessionFile");
  const std::string a = dir + "/a.qcs", b = dir + "/b.qcs";
  saveSession(s, a);
  Session loaded = loadSession(a);
  EXPECT_TRUE(identicalStates(loaded.state, s.state));
  EXPECT_TRUE(sameQuads(loaded.quads, s.quads));
  EXPECT_EQ(loaded.mesh.n_halfedges(), s.mesh.n_halfedges());
  EXPECT_TRUE(loaded.undo.empty());
  saveSession(loaded, b);
  EXPECT_EQ(quadcage::test::readFile(a), quadcage::test::readFile(b));
  // The rebuilt mesh numbers edges as the saved one did: the same stroke gives the same state.
  auto stroke = strokeAt(s, static_cast<int>(s.mesh.n_vertices() / 5), 0.3, 5 * h);
  BrushResult r1 = applyBrush(s, stroke, {});
  BrushResult r2 = applyBrush(loaded, stroke, {});
  ASSERT_TRUE(r1.remesh.success) << r1.remesh.message;
  ASSERT_TRUE(r2.remesh.success);
  EXPECT_TRUE(identicalStates(loaded.state, s.state));
}

TEST(SessionFile, DamagedForeignAndOtherVersionFilesAreRefused) {
  Session s = spotSession();
  const std::string dir = quadcage::test::scratchDir("SessionFileBad");
  const std::string good = serializeSession(s), path = dir + "/bad.qcs";
  expectRefused(path, good.substr(0, good.size() / 2), "truncated");
  expectRefused(path, good.substr(0, 12), "truncated");
  expectRefused(path, good.substr(0, 5), "not a quadcage session");
  expectRefused(path, "v 0 0 0\nf 1 2 3\n", "not a quadcage session");
  expectRefused(path, "", "not a quadcage session");
  std::string flipped = good;
  flipped[good.size() / 3] ^= 0x10;
  expectRefused(path, flipped, "checksum");
  expectRefused(path, good + "x", "bytes after the payload");
  std::string version = good;
  version[8] = 7;  // the u32 version after the magic
  expectRefused(path, version, "version 7");
  try {
    loadSession(dir + "/missing.qcs");
    ADD_FAILURE() << "missing file loaded";
  } catch (const InputFileError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.qcs"), std::string::npos);
  }
  // Every truncation length and a corrupted payload with a matching checksum (a
  // consistent lie the counts must catch) fail cleanly, never crash.
  for (size_t n = 0; n < good.size(); n += good.size() / 97 + 1) {
    EXPECT_THROW(deserializeSession(good.substr(0, n), "t"), InputFileError) << n;
  }
  auto withHash = [](std::string bytes) {  // FNV-1a of the payload, as the writer does
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 28; i < bytes.size(); ++i) h = (h ^ static_cast<unsigned char>(bytes[i])) * 1099511628211ull;
    std::memcpy(&bytes[20], &h, 8);
    return bytes;
  };
  EXPECT_NO_THROW(deserializeSession(withHash(good), "t"));
  std::string lie = good;
  const uint64_t huge = uint64_t(1) << 60;
  std::memcpy(&lie[28 + 14], &huge, 8);  // the vertex count after the settings
  expectRefused(path, withHash(lie), "exceeds the file");
  lie = good;
  const int32_t badIndex = 1 << 30;
  std::memcpy(&lie[28 + 14 + 8 + 24 * s.points.size() + 8], &badIndex, 4);  // the first triangle's first vertex
  expectRefused(path, withHash(lie), "out of range");
}

// Pair cancellation (field/PairCancellation.h) in a session: the zero targets are kept
// (in the constraints, so local operations keep the pairs cancelled, and as the
// session's own list), the file stores them with the distance, save -> load -> save is
// byte-identical, the loaded session has the same singularities and edits the same.
TEST(SessionFile, PairCancellationTargetsRoundTrip) {
  SessionSettings settings;
  settings.targetFaces = 2500;
  settings.cancelPairs = 3;
  const TriMesh mesh = loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh;
  Session s = createSession(mesh, settings);
  const Session plain = spotSession();
  ASSERT_FALSE(s.cancellationTargets.empty()) << "spot at 2500 quads has opposite pairs closer than 3 h";
  EXPECT_LT(s.state.singularVertices.size(), plain.state.singularVertices.size());
  const FieldIndices indices = computeFieldIndices(s.mesh, s.geometry, s.state.field);
  for (const IndexTarget& t : s.cancellationTargets) {
    EXPECT_EQ(t.index4, 0);
    const IndexTarget* c = findIndexTarget(s.state.constraints.indexTargets, t.vertex);
    ASSERT_NE(c, nullptr) << "vertex " << t.vertex;
    EXPECT_EQ(c->index4, 0);
    EXPECT_EQ(indices.index4[t.vertex], 0) << "vertex " << t.vertex;
  }
  const std::string dir = quadcage::test::scratchDir("SessionFileCancel");
  const std::string a = dir + "/a.qcs", b = dir + "/b.qcs";
  saveSession(s, a);
  Session loaded = loadSession(a);
  EXPECT_EQ(loaded.settings.cancelPairs, 3);
  ASSERT_EQ(loaded.cancellationTargets.size(), s.cancellationTargets.size());
  for (size_t i = 0; i < s.cancellationTargets.size(); ++i)
    EXPECT_EQ(loaded.cancellationTargets[i].vertex, s.cancellationTargets[i].vertex);
  EXPECT_TRUE(identicalStates(loaded.state, s.state));
  EXPECT_EQ(loaded.state.singularVertices, s.state.singularVertices);
  saveSession(loaded, b);
  EXPECT_EQ(quadcage::test::readFile(a), quadcage::test::readFile(b));
  // A comb stroke through the first cancelled pair's ball: the same on both, and the
  // ball stays free of singularities (the targets hold in the local re-solve).
  const double h = 1.0 / s.state.map.scale;
  auto stroke = strokeAt(s, s.cancellationTargets.front().vertex, 0.4, 4 * h);
  BrushResult r1 = applyBrush(s, stroke, {});
  BrushResult r2 = applyBrush(loaded, stroke, {});
  ASSERT_EQ(r1.remesh.success, r2.remesh.success) << r1.remesh.message;
  EXPECT_TRUE(identicalStates(loaded.state, s.state));
  const FieldIndices after = computeFieldIndices(s.mesh, s.geometry, s.state.field);
  for (const IndexTarget& t : s.cancellationTargets) EXPECT_EQ(after.index4[t.vertex], 0) << "vertex " << t.vertex;
}

// A version-2 file (before the pair cancellation block) still loads: no cancellation,
// the same state, and it is saved as version 3. Its build had no cancellation, so it
// loads with cancelPairs 0 although SessionSettings now defaults to a distance (the v3
// file it is cut from is the session such a build made: the same, distance 0).
TEST(SessionFile, Version2FilesStillLoad) {
  ASSERT_GT(SessionSettings{}.cancelPairs, 0) << "the default is on: the case this test guards";
  Session s = spotSession();
  ASSERT_TRUE(s.cancellationTargets.empty()) << "spot at 2500 quads has no pair that close";
  s.settings.cancelPairs = 0;
  const std::string v3 = serializeSession(s);
  std::string v2 = v3.substr(0, v3.size() - 16);  // without cancelPairs (f64) and an empty target list (u64)
  const uint32_t version = 2;
  const uint64_t size = v2.size() - 28;
  uint64_t hash = 1469598103934665603ull;
  for (size_t i = 28; i < v2.size(); ++i) hash = (hash ^ static_cast<unsigned char>(v2[i])) * 1099511628211ull;
  std::memcpy(&v2[8], &version, 4);
  std::memcpy(&v2[12], &size, 8);
  std::memcpy(&v2[20], &hash, 8);
  const Session loaded = deserializeSession(v2, "v2.qcs");
  EXPECT_EQ(loaded.settings.cancelPairs, 0);
  EXPECT_TRUE(loaded.cancellationTargets.empty());
  EXPECT_TRUE(identicalStates(loaded.state, s.state));
  EXPECT_TRUE(sameQuads(loaded.quads, s.quads));
  EXPECT_EQ(serializeSession(loaded), v3);
}

// The pair cancellation's zero targets are not the user's pins: pinning counts only the
// singularities, unpin-all clears the pins and leaves the cancellation's targets (so the
// pairs stay cancelled), an explicit unpin of such a vertex does clear it, and the
// session tells them apart (userIndexTargets, standingCancellationTargets).
TEST(Session, PinsAndCancellationTargetsKeptApart) {
  SessionSettings settings;
  settings.targetFaces = 2500;
  settings.cancelPairs = 3;
  Session s = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  ASSERT_FALSE(s.cancellationTargets.empty()) << "spot at 2500 quads has opposite pairs closer than 3 h";
  const std::vector<IndexTarget> cancellation = s.cancellationTargets;
  auto sameTargets = [](const std::vector<IndexTarget>& a, const std::vector<IndexTarget>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (a[i].vertex != b[i].vertex || a[i].index4 != b[i].index4) return false;
    return true;
  };
  EXPECT_TRUE(userIndexTargets(s).empty());
  EXPECT_TRUE(sameTargets(standingCancellationTargets(s), cancellation));

  SingularityEditOptions pin;
  pin.kind = SingularityEditKind::Pin;
  const SingularityEditResult p = editSingularities(s, pin);
  ASSERT_TRUE(p.remesh.success);
  ASSERT_GT(p.pinned, 0);
  EXPECT_EQ(userIndexTargets(s).size(), static_cast<size_t>(p.pinned));
  for (const IndexTarget& t : userIndexTargets(s)) EXPECT_NE(t.index4, 0) << "a pin is a singularity's index";
  EXPECT_TRUE(sameTargets(standingCancellationTargets(s), cancellation));
  EXPECT_EQ(s.state.constraints.indexTargets.size(), cancellation.size() + p.pinned);

  const LocalState pinned = s.state;
  SingularityEditOptions unpin;
  unpin.kind = SingularityEditKind::Unpin;
  const SingularityEditResult u = editSingularities(s, unpin);
  ASSERT_TRUE(u.remesh.success);
  EXPECT_EQ(u.unpinned, p.pinned) << "unpin-all counts and clears the pins only";
  EXPECT_TRUE(userIndexTargets(s).empty());
  EXPECT_TRUE(sameTargets(s.state.constraints.indexTargets, cancellation)) << "the pairs stay cancelled";
  ASSERT_TRUE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, pinned));
  ASSERT_TRUE(redo(s));

  // Named explicitly, a cancellation target goes (the user asked for that vertex).
  SingularityEditOptions one;
  one.kind = SingularityEditKind::Unpin;
  one.vertices = {cancellation.front().vertex};
  EXPECT_EQ(editSingularities(s, one).unpinned, 1);
  EXPECT_EQ(findIndexTarget(s.state.constraints.indexTargets, cancellation.front().vertex), nullptr);
  EXPECT_EQ(standingCancellationTargets(s).size(), cancellation.size() - 1);
  EXPECT_TRUE(userIndexTargets(s).empty());
}
