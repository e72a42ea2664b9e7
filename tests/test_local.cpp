// Local remeshing (thesis ch. 3): the local field, cut graph and map, and the
// validate / grow / rollback operation. What must hold: a region of all faces is the
// global pipeline; after a local operation everything outside the region is bit for
// bit what it was, the field still satisfies Poincare-Hopf, the map is seamless with
// integral singularities and extracts to pure quads; impossible operations (thesis
// figs 4.6-4.8) leave the state exactly as it was and say why.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <memory>
#include <set>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "local/LocalRemesh.h"
#include "param/MapSize.h"
#include "local/LocalResiduals.h"
#include "local/SlottedMatrix.h"
#include "mesh/MeshIO.h"
#include "quality/MapQuality.h"
#include "param/Combing.h"

using namespace quadcage;

namespace {

struct Fixture {
  TriMesh mesh;
  FieldStage stage;
  MiqOptions miq;
  MapStage map;
  LocalState state;
};

Fixture setup(TriMesh mesh, int targetFaces = 1500) {
  Fixture s;
  s.mesh = std::move(mesh);
  s.stage = runFieldStage(s.mesh, {});
  s.miq.targetFaces = targetFaces;
  s.map = runMapStage(s.mesh, s.stage, s.miq, false);
  s.state = makeLocalState(s.stage, s.map);
  QuadExtractionStage quads = runQuadExtraction(s.mesh, s.state.map);
  s.state.nonQuadFaces = quads.report.stats.nonQuads;
  s.state.extractionClean = quads.report.clean();
  std::cout << "[ global ] " << s.mesh.n_faces() << " faces: " << s.stage.singularVertices.size()
            << " singularities, flipped " << s.map.miq.flipped << ", extraction " << (s.state.extractionClean ? "clean" : "NOT clean")
            << " (" << s.state.nonQuadFaces << " non-quads)\n";
  return s;
}

Fixture setupSample(const char* name, int targetFaces = 2500) {
  return setup(loadTriMesh(quadcage::test::samplePath(name)).mesh, targetFaces);
}

LocalRemeshOptions remeshOptions(const Fixture& s, std::vector<int> faces) {
  LocalRemeshOptions o;
  o.innerFaces = std::move(faces);
  o.param.miq = s.miq;
  return o;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Everything outside the region (faces not inner, edges without an inner face, corners
// of faces not inner) is bit-identical.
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

int eulerCharacteristic(const TriMesh& mesh) {
  return static_cast<int>(mesh.n_vertices()) - static_cast<int>(mesh.n_edges()) + static_cast<int>(mesh.n_faces());
}

// The state is a valid one: Poincare-Hopf, a valid cut, a seamless integral flip-free
// map, pure quads.
// A baseline that does not extract clean (camelhead's global map) must not get worse:
// no more non-quads, and no extraction defect in or around the region.
void expectValidState(const Fixture& s, const LocalState& state, const std::string& what,
                      const std::vector<int>* regionFaces = nullptr) {
  FieldIndices indices = computeFieldIndices(s.mesh, s.stage.geometry, state.field);
  EXPECT_NEAR(indices.indexSum, eulerCharacteristic(s.mesh), 1e-6) << what;
  CutValidity cut = checkCutGraph(s.mesh, state.cut, state.singularVertices);
  EXPECT_TRUE(cut.valid) << what << ": " << cut.message;
  MapQuality q = measureMapQuality(s.mesh, state.map, state.singularVertices);
  EXPECT_LE(q.seamlessResidual, 1e-9) << what;
  EXPECT_LE(q.integerResidual, 1e-9) << what;
  QuadExtractionStage quads = runQuadExtraction(s.mesh, state.map);
  if (s.state.extractionClean) {
    EXPECT_TRUE(quads.report.clean()) << what << ": " << quads.report.stats.nonQuads << " non-quads";
    EXPECT_EQ(quads.report.stats.nonQuads, 0) << what;
  } else {
    ASSERT_NE(regionFaces, nullptr) << what << ": the baseline must extract clean";
    EXPECT_LE(quads.report.stats.nonQuads, s.state.nonQuadFaces) << what;
    Region region = makeRegion(s.mesh, *regionFaces);
    int defects = 0;
    for (int f : quads.report.defectTriangles) defects += region.faceRole[f] != RegionRole::None;
    EXPECT_EQ(defects, 0) << what << ": extraction defects in or around the region";
  }
}

// A face near the centroid of the mesh's vertices with the largest |x| (a far spot).
int faceNear(const TriMesh& mesh, const Vec3& point) {
  int best = 0;
  double bestDistance = 1e300;
  for (auto f : mesh.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : f.vertices()) c += mesh.point(v) / 3.0;
    double d = (c - point).sqrnorm();
    if (d < bestDistance) bestDistance = d, best = f.idx();
  }
  return best;
}

// The direction constraint change: the faces within `rings` of `center` turned by
// `angle` from the current field.
std::vector<FaceDirection> turnedDirections(const TriMesh& mesh, const LocalState& state, int center, int rings,
                                            double angle) {
  std::vector<FaceDirection> d;
  for (int f : growFaces(mesh, {center}, rings)) d.push_back({f, state.field.theta[f] + angle, ConstraintSource::User});
  return d;
}

int regionSingularities(const TriMesh& mesh, const std::vector<int>& singular, const std::vector<int>& faces) {
  Region r = makeRegion(mesh, faces);
  int n = 0;
  for (int v : singular) n += r.isRegionVertex[v];
  return n;
}

}  // namespace

// The stiffening rounds' re-assembly: the same matrix as setFromTriplets, bit for bit,
// also where the summation order of repeated entries decides the result (1e16 + 1 - 1e16)
// and for a negative zero written first.
TEST(SlottedMatrix, ReassemblyIsSetFromTripletsBitForBit) {
  std::srand(7);
  const int size = 40;
  std::vector<Eigen::Triplet<double>> triplets;
  for (int t = 0; t < 2000; ++t) triplets.emplace_back(std::rand() % size, std::rand() % size, 1.0);
  for (int t = 0; t < 3; ++t) triplets.emplace_back(5, 7, 1.0);  // an entry whose sum depends on its order
  triplets.emplace_back(size, size, 1.0);                        // an entry of one triplet
  SlottedMatrix slotted;
  slotted.build(size + 1, size + 1, triplets);
  ASSERT_TRUE(slotted.built());
  ASSERT_EQ(slotted.triplets(), triplets.size());
  for (int round = 0; round < 3; ++round) {
    std::vector<Eigen::Triplet<double>> next;
    for (size_t t = 0; t < triplets.size(); ++t) {
      double value = (std::rand() - RAND_MAX / 2) * std::ldexp(1.0, std::rand() % 80 - 40);
      if (t + 4 == triplets.size()) value = 1e16;
      if (t + 3 == triplets.size()) value = 1.0;
      if (t + 2 == triplets.size()) value = -1e16;
      if (t + 1 == triplets.size()) value = -0.0;
      next.emplace_back(triplets[t].row(), triplets[t].col(), value);
      slotted.set(t, value);
    }
    Eigen::SparseMatrix<double> reference(size + 1, size + 1);
    reference.setFromTriplets(next.begin(), next.end());
    const Eigen::SparseMatrix<double>& A = slotted.matrix();
    ASSERT_EQ(A.nonZeros(), reference.nonZeros());
    ASSERT_EQ(std::memcmp(A.outerIndexPtr(), reference.outerIndexPtr(), sizeof(int) * (size + 2)), 0);
    ASSERT_EQ(std::memcmp(A.innerIndexPtr(), reference.innerIndexPtr(), sizeof(int) * A.nonZeros()), 0);
    EXPECT_EQ(std::memcmp(A.valuePtr(), reference.valuePtr(), sizeof(double) * A.nonZeros()), 0) << "round " << round;
    EXPECT_TRUE(std::signbit(A.coeff(size, size)));
  }
}

TEST(LocalField, WholeMeshRegionIsTheGlobalField) {
  Fixture s = setupSample("kitten.obj");
  std::vector<int> all(s.mesh.n_faces());
  for (int f = 0; f < static_cast<int>(all.size()); ++f) all[f] = f;
  Region region = makeRegion(s.mesh, all);
  LocalFieldResult field = computeLocalCrossField(s.mesh, s.stage.geometry, region, s.stage.constraints, s.state.field);
  EXPECT_EQ(field.solve.field.theta, s.stage.field.field.theta);
  EXPECT_EQ(field.solve.field.periodJump, s.stage.field.field.periodJump);
}

TEST(LocalField, OuterRingAndOuterJumpsFixedBoundaryJumpsFree) {
  Fixture s = setupSample("spot.obj");
  int center = faceNear(s.mesh, s.mesh.point(s.mesh.vertex_handle(0)));
  std::vector<int> faces = growFaces(s.mesh, {center}, 6);
  Region region = makeRegion(s.mesh, faces);
  FieldConstraints constraints = s.state.constraints;
  for (const FaceDirection& d : turnedDirections(s.mesh, s.state, center, 1, 0.5)) constraints.directions.push_back(d);
  LocalFieldResult field = computeLocalCrossField(s.mesh, s.stage.geometry, region, constraints, s.state.field);
  for (int f : region.outerFaces) EXPECT_TRUE(sameBits(field.solve.field.theta[f], s.state.field.theta[f]));
  for (int e : region.outerEdges) EXPECT_EQ(field.solve.field.periodJump[e], s.state.field.periodJump[e]);
  int changed = 0;
  for (int f : region.innerFaces) changed += !sameBits(field.solve.field.theta[f], s.state.field.theta[f]);
  EXPECT_GT(changed, 0);
  // Every fixed face (outer ring + the solver's own fixed faces) is a root of the
  // Voronoi forest: no gauge face is added when the region has an outer ring.
  EXPECT_EQ(field.solve.gaugeFaces, 0);
  EXPECT_EQ(field.solve.realVariables, static_cast<int>(region.innerFaces.size()) -
                                           (field.solve.fixedFaces - static_cast<int>(s.mesh.n_faces() - region.innerFaces.size())));
  EXPECT_EQ(field.regionIndex4After, field.regionIndex4Before) << "the boundary fixes the index sum of the region";
}

TEST(LocalField, RegionOnlyIndicesGiveTheSameResult) {
  // With the current singular vertices the indices are recomputed on the region only
  // (FieldScope::nearScopeOnly): field, singular vertices and region counts must be
  // those of the whole-mesh index pass, for a comb that moves singularities, also at a
  // mesh boundary (camelhead: boundary indices are reals summed in fan order).
  for (const char* name : {"spot.obj", "camelhead.obj"}) {
    Fixture s = setupSample(name);
    auto centreVertex = s.mesh.vertex_handle(s.mesh.n_vertices() / 3);
    for (auto v : s.mesh.vertices())
      if (s.mesh.is_boundary(v)) {
        centreVertex = v;
        break;
      }
    int center = faceNear(s.mesh, s.mesh.point(centreVertex));
    Region region = makeRegion(s.mesh, growFaces(s.mesh, {center}, 8));
    FieldConstraints constraints = s.state.constraints;
    for (const FaceDirection& d : turnedDirections(s.mesh, s.state, center, 2, 0.6)) constraints.directions.push_back(d);
    LocalFieldResult full = computeLocalCrossField(s.mesh, s.stage.geometry, region, constraints, s.state.field);
    LocalFieldResult near =
        computeLocalCrossField(s.mesh, s.stage.geometry, region, constraints, s.state.field, {}, &s.state.singularVertices);
    ASSERT_EQ(full.solve.field.theta.size(), near.solve.field.theta.size());
    for (size_t f = 0; f < full.solve.field.theta.size(); ++f)
      ASSERT_TRUE(sameBits(full.solve.field.theta[f], near.solve.field.theta[f])) << name << " face " << f;
    EXPECT_EQ(full.solve.field.periodJump, near.solve.field.periodJump) << name;
    EXPECT_EQ(full.singularVertices, near.singularVertices) << name;
    EXPECT_EQ(full.regionSingularitiesBefore, near.regionSingularitiesBefore) << name;
    EXPECT_EQ(full.regionSingularitiesAfter, near.regionSingularitiesAfter) << name;
    EXPECT_EQ(full.regionIndex4After, near.regionIndex4After) << name;
    for (int v : region.vertices) EXPECT_EQ(full.solve.indices.index4[v], near.solve.indices.index4[v]) << name;
    if (std::string(name) == "camelhead.obj") EXPECT_TRUE(region.touchesMeshBoundary);
  }
}

TEST(LocalField, WholeComponentGetsOneGaugeFace) {
  // Two tori, the region covers all of the first: no outer faces there, no constraint
  // (a torus of revolution has no curvature constraint set here: constraints empty).
  TriMesh mesh = quadcage::test::makeTorus(2.0, 0.7, 24, 12);
  const int first = static_cast<int>(mesh.n_faces());
  TriMesh other = quadcage::test::makeTorus(2.0, 0.7, 24, 12);
  std::vector<TriMesh::VertexHandle> map;
  for (auto v : other.vertices()) map.push_back(mesh.add_vertex(other.point(v) + Vec3(10, 0, 0)));
  for (auto f : other.faces()) {
    std::vector<TriMesh::VertexHandle> vs;
    for (auto v : f.vertices()) vs.push_back(map[v.idx()]);
    mesh.add_face(vs);
  }
  SurfaceGeometry geometry = computeSurfaceGeometry(mesh);
  CrossFieldResult global = computeCrossField(mesh, geometry, {}, {});
  std::vector<int> faces(first);
  for (int f = 0; f < first; ++f) faces[f] = f;
  Region region = makeRegion(mesh, faces);
  ASSERT_FALSE(region.componentHasOuterFaces[0]);
  LocalFieldResult field = computeLocalCrossField(mesh, geometry, region, {}, global.field);
  EXPECT_EQ(field.solve.gaugeFaces, 1);
  for (int f = first; f < static_cast<int>(mesh.n_faces()); ++f)
    EXPECT_TRUE(sameBits(field.solve.field.theta[f], global.field.theta[f]));
}

TEST(LocalCut, WholeMeshRegionIsTheGlobalCut) {
  for (const char* name : {"spot.obj", "kitten.obj", "fertility.obj"}) {
    Fixture s = setupSample(name);
    std::vector<int> all(s.mesh.n_faces());
    for (int f = 0; f < static_cast<int>(all.size()); ++f) all[f] = f;
    Region region = makeRegion(s.mesh, all);
    LocalCutResult cut = computeLocalCutGraph(s.mesh, s.stage.geometry, region, s.state.cut, s.state.singularVertices);
    EXPECT_EQ(cut.cut.edgeKind, s.state.cut.edgeKind) << name;
    EXPECT_EQ(cut.joinedComponents, 0) << name;
  }
}

TEST(LocalCut, ValidAfterMovedSingularities) {
  for (const char* name : {"spot.obj", "kitten.obj", "fertility.obj", "torus.obj"}) {
    Fixture s = setupSample(name);
    int center = faceNear(s.mesh, s.mesh.point(s.mesh.vertex_handle(s.mesh.n_vertices() / 3)));
    std::vector<int> faces = growFaces(s.mesh, {center}, 8);
    Region region = makeRegion(s.mesh, faces);
    FieldConstraints constraints = s.state.constraints;
    for (const FaceDirection& d : turnedDirections(s.mesh, s.state, center, 2, 0.6)) constraints.directions.push_back(d);
    LocalFieldResult field = computeLocalCrossField(s.mesh, s.stage.geometry, region, constraints, s.state.field);
    LocalCutResult cut = computeLocalCutGraph(s.mesh, s.stage.geometry, region, s.state.cut, field.singularVertices);
    CutValidity validity = checkCutGraph(s.mesh, cut.cut, field.singularVertices);
    EXPECT_TRUE(validity.valid) << name << ": " << validity.message;
    EXPECT_EQ(cut.unreachedComponents, 0) << name;
    for (int e : region.outerEdges) EXPECT_EQ(cut.cut.edgeKind[e], s.state.cut.edgeKind[e]) << name;
    std::cout << "[ local cut ] " << name << ": cleared " << cut.clearedEdges << ", singularity paths "
              << cut.singularityPathEdges << ", connections " << cut.connectionEdges << " (" << cut.joinedComponents
              << " joins), entry points " << cut.entryPoints << ", cut-mesh parts " << validity.cutMeshComponents << "\n";
  }
}

TEST(LocalRemesh, WholeMeshRegionIsTheGlobalPipeline) {
  Fixture s = setupSample("kitten.obj");
  std::vector<int> all(s.mesh.n_faces());
  for (int f = 0; f < static_cast<int>(all.size()); ++f) all[f] = f;
  LocalState state = s.state;
  LocalRemeshOptions options = remeshOptions(s, all);
  LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_TRUE(r.param.global);
  EXPECT_EQ(state.field.theta, s.state.field.theta);
  EXPECT_EQ(state.field.periodJump, s.state.field.periodJump);
  EXPECT_EQ(state.cut.edgeKind, s.state.cut.edgeKind);
  StateDiff d = diffStates(state, s.state);
  EXPECT_TRUE(d.halfedges.empty()) << d.halfedges.size() << " corners differ";
  EXPECT_TRUE(d.faces.empty());
}

// camelhead's relaxed map is ~15% small at 2000 quads, so the global pipeline scaled h
// (param/MapSize.h): a whole-mesh operation solves at the map's h, not the request's.
TEST(LocalRemesh, WholeMeshRegionKeepsThePrescaledSize) {
  Fixture s = setupSample("camelhead.obj", 2000);
  ASSERT_TRUE(s.map.size.prescaled);
  std::vector<int> all(s.mesh.n_faces());
  for (int f = 0; f < static_cast<int>(all.size()); ++f) all[f] = f;
  LocalState state = s.state;
  LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, remeshOptions(s, all));
  EXPECT_TRUE(r.param.global);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_NEAR(state.map.scale, s.state.map.scale, 1e-12 * s.state.map.scale);
  EXPECT_NEAR(mapAreaInCells(s.mesh, state.map), mapAreaInCells(s.mesh, s.state.map),
              0.01 * mapAreaInCells(s.mesh, s.state.map));
}

class LocalOperation : public ::testing::TestWithParam<const char*> {};

TEST_P(LocalOperation, TurnedDirectionsChangeOnlyTheRegion) {
  Fixture s = setupSample(GetParam());
  ASSERT_TRUE(s.state.extractionClean) << "the global baseline must extract clean";
  int center = faceNear(s.mesh, s.mesh.point(s.mesh.vertex_handle(s.mesh.n_vertices() / 2)));
  LocalState state = s.state;
  LocalRemeshOptions options = remeshOptions(s, growFaces(s.mesh, {center}, 10));
  options.directions = turnedDirections(s.mesh, s.state, center, 2, 0.5);
  LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, options);
  std::cout << "[ local ] " << GetParam() << ": " << r.message << "; region " << r.regionFaces << " faces, "
            << r.field.regionSingularitiesBefore << " -> " << r.field.regionSingularitiesAfter
            << " singularities, flips " << r.param.flippedBeforeStiffening << " -> " << r.param.flipped
            << ", free instances " << r.param.freeInstances << ", integers " << r.param.integerVariables
            << "; s: field " << r.seconds.field << " cut " << r.seconds.cut << " param " << r.seconds.param
            << " extraction " << r.seconds.extraction << "\n";
  ASSERT_TRUE(r.success) << r.message;
  std::vector<int> inner = growFaces(s.mesh, options.innerFaces, r.grown * options.ringWidth);
  expectOutsideUnchanged(s.mesh, s.state, state, inner);
  expectValidState(s, state, GetParam());
  // The undo diff of the inner faces' elements (O(region)) is the whole-mesh diff.
  const StateDiff whole = diffStates(s.state, state), near = diffStatesNear(s.mesh, s.state, state, r.innerFaces);
  EXPECT_EQ(whole.faces, near.faces);
  EXPECT_EQ(whole.edges, near.edges);
  EXPECT_EQ(whole.halfedges, near.halfedges);
  EXPECT_EQ(whole.constraintsChanged, near.constraintsChanged);
  // The change did something: the field in the constrained faces follows the new angle.
  for (const FaceDirection& d : options.directions) {
    double diff = std::remainder(state.field.theta[d.face] - d.theta, M_PI_2);
    EXPECT_LT(std::fabs(diff), 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Samples, LocalOperation, ::testing::Values("spot.obj", "kitten.obj", "fertility.obj", "torus.obj"));

namespace {
// Directions of one 3D vector projected into each face: a field without singularities
// on a patch that is not too curved.
std::vector<FaceDirection> parallelDirections(const Fixture& s, const std::vector<int>& faces, const Vec3& direction) {
  std::vector<FaceDirection> d;
  for (int f : faces) d.push_back({f, angleInFace(s.stage.geometry.frames[f], direction), ConstraintSource::User});
  return d;
}
Vec3 fieldDirection(const Fixture& s, int face) {
  return directionInFace(s.stage.geometry.frames[face], s.state.field.theta[face]);
}
int someFace(const TriMesh& mesh, int vertex) {
  for (auto f : OpenMesh::make_smart(mesh.vertex_handle(vertex), mesh).faces()) return f.idx();
  return -1;
}
}  // namespace

// Forces every singularity whose region holds it alone (thesis fig. 4.7) or together
// with one other (fig. 4.8: the pair asked to cancel) to leave: the region's faces all
// get one 3D direction. Either the operation succeeds with a valid state and an
// untouched outside, or it rolls back to the identical state with a message; the
// thesis' failures must show up (some operations roll back).
void forceSingularitiesOut(const char* name, int alone, int* rolledBack, int* succeeded) {
  Fixture s = setupSample(name);
  ASSERT_TRUE(s.state.extractionClean);
  for (int v : s.state.singularVertices) {
    std::vector<int> faces = growFaces(s.mesh, {someFace(s.mesh, v)}, 6);
    if (regionSingularities(s.mesh, s.state.singularVertices, faces) != alone) continue;
    LocalState state = s.state;
    LocalRemeshOptions o = remeshOptions(s, faces);
    o.maxGrowRounds = 1;
    o.directions = parallelDirections(s, faces, fieldDirection(s, someFace(s.mesh, v)));
    LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, o);
    if (r.rolledBack) {
      ++*rolledBack;
      EXPECT_FALSE(r.success);
      EXPECT_TRUE(identicalStates(state, s.state)) << name << " v" << v << ": rollback changed the state";
      EXPECT_EQ(r.grown, 1);
      EXPECT_NE(r.message.find("rolled back"), std::string::npos) << r.message;
      if (alone == 1) EXPECT_NE(r.message.find("single singularity cannot move it"), std::string::npos) << r.message;
      std::cout << "[ rollback ] " << name << " v" << v << ": " << r.message << "\n";
    } else {
      ++*succeeded;
      ASSERT_TRUE(r.success);
      expectOutsideUnchanged(s.mesh, s.state, state, growFaces(s.mesh, faces, r.grown * o.ringWidth));
      expectValidState(s, state, std::string(name) + " v" + std::to_string(v));
    }
  }
}

TEST(LocalRemesh, Fig47SingleSingularityCannotMoveRollsBack) {
  int rolledBack = 0, succeeded = 0;
  for (const char* name : {"kitten.obj", "spot.obj"}) forceSingularitiesOut(name, 1, &rolledBack, &succeeded);
  std::cout << "[ fig 4.7 ] " << rolledBack << " rolled back, " << succeeded << " succeeded\n";
  EXPECT_GT(rolledBack, 0);
}

TEST(LocalRemesh, Fig48TwoSingularitiesCannotCancelRollsBack) {
  int rolledBack = 0, succeeded = 0;
  for (const char* name : {"kitten.obj", "fertility.obj"}) forceSingularitiesOut(name, 2, &rolledBack, &succeeded);
  std::cout << "[ fig 4.8 ] " << rolledBack << " rolled back, " << succeeded << " succeeded\n";
  EXPECT_GT(rolledBack, 0);
}

TEST(LocalRemesh, FailedValidationRestoresTheExactState) {
  // Fig. 4.6's broken transitions, made certain: no residual can meet a negative
  // tolerance, so every attempt fails and the region grows maxGrowRounds times.
  Fixture s = setupSample("kitten.obj");
  LocalState state = s.state;
  int center = faceNear(s.mesh, s.mesh.point(s.mesh.vertex_handle(100)));
  LocalRemeshOptions o = remeshOptions(s, growFaces(s.mesh, {center}, 5));
  o.directions = turnedDirections(s.mesh, s.state, center, 1, 0.4);
  o.seamlessTolerance = -1;
  o.maxGrowRounds = 2;
  LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, o);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.rolledBack);
  EXPECT_EQ(r.grown, 2);
  EXPECT_EQ(r.attempts.size(), 3u);
  EXPECT_NE(r.message.find("seamless residual"), std::string::npos) << r.message;
  EXPECT_TRUE(identicalStates(state, s.state));
}

// Region cases of thesis fig. 3.3.
void expectLocalSuccess(Fixture& s, const std::vector<int>& faces, std::vector<FaceDirection> directions,
                        const std::string& what) {
  LocalState state = s.state;
  LocalRemeshOptions o = remeshOptions(s, faces);
  o.directions = std::move(directions);
  LocalRemeshResult r = localRemesh(s.mesh, s.stage.geometry, state, o);
  std::cout << "[ " << what << " ] " << r.message << " (" << r.regionFaces << " faces, cut +" << r.cut.singularityPathEdges
            << "/" << r.cut.entryPathEdges << "/" << r.cut.connectionEdges << "/" << r.cut.combingEdges << ")\n";
  ASSERT_TRUE(r.success) << what << ": " << r.message;
  std::vector<int> inner = growFaces(s.mesh, faces, r.grown * o.ringWidth);
  expectOutsideUnchanged(s.mesh, s.state, state, inner);
  expectValidState(s, state, what, &inner);
}

TEST(LocalRemesh, Fig33RegionTouchingTheMeshBoundary) {
  Fixture s = setupSample("camelhead.obj");  // its global map has a few non-quads (not in this region)
  int boundaryFace = -1;
  for (auto f : s.mesh.faces())
    if (s.mesh.is_boundary(f)) boundaryFace = f.idx();
  ASSERT_GE(boundaryFace, 0);
  std::vector<int> faces = growFaces(s.mesh, {boundaryFace}, 8);
  ASSERT_TRUE(makeRegion(s.mesh, faces).touchesMeshBoundary);
  // Turn the directions of faces off the boundary, two rings in.
  int inner = growFaces(s.mesh, {boundaryFace}, 4).back();
  std::vector<FaceDirection> d;
  for (const FaceDirection& x : turnedDirections(s.mesh, s.state, inner, 1, 0.3))
    if (!s.mesh.is_boundary(s.mesh.face_handle(x.face))) d.push_back(x);
  expectLocalSuccess(s, faces, d, "camelhead boundary");
}

TEST(LocalRemesh, Fig33LoopAroundTheTorusHandle) {
  Fixture s = setupSample("torus.obj");
  std::vector<int> band;
  for (auto f : s.mesh.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : f.vertices()) c += s.mesh.point(v) / 3.0;
    if (std::fabs(std::atan2(c[2], c[0])) < 0.35) band.push_back(f.idx());
  }
  Region region = makeRegion(s.mesh, band);
  ASSERT_EQ(region.boundaryLoops, 2) << "a band around the tube";
  expectLocalSuccess(s, band, turnedDirections(s.mesh, s.state, band[band.size() / 2], 1, 0.35), "torus band");
}

TEST(LocalRemesh, Fig33WholeComponentBesideAnother) {
  // kitten + a torus far away: the region is the whole torus (no outer faces: one
  // gauge instance); the kitten stays bit for bit.
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("kitten.obj")).mesh;
  const int kittenFaces = static_cast<int>(mesh.n_faces());
  TriMesh torus = loadTriMesh(quadcage::test::samplePath("torus.obj")).mesh;
  std::vector<TriMesh::VertexHandle> vs;
  for (auto v : torus.vertices()) vs.push_back(mesh.add_vertex(torus.point(v) * 20.0 + Vec3(200, 0, 0)));
  for (auto f : torus.faces()) {
    std::vector<TriMesh::VertexHandle> corners;
    for (auto v : f.vertices()) corners.push_back(vs[v.idx()]);
    mesh.add_face(corners);
  }
  Fixture s = setup(std::move(mesh), 4000);
  std::vector<int> faces;
  for (int f = kittenFaces; f < static_cast<int>(s.mesh.n_faces()); ++f) faces.push_back(f);
  Region region = makeRegion(s.mesh, faces);
  ASSERT_TRUE(region.outerFaces.empty());
  expectLocalSuccess(s, faces, turnedDirections(s.mesh, s.state, faces[100], 1, 0.3), "whole torus component");
}

// The stiffening's solve with the integers fixed after a re-rounding that is not
// integral runs on the relaxed factor (MixedIntegerOptions::fixOnRelaxedFactor): the
// operation's result, state and map, is bit for bit the one with a numeric
// factorisation there; and the path is taken on these operations.
TEST(LocalRemesh, FixingOnTheRelaxedFactorGivesTheSameResultBitForBit) {
  int fixings = 0, operations = 0;
  for (const char* name : {"fertility.obj", "kitten.obj", "spot.obj"}) {
    Fixture s = setupSample(name);
    for (int k = 1; k <= 4; ++k) {
      const int center = faceNear(s.mesh, s.mesh.point(s.mesh.vertex_handle(s.mesh.n_vertices() * k / 5)));
      LocalRemeshResult results[2];
      LocalState states[2] = {s.state, s.state};
      for (int reuse = 0; reuse < 2; ++reuse) {
        LocalRemeshOptions options = remeshOptions(s, growFaces(s.mesh, {center}, 8 + 2 * k));
        options.directions = turnedDirections(s.mesh, s.state, center, 2, 0.6);
        options.param.miq.mixedInteger.fixOnRelaxedFactor = reuse == 1;
        results[reuse] = localRemesh(s.mesh, s.stage.geometry, states[reuse], options);
      }
      ++operations;
      const std::string what = std::string(name) + " centre " + std::to_string(center);
      EXPECT_EQ(results[0].success, results[1].success) << what;
      EXPECT_EQ(results[0].message, results[1].message) << what;
      EXPECT_TRUE(identicalStates(states[0], states[1])) << what;
      // The operation moves its map into the state: compare the states' maps (the
      // results' are empty after a success).
      ASSERT_EQ(states[0].map.cornerUv.size(), s.state.map.cornerUv.size()) << what;
      ASSERT_EQ(states[1].map.cornerUv.size(), states[0].map.cornerUv.size()) << what;
      EXPECT_EQ(std::memcmp(states[0].map.cornerUv.data(), states[1].map.cornerUv.data(),
                            sizeof(Uv) * states[0].map.cornerUv.size()),
                0)
          << what;
      ASSERT_EQ(results[0].attempts.size(), results[1].attempts.size()) << what;
      for (size_t a = 0; a < results[1].attempts.size(); ++a) {
        EXPECT_EQ(results[0].attempts[a].mapFixedOnRelaxedFactor, 0);
        EXPECT_EQ(results[1].attempts[a].mapFactorisations + results[1].attempts[a].mapFixedOnRelaxedFactor,
                  results[0].attempts[a].mapFactorisations)
            << what;
        fixings += results[1].attempts[a].mapFixedOnRelaxedFactor;
      }
    }
  }
  std::cout << "[ fixings ] " << fixings << " on the relaxed factor over " << operations << " operations\n";
  EXPECT_GT(fixings, 0);
}

namespace {

// An operation on a sample whose map folds (bench_local --turn 0.9 at `centre`: the
// field turned by 0.9 rad within 2 rings), run twice from the same state on the same
// region, with `configure(options, run)` setting run 0 and run 1 apart.
struct FoldingCase {
  const char* file;
  int targetFaces, centre, faces;
};
struct TwinRuns {
  Fixture s;
  LocalRemeshResult results[2];
  LocalState states[2];
  std::string what;
};
template <class Configure>
std::unique_ptr<TwinRuns> runTwice(const FoldingCase& c, Configure configure) {
  auto runs = std::make_unique<TwinRuns>();
  Fixture& s = runs->s;
  s = setupSample(c.file, c.targetFaces);
  std::vector<int> faces = {c.centre};
  while (static_cast<int>(faces.size()) < c.faces) faces = growFaces(s.mesh, faces, 1);
  for (int run = 0; run < 2; ++run) {
    runs->states[run] = s.state;
    LocalRemeshOptions options = remeshOptions(s, faces);
    options.directions = turnedDirections(s.mesh, s.state, c.centre, 2, 0.9);
    configure(options, run);
    runs->results[run] = localRemesh(s.mesh, s.stage.geometry, runs->states[run], options);
  }
  runs->what = std::string(c.file) + " centre " + std::to_string(c.centre);
  return runs;
}

}  // namespace

// Separation rows of a map that still folds solved on the kept solver's factor
// (LocalParamOptions::separationsOnKeptFactor) give the operation a new elimination
// gives: the same outcome (success, grown rounds, flips, separated pairs, refusals),
// the field and cut bit for bit (they come before the map), the map to 1e-9 of its
// extent, and a valid state. As the global map's test, both with a negligible diagonal
// shift (the shift lands on other variables when the elimination picks other pivots).
TEST(LocalRemesh, SeparationsOnTheKeptFactorGiveTheReEliminatedMap) {
  // Operations whose map still folds after the stiffening (found with bench_local
  // --turn 0.9: spot @800 separates one pair, fertility @800 two, on a grown region),
  // and two that need no separation (the option must not matter there).
  int rowSets = 0, operations = 0;
  for (const FoldingCase& c : {FoldingCase{"spot.obj", 800, 2110, 2000}, FoldingCase{"fertility.obj", 800, 5880, 4000},
                               FoldingCase{"kitten.obj", 800, 300, 1500}}) {
    auto runs = runTwice(c, [](LocalRemeshOptions& options, int kept) {
      options.param.miq.mixedInteger.regularization = 1e-15;
      options.param.miq.mixedInteger.settleTolerance = 1e-14;
      options.param.separationsOnKeptFactor = kept == 1;
    });
    const Fixture& s = runs->s;
    const LocalState* states = runs->states;
    const std::string& what = runs->what;
    ++operations;
    const LocalRemeshResult &a = runs->results[0], &b = runs->results[1];
    EXPECT_EQ(a.param.separationsOnKeptFactor, 0) << what;
    rowSets += b.param.separationsOnKeptFactor;
    // The results' map and combed field were moved into the states.
    const IntegerGridMap &mapA = states[0].map, &mapB = states[1].map;
    double difference = 0, extent = 1;
    ASSERT_EQ(mapA.cornerUv.size(), mapB.cornerUv.size()) << what;
    ASSERT_EQ(mapA.cornerUv.size(), s.mesh.n_halfedges()) << what;
    for (size_t h = 0; h < mapA.cornerUv.size(); ++h)
      for (int d = 0; d < 2; ++d) {
        difference = std::max(difference, std::fabs(mapA.cornerUv[h][d] - mapB.cornerUv[h][d]));
        extent = std::max(extent, std::fabs(mapA.cornerUv[h][d]));
      }
    std::cout << "[ separations ] " << what << ": " << (b.success ? "success" : "rolled back") << ", "
              << b.param.separatedSingularPairs << " pairs, " << b.param.separationsOnKeptFactor
              << " row sets on the kept factor, solvers " << a.param.solversBuilt << " -> " << b.param.solversBuilt
              << ", map difference " << difference << " (extent " << extent << ")\n";
    EXPECT_EQ(a.success, b.success) << what;
    EXPECT_EQ(a.grown, b.grown) << what;
    EXPECT_EQ(a.validation.flippedInner, b.validation.flippedInner) << what;
    EXPECT_EQ(a.param.separatedSingularPairs, b.param.separatedSingularPairs) << what;
    EXPECT_EQ(a.param.refusedSeparations, b.param.refusedSeparations) << what;
    EXPECT_EQ(a.field.solve.field.theta, b.field.solve.field.theta) << what;
    EXPECT_EQ(a.field.solve.field.periodJump, b.field.solve.field.periodJump) << what;
    EXPECT_EQ(a.cut.cut.edgeKind, b.cut.cut.edgeKind) << what;
    EXPECT_EQ(states[0].combed.periodJump, states[1].combed.periodJump) << what;
    EXPECT_EQ(states[0].singularVertices, states[1].singularVertices) << what;
    EXPECT_LE(difference, 1e-9 * extent) << what;
    if (b.success) {
      EXPECT_LE(b.validation.seamlessResidual, 1e-9) << what;
      EXPECT_LE(b.validation.integerResidual, 1e-9) << what;
      expectValidState(s, states[1], what, &b.innerFaces);
      expectOutsideUnchanged(s.mesh, s.state, states[1], b.innerFaces);
    }
  }
  std::cout << "[ separations ] " << rowSets << " row sets on the kept factor over " << operations << " operations\n";
  EXPECT_GT(rowSets, 0);
}

TEST(LocalRemesh, ScopedFoldRepairGivesTheWholeMeshRepairBitForBit) {
  // Operations whose map folds (no stiffening, directions turned by 0.9), so that the
  // fold repair runs: its scans over the region only (LocalParamOptions::scopedRepair)
  // against the whole-mesh scans.
  int repaired = 0, succeeded = 0;
  for (const FoldingCase& c : {FoldingCase{"spot.obj", 800, 2110, 2000}, FoldingCase{"fertility.obj", 800, 5880, 4000},
                               FoldingCase{"kitten.obj", 800, 300, 1500}}) {
    auto runs = runTwice(c, [](LocalRemeshOptions& options, int scoped) {
      options.param.miq.stiffeningRounds = 0;
      options.param.miq.relaxedStiffeningRounds = 0;
      options.maxGrowRounds = 0;
      options.param.scopedRepair = scoped == 1;
    });
    const LocalState* states = runs->states;
    const std::string& what = runs->what;
    const LocalRemeshResult &a = runs->results[0], &b = runs->results[1];
    std::cout << "[ scoped repair ] " << what << ": " << a.param.repair.flippedBefore << " -> "
              << a.param.repair.flippedAfter << " flipped, repair " << a.param.secondsRepair << " -> "
              << b.param.secondsRepair << " s\n";
    if (a.param.repair.flippedBefore > 0) ++repaired;
    // On the grid at every singular vertex: the repair is not skipped.
    EXPECT_FALSE(a.param.repairSkipped) << what;
    EXPECT_FALSE(b.param.repairSkipped) << what;
    EXPECT_EQ(a.success, b.success) << what;
    EXPECT_EQ(a.message, b.message) << what;
    EXPECT_EQ(a.param.repair.flippedBefore, b.param.repair.flippedBefore) << what;
    EXPECT_EQ(a.param.repair.flippedAfter, b.param.repair.flippedAfter) << what;
    EXPECT_EQ(a.param.repair.movedVertices, b.param.repair.movedVertices) << what;
    EXPECT_EQ(a.param.flipped, b.param.flipped) << what;
    EXPECT_EQ(a.validation.flippedFaces, b.validation.flippedFaces) << what;
    EXPECT_EQ(a.validation.seamlessResidual, b.validation.seamlessResidual) << what;
    EXPECT_EQ(a.validation.integerResidual, b.validation.integerResidual) << what;
    // The results' maps were moved into the states (on success).
    EXPECT_TRUE(states[0].map.cornerUv == states[1].map.cornerUv) << what;
    if (a.success) ++succeeded;
  }
  EXPECT_GT(repaired, 0);
  std::cout << "[ scoped repair ] " << succeeded << " of 3 operations succeeded\n";
}

TEST(LocalRemesh, SeparatingBeforeTheStiffeningKeepsTheOutcome) {
  // Operations whose first integer map folds (bench_local --turn 0.9 centres, as the
  // separation test, and more centres): the first map's collapsed pairs separated before
  // its stiffening (LocalParamOptions::separateBeforeStiffening) against after it. Where
  // the first map's pairs are the stiffened map's the map is the same bit for bit (spot
  // 2110, fertility 1200); elsewhere the operation still succeeds, but not necessarily
  // on the same attempt (fertility 5880: another grow round, so other singularities):
  // why the option is off by default.
  int identical = 0, identicalDeferred = 0, deferredCases = 0, operations = 0, factorisations[2] = {0, 0};
  const std::vector<FoldingCase> cases = {FoldingCase{"spot.obj", 800, 2110, 2000}, FoldingCase{"fertility.obj", 800, 5880, 4000},
                                          FoldingCase{"kitten.obj", 800, 300, 1500}, FoldingCase{"spot.obj", 800, 700, 2500},
                                          FoldingCase{"fertility.obj", 800, 1200, 3000}};
  for (const FoldingCase& c : cases) {
    auto runs = runTwice(c, [](LocalRemeshOptions& options, int first) {
      options.param.separateBeforeStiffening = first == 1;
    });
    const Fixture& s = runs->s;
    const LocalState* states = runs->states;
    const std::string& what = runs->what;
    for (int first = 0; first < 2; ++first)
      for (const LocalRemeshTimings& t : runs->results[first].attempts) factorisations[first] += t.mapFactorisations;
    ++operations;
    const LocalRemeshResult &a = runs->results[0], &b = runs->results[1];
    if (a.param.flippedBeforeStiffening > 0) ++deferredCases;
    const bool same = a.success && b.success ? states[0].map.cornerUv == states[1].map.cornerUv
                                             : a.message == b.message;
    if (same) ++identical;
    std::cout << "[ separate first ] " << what << ": " << (a.success ? "success" : "rolled back") << ", "
              << a.param.flippedBeforeStiffening << " flipped before stiffening, pairs "
              << a.param.separatedSingularPairs << " -> " << b.param.separatedSingularPairs << ", stiffening rounds "
              << a.param.stiffeningRoundsUsed << " -> " << b.param.stiffeningRoundsUsed << (same ? ", same map" : ", other map")
              << "\n";
    EXPECT_EQ(a.success, b.success) << what;
    EXPECT_EQ(a.validation.flippedInner, b.validation.flippedInner) << what;
    if (a.grown == b.grown) {
      EXPECT_EQ(a.innerFaces, b.innerFaces) << what;
      EXPECT_EQ(a.field.solve.field.periodJump, b.field.solve.field.periodJump) << what;
      EXPECT_EQ(states[0].singularVertices, states[1].singularVertices) << what;
    }
    if (a.param.flippedBeforeStiffening > 0 && same) ++identicalDeferred;
    if (b.success) {
      EXPECT_LE(b.validation.seamlessResidual, 1e-9) << what;
      EXPECT_LE(b.validation.integerResidual, 1e-9) << what;
      expectValidState(s, states[1], what, &b.innerFaces);
      expectOutsideUnchanged(s.mesh, s.state, states[1], b.innerFaces);
    }
  }
  std::cout << "[ separate first ] " << identical << " of " << operations << " the same, " << deferredCases
            << " with a folding first map; map factorisations " << factorisations[0] << " -> " << factorisations[1]
            << "\n";
  EXPECT_GE(deferredCases, 3);
  EXPECT_GE(identicalDeferred, 2);
  EXPECT_LT(factorisations[1], factorisations[0]);
}

TEST(LocalResiduals, SingularGridResidualReadsInnerCornersOfRegionSingularities) {
  Fixture s = setupSample("spot.obj", 800);
  ASSERT_FALSE(s.state.singularVertices.empty());
  const int v = s.state.singularVertices.front();
  auto vh = OpenMesh::make_smart(s.mesh.vertex_handle(static_cast<unsigned>(v)), s.mesh);
  std::vector<int> faces;
  for (auto f : vh.faces()) faces.push_back(f.idx());
  faces = growFaces(s.mesh, faces, 2);
  const Region region = makeRegion(s.mesh, faces);
  IntegerGridMap map = s.state.map;
  EXPECT_LE(singularGridResidual(s.mesh, region, map, s.state.singularVertices), 1e-9);
  // One inner corner of the singularity moved off the grid by 0.25 (max norm).
  auto h = *vh.incoming_halfedges().begin();
  while (h.is_boundary()) h = h.next().opp();
  map.cornerUv[h.idx()][1] += 0.25;
  EXPECT_NEAR(singularGridResidual(s.mesh, region, map, s.state.singularVertices), 0.25, 1e-9);
  // Not a singular vertex of the list, or not in the region: not read.
  EXPECT_LE(singularGridResidual(s.mesh, region, map, {}), 0.0);
  const Region elsewhere = makeRegion(s.mesh, {faces.back() == 0 ? 1 : 0});
  if (!elsewhere.isRegionVertex[v]) {
    EXPECT_LE(singularGridResidual(s.mesh, elsewhere, map, s.state.singularVertices), 1e-9);
  }
}
