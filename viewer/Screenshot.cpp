#include "Screenshot.h"

#include <OpenImageIO/imageio.h>

#include <cstring>
#include <stdexcept>

#include "GL.h"
#include "io/AtomicFile.h"

namespace quadcage::viewer {

namespace {
std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}
}  // namespace

Image readPixels(int width, int height) {
  Image image;
  image.width = width;
  image.height = height;
  const size_t row = static_cast<size_t>(width) * 3;
  std::vector<uint8_t> bottomUp(row * static_cast<size_t>(height));
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, bottomUp.data());
  if (glGetError() != GL_NO_ERROR) throw std::runtime_error("glReadPixels failed");
  image.rgb.resize(bottomUp.size());
  for (int y = 0; y < height; ++y)
    std::memcpy(&image.rgb[static_cast<size_t>(y) * row], &bottomUp[static_cast<size_t>(height - 1 - y) * row], row);
  return image;
}

void writePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * 3)
    throw std::runtime_error("cannot write " + path + ": empty image");
  writeFileAtomically(path, [&](const std::string& tmpPath) {
    auto out = OIIO::ImageOutput::create("png");
    if (!out) throw std::runtime_error("cannot write " + path + ": OpenImageIO has no PNG writer (" + oneLine(OIIO::geterror()) + ")");
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    if (!out->open(tmpPath, spec)) throw std::runtime_error("cannot write " + path + ": " + oneLine(out->geterror()));
    const bool written = out->write_image(OIIO::TypeDesc::UINT8, image.rgb.data());
    const bool closed = out->close();
    if (!written || !closed) throw std::runtime_error("cannot write " + path + ": " + oneLine(out->geterror()));
  });
}

}  // namespace quadcage::viewer
