// Cone turning (quality/ConeTurning.h): a seamless map turns around a cone of index n/4
// by (4 - n) pi / 2, or by whole turns less where the cone's point left its fan.
#include <gtest/gtest.h>

#include <cmath>

#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "quality/ConeTurning.h"
#include "session/Pipeline.h"

using namespace quadcage;

namespace {

// A closed fan of `angles.size()` triangles around vertex 0; face k maps its corners to
// (0, 0), a unit vector at the sum of the angles before k, and one at that plus angles[k]
// (each face in its own chart, as across seams).
struct Fan {
  TriMesh mesh;
  IntegerGridMap map;
};

Fan makeFan(const std::vector<double>& anglesDegrees) {
  Fan fan;
  const int n = int(anglesDegrees.size());
  auto centre = fan.mesh.add_vertex(Vec3(0, 0, 0));
  std::vector<OpenMesh::VertexHandle> ring;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * M_PI * k / n;
    ring.push_back(fan.mesh.add_vertex(Vec3(std::cos(t), std::sin(t), 0.1 * (k % 2))));
  }
  for (int k = 0; k < n; ++k) fan.mesh.add_face(centre, ring[k], ring[(k + 1) % n]);
  fan.map.cornerUv.assign(fan.mesh.n_halfedges(), Uv{0, 0});
  double start = 0;
  for (int k = 0; k < n; ++k) {
    auto f = OpenMesh::make_smart(fan.mesh.face_handle(unsigned(k)), fan.mesh);
    const double a0 = start * M_PI / 180, a1 = (start + anglesDegrees[k]) * M_PI / 180;
    for (auto h : f.halfedges()) {
      if (h.to() == centre) fan.map.cornerUv[h.idx()] = {0, 0};
      else if (h.to() == ring[k]) fan.map.cornerUv[h.idx()] = {std::cos(a0), std::sin(a0)};
      else fan.map.cornerUv[h.idx()] = {std::cos(a1), std::sin(a1)};
    }
    start += anglesDegrees[k];
  }
  return fan;
}

}  // namespace

TEST(ConeTurning, ValenceFiveConeTurnsFiveQuarters) {
  const Fan fan = makeFan({90, 90, 90, 90, 90});
  const ConeTurning t = measureConeTurning(fan.mesh, fan.map, {0}, {-1, 0, 0, 0, 0, 0});
  EXPECT_EQ(t.cones, 1);
  EXPECT_TRUE(t.wrongTurning.empty());
  // The same fan read as a cone of index +1/4 (three quarters) is wrong by two quarters.
  const ConeTurning asValenceThree = measureConeTurning(fan.mesh, fan.map, {0}, {1, 0, 0, 0, 0, 0});
  ASSERT_EQ(asValenceThree.wrongTurning.size(), 1u);
  EXPECT_NEAR(asValenceThree.turningError[0], 2.0, 1e-9);
}

TEST(ConeTurning, FanAFullTurnShortIsReported) {
  // Four thin triangles and one folded: the map turns a quarter, not five.
  const Fan fan = makeFan({30, 30, 30, 30, -30});
  const ConeTurning t = measureConeTurning(fan.mesh, fan.map, {0}, {-1, 0, 0, 0, 0, 0});
  ASSERT_EQ(t.wrongTurning.size(), 1u);
  EXPECT_EQ(t.wrongTurning[0], 0);
  EXPECT_NEAR(t.turningError[0], -4.0, 1e-9);
  // Boundary vertices and vertices without an index are not measured.
  const ConeTurning ring = measureConeTurning(fan.mesh, fan.map, {1, 2, 17}, {0, 0, 0, 0, 0, 0});
  EXPECT_EQ(ring.cones, 0);
}

TEST(ConeTurning, FlipFreeSampleMapTurnsEveryConeByItsIndex) {
  TriMesh mesh = loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh;
  const FieldStage stage = runFieldStage(mesh, {});
  MiqOptions options;
  options.targetFaces = 2000;
  const MapStage map = runMapStage(mesh, stage, options, false);
  ASSERT_EQ(map.miq.flipped, 0);
  const ConeTurning t = measureConeTurning(mesh, map.miq.map, stage.singularVertices, stage.field.indices.index4);
  EXPECT_GT(t.cones, 10);
  EXPECT_TRUE(t.wrongTurning.empty()) << t.wrongTurning.size() << " cones, first " << t.wrongTurning[0];
}
