#include "bake/TextureAtlas.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "io/AtomicFile.h"

namespace quadcage {

namespace {
constexpr int kMaxAtlas = 8192;  // 8192^2 x 5 float maps: 1.3 GB
constexpr int kDefaultSize = 2048;

int ceilDiv(int a, int b) { return (a + b - 1) / b; }
}  // namespace

std::array<double, 2> TextureAtlas::uv(int face, double s, double t) const {
  const double x = tileX(face) + s * tileSize;
  const double yFromTop = tileY(face) + (1.0 - t) * tileSize;
  return {x / width, 1.0 - yFromTop / height};
}

TextureAtlas layoutAtlas(int faces, const AtlasOptions& options) {
  if (faces <= 0) throw std::invalid_argument("texture atlas: the cage has no faces");
  if (options.size > 0 && options.texelDensity > 0)
    throw std::invalid_argument("texture atlas: give either a size or a texel density, not both");
  if (options.size < 0 || options.texelDensity < 0 || options.gutter < 0)
    throw std::invalid_argument("texture atlas: size, texel density and gutter must not be negative");
  TextureAtlas a;
  a.faces = faces;
  a.gutter = options.gutter;
  if (options.texelDensity > 0) {
    a.tileSize = options.texelDensity;
    a.columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(faces))));
    a.rows = ceilDiv(faces, a.columns);
    const long width = static_cast<long>(a.columns) * a.pitch(), height = static_cast<long>(a.rows) * a.pitch();
    if (width > kMaxAtlas || height > kMaxAtlas)
      throw std::invalid_argument("texture atlas: texel density " + std::to_string(options.texelDensity) + " for " +
                                  std::to_string(faces) + " faces needs " + std::to_string(width) + " x " +
                                  std::to_string(height) + " texels (at most " + std::to_string(kMaxAtlas) + ")");
    a.width = static_cast<int>(width);
    a.height = static_cast<int>(height);
    return a;
  }
  const int size = options.size > 0 ? options.size : kDefaultSize;
  if (size > kMaxAtlas)
    throw std::invalid_argument("texture atlas: size " + std::to_string(size) + " exceeds " + std::to_string(kMaxAtlas));
  // The largest tile whose rows fit: pitch p gives floor(size / p) columns.
  for (int tile = size - 2 * a.gutter; tile >= 1; --tile) {
    const int pitch = tile + 2 * a.gutter;
    const int columns = size / pitch;
    if (columns < 1) continue;
    const long rows = ceilDiv(faces, columns);
    if (rows * pitch > size) continue;
    a.tileSize = tile;
    a.columns = columns;
    a.rows = static_cast<int>(rows);
    a.width = a.height = size;
    return a;
  }
  throw std::invalid_argument("texture atlas: " + std::to_string(faces) + " tiles with a gutter of " +
                              std::to_string(a.gutter) + " texels do not fit in " + std::to_string(size) + " x " +
                              std::to_string(size) + " texels");
}

std::string cageObjText(const PolyMesh& cage, const TextureAtlas& atlas, const std::string& materialFile,
                        const std::string& materialName) {
  if (static_cast<int>(cage.n_faces()) != atlas.faces)
    throw std::invalid_argument("cage OBJ: the atlas was laid out for " + std::to_string(atlas.faces) +
                                " faces, the cage has " + std::to_string(cage.n_faces()));
  std::string out = "# quadcage bake: cage with one texture tile per face\n";
  char line[128];
  if (!materialFile.empty()) out += "mtllib " + materialFile + "\n";
  for (auto v : cage.vertices()) {
    const Vec3& p = cage.point(v);
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    out += line;
  }
  for (auto f : cage.faces()) {
    const int n = static_cast<int>(f.valence());
    for (int k = 0; k < n; ++k) {
      std::array<double, 2> st;
      if (n == 4) {
        static const double corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
        st = {corner[k][0], corner[k][1]};
      } else {
        const double angle = -0.75 * M_PI + 2 * M_PI * k / n;
        st = {0.5 + 0.5 * std::cos(angle), 0.5 + 0.5 * std::sin(angle)};
      }
      auto uv = atlas.uv(f.idx(), st[0], st[1]);
      std::snprintf(line, sizeof line, "vt %.9g %.9g\n", uv[0], uv[1]);
      out += line;
    }
  }
  if (!materialName.empty()) out += "usemtl " + materialName + "\n";
  long corner = 1;
  for (auto f : cage.faces()) {
    out += "f";
    for (auto v : f.vertices()) {
      std::snprintf(line, sizeof line, " %d/%ld", v.idx() + 1, corner++);
      out += line;
    }
    out += "\n";
  }
  return out;
}

void writeCageObj(const std::string& path, const PolyMesh& cage, const TextureAtlas& atlas,
                  const std::string& materialFile, const std::string& materialName) {
  writeTextFileAtomically(path, cageObjText(cage, atlas, materialFile, materialName));
}

}  // namespace quadcage
