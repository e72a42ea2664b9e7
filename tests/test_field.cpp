// Cross field invariants: Poincare-Hopf, integral base indices, constraints kept,
// rigid-motion invariance, known answers on a flat patch, a torus and a sphere.
#include <gtest/gtest.h>

#include <cmath>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "field/CrossFieldSolver.h"
#include "mesh/MeshIO.h"

using namespace quadcage;

namespace {

struct FieldRun {
  TriMesh mesh;
  SurfaceGeometry geometry;
  FieldConstraints constraints;
  CrossFieldResult result;
};

FieldRun runField(TriMesh mesh, FieldSolverKind solver, FieldConstraintOptions constraintOptions = {},
                  RoundingStrategy rounding = RoundingStrategy::GreedyMultiple) {
  FieldRun run;
  run.mesh = std::move(mesh);
  run.geometry = computeSurfaceGeometry(run.mesh);
  run.constraints = collectFieldConstraints(run.mesh, run.geometry, constraintOptions);
  CrossFieldOptions options;
  options.solver = solver;
  options.mixedInteger.rounding = rounding;
  run.result = computeCrossField(run.mesh, run.geometry, run.constraints, options);
  return run;
}

double wrapQuarter(double angle) { return std::remainder(angle, M_PI_2); }

class SampleField : public ::testing::TestWithParam<std::tuple<const char*, FieldSolverKind>> {};

TEST_P(SampleField, PoincareHopfAndIntegralIndices) {
  auto [file, solver] = GetParam();
  TriMeshLoad load = loadTriMesh(quadcage::test::samplePath(file));
  FieldRun run = runField(load.mesh, solver);
  // Base indices are integers up to round-off (the sign convention of kappa is right).
  EXPECT_LT(run.geometry.maxBaseIndexError, 1e-9);
  // Poincare-Hopf: the indices sum to the Euler characteristic (exact for any field).
  EXPECT_NEAR(run.result.indices.indexSum, static_cast<double>(load.report.eulerCharacteristic), 1e-9);
  int sum4 = 0;
  for (auto v : run.mesh.vertices()) sum4 += run.result.indices.index4[v.idx()];
  EXPECT_EQ(sum4, 4 * load.report.eulerCharacteristic);
  // Boundary indices are quarter-integers when the field is boundary aligned.
  for (auto v : run.mesh.vertices()) {
    if (!run.geometry.boundaryVertex[v.idx()]) continue;
    double ib = run.result.indices.boundaryIndex[v.idx()];
    EXPECT_NEAR(4 * ib, std::round(4 * ib), 1e-6) << "boundary vertex " << v.idx();
  }
  // Hard constraints keep their angle exactly, mod pi/2.
  for (const FaceDirection& d : run.constraints.directions)
    EXPECT_NEAR(wrapQuarter(run.result.field.theta[d.face] - d.theta), 0.0, 1e-12) << "face " << d.face;
  // Every singularity is a real vertex with a non-zero index.
  for (const Singularity& s : run.result.indices.singularities) EXPECT_NE(s.index4, 0);
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleField,
                         ::testing::Combine(::testing::Values("bob_small.obj", "torus.obj", "spot.obj", "kitten.obj",
                                                              "fertility.obj", "fandisk.obj", "camelhead.obj"),
                                            ::testing::Values(FieldSolverKind::Miq, FieldSolverKind::Complex)),
                         [](const auto& info) {
                           std::string name = std::get<0>(info.param);
                           return name.substr(0, name.find('.')) + "_" + toString(std::get<1>(info.param));
                         });

TEST(CrossField, FlatPatchWithOneConstraintIsConstant) {
  for (FieldSolverKind solver : {FieldSolverKind::Miq, FieldSolverKind::Complex}) {
    FieldConstraintOptions options;
    options.alignToBoundary = false;
    options.useCurvature = false;
    options.alignToFeatures = false;
    options.user.push_back({7, Vec3(1, 1, 0)});  // 45 degrees, not aligned with the triangles
    FieldRun run = runField(quadcage::test::makeGridPatch(6), solver, options);
    EXPECT_NEAR(run.result.energy, 0.0, 1e-12) << toString(solver);
    // Only the four square corners (boundary, +1/4 each): nothing inside.
    EXPECT_EQ(run.result.indices.singularities.size(), 4u) << toString(solver);
    for (const Singularity& s : run.result.indices.singularities) {
      EXPECT_TRUE(s.boundary);
      EXPECT_EQ(s.index4, 1);
    }
    for (auto f : run.mesh.faces()) {
      Vec3 d = directionInFace(run.geometry.frames[f.idx()], run.result.field.theta[f.idx()]);
      // Every cross has an axis along (1,1,0)/sqrt2.
      double c = std::fabs(dot(d, Vec3(1, 1, 0) / std::sqrt(2.0)));
      double s = std::fabs(dot(d, Vec3(-1, 1, 0) / std::sqrt(2.0)));
      EXPECT_NEAR(std::max(c, s), 1.0, 1e-9);
    }
  }
}

TEST(CrossField, FlatPatchAlignedToBoundaryHasOnlyCornerSingularities) {
  FieldRun run = runField(quadcage::test::makeGridPatch(8), FieldSolverKind::Miq);
  EXPECT_NEAR(run.result.energy, 0.0, 1e-12);
  // A square: 4 convex corners of index +1/4 on the boundary, nothing inside.
  int corners = 0;
  for (const Singularity& s : run.result.indices.singularities) {
    EXPECT_TRUE(s.boundary);
    EXPECT_EQ(s.index4, 1);
    ++corners;
  }
  EXPECT_EQ(corners, 4);
}

TEST(CrossField, TorusOfRevolutionWithCurvatureHasNoSingularities) {
  for (FieldSolverKind solver : {FieldSolverKind::Miq, FieldSolverKind::Complex}) {
    FieldRun run = runField(quadcage::test::makeTorus(2.0, 0.7, 48, 24), solver);
    EXPECT_GT(run.constraints.count(ConstraintSource::Curvature), 0) << toString(solver);
    EXPECT_TRUE(run.result.indices.singularities.empty()) << toString(solver) << ": "
                                                          << run.result.indices.singularities.size();
  }
}

TEST(CrossField, SphereHasEightValenceThreeSingularities) {
  for (FieldSolverKind solver : {FieldSolverKind::Miq, FieldSolverKind::Complex}) {
    FieldConstraintOptions none;
    none.useCurvature = false;
    none.alignToFeatures = false;
    FieldRun run = runField(quadcage::test::makeCubeSurface(8, true), solver, none);
    ASSERT_EQ(run.result.indices.singularities.size(), 8u) << toString(solver);
    for (const Singularity& s : run.result.indices.singularities) EXPECT_EQ(valenceOfIndex4(s.index4), 3);
  }
}

TEST(CrossField, CubeFeaturesGiveCornerSingularitiesAndZeroEnergy) {
  FieldRun run = runField(quadcage::test::makeCubeSurface(4, false), FieldSolverKind::Miq);
  EXPECT_NEAR(run.result.energy, 0.0, 1e-12);
  ASSERT_EQ(run.result.indices.singularities.size(), 8u);
  for (const Singularity& s : run.result.indices.singularities) {
    Vec3 p = run.mesh.point(OpenMesh::VertexHandle(s.vertex));
    EXPECT_NEAR(std::fabs(p[0]) * std::fabs(p[1]) * std::fabs(p[2]), 1.0, 1e-12);  // a cube corner
  }
}

TEST(CrossField, RigidMotionChangesNothing) {
  TriMeshLoad load = loadTriMesh(quadcage::test::samplePath("kitten.obj"));
  FieldRun a = runField(load.mesh, FieldSolverKind::Miq);
  TriMesh moved = load.mesh;
  quadcage::test::applyRigidMotion(moved, Vec3(0.36, 0.48, 0.8), 1.1, Vec3(3, -2, 5));
  FieldRun b = runField(moved, FieldSolverKind::Miq);
  EXPECT_EQ(a.result.indices.singularities.size(), b.result.indices.singularities.size());
  EXPECT_NEAR(a.result.energy, b.result.energy, 1e-8 * std::max(1.0, a.result.energy));
  EXPECT_EQ(a.constraints.directions.size(), b.constraints.directions.size());
}

// The solver's incremental candidate queue leaves the greedy field exactly as re-sorting
// every candidate each step does (angles and period jumps bit for bit).
TEST(CrossField, IncrementalRoundingCandidatesGiveTheSameField) {
  for (const char* file : {"kitten.obj", "fandisk.obj", "camelhead.obj"}) {
    TriMeshLoad load = loadTriMesh(quadcage::test::samplePath(file));
    const SurfaceGeometry geometry = computeSurfaceGeometry(load.mesh);
    const FieldConstraints constraints = collectFieldConstraints(load.mesh, geometry, {});
    CrossFieldOptions options;
    const CrossFieldResult incremental = computeCrossField(load.mesh, geometry, constraints, options);
    options.mixedInteger.incrementalCandidates = false;
    const CrossFieldResult reference = computeCrossField(load.mesh, geometry, constraints, options);
    ASSERT_EQ(incremental.field.theta.size(), reference.field.theta.size());
    EXPECT_EQ(incremental.field.theta, reference.field.theta) << file;
    EXPECT_EQ(incremental.field.periodJump, reference.field.periodJump) << file;
    EXPECT_EQ(incremental.solver.roundingSteps, reference.solver.roundingSteps) << file;
    EXPECT_EQ(incremental.solver.gaussSeidelUpdates, reference.solver.gaussSeidelUpdates) << file;
    EXPECT_GT(incremental.solver.roundingSteps, 10) << file;
  }
}

TEST(CrossField, GreedyRoundingBeatsDirectRounding) {
  for (const char* file : {"kitten.obj", "spot.obj", "fertility.obj"}) {
    TriMeshLoad load = loadTriMesh(quadcage::test::samplePath(file));
    FieldRun greedy = runField(load.mesh, FieldSolverKind::Miq, {}, RoundingStrategy::GreedyMultiple);
    FieldRun direct = runField(load.mesh, FieldSolverKind::Miq, {}, RoundingStrategy::Direct);
    EXPECT_LE(greedy.result.energy, direct.result.energy * (1 + 1e-9)) << file;
  }
}

TEST(CrossField, ScopeKeepsFixedFacesAndJumps) {
  // A local solve over half of the faces leaves the other half bit for bit unchanged.
  TriMeshLoad load = loadTriMesh(quadcage::test::samplePath("kitten.obj"));
  FieldRun global = runField(load.mesh, FieldSolverKind::Miq);
  FieldScope scope;
  scope.faceFree.assign(global.mesh.n_faces(), 0);
  for (auto f : global.mesh.faces()) scope.faceFree[f.idx()] = global.geometry.frames[f.idx()].origin[0] > 0;
  CrossFieldOptions options;
  CrossFieldResult local =
      computeCrossField(global.mesh, global.geometry, global.constraints, options, scope, &global.result.field);
  for (auto f : global.mesh.faces())
    if (!scope.faceFree[f.idx()]) {
      EXPECT_EQ(local.field.theta[f.idx()], global.result.field.theta[f.idx()]);
    }
  for (auto e : global.mesh.edges())
    if (!scope.faceFree[e.h0().face().idx()] && !scope.faceFree[e.h1().face().idx()])
    {
      EXPECT_EQ(local.field.periodJump[e.idx()], global.result.field.periodJump[e.idx()]);
    }
  EXPECT_NEAR(local.indices.indexSum, 0.0, 1e-9);
  EXPECT_THROW(computeCrossField(global.mesh, global.geometry, global.constraints, options, scope, nullptr),
               std::invalid_argument);
}

}  // namespace
