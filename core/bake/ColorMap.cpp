#include "bake/ColorMap.h"

#include <algorithm>
#include <cmath>

namespace quadcage {

namespace {
uint8_t byte(double c) { return static_cast<uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); }

std::array<uint8_t, 3> mix(const double a[3], const double b[3], double x) {
  return {byte(a[0] + x * (b[0] - a[0])), byte(a[1] + x * (b[1] - a[1])), byte(a[2] + x * (b[2] - a[2]))};
}
}  // namespace

std::string colorMapName(ColorMap map) {
  switch (map) {
    case ColorMap::Viridis: return "viridis";
    case ColorMap::CoolWarm: return "coolwarm";
    default: return "mask";
  }
}

std::array<uint8_t, 3> colorOf(ColorMap map, double x) {
  if (std::isnan(x)) return {128, 128, 128};
  const double t = std::clamp(x, 0.0, 1.0);
  switch (map) {
    case ColorMap::Viridis: {
      static const double c[7][3] = {{0.2777273272234177, 0.005407344544966578, 0.3340998053353061},
                                     {0.1050930431085774, 1.404613529898575, 1.384590162594685},
                                     {-0.3308618287255563, 0.214847559468213, 0.09509516302823659},
                                     {-4.634230498983486, -5.799100973351585, -19.33244095627987},
                                     {6.228269936347081, 14.17993336680509, 56.69055260068105},
                                     {4.776384997670288, -13.74514537774601, -65.35303263337234},
                                     {-5.435455855934631, 4.645852612178535, 26.3124352495832}};
      std::array<uint8_t, 3> rgb{};
      for (int k = 0; k < 3; ++k) {
        double v = c[6][k];
        for (int i = 5; i >= 0; --i) v = c[i][k] + t * v;
        rgb[k] = byte(v);
      }
      return rgb;
    }
    case ColorMap::CoolWarm: {
      static const double cool[3] = {0.230, 0.299, 0.754}, middle[3] = {0.865, 0.865, 0.865},
                          warm[3] = {0.706, 0.016, 0.150};
      return t < 0.5 ? mix(cool, middle, 2 * t) : mix(middle, warm, 2 * t - 1);
    }
    default: {
      static const double off[3] = {0.16, 0.16, 0.16}, on[3] = {0.95, 0.10, 0.10};
      return mix(off, on, t);
    }
  }
}

}  // namespace quadcage
