#include "bake/BakeOutput.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <stdexcept>

#include "bake/ColorMap.h"
#include "bake/ImageFiles.h"
#include "io/AtomicFile.h"

namespace quadcage {

namespace fs = std::filesystem;

namespace {

const std::map<std::string, std::string>& descriptions() {
  static const std::map<std::string, std::string> d = {
      {"dirichlet", "symmetric Dirichlet energy s1^2 + s2^2 + s1^-2 + s2^-2 of the map's Jacobian relative to the "
                    "grid scale (4 at an isometry)"},
      {"conformal", "conformal distortion s1 / s2 of the map's Jacobian (1: angles kept)"},
      {"area", "area distortion s1 * s2 of the map's Jacobian relative to the grid scale (1: target quad size)"},
      {"flip", "1 where the input triangle is flipped or degenerate in the map (det J <= 0), else 0"},
      {"deviation", "signed distance from the cage's Catmull-Clark limit surface to the input surface, relative to "
                    "the input's bounding-box diagonal (positive: outside, along the input normal)"}};
  return d;
}

double quantile(std::vector<float>& values, double q) {
  size_t k = std::min(values.size() - 1, static_cast<size_t>(q * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

std::string pngName(const std::string& channel, const std::string& group) {
  return group == channel ? channel + ".png" : group + "_" + channel + ".png";
}
std::string pngName(const BakedChannel& c) { return pngName(c.name, c.group); }

}  // namespace

ChannelLegend channelLegend(const BakeResult& result, const BakedChannel& channel) {
  ChannelLegend l;
  std::vector<float> values;
  values.reserve(static_cast<size_t>(result.bakedTexels));
  double sum = 0;
  for (size_t i = 0; i < channel.values.size(); ++i) {
    if (result.coverage[i] != 1) continue;
    const float v = channel.values[i];
    if (!std::isfinite(v)) {
      ++l.nan;
      continue;
    }
    values.push_back(v);
    sum += v;
  }
  l.finite = static_cast<long>(values.size());
  if (!values.empty()) {
    auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    l.min = *lo;
    l.max = *hi;
    l.mean = sum / static_cast<double>(values.size());
    l.p01 = quantile(values, 0.01);
    l.p99 = quantile(values, 0.99);
  }
  if (channel.name == "flip") {
    l.colormap = colorMapName(ColorMap::Mask);
    l.lo = 0;
    l.hi = 1;
  } else if (channel.name == "deviation") {
    l.colormap = colorMapName(ColorMap::CoolWarm);
    std::vector<float> magnitude;
    magnitude.reserve(values.size());
    for (float v : values) magnitude.push_back(std::fabs(v));
    double m = magnitude.empty() ? 0.0 : quantile(magnitude, 0.99);
    if (!(m > 0)) m = 1e-6;
    l.lo = -m;
    l.hi = m;
  } else {
    l.colormap = colorMapName(ColorMap::Viridis);
    // From the ideal value where there is one (nothing is better), to the 99th percentile.
    if (channel.name == "dirichlet") l.lo = 4;
    else if (channel.name == "conformal") l.lo = 1;
    else l.lo = l.p01;
    l.hi = l.p99;
    if (!(l.hi > l.lo)) l.hi = l.lo + std::max(1e-6, 0.5 * std::fabs(l.lo));
  }
  return l;
}

std::vector<uint8_t> colorMapped(const BakeResult& result, const BakedChannel& channel, const ChannelLegend& legend) {
  ColorMap map = legend.colormap == "viridis" ? ColorMap::Viridis : legend.colormap == "coolwarm" ? ColorMap::CoolWarm : ColorMap::Mask;
  std::vector<uint8_t> rgb(3 * channel.values.size(), 0);
  const double span = legend.hi - legend.lo;
  for (size_t i = 0; i < channel.values.size(); ++i) {
    if (!result.coverage[i]) continue;
    const double v = channel.values[i];
    auto c = colorOf(map, std::isfinite(v) ? (v - legend.lo) / span : std::nan(""));
    std::copy(c.begin(), c.end(), rgb.begin() + static_cast<long>(3 * i));
  }
  return rgb;
}

void checkBakeFolder(const std::string& folder) {
  fs::path target(folder);
  if (target.filename().empty()) target = target.parent_path();
  if (target.empty()) throw std::invalid_argument("-o: no output folder given");
  std::error_code ec;
  if (fs::exists(target, ec) && !fs::is_directory(target, ec))
    throw std::invalid_argument("-o " + folder + ": exists and is not a folder");
  fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(parent, ec))
    throw std::invalid_argument("-o " + folder + ": folder " + parent.string() + " does not exist");
}

nlohmann::json writeBakeFolder(const std::string& folder, const PolyMesh& cage, const BakeResult& result,
                               const nlohmann::json& extra) {
  checkBakeFolder(folder);
  fs::path target(folder);
  if (target.filename().empty()) target = target.parent_path();
  fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  static std::atomic<unsigned> counter{0};
  fs::path staging = parent / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()) + "-" +
                               std::to_string(counter++));
  std::vector<std::string> files;
  nlohmann::json manifest;
  try {
    fs::create_directory(staging);
    const TextureAtlas& a = result.atlas;
    // The material shows the first PNG (conformal distortion when baked).
    std::vector<const BakedChannel*> order;
    for (const char* name : {"conformal", "dirichlet", "area", "flip", "deviation"})
      if (const BakedChannel* c = result.channel(name)) order.push_back(c);
    std::string texture = order.empty() ? std::string() : pngName(*order.front());
    writeTextFileAtomically((staging / "cage.mtl").string(),
                            "# quadcage bake\nnewmtl quadcage_bake\nKa 0 0 0\nKd 1 1 1\nKs 0 0 0\nillum 1\n" +
                                (texture.empty() ? std::string() : "map_Kd " + texture + "\n"));
    files.push_back("cage.mtl");
    writeCageObj((staging / "cage.obj").string(), cage, a, "cage.mtl", "quadcage_bake");
    files.push_back("cage.obj");

    // Every image is an independent task: encoded in parallel (zlib dominates), the
    // files are the same with any number of threads.
    imageModulePath();  // load the OpenImageIO module once, up front
    std::vector<std::function<void()>> tasks;
    std::vector<std::string> groups;
    for (const auto& c : result.channels)
      if (std::find(groups.begin(), groups.end(), c.group) == groups.end()) groups.push_back(c.group);
    for (const std::string& group : groups) {
      files.push_back(group + ".exr");
      tasks.push_back([&result, &a, &staging, group] {
        FloatImage image;
        // The deviation is smooth: zip saves ~3 % of it (armadillo, 2048^2) at 5x the time.
        if (group == "deviation") image.compression = "rle";
        image.width = a.width;
        image.height = a.height;
        std::vector<const BakedChannel*> members;
        for (const auto& c : result.channels)
          if (c.group == group) {
            members.push_back(&c);
            image.channels.push_back(c.name);
          }
        image.pixels.resize(static_cast<size_t>(a.width) * static_cast<size_t>(a.height) * members.size());
        for (size_t i = 0, n = members.front()->values.size(); i < n; ++i)
          for (size_t k = 0; k < members.size(); ++k) image.pixels[i * members.size() + k] = members[k]->values[i];
        writeExr((staging / (group + ".exr")).string(), image);
      });
    }
    nlohmann::json maps = nlohmann::json::array();
    std::vector<ChannelLegend> legends(result.channels.size());
    for (size_t k = 0; k < result.channels.size(); ++k) {
      const BakedChannel& c = result.channels[k];
      files.push_back(pngName(c));
      tasks.push_back([&result, &a, &staging, &c, &legend = legends[k]] {
        legend = channelLegend(result, c);
        writePngRgb8((staging / pngName(c)).string(), a.width, a.height, colorMapped(result, c, legend));
      });
    }
    std::vector<std::string> errors(tasks.size());
    const int n = static_cast<int>(tasks.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(std::max(1, result.threads))
    for (int k = 0; k < n; ++k) {
      try {
        tasks[static_cast<size_t>(k)]();
      } catch (const std::exception& e) {
        errors[static_cast<size_t>(k)] = e.what();
      }
    }
    for (const auto& e : errors)
      if (!e.empty()) throw std::runtime_error(e);
    for (size_t k = 0; k < result.channels.size(); ++k) {
      const BakedChannel& c = result.channels[k];
      const ChannelLegend& l = legends[k];
      maps.push_back({{"name", c.name},
                      {"exr", c.group + ".exr"},
                      {"channel", c.name},
                      {"png", pngName(c)},
                      {"colormap", l.colormap},
                      {"range", {l.lo, l.hi}},
                      {"min", l.min},
                      {"max", l.max},
                      {"mean", l.mean},
                      {"p01", l.p01},
                      {"p99", l.p99},
                      {"nan_texels", l.nan},
                      {"description", descriptions().at(c.name)}});
    }
    manifest = {{"format", "quadcage-bake-1"},
                {"cage", "cage.obj"},
                {"material", "cage.mtl"},
                {"atlas",
                 {{"width", a.width},
                  {"height", a.height},
                  {"tile", a.tileSize},
                  {"gutter", a.gutter},
                  {"columns", a.columns},
                  {"rows", a.rows},
                  {"layout", "face f: column f % columns, row f / columns from the top; pitch tile + 2 gutter"}}},
                {"faces",
                 {{"total", a.faces},
                  {"baked", result.bakedFaces},
                  {"skipped_non_quads", result.skippedFaces},
                  {"without_limit_patch", result.facesWithoutLimit}}},
                {"baked_texels", result.bakedTexels},
                {"flip_texels", result.flipTexels},
                {"bbox_diagonal", result.bboxDiagonal},
                {"threads", result.threads},
                {"png_colors", {{"outside_tiles", {0, 0, 0}}, {"nan", {128, 128, 128}}}},
                {"maps", maps}};
    for (auto it = extra.begin(); it != extra.end(); ++it) manifest[it.key()] = it.value();
    writeTextFileAtomically((staging / "maps.json").string(), manifest.dump(2) + "\n");
    files.push_back("maps.json");

    std::error_code ec;
    if (!fs::exists(target, ec)) {
      fs::rename(staging, target);
    } else {
      for (const auto& f : files) fs::rename(staging / f, target / f);
      fs::remove(staging);
      // A previous bake's maps that this one did not write would not fit the new atlas.
      for (const char* group : {"distortion", "flip", "deviation"})
        if (std::find(groups.begin(), groups.end(), group) == groups.end()) {
          fs::remove(target / (std::string(group) + ".exr"), ec);
          for (const char* channel : {"dirichlet", "conformal", "area", "flip", "deviation"})
            fs::remove(target / pngName(channel, group), ec);
        }
    }
  } catch (const fs::filesystem_error& e) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw std::runtime_error("cannot write " + folder + ": " + e.code().message());
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
    throw;
  }
  return manifest;
}

}  // namespace quadcage
