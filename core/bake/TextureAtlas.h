#pragma once
// The texture layout of a cage for baked maps: every face gets its own square tile of
// tileSize x tileSize texels, tiles packed in rows (left to right, top to bottom, in
// face order), each surrounded by `gutter` texels that belong to it (2 * gutter between
// neighbouring tiles), filled by dilation after baking. A quad's (s, t) in [0,1]^2 is
// the parameter of OpenSubdiv's limit patch: corner k of the face (in its vertex
// order) sits at (0,0), (1,0), (1,1), (0,1) for k = 0..3; t grows upwards in the image
// (texture v), so the uv of a face keeps the face's orientation.
#include <array>
#include <string>

#include "mesh/MeshTypes.h"

namespace quadcage {

struct AtlasOptions {
  int size = 0;          // atlas width = height in texels; the largest tile that fits
  int texelDensity = 0;  // or: tile edge in texels (texels per grid unit); atlas as small as it takes
  int gutter = 2;        // texels around each tile
};

struct TextureAtlas {
  int width = 0, height = 0;
  int tileSize = 0, gutter = 0;
  int columns = 0, rows = 0;
  int faces = 0;
  int pitch() const { return tileSize + 2 * gutter; }
  // Top-left texel of face f's tile (image rows from the top).
  int tileX(int face) const { return (face % columns) * pitch() + gutter; }
  int tileY(int face) const { return (face / columns) * pitch() + gutter; }
  // Parameter of texel (i, r) of a tile: column i from the left, row r from the top.
  std::array<double, 2> texelParameter(int i, int r) const {
    return {(i + 0.5) / tileSize, (tileSize - r - 0.5) / tileSize};
  }
  // Texture coordinate (OBJ convention: v = 0 at the image bottom) of (s, t) in face f.
  std::array<double, 2> uv(int face, double s, double t) const;
};

// Exactly one of options.size and options.texelDensity may be set (neither: size 2048).
// Throws std::invalid_argument when the tiles cannot fit (or would exceed 8192 texels).
TextureAtlas layoutAtlas(int faces, const AtlasOptions& options);

// OBJ of the cage with one vt per face corner from the atlas (the face's tile corners;
// faces that are not quads get their corners on the circle inscribed in their tile).
// Written atomically. mtllib/usemtl lines when `material` is not empty.
std::string cageObjText(const PolyMesh& cage, const TextureAtlas& atlas, const std::string& materialFile = "",
                        const std::string& materialName = "");
void writeCageObj(const std::string& path, const PolyMesh& cage, const TextureAtlas& atlas,
                  const std::string& materialFile = "", const std::string& materialName = "");

}  // namespace quadcage
