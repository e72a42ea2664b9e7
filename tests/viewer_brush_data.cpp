// The viewer's brush data without a window (viewer/BrushData.cpp, GL-free): Bresenham
// gap filling, the screen ray of a pixel, the ray-triangle picker, the replay parser.
// BrushData.cpp and Camera.cpp need only core and Eigen: compiled into this test.
#include <gtest/gtest.h>

#include <cstdlib>

#include "../viewer/BrushData.cpp"  // NOLINT(bugprone-suspicious-include)
#include "../viewer/Camera.cpp"     // NOLINT(bugprone-suspicious-include)

namespace {

using namespace quadcage;
using namespace quadcage::viewer;

void expectConnectedLine(int x0, int y0, int x1, int y1) {
  const auto line = bresenhamLine(x0, y0, x1, y1);
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.front(), (std::array<int, 2>{x0, y0}));
  EXPECT_EQ(line.back(), (std::array<int, 2>{x1, y1}));
  // One pixel per step of the longer axis, each an 8-neighbour of the previous one.
  EXPECT_EQ(line.size(), static_cast<size_t>(std::max(std::abs(x1 - x0), std::abs(y1 - y0)) + 1));
  for (size_t i = 1; i < line.size(); ++i) {
    EXPECT_LE(std::abs(line[i][0] - line[i - 1][0]), 1);
    EXPECT_LE(std::abs(line[i][1] - line[i - 1][1]), 1);
    EXPECT_NE(line[i], line[i - 1]);
  }
  // Every pixel within half a pixel of the ideal segment (perpendicular distance).
  const double dx = x1 - x0, dy = y1 - y0, length = std::hypot(dx, dy);
  if (length > 0)
    for (const auto& p : line)
      EXPECT_LE(std::abs((p[0] - x0) * dy - (p[1] - y0) * dx) / length, 0.75) << p[0] << "," << p[1];
}

TEST(BrushData, BresenhamFillsTheGapsInEveryOctant) {
  EXPECT_EQ(bresenhamLine(3, 4, 3, 4), (std::vector<std::array<int, 2>>{{3, 4}}));
  EXPECT_EQ(bresenhamLine(0, 0, 3, 0), (std::vector<std::array<int, 2>>{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
  EXPECT_EQ(bresenhamLine(0, 0, 2, 2), (std::vector<std::array<int, 2>>{{0, 0}, {1, 1}, {2, 2}}));
  EXPECT_EQ(bresenhamLine(0, 0, 5, 2), (std::vector<std::array<int, 2>>{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}, {5, 2}}));
  for (const auto& [x1, y1] : std::vector<std::pair<int, int>>{
           {17, 5}, {5, 17}, {-5, 17}, {-17, 5}, {-17, -5}, {-5, -17}, {5, -17}, {17, -5}, {0, -9}, {-9, 0}})
    expectConnectedLine(0, 0, x1, y1);
  expectConnectedLine(600, 300, 641, 287);
}

// Two unit squares (two triangles each) at z = 0 and z = 1: rays from above hit the
// upper one first.
TriMesh twoLayers() {
  TriMesh mesh;
  for (double z : {0.0, 1.0}) {
    auto a = mesh.add_vertex(Vec3(0, 0, z)), b = mesh.add_vertex(Vec3(1, 0, z)), c = mesh.add_vertex(Vec3(1, 1, z)),
         d = mesh.add_vertex(Vec3(0, 1, z));
    mesh.add_face(a, b, c);
    mesh.add_face(a, c, d);
  }
  return mesh;
}

TEST(BrushData, PickerHitsTheNearestFaceWithItsBarycentrics) {
  const TriMesh mesh = twoLayers();
  const TrianglePicker picker(mesh);
  ASSERT_EQ(picker.triangles(), 4u);
  // (0.75, 0.25) lies in triangle a b c of each layer: faces 0 (z = 0) and 2 (z = 1).
  const Ray down{Eigen::Vector3d(0.75, 0.25, 5), Eigen::Vector3d(0, 0, -2)};
  const auto hit = picker.pick(down);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->sample.face, 2);
  EXPECT_NEAR(hit->t, 2.0, 1e-12);  // z = 5 - 2 t = 1
  // Face frame order p0 = from(halfedge(f)), p1, p2, as core's SurfaceSample: the
  // weights reproduce the point and equal core's own barycentrics of it.
  const Vec3 p = samplePoint(mesh, hit->sample);
  EXPECT_NEAR(p[0], 0.75, 1e-12);
  EXPECT_NEAR(p[1], 0.25, 1e-12);
  EXPECT_NEAR(p[2], 1.0, 1e-12);
  const SurfaceSample core = sampleInFace(mesh, 2, Vec3(0.75, 0.25, 1.0));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(hit->sample.bary[k], core.bary[k], 1e-12) << k;
  // a b c = (0,0) (1,0) (1,1): (0.75, 0.25) = 0.25 a + 0.5 b + 0.25 c, in some rotation.
  std::array<double, 3> sorted = hit->sample.bary;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_NEAR(sorted[0], 0.25, 1e-12);
  EXPECT_NEAR(sorted[1], 0.25, 1e-12);
  EXPECT_NEAR(sorted[2], 0.5, 1e-12);

  // From below: the lower layer (face 1 holds (0.25, 0.75)), back faces count.
  const auto below = picker.pick({Eigen::Vector3d(0.25, 0.75, -3), Eigen::Vector3d(0, 0, 1)});
  ASSERT_TRUE(below);
  EXPECT_EQ(below->sample.face, 1);
  EXPECT_NEAR(below->t, 3.0, 1e-12);
  // Beside the squares, and pointing away: no hit.
  EXPECT_FALSE(picker.pick({Eigen::Vector3d(1.5, 0.5, 5), Eigen::Vector3d(0, 0, -1)}));
  EXPECT_FALSE(picker.pick({Eigen::Vector3d(0.5, 0.5, 5), Eigen::Vector3d(0, 0, 1)}));
}

TEST(BrushData, ScreenRayOfTheCentrePixelLooksAtTheTarget) {
  Camera camera;
  camera.setPreset(ViewPreset::Front);
  camera.fit(Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 1, 1), 640.0f / 480.0f);
  // The pixel centre of (319.5, 239.5) is the exact middle of a 640 x 480 window.
  const Ray ray = screenRay(camera.view(), camera.projection(640.0f / 480.0f), 319.5, 239.5, 640, 480);
  const Eigen::Vector3d dir = ray.direction.normalized();
  EXPECT_NEAR(dir.z(), -1.0, 1e-5);  // front: camera on +Z looking along -Z
  const Eigen::Vector3d toTarget = Eigen::Vector3d(0.5, 0.5, 0.5) - ray.origin;
  EXPECT_LT((toTarget - toTarget.dot(dir) * dir).norm(), 1e-4);
  // Right of the centre the ray leans to +X, below it to -Y (window y grows down).
  EXPECT_GT(screenRay(camera.view(), camera.projection(640.0f / 480.0f), 500, 239.5, 640, 480).direction.x(), 0);
  EXPECT_LT(screenRay(camera.view(), camera.projection(640.0f / 480.0f), 319.5, 400, 640, 480).direction.y(), 0);
}

TEST(BrushData, ReplayParsesEventsAndRejectsBadOnes) {
  const auto events = parseReplay(R"({"events": [
      {"frame": 2, "type": "move", "x": 600, "y": 300.5},
      {"type": "press", "button": 0, "mods": 2},
      {"frame": 5, "type": "release"},
      {"type": "wait_idle"},
      {"type": "key", "key": "z", "mods": 3}]})");
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0].type, ReplayEvent::Type::Move);
  EXPECT_EQ(events[0].frame, 2);
  EXPECT_DOUBLE_EQ(events[0].y, 300.5);
  EXPECT_EQ(events[1].type, ReplayEvent::Type::Press);
  EXPECT_EQ(events[1].frame, 2);  // the previous event's
  EXPECT_EQ(events[1].mods, 2);
  EXPECT_EQ(events[2].type, ReplayEvent::Type::Release);
  EXPECT_EQ(events[2].frame, 5);
  EXPECT_EQ(events[3].type, ReplayEvent::Type::WaitIdle);
  EXPECT_EQ(events[4].key, 'Z');
  EXPECT_EQ(events[4].mods, 3);
  for (const char* bad : {"[]", "{\"events\": 3}", "{\"events\": [{\"type\": \"jump\"}]}",
                          "{\"events\": [{\"type\": \"move\", \"x\": 1}]}",
                          "{\"events\": [{\"frame\": 3, \"type\": \"wait_idle\"}, {\"frame\": 1, \"type\": \"release\"}]}",
                          "{\"events\": [{\"type\": \"press\", \"button\": 7}]}", "not json"})
    EXPECT_THROW(parseReplay(bad), std::invalid_argument) << bad;
}

}  // namespace
