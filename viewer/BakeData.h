#pragma once
// A folder written by `quadcage bake` (bake/BakeOutput.h) as the viewer shows it: the
// cage from cage.obj with its atlas UVs (the file's own vt, so the picture is what a
// DCC shows), every map of maps.json with its PNG, colour map and value range. Pure
// (no GL): BakeRenderer uploads it, tests check it without a window.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace quadcage::viewer {

struct BakeMapInfo {
  std::string name, description, colormap;
  std::string pngPath;  // absolute or relative to the working directory, like the folder
  double lo = 0, hi = 1;  // the colour map's range (maps.json "range")
  double min = 0, max = 0, mean = 0;
};

// The cage as unshared fan-triangle corners (flat shading, per-corner uv).
struct BakeDrawData {
  std::vector<float> positions;  // xyz per corner
  std::vector<float> normals;    // xyz per corner: the polygon's unit Newell normal
  std::vector<float> uvs;        // uv per corner (OBJ convention, v = 0 at the image bottom)
  int faces = 0;
  Eigen::Vector3f boxMin = Eigen::Vector3f::Zero(), boxMax = Eigen::Vector3f::Zero();
  size_t cornerCount() const { return positions.size() / 3; }
};

struct BakeView {
  std::string folder;
  int atlasWidth = 0, atlasHeight = 0;
  std::vector<BakeMapInfo> maps;  // in maps.json's order
  BakeDrawData draw;
  int findMap(const std::string& name) const;  // -1 when absent
  std::string mapNames() const;                // "dirichlet, conformal, ..."
};

// Throws std::runtime_error naming the file when the folder has no readable
// maps.json / cage.obj, or the OBJ's faces lack uvs.
BakeView loadBakeView(const std::string& folder);

// 8-bit RGB of a map's PNG (rows from the top), through core's OpenImageIO module.
struct MapTexture {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;
};
MapTexture loadMapTexture(const BakeMapInfo& map);

// `samples` colours from lo to hi of a colour map named as in maps.json (viridis,
// coolwarm, mask), for legends.
std::vector<std::array<uint8_t, 3>> legendColours(const std::string& colormap, int samples);

// "conformal: viridis 1 .. 1.38 (min 1.04, mean 1.2, max 1.5)"
std::string legendSummary(const BakeMapInfo& map);

}  // namespace quadcage::viewer
