#include "mesh/ObjCensus.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "mesh/MeshError.h"

namespace quadcage {

namespace {
bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// The whole file in one buffer, NUL-terminated: one read instead of a stream
// extraction per line (loading was a large part of a local session's start on big meshes).
std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(MeshErrorKind::Unreadable, path, "cannot open file");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw MeshError(MeshErrorKind::Unreadable, path, "cannot read file");
  return text;
}
}  // namespace

PolygonSoup readObjCensus(const std::string& path) {
  const std::string text = readWholeFile(path);
  PolygonSoup soup;
  soup.sourcePath = path;
  // Each line is copied out NUL-terminated, so strtod/strtoll never run into the next.
  std::string line;
  const char* cursor = text.c_str();
  const char* const textEnd = cursor + text.size();
  std::vector<int64_t> face;
  for (int64_t lineNumber = 1; cursor < textEnd; ++lineNumber) {
    const char* lineEnd = static_cast<const char*>(std::memchr(cursor, '\n', size_t(textEnd - cursor)));
    if (!lineEnd) lineEnd = textEnd;
    line.assign(cursor, lineEnd);
    cursor = lineEnd + 1;
    const char* at = line.c_str();
    while (*at == ' ' || *at == '\t') ++at;
    const char keyword = at[0];
    if ((keyword != 'v' && keyword != 'f') || (at[1] != ' ' && at[1] != '\t')) continue;
    at += 1;
    if (keyword == 'v') {
      std::array<double, 3> p{};
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        p[k] = std::strtod(at, &end);
        if (end == at)
          throw MeshError(MeshErrorKind::Unreadable, path,
                          "vertex line " + std::to_string(lineNumber) + " has fewer than 3 numbers");
        at = end;
      }
      soup.positions.push_back(p);
      continue;
    }
    face.clear();
    while (true) {
      while (isBlank(*at)) ++at;
      if (*at == '\0' || *at == '#') break;
      char* end = nullptr;
      errno = 0;
      long long index = std::strtoll(at, &end, 10);
      if (end == at || errno != 0 || index == 0)
        throw MeshError(MeshErrorKind::Unreadable, path,
                        "face line " + std::to_string(lineNumber) + " has a malformed vertex index");
      face.push_back(index > 0 ? index - 1 : static_cast<int64_t>(soup.positions.size()) + index);
      at = end;
      while (*at != '\0' && !isBlank(*at)) ++at;  // skip /vt/vn
    }
    soup.faces.push_back(face);
  }
  return soup;
}

}  // namespace quadcage
