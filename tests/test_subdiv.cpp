// Catmull-Clark through OpenSubdiv against closed-form values on the unit cube.
#include <gtest/gtest.h>

#include <cmath>

#include "subdiv/Subdivision.h"

using namespace quadcage;

namespace {

PolyMesh unitCube() {
  PolyMesh cube;
  std::vector<OpenMesh::VertexHandle> v;
  for (int i = 0; i < 8; ++i)
    v.push_back(cube.add_vertex(Vec3((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5)));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) cube.add_face({v[f[0]], v[f[1]], v[f[2]], v[f[3]]});
  return cube;
}

}  // namespace

TEST(Subdivision, FaceCountsGrowByFour) {
  PolyMesh cube = unitCube();
  for (int level = 0; level <= 4; ++level) {
    SubdivisionResult r = subdivide(cube, {level, false});
    EXPECT_EQ(r.mesh.n_faces(), 6u * (1u << (2 * level))) << "level " << level;
    // Closed: V - E + F = 2 at every level.
    EXPECT_EQ(static_cast<long>(r.mesh.n_vertices()) - static_cast<long>(r.mesh.n_edges()) +
                  static_cast<long>(r.mesh.n_faces()),
              2);
  }
}

TEST(Subdivision, CubeCornerAndFaceCentreLimits) {
  PolyMesh cube = unitCube();
  SubdivisionResult r = subdivide(cube, {1, true});
  // Level-1 vertices: 8 corners first (OpenSubdiv orders child vertices from faces,
  // edges, vertices); find them by direction instead of relying on order.
  int corners = 0, centres = 0;
  for (auto v : r.mesh.vertices()) {
    Vec3 p = r.mesh.point(v);
    int big = 0;
    for (int k = 0; k < 3; ++k) big += std::fabs(p[k]) > 0.2;
    if (big == 3) {
      ++corners;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::fabs(p[k]), 0.25, 1e-12);
    }
    if (big == 1) {
      ++centres;
      for (int k = 0; k < 3; ++k)
        if (std::fabs(p[k]) > 0.2) { EXPECT_NEAR(std::fabs(p[k]), 34.0 / 81.0, 1e-12); }
    }
    // Unit normals that point outward.
    Vec3 n = r.limitNormals[v.idx()];
    EXPECT_NEAR(n.norm(), 1.0, 1e-9);
    EXPECT_GT(dot(n, p), 0);
  }
  EXPECT_EQ(corners, 8);
  EXPECT_EQ(centres, 6);
}

TEST(Subdivision, LimitEvaluatorMatchesProjectedVertices) {
  PolyMesh cube = unitCube();
  LimitEvaluator evaluator(cube);
  EXPECT_EQ(evaluator.numFaces(), 6);
  // Face centre (s,t) = (0.5,0.5) of every face is at 34/81 along its axis.
  for (int f = 0; f < 6; ++f) {
    LimitSample s = evaluator.evaluate(f, 0.5, 0.5);
    double maxAbs = std::max({std::fabs(s.position[0]), std::fabs(s.position[1]), std::fabs(s.position[2])});
    EXPECT_NEAR(maxAbs, 34.0 / 81.0, 1e-12);
    EXPECT_NEAR(s.normal.norm(), 1.0, 1e-12);
    EXPECT_GT(dot(s.normal, s.position), 0);
    // Corner (0,0) is a cube corner's limit.
    LimitSample c = evaluator.evaluate(f, 0.0, 0.0);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(std::fabs(c.position[k]), 0.25, 1e-12);
  }
  EXPECT_THROW(evaluator.evaluate(6, 0.5, 0.5), std::out_of_range);
}

TEST(Subdivision, OpenQuadGridKeepsBoundaryCorners) {
  // Edge-and-corner boundary interpolation: the corners of an open patch stay put.
  PolyMesh grid;
  std::vector<OpenMesh::VertexHandle> v;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) v.push_back(grid.add_vertex(Vec3(i, j, 0)));
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      grid.add_face({v[j * 3 + i], v[j * 3 + i + 1], v[(j + 1) * 3 + i + 1], v[(j + 1) * 3 + i]});
  SubdivisionResult r = subdivide(grid, {3, true});
  EXPECT_EQ(r.mesh.n_faces(), 4u * 64u);
  int cornersFound = 0;
  for (auto vh : r.mesh.vertices()) {
    Vec3 p = r.mesh.point(vh);
    EXPECT_NEAR(p[2], 0.0, 1e-12);  // flat stays flat
    for (Vec3 corner : {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(2, 2, 0)})
      if ((p - corner).norm() < 1e-12) ++cornersFound;
  }
  EXPECT_EQ(cornersFound, 4);
}

TEST(Subdivision, BadLevelsRejected) {
  PolyMesh cube = unitCube();
  EXPECT_THROW(subdivide(cube, {-1, false}), std::invalid_argument);
  EXPECT_THROW(subdivide(cube, {9, false}), std::invalid_argument);
  EXPECT_THROW(subdivide(PolyMesh(), {1, false}), std::invalid_argument);
}
