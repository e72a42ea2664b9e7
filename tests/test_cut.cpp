// Cut graph: cutting along it gives one disk per component, every singularity on it.
#include <gtest/gtest.h>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "cut/CutGraph.h"
#include "field/CrossFieldSolver.h"
#include "mesh/MeshIO.h"

using namespace quadcage;

namespace {

void expectDiskCut(const TriMesh& mesh, const SurfaceGeometry& geometry, const std::vector<int>& singular,
                   const std::string& label) {
  CutGraph cut = computeCutGraph(mesh, geometry, singular);
  CutMeshTopology topo = cutMeshTopology(mesh, cut);
  EXPECT_EQ(topo.components, 1) << label;
  EXPECT_EQ(topo.eulerCharacteristic, 1) << label << ": the cut mesh is not a disk";
  for (int s : singular) {
    auto v = OpenMesh::make_smart(mesh.vertex_handle(static_cast<unsigned>(s)), mesh);
    bool onCut = v.is_boundary();
    for (auto e : v.edges()) onCut = onCut || cut.isCut(e.idx());
    EXPECT_TRUE(onCut) << label << ": singular vertex " << s << " is not on the cut";
  }
  // Singular vertices get one instance per incident cut edge (interior) or +1 (boundary).
  std::vector<int> instances(mesh.n_vertices(), 0);
  for (int i = 0; i < topo.instances; ++i) ++instances[topo.instanceVertex[i]];
  for (auto v : mesh.vertices()) {
    int cutDegree = 0;
    for (auto e : v.edges()) cutDegree += cut.isCut(e.idx());
    int expected = v.is_boundary() ? cutDegree + 1 : std::max(cutDegree, 1);
    EXPECT_EQ(instances[v.idx()], expected) << label << " vertex " << v.idx();
  }
}

class SampleCut : public ::testing::TestWithParam<const char*> {};

TEST_P(SampleCut, CutMeshIsADiskWithSingularitiesOnIt) {
  TriMeshLoad load = loadTriMesh(quadcage::test::samplePath(GetParam()));
  SurfaceGeometry geometry = computeSurfaceGeometry(load.mesh);
  FieldConstraints constraints = collectFieldConstraints(load.mesh, geometry, {});
  CrossFieldResult field = computeCrossField(load.mesh, geometry, constraints, {});
  std::vector<int> singular;
  for (const auto& s : field.indices.singularities) singular.push_back(s.vertex);
  expectDiskCut(load.mesh, geometry, singular, GetParam());
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleCut,
                         ::testing::Values("bob_small.obj", "torus.obj", "spot.obj", "kitten.obj", "fertility.obj",
                                           "fandisk.obj", "camelhead.obj"),
                         [](const auto& info) {
                           std::string name = info.param;
                           return name.substr(0, name.find('.'));
                         });

TEST(CutGraph, TorusWithoutSingularitiesKeepsTwoLoops) {
  TriMesh torus = quadcage::test::makeTorus(2.0, 0.7, 24, 12);
  SurfaceGeometry geometry = computeSurfaceGeometry(torus);
  CutGraph cut = computeCutGraph(torus, geometry, {});
  EXPECT_EQ(cut.singularityCutEdges, 0);
  // Two loops meeting at one vertex: every cut vertex has degree 2 except one of degree 4.
  std::vector<int> degree(torus.n_vertices(), 0);
  for (auto e : torus.edges())
    if (cut.isCut(e.idx())) {
      ++degree[e.v0().idx()];
      ++degree[e.v1().idx()];
    }
  int four = 0, other = 0;
  for (int d : degree) {
    if (d == 4) ++four;
    else if (d != 0 && d != 2) ++other;
  }
  EXPECT_LE(four, 2);  // two loops meet in one vertex, or are joined by a path (two degree-3)
  EXPECT_EQ(other + four > 0, true);
  expectDiskCut(torus, geometry, {}, "torus");
}

TEST(CutGraph, SphereCutIsATreeThroughTheSingularities) {
  TriMesh sphere = quadcage::test::makeCubeSurface(6, true);
  SurfaceGeometry geometry = computeSurfaceGeometry(sphere);
  std::vector<int> singular = {0, 5, 17, 40};
  CutGraph cut = computeCutGraph(sphere, geometry, singular);
  EXPECT_EQ(cut.diskCutEdges, 0);  // pruned away completely on a sphere
  EXPECT_GT(cut.singularityCutEdges, 0);
  expectDiskCut(sphere, geometry, singular, "sphere");
}

TEST(CutGraph, OpenPatchNeedsNoCut) {
  TriMesh patch = quadcage::test::makeGridPatch(5);
  SurfaceGeometry geometry = computeSurfaceGeometry(patch);
  CutGraph cut = computeCutGraph(patch, geometry, {});
  EXPECT_EQ(cut.cutEdges(), 0);
  expectDiskCut(patch, geometry, {}, "patch");
  // An interior singularity is joined to the boundary.
  std::vector<int> singular = {3 * 6 + 3};
  CutGraph withSingularity = computeCutGraph(patch, geometry, singular);
  EXPECT_EQ(withSingularity.diskCutEdges, 0);
  EXPECT_GE(withSingularity.singularityCutEdges, 2);
  expectDiskCut(patch, geometry, singular, "patch with singularity");
}

}  // namespace
