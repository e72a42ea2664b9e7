#pragma once
// GL-free pieces of the viewer's brushes (issue 7 item 8), testable without a window:
// Bresenham gap filling between consecutive screen samples, the screen ray of a pixel,
// a ray-triangle picker that turns a ray into a core SurfaceSample, the draw data of a
// stroke and its region, and the --replay event file.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "comb/StrokeSamples.h"
#include "mesh/MeshTypes.h"

namespace quadcage::viewer {

// The pixels of the segment from (x0, y0) to (x1, y1), both ends included, each
// 8-connected to the next (Bresenham): the screen samples a fast drag skipped.
std::vector<std::array<int, 2>> bresenhamLine(int x0, int y0, int x1, int y1);

struct Ray {
  Eigen::Vector3d origin, direction;  // direction not normalised
};

// The ray through the centre of window pixel (x, y) (origin top-left) for a view /
// projection pair over a width x height window.
Ray screenRay(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, double x, double y, int width, int height);

struct PickHit {
  SurfaceSample sample;  // face and barycentrics in the face frame's order (as core's)
  double t = 0;          // ray parameter of the hit
};

// Closest hit along a ray (Moeller-Trumbore against every triangle: a stroke casts a
// few hundred rays, a brute-force pass over 10k triangles takes well under a
// millisecond and needs no acceleration structure to keep in sync with the mesh).
class TrianglePicker {
 public:
  explicit TrianglePicker(const TriMesh& mesh);
  std::optional<PickHit> pick(const Ray& ray) const;
  size_t triangles() const { return corners_.size(); }

 private:
  std::vector<std::array<Eigen::Vector3d, 3>> corners_;  // per face, face frame order
};

// Draw data of a stroke: kSegmentFloats per segment between consecutive samples.
std::vector<float> strokeSegments(const TriMesh& mesh, const std::vector<SurfaceSample>& samples);
// 9 floats (3 corners) per face of the region.
std::vector<float> regionTriangles(const TriMesh& mesh, const std::vector<int>& faces);

// One input event of a --replay file, fed to the handlers the GLFW callbacks call.
struct ReplayEvent {
  enum class Type { Move, Press, Release, Key, WaitIdle };
  Type type = Type::Move;
  int frame = 0;           // first frame at which it is delivered (events keep file order)
  double x = 0, y = 0;     // Move: window coordinates
  int button = 0;          // Press / Release: 0 left, 1 right, 2 middle
  int key = 0;             // Key: GLFW key code (letters as their upper-case ASCII)
  int mods = 0;            // GLFW modifier bits (1 shift, 2 control, 4 alt)
};

// {"events": [{"frame": 10, "type": "move", "x": 600, "y": 300},
//             {"frame": 11, "type": "press", "button": 0, "mods": 2},
//             {"type": "release"}, {"type": "wait_idle"},
//             {"type": "key", "key": "Z", "mods": 2}]}
// "frame" is optional (default: the previous event's); frames never go back.
// "wait_idle" holds the following events until no worker job runs. Throws
// std::invalid_argument naming the event for anything else.
std::vector<ReplayEvent> parseReplay(const std::string& text);

}  // namespace quadcage::viewer
