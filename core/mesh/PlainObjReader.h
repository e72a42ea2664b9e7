#pragma once
// One pass over an OBJ file for the common case, giving exactly what the two-reader
// path of readPolygonSoup gives (OpenMesh's reader, then the census that checks it):
// OpenMesh parses positions as float (istream >> float, i.e. strtof of the token), and
// when the census agrees with it in vertex count and faces, its float positions are
// the ones kept. A file is "plain" when that agreement is certain line by line: only
// comments, blank lines, "v" lines whose first three tokens are ordinary decimal
// numbers finite as floats, "f" lines of at least three distinct positive indices
// (v, v/t, v//n, v/t/n), "vt" lines of two plain numbers, and lines OpenMesh ignores
// without a failure mode (vn, g, o, s). Anything else (mtllib, usemtl, negative
// indices, nan, ...) is left to the two readers.
#include <string>

#include "mesh/PolygonSoup.h"

namespace quadcage {

// True, with `soup` filled, when the file is plain and has a face; false otherwise
// (`soup` unspecified): the caller reads it the general way. Throws nothing for a
// readable file; false when it cannot be opened.
bool readPlainObj(const std::string& path, PolygonSoup& soup);

}  // namespace quadcage
