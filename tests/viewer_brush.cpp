// The viewer's comb brush as a user uses it: a real window under `xvfb-run -a` gets a
// recorded ctrl+left drag (--replay: the events go through the handlers the GLFW
// callbacks call), then the session it wrote is checked with core's loader and the
// screenshot against one taken before the stroke.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include "TestPaths.h"
#include "comb/StrokeRegion.h"
#include "session/SessionFile.h"

namespace {

using quadcage::test::fileExists;
using quadcage::test::runCommand;
using quadcage::test::samplePath;
using quadcage::test::scratchDir;
using quadcage::test::writeFile;

std::string shq(const std::string& text) { return "'" + text + "'"; }

int runViewer(const std::string& arguments, std::string* output) {
  return runCommand("xvfb-run -a " + shq(QUADCAGE_VIEWER_PATH) + " " + arguments + " 2>&1", output);
}

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> pixels;
  std::array<int, 3> at(int x, int y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * channels;
    return {pixels[i], pixels[i + 1], pixels[i + 2]};
  }
};

Image readPng(const std::string& path) {
  Image png;
  auto in = OIIO::ImageInput::open(path);
  if (!in) return png;
  png.width = in->spec().width;
  png.height = in->spec().height;
  png.channels = in->spec().nchannels;
  png.pixels.resize(static_cast<size_t>(png.width) * png.height * png.channels);
  if (!in->read_image(0, 0, 0, png.channels, OIIO::TypeDesc::UINT8, png.pixels.data())) png = Image{};
  in->close();
  return png;
}

// Pixels of the box [x0, x1) x [y0, y1) whose colour differs by more than tolerance.
size_t countDifferentIn(const Image& a, const Image& b, int x0, int y0, int x1, int y1, int tolerance) {
  size_t n = 0;
  for (int y = std::max(0, y0); y < std::min(a.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(a.width, x1); ++x) {
      const auto p = a.at(x, y), q = b.at(x, y);
      for (int k = 0; k < 3; ++k)
        if (std::abs(p[k] - q[k]) > tolerance) {
          ++n;
          break;
        }
    }
  return n;
}

// A ctrl+left drag from (530, 360) to (620, 450) in 10 steps of 9 px (the viewer fills
// the 8 px gaps with Bresenham), over spot's back in the 1024 x 768 iso view, right of
// the panel; then the keys, once the brush job has finished.
constexpr int kX0 = 530, kY0 = 360, kSteps = 10, kStep = 9;
std::string dragEvents(const std::string& keys = "") {
  std::string e = R"({"events": [{"type": "move", "x": 530, "y": 360}, {"type": "press", "button": 0, "mods": 2})";
  for (int i = 1; i <= kSteps; ++i)
    e += R"(, {"type": "move", "x": )" + std::to_string(kX0 + kStep * i) + R"(, "y": )" + std::to_string(kY0 + kStep * i) +
         "}";
  e += R"(, {"type": "release", "button": 0, "mods": 2}, {"type": "wait_idle"})" + keys + "]}";
  return e;
}

// Everything that differs between the two sessions' states lies within the comb
// region (12 target edge lengths) of the faces that got User constraints.
void expectChangedWithinStrokeRegion(const quadcage::Session& initial, const quadcage::Session& brushed) {
  EXPECT_EQ(initial.state.constraints.count(quadcage::ConstraintSource::User), 0);
  std::vector<quadcage::SurfaceSample> path;
  for (const auto& d : brushed.state.constraints.directions)
    if (d.source == quadcage::ConstraintSource::User) path.push_back({d.face, {1 / 3.0, 1 / 3.0, 1 / 3.0}});
  // A 127 px diagonal over faces of about 10 px: a dozen faces or more.
  EXPECT_GE(path.size(), 10u);
  const double radius = quadcage::defaultStrokeRadius(1.0 / initial.state.map.scale);
  const quadcage::StrokeRegion region = quadcage::strokeRegion(brushed.mesh, path, radius);
  const quadcage::StateDiff diff = quadcage::diffStates(initial.state, brushed.state);
  EXPECT_TRUE(diff.constraintsChanged);
  ASSERT_FALSE(diff.faces.empty());
  std::cout << path.size() << " stroke faces, " << region.faces.size() << " region faces, changed: " << diff.faces.size()
            << " faces, " << diff.edges.size() << " edges, " << diff.halfedges.size() << " halfedges\n";
  auto inRegion = [&](int f) { return region.distance[static_cast<size_t>(f)] <= radius; };
  for (int f : diff.faces) EXPECT_TRUE(inRegion(f)) << "face " << f << " changed at " << region.distance[f];
  for (int e : diff.edges) {
    const auto eh = brushed.mesh.edge_handle(static_cast<unsigned>(e));
    bool near = false;
    for (int side = 0; side < 2; ++side) {
      const auto fh = brushed.mesh.face_handle(brushed.mesh.halfedge_handle(eh, side));
      near = near || (fh.is_valid() && inRegion(fh.idx()));
    }
    EXPECT_TRUE(near) << "edge " << e << " changed outside the region";
  }
  for (int h : diff.halfedges) {
    const auto fh = brushed.mesh.face_handle(brushed.mesh.halfedge_handle(static_cast<unsigned>(h)));
    EXPECT_TRUE(fh.is_valid() && inRegion(fh.idx())) << "halfedge " << h << " changed outside the region";
  }
  EXPECT_LT(region.faces.size(), brushed.mesh.n_faces());  // a local operation, not the whole mesh
  EXPECT_EQ(brushed.state.nonQuadFaces, 0);
}

// The same drag, the mouse held still (the replay waits until no job runs) after 5 of
// its 10 steps and before the release: the live preview catches up with the stroke.
// `first`: events before it; `keys`: after it; `release`: false ends with the button down.
std::string pausedDragEvents(const std::string& first = "", const std::string& keys = "", bool release = true) {
  std::string e = R"({"events": [)" + first + R"({"type": "move", "x": 530, "y": 360}, {"type": "press", "button": 0, "mods": 2})";
  for (int i = 1; i <= kSteps; ++i) {
    e += R"(, {"type": "move", "x": )" + std::to_string(kX0 + kStep * i) + R"(, "y": )" + std::to_string(kY0 + kStep * i) +
         "}";
    if (i == kSteps / 2 || i == kSteps) e += R"(, {"type": "wait_idle"})";
  }
  if (release) e += R"(, {"type": "release", "button": 0, "mods": 2}, {"type": "wait_idle"})";
  return e + keys + "]}";
}

// "live previews: N" from the replay's output (-1 when missing).
int livePreviews(const std::string& log) {
  const std::string key = "live previews: ";
  const size_t at = log.rfind(key);
  return at == std::string::npos ? -1 : std::atoi(log.c_str() + at + key.size());
}

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

class ViewerBrush : public ::testing::Test {
 protected:
  void SetUp() override {
    if (runCommand("command -v xvfb-run >/dev/null") != 0) GTEST_SKIP() << "xvfb-run not installed";
    dir_ = scratchDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    session_ = dir_ + "/spot.qcs";
    std::string log;
    ASSERT_EQ(runCommand(shq(quadcage::test::cliPath()) + " remesh " + shq(samplePath("spot.obj")) +
                             " --faces 2500 -q -o " + shq(dir_ + "/spot-quads.obj") + " --save-session " +
                             shq(session_) + " 2>&1",
                         &log),
              0)
        << log;
  }
  std::string replay(const std::string& name, const std::string& events) {
    const std::string path = dir_ + "/" + name;
    writeFile(path, events);
    return path;
  }
  std::string dir_, session_;
};

TEST_F(ViewerBrush, ReplayedDragCombsTheRegionOnlyAndTheCageChangesUnderIt) {
  const std::string before = dir_ + "/before.png", after = dir_ + "/after.png", saved = dir_ + "/after.qcs";
  const std::string size = " --size 1024x768";
  std::string log;
  ASSERT_EQ(runViewer("--session " + shq(session_) + size + " --replay " +
                          shq(replay("wait.json", R"({"events": [{"type": "wait_idle"}]})")) + " --screenshot " +
                          shq(before),
                      &log),
            0)
      << log;
  ASSERT_EQ(runViewer("--session " + shq(session_) + size + " --replay " + shq(replay("drag.json", dragEvents())) +
                          " --screenshot " + shq(after) + " --save-session " + shq(saved),
                      &log),
            0)
      << log;
  std::cout << log;
  EXPECT_NE(log.find("comb: comb region "), std::string::npos) << log;
  EXPECT_NE(log.find(", applied,"), std::string::npos) << "the stroke was rolled back: " << log;

  // The session: comb constraints on the stroke's faces, state changed only within the
  // radius (12 target edge lengths) of them.
  expectChangedWithinStrokeRegion(quadcage::loadSession(session_), quadcage::loadSession(saved));

  // The screenshot shows the new cage: it differs from the one before the stroke under
  // the stroke (its box padded by 30 px), and not in the image's far corner.
  ASSERT_TRUE(fileExists(after));
  const Image a = readPng(before), b = readPng(after);
  ASSERT_EQ(a.width, 1024);
  ASSERT_EQ(b.width, 1024);
  ASSERT_EQ(b.height, 768);
  const int x1 = kX0 + kStep * kSteps, y1 = kY0 + kStep * kSteps;
  const size_t changed = countDifferentIn(a, b, kX0 - 30, kY0 - 30, x1 + 30, y1 + 30, 40);
  std::cout << changed << " pixels changed under the stroke\n";
  EXPECT_GT(changed, 300u) << "the cage under the stroke did not change";
  EXPECT_EQ(countDifferentIn(a, b, 0, 0, 200, 200, 8), 0u);
}

// A replay that ends with the button still down: the screenshot shows the stroke (a
// white line on the surface, under the drag) and the region tinted blue around it.
TEST_F(ViewerBrush, WhileBrushingTheStrokeAndItsRegionAreDrawn) {
  std::string events = dragEvents();
  events = events.substr(0, events.find(R"(, {"type": "release")")) + "]}";
  const std::string before = dir_ + "/before.png", during = dir_ + "/during.png";
  std::string log;
  const std::string common = "--session " + shq(session_) + " --size 1024x768 --replay ";
  ASSERT_EQ(runViewer(common + shq(replay("wait.json", R"({"events": [{"type": "wait_idle"}]})")) + " --screenshot " +
                          shq(before),
                      &log),
            0)
      << log;
  ASSERT_EQ(runViewer(common + shq(replay("held.json", events)) + " --screenshot " + shq(during), &log), 0) << log;
  EXPECT_EQ(log.find("comb: "), std::string::npos) << "no brush runs before the release: " << log;
  const Image a = readPng(before), b = readPng(during);
  ASSERT_EQ(b.width, 1024);
  // White stroke pixels along the drag's diagonal (the mesh, its cage and its dots
  // have none), at least a 60 px stretch of it.
  int onLine = 0;
  for (int i = 0; i <= kStep * kSteps; ++i) {
    bool white = false;
    for (int d = -2; d <= 2 && !white; ++d) {
      const auto p = b.at(kX0 + i + d, kY0 + i);
      white = p[0] > 235 && p[1] > 235 && p[2] > 235;
    }
    onLine += white;
  }
  EXPECT_GE(onLine, 60) << "no stroke drawn along the drag";
  // The region's tint: pixels around the stroke turned bluer than the tan surface was.
  size_t bluer = 0, tan = 0;
  for (int y = kY0 - 40; y < kY0 + 130; ++y)
    for (int x = kX0 - 40; x < kX0 + 130; ++x) {
      const auto p = a.at(x, y), q = b.at(x, y);
      if (p[0] - p[2] < 40) continue;  // not the tan surface before
      ++tan;
      bluer += (q[2] - q[0]) > (p[2] - p[0]) + 40;
    }
  EXPECT_GT(tan, 5000u);
  EXPECT_GT(bluer, tan / 2) << "the region is not previewed";
  EXPECT_EQ(countDifferentIn(a, b, 0, 0, 200, 200, 8), 0u);
}

TEST_F(ViewerBrush, CtrlZUndoesTheStrokeAndCtrlShiftZRedoesIt) {
  const std::string undone = dir_ + "/undone.qcs", redone = dir_ + "/redone.qcs", brushed = dir_ + "/brushed.qcs";
  const std::string common = "--session " + shq(session_) + " --size 1024x768 --replay ";
  const std::string ctrlZ = R"(, {"type": "key", "key": "Z", "mods": 2})";
  const std::string ctrlShiftZ = R"(, {"type": "key", "key": "Z", "mods": 3})";
  std::string log;
  ASSERT_EQ(runViewer(common + shq(replay("drag.json", dragEvents())) + " --save-session " + shq(brushed), &log), 0)
      << log;
  ASSERT_EQ(runViewer(common + shq(replay("undo.json", dragEvents(ctrlZ))) + " --save-session " + shq(undone), &log),
            0)
      << log;
  EXPECT_NE(log.find("comb status: undone"), std::string::npos) << log;
  ASSERT_EQ(runViewer(common + shq(replay("redo.json", dragEvents(ctrlZ + ctrlShiftZ))) + " --save-session " +
                          shq(redone),
                      &log),
            0)
      << log;
  EXPECT_NE(log.find("comb status: redone"), std::string::npos) << log;
  const quadcage::Session initial = quadcage::loadSession(session_);
  const quadcage::Session after = quadcage::loadSession(brushed);
  EXPECT_FALSE(quadcage::identicalStates(initial.state, after.state));
  EXPECT_TRUE(quadcage::identicalStates(initial.state, quadcage::loadSession(undone).state));
  EXPECT_TRUE(quadcage::identicalStates(after.state, quadcage::loadSession(redone).state));
}

// The same drag with the comb, then (key E) the eraser, then (key R) reparameterize:
// the eraser removes the stroke's constraints again, reparameterize leaves them.
TEST_F(ViewerBrush, EraserAndReparameterizeBrushesByKey) {
  std::string drag = dragEvents();
  drag = drag.substr(drag.find('[') + 1);
  drag = drag.substr(0, drag.rfind(']'));
  auto key = [](const char* k) { return std::string(R"({"type": "key", "key": ")") + k + R"("})"; };
  const std::string erased = dir_ + "/erased.qcs", reparameterized = dir_ + "/reparameterized.qcs";
  const std::string common = "--session " + shq(session_) + " --size 1024x768 --replay ";
  std::string log;
  ASSERT_EQ(runViewer(common + shq(replay("erase.json", "{\"events\": [" + drag + ", " + key("E") + ", " + drag + "]}")) +
                          " --save-session " + shq(erased),
                      &log),
            0)
      << log;
  std::cout << log;
  EXPECT_NE(log.find("comb: erase region "), std::string::npos) << log;
  const quadcage::Session e = quadcage::loadSession(erased);
  EXPECT_EQ(e.state.constraints.count(quadcage::ConstraintSource::User), 0);
  ASSERT_EQ(runViewer(common + shq(replay("rep.json", "{\"events\": [" + drag + ", " + key("R") + ", " + drag + "]}")) +
                          " --save-session " + shq(reparameterized),
                      &log),
            0)
      << log;
  std::cout << log;
  EXPECT_NE(log.find("comb: reparameterize region "), std::string::npos) << log;
  const quadcage::Session r = quadcage::loadSession(reparameterized);
  EXPECT_GE(r.state.constraints.count(quadcage::ConstraintSource::User), 10);
  EXPECT_EQ(r.state.nonQuadFaces, 0);
}

// Live update (on by default): while the stroke is drawn the local solve re-runs on the
// stroke so far (at least once, seen in the replay's log), the session is not changed
// until the release, then exactly one operation is committed, the last preview when it
// covers the whole stroke: the same session as the stroke with live update off (key V),
// changed within the region only; one Ctrl+Z restores the session before the stroke and
// a second finds nothing to undo; the screenshot is written.
TEST_F(ViewerBrush, LiveUpdateWhileDraggingCommitsOneOperationEqualToANonLiveStroke) {
  const std::string common = "--session " + shq(session_) + " --size 1024x768 --replay ";
  const std::string untouched = dir_ + "/untouched.qcs", held = dir_ + "/held.qcs", live = dir_ + "/live.qcs",
                    notLive = dir_ + "/not-live.qcs", undone = dir_ + "/undone.qcs", shot = dir_ + "/live.png";
  const std::string ctrlZ = R"(, {"type": "key", "key": "Z", "mods": 2})";
  std::string log;
  // The session as the viewer saves it, unchanged (the reference for "nothing changed").
  ASSERT_EQ(runViewer(common + shq(replay("wait.json", R"({"events": [{"type": "wait_idle"}]})")) +
                          " --save-session " + shq(untouched),
                      &log),
            0)
      << log;
  EXPECT_EQ(livePreviews(log), 0) << log;

  // Button still down: previews ran, nothing was committed.
  ASSERT_EQ(runViewer(common + shq(replay("held.json", pausedDragEvents("", "", false))) + " --save-session " +
                          shq(held),
                      &log),
            0)
      << log;
  std::cout << log;
  EXPECT_GE(livePreviews(log), 1) << log;
  EXPECT_NE(log.find("live preview 1: "), std::string::npos) << log;
  EXPECT_EQ(log.find("comb: "), std::string::npos) << "committed before the release: " << log;
  EXPECT_EQ(fileBytes(held), fileBytes(untouched)) << "a preview changed the session";

  // Released: one operation, the last preview's.
  ASSERT_EQ(runViewer(common + shq(replay("live.json", pausedDragEvents())) + " --screenshot " + shq(shot) +
                          " --save-session " + shq(live),
                      &log),
            0)
      << log;
  std::cout << log;
  EXPECT_GE(livePreviews(log), 2) << log;
  EXPECT_NE(log.find(", applied,"), std::string::npos) << "the stroke was rolled back: " << log;
  EXPECT_NE(log.find("[live preview committed]"), std::string::npos) << log;
  ASSERT_TRUE(fileExists(shot));
  const Image image = readPng(shot);
  EXPECT_EQ(image.width, 1024);
  EXPECT_EQ(image.height, 768);

  // Live update off (key V): the same samples, solved once on release, the same session.
  const std::string keyV = R"({"type": "key", "key": "V"}, )";
  ASSERT_EQ(runViewer(common + shq(replay("not-live.json", pausedDragEvents(keyV))) + " --save-session " + shq(notLive),
                      &log),
            0)
      << log;
  EXPECT_EQ(livePreviews(log), 0) << log;
  EXPECT_EQ(log.find("[live preview committed]"), std::string::npos) << log;
  EXPECT_NE(log.find(", applied,"), std::string::npos) << log;
  EXPECT_EQ(fileBytes(live), fileBytes(notLive)) << "the committed preview differs from a non-live stroke";

  const quadcage::Session initial = quadcage::loadSession(session_);
  expectChangedWithinStrokeRegion(initial, quadcage::loadSession(live));

  // One Ctrl+Z: back to the session before the stroke; a second: nothing left to undo.
  ASSERT_EQ(runViewer(common + shq(replay("undo.json", pausedDragEvents("", ctrlZ + ctrlZ))) + " --save-session " +
                          shq(undone),
                      &log),
            0)
      << log;
  EXPECT_NE(log.find("comb status: nothing to undo"), std::string::npos) << log;
  EXPECT_TRUE(quadcage::identicalStates(initial.state, quadcage::loadSession(undone).state));
  EXPECT_EQ(fileBytes(undone), fileBytes(untouched));
}

TEST_F(ViewerBrush, BadReplayAndSessionUsage) {
  std::string log;
  EXPECT_EQ(runViewer("--session " + shq(session_) + " --replay " +
                          shq(replay("bad.json", R"({"events": [{"type": "teleport"}]})")),
                      &log),
            1)
      << log;
  EXPECT_NE(log.find("teleport"), std::string::npos) << log;
  EXPECT_EQ(runViewer("--session " + shq(dir_ + "/none.qcs") + " --replay " + shq(replay("w.json", R"({"events": []})")),
                      &log),
            1)
      << log;
  EXPECT_EQ(runViewer(shq(samplePath("spot.obj")) + " --session " + shq(session_), &log), 2) << log;
  EXPECT_EQ(runViewer("--session " + shq(session_) + " --screenshot " + shq(dir_ + "/x.png"), &log), 2) << log;
  EXPECT_EQ(runViewer("--session " + shq(session_) + " --save-session " + shq(dir_ + "/x.qcs"), &log), 2) << log;
  EXPECT_FALSE(fileExists(dir_ + "/x.png"));
  EXPECT_FALSE(fileExists(dir_ + "/x.qcs"));
}

}  // namespace
