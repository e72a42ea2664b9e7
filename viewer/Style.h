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

// Cross-field overlay (FieldRenderer). Crosses are unlit lines; their colour tells
// whether the face's direction is free or fixed by a constraint (and by which source).
inline constexpr std::array<float, 3> kCrossFree = {0.13f, 0.17f, 0.24f};
inline constexpr std::array<float, 3> kCrossBoundary = {0.10f, 0.45f, 0.10f};
inline constexpr std::array<float, 3> kCrossFeature = {0.75f, 0.05f, 0.55f};
inline constexpr std::array<float, 3> kCrossCurvature = {0.00f, 0.50f, 0.55f};
inline constexpr std::array<float, 3> kCrossUser = {0.45f, 0.20f, 0.80f};
// Cut graph: thick screen-space lines.
inline constexpr std::array<float, 3> kCutDisk = {1.00f, 0.84f, 0.20f};
inline constexpr std::array<float, 3> kCutSingularity = {0.30f, 1.00f, 0.45f};
// Singularities: unlit discs (interior) or squares (boundary) with an outline, their
// centre exactly this colour. Chosen by 4 * index (i4): valence 4 - i4 for interior
// vertices. Tests look for these exact RGB8 values.
inline constexpr std::array<uint8_t, 3> kSingularity3RGB8 = {25, 90, 255};    // i4 = +1, valence 3
inline constexpr std::array<uint8_t, 3> kSingularity5RGB8 = {255, 30, 25};    // i4 = -1, valence 5
inline constexpr std::array<uint8_t, 3> kSingularity2RGB8 = {0, 220, 240};    // i4 = +2, valence 2
inline constexpr std::array<uint8_t, 3> kSingularity6RGB8 = {255, 150, 0};    // i4 = -2, valence 6
inline constexpr std::array<uint8_t, 3> kSingularityOtherRGB8 = {255, 255, 255};  // |i4| >= 3

// Integer-grid map (ParamRenderer). The surface is lit as usual, in the mesh colour
// (lines mode) or a checkerboard of two light tones per unit cell; the grid lines at
// integer u and v (the future quad edges) are unlit, anti-aliased, about 1.5 px wide at
// 768 px image height, their centre exactly kParamLineRGB8. Flipped triangles (uv
// signed area < 0) and degenerate ones (zero uv or 3D area) are unlit, flat, exactly
// these colours, which lit clay never produces. Tests look for these RGB8 values.
inline constexpr std::array<float, 3> kParamCheckerA = {0.93f, 0.83f, 0.68f};
inline constexpr std::array<float, 3> kParamCheckerB = {0.70f, 0.79f, 0.88f};
inline constexpr std::array<uint8_t, 3> kParamLineRGB8 = {18, 30, 90};
inline constexpr std::array<uint8_t, 3> kParamFlippedRGB8 = {220, 0, 0};
inline constexpr std::array<uint8_t, 3> kParamDegenerateRGB8 = {255, 0, 255};

// Quad cage (CageRenderer): edges are unlit screen-space lines, their centre exactly
// kCageEdgeRGB8 (a dark teal that neither lit clay, the background nor the other
// overlays produce); irregular vertices are discs (interior) or squares (boundary) in
// the singularity colours of their valence (singularityRGB8 of 4 - valence inside,
// 3 - valence on the boundary); input triangles near extraction defects are unlit,
// flat, exactly kCageDefectRGB8 (an orange redder than valence 6's).
inline constexpr std::array<uint8_t, 3> kCageEdgeRGB8 = {10, 75, 80};
inline constexpr std::array<uint8_t, 3> kCageDefectRGB8 = {255, 105, 20};

// Brushes (issue 7): the stroke on the surface and the region it will remesh, blended.
inline constexpr std::array<uint8_t, 3> kBrushStrokeRGB8 = {255, 255, 255};
inline constexpr std::array<float, 3> kBrushRegion = {0.20f, 0.55f, 1.00f};
inline constexpr float kBrushRegionAlpha = 0.35f;
// Edits (issue 9): the session's hard feature-line edges, and the edge path a dragged
// singularity would move along; unlit thick lines, their centre exactly these colours.
inline constexpr std::array<uint8_t, 3> kFeatureLineRGB8 = {255, 60, 200};
inline constexpr std::array<uint8_t, 3> kMovePathRGB8 = {255, 235, 60};
// The merge selection: a ring of this colour around each selected singularity's
// valence disc (a lime no other overlay uses), and the box being dragged (on screen).
inline constexpr std::array<uint8_t, 3> kSelectionRGB8 = {170, 255, 40};

inline constexpr std::array<uint8_t, 3> singularityRGB8(int index4) {
  switch (index4) {
    case 1: return kSingularity3RGB8;
    case -1: return kSingularity5RGB8;
    case 2: return kSingularity2RGB8;
    case -2: return kSingularity6RGB8;
    default: return kSingularityOtherRGB8;
  }
}
inline constexpr std::array<float, 3> toFloat(const std::array<uint8_t, 3>& c) {
  return {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
}

}  // namespace quadcage::viewer::style
