#pragma once
// A second, independent read of an OBJ file's "v" and "f" lines. OpenMesh's OBJ
// reader skips vertex lines it cannot parse (e.g. "nan") and drops faces with a
// repeated index without telling anyone; comparing with this census is how the
// loader makes sure nothing in the file is silently lost.
#include <string>

#include "mesh/PolygonSoup.h"

namespace quadcage {

// Positions parsed with strtod (NaN and Inf kept as such), faces with their vertex
// indices resolved to 0-based (negative OBJ indices are relative). Lines that are not
// "v" or "f" are ignored. Throws MeshError(Unreadable) on a malformed v/f line.
PolygonSoup readObjCensus(const std::string& path);

}  // namespace quadcage
