#pragma once
// The vertex layouts of the overlays' thick lines and point sprites (OverlayGL.h), shared
// by the pure draw-data builders (FieldData.h, CageData.h) and their tests. No GL.
#include <cstddef>

namespace quadcage::viewer {

// A segment: a.xyz, b.xyz, rgb, width factor.
inline constexpr size_t kSegmentFloats = 10;
// A point: xyz, rgb, shape (kPointDisc: disc with a dark rim, kPointSquare: square with
// a white rim); the centre of the sprite is exactly its colour.
inline constexpr size_t kPointFloats = 7;
inline constexpr float kPointDisc = 0.0f;
inline constexpr float kPointSquare = 1.0f;

}  // namespace quadcage::viewer
