#include "BakeData.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "bake/ColorMap.h"
#include "bake/ImageFiles.h"

namespace quadcage::viewer {

namespace fs = std::filesystem;

namespace {

// OBJ index (1-based, or negative = from the end) -> 0-based; -1 when out of range.
int objIndex(long i, size_t count) {
  if (i > 0 && static_cast<size_t>(i) <= count) return static_cast<int>(i - 1);
  if (i < 0 && static_cast<size_t>(-i) <= count) return static_cast<int>(static_cast<long>(count) + i);
  return -1;
}

BakeDrawData readCageObj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<Eigen::Vector3f> v;
  std::vector<Eigen::Vector2f> vt;
  BakeDrawData d;
  std::string line;
  int lineNumber = 0;
  bool any = false;
  while (std::getline(in, line)) {
    ++lineNumber;
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      Eigen::Vector3f p;
      s >> p.x() >> p.y() >> p.z();
      v.push_back(p);
    } else if (tag == "vt") {
      Eigen::Vector2f t;
      s >> t.x() >> t.y();
      vt.push_back(t);
    } else if (tag == "f") {
      std::vector<int> pi, ti;
      std::string corner;
      while (s >> corner) {
        long a = 0, b = 0;
        const int n = std::sscanf(corner.c_str(), "%ld/%ld", &a, &b);
        const int p = objIndex(a, v.size()), t = n == 2 ? objIndex(b, vt.size()) : -1;
        if (p < 0 || t < 0)
          throw std::runtime_error(path + ":" + std::to_string(lineNumber) + ": face corner '" + corner +
                                   "' needs a vertex and a texture coordinate (a cage written by quadcage bake)");
        pi.push_back(p);
        ti.push_back(t);
      }
      if (pi.size() < 3) throw std::runtime_error(path + ":" + std::to_string(lineNumber) + ": face with fewer than 3 corners");
      Eigen::Vector3f normal = Eigen::Vector3f::Zero();
      for (size_t k = 0; k < pi.size(); ++k) {
        const Eigen::Vector3f &a = v[static_cast<size_t>(pi[k])], &b = v[static_cast<size_t>(pi[(k + 1) % pi.size()])];
        normal += Eigen::Vector3f((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                                  (a.x() - b.x()) * (a.y() + b.y()));
      }
      if (normal.norm() > 0) normal.normalize();
      for (size_t k = 1; k + 1 < pi.size(); ++k)
        for (size_t c : {size_t{0}, k, k + 1}) {
          const Eigen::Vector3f& p = v[static_cast<size_t>(pi[c])];
          const Eigen::Vector2f& t = vt[static_cast<size_t>(ti[c])];
          d.positions.insert(d.positions.end(), {p.x(), p.y(), p.z()});
          d.normals.insert(d.normals.end(), {normal.x(), normal.y(), normal.z()});
          d.uvs.insert(d.uvs.end(), {t.x(), t.y()});
          if (!any) d.boxMin = d.boxMax = p;
          d.boxMin = d.boxMin.cwiseMin(p);
          d.boxMax = d.boxMax.cwiseMax(p);
          any = true;
        }
      ++d.faces;
    }
  }
  if (d.faces == 0) throw std::runtime_error(path + ": no faces");
  return d;
}

}  // namespace

int BakeView::findMap(const std::string& name) const {
  for (size_t i = 0; i < maps.size(); ++i)
    if (maps[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string BakeView::mapNames() const {
  std::string names;
  for (const auto& m : maps) names += (names.empty() ? "" : ", ") + m.name;
  return names;
}

BakeView loadBakeView(const std::string& folder) {
  BakeView view;
  view.folder = folder;
  const fs::path root(folder);
  const std::string manifestPath = (root / "maps.json").string();
  std::ifstream in(manifestPath);
  if (!in) throw std::runtime_error("cannot read " + manifestPath + " (is " + folder + " a folder written by quadcage bake?)");
  nlohmann::json j;
  try {
    in >> j;
    view.atlasWidth = j.at("atlas").at("width").get<int>();
    view.atlasHeight = j.at("atlas").at("height").get<int>();
    for (const auto& m : j.at("maps")) {
      BakeMapInfo info;
      info.name = m.at("name").get<std::string>();
      info.description = m.value("description", "");
      info.colormap = m.at("colormap").get<std::string>();
      info.pngPath = (root / m.at("png").get<std::string>()).string();
      info.lo = m.at("range").at(0).get<double>();
      info.hi = m.at("range").at(1).get<double>();
      info.min = m.value("min", 0.0);
      info.max = m.value("max", 0.0);
      info.mean = m.value("mean", 0.0);
      view.maps.push_back(info);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(manifestPath + ": not a quadcage bake manifest (" + e.what() + ")");
  }
  if (view.maps.empty()) throw std::runtime_error(manifestPath + ": no maps");
  view.draw = readCageObj((root / j.value("cage", std::string("cage.obj"))).string());
  return view;
}

MapTexture loadMapTexture(const BakeMapInfo& map) {
  const FloatImage image = readImage(map.pngPath);
  if (image.channels.size() < 3) throw std::runtime_error(map.pngPath + ": not an RGB image");
  MapTexture t;
  t.width = image.width;
  t.height = image.height;
  t.rgb.resize(static_cast<size_t>(t.width) * static_cast<size_t>(t.height) * 3);
  const size_t n = static_cast<size_t>(t.width) * static_cast<size_t>(t.height);
  for (size_t i = 0; i < n; ++i)
    for (size_t c = 0; c < 3; ++c)
      t.rgb[3 * i + c] = static_cast<uint8_t>(std::lround(std::clamp(image.pixels[i * image.channels.size() + c], 0.0f, 1.0f) * 255.0f));
  return t;
}

std::vector<std::array<uint8_t, 3>> legendColours(const std::string& colormap, int samples) {
  const ColorMap map = colormap == "viridis" ? ColorMap::Viridis : colormap == "coolwarm" ? ColorMap::CoolWarm : ColorMap::Mask;
  std::vector<std::array<uint8_t, 3>> colours;
  for (int k = 0; k < samples; ++k) colours.push_back(colorOf(map, samples > 1 ? static_cast<double>(k) / (samples - 1) : 0.0));
  return colours;
}

std::string legendSummary(const BakeMapInfo& m) {
  char text[256];
  std::snprintf(text, sizeof text, "%s: %s %.4g .. %.4g (min %.4g, mean %.4g, max %.4g)", m.name.c_str(),
                m.colormap.c_str(), m.lo, m.hi, m.min, m.mean, m.max);
  return text;
}

}  // namespace quadcage::viewer
