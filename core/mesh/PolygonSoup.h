#pragma once
// The raw content of a mesh file: positions and face index lists exactly as read,
// before any topology is built. Validation works on this so that nothing the file
// holds is silently dropped (OpenMesh's add_face refuses "complex edges").
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace quadcage {

struct PolygonSoup {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::vector<int64_t>> faces;  // indices as in the file (0-based), unchecked
  std::string sourcePath;                   // for error messages
};

}  // namespace quadcage
