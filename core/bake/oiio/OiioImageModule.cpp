// libquadcage_imageio.so: the OpenImageIO side of core/bake/ImageFiles.h. Loaded with
// dlopen by ImageFiles.cpp so that only processes writing or reading images load
// OpenImageIO and its dependencies.
#include <OpenImageIO/imageio.h>

#include <exception>

#include "bake/ImageModuleApi.h"

namespace {

using quadcage::FloatImage;

std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text.empty() ? std::string("unknown OpenImageIO error") : text;
}

bool writeImage(const std::string& path, const char* format, const OIIO::ImageSpec& spec, OIIO::TypeDesc type,
                const void* pixels, std::string* error) {
  try {
    auto out = OIIO::ImageOutput::create(format);
    if (!out) {
      *error = std::string("OpenImageIO has no ") + format + " writer (" + oneLine(OIIO::geterror()) + ")";
      return false;
    }
    if (!out->open(path, spec)) {
      *error = oneLine(out->geterror());
      return false;
    }
    const bool written = out->write_image(type, pixels);
    const bool closed = out->close();
    if (!written || !closed) {
      *error = oneLine(out->geterror());
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}

bool writeExr(const std::string& path, const FloatImage& image, std::string* error) {
  OIIO::ImageSpec spec(image.width, image.height, static_cast<int>(image.channels.size()), OIIO::TypeDesc::FLOAT);
  spec.channelnames = image.channels;
  spec.alpha_channel = -1;
  // zip: OpenImageIO picks zip level 4.
  spec.attribute("compression", image.compression == "rle" ? "rle" : "zip");
  return writeImage(path, "openexr", spec, OIIO::TypeDesc::FLOAT, image.pixels.data(), error);
}

bool writePngRgb8(const std::string& path, int width, int height, const uint8_t* rgb, std::string* error) {
  OIIO::ImageSpec spec(width, height, 3, OIIO::TypeDesc::UINT8);
  // Previews: zlib level 1 encodes ~2.5x faster than 3 for ~6 % more bytes (2048^2 maps).
  spec.attribute("png:compressionLevel", 1);
  return writeImage(path, "png", spec, OIIO::TypeDesc::UINT8, rgb, error);
}

bool read(const std::string& path, FloatImage* image, std::string* error) {
  try {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
      *error = oneLine(OIIO::geterror());
      return false;
    }
    const OIIO::ImageSpec& spec = in->spec();
    image->width = spec.width;
    image->height = spec.height;
    image->channels.assign(spec.channelnames.begin(), spec.channelnames.end());
    image->pixels.assign(static_cast<size_t>(spec.width) * static_cast<size_t>(spec.height) *
                             static_cast<size_t>(spec.nchannels),
                         0.0f);
    const bool ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image->pixels.data());
    if (!ok) *error = oneLine(in->geterror());
    in->close();
    return ok;
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
}

const quadcage::ImageModuleApi kApi = {quadcage::kImageModuleVersion, &writeExr, &writePngRgb8, &read};

}  // namespace

extern "C" const quadcage::ImageModuleApi* quadcage_imageio_api() { return &kApi; }
