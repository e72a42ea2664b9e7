// The viewer's edit data without a window (viewer/EditData.cpp, GL-free): the draw data
// of hard feature-line edges and of a vertex path, the window position of a point, the
// singularity under the cursor (nearest on screen, hidden ones left out). EditData.cpp
// needs BrushData's picker and rays: viewer_brush_data.cpp compiles those in.
#include <gtest/gtest.h>

#include <cmath>

#include "../viewer/EditData.cpp"  // NOLINT(bugprone-suspicious-include)
#include "comb/FeatureLine.h"

namespace {

using namespace quadcage;
using namespace quadcage::viewer;

// Two squares of two triangles each, seen by a camera at the origin looking along -Z:
// a small one (0..1)^2 at z = -3 and, in front of it, a large one (-1..2)^2 at z = -2
// that hides it. Vertices 0-3 the far square, 4-7 the near one.
TriMesh hiddenSquare() {
  TriMesh mesh;
  auto square = [&](double lo, double hi, double z) {
    auto a = mesh.add_vertex(Vec3(lo, lo, z)), b = mesh.add_vertex(Vec3(hi, lo, z)), c = mesh.add_vertex(Vec3(hi, hi, z)),
         d = mesh.add_vertex(Vec3(lo, hi, z));
    mesh.add_face(a, b, c);
    mesh.add_face(a, c, d);
  };
  square(0, 1, -3);
  square(-1, 2, -2);
  return mesh;
}

// OpenGL's perspective matrix (as Camera::projection builds one): 90 degrees vertical.
Eigen::Matrix4f perspective(float aspect) {
  const float n = 0.1f, f = 100.0f, t = 1.0f;  // tan(45 deg)
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = 1.0f / (aspect * t);
  p(1, 1) = 1.0f / t;
  p(2, 2) = -(f + n) / (f - n);
  p(2, 3) = -2.0f * f * n / (f - n);
  p(3, 2) = -1.0f;
  return p;
}

Eigen::Vector3d point(const TriMesh& mesh, int v) {
  const Vec3 p = mesh.point(mesh.vertex_handle(static_cast<unsigned>(v)));
  return {p[0], p[1], p[2]};
}

TEST(EditData, LineEdgeSegmentsAreTheMarkedEdgesInTheLineColour) {
  const TriMesh mesh = hiddenSquare();
  std::vector<char> line(mesh.n_edges(), 0);
  EXPECT_TRUE(lineEdgeSegments(mesh, line).empty());
  EXPECT_TRUE(lineEdgeSegments(mesh, {}).empty());  // a state with no line edges yet
  line[1] = line[4] = 1;
  const std::vector<float> segments = lineEdgeSegments(mesh, line);
  ASSERT_EQ(segments.size(), 2 * kSegmentFloats);
  for (size_t s = 0; s < 2; ++s) {
    const int e = s == 0 ? 1 : 4;  // ascending by edge
    const auto h = mesh.halfedge_handle(mesh.edge_handle(static_cast<unsigned>(e)), 0);
    const Vec3 a = mesh.point(mesh.from_vertex_handle(h)), b = mesh.point(mesh.to_vertex_handle(h));
    const float* x = &segments[s * kSegmentFloats];
    for (int k = 0; k < 3; ++k) {
      EXPECT_FLOAT_EQ(x[k], static_cast<float>(a[k]));
      EXPECT_FLOAT_EQ(x[3 + k], static_cast<float>(b[k]));
      EXPECT_FLOAT_EQ(x[6 + k], style::kFeatureLineRGB8[k] / 255.0f);
    }
    EXPECT_FLOAT_EQ(x[9], 1.0f);
  }
  // A lineEdge longer than the mesh's edges (a stale state) reads only the mesh's.
  line.assign(mesh.n_edges() + 5, 1);
  EXPECT_EQ(lineEdgeSegments(mesh, line).size(), mesh.n_edges() * kSegmentFloats);
}

TEST(EditData, VertexPathSegmentsJoinConsecutiveVertices) {
  const TriMesh mesh = hiddenSquare();
  EXPECT_TRUE(vertexPathSegments(mesh, {2}, style::kMovePathRGB8).empty());
  const std::vector<float> s = vertexPathSegments(mesh, {0, 1, 2}, style::kMovePathRGB8);
  ASSERT_EQ(s.size(), 2 * kSegmentFloats);
  EXPECT_FLOAT_EQ(s[3], 1.0f);                   // b of segment 0: vertex 1 = (1, 0, -3)
  EXPECT_FLOAT_EQ(s[kSegmentFloats + 4], 1.0f);  // b of segment 1: vertex 2 = (1, 1, -3)
  EXPECT_FLOAT_EQ(s[6], style::kMovePathRGB8[0] / 255.0f);
}

TEST(EditData, ProjectToWindowIsTheInverseOfScreenRay) {
  const Eigen::Matrix4f view = Eigen::Matrix4f::Identity(), projection = perspective(640.0f / 480.0f);
  for (const Eigen::Vector3d p : {Eigen::Vector3d(0.3, -0.2, -2), Eigen::Vector3d(-1, 0.5, -4), Eigen::Vector3d(0, 0, -1)}) {
    const auto w = projectToWindow(view, projection, p, 640, 480);
    ASSERT_TRUE(w);
    const Ray ray = screenRay(view, projection, w->x(), w->y(), 640, 480);
    const Eigen::Vector3d d = ray.direction.normalized(), toP = p - ray.origin;
    EXPECT_LT((toP - toP.dot(d) * d).norm(), 1e-5) << p.transpose();
  }
  // The view's centre, right / down as the window's axes.
  const auto centre = projectToWindow(view, projection, {0, 0, -5}, 640, 480);
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 319.5, 1e-4);
  EXPECT_NEAR(centre->y(), 239.5, 1e-4);
  EXPECT_GT(projectToWindow(view, projection, {1, 0, -5}, 640, 480)->x(), 319.5);
  EXPECT_GT(projectToWindow(view, projection, {0, -1, -5}, 640, 480)->y(), 239.5);
  EXPECT_FALSE(projectToWindow(view, projection, {0, 0, 5}, 640, 480));    // behind the eye
  EXPECT_FALSE(projectToWindow(view, projection, {50, 0, -2}, 640, 480));  // outside the view
  EXPECT_FALSE(projectToWindow(view, projection, {0, 0, -5}, 0, 480));
}

TEST(EditData, PickSingularityTakesTheNearestOnScreenAndSkipsHiddenOnes) {
  const TriMesh mesh = hiddenSquare();
  const TrianglePicker picker(mesh);
  const Eigen::Matrix4f view = Eigen::Matrix4f::Identity(), projection = perspective(1.0f);
  const int w = 600, h = 600;
  auto at = [&](int v) { return *projectToWindow(view, projection, point(mesh, v), w, h); };
  const std::vector<int> all = {0, 1, 2, 3, 4, 5, 6, 7};
  // Without a picker every vertex in view counts: the nearest one on screen wins.
  for (int v : all) {
    const Eigen::Vector2d p = at(v) + Eigen::Vector2d(3, -2);
    EXPECT_EQ(pickSingularity(mesh, all, view, projection, w, h, p.x(), p.y()), v) << v;
  }
  // Only the candidates count, and only within maxPixels.
  const Eigen::Vector2d p1 = at(1);
  EXPECT_EQ(pickSingularity(mesh, {2, 6}, view, projection, w, h, p1.x(), p1.y(), {1000, 0, nullptr}), 2);
  EXPECT_FALSE(pickSingularity(mesh, {2, 6}, view, projection, w, h, p1.x(), p1.y()));
  EXPECT_FALSE(pickSingularity(mesh, {}, view, projection, w, h, p1.x(), p1.y()));
  EXPECT_FALSE(pickSingularity(mesh, {-1, 99}, view, projection, w, h, p1.x(), p1.y()));
  // With the picker the far square's corners are hidden by the near square: a cursor
  // on one of them picks nothing, or a visible candidate farther away on screen.
  SingularityPickOptions visible;
  visible.picker = &picker;
  visible.visibleTolerance = 0.05;
  for (int v : {0, 1, 2, 3}) {
    const Eigen::Vector2d p = at(v);
    EXPECT_FALSE(pickSingularity(mesh, {0, 1, 2, 3}, view, projection, w, h, p.x(), p.y(), visible)) << v;
  }
  for (int v : {4, 5, 6, 7}) {
    const Eigen::Vector2d p = at(v) + Eigen::Vector2d(1, 1);
    EXPECT_EQ(pickSingularity(mesh, all, view, projection, w, h, p.x(), p.y(), visible), v) << v;
  }
}

TEST(EditData, SingularitiesInBoxAreTheVisibleOnesInside) {
  const TriMesh mesh = hiddenSquare();
  const TrianglePicker picker(mesh);
  const Eigen::Matrix4f view = Eigen::Matrix4f::Identity(), projection = perspective(1.0f);
  const int w = 600, h = 600;
  auto at = [&](int v) { return *projectToWindow(view, projection, point(mesh, v), w, h); };
  const std::vector<int> all = {0, 1, 2, 3, 4, 5, 6, 7};
  // A box around vertices 4 and 5 (the near square's bottom edge), corners in either order.
  const Eigen::Vector2d lo = at(4).cwiseMin(at(5)) - Eigen::Vector2d(2, 2), hi = at(4).cwiseMax(at(5)) + Eigen::Vector2d(2, 2);
  EXPECT_EQ(singularitiesInBox(mesh, all, view, projection, w, h, lo.x(), lo.y(), hi.x(), hi.y()), (std::vector<int>{4, 5}));
  EXPECT_EQ(singularitiesInBox(mesh, all, view, projection, w, h, hi.x(), hi.y(), lo.x(), lo.y()), (std::vector<int>{4, 5}));
  EXPECT_EQ(singularitiesInBox(mesh, {5, 7, 99, -1}, view, projection, w, h, lo.x(), lo.y(), hi.x(), hi.y()),
            (std::vector<int>{5}));
  // The whole window: every vertex in it without a picker (6 and 7, at y = 2, lie on
  // the view's top edge, half a pixel above the window); with it the far square's
  // corners (hidden by the near square) are left out.
  EXPECT_EQ(singularitiesInBox(mesh, all, view, projection, w, h, 0, 0, w, h), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  SingularityPickOptions visible;
  visible.picker = &picker;
  visible.visibleTolerance = 0.05;
  EXPECT_EQ(singularitiesInBox(mesh, all, view, projection, w, h, 0, 0, w, h, visible), (std::vector<int>{4, 5}));
  EXPECT_TRUE(singularitiesInBox(mesh, all, view, projection, w, h, 0, 0, 1, 1).empty());
}

TEST(EditData, SelectionPointsRingEachVertexAndKeepItsValenceColour) {
  const TriMesh mesh = hiddenSquare();
  const SelectionPoints p = selectionPoints(mesh, {2, 6, 99}, {-1, -2, 1});
  ASSERT_EQ(p.ring.size(), 2 * kPointFloats);
  ASSERT_EQ(p.centre.size(), 2 * kPointFloats);
  for (size_t i = 0; i < 2; ++i) {
    const int v = i == 0 ? 2 : 6;
    const auto valence = style::singularityRGB8(i == 0 ? -1 : -2);
    for (int k = 0; k < 3; ++k) {
      EXPECT_FLOAT_EQ(p.ring[i * kPointFloats + k], static_cast<float>(point(mesh, v)[k]));
      EXPECT_FLOAT_EQ(p.centre[i * kPointFloats + k], static_cast<float>(point(mesh, v)[k]));
      EXPECT_FLOAT_EQ(p.ring[i * kPointFloats + 3 + k], style::kSelectionRGB8[k] / 255.0f);
      EXPECT_FLOAT_EQ(p.centre[i * kPointFloats + 3 + k], valence[k] / 255.0f);
    }
    EXPECT_FLOAT_EQ(p.ring[i * kPointFloats + 6], kPointDisc);
  }
  EXPECT_TRUE(selectionPoints(mesh, {}, {}).ring.empty());
}

TEST(EditData, SampleAtVertexIsTheVertex) {
  const TriMesh mesh = hiddenSquare();
  for (int v = 0; v < static_cast<int>(mesh.n_vertices()); ++v) {
    const auto s = sampleAtVertex(mesh, v);
    ASSERT_TRUE(s);
    EXPECT_LT((samplePoint(mesh, *s) - mesh.point(mesh.vertex_handle(static_cast<unsigned>(v)))).norm(), 1e-15);
    EXPECT_EQ(nearestVertex(mesh, *s), v);
  }
  TriMesh lonely;
  lonely.add_vertex(Vec3(0, 0, 0));
  EXPECT_FALSE(sampleAtVertex(lonely, 0));
}

}  // namespace
