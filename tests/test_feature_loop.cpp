// Hard feature loops (issue 9, comb/FeatureLoop.h): the index a loop's interior needs
// (a smooth loop on a flat grid: +1, a grid square: 0, either way round), and a hard
// loop around spot's eye as a session edit: a closed chain of cage edges on the path
// (within 1e-9), every path edge on an integer iso-line, pure quads, Poincare-Hopf, the
// interior's singularities where the targets put them and none on the band. Also: a
// feature line keeps the singularities of its region that are not next to it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "comb/FeatureLoop.h"
#include "edit/SingularityEdit.h"
#include "edit/SurfacePaths.h"
#include "local/LocalState.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/SessionFeatureLine.h"

using namespace quadcage;

namespace {

// A closed stroke: `m` points on an ellipse in the plane through c spanned by t, b
// (lifted along n), the first point repeated at the end.
std::vector<Vec3> ellipse(const Vec3& c, const Vec3& t, const Vec3& b, const Vec3& n, double rt, double rb, int m,
                          double lift) {
  std::vector<Vec3> points;
  for (int j = 0; j <= m; ++j) {
    const double a = 2 * M_PI * j / m;
    points.push_back(c + rt * std::cos(a) * t + rb * std::sin(a) * b + lift * n);
  }
  return points;
}

FeatureLinePath snapLoop(const TriMesh& mesh, const std::vector<Vec3>& points, double closeDistance) {
  SurfaceProjector projector(mesh);
  FeatureLineSnapOptions o;
  o.closeDistance = closeDistance;
  return snapFeatureLine(mesh, projectFeatureLine(mesh, projector, points, 0), o);
}

FeatureLinePath reversed(FeatureLinePath path) {
  std::reverse(path.vertices.begin(), path.vertices.end());
  // edges[i] joins vertices[i] and vertices[i + 1]: the reversed loop's edge i is the
  // old edge n - 2 - i (the last one, back to the first vertex, stays last).
  const size_t n = path.edges.size();
  std::vector<int> edges(n);
  for (size_t i = 0; i + 1 < n; ++i) edges[i] = path.edges[n - 2 - i];
  edges[n - 1] = path.edges[n - 1];
  path.edges = edges;
  return path;
}

std::vector<double> thetaWith(const TriMesh& mesh, const std::vector<FaceDirection>& directions, double base) {
  std::vector<double> theta(mesh.n_faces(), base);
  for (const FaceDirection& d : directions) theta[d.face] = d.theta;
  return theta;
}

int index4Of(const LoopInterior& d, const TriMesh& mesh, const SurfaceGeometry& geometry, const FeatureLinePath& path,
             const std::vector<double>& theta) {
  return loopInteriorIndex4(d, loopCornerQuarters(mesh, geometry, path, d, theta));
}

double gridDistance(double x) { return std::fabs(x - std::round(x)); }

double isoLineResidual(const TriMesh& mesh, const IntegerGridMap& map, const std::vector<int>& edges) {
  double worst = 0;
  for (int e : edges) {
    auto eh = OpenMesh::make_smart(mesh.edge_handle(e), mesh);
    for (auto h : {eh.h0(), eh.h1()}) {
      if (h.is_boundary()) continue;
      const Uv& a = map.cornerUv[h.prev().idx()];
      const Uv& b = map.cornerUv[h.idx()];
      double best = 1e300;
      for (int c = 0; c < 2; ++c) best = std::min(best, std::fabs(a[c] - b[c]) + gridDistance(a[c]));
      worst = std::max(worst, best);
    }
  }
  return worst;
}

double segmentDistance(const Vec3& p, const Vec3& a, const Vec3& b, double* t) {
  const Vec3 ab = b - a;
  const double s = std::clamp(dot(p - a, ab) / ab.sqrnorm(), 0.0, 1.0);
  *t = s;
  return (a + s * ab - p).norm();
}

// Cage vertices within 1e-9 of a path edge, in path order.
std::vector<int> cageVerticesOnPath(const TriMesh& mesh, const PolyMesh& quads, const FeatureLinePath& path) {
  std::vector<std::pair<double, int>> on;
  const size_t n = path.vertices.size();
  for (auto q : quads.vertices()) {
    for (size_t i = 0; i < path.edges.size(); ++i) {
      double t = 0;
      const Vec3 a = mesh.point(mesh.vertex_handle(path.vertices[i]));
      const Vec3 b = mesh.point(mesh.vertex_handle(path.vertices[(i + 1) % n]));
      if (segmentDistance(quads.point(q), a, b, &t) <= 1e-9) {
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

}  // namespace

TEST(FeatureLoop, InteriorIndexOfASmoothLoopIsOneAndOfAGridSquareZero) {
  const TriMesh mesh = quadcage::test::makeGridPatch(30);
  const SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  // A circle of radius 0.3 around the centre, the field along its smoothed tangent.
  const FeatureLinePath circle =
      snapLoop(mesh, ellipse(Vec3(0.5, 0.5, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), 0.3, 0.3, 120, 0.01), 0.05);
  ASSERT_TRUE(circle.closed);
  const LoopInterior inside = loopInterior(mesh, circle);
  ASSERT_TRUE(inside.valid) << inside.why;
  EXPECT_EQ(inside.euler, 1) << "a disc";
  const double area = M_PI * 0.3 * 0.3;
  EXPECT_NEAR(static_cast<double>(inside.faces.size()) / (2 * 30 * 30), area, 0.05) << "the side inside the circle";
  const std::vector<double> along =
      thetaWith(mesh, smoothedFeatureLineDirections(mesh, geometry, circle, 0.1, 40 * M_PI / 180), 0.0);
  const std::vector<int> q = loopCornerQuarters(mesh, geometry, circle, inside, along);
  EXPECT_EQ(std::count(q.begin(), q.end(), 2), static_cast<long>(q.size())) << "no grid corner on a smooth loop";
  EXPECT_EQ(index4Of(inside, mesh, geometry, circle, along), 4) << "a field along a circle has index +1 inside";
  const FeatureLinePath back = reversed(circle);
  const LoopInterior insideBack = loopInterior(mesh, back);
  ASSERT_TRUE(insideBack.valid);
  EXPECT_NE(insideBack.onLeft, inside.onLeft);
  EXPECT_EQ(insideBack.faces, inside.faces);
  EXPECT_EQ(index4Of(insideBack, mesh, geometry, back, along), 4) << "drawn the other way round";

  // A square on grid lines, the field along the grid: four convex corners, index 0.
  FeatureLinePath box;
  box.closed = true;
  for (int k = 0; k < 40; ++k) {
    const int i = k % 10, side = k / 10;
    const double lo = 10.0 / 30, hi = 20.0 / 30, s = i / 30.0;
    const Vec3 p = side == 0 ? Vec3(lo + s, lo, 0) : side == 1 ? Vec3(hi, lo + s, 0) : side == 2 ? Vec3(hi - s, hi, 0) : Vec3(lo, hi - s, 0);
    box.vertices.push_back(nearestVertex(mesh, p));
  }
  for (int k = 0; k < 40; ++k) {
    auto h = mesh.find_halfedge(mesh.vertex_handle(box.vertices[k]), mesh.vertex_handle(box.vertices[(k + 1) % 40]));
    ASSERT_TRUE(h.is_valid()) << "square edge " << k;
    box.edges.push_back(mesh.edge_handle(h).idx());
  }
  const LoopInterior boxInside = loopInterior(mesh, box);
  ASSERT_TRUE(boxInside.valid) << boxInside.why;
  std::vector<double> grid(mesh.n_faces());  // the x axis in every face's frame
  for (size_t f = 0; f < grid.size(); ++f) grid[f] = angleInFace(geometry.frames[f], Vec3(1, 0, 0));
  const std::vector<int> corners = loopCornerQuarters(mesh, geometry, box, boxInside, grid);
  EXPECT_EQ(std::count(corners.begin(), corners.end(), 1), 4) << "four convex corners";
  EXPECT_EQ(std::count(corners.begin(), corners.end(), 2), 36);
  EXPECT_EQ(index4Of(boxInside, mesh, geometry, box, grid), 0);
  EXPECT_EQ(index4Of(loopInterior(mesh, reversed(box)), mesh, geometry, reversed(box), grid), 0);

  // The targets: the quarters farther than the band from the line, 0 elsewhere inside.
  LoopTargetOptions o;
  o.edgeLength = 0.1;
  const LoopTargets targets = loopIndexTargets(mesh, geometry, circle, along, o);
  ASSERT_TRUE(targets.valid) << targets.message;
  ASSERT_EQ(targets.singularVertices.size(), 4u);
  EXPECT_GT(targets.spacing, o.edgeLength) << targets.message;
  int sum4 = 0;
  for (const IndexTarget& t : targets.targets) sum4 += t.index4;
  EXPECT_EQ(sum4, 4);
  EXPECT_GT(targets.bandVertices, 0);

  // The placements to try: the circle first, the same four quarters spread at least as
  // far apart, two +1/2 (the same index sum), last the quarters spread inside a band
  // widened by half.
  LoopTargets circleTargets;
  const std::vector<LoopTargets> tries = loopTargetAlternatives(mesh, geometry, circle, along, o, &circleTargets);
  ASSERT_GE(tries.size(), 2u);
  EXPECT_EQ(tries.front().placement, LoopPlacement::Circle);
  EXPECT_EQ(tries.front().singularVertices, targets.singularVertices);
  EXPECT_EQ(circleTargets.singularVertices, targets.singularVertices);
  for (const LoopTargets& t : tries) {
    ASSERT_TRUE(t.valid) << t.message;
    int cones4 = 0, targets4 = 0;
    for (int i4 : t.singularIndex4) cones4 += i4;
    for (const IndexTarget& x : t.targets) targets4 += x.index4;
    EXPECT_EQ(cones4, 4) << toString(t.placement);
    EXPECT_EQ(targets4, 4) << toString(t.placement);
    EXPECT_GT(t.spacing, o.edgeLength) << t.message;
    if (t.placement == LoopPlacement::Spread) EXPECT_GE(t.spacing, tries.front().spacing) << t.message;
  }
  const auto merged = std::find_if(tries.begin(), tries.end(), [](const LoopTargets& t) { return t.placement == LoopPlacement::Merged; });
  ASSERT_NE(merged, tries.end());
  EXPECT_EQ(merged->singularIndex4, std::vector<int>({2, 2}));
  EXPECT_EQ(tries.back().placement, LoopPlacement::Inset);
  EXPECT_DOUBLE_EQ(tries.back().band, 1.5 * o.edgeLength);
  EXPECT_GT(tries.back().bandVertices, targets.bandVertices) << "a wider band";
}

// A vertex inside the loop whose six faces all hold fixed directions turning by a
// quarter around it (a cone the constraints make, as a sharp zigzag of the line does
// next to it): its index is known before the solve. It is targeted with that index (a
// target 0 there is what the field solver refused: "its index cannot change in this
// solve"), counted in the interior's sum, and the placed cones carry only the rest.
TEST(FeatureLoop, AVertexWhoseFacesAreAllFixedKeepsItsIndexAndTheConesCarryTheRest) {
  const TriMesh mesh = quadcage::test::makeGridPatch(30);
  const SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  const FeatureLinePath circle =
      snapLoop(mesh, ellipse(Vec3(0.5, 0.5, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), 0.3, 0.3, 120, 0.01), 0.05);
  ASSERT_TRUE(circle.closed);
  const std::vector<FaceDirection> line = smoothedFeatureLineDirections(mesh, geometry, circle, 0.1, 40 * M_PI / 180);
  std::vector<double> theta = thetaWith(mesh, line, 0.0);
  // Vertex w, 0.13 from the centre: its faces' directions turn by a quarter around it.
  const int w = nearestVertex(mesh, Vec3(0.63, 0.5, 0));
  std::vector<char> fixedFaces(mesh.n_faces(), 0);
  for (const FaceDirection& d : line) fixedFaces[d.face] = 1;
  const Vec3 pw = mesh.point(mesh.vertex_handle(w));
  for (auto f : OpenMesh::make_smart(mesh.vertex_handle(w), mesh).faces()) {
    const Vec3 c = mesh.calc_face_centroid(f) - pw;
    const double phi = std::atan2(c[1], c[0]) + (c[1] < 0 ? 2 * M_PI : 0.0);  // [0, 2 pi)
    theta[f.idx()] = angleInFace(geometry.frames[f.idx()], Vec3(std::cos(phi / 4), std::sin(phi / 4), 0));
    fixedFaces[f.idx()] = 1;
  }
  // The same index as the field's with the principal matching.
  CrossField field;
  field.theta = theta;
  principalMatching(mesh, geometry, field);
  const int fixed4 = fixedVertexIndex4(mesh, geometry, theta, w);
  EXPECT_EQ(fixed4, computeFieldIndices(mesh, geometry, field).index4[w]);
  ASSERT_EQ(std::abs(fixed4), 1) << "a quarter turn around w";

  LoopTargetOptions o;
  o.edgeLength = 0.1;
  const LoopTargets blind = loopIndexTargets(mesh, geometry, circle, theta, o);  // no fixed faces given
  ASSERT_TRUE(blind.valid) << blind.message;
  EXPECT_TRUE(blind.fixedSingular.empty());
  EXPECT_EQ(blind.fixedIndex4, 0);
  o.fixedFaces = &fixedFaces;
  const LoopTargets r = loopIndexTargets(mesh, geometry, circle, theta, o);
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_EQ(r.index4, 4) << "the loop still needs +1 inside";
  EXPECT_EQ(r.fixedSingular, std::vector<int>({w}));
  EXPECT_EQ(r.fixedIndex4, fixed4);
  EXPECT_NE(r.message.find(std::to_string(w)), std::string::npos) << r.message;
  int cones4 = 0, targets4 = 0;
  for (int i4 : r.singularIndex4) cones4 += i4;
  EXPECT_EQ(cones4, 4 - fixed4) << r.message;
  EXPECT_EQ(static_cast<int>(r.singularVertices.size()), std::abs(4 - fixed4));
  EXPECT_EQ(std::find(r.singularVertices.begin(), r.singularVertices.end(), w), r.singularVertices.end());
  const IndexTarget* at = nullptr;
  for (const IndexTarget& t : r.targets) {
    targets4 += t.index4;
    if (t.vertex == w) at = &t;
  }
  EXPECT_EQ(targets4, 4) << "Poincare-Hopf inside the loop";
  ASSERT_NE(at, nullptr);
  EXPECT_EQ(at->index4, fixed4);
}

// Which placements a loop tries is an option, in its order: the default leaves out
// Merged (+-1/2 cones: valence-2 / valence-6 cage vertices); a loop needing no cone has
// its one placement whatever the list; names parse back from toString.
TEST(FeatureLoop, PlacementsToTryAreAnOptionAndMergedIsOptIn) {
  const TriMesh mesh = quadcage::test::makeGridPatch(30);
  const SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  const FeatureLinePath circle =
      snapLoop(mesh, ellipse(Vec3(0.5, 0.5, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), 0.3, 0.3, 120, 0.01), 0.05);
  ASSERT_TRUE(circle.closed);
  const std::vector<double> along =
      thetaWith(mesh, smoothedFeatureLineDirections(mesh, geometry, circle, 0.1, 40 * M_PI / 180), 0.0);
  LoopTargetOptions o;
  o.edgeLength = 0.1;
  const std::vector<LoopTargets> all = loopTargetAlternatives(mesh, geometry, circle, along, o);
  ASSERT_TRUE(std::any_of(all.begin(), all.end(), [](const LoopTargets& t) { return t.placement == LoopPlacement::Merged; }))
      << "the low-level list holds every kind";
  o.tryOrder = defaultLoopPlacements();
  EXPECT_EQ(std::count(o.tryOrder.begin(), o.tryOrder.end(), LoopPlacement::Merged), 0);
  EXPECT_EQ(FeatureLineOptions{}.loopPlacements, defaultLoopPlacements());
  const std::vector<LoopTargets> chosen = loopTargetAlternatives(mesh, geometry, circle, along, o);
  ASSERT_FALSE(chosen.empty());
  EXPECT_EQ(chosen.front().placement, LoopPlacement::Circle);
  for (const LoopTargets& t : chosen) {
    EXPECT_NE(t.placement, LoopPlacement::Merged);
    for (int i4 : t.singularIndex4) EXPECT_EQ(i4, 1) << toString(t.placement) << ": only quarters";
  }
  o.tryOrder = {LoopPlacement::Merged};
  const std::vector<LoopTargets> merged = loopTargetAlternatives(mesh, geometry, circle, along, o);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged.front().placement, LoopPlacement::Merged);
  EXPECT_EQ(merged.front().singularIndex4, std::vector<int>({2, 2}));

  // A grid square needs no cone: its one placement, even when the list has no circle.
  FeatureLinePath box;
  box.closed = true;
  for (int k = 0; k < 40; ++k) {
    const int i = k % 10, side = k / 10;
    const double lo = 10.0 / 30, hi = 20.0 / 30, s = i / 30.0;
    const Vec3 p = side == 0 ? Vec3(lo + s, lo, 0) : side == 1 ? Vec3(hi, lo + s, 0) : side == 2 ? Vec3(hi - s, hi, 0) : Vec3(lo, hi - s, 0);
    box.vertices.push_back(nearestVertex(mesh, p));
  }
  for (int k = 0; k < 40; ++k)
    box.edges.push_back(mesh.edge_handle(mesh.find_halfedge(mesh.vertex_handle(box.vertices[k]),
                                                            mesh.vertex_handle(box.vertices[(k + 1) % 40]))).idx());
  std::vector<double> grid(mesh.n_faces());
  for (size_t f = 0; f < grid.size(); ++f) grid[f] = angleInFace(geometry.frames[f], Vec3(1, 0, 0));
  const std::vector<LoopTargets> square = loopTargetAlternatives(mesh, geometry, box, grid, o);
  ASSERT_EQ(square.size(), 1u);
  EXPECT_TRUE(square.front().singularVertices.empty());
  EXPECT_EQ(square.front().index4, 0);

  std::vector<LoopPlacement> parsed;
  std::string why;
  ASSERT_TRUE(parseLoopPlacements("inset,circle,merged", parsed, why)) << why;
  EXPECT_EQ(parsed, std::vector<LoopPlacement>({LoopPlacement::Inset, LoopPlacement::Circle, LoopPlacement::Merged}));
  for (LoopPlacement p : {LoopPlacement::Circle, LoopPlacement::Spread, LoopPlacement::Merged, LoopPlacement::Inset}) {
    LoopPlacement back;
    ASSERT_TRUE(parseLoopPlacement(toString(p), back));
    EXPECT_EQ(back, p);
  }
  for (const char* bad : {"", "circle,blob", "spread,spread", ","}) {
    std::vector<LoopPlacement> keep = parsed;
    EXPECT_FALSE(parseLoopPlacements(bad, keep, why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
    EXPECT_EQ(keep, parsed) << "unchanged on an error: " << bad;
  }
}

TEST(FeatureLoop, HardEyeLoopOnSpotIsAClosedChainOfCageEdges) {
  SessionSettings settings;
  settings.targetFaces = 2000;
  Session s = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  const double h = 1.0 / s.state.map.scale;
  // Around spot's eye (the side of the head, in front of the ear): a circle of radius
  // 0.18 (about 3.4 target edges) in the tangent plane at the nearest vertex.
  const int centre = nearestVertex(s.mesh, Vec3(0.35, 0.55, -0.5));
  Vec3 n(0, 0, 0);
  for (auto f : OpenMesh::make_smart(s.mesh.vertex_handle(centre), s.mesh).faces()) n += s.mesh.calc_face_normal(f) * s.geometry.frames[f.idx()].area;
  n.normalize();
  const Vec3 t = cross(n, Vec3(0, 1, 0)).normalized(), b = cross(n, t);
  const FeatureLinePath path =
      snapLoop(s.mesh, ellipse(s.mesh.point(s.mesh.vertex_handle(centre)), t, b, n, 0.18, 0.18, 96, 0.002), h);
  ASSERT_TRUE(path.closed);
  const int singularitiesBefore = static_cast<int>(s.state.singularVertices.size());
  FeatureLineOptions o;
  o.hard = true;
  FeatureLineResult r = applyFeatureLine(s, path, o);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message << " / " << r.loopMessage;
  ASSERT_TRUE(r.loop);
  EXPECT_EQ(r.remesh.validation.flippedInner, 0);
  EXPECT_LE(isoLineResidual(s.mesh, s.state.map, path.edges), 1e-9) << "every loop edge on an integer iso-line";

  // Pure quads, closed, manifold; the map seamless and its singularities on the grid.
  MapQuality mq = measureMapQuality(s.mesh, s.state.map, s.state.singularVertices);
  EXPECT_LE(mq.seamlessResidual, 1e-9);
  EXPECT_LE(mq.integerResidual, 1e-9);
  EXPECT_EQ(mq.flipped, 0);
  for (auto f : s.quads.faces()) EXPECT_EQ(s.quads.valence(f), 4u);
  for (auto e : s.quads.edges()) EXPECT_FALSE(s.quads.is_boundary(e));
  for (auto v : s.quads.vertices()) EXPECT_TRUE(s.quads.is_manifold(v));

  // The cage vertices on the loop, in loop order, form a closed chain of cage edges.
  const std::vector<int> chain = cageVerticesOnPath(s.mesh, s.quads, path);
  ASSERT_GE(chain.size(), 8u) << "a loop of about " << 2 * M_PI * 0.18 / h << " target edges";
  for (size_t i = 0; i < chain.size(); ++i) {
    const int a = chain[i], c = chain[(i + 1) % chain.size()];
    EXPECT_TRUE(s.quads.find_halfedge(s.quads.vertex_handle(a), s.quads.vertex_handle(c)).is_valid())
        << "cage vertices " << a << " and " << c << " on the loop are not joined (" << i << " of " << chain.size() << ")";
  }

  // Poincare-Hopf: the indices sum to chi = 2; the interior holds what the loop needs,
  // exactly at the vertices the targets chose, and no singularity is on the loop.
  const FieldIndices indices = computeFieldIndices(s.mesh, s.geometry, s.state.field);
  int total4 = 0;
  for (int i4 : indices.index4) total4 += i4;
  EXPECT_EQ(total4, 8);
  const LoopInterior inside = loopInterior(s.mesh, path);
  ASSERT_TRUE(inside.valid);
  int inside4 = 0;
  for (int v : inside.vertices) inside4 += indices.index4[v];
  EXPECT_EQ(inside4, r.loopIndex4) << r.loopMessage;
  EXPECT_GT(r.loopIndex4, 0) << "a loop around a bump of a closed surface winds the field positively";
  EXPECT_EQ(static_cast<int>(r.loopSingularities.size()), std::abs(r.loopIndex4));
  for (int v : r.loopSingularities) EXPECT_EQ(indices.index4[v], r.loopIndex4 > 0 ? 1 : -1) << "vertex " << v;
  for (int v : path.vertices) EXPECT_EQ(indices.index4[v], 0) << "a singularity on the loop at vertex " << v;
  const std::vector<double> toLoop = edgeDistances(s.mesh, path.vertices, h);
  for (size_t v = 0; v < toLoop.size(); ++v)
    if (toLoop[v] <= h) EXPECT_EQ(indices.index4[v], 0) << "a singularity on the band at vertex " << v;
  EXPECT_GT(static_cast<int>(s.state.singularVertices.size()), 0) << singularitiesBefore;
  // Undo restores the state before the loop.
  ASSERT_TRUE(undo(s));
  EXPECT_EQ(static_cast<int>(s.state.singularVertices.size()), singularitiesBefore);
}

// A loop whose interior needs +1 (four +1/4 close together) that rolled back before the
// local map separated singular pairs rounded onto one grid point (bench_edit
// --loop-sweep on spot at 2000 quads: the circle of 3.5 target edges around vertex
// 1496): now applied, every loop edge on an iso-line, pure quads, no flips.
TEST(FeatureLoop, PlusOneLoopWithCollapsedConesIsAppliedAfterSeparation) {
  SessionSettings settings;
  settings.targetFaces = 2000;
  Session s = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  const double h = 1.0 / s.state.map.scale;
  const int centre = 1496;
  auto c = OpenMesh::make_smart(s.mesh.vertex_handle(centre), s.mesh);
  Vec3 n(0, 0, 0);
  for (auto f : c.faces()) n += s.geometry.frames[f.idx()].n * s.geometry.frames[f.idx()].area;
  n.normalize();
  const Vec3 axis = std::fabs(n[1]) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
  const Vec3 t = cross(n, axis).normalized(), b = cross(n, t);
  const FeatureLinePath path = snapLoop(s.mesh, ellipse(s.mesh.point(c), t, b, n, 3.5 * h, 3.5 * h, 96, 0.01 * h), h);
  ASSERT_TRUE(path.closed);
  const LocalState before = s.state;
  FeatureLineOptions o;
  o.hard = true;
  const FeatureLineResult r = applyFeatureLine(s, path, o);
  ASSERT_TRUE(r.loop);
  EXPECT_EQ(r.loopIndex4, 4) << r.loopMessage;
  ASSERT_TRUE(r.remesh.success) << r.remesh.message << " / " << r.loopMessage;
  EXPECT_EQ(r.remesh.validation.flippedInner, 0);
  EXPECT_LE(isoLineResidual(s.mesh, s.state.map, path.edges), 1e-9);
  EXPECT_EQ(s.state.nonQuadFaces, 0);
  const MapQuality mq = measureMapQuality(s.mesh, s.state.map, s.state.singularVertices);
  EXPECT_LE(mq.seamlessResidual, 1e-9);
  EXPECT_LE(mq.integerResidual, 1e-9);
  ASSERT_TRUE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, before));
}

// A hard loop as bench_edit --loop-sweep draws it: a circle of `radius` target edges in
// the tangent plane at vertex `centre`.
static FeatureLinePath sweepLoop(const Session& s, int centre, double radius) {
  const double h = 1.0 / s.state.map.scale;
  auto c = OpenMesh::make_smart(s.mesh.vertex_handle(centre), s.mesh);
  Vec3 n(0, 0, 0);
  for (auto f : c.faces()) n += s.geometry.frames[f.idx()].n * s.geometry.frames[f.idx()].area;
  n.normalize();
  const Vec3 axis = std::fabs(n[1]) < 0.9 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
  const Vec3 t = cross(n, axis).normalized(), b = cross(n, t);
  return snapLoop(s.mesh, ellipse(s.mesh.point(c), t, b, n, radius * h, radius * h, 96, 0.01 * h), h);
}

// Small loops (3.5 target edges, bench_edit --loop-sweep 40 at 2000 quads) that the
// circle placement of their quarters could not take: on spot around vertex 2591 four
// quarters 1.07 edge lengths apart folded (rolled back), around 2372 only three
// vertices lie beyond the band (refused); on kitten around 1449 three quarters folded
// next to the line. Now the cones are spread (2591), merged into two +1/2 (2372), or
// spread inside a wider band (1449): applied, the loop on iso-lines, pure quads, the
// cones where the targets put them, and undo restores the state exactly.
TEST(FeatureLoop, SmallLoopsTheCircleCannotTakeApplyWithOtherPlacements) {
  struct Case {
    const char* mesh;
    int centre;
    int index4;
    const char* placement;
  };
  SessionSettings settings;
  settings.targetFaces = 2000;
  for (const char* mesh : {"spot.obj", "kitten.obj"}) {
    const Session base = createSession(loadTriMesh(quadcage::test::samplePath(mesh)).mesh, settings);
    for (const Case& c : {Case{"spot.obj", 2591, 4, "spread"}, Case{"spot.obj", 2372, 4, "merged"},
                          Case{"kitten.obj", 1449, 3, "inset"}}) {
      if (std::string(c.mesh) != mesh) continue;
      SCOPED_TRACE(std::string(mesh) + ": loop around vertex " + std::to_string(c.centre));
      Session s = base;
      const FeatureLinePath path = sweepLoop(s, c.centre, 3.5);
      ASSERT_TRUE(path.closed);
      const LocalState before = s.state;
      FeatureLineOptions o;
      o.hard = true;
      // Merged is opt-in (defaultLoopPlacements); this loop is the case for it.
      if (std::string(c.placement) == "merged")
        o.loopPlacements = {LoopPlacement::Circle, LoopPlacement::Spread, LoopPlacement::Merged, LoopPlacement::Inset};
      const FeatureLineResult r = applyFeatureLine(s, path, o);
      ASSERT_TRUE(r.loop);
      EXPECT_EQ(r.loopIndex4, c.index4) << r.loopMessage;
      ASSERT_TRUE(r.remesh.success) << r.remesh.message << " / " << r.loopMessage;
      EXPECT_EQ(r.loopPlacement, c.placement) << r.loopMessage;
      EXPECT_EQ(r.remesh.validation.flippedInner, 0);
      EXPECT_LE(isoLineResidual(s.mesh, s.state.map, path.edges), 1e-9) << "every loop edge on an integer iso-line";
      EXPECT_EQ(s.state.nonQuadFaces, 0);
      for (auto f : s.quads.faces()) EXPECT_EQ(s.quads.valence(f), 4u);
      const MapQuality mq = measureMapQuality(s.mesh, s.state.map, s.state.singularVertices);
      EXPECT_LE(mq.seamlessResidual, 1e-9);
      EXPECT_LE(mq.integerResidual, 1e-9);
      EXPECT_EQ(mq.flipped, 0);
      const FieldIndices indices = computeFieldIndices(s.mesh, s.geometry, s.state.field);
      ASSERT_EQ(r.loopSingularities.size(), r.loopSingularIndex4.size());
      for (size_t i = 0; i < r.loopSingularities.size(); ++i)
        EXPECT_EQ(indices.index4[r.loopSingularities[i]], r.loopSingularIndex4[i]) << "vertex " << r.loopSingularities[i];
      int inside4 = 0;
      for (int v : loopInterior(s.mesh, path).vertices) inside4 += indices.index4[v];
      EXPECT_EQ(inside4, c.index4);
      ASSERT_TRUE(undo(s));
      EXPECT_TRUE(identicalStates(s.state, before));
    }
  }
}

// The same spot loop (around 2372) with the default placements: no +-1/2 cone is ever
// placed (the cage gets no valence-2 or valence-6 vertex inside the loop); applied with
// quarters, or rolled back leaving the state exactly as it was.
TEST(FeatureLoop, DefaultPlacementsPutNoHalfIndexConeInASmallLoop) {
  SessionSettings settings;
  settings.targetFaces = 2000;
  Session s = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  const FeatureLinePath path = sweepLoop(s, 2372, 3.5);
  ASSERT_TRUE(path.closed);
  const LocalState before = s.state;
  FeatureLineOptions o;
  o.hard = true;
  const FeatureLineResult r = applyFeatureLine(s, path, o);
  ASSERT_TRUE(r.loop);
  EXPECT_EQ(r.loopIndex4, 4) << r.loopMessage;
  EXPECT_NE(r.loopPlacement, "merged");
  EXPECT_EQ(r.loopMessage.find("+1/2"), std::string::npos) << r.loopMessage;
  for (int i4 : r.loopSingularIndex4) EXPECT_EQ(i4, 1) << r.loopMessage;
  if (r.remesh.success) {
    const FieldIndices indices = computeFieldIndices(s.mesh, s.geometry, s.state.field);
    for (int v : loopInterior(s.mesh, path).vertices) EXPECT_LE(std::abs(indices.index4[v]), 1) << "vertex " << v;
  } else {
    EXPECT_TRUE(identicalStates(s.state, before)) << r.remesh.message;
  }
}

TEST(FeatureLoop, FeatureLinesKeepTheSingularitiesOfTheirRegionNotNextToThem) {
  SessionSettings settings;
  settings.targetFaces = 1000;
  for (bool hard : {false, true}) {
    Session s = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
    const double h = 1.0 / s.state.map.scale;
    // A straight line over the side of the body (as the feature-line tests draw it).
    const int centre = nearestVertex(s.mesh, Vec3(0.47, 0.05, -0.1));
    Vec3 n(0, 0, 0);
    for (auto f : OpenMesh::make_smart(s.mesh.vertex_handle(centre), s.mesh).faces()) n += s.geometry.frames[f.idx()].n;
    n.normalize();
    // Along the field there (a hard line across it would need a map the region cannot give).
    const int f0 = OpenMesh::make_smart(s.mesh.vertex_handle(centre), s.mesh).faces().begin()->idx();
    Vec3 t = directionInFace(s.geometry.frames[f0], s.state.field.theta[f0]);
    t = (t - dot(t, n) * n).normalized();
    std::vector<Vec3> points;
    for (int j = 0; j <= 48; ++j)
      points.push_back(s.mesh.point(s.mesh.vertex_handle(centre)) + (-3 * h + 6 * h * j / 48) * t + 0.02 * h * n);
    SurfaceProjector projector(s.mesh);
    const FeatureLinePath path = snapFeatureLine(s.mesh, projectFeatureLine(s.mesh, projector, points, 5 * h), {});
    std::vector<std::pair<int, int>> before;  // singularities with their index
    for (int v : s.state.singularVertices) before.push_back({v, vertexIndex4(s.mesh, s.geometry, s.state.field, v)});
    FeatureLineOptions o;
    o.hard = hard;
    FeatureLineResult r = applyFeatureLine(s, path, o);
    ASSERT_TRUE(r.remesh.success) << (hard ? "hard: " : "soft: ") << r.remesh.message;
    std::vector<char> inRegion(s.mesh.n_vertices(), 0);
    for (int f : r.remesh.innerFaces)
      for (auto v : OpenMesh::make_smart(s.mesh.face_handle(f), s.mesh).vertices()) inRegion[v.idx()] = 1;
    const std::vector<double> toPath = edgeDistances(s.mesh, path.vertices, h);
    int kept = 0;
    for (auto [v, i4] : before) {
      if (!inRegion[v] || toPath[v] <= h) continue;  // outside: untouched anyway; next to the line: may change
      EXPECT_EQ(vertexIndex4(s.mesh, s.geometry, s.state.field, v), i4) << (hard ? "hard" : "soft") << " line: vertex " << v;
      ++kept;
    }
    EXPECT_GE(kept, 2) << "the region of " << r.remesh.innerFaces.size() << " faces holds unrelated singularities";
  }
}

TEST(FeatureLoop, EraserRemovesTheHardLinesOfItsRegionAndUndoBringsThemBack) {
  SessionSettings settings;
  settings.targetFaces = 1000;
  Session s = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  const double h = 1.0 / s.state.map.scale;
  const int centre = nearestVertex(s.mesh, Vec3(0.47, 0.05, -0.1));
  const int f0 = OpenMesh::make_smart(s.mesh.vertex_handle(centre), s.mesh).faces().begin()->idx();
  const Vec3 n = s.geometry.frames[f0].n;
  const Vec3 t = directionInFace(s.geometry.frames[f0], s.state.field.theta[f0]);
  std::vector<Vec3> points;
  for (int j = 0; j <= 48; ++j)
    points.push_back(s.mesh.point(s.mesh.vertex_handle(centre)) + (-3 * h + 6 * h * j / 48) * t + 0.02 * h * n);
  SurfaceProjector projector(s.mesh);
  const FeatureLinePath path = snapFeatureLine(s.mesh, projectFeatureLine(s.mesh, projector, points, 5 * h), {});
  FeatureLineOptions o;
  o.hard = true;
  ASSERT_TRUE(applyFeatureLine(s, path, o).remesh.success);
  ASSERT_EQ(s.state.constraints.lineEdges(), static_cast<int>(path.edges.size()));
  const LocalState withLine = s.state;
  // The eraser over the middle of the line: its region holds the whole line.
  BrushOptions erase;
  erase.kind = BrushKind::Erase;
  BrushResult r = applyBrush(s, projectStroke(s.mesh, projector, points), erase);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  EXPECT_EQ(r.clearedLineEdges, static_cast<int>(path.edges.size()));
  EXPECT_EQ(s.state.constraints.lineEdges(), 0);
  EXPECT_EQ(s.state.constraints.count(ConstraintSource::FeatureLine), 0) << "the line's directions go with it";
  MapQuality q = measureMapQuality(s.mesh, s.state.map, s.state.singularVertices);
  EXPECT_LE(q.seamlessResidual, 1e-9);
  EXPECT_EQ(q.flipped, 0);
  for (auto f : s.quads.faces()) EXPECT_EQ(s.quads.valence(f), 4u);
  ASSERT_TRUE(undo(s));
  EXPECT_TRUE(identicalStates(s.state, withLine));
  // With clearLines off the eraser keeps the line.
  erase.clearLines = false;
  BrushResult kept = applyBrush(s, projectStroke(s.mesh, projector, points), erase);
  ASSERT_TRUE(kept.remesh.success) << kept.remesh.message;
  EXPECT_EQ(kept.clearedLineEdges, 0);
  EXPECT_EQ(s.state.constraints.lineEdges(), static_cast<int>(path.edges.size()));
}
