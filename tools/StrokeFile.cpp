#include "StrokeFile.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "io/InputFileError.h"

namespace quadcage::cli {

Stroke readStroke(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw InputFileError(path, "cannot open the " + what + " file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputFileError(path, std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("points") || !j["points"].is_array())
    throw InputFileError(path, "a " + what + " is {\"points\": [[x,y,z], ...], \"radius\": R}");
  Stroke s;
  const auto& points = j["points"];
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
      throw InputFileError(path, "point " + std::to_string(i) + " is not [x, y, z]");
    Vec3 v(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      throw InputFileError(path, "point " + std::to_string(i) + " is not finite");
    s.points.push_back(v);
  }
  if (s.points.size() < 2) throw InputFileError(path, "a " + what + " needs at least 2 points");
  if (j.contains("radius")) {
    if (!j["radius"].is_number() || !(j["radius"].get<double>() > 0) || !std::isfinite(j["radius"].get<double>()))
      throw InputFileError(path, "radius must be a positive number");
    s.radius = j["radius"].get<double>();
  }
  return s;
}

}  // namespace quadcage::cli
