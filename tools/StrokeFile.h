#pragma once
// Stroke files of comb and edit --feature-line: {"points": [[x,y,z], ...], "radius": R}
// (world-space points in drawing order; radius optional).
#include <string>
#include <vector>

#include "mesh/MeshTypes.h"

namespace quadcage::cli {

struct Stroke {
  std::vector<Vec3> points;
  double radius = 0;  // 0: not given
};

// Throws InputFileError naming the file (cannot open, not JSON, wrong shape, fewer than
// two points, a point not finite, a radius not positive).
Stroke readStroke(const std::string& path, const std::string& what = "stroke");

}  // namespace quadcage::cli
