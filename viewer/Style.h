#pragma once
// Colours of the viewer, in one place so tests can tell mesh pixels from background.
// Header-only, no GL: tests/viewer_*.cpp include it to know the background colour.
//
// Background: the constant clear colour RGB (40, 44, 52) — a dark slate, identical in
// every frame and every screenshot (no gradient, no vignette).
// Mesh: a light warm clay colour lit by two lights fixed to the camera (ambient +
// two-sided diffuse + a little specular); its darkest possible pixel (ambient only) is still clearly
// different from the background. Wireframe lines are near-black, blended.
#include <array>
#include <cstdint>

namespace quadcage::viewer::style {

inline constexpr std::array<uint8_t, 3> kBackgroundRGB8 = {40, 44, 52};
inline constexpr std::array<float, 3> kBackground = {40 / 255.0f, 44 / 255.0f, 52 / 255.0f};
inline constexpr std::array<float, 3> kMeshColour = {0.86f, 0.70f, 0.52f};
inline constexpr std::array<float, 3> kWireColour = {0.08f, 0.08f, 0.10f};
inline constexpr float kWireAlpha = 0.7f;  // lines are blended over the surface
inline constexpr float kAmbient = 0.3f;    // fraction of kMeshColour with no light at all

}  // namespace quadcage::viewer::style
