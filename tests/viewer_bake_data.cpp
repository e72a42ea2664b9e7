// The viewer's view of a bake folder (viewer/BakeData.cpp) without a window: the cage
// from cage.obj with the file's own atlas UVs, every map of maps.json with its PNG,
// colour map and range, the textures, the legend colours, and clear errors.
// BakeData.cpp needs only core, so it is compiled into this test directly.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "../viewer/BakeData.cpp"  // NOLINT(bugprone-suspicious-include)
#include "TestPaths.h"
#include "bake/ColorMap.h"
#include "mesh/MeshIO.h"

namespace {

using namespace quadcage::test;
using quadcage::viewer::BakeView;
using quadcage::viewer::legendColours;
using quadcage::viewer::loadBakeView;
using quadcage::viewer::loadMapTexture;

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// One torus bake per test binary run (the CLI, as a user makes it).
const std::string& torusBake() {
  static const std::string dir = [] {
    const std::string d = scratchDir("ViewerBakeData") + "/torus_bake";
    std::string log;
    const int rc = runCommand(quoted(cliPath()) + " bake " + quoted(samplePath("torus.obj")) +
                                  " --faces 300 --size 256 -q -o " + quoted(d) + " 2>&1",
                              &log);
    if (rc != 0) ADD_FAILURE() << log;
    return d;
  }();
  return dir;
}

}  // namespace

TEST(ViewerBakeData, TorusBakeHasItsCageWithTileUvsAndEveryMap) {
  const BakeView view = loadBakeView(torusBake());
  const nlohmann::json j = nlohmann::json::parse(readFile(torusBake() + "/maps.json"));
  const int faces = j["faces"]["total"], tile = j["atlas"]["tile"], columns = j["atlas"]["columns"],
            gutter = j["atlas"]["gutter"];
  EXPECT_EQ(view.atlasWidth, 256);
  EXPECT_EQ(view.atlasHeight, 256);
  EXPECT_EQ(view.draw.faces, faces);
  EXPECT_EQ(view.mapNames(), "dirichlet, conformal, area, flip, deviation");
  ASSERT_EQ(view.maps.size(), j["maps"].size());
  for (size_t i = 0; i < view.maps.size(); ++i) {
    EXPECT_EQ(view.maps[i].colormap, j["maps"][i]["colormap"]);
    EXPECT_DOUBLE_EQ(view.maps[i].lo, j["maps"][i]["range"][0].get<double>());
    EXPECT_DOUBLE_EQ(view.maps[i].hi, j["maps"][i]["range"][1].get<double>());
    EXPECT_TRUE(std::filesystem::exists(view.maps[i].pngPath)) << view.maps[i].pngPath;
  }
  EXPECT_EQ(view.findMap("flip"), 3);
  EXPECT_EQ(view.findMap("bogus"), -1);

  // All quads: two fan triangles each; every corner's uv inside its face's tile.
  ASSERT_EQ(view.draw.cornerCount(), static_cast<size_t>(faces) * 6);
  ASSERT_EQ(view.draw.uvs.size(), view.draw.cornerCount() * 2);
  const int pitch = tile + 2 * gutter;
  for (int f = 0; f < faces; ++f) {
    const double x0 = ((f % columns) * pitch + gutter) / 256.0, x1 = x0 + tile / 256.0;
    const double y0 = ((f / columns) * pitch + gutter) / 256.0, y1 = y0 + tile / 256.0;  // from the top
    for (int k = 0; k < 6; ++k) {
      const double u = view.draw.uvs[static_cast<size_t>(f * 6 + k) * 2], v = view.draw.uvs[static_cast<size_t>(f * 6 + k) * 2 + 1];
      EXPECT_GE(u, x0 - 1e-6);
      EXPECT_LE(u, x1 + 1e-6);
      EXPECT_GE(1 - v, y0 - 1e-6);
      EXPECT_LE(1 - v, y1 + 1e-6);
    }
    const float* n = &view.draw.normals[static_cast<size_t>(f * 6) * 3];
    EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0f, 1e-4f);
  }
  // The same cage as core reads it.
  const quadcage::PolyMeshLoad cage = quadcage::loadPolyMesh(torusBake() + "/cage.obj");
  EXPECT_EQ(static_cast<int>(cage.mesh.n_faces()), faces);
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = -lo;
  for (auto v : cage.mesh.vertices()) {
    const auto& p = cage.mesh.point(v);
    lo = lo.cwiseMin(Eigen::Vector3f(float(p[0]), float(p[1]), float(p[2])));
    hi = hi.cwiseMax(Eigen::Vector3f(float(p[0]), float(p[1]), float(p[2])));
  }
  EXPECT_LT((lo - view.draw.boxMin).norm(), 1e-4f);
  EXPECT_LT((hi - view.draw.boxMax).norm(), 1e-4f);
}

TEST(ViewerBakeData, TexturesAndLegendColoursAreTheBakesOwn) {
  const BakeView view = loadBakeView(torusBake());
  const auto conformal = loadMapTexture(view.maps[static_cast<size_t>(view.findMap("conformal"))]);
  ASSERT_EQ(conformal.width, 256);
  ASSERT_EQ(conformal.height, 256);
  ASSERT_EQ(conformal.rgb.size(), 256u * 256u * 3u);
  // A texel outside every tile (and its gutter) is black, as maps.json documents.
  const nlohmann::json j = nlohmann::json::parse(readFile(torusBake() + "/maps.json"));
  const int pitch = j["atlas"]["tile"].get<int>() + 2 * j["atlas"]["gutter"].get<int>(), columns = j["atlas"]["columns"],
            rows = j["atlas"]["rows"], faces = j["faces"]["total"];
  int outside = -1;
  for (int i = 256 * 256 - 1; i >= 0 && outside < 0; --i) {
    const int x = i % 256, y = i / 256;
    if (x >= columns * pitch || y >= rows * pitch || (y / pitch) * columns + x / pitch >= faces) outside = i;
  }
  ASSERT_GE(outside, 0) << "the atlas has no free texel";
  const size_t o = static_cast<size_t>(outside) * 3;
  EXPECT_EQ(conformal.rgb[o] + conformal.rgb[o + 1] + conformal.rgb[o + 2], 0);
  // Inside tile 0: a viridis colour, not black.
  const size_t inside = (static_cast<size_t>(pitch / 2) * 256 + static_cast<size_t>(pitch / 2)) * 3;
  EXPECT_GT(conformal.rgb[inside] + conformal.rgb[inside + 1] + conformal.rgb[inside + 2], 60);
  const auto legend = legendColours("viridis", 64);
  ASSERT_EQ(legend.size(), 64u);
  EXPECT_EQ(legend.front(), quadcage::colorOf(quadcage::ColorMap::Viridis, 0.0));
  EXPECT_EQ(legend.back(), quadcage::colorOf(quadcage::ColorMap::Viridis, 1.0));
  EXPECT_EQ(legendColours("mask", 2).back(), quadcage::colorOf(quadcage::ColorMap::Mask, 1.0));
  EXPECT_NE(quadcage::viewer::legendSummary(view.maps[1]).find("conformal: viridis"), std::string::npos);
}

TEST(ViewerBakeData, MissingFolderOrCageWithoutUvsIsAClearError) {
  const std::string dir = scratchDir("ViewerBakeDataBad");
  try {
    loadBakeView(dir + "/none");
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("maps.json"), std::string::npos) << e.what();
  }
  // A bake folder whose cage.obj lost its uvs.
  const std::string copy = dir + "/copy";
  std::filesystem::copy(torusBake(), copy);
  writeFile(copy + "/cage.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  try {
    loadBakeView(copy);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("texture coordinate"), std::string::npos) << e.what();
  }
}
