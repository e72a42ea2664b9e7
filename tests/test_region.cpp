// Regions for local remeshing (thesis 3.1): the definition's sets, their disjointness,
// local indices, and the special cases of figure 3.3.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "local/Region.h"
#include "mesh/MeshIO.h"

using namespace quadcage;

namespace {

// Faces whose centroid satisfies `inside`.
template <class Predicate>
std::vector<int> facesWhere(const TriMesh& mesh, Predicate inside) {
  std::vector<int> faces;
  for (auto f : mesh.faces()) {
    Vec3 c(0, 0, 0);
    for (auto v : f.vertices()) c += mesh.point(v) / 3.0;
    if (inside(c)) faces.push_back(f.idx());
  }
  return faces;
}

// The definition's invariants, whatever the region.
void expectConsistent(const TriMesh& mesh, const Region& r) {
  std::set<int> inner(r.innerFaces.begin(), r.innerFaces.end());
  for (int f : r.outerFaces) EXPECT_EQ(inner.count(f), 0u);
  // V_R = vertices of inner faces; outer faces = the others touching V_R.
  for (auto f : mesh.faces()) {
    bool touches = false;
    for (auto v : f.vertices()) touches = touches || r.isRegionVertex[v.idx()];
    const RegionRole role = r.faceRole[f.idx()];
    if (inner.count(f.idx())) EXPECT_EQ(role, RegionRole::Inner);
    else EXPECT_EQ(role, touches ? RegionRole::Outer : RegionRole::None);
  }
  // Edge sets are disjoint and follow the face roles.
  for (auto e : mesh.edges()) {
    auto faceRole = [&](OpenMesh::SmartHalfedgeHandle h) {
      return h.is_boundary() ? RegionRole::None : r.faceRole[h.face().idx()];
    };
    RegionRole a = faceRole(e.h0()), b = faceRole(e.h1());
    RegionRole expected = RegionRole::None;
    if (a == RegionRole::Inner && b == RegionRole::Inner) expected = RegionRole::Inner;
    else if (a == RegionRole::Outer && b == RegionRole::Outer) expected = RegionRole::Outer;
    else if (a == RegionRole::Inner || b == RegionRole::Inner) expected = RegionRole::Boundary;
    EXPECT_EQ(r.edgeRole[e.idx()], expected);
  }
  // Half-edges pointing to region vertices, split by their face.
  size_t halfedges = 0;
  for (auto h : mesh.halfedges())
    if (!h.is_boundary() && r.isRegionVertex[h.to().idx()]) {
      ++halfedges;
      EXPECT_EQ(r.halfedgeRole[h.idx()], r.faceRole[h.face().idx()]);
    }
  EXPECT_EQ(r.innerHalfedges.size() + r.outerHalfedges.size(), halfedges);
  // Local indices are bijections.
  ASSERT_EQ(r.localFace.size(), r.innerFaces.size() + r.outerFaces.size());
  for (size_t i = 0; i < r.localFace.size(); ++i) EXPECT_EQ(r.faceIndex[r.localFace[i]], static_cast<int>(i));
  ASSERT_EQ(r.localEdge.size(), r.innerEdges.size() + r.boundaryEdges.size() + r.outerEdges.size());
  for (size_t i = 0; i < r.localEdge.size(); ++i) EXPECT_EQ(r.edgeIndex[r.localEdge[i]], static_cast<int>(i));
  for (size_t i = 0; i < r.localHalfedge.size(); ++i) EXPECT_EQ(r.halfedgeIndex[r.localHalfedge[i]], static_cast<int>(i));
  // Inner faces come first in idx_T.
  for (size_t i = 0; i < r.innerFaces.size(); ++i) EXPECT_EQ(r.faceRole[r.localFace[i]], RegionRole::Inner);
}

}  // namespace

TEST(Region, InteriorPatchOfAGrid) {
  TriMesh mesh = quadcage::test::makeGridPatch(10);
  Region r = makeRegion(mesh, facesWhere(mesh, [](const Vec3& c) {
    return c[0] > 0.3 && c[0] < 0.7 && c[1] > 0.3 && c[1] < 0.7;
  }));
  expectConsistent(mesh, r);
  EXPECT_EQ(r.innerFaces.size(), 32u);   // 4 x 4 squares
  EXPECT_EQ(r.vertices.size(), 25u);
  EXPECT_EQ(r.components, 1);
  EXPECT_TRUE(r.componentHasOuterFaces[0]);
  EXPECT_FALSE(r.touchesMeshBoundary);
  EXPECT_EQ(r.eulerCharacteristic, 1);
  EXPECT_EQ(r.boundaryLoops, 1);
  EXPECT_EQ(r.boundaryEdges.size(), 16u);
}

TEST(Region, TouchingTheMeshBoundaryInterruptsTheRing) {
  TriMesh mesh = quadcage::test::makeGridPatch(10);
  Region r = makeRegion(mesh, facesWhere(mesh, [](const Vec3& c) { return c[0] < 0.2; }));
  expectConsistent(mesh, r);
  EXPECT_TRUE(r.touchesMeshBoundary);
  EXPECT_EQ(r.boundaryLoops, 1);  // the region's rim: part region boundary, part mesh boundary
  EXPECT_EQ(r.eulerCharacteristic, 1);
  for (int f : r.outerFaces) {
    Vec3 c(0, 0, 0);
    for (auto v : OpenMesh::make_smart(mesh.face_handle(f), mesh).vertices()) c += mesh.point(v) / 3.0;
    EXPECT_LT(c[0], 0.31);
  }
}

TEST(Region, LoopAroundATorusHasTwoRims) {
  TriMesh mesh = quadcage::test::makeTorus(2.0, 0.5, 24, 12);
  Region r = makeRegion(mesh, facesWhere(mesh, [](const Vec3& c) { return c[0] > 0 && std::fabs(c[1]) < 0.6; }));
  expectConsistent(mesh, r);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.boundaryLoops, 2);
  EXPECT_EQ(r.eulerCharacteristic, 0);  // an annulus
}

TEST(Region, TorusMinusADiskKeepsTheGenus) {
  TriMesh mesh = quadcage::test::makeTorus(2.0, 0.5, 24, 12);
  // Remove the fan of one vertex grown by a ring: a disk.
  std::vector<int> fan;
  for (auto f : OpenMesh::make_smart(mesh.vertex_handle(0), mesh).faces()) fan.push_back(f.idx());
  std::vector<int> hole = growFaces(mesh, fan, 1), kept;
  std::set<int> removed(hole.begin(), hole.end());
  for (auto f : mesh.faces())
    if (!removed.count(f.idx())) kept.push_back(f.idx());
  Region r = makeRegion(mesh, kept);
  expectConsistent(mesh, r);
  EXPECT_EQ(r.boundaryLoops, 1);
  EXPECT_EQ(r.eulerCharacteristic, -1);  // genus 1 with one hole: 2 - 2g - b
}

TEST(Region, SeveralComponents) {
  TriMesh mesh = quadcage::test::makeGridPatch(12);
  Region r = makeRegion(mesh, facesWhere(mesh, [](const Vec3& c) {
    return (c[0] < 0.25 && c[1] < 0.25) || (c[0] > 0.6 && c[1] > 0.6);
  }));
  expectConsistent(mesh, r);
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.boundaryLoops, 2);
}

TEST(Region, WholeMeshHasNoOuterFaces) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("kitten.obj")).mesh;
  std::vector<int> all(mesh.n_faces());
  for (size_t f = 0; f < all.size(); ++f) all[f] = static_cast<int>(f);
  Region r = makeRegion(mesh, all);
  expectConsistent(mesh, r);
  EXPECT_TRUE(r.outerFaces.empty());
  EXPECT_TRUE(r.boundaryEdges.empty());
  EXPECT_EQ(r.innerEdges.size(), mesh.n_edges());
  EXPECT_EQ(r.components, 1);
  EXPECT_FALSE(r.componentHasOuterFaces[0]);
  EXPECT_EQ(r.eulerCharacteristic, 0);  // kitten: genus 1
  EXPECT_EQ(r.boundaryLoops, 0);
}

TEST(Region, WholeComponentBesideAPartialOne) {
  // Two tori: all of one, part of the other.
  TriMesh a = quadcage::test::makeTorus(2.0, 0.5, 16, 8), b = quadcage::test::makeTorus(2.0, 0.5, 16, 8);
  TriMesh mesh = a;
  std::vector<TriMesh::VertexHandle> map;
  for (auto v : b.vertices()) map.push_back(mesh.add_vertex(b.point(v) + Vec3(10, 0, 0)));
  for (auto f : b.faces()) {
    std::vector<TriMesh::VertexHandle> corners;
    for (auto v : f.vertices()) corners.push_back(map[v.idx()]);
    mesh.add_face(corners);
  }
  Region r = makeRegion(mesh, facesWhere(mesh, [](const Vec3& c) { return c[0] < 5 || c[1] > 0.5; }));
  expectConsistent(mesh, r);
  EXPECT_EQ(r.components, 2);
  int whole = 0;
  for (int c = 0; c < r.components; ++c) whole += r.componentHasOuterFaces[c] ? 0 : 1;
  EXPECT_EQ(whole, 1);
}

TEST(Region, GrowingAddsRingsAndBadInputIsRefused) {
  TriMesh mesh = quadcage::test::makeGridPatch(10);
  std::vector<int> seed = {110};
  std::vector<int> one = growFaces(mesh, seed, 1), two = growFaces(mesh, seed, 2);
  EXPECT_GT(one.size(), seed.size());
  EXPECT_GT(two.size(), one.size());
  Region r = makeRegion(mesh, one);
  // One ring through vertices = the seed's outer faces plus the seed.
  EXPECT_EQ(one.size(), makeRegion(mesh, seed).outerFaces.size() + 1);
  expectConsistent(mesh, r);
  EXPECT_THROW(makeRegion(mesh, {}), std::invalid_argument);
  EXPECT_THROW(makeRegion(mesh, {100000}), std::invalid_argument);
}
