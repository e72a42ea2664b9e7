// Quad-mesh quality (QuadMeshQuality) against hand-computed values, and `quadcage stats`.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>

#include "TestMeshes.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"
#include "quality/QuadMeshQuality.h"
#include "subdiv/Subdivision.h"

using namespace quadcage;
using namespace quadcage::test;

namespace {

constexpr double kDeg = 180.0 / M_PI;

// (n x m) quads on [0, sx] x [0, sy] at height z; `move` may displace vertex (i, j).
PolyMesh quadGrid(int n, int m, double sx = 1, double sy = 1, double z = 0,
                  const std::function<Vec3(int, int, Vec3)>& move = nullptr) {
  PolyMesh mesh;
  std::vector<OpenMesh::VertexHandle> v;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) {
      Vec3 p(sx * i / n, sy * j / m, z);
      v.push_back(mesh.add_vertex(move ? move(i, j, p) : p));
    }
  auto id = [&](int i, int j) { return v[static_cast<size_t>(j * (n + 1) + i)]; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) mesh.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return mesh;
}

PolyMesh quadTorus(double R, double r, int nu, int nv) {
  PolyMesh mesh;
  std::vector<OpenMesh::VertexHandle> v;
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      double u = 2 * M_PI * i / nu, w = 2 * M_PI * j / nv;
      v.push_back(mesh.add_vertex(Vec3((R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u), r * std::sin(w))));
    }
  auto id = [&](int i, int j) { return v[static_cast<size_t>(((j + nv) % nv) * nu + (i + nu) % nu)]; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) mesh.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return mesh;
}

PolyMesh cubeCage() { return loadPolyMesh(samplePath("cube_cage.obj")).mesh; }

QuadMeshQualityOptions noDistance() {
  QuadMeshQualityOptions o;
  o.measureDistance = false;
  return o;
}

std::string shellQuote(const std::string& s) { return "'" + s + "'"; }

}  // namespace

TEST(QuadMeshQuality, UnitCubeIsPerfectExceptItsEightCorners) {
  QuadMeshQuality q = measureQuadMeshQuality(cubeCage(), nullptr);
  EXPECT_EQ(q.topology.faces, 6);
  EXPECT_EQ(q.topology.vertices, 8);
  EXPECT_EQ(q.topology.edges, 12);
  EXPECT_EQ(q.nonQuads, 0);
  EXPECT_EQ(q.faceSizeHistogram, (std::map<int, int>{{4, 6}}));
  EXPECT_TRUE(q.topology.manifold);
  EXPECT_EQ(q.topology.components, 1);
  EXPECT_EQ(q.topology.boundaryLoops, 0);
  EXPECT_EQ(q.topology.eulerCharacteristic, 2);
  EXPECT_EQ(q.topology.genus, 0);
  EXPECT_EQ(q.irregularVertices, 8);
  EXPECT_EQ(q.irregularBoundaryVertices, 0);
  EXPECT_EQ(q.valenceHistogramInterior, (std::map<int, int>{{3, 8}}));
  EXPECT_TRUE(q.valenceHistogramBoundary.empty());
  EXPECT_NEAR(q.angleDeviationMax, 0, 1e-9);
  EXPECT_NEAR(q.angleDeviationMean, 0, 1e-9);
  EXPECT_EQ(q.nearDegenerateQuads, 0);
  EXPECT_NEAR(q.scaledJacobianMin, 1, 1e-12);
  EXPECT_NEAR(q.scaledJacobianMean, 1, 1e-12);
  EXPECT_NEAR(q.edgeLengthRelativeStd, 0, 1e-12);
  EXPECT_NEAR(q.edgeLengthMinRatio, 1, 1e-12);
  EXPECT_NEAR(q.edgeLengthMaxRatio, 1, 1e-12);
  EXPECT_FALSE(q.hasDistance);
}

TEST(QuadMeshQuality, SubdividedCubeKeepsEightValenceThreeVertices) {
  for (int level = 1; level <= 3; ++level) {
    PolyMesh refined = subdivide(cubeCage(), {level, false}).mesh;
    QuadMeshQuality q = measureQuadMeshQuality(refined, nullptr);
    const int faces = 6 << (2 * level);
    EXPECT_EQ(q.topology.faces, faces);
    EXPECT_EQ(q.nonQuads, 0);
    EXPECT_EQ(q.topology.genus, 0);
    EXPECT_EQ(q.irregularVertices, 8) << "level " << level;
    // V = F + 2 on a closed genus-0 quad mesh (E = 2F).
    EXPECT_EQ(q.valenceHistogramInterior, (std::map<int, int>{{3, 8}, {4, faces + 2 - 8}})) << "level " << level;
    EXPECT_GT(q.scaledJacobianMin, 0.5);
    EXPECT_GT(q.angleDeviationMax, 1.0);  // no longer a cube of squares
  }
}

TEST(QuadMeshQuality, FlatGridWithOneSkewedVertex) {
  // Vertex (2, 2) of a 4 x 4 grid of unit squares moved by (0.5, 0): in each of its four
  // quads two corners are off by atan(0.5) (one opens, one closes), all others are square.
  PolyMesh grid = quadGrid(4, 4, 4, 4, 0, [](int i, int j, Vec3 p) { return i == 2 && j == 2 ? p + Vec3(0.5, 0, 0) : p; });
  QuadMeshQuality q = measureQuadMeshQuality(grid, nullptr);
  const double skew = std::atan(0.5) * kDeg;  // 26.565 degrees
  EXPECT_NEAR(q.angleDeviationMax, skew, 1e-9);
  EXPECT_NEAR(q.angleDeviationMean, 8 * skew / 64, 1e-9);
  EXPECT_NEAR(q.angleDeviationP95, skew, 1e-9);  // 8 of 64 corners exceed the 95th percentile rank
  EXPECT_EQ(q.nearDegenerateQuads, 0);
  const double sj = std::sin(std::atan(2.0));  // the closed corner: 63.43 degrees
  EXPECT_NEAR(q.scaledJacobianMin, sj, 1e-12);
  EXPECT_NEAR(q.scaledJacobianMean, (12 + 4 * sj) / 16, 1e-12);
  EXPECT_EQ(q.irregularVertices, 0);
  EXPECT_EQ(q.valenceHistogramInterior, (std::map<int, int>{{4, 9}}));
  EXPECT_EQ(q.valenceHistogramBoundary, (std::map<int, int>{{2, 4}, {3, 12}}));
  EXPECT_EQ(q.irregularBoundaryVertices, 4);  // the corners
  EXPECT_EQ(q.topology.boundaryLoops, 1);
  EXPECT_EQ(q.topology.genus, 0);
  // 40 edges: 36 of length 1, at the moved vertex 0.5 and 1.5 across, sqrt(1.25) twice along y.
  const double mean = (36 + 0.5 + 1.5 + 2 * std::sqrt(1.25)) / 40;
  EXPECT_NEAR(q.edgeLengthMinRatio, 0.5 / mean, 1e-12);
  EXPECT_NEAR(q.edgeLengthMaxRatio, 1.5 / mean, 1e-12);

  // Pushed almost onto (3, 3): three quads get a sliver corner and the quad it pokes into
  // turns non-convex, so its scaled Jacobian goes negative.
  PolyMesh folded = quadGrid(4, 4, 4, 4, 0, [](int i, int j, Vec3 p) { return i == 2 && j == 2 ? Vec3(2.95, 2.95, 0) : p; });
  QuadMeshQuality f = measureQuadMeshQuality(folded, nullptr);
  EXPECT_EQ(f.nearDegenerateQuads, 3);
  EXPECT_LT(f.scaledJacobianMin, 0);
  EXPECT_GT(f.angleDeviationMax, 80);
}

TEST(QuadMeshQuality, HistogramCountsTrianglesAndPentagons) {
  // A pentagon, a quad on one of its edges and a triangle on another.
  PolyMesh mesh;
  std::vector<OpenMesh::VertexHandle> v;
  for (int k = 0; k < 5; ++k) v.push_back(mesh.add_vertex(Vec3(std::cos(2 * M_PI * k / 5), std::sin(2 * M_PI * k / 5), 0)));
  auto a = mesh.add_vertex(Vec3(2, -0.5, 0)), b = mesh.add_vertex(Vec3(2, 1, 0)), c = mesh.add_vertex(Vec3(-2, 0, 0));
  mesh.add_face(v);
  mesh.add_face({v[1], v[0], a, b});
  mesh.add_face({v[3], v[2], c});
  QuadMeshQuality q = measureQuadMeshQuality(mesh, nullptr);
  EXPECT_EQ(q.faceSizeHistogram, (std::map<int, int>{{3, 1}, {4, 1}, {5, 1}}));
  EXPECT_EQ(q.nonQuads, 2);
  EXPECT_EQ(q.topology.faces, 3);
  EXPECT_EQ(q.topology.vertices, 8);
  EXPECT_EQ(q.topology.edges, 10);
  EXPECT_EQ(q.topology.genus, 0);
  EXPECT_EQ(q.topology.boundaryLoops, 1);
  EXPECT_GT(q.angleDeviationMax, 0);  // measured on the one quad
}

TEST(QuadMeshQuality, TopologyPerComponent) {
  QuadMeshQuality torus = measureQuadMeshQuality(quadTorus(2, 0.5, 24, 12), nullptr);
  EXPECT_EQ(torus.topology.genus, 1);
  EXPECT_EQ(torus.topology.eulerCharacteristic, 0);
  EXPECT_EQ(torus.topology.boundaryLoops, 0);
  EXPECT_EQ(torus.irregularVertices, 0);
  EXPECT_EQ(torus.valenceHistogramInterior, (std::map<int, int>{{4, 24 * 12}}));

  // A cube and a torus in one mesh: two components, genus 0 + 1.
  PolyMesh both = quadTorus(2, 0.5, 8, 6);
  PolyMesh cube = cubeCage();
  std::vector<OpenMesh::VertexHandle> map;
  for (auto v : cube.vertices()) map.push_back(both.add_vertex(cube.point(v)));
  for (auto f : cube.faces()) {
    std::vector<OpenMesh::VertexHandle> face;
    for (auto v : f.vertices()) face.push_back(map[static_cast<size_t>(v.idx())]);
    both.add_face(face);
  }
  QuadMeshQuality q = measureQuadMeshQuality(both, nullptr);
  EXPECT_EQ(q.topology.components, 2);
  EXPECT_EQ(q.topology.genus, 1);
  EXPECT_EQ(q.topology.eulerCharacteristic, 2);

  // An annulus (a grid closed around one direction): two boundary loops, genus 0.
  PolyMesh annulus = quadGrid(12, 3, 1, 1, 0, [](int i, int j, Vec3) {
    double a = 2 * M_PI * (i % 12) / 12, r = 1 + j * 0.25;
    return Vec3(r * std::cos(a), r * std::sin(a), 0);
  });
  // quadGrid added i = 12 as separate vertices: rebuild with shared ones instead.
  PolyMesh ring;
  std::vector<OpenMesh::VertexHandle> rv;
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i < 12; ++i) rv.push_back(ring.add_vertex(annulus.point(annulus.vertex_handle(static_cast<unsigned>(j * 13 + i)))));
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 12; ++i)
      ring.add_face({rv[j * 12 + i], rv[j * 12 + (i + 1) % 12], rv[(j + 1) * 12 + (i + 1) % 12], rv[(j + 1) * 12 + i]});
  QuadMeshQuality r = measureQuadMeshQuality(ring, nullptr);
  EXPECT_EQ(r.topology.boundaryLoops, 2);
  EXPECT_EQ(r.topology.genus, 0);
  EXPECT_EQ(r.topology.components, 1);
  EXPECT_EQ(r.irregularBoundaryVertices, 0);  // every boundary vertex has valence 3
}

TEST(QuadMeshQuality, NonManifoldVertexIsReported) {
  // Two quads touching at one vertex (OpenMesh accepts this bow-tie).
  PolyMesh mesh;
  std::vector<OpenMesh::VertexHandle> v;
  for (Vec3 p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0), Vec3(0, -1, 0)})
    v.push_back(mesh.add_vertex(p));
  ASSERT_TRUE(mesh.add_face({v[0], v[1], v[2], v[3]}).is_valid());
  ASSERT_TRUE(mesh.add_face({v[0], v[4], v[5], v[6]}).is_valid());
  QuadMeshQuality q = measureQuadMeshQuality(mesh, nullptr);
  EXPECT_FALSE(q.topology.manifold);
  EXPECT_EQ(q.topology.genus, -1);
  EXPECT_EQ(q.nonQuads, 0);
}

TEST(QuadMeshQuality, HausdorffOfAnOffsetSquare) {
  const double d = 0.05;
  TriMesh reference = makeGridPatch(5);  // the unit square, z = 0
  PolyMesh quads = quadGrid(4, 4, 1, 1, d);
  QuadMeshQuality q = measureQuadMeshQuality(quads, &reference);
  ASSERT_TRUE(q.hasDistance);
  const double expected = d / std::sqrt(2.0);  // the reference's diagonal is sqrt(2)
  EXPECT_NEAR(q.referenceBboxDiagonal, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(q.hausdorff, expected, 1e-3 * expected);
  EXPECT_NEAR(q.hausdorffQuadsToReference, expected, 1e-3 * expected);
  EXPECT_NEAR(q.hausdorffReferenceToQuads, expected, 1e-3 * expected);
  EXPECT_NEAR(q.rms, expected, 1e-3 * expected);
  EXPECT_EQ(q.referenceTopology.genus, 0);
  EXPECT_EQ(q.referenceTopology.boundaryLoops, 1);
}

TEST(QuadMeshQuality, OneSidedDistancesDifferWhenTheReferenceIsLarger) {
  // Reference [0,2] x [0,1], quads [0,1]^2: every quad point lies on the reference, but
  // the reference's far edge is 1 away from the quads; on half the reference the squared
  // distance is (x - 1)^2, so the RMS is sqrt(1/6). Diagonal sqrt(5).
  TriMesh reference = makeGridPatch(4);
  for (auto v : reference.vertices()) reference.point(v)[0] *= 2;
  QuadMeshQuality q = measureQuadMeshQuality(quadGrid(3, 3), &reference);
  const double diagonal = std::sqrt(5.0);
  EXPECT_NEAR(q.hausdorffQuadsToReference, 0, 1e-12);
  EXPECT_NEAR(q.hausdorffReferenceToQuads, 1 / diagonal, 1e-12);  // vertex (2, y) is sampled exactly
  EXPECT_DOUBLE_EQ(q.hausdorff, q.hausdorffReferenceToQuads);
  EXPECT_NEAR(q.rmsReferenceToQuads, std::sqrt(1.0 / 6.0) / diagonal, 0.02 * std::sqrt(1.0 / 6.0) / diagonal);
  EXPECT_NEAR(q.rmsQuadsToReference, 0, 1e-12);
  EXPECT_DOUBLE_EQ(q.rms, q.rmsReferenceToQuads);
}

TEST(QuadMeshQuality, DistancesAreDeterministicAcrossThreadCounts) {
  TriMesh reference = makeCubeSurface(6, true);  // the unit sphere
  PolyMesh quads = subdivide(cubeCage(), {3, true}).mesh;
  QuadMeshQualityOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.samplesPerSurface = two.samplesPerSurface = 20000;
  QuadMeshQuality a = measureQuadMeshQuality(quads, &reference, one);
  QuadMeshQuality b = measureQuadMeshQuality(quads, &reference, two);
  QuadMeshQuality c = measureQuadMeshQuality(quads, &reference, two);
  EXPECT_GT(a.hausdorff, 0.01);
  EXPECT_EQ(a.hausdorff, b.hausdorff);
  EXPECT_EQ(a.rms, b.rms);
  EXPECT_EQ(b.rmsQuadsToReference, c.rmsQuadsToReference);
  EXPECT_EQ(b.rmsReferenceToQuads, c.rmsReferenceToQuads);
  // measureDistance = false skips them even with a reference.
  EXPECT_FALSE(measureQuadMeshQuality(quads, &reference, noDistance()).hasDistance);
}

// Morton-ordered queries (the default) give every one-sided distance of the sampling
// order bit for bit, with one thread and with two.
TEST(QuadMeshQuality, SpatialQueryOrderGivesTheSameDistancesBitForBit) {
  TriMesh reference = makeCubeSurface(6, true);  // the unit sphere
  PolyMesh quads = subdivide(cubeCage(), {2, true}).mesh;
  for (int threads : {1, 2}) {
    QuadMeshQualityOptions sampled, spatial;
    sampled.threads = spatial.threads = threads;
    sampled.samplesPerSurface = spatial.samplesPerSurface = 30000;
    sampled.spatialQueryOrder = false;
    spatial.spatialQueryOrder = true;
    QuadMeshQuality a = measureQuadMeshQuality(quads, &reference, sampled);
    QuadMeshQuality b = measureQuadMeshQuality(quads, &reference, spatial);
    ASSERT_TRUE(a.hasDistance && b.hasDistance);
    EXPECT_GT(a.hausdorff, 0.01);
    EXPECT_EQ(a.hausdorffQuadsToReference, b.hausdorffQuadsToReference);
    EXPECT_EQ(a.hausdorffReferenceToQuads, b.hausdorffReferenceToQuads);
    EXPECT_EQ(a.rmsQuadsToReference, b.rmsQuadsToReference);
    EXPECT_EQ(a.rmsReferenceToQuads, b.rmsReferenceToQuads);
  }
}

namespace {
nlohmann::json statsJson(const std::string& args, int* code = nullptr) {
  std::string out;
  int status = runCommand(shellQuote(cliPath()) + " stats --json " + args + " 2>/dev/null", &out);
  if (code) *code = status;
  return nlohmann::json::parse(out);
}
}  // namespace

TEST(CliStats, CubeCageJson) {
  nlohmann::json j = statsJson(shellQuote(samplePath("cube_cage.obj")));
  for (const char* key : {"faces", "vertices", "non_quads", "face_size_histogram", "manifold", "genus", "boundary_loops",
                          "components", "valence_histogram", "irregular_vertices", "angle_deviation",
                          "near_degenerate_quads", "scaled_jacobian", "edge_length", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["non_quads"], 0);
  EXPECT_EQ(j["faces"], 6);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_EQ(j["irregular_vertices"], 8);
  EXPECT_EQ(j["face_size_histogram"]["4"], 6);
  EXPECT_EQ(j["valence_histogram"]["interior"]["3"], 8);
  EXPECT_DOUBLE_EQ(j["scaled_jacobian"]["min"].get<double>(), 1.0);
  EXPECT_FALSE(j.contains("hausdorff"));
}

TEST(CliStats, ReferenceAddsDistances) {
  // The cube cage against itself triangulated: the same surface.
  std::string dir = scratchDir("CliStatsReference");
  std::string tri = dir + "/cube_tri.obj";
  writeMesh(loadTriMesh(samplePath("cube_cage.obj")).mesh, tri);
  int code = -1;
  nlohmann::json j = statsJson(shellQuote(samplePath("cube_cage.obj")) + " --reference " + shellQuote(tri), &code);
  EXPECT_EQ(code, 0);
  for (const char* key : {"genus_reference", "boundary_loops_reference", "hausdorff", "rms",
                          "hausdorff_quads_to_reference", "hausdorff_reference_to_quads"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["genus_reference"], 0);
  EXPECT_EQ(j["boundary_loops_reference"], 0);
  EXPECT_LT(j["hausdorff"].get<double>(), 1e-12);
  // The table names the distances too.
  std::string out;
  EXPECT_EQ(runCommand(shellQuote(cliPath()) + " stats " + shellQuote(samplePath("cube_cage.obj")) + " --reference " +
                           shellQuote(tri),
                       &out),
            0);
  EXPECT_NE(out.find("Hausdorff"), std::string::npos) << out;
}

TEST(CliStats, BadInputExitsOneNamingTheFile) {
  std::string dir = scratchDir("CliStatsBad");
  std::string missing = dir + "/missing_quads.obj";
  std::string out;
  EXPECT_EQ(runCommand(shellQuote(cliPath()) + " stats " + shellQuote(missing), &out), 1);
  EXPECT_NE(out.find(missing), std::string::npos) << out;
  EXPECT_NE(out.find("not found"), std::string::npos) << out;
  // A missing reference names the reference.
  std::string missingReference = dir + "/missing_reference.obj";
  EXPECT_EQ(runCommand(shellQuote(cliPath()) + " stats " + shellQuote(samplePath("cube_cage.obj")) + " --reference " +
                           shellQuote(missingReference),
                       &out),
            1);
  EXPECT_NE(out.find(missingReference), std::string::npos) << out;
  // Non-manifold quads are refused by the loader.
  std::string bowtie = dir + "/bowtie.obj";
  writeFile(bowtie, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0 0\nv -1 -1 0\nv 0 -1 0\nf 1 2 3 4\nf 1 5 6 7\n");
  EXPECT_EQ(runCommand(shellQuote(cliPath()) + " stats " + shellQuote(bowtie), &out), 1);
  EXPECT_NE(out.find("non-manifold"), std::string::npos) << out;
  EXPECT_NE(out.find(bowtie), std::string::npos) << out;
}
