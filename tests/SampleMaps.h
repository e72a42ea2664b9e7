#pragma once
// A bundled sample's global MIQ map, for tests of what runs on a map (fold repair,
// untangler, their scoped variants).
#include <string>
#include <vector>

#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage::test {

struct SampleMap {
  TriMesh mesh;
  IntegerGridMap map;
  std::vector<int> singular;  // the field's singular vertices
};

// The sample loaded, its field (default options) and map at about `faces` quads.
SampleMap sampleMap(const std::string& file, int faces);

}  // namespace quadcage::test
