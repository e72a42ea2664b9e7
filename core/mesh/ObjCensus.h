#pragma once
// The OBJ reader: every "v" and "f" line of the file, exactly as written. OpenMesh's
// OBJ reader skips vertex lines it cannot parse (e.g. "nan") and drops faces with a
// repeated index without telling anyone, so OBJ files are read here instead, and
// validation sees (and names) whatever is wrong.
#include <string>

#include "mesh/PolygonSoup.h"

namespace quadcage {

// Positions parsed with strtod (NaN and Inf kept as such), faces with their vertex
// indices resolved to 0-based (negative OBJ indices are relative). Lines that are not
// "v" or "f" are ignored. Throws MeshError(Unreadable) on a malformed v/f line (naming
// the line) or a file that cannot be read.
PolygonSoup readObjCensus(const std::string& path);

}  // namespace quadcage
