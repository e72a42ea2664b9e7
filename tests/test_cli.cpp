// The quadcage program as a user runs it: exit codes, one-line errors, no partial output.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "TestPaths.h"

using namespace quadcage::test;

namespace {

std::string shellQuote(const std::string& s) { return "'" + s + "'"; }

int runCli(const std::string& args, std::string* output = nullptr) {
  return runCommand(shellQuote(cliPath()) + " " + args, output);
}

size_t countFiles(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    (void)e;
    ++n;
  }
  return n;
}

nlohmann::json infoJson(const std::string& path) {
  std::string out;
  // stdout only: errors go to stderr.
  runCommand(shellQuote(cliPath()) + " info --json " + shellQuote(path) + " 2>/dev/null", &out);
  return nlohmann::json::parse(out);
}

}  // namespace

TEST(Cli, InfoJsonHasTheDocumentedFields) {
  nlohmann::json j = infoJson(samplePath("camelhead.obj"));
  for (const char* key : {"vertices", "faces", "components", "boundary_loops", "euler_characteristic", "genus",
                          "manifold", "problems"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["boundary_loops"], 1);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["manifold"], true);
  EXPECT_TRUE(j["problems"].is_array());
  nlohmann::json torus = infoJson(samplePath("torus.obj"));
  EXPECT_EQ(torus["genus"], 1);
  EXPECT_EQ(torus["euler_characteristic"], 0);
}

TEST(Cli, InfoTableExitsZeroOnGoodMesh) {
  std::string out;
  EXPECT_EQ(runCli("info " + shellQuote(samplePath("fertility.obj")), &out), 0) << out;
  EXPECT_NE(out.find("genus"), std::string::npos);
  EXPECT_NE(out.find("4"), std::string::npos);
}

TEST(Cli, InfoReportsNonManifoldInputAndExitsOne) {
  std::string dir = scratchDir("CliNonManifold");
  std::string path = dir + "/nme.obj";
  writeFile(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  std::string out;
  EXPECT_EQ(runCommand(shellQuote(cliPath()) + " info --json " + shellQuote(path) + " 2>/dev/null", &out), 1);
  nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j["manifold"], false);
  EXPECT_EQ(j["faces"], 3);
  bool found = false;
  for (const auto& p : j["problems"]) found = found || (p["kind"] == "non_manifold_edge" && p["count"] == 1);
  EXPECT_TRUE(found);
}

struct BadInput {
  const char* name;
  const char* file;
  const char* content;  // nullptr: do not create the file
  const char* expectedWords;
};

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, SubdivRefusesWithOneLineAndNoOutput) {
  const BadInput& bad = GetParam();
  std::string dir = scratchDir(std::string("CliBad_") + bad.name);
  std::string input = dir + "/" + bad.file;
  if (bad.content) writeFile(input, bad.content);
  std::string output = dir + "/out.obj";
  size_t before = countFiles(dir);
  std::string text;
  int code = runCli("subdiv " + shellQuote(input) + " -o " + shellQuote(output), &text);
  EXPECT_EQ(code, 1) << text;
  EXPECT_FALSE(fileExists(output));
  EXPECT_EQ(countFiles(dir), before) << "a temporary was left behind";
  // One line, naming the file and the problem.
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.find('\n'), text.size() - 1) << text;
  EXPECT_NE(text.find(input), std::string::npos) << text;
  EXPECT_NE(text.find(bad.expectedWords), std::string::npos) << text;
  // info refuses the same input.
  EXPECT_EQ(runCli("info " + shellQuote(input) + " >/dev/null"), 1);
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, CliBadInput,
    ::testing::Values(
        BadInput{"Missing", "missing.obj", nullptr, "not found"},
        BadInput{"UnknownExtension", "mesh.xyz", "v 0 0 0\n", "unknown mesh format"},
        BadInput{"Empty", "empty.obj", "", "empty"},
        BadInput{"NaN", "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 1\nf 1 2 3\nf 1 3 4\n", "NaN"},
        BadInput{"Truncated", "trunc.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 7\n", "past the vertex list"},
        BadInput{"NonManifoldEdge", "nme.obj",
                 "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n", "non-manifold edge"},
        BadInput{"BowTie", "bowtie.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n",
                 "non-manifold vertex"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Cli, SubdivWritesRefinedCage) {
  std::string dir = scratchDir("CliSubdiv");
  std::string cage = dir + "/cube.obj";
  writeFile(cage,
            "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv -0.5 0.5 -0.5\nv 0.5 0.5 -0.5\nv -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\n"
            "v -0.5 0.5 0.5\nv 0.5 0.5 0.5\nf 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  std::string out = dir + "/cube_l2.obj";
  std::string text;
  ASSERT_EQ(runCli("subdiv " + shellQuote(cage) + " -o " + shellQuote(out) + " --levels 2 --limit", &text), 0) << text;
  std::string info;
  runCommand(shellQuote(cliPath()) + " info --json " + shellQuote(out) + " 2>/dev/null", &info);
  nlohmann::json j = nlohmann::json::parse(info);
  EXPECT_EQ(j["file_faces"], 96);
  EXPECT_EQ(j["euler_characteristic"], 2);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(runCli(""), 2);
  EXPECT_EQ(runCli("frobnicate"), 2);
  EXPECT_EQ(runCli("subdiv " + shellQuote(samplePath("spot.obj"))), 2);  // no -o
  EXPECT_EQ(runCli("subdiv " + shellQuote(samplePath("spot.obj")) + " -o /tmp/x.obj --levels 99"), 2);
  EXPECT_EQ(runCli("--help >/dev/null"), 0);
  EXPECT_EQ(runCli("info --help >/dev/null"), 0);
}

TEST(Cli, ExistingOutputSurvivesAFailedRun) {
  std::string dir = scratchDir("CliKeepsOutput");
  std::string output = dir + "/keep.obj";
  writeFile(output, "precious");
  std::string bad = dir + "/bad.obj";
  writeFile(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 9\n");
  EXPECT_EQ(runCli("subdiv " + shellQuote(bad) + " -o " + shellQuote(output)), 1);
  EXPECT_EQ(readFile(output), "precious");
}

TEST(Cli, ParamWritesMapAndReportsQuality) {
  std::string dir = scratchDir("CliParam");
  std::string out = dir + "/kitten_map.obj";
  std::string text;
  ASSERT_EQ(runCommand(shellQuote(cliPath()) + " param " + shellQuote(samplePath("kitten.obj")) +
                           " --faces 800 --json -o " + shellQuote(out) + " 2>/dev/null",
                       &text),
            0)
      << text;
  nlohmann::json j = nlohmann::json::parse(text);
  for (const char* key : {"flipped", "seamless_residual", "integer_residual", "seconds"}) EXPECT_TRUE(j.contains(key));
  EXPECT_EQ(j["flipped"], 0);
  EXPECT_LE(j["seamless_residual"].get<double>(), 1e-9);
  EXPECT_NEAR(j["map_area"].get<double>(), 800.0, 120.0);
  std::string obj = readFile(out);
  EXPECT_NE(obj.find("\nvt "), std::string::npos);
  EXPECT_NE(obj.find("/"), std::string::npos);
  // A .ply map is a usage error; nothing is written.
  EXPECT_EQ(runCli("param " + shellQuote(samplePath("kitten.obj")) + " -o " + shellQuote(dir + "/m.ply")), 2);
  EXPECT_FALSE(fileExists(dir + "/m.ply"));
  EXPECT_EQ(runCli("param " + shellQuote(dir + "/missing.obj") + " -o " + shellQuote(dir + "/m.obj")), 1);
  EXPECT_FALSE(fileExists(dir + "/m.obj"));
}
