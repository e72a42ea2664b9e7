#include "mesh/ObjCensus.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>

#include "mesh/MeshError.h"

namespace quadcage {

namespace {
bool startsWithKeyword(const std::string& line, size_t pos, char keyword) {
  return pos + 1 < line.size() && line[pos] == keyword && (line[pos + 1] == ' ' || line[pos + 1] == '\t');
}
}  // namespace

PolygonSoup readObjCensus(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(MeshErrorKind::Unreadable, path, "cannot open file");
  PolygonSoup soup;
  soup.sourcePath = path;
  std::string line;
  int64_t lineNumber = 0;
  while (std::getline(in, line)) {
    ++lineNumber;
    size_t pos = line.find_first_not_of(" \t");
    if (pos == std::string::npos) continue;
    if (startsWithKeyword(line, pos, 'v')) {
      const char* cursor = line.c_str() + pos + 1;
      std::array<double, 3> p{};
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        p[k] = std::strtod(cursor, &end);
        if (end == cursor)
          throw MeshError(MeshErrorKind::Unreadable, path,
                          "vertex line " + std::to_string(lineNumber) + " has fewer than 3 numbers");
        cursor = end;
      }
      soup.positions.push_back(p);
    } else if (startsWithKeyword(line, pos, 'f')) {
      std::vector<int64_t> face;
      const char* cursor = line.c_str() + pos + 1;
      while (true) {
        while (*cursor == ' ' || *cursor == '\t' || *cursor == '\r') ++cursor;
        if (*cursor == '\0' || *cursor == '#') break;
        char* end = nullptr;
        errno = 0;
        long long index = std::strtoll(cursor, &end, 10);
        if (end == cursor || errno != 0 || index == 0)
          throw MeshError(MeshErrorKind::Unreadable, path,
                          "face line " + std::to_string(lineNumber) + " has a malformed vertex index");
        int64_t resolved = index > 0 ? index - 1 : static_cast<int64_t>(soup.positions.size()) + index;
        face.push_back(resolved);
        cursor = end;
        while (*cursor != '\0' && *cursor != ' ' && *cursor != '\t' && *cursor != '\r') ++cursor;  // skip /vt/vn
      }
      soup.faces.push_back(std::move(face));
    }
  }
  return soup;
}

}  // namespace quadcage
