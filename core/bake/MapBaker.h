#pragma once
// Baking diagnostic maps onto a cage's texture atlas (see TextureAtlas.h). Per texel
// of a quad's tile at (s, t): the point of the quad by bilinear interpolation of its
// corners, its closest point on the input triangle mesh, hence an input triangle, and
// from that triangle:
//   - the map's Jacobian J (corner uvs against the triangle's own 2D frame), taken
//     relative to the grid scale (J / scale, so an isometry at the target edge length
//     has singular values 1): symmetric Dirichlet energy s1^2 + s2^2 + s1^-2 + s2^-2
//     (4 at an isometry), conformal distortion s1 / s2 and area distortion s1 s2;
//     NaN on a triangle without uv area;
//   - the flip mask: 1 where det J <= 0 or the triangle is degenerate, else 0;
// and, separately, the deviation: the signed distance from the cage's Catmull-Clark
// limit surface at (face, s, t) to the input surface (positive on the side the input
// triangle's normal points to; angle-weighted pseudo-normals on edges and vertices),
// relative to the input's bounding-box diagonal.
// Tiles are baked in parallel (OpenMP, one tile per task, queries hinted in texel
// order within a tile): the same numbers with any number of threads. Gutters are then
// filled by dilation (mean of the filled 8-neighbours, `gutter` rounds).
#include <cstdint>
#include <string>
#include <vector>

#include "bake/TextureAtlas.h"
#include "mesh/MeshTypes.h"
#include "param/IntegerGridMap.h"

namespace quadcage {

enum BakeMapKind : unsigned {
  kBakeDistortion = 1u << 0,
  kBakeFlip = 1u << 1,
  kBakeDeviation = 1u << 2,
  kBakeAll = kBakeDistortion | kBakeFlip | kBakeDeviation,
};

// "distortion,flip,deviation" (any subset, any order) -> bits. Throws
// std::invalid_argument naming an unknown map.
unsigned parseBakeMaps(const std::string& list);

struct BakeOptions {
  unsigned maps = kBakeAll;
  AtlasOptions atlas;
  int threads = 0;  // 0: all cores (omp_get_max_threads)
};

struct BakedChannel {
  std::string name;    // dirichlet, conformal, area, flip, deviation
  std::string group;   // the file it goes to: distortion, flip, deviation
  std::vector<float> values;  // width * height, rows from the top
};

struct BakeResult {
  TextureAtlas atlas;
  std::vector<BakedChannel> channels;
  // Per texel: 1 baked, 2 gutter filled by dilation, 0 outside every tile.
  std::vector<uint8_t> coverage;
  int bakedFaces = 0;
  int skippedFaces = 0;  // faces that are not quads: no bilinear patch, tile left empty
  int facesWithoutLimit = 0;  // quads OpenSubdiv had no limit patch for: deviation NaN
  long bakedTexels = 0, flipTexels = 0;
  double bboxDiagonal = 0;
  int threads = 0;
  double secondsSetup = 0, secondsBake = 0, secondsDilate = 0;

  const BakedChannel* channel(const std::string& name) const;
  size_t texel(int x, int y) const { return static_cast<size_t>(y) * static_cast<size_t>(atlas.width) + static_cast<size_t>(x); }
};

// `map` is a map of `input` (one uv per halfedge); `cage` is the quad mesh it gave.
// Throws std::invalid_argument on inconsistent input (map size, empty cage, an input
// without area) and std::runtime_error if the limit surface cannot be evaluated.
BakeResult bakeMaps(const TriMesh& input, const IntegerGridMap& map, const PolyMesh& cage, const BakeOptions& options = {});

// Per input face, what the distortion and flip maps show (also used by the tests).
struct TriangleDistortion {
  double dirichlet = 0, conformal = 0, area = 0;  // NaN when the triangle has no uv area
  bool flipped = false;                           // det J <= 0 or degenerate
};
TriangleDistortion triangleDistortion(const TriMesh& input, const IntegerGridMap& map, OpenMesh::FaceHandle f);

}  // namespace quadcage
