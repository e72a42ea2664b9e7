// The viewer's edit tools as a user uses them (issue 9): under `xvfb-run -a` a recorded
// pen stroke with the feature-line tool (key L) and hard on (key H), and an alt+drag
// of a singularity found in a screenshot by its valence colour; the sessions written
// with --save-session are checked with core's loader. The session file holds no undo
// stack: each replay undoes (ctrl+Z) and redoes (ctrl+shift+Z) its operation before
// saving, so "redone" in the log says the operation went on the stack. A box drawn with
// shift+right drag around two singularities selects them (ringed in the selection
// colour), G merges them, ctrl+Z restores the exact state.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "../viewer/Style.h"
#include "TestPaths.h"
#include "edit/SingularityEdit.h"
#include "local/LocalState.h"
#include "session/SessionFile.h"

namespace {

using quadcage::test::fileExists;
using quadcage::test::runCommand;
using quadcage::test::samplePath;
using quadcage::test::scratchDir;
using quadcage::test::writeFile;
namespace style = quadcage::viewer::style;

std::string shq(const std::string& text) { return "'" + text + "'"; }

int runViewer(const std::string& arguments, std::string* output) {
  return runCommand("xvfb-run -a " + shq(QUADCAGE_VIEWER_PATH) + " " + arguments + " 2>&1", output);
}

struct Image {
  int width = 0, height = 0, channels = 0;
  std::vector<uint8_t> pixels;
  std::array<uint8_t, 3> at(int x, int y) const {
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

// Centres of the discs drawn in exactly this colour: its 8-connected pixel components.
std::vector<Eigen::Vector2d> discCentres(const Image& png, const std::array<uint8_t, 3>& rgb8) {
  std::vector<char> seen(static_cast<size_t>(png.width) * png.height, 0);
  std::vector<Eigen::Vector2d> centres;
  for (int y0 = 0; y0 < png.height; ++y0)
    for (int x0 = 0; x0 < png.width; ++x0) {
      if (seen[static_cast<size_t>(y0) * png.width + x0] || png.at(x0, y0) != rgb8) continue;
      Eigen::Vector2d sum(0, 0);
      int count = 0;
      std::vector<std::array<int, 2>> stack = {{x0, y0}};
      seen[static_cast<size_t>(y0) * png.width + x0] = 1;
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        sum += Eigen::Vector2d(x, y);
        ++count;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int u = x + dx, v = y + dy;
            if (u < 0 || v < 0 || u >= png.width || v >= png.height) continue;
            char& s = seen[static_cast<size_t>(v) * png.width + u];
            if (s || png.at(u, v) != rgb8) continue;
            s = 1;
            stack.push_back({u, v});
          }
      }
      if (count >= 4) centres.push_back(sum / count);  // a disc, not a stray pixel
    }
  return centres;
}

std::string at(const Eigen::Vector2d& p) {
  return "\"x\": " + std::to_string(std::lround(p.x())) + ", \"y\": " + std::to_string(std::lround(p.y()));
}

std::string key(const char* k, int mods = 0) {
  return std::string(R"({"type": "key", "key": ")") + k + R"(", "mods": )" + std::to_string(mods) + "}";
}

// The drag of viewer_brush.cpp: ctrl+left from (530, 360) in 10 steps of (9, 9) over
// spot's back in the 1024 x 768 iso view.
constexpr int kX0 = 530, kY0 = 360, kSteps = 10, kStep = 9;
const std::string kUndoRedo = ", " + key("Z", 2) + ", " + key("Z", 3);

std::string ctrlDrag() {
  std::string e = R"({"type": "move", "x": 530, "y": 360}, {"type": "press", "button": 0, "mods": 2})";
  for (int i = 1; i <= kSteps; ++i)
    e += R"(, {"type": "move", "x": )" + std::to_string(kX0 + kStep * i) + R"(, "y": )" + std::to_string(kY0 + kStep * i) +
         "}";
  return e + R"(, {"type": "release", "button": 0, "mods": 2}, {"type": "wait_idle"})";
}

class ViewerEdit : public ::testing::Test {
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
  std::string common() const { return "--session " + shq(session_) + " --size 1024x768 --replay "; }
  std::string dir_, session_;
};

TEST_F(ViewerEdit, HardFeatureLinePenPutsAChainOfLineEdgesOnTheUndoStack) {
  const std::string saved = dir_ + "/line.qcs", shot = dir_ + "/line.png";
  std::string log;
  ASSERT_EQ(runViewer(common() + shq(replay("line.json", "{\"events\": [" + key("L") + ", " + key("H") + ", " +
                                                            ctrlDrag() + kUndoRedo + "]}")) +
                          " --screenshot " + shq(shot) + " --save-session " + shq(saved),
                      &log),
            0)
      << log;
  std::cout << log;
  EXPECT_NE(log.find("comb: hard feature line ("), std::string::npos) << log;
  ASSERT_NE(log.find(", applied,"), std::string::npos) << "the line was rolled back: " << log;

  const quadcage::Session initial = quadcage::loadSession(session_);
  const quadcage::Session lined = quadcage::loadSession(saved);
  EXPECT_EQ(initial.state.constraints.lineEdges(), 0);
  EXPECT_NE(log.find("comb status: redone"), std::string::npos) << "the line was not on the undo stack: " << log;
  // The 127 px diagonal over edges of about 7 px: a dozen line edges or more, one open
  // chain (every vertex on at most two of them, ends on one, one component).
  const std::vector<char>& line = lined.state.constraints.lineEdge;
  std::map<int, std::vector<int>> neighbours;
  for (size_t e = 0; e < line.size(); ++e) {
    if (!line[e]) continue;
    const auto h = lined.mesh.halfedge_handle(lined.mesh.edge_handle(static_cast<unsigned>(e)), 0);
    const int a = lined.mesh.from_vertex_handle(h).idx(), b = lined.mesh.to_vertex_handle(h).idx();
    neighbours[a].push_back(b);
    neighbours[b].push_back(a);
  }
  const int edges = lined.state.constraints.lineEdges();
  std::cout << edges << " hard line edges\n";
  EXPECT_GE(edges, 10);
  int ends = 0;
  for (const auto& [v, n] : neighbours) {
    EXPECT_LE(n.size(), 2u) << "vertex " << v;
    ends += n.size() == 1;
  }
  EXPECT_EQ(ends, 2);
  std::vector<int> stack = {neighbours.begin()->first};
  std::map<int, bool> seen = {{stack[0], true}};
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    for (int w : neighbours[v])
      if (!seen[w]) {
        seen[w] = true;
        stack.push_back(w);
      }
  }
  EXPECT_EQ(seen.size(), neighbours.size()) << "the line edges are not one chain";
  EXPECT_EQ(lined.state.nonQuadFaces, 0);

  // The line is drawn: pixels of its exact colour along the drag's box.
  const Image png = readPng(shot);
  ASSERT_EQ(png.width, 1024);
  int lineColour = 0;
  for (int y = kY0 - 10; y < kY0 + kStep * kSteps + 10; ++y)
    for (int x = kX0 - 10; x < kX0 + kStep * kSteps + 10; ++x) lineColour += png.at(x, y) == style::kFeatureLineRGB8;
  std::cout << lineColour << " line pixels\n";
  EXPECT_GT(lineColour, 60) << "the hard line is not drawn";
}

// A singularity found in the screenshot (the cage's irregular vertices are discs whose
// centre is exactly the valence colour), dragged with alt 40 px down-left onto the
// surface: the log names the vertices, the saved session has the singularity there.
TEST_F(ViewerEdit, AltDragMovesTheSingularityUnderTheCursor) {
  const std::string before = dir_ + "/before.png", saved = dir_ + "/moved.qcs";
  std::string log;
  ASSERT_EQ(runViewer(common() + shq(replay("wait.json", R"({"events": [{"type": "wait_idle"}]})")) + " --screenshot " +
                          shq(before),
                      &log),
            0)
      << log;
  const Image png = readPng(before);
  ASSERT_EQ(png.width, 1024);
  // The valence-3 / 5 pixel nearest the middle of spot's body, then the centroid of
  // those colours within 5 px of it.
  const Eigen::Vector2d body(560, 370);
  std::vector<Eigen::Vector2d> disc;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x)
      if (png.at(x, y) == style::kSingularity5RGB8 || png.at(x, y) == style::kSingularity3RGB8) disc.emplace_back(x, y);
  ASSERT_FALSE(disc.empty()) << "no singularity drawn";
  const Eigen::Vector2d nearest = *std::min_element(
      disc.begin(), disc.end(), [&](const auto& a, const auto& b) { return (a - body).norm() < (b - body).norm(); });
  Eigen::Vector2d centre(0, 0);
  int n = 0;
  for (const auto& p : disc)
    if ((p - nearest).norm() <= 5) centre += p, ++n;
  centre /= n;
  const int x = static_cast<int>(std::lround(centre.x())), y = static_cast<int>(std::lround(centre.y()));
  std::cout << "singularity drawn at " << x << ", " << y << "\n";

  std::string events = R"({"events": [{"type": "move", "x": )" + std::to_string(x) + R"(, "y": )" + std::to_string(y) +
                       R"(}, {"type": "press", "button": 0, "mods": 4})";
  for (int i = 1; i <= 5; ++i)
    events += R"(, {"type": "move", "x": )" + std::to_string(x - 6 * i) + R"(, "y": )" + std::to_string(y + 8 * i) + "}";
  events += R"(, {"type": "release", "button": 0, "mods": 4}, {"type": "wait_idle"})" + kUndoRedo + "]}";
  ASSERT_EQ(runViewer(common() + shq(replay("move.json", events)) + " --save-session " + shq(saved), &log), 0) << log;
  std::cout << log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("comb: move singularity ([0-9]+) -> ([0-9]+) region"))) << log;
  ASSERT_NE(log.find(", applied,"), std::string::npos) << "the move was rolled back: " << log;
  const int from = std::stoi(m[1].str()), to = std::stoi(m[2].str());

  const quadcage::Session initial = quadcage::loadSession(session_);
  const quadcage::Session moved = quadcage::loadSession(saved);
  auto singular = [](const quadcage::Session& s, int v) {
    return std::binary_search(s.state.singularVertices.begin(), s.state.singularVertices.end(), v);
  };
  ASSERT_TRUE(singular(initial, from));
  EXPECT_FALSE(singular(initial, to));
  EXPECT_FALSE(singular(moved, from));
  EXPECT_TRUE(singular(moved, to));
  EXPECT_EQ(moved.state.singularVertices.size(), initial.state.singularVertices.size());
  EXPECT_EQ(quadcage::vertexIndex4(moved.mesh, moved.geometry, moved.state.field, to),
            quadcage::vertexIndex4(initial.mesh, initial.geometry, initial.state.field, from));
  EXPECT_NE(log.find("comb status: redone"), std::string::npos) << "the move was not on the undo stack: " << log;
  EXPECT_EQ(moved.state.nonQuadFaces, 0);
  // The drag's end is about 50 px from the start: the target is some edges away.
  const quadcage::Vec3 d = moved.mesh.point(moved.mesh.vertex_handle(static_cast<unsigned>(to))) -
                           moved.mesh.point(moved.mesh.vertex_handle(static_cast<unsigned>(from)));
  EXPECT_GT(d.norm() * initial.state.map.scale, 2.0) << "moved by less than two target edges";
}

// The two valence-5 singularities drawn closest together, alt+shift+clicked and merged
// with G: one valence-6 vertex; then S with the cursor on its (orange) disc splits it
// into two valence-5 vertices again.
TEST_F(ViewerEdit, AltShiftClickSelectsGMergesAndSSplits) {
  const std::string before = dir_ + "/before.png", mergedShot = dir_ + "/merged.png";
  const std::string merged = dir_ + "/merged.qcs", split = dir_ + "/split.qcs";
  std::string log;
  ASSERT_EQ(runViewer(common() + shq(replay("wait.json", R"({"events": [{"type": "wait_idle"}]})")) + " --screenshot " +
                          shq(before),
                      &log),
            0)
      << log;
  const std::vector<Eigen::Vector2d> red = discCentres(readPng(before), style::kSingularity5RGB8);
  ASSERT_GE(red.size(), 2u);
  size_t a = 0, b = 1;
  for (size_t i = 0; i < red.size(); ++i)
    for (size_t j = i + 1; j < red.size(); ++j)
      if ((red[i] - red[j]).norm() < (red[a] - red[b]).norm()) a = i, b = j;
  std::string events = "{\"events\": [";
  for (const Eigen::Vector2d& p : {red[a], red[b]})
    events += R"({"type": "move", )" + at(p) + R"(}, {"type": "press", "button": 0, "mods": 5}, )" +
              R"({"type": "release", "button": 0, "mods": 5}, )";
  events += key("G") + R"(, {"type": "wait_idle"}]})";
  ASSERT_EQ(runViewer(common() + shq(replay("merge.json", events)) + " --screenshot " + shq(mergedShot) +
                          " --save-session " + shq(merged),
                      &log),
            0)
      << log;
  std::cout << log;
  ASSERT_NE(log.find("comb: merge singularities "), std::string::npos) << log;
  ASSERT_NE(log.find(", applied,"), std::string::npos) << "the merge was rolled back: " << log;

  const quadcage::Session initial = quadcage::loadSession(session_);
  const quadcage::Session m = quadcage::loadSession(merged);
  auto indexOf = [](const quadcage::Session& s, int v) {
    return quadcage::vertexIndex4(s.mesh, s.geometry, s.state.field, v);
  };
  auto valence6 = [&](const quadcage::Session& s) {
    std::vector<int> out;
    for (int v : s.state.singularVertices)
      if (indexOf(s, v) == -2) out.push_back(v);
    return out;
  };
  EXPECT_EQ(m.state.singularVertices.size() + 1, initial.state.singularVertices.size());
  const std::vector<int> six = valence6(m);
  ASSERT_EQ(six.size(), valence6(initial).size() + 1) << "no new valence-6 vertex";
  EXPECT_EQ(m.state.nonQuadFaces, 0);

  const std::vector<Eigen::Vector2d> orange = discCentres(readPng(mergedShot), style::kSingularity6RGB8);
  ASSERT_EQ(orange.size(), 1u) << "the merged vertex is not drawn in the valence-6 colour";
  const std::string splitEvents =
      R"({"events": [{"type": "move", )" + at(orange[0]) + "}, " + key("S") + R"(, {"type": "wait_idle"}]})";
  ASSERT_EQ(runViewer("--session " + shq(merged) + " --size 1024x768 --replay " + shq(replay("split.json", splitEvents)) +
                          " --save-session " + shq(split),
                      &log),
            0)
      << log;
  std::cout << log;
  ASSERT_NE(log.find("comb: split singularity "), std::string::npos) << log;
  ASSERT_NE(log.find(", applied,"), std::string::npos) << "the split was rolled back: " << log;
  const quadcage::Session sp = quadcage::loadSession(split);
  EXPECT_EQ(sp.state.singularVertices.size(), initial.state.singularVertices.size());
  EXPECT_EQ(valence6(sp).size(), valence6(initial).size());
  int fives = 0, fivesBefore = 0;
  for (int v : sp.state.singularVertices) fives += indexOf(sp, v) == -1;
  for (int v : initial.state.singularVertices) fivesBefore += indexOf(initial, v) == -1;
  EXPECT_EQ(fives, fivesBefore);
  EXPECT_EQ(sp.state.nonQuadFaces, 0);
}

// Shift+right drag from one corner to the other: the replay's events of a box selection.
std::string boxDrag(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  std::string e = R"({"type": "move", )" + at(from) + R"(}, {"type": "press", "button": 1, "mods": 1})";
  for (int i = 1; i <= 4; ++i) e += R"(, {"type": "move", )" + at(from + (to - from) * (i / 4.0)) + "}";
  return e + R"(, {"type": "release", "button": 1, "mods": 1})";
}

// Two valence-5 singularities whose box (padded 12 px) holds no other drawn singularity
// (of any valence) are box-selected: the log names two vertices, the screenshot rings
// both in the selection colour with their valence disc inside. G merges them (applied,
// or refused / rolled back with the session unchanged); ctrl+Z after the merge gives
// back the exact initial state.
TEST_F(ViewerEdit, ShiftRightDragBoxSelectsGMergesCtrlZRestores) {
  const std::string before = dir_ + "/before.png", selectedShot = dir_ + "/selected.png",
                    mergedShot = dir_ + "/box-merged.png";
  const std::string merged = dir_ + "/box-merged.qcs", undone = dir_ + "/box-undone.qcs";
  std::string log;
  ASSERT_EQ(runViewer(common() + shq(replay("wait.json", R"({"events": [{"type": "wait_idle"}]})")) + " --screenshot " +
                          shq(before),
                      &log),
            0)
      << log;
  const Image png = readPng(before);
  ASSERT_EQ(png.width, 1024);
  const std::vector<Eigen::Vector2d> red = discCentres(png, style::kSingularity5RGB8);
  std::vector<Eigen::Vector2d> all;
  for (const auto& c : {style::kSingularity3RGB8, style::kSingularity5RGB8, style::kSingularity2RGB8,
                        style::kSingularity6RGB8, style::kSingularityOtherRGB8})
    for (const Eigen::Vector2d& p : discCentres(png, c)) all.push_back(p);
  constexpr double kPad = 12;
  auto boxOf = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::array<Eigen::Vector2d, 2>{a.cwiseMin(b) - Eigen::Vector2d(kPad, kPad),
                                          a.cwiseMax(b) + Eigen::Vector2d(kPad, kPad)};
  };
  auto inBox = [](const std::array<Eigen::Vector2d, 2>& box, const Eigen::Vector2d& p) {
    return p.x() >= box[0].x() && p.y() >= box[0].y() && p.x() <= box[1].x() && p.y() <= box[1].y();
  };
  int a = -1, b = -1;
  for (size_t i = 0; i < red.size(); ++i)
    for (size_t j = i + 1; j < red.size(); ++j) {
      const auto box = boxOf(red[i], red[j]);
      int inside = 0;
      for (const Eigen::Vector2d& p : all) inside += inBox(box, p);
      if (inside != 2) continue;
      if (a < 0 || (red[i] - red[j]).norm() < (red[a] - red[b]).norm()) a = static_cast<int>(i), b = static_cast<int>(j);
    }
  ASSERT_GE(a, 0) << "no pair of valence-5 discs with a box of their own among " << red.size();
  const auto box = boxOf(red[a], red[b]);
  std::cout << "box " << box[0].transpose() << " - " << box[1].transpose() << "\n";
  const std::string select = boxDrag(box[0], box[1]);

  // The selection: two vertices, both drawn ringed.
  ASSERT_EQ(runViewer(common() + shq(replay("box.json", "{\"events\": [" + select + "]}")) + " --screenshot " +
                          shq(selectedShot),
                      &log),
            0)
      << log;
  std::cout << log;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(log, m, std::regex("comb: box selection ([0-9]+), ([0-9]+)\n"))) << log;
  const int first = std::stoi(m[1].str()), second = std::stoi(m[2].str());  // m points into log
  const Image shot = readPng(selectedShot);
  ASSERT_EQ(shot.width, 1024);
  for (const Eigen::Vector2d& centre : {red[a], red[b]}) {
    int ring = 0, disc = 0;
    for (int y = -16; y <= 16; ++y)
      for (int x = -16; x <= 16; ++x) {
        const int px = static_cast<int>(std::lround(centre.x())) + x, py = static_cast<int>(std::lround(centre.y())) + y;
        ring += shot.at(px, py) == style::kSelectionRGB8;
        disc += shot.at(px, py) == style::kSingularity5RGB8;
      }
    EXPECT_GT(ring, 20) << "no selection ring at " << centre.transpose();
    EXPECT_GT(disc, 4) << "no valence-5 disc inside the ring at " << centre.transpose();
  }
  int stray = 0;  // selection-coloured pixels away from both (the rings may touch)
  for (int y = 0; y < shot.height; ++y)
    for (int x = 0; x < shot.width; ++x)
      if (shot.at(x, y) == style::kSelectionRGB8 &&
          std::min((red[a] - Eigen::Vector2d(x, y)).norm(), (red[b] - Eigen::Vector2d(x, y)).norm()) > 20)
        ++stray;
  EXPECT_EQ(stray, 0) << "the selection colour elsewhere";

  // G merges the selection.
  ASSERT_EQ(runViewer(common() + shq(replay("box-merge.json", "{\"events\": [" + select + ", " + key("G") +
                                                                  R"(, {"type": "wait_idle"}]})")) +
                          " --screenshot " + shq(mergedShot) + " --save-session " + shq(merged),
                      &log),
            0)
      << log;
  std::cout << log;
  const std::string label = "merge singularities " + std::to_string(first) + ", " + std::to_string(second);
  ASSERT_NE(log.find(label), std::string::npos) << log;
  const quadcage::Session initial = quadcage::loadSession(session_);
  const quadcage::Session after = quadcage::loadSession(merged);
  EXPECT_TRUE(fileExists(mergedShot));
  if (log.find(", applied,") != std::string::npos) {
    EXPECT_EQ(after.state.singularVertices.size() + 1, initial.state.singularVertices.size());
    for (int v : {first, second})
      EXPECT_EQ(quadcage::vertexIndex4(initial.mesh, initial.geometry, initial.state.field, v), -1) << v;
    int six = 0, sixBefore = 0;
    for (int v : after.state.singularVertices)
      six += quadcage::vertexIndex4(after.mesh, after.geometry, after.state.field, v) == -2;
    for (int v : initial.state.singularVertices)
      sixBefore += quadcage::vertexIndex4(initial.mesh, initial.geometry, initial.state.field, v) == -2;
    EXPECT_EQ(six, sixBefore + 1) << "no new valence-6 vertex";
    EXPECT_EQ(after.state.nonQuadFaces, 0);
  } else {
    // Refused or rolled back: the panel says why, the session is as it was.
    EXPECT_TRUE(log.find("rolled back") != std::string::npos || log.find(label + ":") != std::string::npos) << log;
    EXPECT_TRUE(quadcage::identicalStates(initial.state, after.state));
  }

  // ... and ctrl+Z after it restores the exact initial state.
  ASSERT_EQ(runViewer(common() + shq(replay("box-undo.json", "{\"events\": [" + select + ", " + key("G") +
                                                                 R"(, {"type": "wait_idle"}, )" + key("Z", 2) + "]}")) +
                          " --save-session " + shq(undone),
                      &log),
            0)
      << log;
  std::cout << log;
  EXPECT_TRUE(quadcage::identicalStates(initial.state, quadcage::loadSession(undone).state));
}

}  // namespace
