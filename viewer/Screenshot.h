#pragma once
// Reading the rendered image back and writing it as a PNG.
#include <cstdint>
#include <string>
#include <vector>

namespace quadcage::viewer {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // 3 bytes per pixel, rows top-down
};

// glReadPixels of the framebuffer bound for reading; GL's rows are bottom-up, the
// result is flipped to top-down.
Image readPixels(int width, int height);

// Writes an 8-bit RGB PNG through OpenImageIO, atomically: into a temporary next to
// path, then renamed, so a failure never leaves a half-written PNG. Throws
// std::runtime_error with a one-line message.
void writePng(const std::string& path, const Image& image);

}  // namespace quadcage::viewer
