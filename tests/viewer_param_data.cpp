// The viewer's integer-grid map draw data (viewer/ParamData.cpp) without a window: the
// per-corner vertex arrays (unshared corners, uv per corner, flipped / degenerate
// flags) and that what is drawn matches what core computed. ParamData.cpp only needs
// core (and FieldData.cpp, compiled into viewer_field_data.cpp), so it is compiled into
// this test directly (the viewer is an executable, not a library).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "../viewer/ParamData.cpp"  // NOLINT(bugprone-suspicious-include)
#include "TestPaths.h"
#include "mesh/MeshIO.h"

namespace {

using quadcage::IntegerGridMap;
using quadcage::TriMesh;
using quadcage::Uv;
using quadcage::Vec3;
using quadcage::viewer::kParamDegenerate;
using quadcage::viewer::kParamFlipped;
using quadcage::viewer::kParamOk;
using quadcage::viewer::makeParamDrawData;
using quadcage::viewer::ParamDrawData;

// The unit square in z = 0 as two triangles: face 0 = (0, 1, 2), face 1 = (0, 2, 3).
TriMesh twoTriangles() {
  TriMesh mesh;
  std::vector<TriMesh::VertexHandle> v;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}) v.push_back(mesh.add_vertex(p));
  mesh.add_face(v[0], v[1], v[2]);
  mesh.add_face(v[0], v[2], v[3]);
  return mesh;
}

// A map that gives corner (f, vertex) the uv uvOf(f, position of vertex).
template <typename F>
IntegerGridMap mapOf(const TriMesh& mesh, F uvOf) {
  IntegerGridMap map;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{-99.0, -99.0});
  for (auto h : mesh.halfedges())
    if (!h.is_boundary()) map.cornerUv[h.idx()] = uvOf(h.face().idx(), mesh.point(h.to()));
  return map;
}

TEST(ViewerParamData, TwoTrianglesOneFlippedGetUnsharedCornersInFaceOrder) {
  const TriMesh mesh = twoTriangles();
  // Face 0: uv = 3 * (x, y) + (1, 2) (orientation kept). Face 1: u and v swapped, a
  // mirror image: its uv signed area is negative.
  const IntegerGridMap map = mapOf(mesh, [](int f, const Vec3& p) {
    return f == 0 ? Uv{3 * p[0] + 1, 3 * p[1] + 2} : Uv{p[1], p[0]};
  });
  const ParamDrawData d = makeParamDrawData(mesh, map);
  ASSERT_EQ(d.triangleCount(), 2u);
  ASSERT_EQ(d.cornerCount(), 6u);
  ASSERT_EQ(d.positions.size(), 18u);
  ASSERT_EQ(d.normals.size(), 18u);
  ASSERT_EQ(d.uvs.size(), 12u);
  ASSERT_EQ(d.flags.size(), 6u);
  EXPECT_EQ(d.flipped, 1);
  EXPECT_EQ(d.degenerate, 0);

  for (int t = 0; t < 2; ++t) {
    auto f = mesh.face_handle(static_cast<unsigned>(t));
    auto h = mesh.halfedge_handle(f);
    // Corner order of core's faceUvs: from(halfedge(f)), to(halfedge(f)), to(next).
    const TriMesh::VertexHandle corner[3] = {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h),
                                            mesh.to_vertex_handle(mesh.next_halfedge_handle(h))};
    for (int k = 0; k < 3; ++k) {
      const size_t c = 3 * t + k;
      const Vec3 p = mesh.point(corner[k]);
      for (int a = 0; a < 3; ++a) EXPECT_FLOAT_EQ(d.positions[3 * c + a], static_cast<float>(p[a]));
      const Uv expected = t == 0 ? Uv{3 * p[0] + 1, 3 * p[1] + 2} : Uv{p[1], p[0]};
      EXPECT_FLOAT_EQ(d.uvs[2 * c], static_cast<float>(expected[0])) << "triangle " << t << " corner " << k;
      EXPECT_FLOAT_EQ(d.uvs[2 * c + 1], static_cast<float>(expected[1])) << "triangle " << t << " corner " << k;
      // A flat square: every normal is +z.
      EXPECT_NEAR(d.normals[3 * c + 2], 1.0f, 1e-6f);
      EXPECT_EQ(d.flags[c], t == 0 ? kParamOk : kParamFlipped);
    }
  }
  // The shared vertices 0 and 2 appear once per triangle, with each face's own uv: the
  // uv of vertex 0 is (1, 2) in face 0 and (0, 0) in face 1.
  int seen = 0;
  for (size_t c = 0; c < 6; ++c)
    if (d.positions[3 * c] == 0.0f && d.positions[3 * c + 1] == 0.0f) {
      ++seen;
      const bool first = c < 3;
      EXPECT_FLOAT_EQ(d.uvs[2 * c], first ? 1.0f : 0.0f);
      EXPECT_FLOAT_EQ(d.uvs[2 * c + 1], first ? 2.0f : 0.0f);
    }
  EXPECT_EQ(seen, 2);
}

TEST(ViewerParamData, ZeroUvAreaAndMissingUvsAreDegenerate) {
  const TriMesh mesh = twoTriangles();
  // Face 1 collapsed onto a line in uv: zero signed area.
  const IntegerGridMap map = mapOf(mesh, [](int f, const Vec3& p) {
    return f == 0 ? Uv{p[0], p[1]} : Uv{p[0] + p[1], 2 * (p[0] + p[1])};
  });
  const ParamDrawData d = makeParamDrawData(mesh, map);
  EXPECT_EQ(d.flipped, 0);
  EXPECT_EQ(d.degenerate, 1);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(d.flags[k], kParamOk);
    EXPECT_EQ(d.flags[3 + k], kParamDegenerate);
  }
  // No uvs at all: everything degenerate, nothing read out of bounds.
  const ParamDrawData empty = makeParamDrawData(mesh, IntegerGridMap{});
  EXPECT_EQ(empty.triangleCount(), 2u);
  EXPECT_EQ(empty.degenerate, 2);
  EXPECT_EQ(empty.flipped, 0);
}

TEST(ViewerParamData, TorusMapDrawsWhatCoreComputed) {
  const quadcage::TriMeshLoad load = quadcage::loadTriMesh(quadcage::test::samplePath("torus.obj"));
  quadcage::viewer::ParamSettings settings;
  settings.targetFaces = 500;
  const quadcage::viewer::ParamOutput out = quadcage::viewer::computeParamView(load.mesh, {}, settings);
  EXPECT_EQ(out.faces, load.mesh.n_faces());
  EXPECT_EQ(out.draw.triangleCount(), load.mesh.n_faces());
  // The legend's counts (the drawn triangles' own classification) are core's.
  EXPECT_EQ(out.draw.flipped, out.flipped);
  EXPECT_EQ(out.draw.degenerate, out.degenerate);
  EXPECT_GT(out.edgeLength, 0.0);
  EXPECT_NEAR(out.mapArea, 500.0, 250.0) << "about the target number of grid cells";
  // The overlay is the field under the map: genus 1, disk cuts, no singularity needed.
  EXPECT_EQ(out.field.faces, out.faces);
  EXPECT_GT(out.field.diskCutEdges, 0);
  EXPECT_GT(out.secondsTotal, 0.0);
  for (float uv : out.draw.uvs) ASSERT_TRUE(std::isfinite(uv));

  quadcage::viewer::ParamSettings bad;
  bad.targetFaces = 0;
  EXPECT_THROW(quadcage::viewer::computeParamView(load.mesh, {}, bad), std::invalid_argument);
}

}  // namespace
