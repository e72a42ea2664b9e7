// quadcage remesh --save-session and quadcage comb end to end through the CLI: the
// round trip (session -> comb --json -> new session and exported pure-quad cage), the
// JSON fields, exit codes, and bad input refused with a message and no file written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "session/SessionFile.h"

using namespace quadcage::test;

namespace {
std::string quote(const std::string& s) { return "'" + s + "'"; }
int cli(const std::string& args, std::string* output = nullptr, bool stdoutOnly = false) {
  return runCommand(quote(cliPath()) + " " + args + (stdoutOnly ? " 2>/dev/null" : " 2>&1"), output);
}
}  // namespace

TEST(CliComb, RemeshSaveSessionCombJsonExport) {
  const std::string dir = scratchDir("CliComb");
  const std::string session = dir + "/spot.qcs", cage = dir + "/spot.obj", next = dir + "/spot2.qcs",
                    combed = dir + "/spot2.obj";
  std::string text;
  ASSERT_EQ(cli("remesh " + quote(samplePath("spot.obj")) + " -o " + quote(cage) + " --faces 2500 -q --save-session " +
                    quote(session),
                &text),
            0)
      << text;
  ASSERT_TRUE(fileExists(session));
  // The session does not change the cage: the pipeline runs on the same numbering.
  ASSERT_EQ(cli("remesh " + quote(samplePath("spot.obj")) + " -o " + quote(dir + "/plain.obj") + " --faces 2500 -q", &text), 0);
  EXPECT_EQ(readFile(dir + "/plain.obj"), readFile(cage));
  const std::string before = readFile(session);
  ASSERT_EQ(cli("comb " + quote(session) + " --stroke " + quote(samplePath("stroke_spot_side.json")) + " -o " +
                    quote(next) + " --export " + quote(combed) + " --json -q",
                &text, true),
            0)
      << text;
  nlohmann::json j = nlohmann::json::parse(text);
  for (const char* key : {"region_faces", "grown", "rolled_back", "message", "seconds"}) EXPECT_TRUE(j.contains(key)) << key;
  for (const char* stage : {"field", "cut", "param", "extraction"}) EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
  EXPECT_FALSE(j["rolled_back"].get<bool>());
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_GT(j["region_faces"].get<int>(), 0);
  EXPECT_GT(j["constrained_faces"].get<int>(), 0);
  EXPECT_EQ(j["user_constraints"], j["constrained_faces"]);
  EXPECT_EQ(j["quads"]["non_quads"], 0);
  EXPECT_EQ(readFile(session), before) << "-o leaves the input session alone";
  quadcage::PolyMeshLoad load = quadcage::loadPolyMesh(combed);
  EXPECT_EQ(static_cast<int>(load.mesh.n_faces()), j["quads"]["faces"].get<int>());
  for (auto f : load.mesh.faces()) EXPECT_EQ(load.mesh.valence(f), 4u);

  // The new session edits on: erase the stroke's constraints in place (no -o).
  ASSERT_EQ(cli("comb " + quote(next) + " --stroke " + quote(samplePath("stroke_spot_side.json")) +
                    " --brush erase --radius 0.2 --json -q",
                &text, true),
            0)
      << text;
  j = nlohmann::json::parse(text);
  EXPECT_GT(j["cleared_constraints"].get<int>(), 0);
  EXPECT_EQ(j["user_constraints"], 0);
  EXPECT_EQ(j["output"], next);
}

TEST(CliComb, KittenSampleStroke) {
  const std::string dir = scratchDir("CliCombKitten");
  const std::string session = dir + "/kitten.qcs";
  std::string text;
  ASSERT_EQ(cli("remesh " + quote(samplePath("kitten.obj")) + " -o " + quote(dir + "/k.obj") +
                    " -q --save-session " + quote(session),
                &text),
            0)
      << text;
  ASSERT_EQ(cli("comb " + quote(session) + " --stroke " + quote(samplePath("stroke_kitten_back.json")) + " --json -q",
                &text, true),
            0)
      << text;
  nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_DOUBLE_EQ(j["radius"].get<double>(), 25.0) << "the stroke file's radius";
  EXPECT_EQ(j["quads"]["non_quads"], 0);
}

TEST(CliComb, BadInputFailsCleanly) {
  const std::string dir = scratchDir("CliCombBad");
  const std::string session = dir + "/torus.qcs", out = dir + "/out.qcs", stroke = dir + "/stroke.json";
  std::string text;
  ASSERT_EQ(cli("remesh " + quote(samplePath("torus.obj")) + " -o " + quote(dir + "/t.obj") +
                    " --faces 600 -q --save-session " + quote(session),
                &text),
            0)
      << text;
  writeFile(stroke, "{\"points\": [[2.9, 0, 0.5], [2.8, 0.3, 0.55], [2.7, 0.6, 0.6]]}");
  auto comb = [&](const std::string& sessionPath, const std::string& strokePath, const std::string& extra = "") {
    return cli("comb " + quote(sessionPath) + " --stroke " + quote(strokePath) + " -o " + quote(out) + " " + extra, &text);
  };
  // Not JSON, no points, a bad point, a single point, a bad radius.
  for (const char* bad : {"{\"points\": [[0,0,0], [1,", "{\"radius\": 2}", "{\"points\": [[0,0,0], [1,\"a\",0]]}",
                          "{\"points\": [[0,0,0]]}", "{\"points\": [[0,0,0],[1,0,0]], \"radius\": -1}"}) {
    writeFile(dir + "/bad.json", bad);
    EXPECT_EQ(comb(session, dir + "/bad.json"), 1) << bad << ": " << text;
    EXPECT_NE(text.find("bad.json"), std::string::npos) << text;
    EXPECT_FALSE(fileExists(out)) << bad;
  }
  // A missing, a damaged and a foreign session.
  EXPECT_EQ(comb(dir + "/missing.qcs", stroke), 1) << text;
  EXPECT_NE(text.find("missing.qcs"), std::string::npos) << text;
  std::string bytes = readFile(session);
  writeFile(dir + "/cut.qcs", bytes.substr(0, bytes.size() - 100));
  EXPECT_EQ(comb(dir + "/cut.qcs", stroke), 1) << text;
  EXPECT_NE(text.find("truncated"), std::string::npos) << text;
  EXPECT_EQ(comb(samplePath("torus.obj"), stroke), 1) << text;
  EXPECT_NE(text.find("not a quadcage session"), std::string::npos) << text;
  EXPECT_FALSE(fileExists(out));
  // Usage errors.
  EXPECT_EQ(comb(session, stroke, "--export " + quote(dir + "/x.xyz")), 2) << text;
  EXPECT_EQ(comb(session, stroke, "--keep --clear"), 2) << text;
  EXPECT_EQ(comb(session, stroke, "--radius 0"), 2) << text;
  EXPECT_EQ(cli("comb " + quote(session), &text), 2) << "--stroke is required";
  EXPECT_EQ(cli("remesh " + quote(samplePath("torus.obj")) + " -o " + quote(dir + "/s.obj") +
                    " --method smooth --save-session " + quote(dir + "/s.qcs"),
                &text),
            2)
      << text;
  EXPECT_FALSE(fileExists(out));
  // After all the refused runs, the same session and a good stroke write -o.
  EXPECT_EQ(comb(session, stroke, "-q"), 0) << text;
  EXPECT_TRUE(fileExists(out));
}

// remesh --cancel-pairs with --save-session: the session holds the cancelled field (the
// report's singularities), the distance and the zero targets, which a comb then keeps.
TEST(CliComb, RemeshSaveSessionKeepsThePairCancellation) {
  const std::string dir = scratchDir("CliCombCancel");
  const std::string session = dir + "/spot.qcs", cage = dir + "/spot.obj", report = dir + "/r.json";
  std::string text;
  ASSERT_EQ(cli("remesh " + quote(samplePath("spot.obj")) + " -o " + quote(cage) +
                    " --faces 2500 --cancel-pairs 3 -q --report " + quote(report) + " --save-session " + quote(session),
                &text),
            0)
      << text;
  const nlohmann::json j = nlohmann::json::parse(readFile(report));
  ASSERT_GT(j["map"]["cancelled_pairs"].get<int>(), 0);
  const quadcage::Session s = quadcage::loadSession(session);
  EXPECT_EQ(s.settings.cancelPairs, 3);
  EXPECT_FALSE(s.cancellationTargets.empty());
  EXPECT_EQ(static_cast<int>(s.state.singularVertices.size()), j["singularities"].get<int>());
  for (const quadcage::IndexTarget& t : s.cancellationTargets)
    EXPECT_NE(quadcage::findIndexTarget(s.state.constraints.indexTargets, t.vertex), nullptr) << t.vertex;
  // The same pipeline as a session created in the library with the same settings.
  quadcage::SessionSettings settings;
  settings.targetFaces = 2500;
  settings.cancelPairs = 3;
  const quadcage::Session created = quadcage::createSession(quadcage::loadTriMesh(samplePath("spot.obj")).mesh, settings);
  EXPECT_EQ(created.state.singularVertices, s.state.singularVertices);
  EXPECT_EQ(quadcage::serializeSession(created), readFile(session));
}
