// quadcage remesh end to end through the CLI: outputs, report, exit codes, and that a
// failed run leaves no file behind and never touches an existing one.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestPaths.h"
#include "mesh/MeshIO.h"

using namespace quadcage::test;

namespace {
std::string quote(const std::string& s) { return "'" + s + "'"; }
int remesh(const std::string& args, std::string* output = nullptr) {
  return runCommand(quote(cliPath()) + " remesh " + args + " 2>&1", output);
}
}  // namespace

TEST(CliRemesh, WritesAPureQuadCageAndItsReport) {
  std::string dir = scratchDir("CliRemesh");
  std::string cage = dir + "/torus_cage.obj", report = dir + "/report.json", text;
  ASSERT_EQ(remesh(quote(samplePath("torus.obj")) + " -o " + quote(cage) + " --faces 600 --report " + quote(report), &text), 0)
      << text;
  EXPECT_NE(text.find("extract"), std::string::npos) << "per-stage progress on stderr";
  nlohmann::json j = nlohmann::json::parse(readFile(report));
  EXPECT_EQ(j["quality"]["non_quads"], 0);
  EXPECT_EQ(j["quality"]["genus"], 1);
  EXPECT_EQ(j["quality"]["genus_reference"], 1);
  EXPECT_NEAR(j["quality"]["faces"].get<double>(), 600, 90);
  for (const char* stage : {"load", "field", "cut", "map", "extract", "quality"}) EXPECT_TRUE(j["seconds"].contains(stage));
  quadcage::PolyMeshLoad load = quadcage::loadPolyMesh(cage);
  EXPECT_EQ(static_cast<int>(load.mesh.n_faces()), j["quality"]["faces"].get<int>());
  for (auto f : load.mesh.faces()) EXPECT_EQ(load.mesh.valence(f), 4u);
}

TEST(CliRemesh, BadInputFailsCleanlyAndKeepsExistingFiles) {
  std::string dir = scratchDir("CliRemeshBad");
  std::string bad = dir + "/bad.obj", out = dir + "/out.obj", text;
  writeFile(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 9\n");
  EXPECT_EQ(remesh(quote(bad) + " -o " + quote(out), &text), 1);
  EXPECT_NE(text.find(bad), std::string::npos) << text;
  EXPECT_FALSE(fileExists(out));
  writeFile(out, "precious");
  EXPECT_EQ(remesh(quote(dir + "/missing.obj") + " -o " + quote(out), &text), 1);
  EXPECT_EQ(readFile(out), "precious");
  EXPECT_EQ(remesh(quote(samplePath("torus.obj")) + " -o " + quote(dir + "/cage.xyz"), &text), 2) << text;
  EXPECT_NE(text.find("cage.xyz"), std::string::npos) << text;
  EXPECT_EQ(remesh(quote(samplePath("torus.obj")), &text), 2) << "missing -o is a usage error";
  EXPECT_EQ(remesh(quote(samplePath("torus.obj")) + " -o " + quote(out) + " --faces 0", &text), 2);
}

TEST(CliRemesh, SmoothMethodWritesAPureQuadCageAndItsReport) {
  std::string dir = scratchDir("CliRemeshSmooth");
  std::string cage = dir + "/torus_cage.obj", report = dir + "/report.json", text;
  ASSERT_EQ(remesh(quote(samplePath("torus.obj")) + " -o " + quote(cage) + " --method smooth --faces 1000 --report " +
                       quote(report),
                   &text),
            0)
      << text;
  for (const char* stage : {"smooth schedule", "finish", "extract", "quality"})
    EXPECT_NE(text.find(stage), std::string::npos) << "per-stage progress on stderr: " << stage << "\n" << text;
  nlohmann::json j = nlohmann::json::parse(readFile(report));
  EXPECT_EQ(j["method"], "smooth");
  EXPECT_EQ(j["quality"]["non_quads"], 0);
  EXPECT_EQ(j["quality"]["genus"], 1);
  EXPECT_EQ(j["quality"]["genus_reference"], 1);
  EXPECT_TRUE(j["quality"]["manifold"].get<bool>());
  EXPECT_NEAR(j["quality"]["faces"].get<double>(), 1000, 150);
  EXPECT_EQ(j["map"]["flipped"], 0);
  EXPECT_EQ(j["map"]["max_flipped_iterate"], 0);
  EXPECT_LE(j["map"]["seamless_residual"].get<double>(), 1e-9);
  EXPECT_LE(j["map"]["integer_residual"].get<double>(), 1e-9);
  // The finish's cone bookkeeping: a torus needs none, and its index sum is 4 chi = 0.
  EXPECT_EQ(j["map"]["finish"]["cones"], 0);
  EXPECT_EQ(j["map"]["finish"]["index_sum4"], 0);
  EXPECT_EQ(j["map"]["finish"]["cones_before_cancellation"].get<int>() - 2 * j["map"]["finish"]["cancelled_dipoles"].get<int>(),
            j["map"]["finish"]["cones"].get<int>());
  for (const char* stage : {"load", "smooth", "finish", "map", "extract", "quality"})
    EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
  quadcage::PolyMeshLoad load = quadcage::loadPolyMesh(cage);
  EXPECT_EQ(static_cast<int>(load.mesh.n_faces()), j["quality"]["faces"].get<int>());
  for (auto f : load.mesh.faces()) EXPECT_EQ(load.mesh.valence(f), 4u);
  // An unknown method is a usage error.
  EXPECT_EQ(remesh(quote(samplePath("torus.obj")) + " -o " + quote(dir + "/x.obj") + " --method lscm", &text), 2);
}

TEST(CliRemesh, AdaptiveSizesAreReportedAndMisuseIsRefused) {
  std::string dir = scratchDir("CliRemeshAdaptive");
  std::string cage = dir + "/kitten_cage.obj", report = dir + "/report.json", text;
  ASSERT_EQ(remesh(quote(samplePath("kitten.obj")) + " -o " + quote(cage) + " --faces 800 --adaptive 3 --report " +
                       quote(report),
                   &text),
            0)
      << text;
  nlohmann::json j = nlohmann::json::parse(readFile(report));
  EXPECT_EQ(j["quality"]["non_quads"], 0);
  EXPECT_EQ(j["map"]["adaptive"]["max_ratio"], 3.0);
  const double smallest = j["map"]["adaptive"]["smallest_edge_factor"], largest = j["map"]["adaptive"]["largest_edge_factor"];
  EXPECT_LT(smallest, 1.0);
  EXPECT_GT(largest, 1.0);
  EXPECT_LE(largest / smallest, 3.0 + 1e-9);
  // Below 1, with a session (local remeshing keeps one size) or the smooth method: usage
  // errors, and nothing is written.
  const std::string out = dir + "/never.obj";
  EXPECT_EQ(remesh(quote(samplePath("kitten.obj")) + " -o " + quote(out) + " --adaptive 0.5", &text), 2) << text;
  EXPECT_EQ(remesh(quote(samplePath("kitten.obj")) + " -o " + quote(out) + " --adaptive 2 --save-session " +
                       quote(dir + "/s.qcs"),
                   &text),
            2)
      << text;
  EXPECT_NE(text.find("--adaptive"), std::string::npos) << text;
  EXPECT_EQ(remesh(quote(samplePath("kitten.obj")) + " -o " + quote(out) + " --adaptive 2 --method smooth", &text), 2)
      << text;
  EXPECT_FALSE(fileExists(out));
  EXPECT_FALSE(fileExists(dir + "/s.qcs"));
}

TEST(CliRemesh, RelaxesNearDegenerateQuadsUnlessNoRelax) {
  std::string dir = scratchDir("CliRemeshRelax");
  const std::string relaxed = dir + "/relaxed.obj", raw = dir + "/raw.obj";
  const std::string relaxedReport = dir + "/relaxed.json", rawReport = dir + "/raw.json";
  std::string text;
  const std::string input = quote(samplePath("camelhead.obj")) + " --faces 2000";
  ASSERT_EQ(remesh(input + " -o " + quote(relaxed) + " --report " + quote(relaxedReport), &text), 0) << text;
  ASSERT_EQ(remesh(input + " -o " + quote(raw) + " --no-relax --report " + quote(rawReport), &text), 0) << text;
  const nlohmann::json a = nlohmann::json::parse(readFile(relaxedReport)), b = nlohmann::json::parse(readFile(rawReport));
  const auto& r = a["relaxation"];
  EXPECT_TRUE(r["enabled"].get<bool>());
  EXPECT_FALSE(b["relaxation"]["enabled"].get<bool>());
  EXPECT_TRUE(a["seconds"].contains("relax"));
  // Before is what the unrelaxed cage has; after is what the written cage has.
  EXPECT_EQ(r["near_degenerate_before"], b["quality"]["near_degenerate_quads"]);
  EXPECT_EQ(r["near_degenerate_after"], a["quality"]["near_degenerate_quads"]);
  EXPECT_LE(r["near_degenerate_after"].get<int>(), r["near_degenerate_before"].get<int>());
  EXPECT_EQ(a["quality"]["faces"], b["quality"]["faces"]);
  EXPECT_LE(a["quality"]["hausdorff"].get<double>(), 1.01 * b["quality"]["hausdorff"].get<double>());
  if (r["near_degenerate_before"].get<int>() == 0) {
    EXPECT_EQ(readFile(relaxed), readFile(raw)) << "nothing to relax: the cage is written as extracted";
    EXPECT_EQ(r["moved_vertices"], 0);
  } else {
    EXPECT_GT(r["moved_vertices"].get<int>(), 0);
  }
}
