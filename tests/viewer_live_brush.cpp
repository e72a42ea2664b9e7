// The viewer's live brush (viewer/LiveBrush) without a window: a preview whose stroke
// grows by half while it runs is cancelled, gives no result and leaves the session
// byte-identical; the next preview, on the longer stroke, runs and brings the previewed
// cage and field overlay.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../viewer/LiveBrush.cpp"  // NOLINT(bugprone-suspicious-include)
#include "TestPaths.h"
#include "comb/StrokeSamples.h"
#include "mesh/MeshIO.h"
#include "session/SessionFile.h"

using namespace quadcage;
using namespace quadcage::viewer;

namespace {

// Samples along a straight line through the mesh's middle vertex (projected).
std::vector<SurfaceSample> lineStroke(const Session& s, double length) {
  const double h = 1.0 / s.state.map.scale;
  auto v = OpenMesh::make_smart(s.mesh.vertex_handle(static_cast<unsigned>(s.mesh.n_vertices() / 2)), s.mesh);
  Vec3 n(0, 0, 0);
  for (auto f : v.faces()) n += s.geometry.frames[f.idx()].n;
  n.normalize();
  Vec3 a = s.mesh.point(v.outgoing_halfedges().begin()->to()) - s.mesh.point(v);
  a = (a - dot(a, n) * n).normalized();
  std::vector<Vec3> points;
  const int m = static_cast<int>(std::ceil(4 * length / h));
  for (int j = 0; j <= m; ++j) points.push_back(s.mesh.point(v) + a * (length * j / m));
  SurfaceProjector projector(s.mesh);
  return projectStroke(s.mesh, projector, points);
}

}  // namespace

TEST(LiveBrush, APreviewOfAGrownStrokeIsCancelledAndLeavesTheSession) {
  SessionSettings settings;
  settings.targetFaces = 2500;
  const Session s = createSession(loadTriMesh(quadcage::test::samplePath("spot.obj")).mesh, settings);
  const std::string bytes = serializeSession(s);
  const double h = 1.0 / s.state.map.scale;
  const std::vector<SurfaceSample> stroke = lineStroke(s, 8 * h);
  ASSERT_GE(stroke.size(), 16u);
  const std::vector<SurfaceSample> start(stroke.begin(), stroke.begin() + 8);
  BrushOptions brush;
  brush.radius = 10 * h;  // a region of a few thousand faces: the preview runs far longer than the next call
  LiveBrush live;
  ASSERT_TRUE(live.maybeStart(s, start, brush));
  EXPECT_EQ(live.runningSamples(), start.size());
  // Grown by less than half: the running preview goes on.
  EXPECT_FALSE(live.maybeStart(s, std::vector<SurfaceSample>(stroke.begin(), stroke.begin() + 10), brush));
  // Grown to twice its samples: cancelled.
  EXPECT_FALSE(live.maybeStart(s, stroke, brush));
  live.wait();
  EXPECT_EQ(live.poll(), nullptr) << "a cancelled preview gave a result";
  EXPECT_EQ(live.cancelledPreviews(), 1);
  EXPECT_EQ(live.strokePreviews(), 0);
  EXPECT_EQ(live.last(), nullptr);
  EXPECT_FALSE(live.takeMatching(start, brush).has_value());
  EXPECT_EQ(serializeSession(s), bytes) << "the cancelled preview changed the session";
  // The next one runs on the whole stroke and brings its cage and field overlay.
  ASSERT_TRUE(live.maybeStart(s, stroke, brush));
  live.wait();
  const LivePreview* done = live.poll();
  ASSERT_NE(done, nullptr);
  ASSERT_TRUE(done->error.empty()) << done->error;
  EXPECT_FALSE(done->cancelled);
  ASSERT_TRUE(done->preview.result.remesh.success) << done->preview.result.remesh.message;
  ASSERT_TRUE(done->draw.has_value());
  ASSERT_TRUE(done->field.has_value());
  EXPECT_GT(done->field->crossSegments(), 0u);
  EXPECT_GT(done->field->singularityCount(), 0u);
  EXPECT_EQ(done->field->singularityCount(), done->preview.state.singularVertices.size());
  EXPECT_EQ(serializeSession(s), bytes) << "a preview changed the session";
  EXPECT_TRUE(live.takeMatching(stroke, brush).has_value());
}
