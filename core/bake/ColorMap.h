#pragma once
// Colour maps for the 8-bit previews of baked maps.
#include <array>
#include <cstdint>
#include <string>

namespace quadcage {

enum class ColorMap {
  Viridis,   // sequential (matplotlib's viridis, Matt Zucker's degree-6 polynomial fit)
  CoolWarm,  // diverging blue - light grey - red (Moreland's end and middle colours)
  Mask,      // 0: dark grey, 1: red
};

std::string colorMapName(ColorMap map);
// x in [0, 1] (clamped); NaN gives the "no value" grey (128, 128, 128).
std::array<uint8_t, 3> colorOf(ColorMap map, double x);

}  // namespace quadcage
