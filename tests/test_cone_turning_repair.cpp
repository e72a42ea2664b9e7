// Repair of cones a full turn short (param/ConeTurningRepair.h): the grid points tried
// first are the ones the cone's ring turns around by its index, and the repair keeps a
// trial map only when it has fewer flips and fewer wrong cones.
#include <gtest/gtest.h>

#include <cmath>

#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "param/ConeTurningRepair.h"
#include "quality/ConeTurning.h"
#include "quality/MapQuality.h"
#include "session/Pipeline.h"

using namespace quadcage;

namespace {

// A closed fan of n triangles around vertex 0 (one chart: consecutive faces share their
// edge's uvs), the centre at `centre`, the ring on a circle of `radius` around `ring`
// from angle 0 to `sweepDegrees`.
struct Fan {
  TriMesh mesh;
  IntegerGridMap map;
};

Fan makeFan(int n, Uv centre, Uv ring, double radius, double sweepDegrees) {
  Fan fan;
  auto c = fan.mesh.add_vertex(Vec3(0, 0, 0));
  std::vector<OpenMesh::VertexHandle> rim;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    rim.push_back(fan.mesh.add_vertex(Vec3(std::cos(t), std::sin(t), 0.1 * (k % 2))));
  }
  for (int k = 0; k < n; ++k) fan.mesh.add_face(c, rim[k], rim[(k + 1) % n]);
  fan.map.cornerUv.assign(fan.mesh.n_halfedges(), Uv{0, 0});
  auto rimUv = [&](int k) {
    const double t = sweepDegrees * M_PI / 180 * k / n;
    return Uv{ring[0] + radius * std::cos(t), ring[1] + radius * std::sin(t)};
  };
  for (int k = 0; k < n; ++k) {
    auto f = OpenMesh::make_smart(fan.mesh.face_handle(unsigned(k)), fan.mesh);
    for (auto h : f.halfedges()) {
      if (h.to() == c) fan.map.cornerUv[h.idx()] = centre;
      else if (h.to() == rim[k]) fan.map.cornerUv[h.idx()] = rimUv(k);
      else fan.map.cornerUv[h.idx()] = rimUv(k + 1);
    }
  }
  return fan;
}

}  // namespace

TEST(ConeTurningRepair, FirstCandidateIsTheGridPointTheRingTurnsAround) {
  // A valence-3 cone (index 1/4, three quarters) at the origin, its ring around (1, 1):
  // the map turns around the origin by almost nothing.
  const Fan fan = makeFan(6, {0, 0}, {1, 1}, 0.4, 270);
  std::vector<int> index4(fan.mesh.n_vertices(), 0);
  index4[0] = 1;
  const ConeTurning before = measureConeTurning(fan.mesh, fan.map, {0}, index4);
  ASSERT_EQ(before.wrongTurning.size(), 1u);
  EXPECT_NEAR(before.turningError[0], -3.0, 0.5);
  const std::vector<Uv> candidates = coneTurningCandidates(fan.mesh, fan.map, 0, 1);
  ASSERT_EQ(candidates.size(), 8u);  // the neighbours of (0, 0)
  EXPECT_EQ(candidates[0], (Uv{1, 1}));
  for (const Uv& q : candidates) EXPECT_LE(std::max(std::fabs(q[0]), std::fabs(q[1])), 1.0);
}

TEST(ConeTurningRepair, KeepsATrialOnlyWithFewerFlipsAndFewerWrongCones) {
  Fan fan = makeFan(6, {0, 0}, {1, 1}, 0.4, 270);
  std::vector<int> index4(fan.mesh.n_vertices(), 0);
  index4[0] = 1;
  CutMeshTopology topology;
  topology.instances = int(fan.mesh.n_vertices());
  topology.cornerInstance.assign(fan.mesh.n_halfedges(), -1);
  for (auto h : fan.mesh.halfedges())
    if (!h.is_boundary()) topology.cornerInstance[size_t(h.idx())] = h.to().idx();
  // The "solve": the centre moved to the row's point, the ring kept; flips counted as
  // the faces with non-positive uv area.
  std::vector<std::vector<LinearConstraint>> calls;
  auto flipsOf = [&](const IntegerGridMap& map) {
    int flips = 0;
    for (auto f : fan.mesh.faces()) {
      std::array<Uv, 3> p;
      int i = 0;
      for (auto h : f.halfedges()) p[size_t(i++)] = map.cornerUv[size_t(h.idx())];
      if ((p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]) <= 0) ++flips;
    }
    return flips;
  };
  ConeTurningRepairInput input;
  input.mesh = &fan.mesh;
  input.topology = &topology;
  input.cones = {0};
  input.index4 = index4;
  input.solve = [&](const std::vector<LinearConstraint>& rows) {
    calls.push_back(rows);
    ConeTurningTrial trial;
    trial.solved = true;
    trial.map = fan.map;
    Uv q{0, 0};
    for (const LinearConstraint& row : rows) q[size_t(row.terms[0].first % 2)] = -row.constant;
    for (auto h : fan.mesh.halfedges())
      if (!h.is_boundary() && h.to().idx() == 0) trial.map.cornerUv[size_t(h.idx())] = q;
    trial.flips = flipsOf(trial.map);
    return trial;
  };
  ConeTurningTrial current{true, fan.map, flipsOf(fan.map), {}};
  ASSERT_GT(current.flips, 0);
  const ConeTurningRepairResult result = repairConeTurning(input, current, {});
  EXPECT_EQ(result.wrongBefore, 1);
  EXPECT_EQ(result.repaired, 1);
  EXPECT_EQ(result.refused, 0);
  EXPECT_EQ(result.wrongAfter, 0);
  EXPECT_EQ(result.flipsAfter, 0);
  EXPECT_EQ(current.flips, 0);
  ASSERT_EQ(calls.size(), 1u);  // the first point was right: nothing more to try
  ASSERT_EQ(calls[0].size(), 2u);
  EXPECT_TRUE(measureConeTurning(fan.mesh, current.map, {0}, index4).wrongTurning.empty());

  // A solve that cannot help (it leaves the map as it is): nothing is kept, every
  // candidate is tried up to the solve budget, the cone is counted refused.
  calls.clear();
  input.solve = [&](const std::vector<LinearConstraint>& rows) {
    calls.push_back(rows);
    return ConeTurningTrial{true, fan.map, flipsOf(fan.map), {}};
  };
  ConeTurningTrial unchanged{true, fan.map, flipsOf(fan.map), {}};
  ConeTurningRepairOptions options;
  options.maxSolves = 10;
  options.candidatesPerCone = 3;
  const ConeTurningRepairResult refused = repairConeTurning(input, unchanged, options);
  EXPECT_EQ(refused.repaired, 0);
  EXPECT_EQ(refused.refused, 1);
  EXPECT_EQ(refused.acceptedSolves, 0);
  EXPECT_EQ(refused.solves, 3);
  EXPECT_EQ(unchanged.flips, flipsOf(fan.map));
  EXPECT_EQ(unchanged.map.cornerUv, fan.map.cornerUv);
}

// Camelhead @2000: two cones of the stiffened map are a full turn short (the fold repair
// fixes them later); no trial has fewer flips, so the map is bit for bit the one without
// the repair, and still seamless and integral.
TEST(ConeTurningRepair, SampleMapWithNoTrialKeptIsTheMapWithoutTheRepair) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("camelhead.obj")).mesh;
  const FieldStage stage = runFieldStage(mesh, {});
  MiqOptions options;
  options.targetFaces = 2000;
  options.repairConeTurning = true;
  const MiqResult with = computeMiqParametrization(mesh, stage.geometry, stage.field.field, stage.cut,
                                                   stage.singularVertices, options);
  options.repairConeTurning = false;
  const MiqResult without = computeMiqParametrization(mesh, stage.geometry, stage.field.field, stage.cut,
                                                      stage.singularVertices, options);
  EXPECT_EQ(without.coneTurning.solves, 0);
  ASSERT_GT(with.coneTurning.wrongBefore, 0);
  EXPECT_GT(with.coneTurning.solves, 0);
  EXPECT_LE(with.coneTurning.flipsAfter, with.coneTurning.flipsBefore);
  EXPECT_EQ(with.coneTurning.acceptedSolves, 0);
  EXPECT_EQ(with.flipped, without.flipped);
  EXPECT_EQ(with.map.cornerUv, without.map.cornerUv);
  const MapQuality quality = measureMapQuality(mesh, with.map, stage.singularVertices);
  EXPECT_LE(quality.seamlessResidual, 1e-9);
  EXPECT_LE(quality.integerResidual, 1e-9);
}

// Spot @1000: one cone of the stiffened map is a full turn short (one flipped triangle);
// pinned to a corner of its relaxed cell it turns right, the map has no flip before any
// fold repair, and stays seamless and integral.
TEST(ConeTurningRepair, SpotConeWrongBeforeIsRightAfterAndTheMapStaysSeamlessAndIntegral) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh;
  const FieldStage stage = runFieldStage(mesh, {});
  MiqOptions options;
  options.targetFaces = 1000;
  ASSERT_TRUE(options.repairConeTurning);  // on by default
  const MiqResult with = computeMiqParametrization(mesh, stage.geometry, stage.field.field, stage.cut,
                                                   stage.singularVertices, options);
  options.repairConeTurning = false;
  const MiqResult without = computeMiqParametrization(mesh, stage.geometry, stage.field.field, stage.cut,
                                                      stage.singularVertices, options);
  const std::vector<int>& index4 = stage.field.indices.index4;
  const ConeTurning before = measureConeTurning(mesh, without.map, stage.singularVertices, index4);
  const ConeTurning after = measureConeTurning(mesh, with.map, stage.singularVertices, index4);
  ASSERT_EQ(before.wrongTurning.size(), 1u);
  EXPECT_GT(without.flipped, 0);
  EXPECT_EQ(with.coneTurning.wrongBefore, 1);
  EXPECT_EQ(with.coneTurning.repaired, 1);
  EXPECT_EQ(with.coneTurning.acceptedSolves, 1);
  EXPECT_TRUE(after.wrongTurning.empty());
  EXPECT_EQ(with.flipped, 0);
  const MapQuality quality = measureMapQuality(mesh, with.map, stage.singularVertices);
  EXPECT_EQ(quality.flipped + quality.degenerate, 0);
  EXPECT_LE(quality.seamlessResidual, 1e-9);
  EXPECT_LE(quality.integerResidual, 1e-9);
}
