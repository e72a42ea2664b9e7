#include "bake/ImageFiles.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "bake/ImageModuleApi.h"
#include "io/AtomicFile.h"

#ifndef QUADCAGE_IMAGEIO_MODULE_BUILD_PATH
#define QUADCAGE_IMAGEIO_MODULE_BUILD_PATH ""
#endif

namespace quadcage {

namespace fs = std::filesystem;

namespace {

constexpr const char* kModuleName = "libquadcage_imageio.so";

std::vector<std::string> candidatePaths() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("QUADCAGE_IMAGEIO_MODULE"); env && *env) paths.emplace_back(env);
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back((exe.parent_path() / kModuleName).string());
    paths.push_back((exe.parent_path().parent_path() / "lib" / "quadcage" / kModuleName).string());
  }
  if (*QUADCAGE_IMAGEIO_MODULE_BUILD_PATH) paths.emplace_back(QUADCAGE_IMAGEIO_MODULE_BUILD_PATH);
  return paths;
}

struct Module {
  const ImageModuleApi* api = nullptr;
  std::string path, error;
};

// Loaded once per process and never unloaded (OpenImageIO keeps threads around).
const Module& module() {
  static Module m;
  static std::once_flag once;
  std::call_once(once, [] {
    std::string tried;
    for (const std::string& path : candidatePaths()) {
      if (!fs::exists(path)) {
        tried += " " + path + " (missing);";
        continue;
      }
      void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (!handle) {
        const char* why = ::dlerror();
        tried += " " + path + " (" + (why ? why : "dlopen failed") + ");";
        continue;
      }
      using Entry = const ImageModuleApi* (*)();
      auto entry = reinterpret_cast<Entry>(::dlsym(handle, "quadcage_imageio_api"));
      const ImageModuleApi* api = entry ? entry() : nullptr;
      if (!api || api->version != kImageModuleVersion) {
        tried += " " + path + " (not a matching quadcage image module);";
        continue;
      }
      m.api = api;
      m.path = path;
      return;
    }
    if (!tried.empty() && tried.back() == ';') tried.pop_back();
    m.error = std::string("cannot load the OpenImageIO module ") + kModuleName + "; tried" + tried;
  });
  return m;
}

const ImageModuleApi& api() {
  const Module& m = module();
  if (!m.api) throw std::runtime_error(m.error);
  return *m.api;
}

}  // namespace

int FloatImage::channelIndex(const std::string& name) const {
  for (size_t i = 0; i < channels.size(); ++i)
    if (channels[i] == name) return static_cast<int>(i);
  return -1;
}

std::string imageModulePath() {
  api();
  return module().path;
}

void writeExr(const std::string& path, const FloatImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.channels.empty() ||
      image.pixels.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height) * image.channels.size())
    throw std::runtime_error("cannot write " + path + ": empty or inconsistent image");
  const ImageModuleApi& io = api();
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::string error;
    if (!io.writeExr(tmp, image, &error)) throw std::runtime_error("cannot write " + path + ": " + error);
  });
}

void writePngRgb8(const std::string& path, int width, int height, const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3)
    throw std::runtime_error("cannot write " + path + ": empty or inconsistent image");
  const ImageModuleApi& io = api();
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::string error;
    if (!io.writePngRgb8(tmp, width, height, rgb.data(), &error))
      throw std::runtime_error("cannot write " + path + ": " + error);
  });
}

std::string encodePngRgb8(int width, int height, const std::vector<uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * static_cast<size_t>(height) * 3)
    throw std::runtime_error("cannot encode a PNG: empty or inconsistent image");
  const ImageModuleApi& io = api();
  // OpenImageIO picks the format by extension: a unique name ending in .png.
  std::string pattern = (fs::temp_directory_path() / "quadcage-png-XXXXXX.png").string();
  const int fd = ::mkstemps(pattern.data(), 4);
  if (fd < 0) throw std::runtime_error("cannot encode a PNG: no temporary file in " + fs::temp_directory_path().string());
  ::close(fd);
  std::string error, bytes;
  const bool ok = io.writePngRgb8(pattern, width, height, rgb.data(), &error);
  if (ok) {
    std::ifstream in(pattern, std::ios::binary);
    std::ostringstream content;
    content << in.rdbuf();
    bytes = content.str();
  }
  std::error_code ignored;
  fs::remove(pattern, ignored);
  if (!ok || bytes.empty()) throw std::runtime_error("cannot encode a PNG: " + (ok ? std::string("empty file") : error));
  return bytes;
}

FloatImage readImage(const std::string& path) {
  const ImageModuleApi& io = api();
  FloatImage image;
  std::string error;
  if (!io.read(path, &image, &error)) throw std::runtime_error("cannot read " + path + ": " + error);
  return image;
}

}  // namespace quadcage
