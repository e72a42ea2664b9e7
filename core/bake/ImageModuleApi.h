#pragma once
// The table of functions libquadcage_imageio.so exports (see ImageFiles.h). Both sides
// are built together by the same compiler, so C++ types cross the boundary.
#include <string>

#include "bake/ImageFiles.h"

namespace quadcage {

struct ImageModuleApi {
  int version;  // kImageModuleVersion
  // format "exr" (float pixels, FloatImage) or "png" (uint8 rgb). false + *error on failure.
  bool (*writeExr)(const std::string& path, const FloatImage& image, std::string* error);
  bool (*writePngRgb8)(const std::string& path, int width, int height, const uint8_t* rgb, std::string* error);
  bool (*read)(const std::string& path, FloatImage* image, std::string* error);
};

constexpr int kImageModuleVersion = 2;  // 2: FloatImage::compression

}  // namespace quadcage

extern "C" const quadcage::ImageModuleApi* quadcage_imageio_api();
