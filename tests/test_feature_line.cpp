// Manual feature lines (issue 9, comb/FeatureLine.h): snapping a drawn polyline to a
// path of mesh edges (connected, through the nearest vertex of every sample, loops
// closed, bad input refused), the soft line (the field along the path to 1e-6 rad mod
// 90 degrees on every constrained face), the hard line (every path edge on an iso-line
// to 1e-9; the extracted cage has a chain of edges on the path; crossing hard lines
// meet at a grid point that is a cage vertex), and the session side (undo / redo bit for
// bit, the lines survive save / load and later brushes, a failed line changes nothing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "comb/FeatureLine.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/SessionFeatureLine.h"
#include "session/SessionFile.h"

using namespace quadcage;

namespace {

const Session& spotSession() {
  static const Session s = [] {
    SessionSettings settings;
    settings.targetFaces = 1000;
    return createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  }();
  return s;
}

double edgeLength(const Session& s) { return 1.0 / s.state.map.scale; }

Vec3 vertexNormal(const Session& s, int vertex) {
  Vec3 n(0, 0, 0);
  for (auto f : OpenMesh::make_smart(s.mesh.vertex_handle(vertex), s.mesh).faces()) n += s.geometry.frames[f.idx()].n;
  return n.normalized();
}

int nearestVertexTo(const TriMesh& mesh, const Vec3& p) {
  int best = 0;
  for (auto v : mesh.vertices())
    if ((mesh.point(v) - p).sqrnorm() < (mesh.point(mesh.vertex_handle(best)) - p).sqrnorm()) best = v.idx();
  return best;
}

// A tangent frame at a vertex: t along its first edge, b = n x t.
void tangentFrame(const Session& s, int vertex, Vec3& n, Vec3& t, Vec3& b) {
  auto v = OpenMesh::make_smart(s.mesh.vertex_handle(vertex), s.mesh);
  n = vertexNormal(s, vertex);
  t = s.mesh.point(v.outgoing_halfedges().begin()->to()) - s.mesh.point(v);
  t = (t - dot(t, n) * n).normalized();
  b = cross(n, t);
}

// A circle of `radius` in the tangent plane at the vertex (lifted a little off the
// surface), 8 points per target edge, the first point repeated at the end.
std::vector<Vec3> loopPoints(const Session& s, int vertex, double radius) {
  Vec3 n, t, b;
  tangentFrame(s, vertex, n, t, b);
  const int m = std::max(16, static_cast<int>(std::ceil(8 * 2 * M_PI * radius / edgeLength(s))));
  std::vector<Vec3> points;
  for (int j = 0; j <= m; ++j) {
    const double a = 2 * M_PI * j / m;
    points.push_back(s.mesh.point(s.mesh.vertex_handle(vertex)) + radius * (std::cos(a) * t + std::sin(a) * b) +
                     0.02 * edgeLength(s) * n);
  }
  return points;
}

// A straight segment through the vertex, `turn` from t, `half` long on each side.
std::vector<Vec3> linePoints(const Session& s, int vertex, double turn, double half) {
  Vec3 n, t, b;
  tangentFrame(s, vertex, n, t, b);
  const Vec3 d = std::cos(turn) * t + std::sin(turn) * b;
  const int m = static_cast<int>(std::ceil(8 * 2 * half / edgeLength(s)));
  std::vector<Vec3> points;
  for (int j = 0; j <= m; ++j)
    points.push_back(s.mesh.point(s.mesh.vertex_handle(vertex)) + d * (-half + 2 * half * j / m) + 0.02 * edgeLength(s) * n);
  return points;
}

// The angle (from t of tangentFrame) of the field's first direction at the vertex.
double fieldTurn(const Session& s, int vertex) {
  const int face = OpenMesh::make_smart(s.mesh.vertex_handle(vertex), s.mesh).faces().begin()->idx();
  Vec3 n, t, b;
  tangentFrame(s, vertex, n, t, b);
  const Vec3 a = directionInFace(s.geometry.frames[face], s.state.field.theta[face]);
  return std::atan2(dot(a, b), dot(a, t));
}

FeatureLinePath snap(const Session& s, const std::vector<Vec3>& points) {
  SurfaceProjector projector(s.mesh);
  FeatureLineSnapOptions o;
  o.closeDistance = edgeLength(s);
  return snapFeatureLine(s.mesh, projectFeatureLine(s.mesh, projector, points, 5 * edgeLength(s)), o);
}

// Where the side of the spot (x max) is, and the back of its body (y max over the body).
int sideVertex(const Session& s) { return nearestVertexTo(s.mesh, Vec3(0.47, 0.05, -0.1)); }

// Angle between two directions as lines mod pi/2 (crosses), in [0, pi/4].
double crossAngle(double a, double b) {
  double d = std::fmod(std::fabs(a - b), M_PI_2);
  return std::min(d, M_PI_2 - d);
}

double gridDistance(double x) { return std::fabs(x - std::round(x)); }

// Per path edge and side: the smallest of (|du| + u off the grid, |dv| + v off the
// grid) over the edge's corners in that face; the largest over the edges. 0: every edge
// lies on an integer iso-line.
double isoLineResidual(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& edges) {
  double worst = 0;
  for (int e : edges) {
    auto eh = OpenMesh::make_smart(mesh.edge_handle(e), mesh);
    for (auto h : {eh.h0(), eh.h1()}) {
      if (h.is_boundary()) continue;
      const Uv& a = map.cornerUv[h.prev().idx()];  // at from(h)
      const Uv& b = map.cornerUv[h.idx()];         // at to(h)
      double best = 1e300;
      for (int c = 0; c < 2; ++c) best = std::min(best, std::fabs(a[c] - b[c]) + gridDistance(a[c]));
      worst = std::max(worst, best);
    }
  }
  return worst;
}

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b, double* t = nullptr) {
  const Vec3 ab = b - a;
  double s = std::clamp(dot(p - a, ab) / ab.sqrnorm(), 0.0, 1.0);
  if (t) *t = s;
  return (a + s * ab - p).norm();
}

bool cageEdge(const PolyMesh& quads, int a, int b) {
  return quads.find_halfedge(quads.vertex_handle(a), quads.vertex_handle(b)).is_valid();
}

// The cage vertices on the path (within 1e-9 of a path edge), in path order (by
// edge index + fraction along it).
std::vector<int> cageVerticesOnPath(const TriMesh& mesh, const PolyMesh& quads, const FeatureLinePath& path) {
  std::vector<std::pair<double, int>> on;
  const size_t n = path.vertices.size();
  for (auto q : quads.vertices()) {
    const Vec3 p = quads.point(q);
    for (size_t i = 0; i < path.edges.size(); ++i) {
      double t = 0;
      const Vec3 a = mesh.point(mesh.vertex_handle(path.vertices[i])), b = mesh.point(mesh.vertex_handle(path.vertices[(i + 1) % n]));
      if (segmentDistance(p, a, b, &t) <= 1e-9) {
        on.push_back({static_cast<double>(i) + t, q.idx()});
        break;
      }
    }
  }
  std::sort(on.begin(), on.end());
  std::vector<int> result;
  for (auto& [t, q] : on) result.push_back(q);
  return result;
}

void expectValidSessionMap(const Session& s, const std::string& what) {
  MapQuality q = measureMapQuality(s.mesh, s.state.map, s.state.singularVertices);
  EXPECT_LE(q.seamlessResidual, 1e-9) << what;
  EXPECT_LE(q.integerResidual, 1e-9) << what;
  EXPECT_EQ(q.flipped, 0) << what;
  QuadExtractionStage quads = runQuadExtraction(s.mesh, s.state.map);
  EXPECT_TRUE(quads.report.clean()) << what;
  EXPECT_EQ(quads.report.stats.nonQuads, 0) << what;
  for (auto f : s.quads.faces()) EXPECT_EQ(s.quads.valence(f), 4u) << what;
  for (auto e : s.quads.edges()) EXPECT_FALSE(s.quads.is_boundary(e)) << what << ": a closed surface gives a closed cage";
  for (auto v : s.quads.vertices()) EXPECT_TRUE(s.quads.is_manifold(v)) << what;
}

std::string thrownMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FeatureLineSnap, PathIsConnectedThroughTheNearestVertexOfEverySample) {
  const Session& s = spotSession();
  SurfaceProjector projector(s.mesh);
  // A wavy line: back-tracking and repeated vertices are likely.
  std::vector<Vec3> points = linePoints(s, sideVertex(s), 0.4, 3 * edgeLength(s));
  Vec3 n, t, b;
  tangentFrame(s, sideVertex(s), n, t, b);
  for (size_t j = 0; j < points.size(); ++j) points[j] += 0.3 * edgeLength(s) * std::sin(1.7 * j) * b;
  const std::vector<SurfaceSample> samples = projectFeatureLine(s.mesh, projector, points, 2 * edgeLength(s));
  ASSERT_EQ(samples.size(), points.size());
  const FeatureLinePath path = snapFeatureLine(s.mesh, samples, {});
  EXPECT_FALSE(path.closed);
  ASSERT_GE(path.vertices.size(), 3u);
  ASSERT_EQ(path.edges.size(), path.vertices.size() - 1);
  for (size_t i = 0; i + 1 < path.vertices.size(); ++i) {
    auto e = OpenMesh::make_smart(s.mesh.edge_handle(path.edges[i]), s.mesh);
    const int a = e.v0().idx(), c = e.v1().idx();
    EXPECT_TRUE((a == path.vertices[i] && c == path.vertices[i + 1]) || (c == path.vertices[i] && a == path.vertices[i + 1]))
        << "edge " << i << " does not join path vertices " << i << " and " << i + 1;
    EXPECT_NE(path.vertices[i], path.vertices[i + 1]);
    if (i + 2 < path.vertices.size()) {
      EXPECT_NE(path.vertices[i], path.vertices[i + 2]) << "back-tracking at " << i;
    }
  }
  // Each sample's nearest vertex (brute force over the mesh) is on the path, in order,
  // or one edge off it (a spur or a detour around one triangle that was cut).
  size_t at = 0;
  int onPath = 0;
  for (size_t k = 0; k < samples.size(); ++k) {
    const int nearest = nearestVertexTo(s.mesh, samplePoint(s.mesh, samples[k]));
    EXPECT_EQ(path.sampleVertices[k], nearest) << "sample " << k;
    auto it = std::find(path.vertices.begin() + static_cast<std::ptrdiff_t>(at), path.vertices.end(), nearest);
    if (it != path.vertices.end()) {
      at = static_cast<size_t>(it - path.vertices.begin());
      ++onPath;
      continue;
    }
    bool near = false;
    for (auto w : OpenMesh::make_smart(s.mesh.vertex_handle(nearest), s.mesh).vertices())
      near = near || std::find(path.vertices.begin(), path.vertices.end(), w.idx()) != path.vertices.end();
    EXPECT_TRUE(near) << "sample " << k << ": its nearest vertex " << nearest << " is neither on the path nor next to it";
  }
  EXPECT_GE(onPath, static_cast<int>(samples.size()) / 2);
  // No detour around one triangle: vertices two steps apart share no edge.
  for (size_t i = 0; i + 2 < path.vertices.size(); ++i)
    EXPECT_FALSE(s.mesh.find_halfedge(s.mesh.vertex_handle(path.vertices[i]), s.mesh.vertex_handle(path.vertices[i + 2])).is_valid())
        << "detour at " << i;
}

TEST(FeatureLineSnap, LoopCloses) {
  const Session& s = spotSession();
  const FeatureLinePath path = snap(s, loopPoints(s, sideVertex(s), 2.5 * edgeLength(s)));
  ASSERT_TRUE(path.closed);
  ASSERT_GE(path.vertices.size(), 6u);
  ASSERT_EQ(path.edges.size(), path.vertices.size()) << "a loop has as many edges as vertices";
  const size_t n = path.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    auto e = OpenMesh::make_smart(s.mesh.edge_handle(path.edges[i]), s.mesh);
    std::array<int, 2> ends{e.v0().idx(), e.v1().idx()}, want{path.vertices[i], path.vertices[(i + 1) % n]};
    std::sort(ends.begin(), ends.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(ends, want) << "edge " << i;
  }
  std::vector<int> sorted = path.vertices;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << "a circle visits each vertex once";
  // The same points without closing distance: an open line.
  SurfaceProjector projector(s.mesh);
  EXPECT_FALSE(snapFeatureLine(s.mesh, projectFeatureLine(s.mesh, projector, loopPoints(s, sideVertex(s), 2.5 * edgeLength(s)), 0), {}).closed);
}

TEST(FeatureLineSnap, BadInputIsRefused) {
  const Session& s = spotSession();
  SurfaceProjector projector(s.mesh);
  EXPECT_NE(thrownMessage([&] { projectFeatureLine(s.mesh, projector, {}, 0); }).find("no point"), std::string::npos);
  EXPECT_NE(thrownMessage([&] { snapFeatureLine(s.mesh, {}, {}); }).find("no sample"), std::string::npos);
  const Vec3 far = s.mesh.point(s.mesh.vertex_handle(sideVertex(s))) + 10 * vertexNormal(s, sideVertex(s));
  EXPECT_NE(thrownMessage([&] { projectFeatureLine(s.mesh, projector, {s.mesh.point(s.mesh.vertex_handle(0)), far}, 0.1); })
                .find("point 1 is off the surface"),
            std::string::npos);
  const Vec3 nan(std::nan(""), 0, 0);
  EXPECT_NE(thrownMessage([&] { projectFeatureLine(s.mesh, projector, {nan}, 0); }).find("not finite"), std::string::npos);
  // All samples on one vertex.
  const Vec3 p = s.mesh.point(s.mesh.vertex_handle(sideVertex(s)));
  EXPECT_NE(thrownMessage([&] { snapFeatureLine(s.mesh, projectFeatureLine(s.mesh, projector, {p, p, p}, 0), {}); })
                .find("single vertex"),
            std::string::npos);
  // Two components: a grid patch and a copy of it moved away.
  TriMesh a = quadcage::test::makeGridPatch(4), two = a;
  std::vector<TriMesh::VertexHandle> copy;
  for (auto v : a.vertices()) copy.push_back(two.add_vertex(a.point(v) + Vec3(5, 0, 0)));
  for (auto f : a.faces()) {
    std::vector<TriMesh::VertexHandle> vs;
    for (auto v : f.vertices()) vs.push_back(copy[v.idx()]);
    two.add_face(vs);
  }
  SurfaceProjector twoProjector(two);
  const auto samples = projectFeatureLine(two, twoProjector, {Vec3(0.1, 0.1, 0), Vec3(5.9, 0.9, 0)}, 0);
  EXPECT_NE(thrownMessage([&] { snapFeatureLine(two, samples, {}); }).find("different components"), std::string::npos);
}

TEST(FeatureLine, SoftLineAlignsTheFieldAlongThePath) {
  Session s = spotSession();
  const FeatureLinePath path = snap(s, linePoints(s, sideVertex(s), 0.6, 3 * edgeLength(s)));
  FeatureLineResult r = applyFeatureLine(s, path, {});
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  EXPECT_GT(r.directions.size(), path.edges.size()) << "faces on both sides of the path";
  EXPECT_EQ(s.state.constraints.lineEdges(), 0) << "a soft line adds no iso-line edge";
  EXPECT_EQ(s.state.constraints.count(ConstraintSource::FeatureLine), static_cast<int>(r.directions.size()));
  // Every face along the path: the field (theta mod 90 degrees) along the path edge it touches.
  std::map<int, std::vector<Vec3>> faceEdges;
  for (size_t i = 0; i < path.edges.size(); ++i) {
    auto e = OpenMesh::make_smart(s.mesh.edge_handle(path.edges[i]), s.mesh);
    for (auto h : {e.h0(), e.h1()})
      if (!h.is_boundary()) faceEdges[h.face().idx()].push_back(s.mesh.point(h.to()) - s.mesh.point(h.from()));
  }
  double worst = 0;
  for (const FaceDirection& d : r.directions) {
    ASSERT_TRUE(faceEdges.count(d.face));
    double best = 1e9;
    for (const Vec3& E : faceEdges[d.face])
      best = std::min(best, crossAngle(s.state.field.theta[d.face], angleInFace(s.geometry.frames[d.face], E)));
    worst = std::max(worst, best);
  }
  EXPECT_LE(worst, 1e-6) << "field off the path edge (rad)";
  EXPECT_EQ(faceEdges.size(), r.directions.size()) << "every face along the path is constrained";
  expectValidSessionMap(s, "soft line");
}

TEST(FeatureLine, HardLineBecomesAChainOfCageEdges) {
  Session s = spotSession();
  const int centre = sideVertex(s);
  const FeatureLinePath path = snap(s, linePoints(s, centre, fieldTurn(s, centre), 3 * edgeLength(s)));
  ASSERT_FALSE(path.closed);
  FeatureLineOptions o;
  o.hard = true;
  FeatureLineResult r = applyFeatureLine(s, path, o);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  EXPECT_EQ(r.newLineEdges, static_cast<int>(path.edges.size()));
  EXPECT_EQ(s.state.constraints.lineEdges(), static_cast<int>(path.edges.size()));
  EXPECT_LE(isoLineResidual(s.mesh, s.state.map, path.edges), 1e-9) << "every path edge on an integer iso-line";
  EXPECT_EQ(r.remesh.validation.flippedInner, 0);
  expectValidSessionMap(s, "hard line");
  // The cage vertices on the line, in line order, are joined by cage edges; the chain
  // runs from the first grid point of the line to its last one, so what it leaves
  // uncovered at each end is shorter than a quad edge (with some distortion).
  const std::vector<int> chain = cageVerticesOnPath(s.mesh, s.quads, path);
  ASSERT_GE(chain.size(), 3u) << "a line of " << path.edges.size() << " mesh edges, " << 6 << " target edges long";
  for (size_t i = 0; i + 1 < chain.size(); ++i)
    EXPECT_TRUE(cageEdge(s.quads, chain[i], chain[i + 1]))
        << "cage vertices " << chain[i] << " and " << chain[i + 1] << " on the line are not joined";
  auto arc = [&](const Vec3& p) {  // arc length along the path to p (on it)
    double length = 0;
    for (size_t i = 0; i < path.edges.size(); ++i) {
      const Vec3 a = s.mesh.point(s.mesh.vertex_handle(path.vertices[i])), b = s.mesh.point(s.mesh.vertex_handle(path.vertices[i + 1]));
      double t = 0;
      if (segmentDistance(p, a, b, &t) <= 1e-9) return length + t * (b - a).norm();
      length += (b - a).norm();
    }
    return length;
  };
  const double total = arc(Vec3(1e9, 1e9, 1e9));
  EXPECT_LE(arc(s.quads.point(s.quads.vertex_handle(chain.front()))), 1.5 * edgeLength(s)) << "start not covered";
  EXPECT_GE(arc(s.quads.point(s.quads.vertex_handle(chain.back()))), total - 1.5 * edgeLength(s)) << "end not covered";
}

TEST(FeatureLine, CrossingHardLinesMeetAtAGridPointThatIsACageVertex) {
  Session s = spotSession();
  const int centre = sideVertex(s);
  // Along the field and across it (a cross: the two lines are both iso-lines).
  const double turn = fieldTurn(s, centre);
  const FeatureLinePath first = snap(s, linePoints(s, centre, turn, 3 * edgeLength(s)));
  const FeatureLinePath second = snap(s, linePoints(s, centre, turn + M_PI_2, 3 * edgeLength(s)));
  FeatureLineOptions o;
  o.hard = true;
  ASSERT_TRUE(applyFeatureLine(s, first, o).remesh.success);
  FeatureLineResult r = applyFeatureLine(s, second, o);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  expectValidSessionMap(s, "two crossing hard lines");
  EXPECT_LE(isoLineResidual(s.mesh, s.state.map, first.edges), 1e-9);
  EXPECT_LE(isoLineResidual(s.mesh, s.state.map, second.edges), 1e-9);
  std::vector<int> common;
  for (int v : first.vertices)
    if (std::find(second.vertices.begin(), second.vertices.end(), v) != second.vertices.end()) common.push_back(v);
  ASSERT_FALSE(common.empty()) << "the lines do not share a vertex";
  for (int v : common) {
    for (auto h : OpenMesh::make_smart(s.mesh.vertex_handle(v), s.mesh).incoming_halfedges()) {
      if (h.is_boundary()) continue;
      const Uv& uv = s.state.map.cornerUv[h.idx()];
      EXPECT_LE(std::max(gridDistance(uv[0]), gridDistance(uv[1])), 1e-9) << "crossing vertex " << v << " off the grid";
    }
    double nearest = 1e300;
    for (auto q : s.quads.vertices()) nearest = std::min(nearest, (s.quads.point(q) - s.mesh.point(s.mesh.vertex_handle(v))).norm());
    EXPECT_LE(nearest, 1e-9) << "crossing vertex " << v << " is not a cage vertex";
  }
}

TEST(FeatureLine, UndoRedoSaveLoadAndLaterBrushesKeepTheLine) {
  Session s = spotSession();
  const LocalState before = s.state;
  const FeatureLinePath path = snap(s, linePoints(s, sideVertex(s), fieldTurn(s, sideVertex(s)), 3 * edgeLength(s)));
  FeatureLineOptions o;
  o.hard = true;
  ASSERT_TRUE(applyFeatureLine(s, path, o).remesh.success);
  const LocalState after = s.state;
  ASSERT_EQ(s.undo.size(), 1u);
  EXPECT_EQ(s.undo.back().kind, EditKind::FeatureLine);
  ASSERT_TRUE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, before));
  ASSERT_TRUE(redo(s));
  EXPECT_TRUE(identicalStates(s.state, after));
  // Save / load keeps the line edges (and the rest) bit for bit.
  Session loaded = deserializeSession(serializeSession(s), "memory");
  EXPECT_TRUE(identicalStates(loaded.state, after));
  EXPECT_EQ(loaded.state.constraints.lineEdge, after.constraints.lineEdge);
  // A later comb over the line that clears stroke constraints, and a reparameterize:
  // the line edges stay iso-lines, their faces keep the line's directions.
  const int count = after.constraints.count(ConstraintSource::FeatureLine);
  SurfaceProjector projector(loaded.mesh);
  std::vector<SurfaceSample> stroke = projectStroke(loaded.mesh, projector, linePoints(loaded, sideVertex(loaded), 0.3, 4 * edgeLength(loaded)));
  BrushOptions comb;
  comb.keepConstraints = false;
  BrushResult c = applyBrush(loaded, stroke, comb);
  ASSERT_TRUE(c.remesh.success) << c.remesh.message;
  EXPECT_EQ(loaded.state.constraints.lineEdge, after.constraints.lineEdge);
  EXPECT_EQ(loaded.state.constraints.count(ConstraintSource::FeatureLine), count);
  EXPECT_LE(isoLineResidual(loaded.mesh, loaded.state.map, path.edges), 1e-9) << "after a comb";
  BrushOptions re;
  re.kind = BrushKind::Reparameterize;
  ASSERT_TRUE(applyBrush(loaded, stroke, re).remesh.success);
  EXPECT_LE(isoLineResidual(loaded.mesh, loaded.state.map, path.edges), 1e-9) << "after a reparameterize";
  expectValidSessionMap(loaded, "comb and reparameterize after a hard line");
}

TEST(FeatureLine, FailedLineLeavesTheSessionBitIdentical) {
  Session s = spotSession();
  const std::string bytes = serializeSession(s);
  const FeatureLinePath path = snap(s, linePoints(s, sideVertex(s), fieldTurn(s, sideVertex(s)), 3 * edgeLength(s)));
  // A region of the path's faces only, never grown: the line's vertices are all fixed
  // by the outer faces at their current (fractional) uv, so no iso-line can pass them.
  FeatureLineOptions o;
  o.hard = true;
  o.radius = 1e-9;
  o.remesh.maxGrowRounds = 0;
  FeatureLineResult r = applyFeatureLine(s, path, o);
  ASSERT_FALSE(r.remesh.success) << "expected a failure to test the rollback";
  EXPECT_TRUE(r.remesh.rolledBack);
  EXPECT_FALSE(r.remesh.message.empty());
  EXPECT_TRUE(s.undo.empty());
  EXPECT_EQ(serializeSession(s), bytes) << "a failed line left the session changed";
}

// Spot at 300 quads: the path's edges are a good part of a target edge, and the hard
// line along the field with a region of 9 target edges folds with the chord directions
// (every attempt). The line is tried again with the smoothed tangent
// (FeatureLineOptions::retryOtherDirections) and applies, with everything the other
// hard-line tests check; without the retry it rolls back and changes nothing.
TEST(FeatureLine, HardLineAtALargeRadiusThatRolledBackWithTheChordAppliesWithTheSmoothedTangent) {
  SessionSettings settings;
  settings.targetFaces = 300;
  const Session base = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  const int centre = sideVertex(base);
  const FeatureLinePath path = snap(base, linePoints(base, centre, fieldTurn(base, centre), 3 * edgeLength(base)));
  ASSERT_FALSE(path.closed);
  FeatureLineOptions o;
  o.hard = true;
  o.radius = 9 * edgeLength(base);
  {
    Session s = base;
    const std::string bytes = serializeSession(s);
    FeatureLineOptions chordOnly = o;
    chordOnly.retryOtherDirections = false;
    FeatureLineResult r = applyFeatureLine(s, path, chordOnly);
    ASSERT_FALSE(r.remesh.success) << "expected the chord directions to roll back, to test the retry";
    EXPECT_EQ(r.directionsKind, "chord");
    EXPECT_EQ(r.directionTries, 1);
    EXPECT_EQ(serializeSession(s), bytes);
  }
  Session s = base;
  const LocalState before = s.state;
  FeatureLineResult r = applyFeatureLine(s, path, o);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  EXPECT_EQ(r.directionsKind, "smoothed");
  EXPECT_EQ(r.directionTries, 2);
  const std::vector<FaceDirection> smoothed =
      smoothedFeatureLineDirections(s.mesh, s.geometry, path, edgeLength(s), o.maxEdgeOffsetDegrees * M_PI / 180);
  ASSERT_EQ(r.directions.size(), smoothed.size());
  for (size_t i = 0; i < smoothed.size(); ++i) {
    EXPECT_EQ(r.directions[i].face, smoothed[i].face);
    EXPECT_EQ(r.directions[i].theta, smoothed[i].theta) << "face " << smoothed[i].face;
  }
  EXPECT_EQ(s.state.constraints.count(ConstraintSource::FeatureLine), static_cast<int>(smoothed.size()));
  EXPECT_EQ(r.newLineEdges, static_cast<int>(path.edges.size()));
  EXPECT_EQ(s.state.constraints.lineEdges(), static_cast<int>(path.edges.size()));
  EXPECT_LE(isoLineResidual(s.mesh, s.state.map, path.edges), 1e-9) << "every path edge on an integer iso-line";
  EXPECT_EQ(r.remesh.validation.flippedInner, 0);
  expectValidSessionMap(s, "hard line at a large radius");
  const std::vector<int> chain = cageVerticesOnPath(s.mesh, s.quads, path);
  ASSERT_GE(chain.size(), 3u);
  for (size_t i = 0; i + 1 < chain.size(); ++i)
    EXPECT_TRUE(cageEdge(s.quads, chain[i], chain[i + 1]))
        << "cage vertices " << chain[i] << " and " << chain[i + 1] << " on the line are not joined";
  // Undo / redo bit for bit.
  const LocalState after = s.state;
  ASSERT_EQ(s.undo.size(), 1u);
  ASSERT_TRUE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, before));
  ASSERT_TRUE(redo(s));
  EXPECT_TRUE(identicalStates(s.state, after));
}
