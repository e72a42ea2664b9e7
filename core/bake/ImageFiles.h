#pragma once
// Image files for the baked maps, through OpenImageIO. OpenImageIO and its ~260 shared
// libraries take about a second to load, so it is not linked into quadcage_core: it
// lives in a small module (libquadcage_imageio.so, core/bake/oiio/) that is dlopen'ed
// on the first call here. Commands that write no image never pay for it.
#include <cstdint>
#include <string>
#include <vector>

namespace quadcage {

// width x height pixels, rows top to bottom, channels interleaved.
struct FloatImage {
  int width = 0, height = 0;
  std::vector<std::string> channels;
  std::vector<float> pixels;  // width * height * channels.size()
  // OpenEXR compression when written: zip (lossless, small for piecewise-constant maps)
  // or rle (lossless, ~5x faster; as small as zip for smooth float data).
  std::string compression = "zip";

  float at(int x, int y, int channel) const {
    return pixels[(static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)) * channels.size() +
                  static_cast<size_t>(channel)];
  }
  int channelIndex(const std::string& name) const;  // -1 if absent
};

// 32-bit float OpenEXR (zip compression), one named channel per quantity. Atomic
// (io/AtomicFile.h). Throws std::runtime_error naming the file.
void writeExr(const std::string& path, const FloatImage& image);
// 8-bit RGB PNG, rgb.size() == 3 * width * height. Atomic. Throws std::runtime_error.
void writePngRgb8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb);
// The bytes of an 8-bit RGB PNG (for data: URIs), through a temporary file that is
// removed again. Throws std::runtime_error.
std::string encodePngRgb8(int width, int height, const std::vector<uint8_t>& rgb);
// Any format OpenImageIO reads, converted to float; channel names as stored.
FloatImage readImage(const std::string& path);

// Where the module is looked for, in order: $QUADCAGE_IMAGEIO_MODULE, next to the
// running executable, ../lib/quadcage/ from it, the build tree. Throws
// std::runtime_error listing the places tried if it cannot be loaded.
std::string imageModulePath();

}  // namespace quadcage
