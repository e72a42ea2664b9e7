// quadcage edit end to end through the CLI: pin and a move with --json (fields,
// snapped point, the written session has the singularity at the new vertex, the
// exported cage is pure quads), and bad input: a vertex id outside the mesh, a vertex
// that is not a singularity, two operations, a missing or damaged session; each with
// its exit code and message and no output file written.
#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "TestPaths.h"
#include "edit/SurfacePaths.h"
#include "mesh/MeshIO.h"
#include "session/SessionFile.h"

using namespace quadcage::test;
using quadcage::Session;

namespace {
std::string quote(const std::string& s) { return "'" + s + "'"; }
int cli(const std::string& args, std::string* output = nullptr, bool stdoutOnly = false) {
  return runCommand(quote(cliPath()) + " " + args + (stdoutOnly ? " 2>/dev/null" : " 2>&1"), output);
}
int index4(const Session& s, int v) { return quadcage::vertexIndex4(s.mesh, s.geometry, s.state.field, v); }
}  // namespace

TEST(CliEdit, PinMoveJsonAndBadInput) {
  const std::string dir = scratchDir("CliEdit");
  const std::string session = dir + "/spot.qcs", pinned = dir + "/pinned.qcs", moved = dir + "/moved.qcs",
                    cage = dir + "/moved.obj", out = dir + "/out.qcs";
  std::string text;
  ASSERT_EQ(cli("remesh " + quote(samplePath("spot.obj")) + " -o " + quote(dir + "/spot.obj") +
                    " --faces 1200 -q --save-session " + quote(session),
                &text),
            0)
      << text;
  const std::string original = readFile(session);
  ASSERT_EQ(cli("edit " + quote(session) + " --pin -o " + quote(pinned) + " --json -q", &text, true), 0) << text;
  nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_EQ(j["operation"], "pin");
  EXPECT_GT(j["pinned"].get<int>(), 0);
  EXPECT_EQ(j["index_targets"], j["pinned"]) << "the user's targets: the pins, not the pair cancellation's";
  EXPECT_EQ(readFile(session), original) << "-o leaves the input alone";
  {
    const Session p = quadcage::loadSession(pinned);
    EXPECT_EQ(j["cancellation_targets"].get<size_t>(), quadcage::standingCancellationTargets(p).size());
    EXPECT_EQ(j["cancellation_targets"].get<size_t>(), p.cancellationTargets.size());
    EXPECT_EQ(j["index_targets"].get<size_t>() + j["cancellation_targets"].get<size_t>(),
              p.state.constraints.indexTargets.size());
  }

  // A move of a valence-5 singularity, the source given as a point near it.
  Session s = quadcage::loadSession(session);
  int a = -1;
  for (int v : s.state.singularVertices)
    if (!s.geometry.boundaryVertex[v] && index4(s, v) == -1) a = v;
  ASSERT_GE(a, 0);
  const double h = 1.0 / s.state.map.scale;
  const std::vector<double> d = quadcage::edgeDistances(s.mesh, a, 3 * h);
  int b = -1;
  for (auto v : s.mesh.vertices())
    if (d[v.idx()] >= 2 * h && d[v.idx()] <= 3 * h && index4(s, v.idx()) == 0 && b < 0) b = v.idx();
  ASSERT_GE(b, 0);
  const quadcage::Vec3 p = s.mesh.point(s.mesh.vertex_handle(a)) + quadcage::Vec3(1e-4, 0, 0);
  char point[128];
  std::snprintf(point, sizeof point, "%.9g,%.9g,%.9g", p[0], p[1], p[2]);
  ASSERT_EQ(cli("edit " + quote(session) + " --move-singularity " + point + " " + std::to_string(b) + " -o " +
                    quote(moved) + " --export " + quote(cage) + " --json -q",
                &text, true),
            0)
      << text;
  j = nlohmann::json::parse(text);
  for (const char* key : {"region_faces", "grown", "rolled_back", "message", "seconds", "targets", "vertices"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* stage : {"region", "field", "cut", "param", "extraction", "validation"})
    EXPECT_TRUE(j["seconds"].contains(stage)) << stage;
  EXPECT_EQ(j["operation"], "move-singularity");
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_FALSE(j["rolled_back"].get<bool>());
  EXPECT_GT(j["region_faces"].get<int>(), 0);
  EXPECT_EQ(j["vertices"][0]["vertex"], a) << "the point snapped to the singularity";
  EXPECT_NEAR(j["vertices"][0]["snap_distance"].get<double>(), 1e-4, 1e-9);
  EXPECT_EQ(j["quads"]["non_quads"], 0);
  Session next = quadcage::loadSession(moved);
  EXPECT_EQ(index4(next, b), -1);
  EXPECT_EQ(index4(next, a), 0);
  quadcage::PolyMeshLoad load = quadcage::loadPolyMesh(cage);
  EXPECT_EQ(static_cast<int>(load.mesh.n_faces()), j["quads"]["faces"].get<int>());
  for (auto f : load.mesh.faces()) ASSERT_EQ(load.mesh.valence(f), 4u);

  auto edit = [&](const std::string& sessionPath, const std::string& args) {
    return cli("edit " + quote(sessionPath) + " " + args + " -o " + quote(out), &text);
  };
  // Usage: a vertex outside the mesh, a regular vertex where a singularity is needed,
  // a singularity where a regular vertex is needed, two operations, not a vertex.
  EXPECT_EQ(edit(session, "--move-singularity 99999999 " + std::to_string(b)), 2) << text;
  EXPECT_NE(text.find("no vertex 99999999"), std::string::npos) << text;
  EXPECT_EQ(edit(session, "--move-singularity " + std::to_string(b) + " " + std::to_string(a)), 2) << text;
  EXPECT_NE(text.find("not a singularity"), std::string::npos) << text;
  EXPECT_EQ(edit(session, "--split " + std::to_string(a)), 2) << text;
  EXPECT_NE(text.find("1/2"), std::string::npos) << text;
  EXPECT_EQ(edit(session, "--pin --unpin"), 2) << text;
  EXPECT_EQ(edit(session, "--merge 1,x"), 2) << text;
  EXPECT_EQ(edit(session, ""), 2) << text;
  // Bad input: missing, damaged, foreign sessions.
  EXPECT_EQ(edit(dir + "/missing.qcs", "--pin"), 1) << text;
  EXPECT_NE(text.find("missing.qcs"), std::string::npos) << text;
  writeFile(dir + "/cut.qcs", original.substr(0, original.size() - 100));
  EXPECT_EQ(edit(dir + "/cut.qcs", "--pin"), 1) << text;
  EXPECT_NE(text.find("truncated"), std::string::npos) << text;
  EXPECT_EQ(edit(samplePath("spot.obj"), "--pin"), 1) << text;
  EXPECT_NE(text.find("not a quadcage session"), std::string::npos) << text;
  EXPECT_FALSE(fileExists(out));
  EXPECT_EQ(readFile(session), original);
}
