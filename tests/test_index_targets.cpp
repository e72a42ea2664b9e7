// Index targets in the MIQ cross field (issue 9): sum_fan p = 4 I0 - 4 I_target as
// linear rows of the mixed-integer problem. What must hold: every target is met
// exactly (index recomputed from the result), Poincare-Hopf, target 0 forbids a
// singularity; infeasible targets (Poincare-Hopf per free area, a fixed vertex, a
// mesh-boundary vertex) are refused before solving with a message naming the vertices
// and the sums; the complex solver refuses any target.
#include <gtest/gtest.h>

#include <cmath>

#include "TestMeshes.h"
#include "field/CrossFieldSolver.h"

using namespace quadcage;

namespace {

struct Problem {
  TriMesh mesh;
  SurfaceGeometry geometry;
  FieldConstraints constraints;
};

Problem sphere() {
  Problem p;
  p.mesh = test::makeCubeSurface(8, true);
  p.geometry = computeSurfaceGeometry(p.mesh);
  return p;  // no direction constraints: a gauge face, every vertex free
}

int eulerCharacteristic(const TriMesh& m) {
  return static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) + static_cast<int>(m.n_faces());
}

void expectTargetsMet(const Problem& p, const CrossFieldResult& r, const std::vector<IndexTarget>& targets) {
  FieldIndices recomputed = computeFieldIndices(p.mesh, p.geometry, r.field);
  for (const IndexTarget& t : targets) EXPECT_EQ(recomputed.index4[t.vertex], t.index4) << "vertex " << t.vertex;
  int sum4 = 0;
  for (int i4 : recomputed.index4) sum4 += i4;
  EXPECT_EQ(sum4, 4 * eulerCharacteristic(p.mesh)) << "Poincare-Hopf";
  EXPECT_NEAR(recomputed.indexSum, eulerCharacteristic(p.mesh), 1e-9);
  EXPECT_EQ(r.solver.inconsistentConstraints, 0);
}

// The vertex nearest a direction on the unit sphere.
int vertexToward(const TriMesh& mesh, Vec3 d) {
  d.normalize();
  int best = -1;
  double bestDot = -2;
  for (auto v : mesh.vertices())
    if (dot(mesh.point(v).normalized(), d) > bestDot) bestDot = dot(mesh.point(v).normalized(), d), best = v.idx();
  return best;
}

}  // namespace

TEST(IndexTargets, SphereTargetsMetExactlyAndZeroForbids) {
  Problem p = sphere();
  CrossFieldResult plain = computeCrossField(p.mesh, p.geometry, p.constraints, {});
  ASSERT_EQ(plain.indices.singularities.size(), 8u);
  // A +1/2 (valence-2) singularity at a face centre of the cube, and no singularity at
  // any vertex near the 8 corners, where the unconstrained field puts them.
  const int top = vertexToward(p.mesh, Vec3(0, 0, 1));
  ASSERT_EQ(plain.indices.index4[top], 0);
  std::vector<IndexTarget> targets = {{top, 2}};
  for (const Singularity& s : plain.indices.singularities) targets.push_back({s.vertex, 0});
  p.constraints.indexTargets = mergeIndexTargets({}, targets);
  CrossFieldResult r = computeCrossField(p.mesh, p.geometry, p.constraints, {});
  expectTargetsMet(p, r, targets);
  EXPECT_EQ(r.indexConstraints, 9);
  for (const Singularity& s : plain.indices.singularities) EXPECT_EQ(r.indices.index4[s.vertex], 0);
  EXPECT_EQ(r.indices.index4[top], 2);
  EXPECT_GT(r.energy, plain.energy) << "the constrained field is less smooth";
}

TEST(IndexTargets, EveryVertexPrescribedGivesExactlyThoseSingularities) {
  Problem p = sphere();
  // Eight +1/4 at the octahedron directions and two more (sum 2 = chi), 0 elsewhere:
  // a closed free area, sum checked, and the field has these singularities only.
  std::vector<int> cones = {vertexToward(p.mesh, Vec3(1, 0, 0)),  vertexToward(p.mesh, Vec3(-1, 0, 0)),
                            vertexToward(p.mesh, Vec3(0, 1, 0)),  vertexToward(p.mesh, Vec3(0, -1, 0)),
                            vertexToward(p.mesh, Vec3(0, 0, 1)),  vertexToward(p.mesh, Vec3(0, 0, -1)),
                            vertexToward(p.mesh, Vec3(1, 1, 1)),  vertexToward(p.mesh, Vec3(-1, -1, -1))};
  std::vector<IndexTarget> targets;
  for (auto v : p.mesh.vertices()) {
    const bool cone = std::find(cones.begin(), cones.end(), v.idx()) != cones.end();
    targets.push_back({v.idx(), cone ? 1 : 0});
  }
  p.constraints.indexTargets = targets;
  IndexTargetCheck check = checkIndexTargets(p.mesh, p.geometry, p.constraints);
  EXPECT_TRUE(check.feasible) << check.message;
  EXPECT_EQ(check.closedAreas, 1);
  CrossFieldResult r = computeCrossField(p.mesh, p.geometry, p.constraints, {});
  expectTargetsMet(p, r, targets);
  ASSERT_EQ(r.indices.singularities.size(), 8u);
  for (const Singularity& s : r.indices.singularities)
    EXPECT_NE(std::find(cones.begin(), cones.end(), s.vertex), cones.end()) << s.vertex;
  // A closed area sums to chi: rows = vertices, one dependent (consistent) row dropped.
  EXPECT_EQ(r.solver.droppedConstraints, 1);
}

TEST(IndexTargets, PoincareHopfViolationRefusedBeforeSolving) {
  Problem p = sphere();
  const int one = vertexToward(p.mesh, Vec3(0.3, 0.2, 1));
  std::vector<IndexTarget> targets;
  for (auto v : p.mesh.vertices()) targets.push_back({v.idx(), v.idx() == one ? 1 : 0});
  p.constraints.indexTargets = targets;
  IndexTargetCheck check = checkIndexTargets(p.mesh, p.geometry, p.constraints);
  EXPECT_FALSE(check.feasible);
  try {
    computeCrossField(p.mesh, p.geometry, p.constraints, {});
    ADD_FAILURE() << "solved";
  } catch (const IndexTargetError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("Poincare-Hopf"), std::string::npos) << m;
    EXPECT_NE(m.find("sum to 1/4"), std::string::npos) << m;
    EXPECT_NE(m.find("fixed at 2"), std::string::npos) << m;
    EXPECT_NE(m.find("vertex " + std::to_string(one) + " (1/4)"), std::string::npos) << m;
  }
  // Fewer targets than vertices: not closed, nothing to check before solving.
  targets.pop_back();
  if (targets.back().vertex == one) targets.pop_back();
  p.constraints.indexTargets = targets;
  EXPECT_TRUE(checkIndexTargets(p.mesh, p.geometry, p.constraints).feasible);
}

TEST(IndexTargets, TorusPairAndScopeOutsideVertexAndBoundaryAndComplex) {
  Problem p;
  p.mesh = test::makeTorus(2.0, 0.7, 48, 24);
  p.geometry = computeSurfaceGeometry(p.mesh);
  p.constraints = collectFieldConstraints(p.mesh, p.geometry, {});  // curvature: the parallel field
  CrossFieldResult plain = computeCrossField(p.mesh, p.geometry, p.constraints, {});
  ASSERT_TRUE(plain.indices.singularities.empty());
  // A +-1/4 pair on the torus (chi 0): met, and nothing else appears with a forbidden ring.
  const int a = 24 * 10 + 3, b = 24 * 20 + 12;
  std::vector<IndexTarget> targets = {{a, 1}, {b, -1}};
  p.constraints.indexTargets = targets;
  CrossFieldResult r = computeCrossField(p.mesh, p.geometry, p.constraints, {});
  expectTargetsMet(p, r, targets);
  // With every other vertex at 0 (sum 0 = chi): exactly the pair.
  std::vector<IndexTarget> all;
  for (auto v : p.mesh.vertices()) all.push_back({v.idx(), v.idx() == a ? 1 : v.idx() == b ? -1 : 0});
  p.constraints.indexTargets = all;
  CrossFieldResult only = computeCrossField(p.mesh, p.geometry, p.constraints, {});
  expectTargetsMet(p, only, all);
  EXPECT_EQ(only.indices.singularities.size(), 2u);

  // Scope: a target outside the free faces must equal the fixed index there.
  FieldScope scope;
  scope.faceFree.assign(p.mesh.n_faces(), 0);
  for (int f = 0; f < 200; ++f) scope.faceFree[f] = 1;
  std::vector<char> near(p.mesh.n_vertices(), 0);
  for (auto f : p.mesh.faces())
    if (scope.faceFree[f.idx()])
      for (auto v : f.vertices()) near[v.idx()] = 1;
  int outside = -1;
  for (auto v : p.mesh.vertices())
    if (!near[v.idx()]) outside = v.idx();
  ASSERT_GE(outside, 0);
  p.constraints.indexTargets = {{outside, -1}};
  try {
    computeCrossField(p.mesh, p.geometry, p.constraints, {}, scope, &plain.field);
    ADD_FAILURE() << "solved";
  } catch (const IndexTargetError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot change"), std::string::npos) << e.what();
  }
  p.constraints.indexTargets = {{outside, 0}};
  CrossFieldResult same = computeCrossField(p.mesh, p.geometry, p.constraints, {}, scope, &plain.field);
  EXPECT_EQ(same.indexConstraints, 0);

  // The complex solver cannot honour targets: refused, documented.
  CrossFieldOptions complex;
  complex.solver = FieldSolverKind::Complex;
  p.constraints.indexTargets = targets;
  try {
    computeCrossField(p.mesh, p.geometry, p.constraints, complex);
    ADD_FAILURE() << "solved";
  } catch (const IndexTargetError& e) {
    EXPECT_NE(std::string(e.what()).find("complex"), std::string::npos) << e.what();
  }

  // A mesh-boundary vertex takes no target.
  Problem flat;
  flat.mesh = test::makeGridPatch(6);
  flat.geometry = computeSurfaceGeometry(flat.mesh);
  flat.constraints.indexTargets = {{0, 1}};
  try {
    computeCrossField(flat.mesh, flat.geometry, flat.constraints, {});
    ADD_FAILURE() << "solved";
  } catch (const IndexTargetError& e) {
    EXPECT_NE(std::string(e.what()).find("boundary"), std::string::npos) << e.what();
  }
}
