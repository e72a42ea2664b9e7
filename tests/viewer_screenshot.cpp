// End-to-end tests of quadcage-viewer's screenshot mode: the real binary under
// `xvfb-run -a`, its PNG read back with OpenImageIO.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "../viewer/Style.h"
#include "TestPaths.h"

namespace {

using quadcage::test::fileExists;
using quadcage::test::runCommand;
using quadcage::test::samplePath;
using quadcage::test::scratchDir;
using quadcage::test::writeFile;

std::string quoted(const std::string& text) { return "'" + text + "'"; }

int runViewer(const std::string& arguments, std::string* output) {
  return runCommand("xvfb-run -a " + quoted(QUADCAGE_VIEWER_PATH) + " " + arguments, output);
}

bool haveXvfb() { return runCommand("command -v xvfb-run >/dev/null") == 0; }

struct Png {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<uint8_t> pixels;
  std::array<int, 3> at(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * channels;
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
};

Png readPng(const std::string& path) {
  Png png;
  auto in = OIIO::ImageInput::open(path);
  if (!in) return png;
  const OIIO::ImageSpec& spec = in->spec();
  png.width = spec.width;
  png.height = spec.height;
  png.channels = spec.nchannels;
  png.pixels.resize(static_cast<size_t>(png.width) * png.height * png.channels);
  if (!in->read_image(0, 0, 0, png.channels, OIIO::TypeDesc::UINT8, png.pixels.data())) png = Png{};
  in->close();
  return png;
}

bool isBackground(const std::array<int, 3>& rgb) {
  const auto& bg = quadcage::viewer::style::kBackgroundRGB8;
  for (int k = 0; k < 3; ++k)
    if (std::abs(rgb[k] - bg[k]) > 6) return false;
  return true;
}

double meshFraction(const Png& png) {
  size_t mesh = 0;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x) mesh += isBackground(png.at(x, y)) ? 0 : 1;
  return static_cast<double>(mesh) / (static_cast<double>(png.width) * png.height);
}

// The checks every screenshot must pass: requested size, RGB, the mesh in the middle
// and covering a fair part of the image, the background where there is no mesh.
void expectMeshScreenshot(const std::string& path, int width, int height) {
  ASSERT_TRUE(fileExists(path)) << path;
  const Png png = readPng(path);
  ASSERT_EQ(png.width, width);
  ASSERT_EQ(png.height, height);
  ASSERT_GE(png.channels, 3);
  EXPECT_GT(meshFraction(png), 0.05);
  EXPECT_FALSE(isBackground(png.at(width / 2, height / 2))) << "centre pixel is background";
  EXPECT_TRUE(isBackground(png.at(0, 0))) << "corner pixel should be the documented background colour";
}

// A unit cube of six quads (side 1, centred at the origin), outward orientation.
std::string writeQuadCube(const std::string& dir) {
  const std::string path = dir + "/cube.obj";
  writeFile(path,
            "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 0.5 -0.5\n"
            "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv 0.5 0.5 0.5\nv -0.5 0.5 0.5\n"
            "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n");
  return path;
}

class ViewerScreenshot : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
    dir_ = scratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  std::string dir_;
};

TEST_F(ViewerScreenshot, SpotIsDrawnCentredOnTheBackground) {
  const std::string out = dir_ + "/out.png";
  std::string log;
  const int rc = runViewer(quoted(samplePath("spot.obj")) + " --screenshot " + quoted(out) + " --size 320x240", &log);
  ASSERT_EQ(rc, 0) << log;
  expectMeshScreenshot(out, 320, 240);
  // Nothing but the PNG is left in the folder (the temporary was renamed).
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 1u);
}

TEST_F(ViewerScreenshot, QuadCubeSubdividedToTheLimitSurface) {
  const std::string cube = writeQuadCube(dir_);
  const std::string out = dir_ + "/out.png";
  std::string log;
  const int rc = runViewer(quoted(cube) + " --screenshot " + quoted(out) + " --size 320x240 --subdiv 2 --limit", &log);
  ASSERT_EQ(rc, 0) << log;
  expectMeshScreenshot(out, 320, 240);
}

TEST_F(ViewerScreenshot, WireframeOfAQuadMeshDrawsPolygonEdgesNotDiagonals) {
  // Front view of the cube shows exactly one quad. The wireframe must change the
  // pixels along the quad's border but not along either diagonal (a triangulated
  // drawing would show one of them).
  const std::string cube = writeQuadCube(dir_);
  const std::string plain = dir_ + "/plain.png";
  const std::string wire = dir_ + "/wire.png";
  std::string log;
  const std::string common = quoted(cube) + " --size 320x240 --view front --shading flat";
  ASSERT_EQ(runViewer(common + " --screenshot " + quoted(plain), &log), 0) << log;
  ASSERT_EQ(runViewer(common + " --wireframe --screenshot " + quoted(wire), &log), 0) << log;
  const Png a = readPng(plain);
  const Png b = readPng(wire);
  ASSERT_EQ(a.width, 320);
  ASSERT_EQ(b.width, 320);
  ASSERT_EQ(a.height, b.height);

  // The quad's extent on the centre row and column of the plain image.
  const int cx = a.width / 2, cy = a.height / 2;
  int left = cx, right = cx, top = cy, bottom = cy;
  while (left > 0 && !isBackground(a.at(left - 1, cy))) --left;
  while (right + 1 < a.width && !isBackground(a.at(right + 1, cy))) ++right;
  while (top > 0 && !isBackground(a.at(cx, top - 1))) --top;
  while (bottom + 1 < a.height && !isBackground(a.at(cx, bottom + 1))) ++bottom;
  ASSERT_GT(right - left, 40);
  ASSERT_GT(bottom - top, 40);

  auto maxDifference = [&](int x0, int y0, int radius) {
    int worst = 0;
    for (int y = y0 - radius; y <= y0 + radius; ++y)
      for (int x = x0 - radius; x <= x0 + radius; ++x) {
        const auto p = a.at(x, y), q = b.at(x, y);
        for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(p[k] - q[k]));
      }
    return worst;
  };
  // Border: the wireframe darkens the left and right edges of the quad.
  EXPECT_GT(maxDifference(left, cy, 2), 30);
  EXPECT_GT(maxDifference(right, cy, 2), 30);
  // Diagonals: untouched.
  for (double t : {0.25, 0.4, 0.6, 0.75}) {
    const int x = left + static_cast<int>(t * (right - left));
    const int yDown = top + static_cast<int>(t * (bottom - top));
    const int yUp = bottom - static_cast<int>(t * (bottom - top));
    EXPECT_LE(maxDifference(x, yDown, 2), 8) << "a diagonal is drawn at t=" << t;
    EXPECT_LE(maxDifference(x, yUp, 2), 8) << "a diagonal is drawn at t=" << t;
  }
}

// Pixels whose colour is within `tolerance` (per channel) of rgb.
size_t countColour(const Png& png, const std::array<uint8_t, 3>& rgb, int tolerance) {
  size_t n = 0;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x) {
      const auto p = png.at(x, y);
      bool near = true;
      for (int k = 0; k < 3; ++k) near = near && std::abs(p[k] - rgb[k]) <= tolerance;
      n += near ? 1 : 0;
    }
  return n;
}

size_t countDifferent(const Png& a, const Png& b, int threshold) {
  size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const auto p = a.at(x, y), q = b.at(x, y);
      int worst = 0;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(p[k] - q[k]));
      n += worst > threshold ? 1 : 0;
    }
  return n;
}

TEST_F(ViewerScreenshot, FieldOverlayShowsCrossesCutAndSingularitiesOnSpot) {
  // Spot is a sphere (genus 0): its field's indices sum to 2, so it has at least eight
  // valence-3 singularities, some of them facing the iso camera.
  const std::string plain = dir_ + "/plain.png";
  const std::string field = dir_ + "/field.png";
  std::string log;
  const std::string common = quoted(samplePath("spot.obj")) + " --size 320x240";
  ASSERT_EQ(runViewer(common + " --screenshot " + quoted(plain), &log), 0) << log;
  ASSERT_EQ(runViewer(common + " --field --screenshot " + quoted(field), &log), 0) << log;
  EXPECT_NE(log.find("singularities"), std::string::npos) << log;
  expectMeshScreenshot(field, 320, 240);
  const Png a = readPng(plain);
  const Png b = readPng(field);
  ASSERT_EQ(a.width, 320);
  ASSERT_EQ(b.width, 320);
  ASSERT_EQ(a.height, b.height);

  // The overlay changes a good part of the mesh: crosses, cut lines, discs.
  const double meshPixels = meshFraction(a) * a.width * a.height;
  const size_t changed = countDifferent(a, b, 40);
  EXPECT_GT(static_cast<double>(changed), 0.03 * meshPixels) << changed << " of " << meshPixels << " mesh pixels";
  // ... and nothing outside it but the odd disc on the silhouette.
  EXPECT_TRUE(isBackground(b.at(0, 0)));

  // Valence-3 discs are drawn in their documented colour, which the plain clay
  // rendering never produces.
  const auto& blue = quadcage::viewer::style::kSingularity3RGB8;
  EXPECT_EQ(countColour(a, blue, 24), 0u);
  EXPECT_GE(countColour(b, blue, 24), 6u) << "no valence-3 singularity visible";
  // The cut graph's singularity-cut colour is there too (genus 0: no disk cuts).
  const auto cut = quadcage::viewer::style::kCutSingularity;
  const std::array<uint8_t, 3> cutRGB8 = {static_cast<uint8_t>(cut[0] * 255.0f + 0.5f),
                                          static_cast<uint8_t>(cut[1] * 255.0f + 0.5f),
                                          static_cast<uint8_t>(cut[2] * 255.0f + 0.5f)};
  EXPECT_GE(countColour(b, cutRGB8, 24), 20u) << "no cut line visible";
}

// --cancel-pairs (the field panel's "cancel close pairs"): the preview's summary names
// the cancelled pairs at the map's scale, the singularities before (the plain field's)
// and fewer after.
TEST_F(ViewerScreenshot, FieldWithCancelledPairsOnSpot) {
  const std::string out = dir_ + "/cancel.png";
  std::string plain, cancelled;
  const std::string common = quoted(samplePath("spot.obj")) + " --size 320x240 --field --screenshot " + quoted(out);
  std::string byDefault;
  ASSERT_EQ(runViewer(common, &byDefault), 0) << byDefault;
  EXPECT_NE(byDefault.find("close pairs (< 1.5 h at 2000 quads) cancelled: "), std::string::npos)
      << "on by default, as remesh: " << byDefault;
  ASSERT_EQ(runViewer(common + " --no-cancel-pairs", &plain), 0) << plain;
  ASSERT_EQ(runViewer(common + " --cancel-pairs 3", &cancelled), 0) << cancelled;
  expectMeshScreenshot(out, 320, 240);
  EXPECT_EQ(plain.find("cancelled"), std::string::npos) << plain;
  auto count = [](const std::string& log, const std::string& before) {
    const size_t at = log.find(before);
    return at == std::string::npos ? -1 : std::atoi(log.c_str() + at + before.size());
  };
  const int pairs = count(cancelled, "h at 2000 quads) cancelled: ");
  EXPECT_GT(pairs, 0) << cancelled;
  auto singularitiesOf = [](const std::string& log) {
    const size_t at = log.find(" singularities, index sum");  // "..., energy E, N singularities, index sum"
    if (at == std::string::npos || at == 0) return -1;
    const size_t from = log.rfind(' ', at - 1);
    return std::atoi(log.c_str() + from + 1);
  };
  ASSERT_GT(singularitiesOf(plain), 0) << plain;
  EXPECT_LT(singularitiesOf(cancelled), singularitiesOf(plain)) << cancelled;
  EXPECT_EQ(count(cancelled, "cancelled: " + std::to_string(pairs) + " ("), singularitiesOf(plain)) << "singularities before";
  EXPECT_EQ(runViewer(quoted(samplePath("spot.obj")) + " --cancel-pairs 3 --screenshot " + quoted(out), &plain), 2)
      << "needs --field, --param or --remesh: " << plain;
}

TEST_F(ViewerScreenshot, ComplexFieldWithoutConstraintsAlsoRenders) {
  const std::string out = dir_ + "/out.png";
  std::string log;
  const int rc = runViewer(quoted(samplePath("torus.obj")) + " --field complex --no-features --no-curvature" +
                               " --size 320x240 --screenshot " + quoted(out),
                           &log);
  ASSERT_EQ(rc, 0) << log;
  EXPECT_NE(log.find("complex"), std::string::npos) << log;
  const Png png = readPng(out);  // the torus' hole is in the middle: no expectMeshScreenshot
  ASSERT_EQ(png.width, 320);
  ASSERT_EQ(png.height, 240);
  EXPECT_GT(meshFraction(png), 0.05);
  // Genus 1: the cut graph has disk cuts (two loops), drawn in their own colour.
  const auto disk = quadcage::viewer::style::kCutDisk;
  const std::array<uint8_t, 3> diskRGB8 = {static_cast<uint8_t>(disk[0] * 255.0f + 0.5f),
                                           static_cast<uint8_t>(disk[1] * 255.0f + 0.5f),
                                           static_cast<uint8_t>(disk[2] * 255.0f + 0.5f)};
  EXPECT_GE(countColour(png, diskRGB8, 24), 20u) << "no disk cut visible";
}

TEST_F(ViewerScreenshot, FieldOfAPolygonMeshExitsOne) {
  const std::string cube = writeQuadCube(dir_);
  const std::string out = dir_ + "/out.png";
  std::string log;
  EXPECT_EQ(runViewer(quoted(cube) + " --field --size 320x240 --screenshot " + quoted(out), &log), 1) << log;
  EXPECT_NE(log.find("triangle"), std::string::npos) << log;
  EXPECT_FALSE(fileExists(out));
}

TEST_F(ViewerScreenshot, FieldUsageErrorsExitTwo) {
  const std::string out = dir_ + "/out.png";
  const std::string spot = quoted(samplePath("spot.obj"));
  std::string log;
  EXPECT_EQ(runViewer(spot + " --field bogus --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(spot + " --no-features --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(spot + " --field --subdiv 1 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_FALSE(fileExists(out));
}

// Pixels near rgb whose 3x3 neighbourhood holds at least one more: a line or an area
// of that colour, not a lone anti-aliasing blend on some other edge.
size_t countColourRuns(const Png& png, const std::array<uint8_t, 3>& rgb, int tolerance) {
  auto near = [&](int x, int y) {
    const auto p = png.at(x, y);
    for (int k = 0; k < 3; ++k)
      if (std::abs(p[k] - rgb[k]) > tolerance) return false;
    return true;
  };
  size_t n = 0;
  for (int y = 1; y + 1 < png.height; ++y)
    for (int x = 1; x + 1 < png.width; ++x) {
      if (!near(x, y)) continue;
      int neighbours = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) neighbours += (dx || dy) && near(x + dx, y + dy) ? 1 : 0;
      n += neighbours > 0 ? 1 : 0;
    }
  return n;
}

TEST_F(ViewerScreenshot, ParamDrawsTheIntegerGridWithoutFlipsOnTheTorus) {
  const std::string lines = dir_ + "/lines.png";
  const std::string checker = dir_ + "/checker.png";
  std::string log;
  const std::string common = quoted(samplePath("torus.obj")) + " --param 500 --size 480x360";
  ASSERT_EQ(runViewer(common + " --screenshot " + quoted(lines), &log), 0) << log;
  EXPECT_NE(log.find(" 0 flipped"), std::string::npos) << log;
  EXPECT_NE(log.find("total"), std::string::npos) << log;
  ASSERT_EQ(runViewer(common + " --param-style checker --screenshot " + quoted(checker), &log), 0) << log;
  const Png a = readPng(lines);
  const Png b = readPng(checker);
  ASSERT_EQ(a.width, 480);
  ASSERT_EQ(a.height, 360);
  ASSERT_EQ(b.width, 480);
  EXPECT_GT(meshFraction(a), 0.05);
  EXPECT_TRUE(isBackground(a.at(0, 0)));

  namespace style = quadcage::viewer::style;
  // Grid lines: their centre is exactly the documented colour; about 500 cells on a
  // torus in view give a thousand or more such pixels. The checkerboard alone has none.
  const size_t linePixels = countColour(a, style::kParamLineRGB8, 6);
  EXPECT_GT(linePixels, 600u) << "no integer grid lines visible";
  EXPECT_LT(countColour(b, style::kParamLineRGB8, 6), linePixels / 50) << "checker mode should draw no lines";
  // A flip-free map shows no flipped or degenerate colour (in neither style).
  for (const Png* png : {&a, &b}) {
    EXPECT_EQ(countColourRuns(*png, style::kParamFlippedRGB8, 24), 0u);
    EXPECT_EQ(countColourRuns(*png, style::kParamDegenerateRGB8, 24), 0u);
  }
}

TEST_F(ViewerScreenshot, ParamUsageErrorsExitTwoAndPolygonMeshesExitOne) {
  const std::string out = dir_ + "/out.png";
  const std::string torus = quoted(samplePath("torus.obj"));
  std::string log;
  EXPECT_EQ(runViewer(torus + " --param 0 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --param many --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --param-style lines --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --param --param-style dots --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --param 300 --param-edge-length 0.1 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --param --limit --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_FALSE(fileExists(out));
  const std::string cube = writeQuadCube(dir_);
  EXPECT_EQ(runViewer(quoted(cube) + " --param --size 320x240 --screenshot " + quoted(out), &log), 1) << log;
  EXPECT_NE(log.find("triangle"), std::string::npos) << log;
  EXPECT_FALSE(fileExists(out));
}

// Mesh pixels in the checkerboard's cool tone (kParamCheckerB: blue above red, which
// the warm clay of the plain mesh and the warm tone never are) and in a warm one.
std::pair<size_t, size_t> checkerTones(const Png& png) {
  size_t cool = 0, warm = 0;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x) {
      const auto p = png.at(x, y);
      if (isBackground(p)) continue;
      cool += p[2] - p[0] > 12 ? 1 : 0;
      warm += p[0] - p[2] > 12 ? 1 : 0;
    }
  return {cool, warm};
}

TEST_F(ViewerScreenshot, SmoothMapCheckerboardAfterKIterationsAndAfterTheFinish) {
  namespace style = quadcage::viewer::style;
  const std::string plain = dir_ + "/plain.png";
  const std::string early = dir_ + "/early.png";
  const std::string exact = dir_ + "/exact.png";
  std::string log;
  const std::string spot = quoted(samplePath("spot.obj")) + " --size 480x360";
  ASSERT_EQ(runViewer(spot + " --screenshot " + quoted(plain), &log), 0) << log;
  // The smooth optimizer's iterate on spot after 25 Newton steps: the checkerboard by
  // default, every iterate flip-free.
  ASSERT_EQ(runViewer(spot + " --smooth 1000 --smooth-iterations 25 --screenshot " + quoted(early), &log), 0) << log;
  EXPECT_NE(log.find("after 25 iterations"), std::string::npos) << log;
  EXPECT_NE(log.find(": 0 flipped (max over iterates 0)"), std::string::npos) << log;
  // The whole schedule and the exact finish on the torus at 1000 quads (the sample
  // test's case): no cone, nothing folded.
  ASSERT_EQ(runViewer(quoted(samplePath("torus.obj")) + " --size 480x360 --smooth 1000 --smooth-finish --screenshot " +
                          quoted(exact),
                      &log),
            0)
      << log;
  EXPECT_NE(log.find("schedule done"), std::string::npos) << log;
  EXPECT_NE(log.find("exact finish: 0 cones"), std::string::npos) << log;
  EXPECT_NE(log.find(": 0 flipped"), std::string::npos) << log;
  expectMeshScreenshot(early, 480, 360);
  for (const std::string& path : {early, exact}) {
    const Png png = readPng(path);
    ASSERT_EQ(png.width, 480) << path;
    ASSERT_EQ(png.height, 360) << path;
    EXPECT_TRUE(isBackground(png.at(0, 0))) << path;
    const double mesh = meshFraction(png) * png.width * png.height;
    EXPECT_GT(mesh, 0.05 * png.width * png.height) << path;
    const auto [cool, warm] = checkerTones(png);
    EXPECT_GT(cool, 0.2 * mesh) << path << ": no checkerboard (cool cells)";
    EXPECT_GT(warm, 0.2 * mesh) << path;
    EXPECT_EQ(countColourRuns(png, style::kParamFlippedRGB8, 24), 0u) << path;
    EXPECT_EQ(countColourRuns(png, style::kParamDegenerateRGB8, 24), 0u) << path;
  }
  EXPECT_LT(checkerTones(readPng(plain)).first, 100u) << "the plain mesh has no cool tone";
}

TEST_F(ViewerScreenshot, SmoothUsageErrorsExitTwoAndPolygonMeshesExitOne) {
  const std::string out = dir_ + "/out.png";
  const std::string torus = quoted(samplePath("torus.obj"));
  std::string log;
  EXPECT_EQ(runViewer(torus + " --smooth 0 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --smooth-iterations 5 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --smooth-finish --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --smooth --param --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --smooth --subdiv 1 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_FALSE(fileExists(out));
  const std::string cube = writeQuadCube(dir_);
  EXPECT_EQ(runViewer(quoted(cube) + " --smooth --smooth-iterations 1 --size 320x240 --screenshot " + quoted(out), &log), 1)
      << log;
  EXPECT_NE(log.find("triangle"), std::string::npos) << log;
  EXPECT_FALSE(fileExists(out));
}

TEST_F(ViewerScreenshot, RemeshDrawsTheCageAloneAndOverTheTorus) {
  namespace style = quadcage::viewer::style;
  const std::string plain = dir_ + "/plain.png";
  const std::string alone = dir_ + "/alone.png";
  const std::string over = dir_ + "/over.png";
  const std::string limit = dir_ + "/limit.png";
  const std::string torus = quoted(samplePath("torus.obj")) + " --size 480x360";
  std::string log;
  ASSERT_EQ(runViewer(torus + " --screenshot " + quoted(plain), &log), 0) << log;
  ASSERT_EQ(runViewer(torus + " --remesh 500 --cage alone --screenshot " + quoted(alone), &log), 0) << log;
  // One summary line; a torus needs no singularity: all quads, none irregular.
  EXPECT_NE(log.find("remesh: "), std::string::npos) << log;
  EXPECT_NE(log.find(" faces, 0 non-quads, 0 irregular"), std::string::npos) << log;
  EXPECT_NE(log.find("extraction clean"), std::string::npos) << log;
  ASSERT_EQ(runViewer(torus + " --remesh 500 --screenshot " + quoted(over), &log), 0) << log;  // over: the default
  ASSERT_EQ(runViewer(torus + " --remesh 500 --cage alone --subdiv 2 --limit --screenshot " + quoted(limit), &log), 0)
      << log;
  const Png a = readPng(plain), b = readPng(alone), c = readPng(over), d = readPng(limit);
  for (const Png* png : {&a, &b, &c, &d}) {
    ASSERT_EQ(png->width, 480);
    ASSERT_EQ(png->height, 360);
    EXPECT_GT(meshFraction(*png), 0.05);
    EXPECT_TRUE(isBackground(png->at(0, 0)));
  }
  // Cage edges: lines whose centre is exactly the documented colour. About 500 quads,
  // half of them facing the camera, each edge several pixels long: thousands of pixels.
  // The plain mesh has none; the limit surface alone shows no control edges either.
  EXPECT_EQ(countColourRuns(a, style::kCageEdgeRGB8, 6), 0u);
  const size_t aloneEdges = countColourRuns(b, style::kCageEdgeRGB8, 6);
  EXPECT_GT(aloneEdges, 1000u) << "no cage edges visible (cage alone)";
  EXPECT_GT(countColourRuns(c, style::kCageEdgeRGB8, 6), 1000u) << "no cage edges visible (cage over)";
  EXPECT_LT(countColourRuns(d, style::kCageEdgeRGB8, 6), aloneEdges / 50) << "limit surface alone: no cage edges";
  // A clean extraction has no defect triangles, and a torus no irregular vertex.
  for (const Png* png : {&b, &c, &d}) {
    EXPECT_EQ(countColourRuns(*png, style::kCageDefectRGB8, 24), 0u);
    EXPECT_EQ(countColourRuns(*png, style::kSingularity3RGB8, 24), 0u);
    EXPECT_EQ(countColourRuns(*png, style::kSingularity5RGB8, 24), 0u);
  }
  // The cage alone is shaded flat: it differs from the smooth input somewhere.
  EXPECT_GT(countDifferent(a, b, 40), 1000u);
}

TEST_F(ViewerScreenshot, RemeshOfSpotShowsIrregularVerticesInTheirValenceColours) {
  // Spot is a sphere: its cage needs irregular vertices (valence 3 and 5 where the
  // field has its singularities), some of them facing the iso camera.
  namespace style = quadcage::viewer::style;
  const std::string out = dir_ + "/out.png";
  std::string log;
  ASSERT_EQ(runViewer(quoted(samplePath("spot.obj")) + " --remesh 800 --cage alone --size 480x360 --screenshot " +
                          quoted(out),
                      &log),
            0)
      << log;
  EXPECT_NE(log.find("valence 3: "), std::string::npos) << log;
  expectMeshScreenshot(out, 480, 360);
  EXPECT_GE(countColour(readPng(out), style::kSingularity3RGB8, 24), 6u) << "no valence-3 vertex visible";
}

TEST_F(ViewerScreenshot, RemeshUsageErrorsExitTwoAndPolygonMeshesExitOne) {
  const std::string out = dir_ + "/out.png";
  const std::string torus = quoted(samplePath("torus.obj"));
  std::string log;
  EXPECT_EQ(runViewer(torus + " --remesh 0 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --remesh lots --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --cage alone --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --remesh --cage beside --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --remesh 300 --param-edge-length 0.1 --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_EQ(runViewer(torus + " --param-features --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_FALSE(fileExists(out));
  const std::string cube = writeQuadCube(dir_);
  EXPECT_EQ(runViewer(quoted(cube) + " --remesh --size 320x240 --screenshot " + quoted(out), &log), 1) << log;
  EXPECT_NE(log.find("triangle"), std::string::npos) << log;
  EXPECT_FALSE(fileExists(out));
}

TEST_F(ViewerScreenshot, MissingFileExitsOneAndWritesNoPng) {
  const std::string out = dir_ + "/out.png";
  std::string log;
  const int rc = runViewer(quoted(dir_ + "/no-such-mesh.obj") + " --screenshot " + quoted(out) + " --size 320x240", &log);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_FALSE(fileExists(out));
  EXPECT_NE(log.find("no-such-mesh.obj"), std::string::npos) << log;
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

TEST_F(ViewerScreenshot, BadUsageExitsTwo) {
  const std::string out = dir_ + "/out.png";
  std::string log;
  EXPECT_EQ(runViewer(quoted(samplePath("spot.obj")) + " --screenshot " + quoted(out) + " --size big", &log), 2) << log;
  EXPECT_EQ(runViewer(quoted(samplePath("spot.obj")) + " --screenshot " + quoted(out) + " --subdiv 9", &log), 2) << log;
  EXPECT_EQ(runViewer(quoted(samplePath("spot.obj")) + " --screenshot " + quoted(out) + " --view diagonal", &log), 2)
      << log;
  EXPECT_FALSE(fileExists(out));
}

}  // namespace

// --bake: a folder from `quadcage bake` drawn as its cage textured with one map, the
// colour map's bar in the bottom-right corner; --bake-map switches the map.
TEST_F(ViewerScreenshot, BakedMapsAreDrawnOnTheCageWithTheirLegend) {
  const std::string bake = dir_ + "/torus_bake";
  std::string log;
  ASSERT_EQ(runCommand(quoted(quadcage::test::cliPath()) + " bake " + quoted(samplePath("torus.obj")) +
                           " --faces 300 --size 512 -q -o " + quoted(bake) + " 2>&1",
                       &log),
            0)
      << log;
  const std::string conformal = dir_ + "/conformal.png", flip = dir_ + "/flip.png";
  ASSERT_EQ(runViewer("--bake " + quoted(bake) + " --bake-map conformal --size 480x360 --screenshot " + quoted(conformal), &log), 0)
      << log;
  EXPECT_NE(log.find("map conformal: viridis"), std::string::npos) << "the legend's range on stdout: " << log;
  ASSERT_EQ(runViewer("--bake " + quoted(bake) + " --bake-map flip --size 480x360 --screenshot " + quoted(flip), &log), 0) << log;
  const Png c = readPng(conformal), f = readPng(flip);
  for (const Png* png : {&c, &f}) {
    ASSERT_EQ(png->width, 480);
    ASSERT_EQ(png->height, 360);
    EXPECT_GT(meshFraction(*png), 0.05);
    EXPECT_TRUE(isBackground(png->at(479, 0)));
  }
  // Legend bar (viewer/BakeRenderer.h legendRect: right edge 16 px in, bottom 16 px up, width / 3).
  const int barLeft = 480 - 16 - 160 + 2, barRight = 480 - 16 - 3, barY = 360 - 16 - 9 / 2 - 1;
  auto near = [](const std::array<int, 3>& a, const std::array<uint8_t, 3>& b, int tolerance) {
    for (int k = 0; k < 3; ++k)
      if (std::abs(a[k] - b[k]) > tolerance) return false;
    return true;
  };
  const std::array<uint8_t, 3> viridis0 = {68, 1, 84}, viridis1 = {253, 231, 37};
  EXPECT_TRUE(near(c.at(barLeft, barY), viridis0, 40)) << c.at(barLeft, barY)[0] << "," << c.at(barLeft, barY)[1];
  EXPECT_TRUE(near(c.at(barRight, barY), viridis1, 40)) << c.at(barRight, barY)[0] << "," << c.at(barRight, barY)[1];
  EXPECT_TRUE(near(f.at(barRight, barY), {242, 26, 26}, 30)) << "mask: red at 1";
  // The conformal map is colourful (viridis), the torus's flip mask all 0 (dark grey).
  auto colourful = [](const Png& png) {
    size_t mesh = 0, coloured = 0;
    for (int y = 0; y < png.height - 40; ++y)
      for (int x = 0; x < png.width; ++x) {
        const auto p = png.at(x, y);
        if (isBackground(p)) continue;
        ++mesh;
        coloured += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 40;
      }
    return static_cast<double>(coloured) / static_cast<double>(std::max<size_t>(mesh, 1));
  };
  EXPECT_GT(colourful(c), 0.5);
  EXPECT_LT(colourful(f), 0.02);
}

TEST_F(ViewerScreenshot, BakeUsageErrorsExitTwoAndMissingFoldersOne) {
  const std::string out = dir_ + "/out.png";
  std::string log;
  EXPECT_EQ(runViewer("--bake " + quoted(dir_ + "/none") + " --screenshot " + quoted(out), &log), 1) << log;
  EXPECT_EQ(runViewer("--bake-map flip --screenshot " + quoted(out) + " " + quoted(samplePath("torus.obj")), &log), 2) << log;
  EXPECT_EQ(runViewer(quoted(samplePath("torus.obj")) + " --bake " + quoted(dir_ + "/bake") + " --screenshot " + quoted(out), &log), 2)
      << log;
  const std::string bake = dir_ + "/bake";
  ASSERT_EQ(runCommand(quoted(quadcage::test::cliPath()) + " bake " + quoted(samplePath("torus.obj")) +
                           " --faces 200 --size 128 --maps flip -q -o " + quoted(bake) + " 2>&1",
                       &log),
            0)
      << log;
  EXPECT_EQ(runViewer("--bake " + quoted(bake) + " --bake-map conformal --screenshot " + quoted(out), &log), 2) << log;
  EXPECT_NE(log.find("has flip"), std::string::npos) << log;
  EXPECT_FALSE(fileExists(out));
}
