#pragma once
// Orbit camera: looks at a target from a distance along a direction given by yaw and
// pitch. Left drag orbits, right/middle drag pans, the wheel zooms, fit() frames a
// bounding box. Y is up; "front" looks along -Z (camera on +Z).
#include <Eigen/Core>
#include <optional>
#include <string>

namespace quadcage::viewer {

enum class ViewPreset { Front, Side, Top, Iso };

// "front" | "side" | "top" | "iso"; nullopt for anything else.
std::optional<ViewPreset> parseViewPreset(const std::string& name);
const char* toString(ViewPreset preset);

class Camera {
 public:
  // Frames the box from the current direction: moves the target to its centre and
  // the eye back just far enough that all eight corners are inside the view of a
  // viewport with this aspect ratio (width / height), with a small margin.
  void fit(const Eigen::Vector3f& boxMin, const Eigen::Vector3f& boxMax, float aspect);
  void setPreset(ViewPreset preset);
  // Direction from the target to the eye: yaw about +Y (0 = camera on +Z, 90 = on +X),
  // pitch above the horizon (90 = from +Y), in degrees.
  void setOrbit(float yawDegrees, float pitchDegrees);
  void setTarget(const Eigen::Vector3f& target) { target_ = target; }
  // Moves the eye toward the target: factor 2 halves the distance.
  void magnify(float factor);
  const Eigen::Vector3f& target() const { return target_; }

  // Mouse deltas in pixels; viewportHeight scales pan so the surface follows the cursor.
  void orbit(float dxPixels, float dyPixels);
  void pan(float dxPixels, float dyPixels, float viewportHeight);
  void zoom(float wheelSteps);

  Eigen::Matrix4f view() const;
  Eigen::Matrix4f projection(float aspect) const;
  Eigen::Vector3f eye() const;

  float fovYDegrees() const { return fovY_; }

 private:
  Eigen::Vector3f towardEye() const;  // unit vector from target to eye
  Eigen::Vector3f right() const;
  float tanHalfFovY(float aspect) const;

  Eigen::Vector3f target_ = Eigen::Vector3f::Zero();
  float distance_ = 3.0f;
  float radius_ = 1.0f;   // of the fitted box; sets the clip planes
  float yaw_ = 0.0f;      // radians, about +Y; 0 = camera on +Z
  float pitch_ = 0.0f;    // radians, +pi/2 = looking straight down
  float fovY_ = 40.0f;    // degrees
};

}  // namespace quadcage::viewer
