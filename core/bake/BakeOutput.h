#pragma once
// A bake written as one folder: cage.obj (+ cage.mtl) with the atlas UVs, one float
// OpenEXR per map group (distortion.exr: dirichlet, conformal, area; flip.exr: flip;
// deviation.exr: deviation), one 8-bit PNG per channel through a colour map, and
// maps.json with the atlas, every map's file, channel, colour map, value range and
// statistics. All or nothing: the files are written into a hidden staging folder next
// to the target, which is then renamed to it (or, when the target folder exists, its
// files are renamed into it one by one, and map files of a previous bake that this one
// did not write are removed); on failure the staging folder is removed.
#include <nlohmann/json.hpp>
#include <string>

#include "bake/MapBaker.h"
#include "mesh/MeshTypes.h"

namespace quadcage {

// The colour-mapped range and the statistics of one channel, over baked texels.
struct ChannelLegend {
  std::string colormap;
  double lo = 0, hi = 1;  // mapped to the ends of the colour map (values beyond are clamped)
  double min = 0, max = 0, mean = 0, p01 = 0, p99 = 0;
  long finite = 0, nan = 0;
};
ChannelLegend channelLegend(const BakeResult& result, const BakedChannel& channel);

// 8-bit RGB of a channel through its legend: texels outside every tile black, NaN grey.
std::vector<uint8_t> colorMapped(const BakeResult& result, const BakedChannel& channel, const ChannelLegend& legend);

// Throws std::invalid_argument if `folder` cannot be a bake folder (exists and is not a
// folder, or its parent folder does not exist): call it before the work.
void checkBakeFolder(const std::string& folder);

// Writes the folder; `extra` (an object) is merged into maps.json. Returns maps.json's content.
nlohmann::json writeBakeFolder(const std::string& folder, const PolyMesh& cage, const BakeResult& result,
                               const nlohmann::json& extra = nlohmann::json::object());

}  // namespace quadcage
