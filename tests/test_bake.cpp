// Baked diagnostic maps (core/bake, quadcage bake): the atlas layout and the cage OBJ's
// UVs, known Jacobians read back from the EXR through OpenImageIO, the flip mask on a
// single flipped triangle, the deviation on a flat square and a moved copy, gutters,
// determinism across thread counts, and the CLI end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "bake/BakeOutput.h"
#include "bake/ImageFiles.h"
#include "bake/MapBaker.h"
#include "bake/TextureAtlas.h"
#include "session/Pipeline.h"
#include "session/QuadExtractionStage.h"
#include "subdiv/Subdivision.h"

using namespace quadcage;
using namespace quadcage::test;
namespace fs = std::filesystem;

namespace {

// uv = (a x, b y) on every corner of a grid patch, with the given grid scale.
IntegerGridMap linearMap(const TriMesh& mesh, double a, double b, double scale) {
  IntegerGridMap map;
  map.scale = scale;
  map.cornerUv.assign(mesh.n_halfedges(), Uv{0, 0});
  for (auto h : mesh.halfedges()) {
    if (h.is_boundary()) continue;
    const Vec3& p = mesh.point(h.to());
    map.cornerUv[h.idx()] = {a * p[0], b * p[1]};
  }
  return map;
}

PolyMesh extractCage(const TriMesh& mesh, const IntegerGridMap& map) {
  QuadExtractionStage stage = runQuadExtraction(mesh, map);
  return std::move(stage.quads);
}

std::array<Vec3, 4> corners(const PolyMesh& cage, int face) {
  std::array<Vec3, 4> p;
  int k = 0;
  for (auto v : OpenMesh::make_smart(cage.face_handle(static_cast<unsigned>(face)), cage).vertices()) p[k++] = cage.point(v);
  return p;
}

Vec3 bilinear(const std::array<Vec3, 4>& p, double s, double t) {
  return (1 - s) * (1 - t) * p[0] + s * (1 - t) * p[1] + s * t * p[2] + (1 - s) * t * p[3];
}

// Calls f(face, x, y, s, t) for every texel of every tile.
template <class F>
void forEachTileTexel(const TextureAtlas& a, F f) {
  for (int face = 0; face < a.faces; ++face)
    for (int r = 0; r < a.tileSize; ++r)
      for (int i = 0; i < a.tileSize; ++i) {
        auto st = a.texelParameter(i, r);
        f(face, a.tileX(face) + i, a.tileY(face) + r, st[0], st[1]);
      }
}

std::string quote(const std::string& s) { return "'" + s + "'"; }
int bakeCli(const std::string& args, std::string* output = nullptr) {
  return runCommand(quote(cliPath()) + " bake " + args + " 2>&1", output);
}

struct ObjUvs {
  std::vector<std::array<double, 2>> vt;
  std::vector<std::vector<int>> faceVt;  // 0-based
};
ObjUvs readObjUvs(const std::string& path) {
  ObjUvs o;
  std::istringstream in(readFile(path));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string tag;
    l >> tag;
    if (tag == "vt") {
      double u, v;
      l >> u >> v;
      o.vt.push_back({u, v});
    } else if (tag == "f") {
      std::vector<int> ids;
      std::string corner;
      while (l >> corner) ids.push_back(std::stoi(corner.substr(corner.find('/') + 1)) - 1);
      o.faceVt.push_back(ids);
    }
  }
  return o;
}

}  // namespace

TEST(BakeAtlas, TilesFitTheSizeAndDoNotOverlap) {
  for (int faces : {1, 7, 32, 300, 2000, 10000}) {
    TextureAtlas a = layoutAtlas(faces, {2048, 0, 2});
    EXPECT_EQ(a.width, 2048);
    EXPECT_EQ(a.height, 2048);
    EXPECT_GE(a.tileSize, 1);
    EXPECT_LE(a.columns * a.pitch(), 2048);
    EXPECT_LE(a.rows * a.pitch(), 2048);
    EXPECT_GE(a.columns * a.rows, faces);
    // The largest tile: one more texel would not fit.
    TextureAtlas bigger = a;
    bigger.tileSize += 1;
    int columns = 2048 / bigger.pitch();
    EXPECT_TRUE(columns == 0 || (faces + columns - 1) / columns * bigger.pitch() > 2048) << faces;
    for (int f = 1; f < faces; ++f) {  // consecutive tiles: a gutter of 2 * 2 texels between
      if (f % a.columns == 0) EXPECT_EQ(a.tileY(f), a.tileY(f - 1) + a.pitch());
      else EXPECT_EQ(a.tileX(f), a.tileX(f - 1) + a.tileSize + 4);
    }
    EXPECT_LE(a.tileX(faces - 1) + a.tileSize + a.gutter, a.width);
    EXPECT_LE(a.tileY(faces - 1) + a.tileSize + a.gutter, a.height);
  }
  TextureAtlas d = layoutAtlas(10, {0, 16, 3});
  EXPECT_EQ(d.tileSize, 16);
  EXPECT_EQ(d.columns, 4);
  EXPECT_EQ(d.rows, 3);
  EXPECT_EQ(d.width, 4 * 22);
  EXPECT_EQ(d.height, 3 * 22);
  EXPECT_THROW(layoutAtlas(100000, {64, 0, 2}), std::invalid_argument);
  EXPECT_THROW(layoutAtlas(10, {64, 8, 2}), std::invalid_argument);
  EXPECT_THROW(layoutAtlas(0, {}), std::invalid_argument);
  EXPECT_EQ(parseBakeMaps("flip"), unsigned(kBakeFlip));
  EXPECT_EQ(parseBakeMaps("deviation,distortion"), unsigned(kBakeDeviation | kBakeDistortion));
  EXPECT_THROW(parseBakeMaps("distortion,bogus"), std::invalid_argument);
}

// The synthetic case: a flat triangulated square mapped with u scaled by 2
// (uv = scale (2x, y)): J / scale = diag(2, 1) on every triangle.
TEST(Bake, KnownJacobianReadBackFromTheExr) {
  TriMesh mesh = makeGridPatch(8);
  IntegerGridMap map = linearMap(mesh, 8, 4, 4);
  PolyMesh cage = extractCage(mesh, map);
  ASSERT_EQ(cage.n_faces(), 32u);
  BakeOptions options;
  options.atlas = {0, 12, 2};
  BakeResult r = bakeMaps(mesh, map, cage, options);
  EXPECT_EQ(r.bakedFaces, 32);
  EXPECT_EQ(r.flipTexels, 0);
  std::string dir = scratchDir("BakeKnownJacobian") + "/maps";
  nlohmann::json manifest = writeBakeFolder(dir, cage, r);
  for (const char* f : {"cage.obj", "cage.mtl", "distortion.exr", "flip.exr", "deviation.exr", "distortion_conformal.png",
                        "distortion_area.png", "distortion_dirichlet.png", "flip.png", "deviation.png", "maps.json"})
    EXPECT_TRUE(fileExists(dir + "/" + f)) << f;

  FloatImage exr = readImage(dir + "/distortion.exr");
  ASSERT_EQ(exr.width, r.atlas.width);
  ASSERT_EQ(exr.height, r.atlas.height);
  const int conformal = exr.channelIndex("conformal"), area = exr.channelIndex("area"),
            dirichlet = exr.channelIndex("dirichlet");
  ASSERT_GE(conformal, 0);
  ASSERT_GE(area, 0);
  ASSERT_GE(dirichlet, 0);
  int sampled = 0;
  forEachTileTexel(r.atlas, [&](int, int x, int y, double, double) {
    if ((x + 3 * y) % 7) return;  // a sample of the texels
    ++sampled;
    EXPECT_NEAR(exr.at(x, y, conformal), 2.0, 1e-6);
    EXPECT_NEAR(exr.at(x, y, area), 2.0, 1e-6);
    EXPECT_NEAR(exr.at(x, y, dirichlet), 4 + 1 + 0.25 + 1, 1e-6);
  });
  EXPECT_GT(sampled, 500);
  FloatImage flip = readImage(dir + "/flip.exr");
  ASSERT_EQ(flip.channels, std::vector<std::string>{"flip"});
  for (float v : flip.pixels) ASSERT_EQ(v, 0.0f);
  FloatImage png = readImage(dir + "/distortion_conformal.png");
  EXPECT_EQ(png.width, r.atlas.width);
  EXPECT_EQ(png.channels.size(), 3u);
  // The legend: the constant value 2 sits in the range written next to the PNG.
  nlohmann::json j = nlohmann::json::parse(readFile(dir + "/maps.json"));
  bool found = false;
  for (const auto& m : j["maps"])
    if (m["name"] == "conformal") {
      found = true;
      EXPECT_EQ(m["png"], "distortion_conformal.png");
      EXPECT_EQ(m["colormap"], "viridis");
      EXPECT_NEAR(m["min"].get<double>(), 2.0, 1e-6);
      EXPECT_NEAR(m["max"].get<double>(), 2.0, 1e-6);
      EXPECT_LE(m["range"][0].get<double>(), 2.0);
      EXPECT_GE(m["range"][1].get<double>(), 2.0);
    }
  EXPECT_TRUE(found);
}

TEST(Bake, FlipMaskIsSetExactlyInsideTheFlippedTriangle) {
  TriMesh mesh = makeGridPatch(8);
  IntegerGridMap good = linearMap(mesh, 4, 4, 4);
  PolyMesh cage = extractCage(mesh, good);
  ASSERT_EQ(cage.n_faces(), 16u);
  // Mirror one interior triangle's chart: det J < 0 there and nowhere else.
  IntegerGridMap flipped = good;
  OpenMesh::FaceHandle target;
  for (auto f : mesh.faces()) {
    Vec3 c = mesh.calc_face_centroid(f);
    if (std::fabs(c[0] - 0.4) < 0.07 && std::fabs(c[1] - 0.6) < 0.07) target = f;
  }
  ASSERT_TRUE(target.is_valid());
  double uc = 0;
  for (auto h : OpenMesh::make_smart(target, mesh).halfedges()) uc += flipped.cornerUv[h.idx()][0] / 3;
  for (auto h : OpenMesh::make_smart(target, mesh).halfedges())
    flipped.cornerUv[h.idx()][0] = 2 * uc - flipped.cornerUv[h.idx()][0];
  EXPECT_TRUE(triangleDistortion(mesh, flipped, target).flipped);

  BakeOptions options;
  options.maps = kBakeFlip | kBakeDistortion;
  options.atlas = {0, 16, 2};
  BakeResult r = bakeMaps(mesh, flipped, cage, options);
  const BakedChannel* flip = r.channel("flip");
  ASSERT_NE(flip, nullptr);
  std::array<Vec3, 3> tri;
  int k = 0;
  for (auto v : OpenMesh::make_smart(target, mesh).vertices()) tri[k++] = mesh.point(v);
  auto barycentric = [&](const Vec3& p) {
    auto area = [](const Vec3& a, const Vec3& b, const Vec3& c) {
      return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    };
    double total = area(tri[0], tri[1], tri[2]);
    return std::array<double, 3>{area(p, tri[1], tri[2]) / total, area(tri[0], p, tri[2]) / total,
                                 area(tri[0], tri[1], p) / total};
  };
  long inside = 0, outside = 0, onEdge = 0;
  forEachTileTexel(r.atlas, [&](int face, int x, int y, double s, double t) {
    Vec3 p = bilinear(corners(cage, face), s, t);
    auto l = barycentric(p);
    double m = std::min({l[0], l[1], l[2]});
    float v = flip->values[r.texel(x, y)];
    if (m > 1e-9) {
      ++inside;
      EXPECT_EQ(v, 1.0f) << "texel at " << p;
    } else if (m < -1e-9) {
      ++outside;
      EXPECT_EQ(v, 0.0f) << "texel at " << p;
    } else {
      ++onEdge;
    }
  });
  // The triangle covers 1/128 of the square, 16 x 16 tiles: about 32 texels.
  EXPECT_GT(inside, 20);
  EXPECT_GT(outside, 3000);
  EXPECT_GE(r.flipTexels, inside);
  EXPECT_LE(r.flipTexels, inside + onEdge);
}

TEST(Bake, DeviationIsZeroOnAFlatSquareAndTheOffsetOfAMovedCage) {
  TriMesh mesh = makeGridPatch(8);
  IntegerGridMap map = linearMap(mesh, 4, 4, 4);
  PolyMesh cage = extractCage(mesh, map);
  BakeOptions options;
  options.maps = kBakeDeviation;
  options.atlas = {0, 10, 2};
  BakeResult r = bakeMaps(mesh, map, cage, options);
  EXPECT_EQ(r.channels.size(), 1u);
  const BakedChannel* d = r.channel("deviation");
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(r.bboxDiagonal, std::sqrt(2.0), 1e-12);
  forEachTileTexel(r.atlas, [&](int, int x, int y, double, double) { ASSERT_NEAR(d->values[r.texel(x, y)], 0.0, 1e-12); });
  // Moved along the normal (+z, the grid's orientation) and against it: the limit
  // surface of a flat cage is the same plane, moved.
  for (double offset : {0.01, -0.02}) {
    PolyMesh moved = cage;
    for (auto v : moved.vertices()) moved.point(v) += Vec3(0, 0, offset);
    BakeResult m = bakeMaps(mesh, map, moved, options);
    const BakedChannel* md = m.channel("deviation");
    forEachTileTexel(m.atlas, [&](int, int x, int y, double, double) {
      ASSERT_NEAR(md->values[m.texel(x, y)], offset / std::sqrt(2.0), 1e-8);
    });
  }
}

TEST(Bake, GuttersAreFilledAndNothingElse) {
  TriMesh mesh = makeGridPatch(8);
  IntegerGridMap map = linearMap(mesh, 8, 4, 4);
  PolyMesh cage = extractCage(mesh, map);
  BakeOptions options;
  options.atlas = {200, 0, 3};  // 32 tiles of (200 / 6 columns...) with a gutter of 3
  BakeResult r = bakeMaps(mesh, map, cage, options);
  const TextureAtlas& a = r.atlas;
  EXPECT_EQ(a.gutter, 3);
  const BakedChannel* conformal = r.channel("conformal");
  std::vector<char> inCell(static_cast<size_t>(a.width) * a.height, 0);
  for (int f = 0; f < a.faces; ++f)
    for (int y = a.tileY(f) - a.gutter; y < a.tileY(f) + a.tileSize + a.gutter; ++y)
      for (int x = a.tileX(f) - a.gutter; x < a.tileX(f) + a.tileSize + a.gutter; ++x) {
        ASSERT_EQ(inCell[r.texel(x, y)], 0) << "cells overlap at " << x << "," << y;
        inCell[r.texel(x, y)] = 1;
        const bool tile = x >= a.tileX(f) && x < a.tileX(f) + a.tileSize && y >= a.tileY(f) && y < a.tileY(f) + a.tileSize;
        EXPECT_EQ(r.coverage[r.texel(x, y)], tile ? 1 : 2);
        EXPECT_EQ(conformal->values[r.texel(x, y)], 2.0f) << x << "," << y;  // dilated: the tile's value
      }
  for (size_t i = 0; i < inCell.size(); ++i) {
    if (!inCell[i]) {
      ASSERT_EQ(r.coverage[i], 0) << i;
    }
  }
}

TEST(Bake, CageObjPutsEveryQuadInItsOwnTile) {
  TriMesh mesh = makeGridPatch(8);
  IntegerGridMap map = linearMap(mesh, 8, 4, 4);
  PolyMesh cage = extractCage(mesh, map);
  TextureAtlas a = layoutAtlas(static_cast<int>(cage.n_faces()), {256, 0, 2});
  std::string path = scratchDir("BakeCageObj") + "/cage.obj";
  writeCageObj(path, cage, a);
  ObjUvs o = readObjUvs(path);
  ASSERT_EQ(o.faceVt.size(), cage.n_faces());
  ASSERT_EQ(o.vt.size(), 4 * cage.n_faces());
  std::vector<std::array<double, 4>> boxes;
  const double texel = 1.0 / 256;
  for (size_t f = 0; f < o.faceVt.size(); ++f) {
    ASSERT_EQ(o.faceVt[f].size(), 4u);
    std::array<double, 4> box{1e9, 1e9, -1e9, -1e9};
    for (int id : o.faceVt[f]) {
      box[0] = std::min(box[0], o.vt[id][0]);
      box[1] = std::min(box[1], o.vt[id][1]);
      box[2] = std::max(box[2], o.vt[id][0]);
      box[3] = std::max(box[3], o.vt[id][1]);
    }
    // A square of tileSize texels inside [0,1]^2 ...
    EXPECT_NEAR(box[2] - box[0], a.tileSize * texel, 1e-7);
    EXPECT_NEAR(box[3] - box[1], a.tileSize * texel, 1e-7);
    EXPECT_GE(box[0], 0);
    EXPECT_GE(box[1], 0);
    EXPECT_LE(box[2], 1);
    EXPECT_LE(box[3], 1);
    // ... with the face's orientation (corners counter-clockwise in uv, like the face in 3D)
    const auto &u0 = o.vt[o.faceVt[f][0]], &u1 = o.vt[o.faceVt[f][1]], &u2 = o.vt[o.faceVt[f][2]];
    EXPECT_GT((u1[0] - u0[0]) * (u2[1] - u0[1]) - (u2[0] - u0[0]) * (u1[1] - u0[1]), 0);
    // ... and at least 2 * gutter texels from every other tile.
    for (const auto& b : boxes) {
      const double gap = std::max({b[0] - box[2], box[0] - b[2], b[1] - box[3], box[1] - b[3]});
      EXPECT_GE(gap, 2 * a.gutter * texel - 1e-7);
    }
    boxes.push_back(box);
  }
}

TEST(Bake, TileParameterIsTheLimitPatchParameterAndBakingIsDeterministic) {
  TriMesh mesh = makeTorus(2.0, 0.7, 36, 16);
  FieldStage field = runFieldStage(mesh, {});
  MiqOptions miq;
  miq.targetFaces = 200;
  MapStage mapStage = runMapStage(mesh, field, miq, false);
  PolyMesh cage = extractCage(mesh, mapStage.miq.map);
  ASSERT_GT(cage.n_faces(), 100u);
  // Corner k of a face sits at the k-th tile corner of the limit patch: the limit point
  // near a parameter corner is nearest that corner's cage vertex.
  LimitEvaluator limit(cage);
  const double st[4][2] = {{0.05, 0.05}, {0.95, 0.05}, {0.95, 0.95}, {0.05, 0.95}};
  for (auto f : cage.faces()) {
    if (f.valence() != 4) continue;
    auto p = corners(cage, f.idx());
    for (int k = 0; k < 4; ++k) {
      Vec3 q = limit.evaluate(f.idx(), st[k][0], st[k][1]).position;
      for (int other = 0; other < 4; ++other) {
        if (other != k) {
          EXPECT_LT((q - p[k]).norm(), (q - p[other]).norm()) << "face " << f.idx() << " corner " << k;
        }
      }
    }
  }
  BakeOptions options;
  options.atlas = {0, 7, 2};
  options.threads = 1;
  BakeResult one = bakeMaps(mesh, mapStage.miq.map, cage, options);
  options.threads = 2;
  BakeResult two = bakeMaps(mesh, mapStage.miq.map, cage, options);
  ASSERT_EQ(one.channels.size(), two.channels.size());
  for (size_t c = 0; c < one.channels.size(); ++c)
    EXPECT_EQ(std::memcmp(one.channels[c].values.data(), two.channels[c].values.data(), one.channels[c].values.size() * 4), 0)
        << one.channels[c].name;
  // The smooth limit of a 200-quad cage stays within a small fraction of the diagonal.
  const BakedChannel* d = one.channel("deviation");
  double maxAbs = 0;
  forEachTileTexel(one.atlas, [&](int, int x, int y, double, double) {
    maxAbs = std::max(maxAbs, std::fabs(static_cast<double>(d->values[one.texel(x, y)])));
  });
  EXPECT_GT(maxAbs, 0);
  EXPECT_LT(maxAbs, 0.02);
}

// Against the cage's own limit surface (sampled by subdivision, projected to the limit
// and triangulated) the deviation is the sampling error: small, and smaller on a finer
// sampling.
TEST(Bake, DeviationAgainstTheCagesOwnLimitSurfaceShrinksWithItsSampling) {
  TriMesh torus = makeTorus(2.0, 0.7, 36, 16);
  FieldStage field = runFieldStage(torus, {});
  MiqOptions miq;
  miq.targetFaces = 150;
  MapStage mapStage = runMapStage(torus, field, miq, false);
  PolyMesh cage = extractCage(torus, mapStage.miq.map);
  ASSERT_GT(cage.n_faces(), 80u);
  double previous = 1e9;
  for (int levels : {2, 4}) {
    SubdivisionOptions so;
    so.levels = levels;
    so.projectToLimit = true;
    PolyMesh limitQuads = subdivide(cage, so).mesh;
    TriMesh limitMesh;
    for (auto v : limitQuads.vertices()) limitMesh.add_vertex(limitQuads.point(v));
    for (auto f : limitQuads.faces()) {
      std::vector<OpenMesh::VertexHandle> c;
      for (auto v : f.vertices()) c.push_back(v);
      limitMesh.add_face(c[0], c[1], c[2]);
      limitMesh.add_face(c[0], c[2], c[3]);
    }
    IntegerGridMap none;  // the deviation does not look at the map
    none.cornerUv.assign(limitMesh.n_halfedges(), Uv{0, 0});
    BakeOptions options;
    options.maps = kBakeDeviation;
    options.atlas = {0, 8, 1};
    BakeResult r = bakeMaps(limitMesh, none, cage, options);
    const BakedChannel* d = r.channel("deviation");
    double maxAbs = 0;
    forEachTileTexel(r.atlas, [&](int, int x, int y, double, double) {
      maxAbs = std::max(maxAbs, std::fabs(static_cast<double>(d->values[r.texel(x, y)])));
    });
    EXPECT_LT(maxAbs, levels == 2 ? 5e-3 : 5e-4) << levels << " levels";
    EXPECT_LT(maxAbs, previous / 4) << "quadratic convergence of the sampling";
    previous = maxAbs;
  }
}

TEST(CliBake, TorusWritesEveryMapAndExitsZero) {
  std::string dir = scratchDir("CliBake") + "/torus_maps", text;
  ASSERT_EQ(bakeCli(quote(samplePath("torus.obj")) + " --faces 300 --size 256 -o " + quote(dir), &text), 0) << text;
  EXPECT_NE(text.find("bake"), std::string::npos) << "per-stage progress on stderr";
  for (const char* f : {"cage.obj", "cage.mtl", "distortion.exr", "flip.exr", "deviation.exr", "distortion_conformal.png",
                        "distortion_area.png", "distortion_dirichlet.png", "flip.png", "deviation.png", "maps.json"})
    EXPECT_TRUE(fileExists(dir + "/" + f)) << f;
  nlohmann::json j = nlohmann::json::parse(readFile(dir + "/maps.json"));
  EXPECT_EQ(j["atlas"]["width"], 256);
  EXPECT_EQ(j["maps"].size(), 5u);
  for (const char* stage : {"load", "field", "map", "extract", "bake", "dilate"}) EXPECT_TRUE(j["seconds"].contains(stage));
  const int faces = j["faces"]["total"];
  EXPECT_NEAR(faces, 300, 60);
  EXPECT_EQ(readObjUvs(dir + "/cage.obj").faceVt.size(), static_cast<size_t>(faces));
  FloatImage deviation = readImage(dir + "/deviation.exr");
  EXPECT_EQ(deviation.width, 256);
  EXPECT_EQ(deviation.channels, std::vector<std::string>{"deviation"});
  FloatImage png = readImage(dir + "/deviation.png");
  EXPECT_EQ(png.width, 256);
  EXPECT_EQ(png.height, 256);
  for (const auto& e : fs::directory_iterator(fs::path(dir).parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "staging left: " << e.path();

  // Only the maps asked for; an existing folder keeps its other files but loses the
  // previous bake's maps.
  writeFile(dir + "/notes.txt", "mine");
  ASSERT_EQ(bakeCli(quote(samplePath("torus.obj")) + " --faces 300 --texel-density 4 --maps flip -q -o " + quote(dir), &text), 0)
      << text;
  EXPECT_EQ(readFile(dir + "/notes.txt"), "mine");
  j = nlohmann::json::parse(readFile(dir + "/maps.json"));
  ASSERT_EQ(j["maps"].size(), 1u);
  EXPECT_EQ(j["maps"][0]["name"], "flip");
  EXPECT_EQ(j["atlas"]["tile"], 4);
  EXPECT_TRUE(fileExists(dir + "/flip.exr"));
  EXPECT_FALSE(fileExists(dir + "/deviation.exr")) << "maps of the previous bake do not fit the new atlas";
  EXPECT_FALSE(fileExists(dir + "/distortion_conformal.png"));
}

TEST(CliBake, BadInputExitsOneAndLeavesNoFolder) {
  std::string root = scratchDir("CliBakeBad"), bad = root + "/bad.obj", out = root + "/maps", text;
  writeFile(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 9\n");
  EXPECT_EQ(bakeCli(quote(bad) + " -o " + quote(out), &text), 1);
  EXPECT_NE(text.find(bad), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(bakeCli(quote(root + "/missing.obj") + " -o " + quote(out), &text), 1);
  EXPECT_NE(text.find("missing.obj"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(bakeCli(quote(samplePath("torus.obj")) + " --maps bogus -o " + quote(out), &text), 2) << text;
  EXPECT_NE(text.find("bogus"), std::string::npos) << text;
  EXPECT_EQ(bakeCli(quote(samplePath("torus.obj")) + " --size 64 --texel-density 4 -o " + quote(out), &text), 2) << text;
  EXPECT_EQ(bakeCli(quote(samplePath("torus.obj")) + " -o " + quote(root + "/no/such/folder"), &text), 2) << text;
  EXPECT_EQ(bakeCli(quote(samplePath("torus.obj")) + " -o " + quote(bad), &text), 2) << "-o names a file";
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(root))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << "staging left: " << e.path();
}
