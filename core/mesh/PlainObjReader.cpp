#include "mesh/PlainObjReader.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

namespace quadcage {

namespace {

// The characters that end a token for std::istream >> (isspace in the C locale).
bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f' || c == '\n'; }
bool isDigit(char c) { return c >= '0' && c <= '9'; }

// [+-] (digits [. digits*] | . digits) [(e|E) [+-] digits]: the whole token is a number
// both libstdc++'s num_get (what OpenMesh's >> float accumulates) and strtod/strtof
// read to its end, so both readers see the same number.
bool isPlainDecimal(const char* begin, const char* end) {
  const char* p = begin;
  if (p < end && (*p == '+' || *p == '-')) ++p;
  const char* digits = p;
  while (p < end && isDigit(*p)) ++p;
  bool mantissa = p > digits;
  if (p < end && *p == '.') {
    ++p;
    const char* fraction = p;
    while (p < end && isDigit(*p)) ++p;
    mantissa = mantissa || p > fraction;
  }
  if (!mantissa) return false;
  if (p < end && (*p == 'e' || *p == 'E')) {
    ++p;
    if (p < end && (*p == '+' || *p == '-')) ++p;
    const char* exponent = p;
    while (p < end && isDigit(*p)) ++p;
    if (p == exponent) return false;
  }
  return p == end;
}

struct Cursor {
  const char* p;
  const char* end;  // of the line
  void skipSpace() {
    while (p < end && isSpace(*p)) ++p;
  }
  // The next whitespace-delimited token as [begin, end); empty at the end of the line.
  std::pair<const char*, const char*> token() {
    skipSpace();
    const char* begin = p;
    while (p < end && !isSpace(*p)) ++p;
    return {begin, p};
  }
};

bool keywordIs(const std::pair<const char*, const char*>& t, const char* word) {
  const size_t n = std::strlen(word);
  return size_t(t.second - t.first) == n && std::memcmp(t.first, word, n) == 0;
}

// `count` plain numbers, as OpenMesh reads them (float) and the soup holds them.
template <size_t N>
bool parseNumbers(Cursor& c, std::array<double, N>& out) {
  char buffer[64];
  for (size_t k = 0; k < N; ++k) {
    auto [begin, end] = c.token();
    const size_t n = size_t(end - begin);
    if (n == 0 || n >= sizeof buffer || !isPlainDecimal(begin, end)) return false;
    std::memcpy(buffer, begin, n);
    buffer[n] = '\0';
    errno = 0;
    char* stop = nullptr;
    const float value = std::strtof(buffer, &stop);
    // num_get turns an overflow into failbit (OpenMesh skips the vertex); under- and
    // overflow are left to the general path.
    if (stop != buffer + n || errno == ERANGE || !std::isfinite(value)) return false;
    out[k] = value;
  }
  return true;
}

// v, v/t, v//n, v/t/n with v a positive int: OpenMesh's index and the census's agree.
bool parseFace(Cursor& c, std::vector<int64_t>& face) {
  face.clear();
  for (;;) {
    auto [begin, end] = c.token();
    if (begin == end) break;
    const char* p = begin;
    long long value = 0;
    while (p < end && isDigit(*p)) {
      value = value * 10 + (*p - '0');
      if (value > INT_MAX) return false;
      ++p;
    }
    if (p == begin || value == 0) return false;
    // The rest of the token: slashes and digits only (texture / normal indices).
    if (p < end && *p != '/') return false;
    for (const char* q = p; q < end; ++q)
      if (*q != '/' && !isDigit(*q)) return false;
    face.push_back(value - 1);
  }
  if (face.size() < 3) return false;
  // OpenMesh drops repeated indices; the census keeps them: not plain.
  for (size_t i = 0; i < face.size(); ++i)
    for (size_t j = i + 1; j < face.size(); ++j)
      if (face[i] == face[j]) return false;
  return true;
}

}  // namespace

bool readPlainObj(const std::string& path, PolygonSoup& soup) {
  std::unique_ptr<FILE, int (*)(FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return false;
  std::string text;
  char chunk[1 << 16];
  for (size_t n; (n = std::fread(chunk, 1, sizeof chunk, file.get())) > 0;) text.append(chunk, n);
  if (std::ferror(file.get())) return false;

  soup = PolygonSoup();
  soup.sourcePath = path;
  std::vector<int64_t> face;
  const char* p = text.data();
  const char* const end = p + text.size();
  while (p < end) {
    const char* lineEnd = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
    if (!lineEnd) lineEnd = end;
    Cursor c{p, lineEnd};
    p = lineEnd < end ? lineEnd + 1 : end;
    // The census splits on ' ' and '\t' (and '\r' between face indices), OpenMesh on
    // any space: a line with another separator, or a NUL (the end of a line for the
    // census's parsing, not for OpenMesh), is not plain.
    for (const char* q = c.p; q < c.end; ++q)
      if (*q == '\0' || *q == '\v' || *q == '\f') return false;
    while (c.p < c.end && (*c.p == ' ' || *c.p == '\t')) ++c.p;
    if (c.p < c.end && *c.p == '\r' && c.p + 1 < c.end) return false;  // the census would not trim it
    const auto keyword = c.token();
    if (keyword.first == keyword.second || *keyword.first == '#') continue;
    const bool vertexOrFace = keywordIs(keyword, "v") || keywordIs(keyword, "f");
    // The census takes "v" and "f" only when a blank or a tab follows.
    if (vertexOrFace && (c.p == c.end || (*c.p != ' ' && *c.p != '\t'))) return false;
    if (keywordIs(keyword, "v")) {
      std::array<double, 3> position;
      if (!parseNumbers(c, position)) return false;
      soup.positions.push_back(position);
    } else if (keywordIs(keyword, "vt")) {
      // OpenMesh fails the whole read on a texture coordinate it cannot parse; two
      // plain numbers it reads (and, without texture options, drops).
      std::array<double, 2> uv;
      if (!parseNumbers(c, uv)) return false;
    } else if (keywordIs(keyword, "f")) {
      if (!parseFace(c, face)) return false;
      soup.faces.push_back(face);
    } else if (!keywordIs(keyword, "vn") && !keywordIs(keyword, "g") && !keywordIs(keyword, "o") &&
               !keywordIs(keyword, "s")) {
      return false;
    }
  }
  return !soup.faces.empty();
}

}  // namespace quadcage
