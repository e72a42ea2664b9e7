#pragma once
// GL-free pieces of the viewer's edit tools (issue 9), testable without a window: the
// draw data of the session's hard feature-line edges and of a vertex path (the move
// preview), the window position of a 3D point, and the singularity under the cursor.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "BrushData.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

// kSegmentFloats per edge e with lineEdge[e] != 0 (FieldConstraints::lineEdge; shorter
// or empty: no line), in style::kFeatureLineRGB8, ascending by edge.
std::vector<float> lineEdgeSegments(const TriMesh& mesh, const std::vector<char>& lineEdge);

// kSegmentFloats per consecutive pair of vertices, in `rgb8`.
std::vector<float> vertexPathSegments(const TriMesh& mesh, const std::vector<int>& vertices,
                                      const std::array<uint8_t, 3>& rgb8);

// Window coordinates (origin top-left, as screenRay's: screenRay(view, projection, x, y)
// passes exactly through `point`) of a point; nullopt behind the eye or outside the
// view volume.
std::optional<Eigen::Vector2d> projectToWindow(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection,
                                               const Eigen::Vector3d& point, int width, int height);

struct SingularityPickOptions {
  double maxPixels = 14;           // screen distance from the cursor to the projected vertex
  // With a picker: the vertex counts only when no surface hit along the ray to it lies
  // more than this distance in front of it (mesh units; hidden behind the surface
  // otherwise). <= 0 or no picker: every vertex in the view counts.
  double visibleTolerance = 0;
  const TrianglePicker* picker = nullptr;
};

// The vertex of `candidates` (the session's singular vertices) nearest the cursor
// (x, y) on the screen, within maxPixels and visible; nullopt for none.
std::optional<int> pickSingularity(const TriMesh& mesh, const std::vector<int>& candidates, const Eigen::Matrix4f& view,
                                   const Eigen::Matrix4f& projection, int width, int height, double x, double y,
                                   const SingularityPickOptions& options = {});

// The visible vertices of `candidates` whose window position lies in the box spanned by
// the corners (x0, y0) and (x1, y1) (either order, edges included), in candidate order;
// maxPixels is unused. The box selection of singularities to merge.
std::vector<int> singularitiesInBox(const TriMesh& mesh, const std::vector<int>& candidates,
                                    const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, int width,
                                    int height, double x0, double y0, double x1, double y1,
                                    const SingularityPickOptions& options = {});

// Draw data of the selected singularities (kPointFloats per vertex): a disc in
// style::kSelectionRGB8 (`ring`, drawn larger) and one in the colour of the vertex's
// valence (`centre`, drawn at the cage's disc size on top), so a selected singularity
// shows as its valence disc inside a selection ring. index4[i] is 4 * the index of
// vertices[i].
struct SelectionPoints {
  std::vector<float> ring, centre;
};
SelectionPoints selectionPoints(const TriMesh& mesh, const std::vector<int>& vertices, const std::vector<int>& index4);

// A surface sample at vertex v (weight 1 on its corner in one of its faces), for the
// core's path functions; nullopt for an isolated vertex.
std::optional<SurfaceSample> sampleAtVertex(const TriMesh& mesh, int v);

}  // namespace quadcage::viewer
