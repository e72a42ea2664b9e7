// The comb tool (thesis 3.5): stroke samples by projection, per-sample regression-line
// directions, per-face constraints, the geodesic-radius region, and the comb / erase /
// reparameterize brushes as local remeshing operations. What must hold after a brush:
// everything outside its region is bit for bit what it was, Poincare-Hopf, a seamless
// integral map with a pure-quad extraction, and the field in the stroke's faces runs
// along the stroke (hard constraints: 1e-9 rad mod 90 degrees; the constraint itself
// within 10 degrees of the stroke's local chord).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "comb/CombTool.h"
#include "local/LocalCutGraph.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"

using namespace quadcage;

namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Vec3 faceCentroid(const TriMesh& mesh, int f) {
  Vec3 c(0, 0, 0);
  for (auto v : mesh.fv_range(mesh.face_handle(f))) c += mesh.point(v) / 3.0;
  return c;
}

// Angle between two directions as lines (mod pi), in [0, pi/2].
double lineAngle(const Vec3& a, const Vec3& b) {
  return std::atan2(cross(a, b).norm(), std::fabs(dot(a, b)));  // acos loses half the digits near 0
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5):
// the brute-force reference for the AABB tree.
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  Vec3 bp = p - b;
  double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  Vec3 cp = p - c;
  double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  double denom = 1 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double bruteForceDistance(const TriMesh& mesh, const Vec3& p) {
  double best = 1e300;
  for (auto f : mesh.faces()) {
    auto h = f.halfedge();
    Vec3 q = closestOnTriangle(p, mesh.point(h.from()), mesh.point(h.to()), mesh.point(h.next().to()));
    best = std::min(best, (q - p).norm());
  }
  return best;
}

std::vector<SurfaceSample> project(const TriMesh& mesh, const std::vector<Vec3>& points) {
  SurfaceProjector projector(mesh);
  return projectStroke(mesh, projector, points);
}

struct Fixture {
  TriMesh mesh;
  FieldStage stage;
  MiqOptions miq;
  LocalState state;
};

Fixture setupSample(const char* name, int targetFaces = 2500) {
  Fixture s;
  s.mesh = loadTriMesh(quadcage::test::samplePath(name)).mesh;
  s.stage = runFieldStage(s.mesh, {});
  s.miq.targetFaces = targetFaces;
  MapStage map = runMapStage(s.mesh, s.stage, s.miq, false);
  s.state = makeLocalState(s.stage, map);
  QuadExtractionStage quads = runQuadExtraction(s.mesh, s.state.map);
  s.state.nonQuadFaces = quads.report.stats.nonQuads;
  s.state.extractionClean = quads.report.clean();
  return s;
}

// A straight 3D stroke from vertex v along a tangent direction (turned by `turn` from
// the direction to its first neighbour), `length` long, 4 points per target edge;
// lifted off the surface along the normal (the projection brings it back).
std::vector<Vec3> strokeFrom(const TriMesh& mesh, const SurfaceGeometry& g, int vertex, double turn, double length,
                             double edge) {
  auto v = OpenMesh::make_smart(mesh.vertex_handle(vertex), mesh);
  Vec3 n(0, 0, 0);
  for (auto f : v.faces()) n += g.frames[f.idx()].n;
  n.normalize();
  Vec3 a = mesh.point(v.outgoing_halfedges().begin()->to()) - mesh.point(v);
  a = (a - dot(a, n) * n).normalized();
  Vec3 b = cross(n, a);
  Vec3 t = std::cos(turn) * a + std::sin(turn) * b;
  std::vector<Vec3> points;
  const int m = static_cast<int>(std::ceil(length / (edge / 4)));
  for (int j = 0; j <= m; ++j) points.push_back(mesh.point(v) + t * (length * j / m) + n * (0.05 * edge));
  return points;
}

void expectOutsideUnchanged(const TriMesh& mesh, const LocalState& before, const LocalState& after,
                            const std::vector<int>& innerFaces) {
  std::vector<char> inner(mesh.n_faces(), 0);
  for (int f : innerFaces) inner[f] = 1;
  int faces = 0, edges = 0, corners = 0;
  for (auto f : mesh.faces())
    if (!inner[f.idx()])
      faces += !sameBits(before.field.theta[f.idx()], after.field.theta[f.idx()]) ||
               !sameBits(before.combed.theta[f.idx()], after.combed.theta[f.idx()]);
  for (auto e : mesh.edges()) {
    bool touches = (!e.h0().is_boundary() && inner[e.h0().face().idx()]) ||
                   (!e.h1().is_boundary() && inner[e.h1().face().idx()]);
    if (touches) continue;
    edges += before.field.periodJump[e.idx()] != after.field.periodJump[e.idx()] ||
             before.combed.periodJump[e.idx()] != after.combed.periodJump[e.idx()] ||
             before.cut.edgeKind[e.idx()] != after.cut.edgeKind[e.idx()];
  }
  for (auto h : mesh.halfedges())
    if (!h.is_boundary() && !inner[h.face().idx()])
      corners += !sameBits(before.map.cornerUv[h.idx()][0], after.map.cornerUv[h.idx()][0]) ||
                 !sameBits(before.map.cornerUv[h.idx()][1], after.map.cornerUv[h.idx()][1]);
  EXPECT_EQ(faces, 0) << "faces outside with another angle";
  EXPECT_EQ(edges, 0) << "edges outside with another period jump or cut flag";
  EXPECT_EQ(corners, 0) << "corners outside with another uv";
}

void expectValidState(const Fixture& s, const LocalState& state, const std::string& what) {
  FieldIndices indices = computeFieldIndices(s.mesh, s.stage.geometry, state.field);
  const int euler = static_cast<int>(s.mesh.n_vertices()) - static_cast<int>(s.mesh.n_edges()) +
                    static_cast<int>(s.mesh.n_faces());
  EXPECT_NEAR(indices.indexSum, euler, 1e-6) << what << ": Poincare-Hopf";
  CutValidity cut = checkCutGraph(s.mesh, state.cut, state.singularVertices);
  EXPECT_TRUE(cut.valid) << what << ": " << cut.message;
  MapQuality q = measureMapQuality(s.mesh, state.map, state.singularVertices);
  EXPECT_LE(q.seamlessResidual, 1e-9) << what;
  EXPECT_LE(q.integerResidual, 1e-9) << what;
  EXPECT_EQ(q.flipped, 0) << what;
  QuadExtractionStage quads = runQuadExtraction(s.mesh, state.map);
  EXPECT_TRUE(quads.report.clean()) << what;
  EXPECT_EQ(quads.report.stats.nonQuads, 0) << what;
}

BrushOptions brushOptions(const Fixture& s, BrushKind kind) {
  BrushOptions o;
  o.kind = kind;
  o.remesh.param.miq = s.miq;
  return o;
}

int userConstraintsIn(const LocalState& state, const std::vector<int>& faces, size_t nf) {
  std::vector<char> in(nf, 0);
  for (int f : faces) in[f] = 1;
  int n = 0;
  for (const FaceDirection& d : state.constraints.directions) n += d.source == ConstraintSource::User && in[d.face];
  return n;
}

}  // namespace

TEST(StrokeSamples, ProjectsToTheClosestSurfacePoint) {
  TriMesh mesh = test::makeCubeSurface(8, true);
  std::vector<Vec3> points;
  for (int i = 0; i <= 40; ++i) {
    double a = 0.02 * i;
    points.push_back(1.3 * Vec3(std::cos(a), std::sin(a), 0.1));
  }
  points.push_back(points.back());  // a repeated point is merged
  std::vector<SurfaceSample> samples = project(mesh, points);
  SurfaceGeometry g = computeSurfaceGeometry(mesh);
  ASSERT_EQ(samples.size(), 41u);
  for (size_t i = 0; i < samples.size(); ++i) {
    Vec3 p = samplePoint(mesh, samples[i]);
    const FaceFrame& fr = g.frames[samples[i].face];
    EXPECT_LT(std::fabs(dot(p - fr.origin, fr.n)), 1e-12) << "on the face plane";
    for (double b : samples[i].bary) EXPECT_GE(b, -1e-12);
    EXPECT_NEAR((p - points[i]).norm(), bruteForceDistance(mesh, points[i]), 1e-12) << "sample " << i;
  }
  EXPECT_THROW(project(mesh, {Vec3(0, 0, std::nan(""))}), std::invalid_argument);
}

TEST(StrokeDirections, StraightStrokeOnAPlane) {
  TriMesh mesh = test::makeGridPatch(20);
  SurfaceGeometry g = computeSurfaceGeometry(mesh);
  const Vec3 from(0.1, 0.2, 0.3), dir = Vec3(0.8, 0.4, 0).normalized();
  std::vector<Vec3> points;
  for (int i = 0; i <= 60; ++i) points.push_back(from + dir * (0.012 * i));
  std::vector<SurfaceSample> samples = project(mesh, points);
  std::vector<SampleDirection> d = strokeSampleDirections(mesh, g, samples);
  ASSERT_EQ(d.size(), samples.size());
  for (const SampleDirection& s : d) {
    ASSERT_TRUE(s.valid);
    Vec3 t = directionInFace(g.frames[s.face], s.theta);
    EXPECT_GT(dot(t, dir), 1 - 1e-12) << "along the drawing order";
  }
  std::vector<FaceDirection> c = strokeConstraints(g, d);
  EXPECT_GT(c.size(), 10u);
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i].source, ConstraintSource::User);
    if (i > 0) EXPECT_LT(c[i - 1].face, c[i].face);
    EXPECT_GE(c[i].theta, 0);
    EXPECT_LT(c[i].theta, M_PI_2);
    EXPECT_LT(std::fabs(std::remainder(c[i].theta - angleInFace(g.frames[c[i].face], dir), M_PI_2)), 1e-8);
  }
}

TEST(StrokeDirections, CurvedStrokeOnAPlaneIsTangent) {
  // Equally spaced samples on a circle: the regression line of a symmetric window is
  // the tangent at its middle sample.
  TriMesh mesh = test::makeGridPatch(30);
  SurfaceGeometry g = computeSurfaceGeometry(mesh);
  const Vec3 c(0.5, 0.5, 0);
  std::vector<Vec3> points;
  for (int i = 0; i <= 80; ++i) {
    double a = 0.02 * i;
    points.push_back(c + 0.35 * Vec3(std::cos(a), std::sin(a), 0));
  }
  std::vector<SurfaceSample> samples = project(mesh, points);
  ASSERT_EQ(samples.size(), points.size());
  std::vector<SampleDirection> d = strokeSampleDirections(mesh, g, samples, 5);
  double worst = 0;
  for (size_t i = 5; i + 5 < d.size(); ++i) {
    double a = 0.02 * i;
    Vec3 tangent(-std::sin(a), std::cos(a), 0);
    Vec3 t = directionInFace(g.frames[d[i].face], d[i].theta);
    EXPECT_GT(dot(t, tangent), 0) << "along the drawing order";
    worst = std::max(worst, lineAngle(t, tangent));
  }
  EXPECT_LT(worst, 1e-9);
  // k = 0 has no neighbours: no line.
  for (const SampleDirection& s : strokeSampleDirections(mesh, g, samples, 0)) EXPECT_FALSE(s.valid);
}

TEST(StrokeDirections, GreatAndSmallCircleOnASphere) {
  TriMesh mesh = test::makeCubeSurface(16, true);
  SurfaceGeometry g = computeSurfaceGeometry(mesh);
  for (double latitude : {0.0, 0.6}) {
    std::vector<Vec3> points;
    for (int i = 0; i <= 120; ++i) {
      double a = 0.01 * i;
      points.push_back(1.02 * Vec3(std::cos(latitude) * std::cos(a), std::cos(latitude) * std::sin(a), std::sin(latitude)));
    }
    std::vector<SurfaceSample> samples = project(mesh, points);
    std::vector<SampleDirection> d = strokeSampleDirections(mesh, g, samples, 5);
    double worst = 0;
    for (size_t i = 0; i < d.size(); ++i) {
      ASSERT_TRUE(d[i].valid);
      Vec3 p = samplePoint(mesh, samples[i]);
      Vec3 tangent = cross(Vec3(0, 0, 1), p);  // along the circle of latitude
      const Vec3& n = g.frames[d[i].face].n;
      tangent = (tangent - dot(tangent, n) * n).normalized();
      Vec3 t = directionInFace(g.frames[d[i].face], d[i].theta);
      EXPECT_GT(dot(t, tangent), 0);
      worst = std::max(worst, lineAngle(t, tangent));
    }
    std::cout << "[ sphere ] latitude " << latitude << ": worst direction error " << worst * 180 / M_PI << " deg\n";
    EXPECT_LT(worst, 3.0 * M_PI / 180) << "latitude " << latitude;
  }
}

TEST(StrokeRegion, FacesWithinTheRadiusAndNoneOutside) {
  TriMesh mesh = test::makeGridPatch(40);
  std::vector<Vec3> points;
  for (int i = 0; i <= 30; ++i) points.push_back(Vec3(0.3 + 0.01 * i, 0.4 + 0.005 * i, 0));
  std::vector<SurfaceSample> samples = project(mesh, points);
  const double r = 0.15;
  StrokeRegion region = strokeRegion(mesh, samples, r);
  std::vector<char> in(mesh.n_faces(), 0);
  for (int f : region.faces) in[f] = 1;
  for (int f : region.pathFaces) EXPECT_TRUE(in[f]);
  std::vector<Vec3> path;
  for (int f : region.pathFaces) path.push_back(faceCentroid(mesh, f));
  int inside = 0;
  for (auto f : mesh.faces()) {
    double euclid = 1e300;
    for (const Vec3& p : path) euclid = std::min(euclid, (faceCentroid(mesh, f.idx()) - p).norm());
    // A dual path is never shorter than the straight line; on this grid it is at most
    // sqrt(2) + a face longer.
    if (in[f.idx()]) {
      EXPECT_LE(euclid, r + 1e-12) << "face " << f.idx();
      EXPECT_LE(region.distance[f.idx()], r);
      ++inside;
    } else {
      EXPECT_GT(euclid, r / std::sqrt(2.0) - 0.03) << "face " << f.idx() << " near the stroke left out";
    }
  }
  EXPECT_GT(inside, 300);
  EXPECT_EQ(strokeRegion(mesh, samples, 0).faces, region.pathFaces) << "radius 0: the path faces";
}

class CombStroke : public ::testing::TestWithParam<const char*> {};

TEST_P(CombStroke, ChangesOnlyTheRegionAndFollowsTheStroke) {
  Fixture s = setupSample(GetParam());
  ASSERT_TRUE(s.state.extractionClean);
  const double h = 1.0 / s.state.map.scale;
  const int vertex = static_cast<int>(s.mesh.n_vertices() / 2);
  // The stroke runs at 30 degrees to the field there: the comb has to turn it.
  std::vector<Vec3> points = strokeFrom(s.mesh, s.stage.geometry, vertex, 0.5, 6 * h, h);
  std::vector<SurfaceSample> samples = project(s.mesh, points);
  LocalState state = s.state;
  BrushResult r = applyBrush(s.mesh, s.stage.geometry, state, samples, brushOptions(s, BrushKind::Comb));
  std::cout << "[ comb ] " << GetParam() << ": " << r.remesh.message << "; " << samples.size() << " samples, "
            << r.directions.size() << " constrained faces, region " << r.region.faces.size() << " faces (radius "
            << r.radius << "); s: field " << r.remesh.seconds.field << " cut " << r.remesh.seconds.cut << " param "
            << r.remesh.seconds.param << " extraction " << r.remesh.seconds.extraction << "\n";
  EXPECT_DOUBLE_EQ(r.radius, 12 * h);
  ASSERT_TRUE(r.remesh.success) << r.remesh.message;
  std::vector<int> inner = growFaces(s.mesh, r.region.faces, r.remesh.grown * 2);
  if (r.remesh.grown == 0) inner = r.region.faces;
  expectOutsideUnchanged(s.mesh, s.state, state, inner);
  expectValidState(s, state, GetParam());
  EXPECT_TRUE(diffStates(s.state, state).constraintsChanged);
  // The field in the stroke's faces: the constraint (hard) to 1e-9 mod 90 degrees, and
  // the constraint along the stroke's chord through the face to 10 degrees.
  std::vector<Vec3> sp;
  for (const SurfaceSample& x : samples) sp.push_back(samplePoint(s.mesh, x));
  double worst = 0;
  for (const FaceDirection& d : r.directions) {
    EXPECT_LT(std::fabs(std::remainder(state.field.theta[d.face] - d.theta, M_PI_2)), 1e-9);
    size_t i = 0;
    while (samples[i].face != d.face) ++i;
    Vec3 chord = sp[std::min(sp.size() - 1, i + 2)] - sp[i >= 2 ? i - 2 : 0];
    const Vec3& n = s.stage.geometry.frames[d.face].n;
    chord -= dot(chord, n) * n;
    double a = std::remainder(angleInFace(s.stage.geometry.frames[d.face], chord) - d.theta, M_PI_2);
    worst = std::max(worst, std::fabs(a));
  }
  std::cout << "[ comb ] worst constraint vs chord " << worst * 180 / M_PI << " deg\n";
  EXPECT_LT(worst, 10 * M_PI / 180);
}

INSTANTIATE_TEST_SUITE_P(Samples, CombStroke, ::testing::Values("spot.obj", "kitten.obj"));

TEST(CombBrushes, KeepOrClearEarlierConstraintsEraseAndReparameterize) {
  Fixture s = setupSample("spot.obj");
  const double h = 1.0 / s.state.map.scale;
  const int vertex = static_cast<int>(s.mesh.n_vertices() / 2);
  std::vector<SurfaceSample> first = project(s.mesh, strokeFrom(s.mesh, s.stage.geometry, vertex, 0.5, 6 * h, h));
  std::vector<SurfaceSample> second = project(s.mesh, strokeFrom(s.mesh, s.stage.geometry, vertex, 0.5 + M_PI_2 / 2, 6 * h, h));
  LocalState base = s.state;
  BrushResult a = applyBrush(s.mesh, s.stage.geometry, base, first, brushOptions(s, BrushKind::Comb));
  ASSERT_TRUE(a.remesh.success) << a.remesh.message;
  const int firstCount = static_cast<int>(a.directions.size());

  // Keep: the first stroke's constraints stay wherever the second has none.
  LocalState kept = base;
  BrushResult k = applyBrush(s.mesh, s.stage.geometry, kept, second, brushOptions(s, BrushKind::Comb));
  ASSERT_TRUE(k.remesh.success) << k.remesh.message;
  std::vector<char> secondFace(s.mesh.n_faces(), 0);
  for (const FaceDirection& d : k.directions) secondFace[d.face] = 1;
  int overlap = 0;
  for (const FaceDirection& d : a.directions) overlap += secondFace[d.face];
  EXPECT_EQ(s.state.constraints.count(ConstraintSource::User), 0);
  EXPECT_EQ(kept.constraints.count(ConstraintSource::User), firstCount + static_cast<int>(k.directions.size()) - overlap);

  // Clear: only the second stroke's constraints remain in its region.
  LocalState cleared = base;
  BrushOptions clear = brushOptions(s, BrushKind::Comb);
  clear.keepConstraints = false;
  BrushResult c = applyBrush(s.mesh, s.stage.geometry, cleared, second, clear);
  ASSERT_TRUE(c.remesh.success) << c.remesh.message;
  EXPECT_EQ(c.clearedConstraints, firstCount) << "the first stroke lies inside the second's region";
  EXPECT_EQ(cleared.constraints.count(ConstraintSource::User), static_cast<int>(c.directions.size()));
  EXPECT_EQ(cleared.constraints.count(ConstraintSource::Boundary), base.constraints.count(ConstraintSource::Boundary));
  EXPECT_EQ(cleared.constraints.count(ConstraintSource::Curvature), base.constraints.count(ConstraintSource::Curvature));

  // Erase: no User constraint left in the region, the rest untouched, a valid state.
  LocalState erased = kept;
  BrushOptions erase = brushOptions(s, BrushKind::Erase);
  erase.radius = 3 * h;
  BrushResult e = applyBrush(s.mesh, s.stage.geometry, erased, first, erase);
  ASSERT_TRUE(e.remesh.success) << e.remesh.message;
  EXPECT_GT(e.clearedConstraints, 0);
  EXPECT_EQ(userConstraintsIn(erased, e.region.faces, s.mesh.n_faces()), 0);
  EXPECT_EQ(erased.constraints.count(ConstraintSource::User) + e.clearedConstraints,
            kept.constraints.count(ConstraintSource::User));
  EXPECT_TRUE(e.directions.empty());
  expectOutsideUnchanged(s.mesh, kept, erased, e.remesh.grown ? growFaces(s.mesh, e.region.faces, 2 * e.remesh.grown) : e.region.faces);
  expectValidState(s, erased, "erase");

  // Reparameterize: constraints bit-identical, only the region recomputed.
  LocalState reparam = kept;
  BrushOptions re = brushOptions(s, BrushKind::Reparameterize);
  re.radius = 4 * h;
  BrushResult p = applyBrush(s.mesh, s.stage.geometry, reparam, second, re);
  ASSERT_TRUE(p.remesh.success) << p.remesh.message;
  EXPECT_FALSE(diffStates(kept, reparam).constraintsChanged);
  EXPECT_EQ(p.clearedConstraints, 0);
  expectOutsideUnchanged(s.mesh, kept, reparam, p.remesh.grown ? growFaces(s.mesh, p.region.faces, 2 * p.remesh.grown) : p.region.faces);
  expectValidState(s, reparam, "reparameterize");

  EXPECT_THROW(applyBrush(s.mesh, s.stage.geometry, reparam, {}, re), std::invalid_argument);
}
