// quadcage edit --feature-line end to end: a hard line and a crossing one on a saved
// spot session (the JSON fields, the session and cage written, the line edges kept by
// the second session), and bad line files refused with a message naming the file, a
// non-zero exit and no output file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestPaths.h"
#include "mesh/MeshIO.h"

using namespace quadcage::test;

namespace {
std::string quote(const std::string& s) { return "'" + s + "'"; }
int cli(const std::string& args, std::string* output = nullptr, bool stdoutOnly = false) {
  return runCommand(quote(cliPath()) + " " + args + (stdoutOnly ? " 2>/dev/null" : " 2>&1"), output);
}
}  // namespace

TEST(CliFeatureLine, HardLinesJsonExport) {
  const std::string dir = scratchDir("CliFeatureLine");
  const std::string session = dir + "/spot.qcs", next = dir + "/spot2.qcs", third = dir + "/spot3.qcs",
                    cage = dir + "/spot3.obj";
  std::string text;
  ASSERT_EQ(cli("remesh " + quote(samplePath("spot.obj")) + " -o " + quote(dir + "/spot.obj") +
                    " --faces 1000 -q --save-session " + quote(session),
                &text),
            0)
      << text;
  const std::string before = readFile(session);
  ASSERT_EQ(cli("edit " + quote(session) + " --feature-line " + quote(samplePath("feature_line_spot_side.json")) +
                    " --hard -o " + quote(next) + " --json -q",
                &text, true),
            0)
      << text;
  nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j["success"].get<bool>()) << j["message"];
  EXPECT_FALSE(j["rolled_back"].get<bool>());
  EXPECT_FALSE(j["closed"].get<bool>());
  EXPECT_TRUE(j["hard"].get<bool>());
  EXPECT_GE(j["path_edges"].get<int>(), 5);
  EXPECT_EQ(j["path_vertices"].get<int>(), j["path_edges"].get<int>() + 1);
  EXPECT_EQ(j["line_edges"], j["path_edges"]);
  EXPECT_EQ(j["new_line_edges"], j["path_edges"]);
  EXPECT_GE(j["constrained_faces"].get<int>(), j["path_edges"].get<int>());
  EXPECT_EQ(j["directions"], "chord") << "applied with the first directions: no retry";
  EXPECT_EQ(j["directions_tried"], 1);
  EXPECT_EQ(j["feature_line_constraints"], j["constrained_faces"]);
  EXPECT_GT(j["region_faces"].get<int>(), 0);
  EXPECT_LE(j["line_residual"].get<double>(), 1e-9);
  EXPECT_EQ(j["quads"]["non_quads"], 0);
  for (const char* stage : {"load", "snap", "region", "field", "cut", "param", "extraction", "validation", "save"})
    EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
  EXPECT_EQ(readFile(session), before) << "-o leaves the input session alone";
  // The second line crosses the first; the first one's edges stay in the session.
  ASSERT_EQ(cli("edit " + quote(next) + " --feature-line " + quote(samplePath("feature_line_spot_cross.json")) +
                    " --hard -o " + quote(third) + " --export " + quote(cage) + " --json -q",
                &text, true),
            0)
      << text;
  nlohmann::json k = nlohmann::json::parse(text);
  EXPECT_TRUE(k["success"].get<bool>()) << k["message"];
  EXPECT_EQ(k["line_edges"].get<int>(), j["line_edges"].get<int>() + k["new_line_edges"].get<int>());
  quadcage::PolyMeshLoad load = quadcage::loadPolyMesh(cage);
  EXPECT_EQ(static_cast<int>(load.mesh.n_faces()), k["quads"]["faces"].get<int>());
  for (auto f : load.mesh.faces()) EXPECT_EQ(load.mesh.valence(f), 4u);
}

TEST(CliFeatureLine, BadLineFilesFailCleanly) {
  const std::string dir = scratchDir("CliFeatureLineBad");
  const std::string session = dir + "/kitten.qcs", out = dir + "/out.qcs", cage = dir + "/out.obj";
  std::string text;
  ASSERT_EQ(cli("remesh " + quote(samplePath("kitten.obj")) + " -o " + quote(dir + "/k.obj") + " --faces 500 -q --save-session " +
                    quote(session),
                &text),
            0)
      << text;
  const std::string before = readFile(session);
  struct Case {
    const char* content;
    const char* why;
  };
  const Case cases[] = {{"", "not JSON"},
                        {"{\"points\": []}", "at least 2 points"},
                        {"[1, 2, 3]", "{\"points\""},
                        {"{\"points\": [[0, 0, 0], [1, 2]]}", "point 1 is not [x, y, z]"},
                        {"{\"points\": [[0, 0, 0], [100, 100, 100]]}", "off the surface"}};
  for (const Case& c : cases) {
    const std::string bad = dir + "/bad.json";
    writeFile(bad, c.content);
    EXPECT_NE(cli("edit " + quote(session) + " --feature-line " + quote(bad) + " --hard -o " + quote(out) + " --export " +
                      quote(cage) + " -q",
                  &text),
              0)
        << c.content;
    EXPECT_NE(text.find("bad.json"), std::string::npos) << text;
    EXPECT_NE(text.find(c.why), std::string::npos) << c.content << ": " << text;
    EXPECT_FALSE(fileExists(out)) << c.content;
    EXPECT_FALSE(fileExists(cage)) << c.content;
  }
  EXPECT_NE(cli("edit " + quote(session) + " --feature-line " + quote(dir + "/missing.json") + " -o " + quote(out), &text), 0);
  EXPECT_NE(text.find("missing.json"), std::string::npos) << text;
  EXPECT_NE(text.find("cannot open"), std::string::npos) << text;
  EXPECT_FALSE(fileExists(out));
  // --hard and --clear need --feature-line; it excludes the other operations; comb no longer takes it.
  EXPECT_NE(cli("edit " + quote(session) + " --pin --hard -o " + quote(out), &text), 0);
  EXPECT_NE(text.find("--hard goes with --feature-line"), std::string::npos) << text;
  EXPECT_NE(cli("edit " + quote(session) + " --pin --clear -o " + quote(out), &text), 0);
  // --loop-placements: with a hard line only, each name known, checked before any work.
  EXPECT_NE(cli("edit " + quote(session) + " --pin --loop-placements circle -o " + quote(out), &text), 0);
  EXPECT_NE(text.find("--loop-placements goes with --feature-line --hard"), std::string::npos) << text;
  EXPECT_NE(cli("edit " + quote(session) + " --feature-line " + quote(samplePath("feature_line_spot_side.json")) +
                    " --loop-placements circle -o " + quote(out),
                &text),
            0);
  EXPECT_NE(text.find("--loop-placements goes with --feature-line --hard"), std::string::npos) << text;
  EXPECT_NE(cli("edit " + quote(session) + " --feature-line " + quote(samplePath("feature_line_spot_side.json")) +
                    " --hard --loop-placements circle,blob -o " + quote(out),
                &text),
            0);
  EXPECT_NE(text.find("unknown loop placement 'blob'"), std::string::npos) << text;
  EXPECT_NE(cli("edit " + quote(session) + " --pin --feature-line " + quote(samplePath("feature_line_spot_side.json")) +
                    " -o " + quote(out),
                &text),
            0);
  EXPECT_NE(cli("comb " + quote(session) + " --feature-line " + quote(samplePath("feature_line_spot_side.json")) + " -o " +
                    quote(out),
                &text),
            0);
  EXPECT_FALSE(fileExists(out));
  EXPECT_EQ(readFile(session), before);
}
