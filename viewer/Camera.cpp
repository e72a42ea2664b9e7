#include "Camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace quadcage::viewer {

namespace {
constexpr float kPi = 3.14159265358979f;
constexpr float kMaxPitch = 0.5f * kPi;
float radians(float degrees) { return degrees * kPi / 180.0f; }
}  // namespace

std::optional<ViewPreset> parseViewPreset(const std::string& name) {
  if (name == "front") return ViewPreset::Front;
  if (name == "side") return ViewPreset::Side;
  if (name == "top") return ViewPreset::Top;
  if (name == "iso") return ViewPreset::Iso;
  return std::nullopt;
}

const char* toString(ViewPreset preset) {
  switch (preset) {
    case ViewPreset::Front: return "front";
    case ViewPreset::Side: return "side";
    case ViewPreset::Top: return "top";
    case ViewPreset::Iso: return "iso";
  }
  return "?";
}

void Camera::fit(const Eigen::Vector3f& boxMin, const Eigen::Vector3f& boxMax, float aspect) {
  aspect = std::max(aspect, 1e-3f);
  target_ = 0.5f * (boxMin + boxMax);
  radius_ = std::max(0.5f * (boxMax - boxMin).norm(), 1e-6f);
  const float tanY = tanHalfFovY(aspect);
  const float tanX = tanY * aspect;
  const Eigen::Vector3f z = towardEye(), x = right(), y = z.cross(x);
  // A corner at camera coordinates (cx, cy, cz) relative to the target is inside the
  // frustum of an eye at distance d when |cx| <= (d - cz) tanX and |cy| <= (d - cz) tanY.
  float needed = 0.0f;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3f p((corner & 1) ? boxMax.x() : boxMin.x(), (corner & 2) ? boxMax.y() : boxMin.y(),
                            (corner & 4) ? boxMax.z() : boxMin.z());
    const Eigen::Vector3f c = p - target_;
    needed = std::max(needed, c.dot(z) + std::abs(c.dot(x)) / tanX);
    needed = std::max(needed, c.dot(z) + std::abs(c.dot(y)) / tanY);
  }
  distance_ = std::max(needed * 1.08f, 1e-3f * radius_);
}

void Camera::setPreset(ViewPreset preset) {
  switch (preset) {
    case ViewPreset::Front: yaw_ = 0.0f; pitch_ = 0.0f; break;
    case ViewPreset::Side: yaw_ = 0.5f * kPi; pitch_ = 0.0f; break;   // camera on +X
    case ViewPreset::Top: yaw_ = 0.0f; pitch_ = kMaxPitch; break;     // camera on +Y
    case ViewPreset::Iso:
      yaw_ = 0.25f * kPi;
      pitch_ = std::atan(1.0f / std::sqrt(2.0f));  // 35.26 deg: the (1,1,1) direction
      break;
  }
}

void Camera::setOrbit(float yawDegrees, float pitchDegrees) {
  yaw_ = radians(yawDegrees);
  pitch_ = std::clamp(radians(pitchDegrees), -kMaxPitch, kMaxPitch);
}

void Camera::magnify(float factor) {
  if (factor > 0.0f) distance_ = std::clamp(distance_ / factor, 1e-4f * radius_, 100.0f * radius_);
}

void Camera::orbit(float dxPixels, float dyPixels) {
  const float perPixel = 0.01f;
  yaw_ -= dxPixels * perPixel;
  pitch_ = std::clamp(pitch_ + dyPixels * perPixel, -kMaxPitch, kMaxPitch);
}

void Camera::pan(float dxPixels, float dyPixels, float viewportHeight) {
  // World units per pixel at the target's depth.
  const float perPixel = 2.0f * distance_ * std::tan(0.5f * radians(fovY_)) / std::max(viewportHeight, 1.0f);
  const Eigen::Vector3f up = towardEye().cross(right());
  target_ += (-dxPixels * right() + dyPixels * up) * perPixel;
}

void Camera::zoom(float wheelSteps) {
  distance_ = std::clamp(distance_ * std::pow(0.88f, wheelSteps), 1e-4f * radius_, 100.0f * radius_);
}

Eigen::Vector3f Camera::towardEye() const {
  return {std::cos(pitch_) * std::sin(yaw_), std::sin(pitch_), std::cos(pitch_) * std::cos(yaw_)};
}

Eigen::Vector3f Camera::right() const { return {std::cos(yaw_), 0.0f, -std::sin(yaw_)}; }

Eigen::Vector3f Camera::eye() const { return target_ + distance_ * towardEye(); }

Eigen::Matrix4f Camera::view() const {
  // Camera basis built from yaw/pitch directly: well defined even straight from above.
  const Eigen::Vector3f z = towardEye();
  const Eigen::Vector3f x = right();
  const Eigen::Vector3f y = z.cross(x);
  Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
  m.block<1, 3>(0, 0) = x.transpose();
  m.block<1, 3>(1, 0) = y.transpose();
  m.block<1, 3>(2, 0) = z.transpose();
  const Eigen::Vector3f e = eye();
  m(0, 3) = -x.dot(e);
  m(1, 3) = -y.dot(e);
  m(2, 3) = -z.dot(e);
  return m;
}

float Camera::tanHalfFovY(float aspect) const {
  const float tanHalfY = std::tan(0.5f * radians(fovY_));
  // Portrait windows: the nominal field of view becomes the horizontal one.
  return aspect < 1.0f ? tanHalfY / aspect : tanHalfY;
}

Eigen::Matrix4f Camera::projection(float aspect) const {
  aspect = std::max(aspect, 1e-3f);
  const float tanHalfY = tanHalfFovY(aspect);
  const float nearPlane = std::max(distance_ - 2.0f * radius_, 1e-3f * distance_);
  const float farPlane = distance_ + 2.0f * radius_;
  Eigen::Matrix4f p = Eigen::Matrix4f::Zero();
  p(0, 0) = 1.0f / (aspect * tanHalfY);
  p(1, 1) = 1.0f / tanHalfY;
  p(2, 2) = -(farPlane + nearPlane) / (farPlane - nearPlane);
  p(2, 3) = -2.0f * farPlane * nearPlane / (farPlane - nearPlane);
  p(3, 2) = -1.0f;
  return p;
}

}  // namespace quadcage::viewer
