// Mesh loading and validation: samples give the topology of shared/meshes/SOURCES.md,
// and every kind of bad input is refused or repaired as documented.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

#include "TestPaths.h"
#include "io/AtomicFile.h"
#include "mesh/MeshError.h"
#include "mesh/MeshIO.h"
#include "mesh/SoupAnalysis.h"

using namespace quadcage;
using quadcage::test::samplePath;
using quadcage::test::scratchDir;
using quadcage::test::writeFile;

namespace {

struct SampleTopology {
  const char* file;
  int64_t vertices, faces, eulerCharacteristic, genus, boundaryLoops;
};

class SampleValidation : public ::testing::TestWithParam<SampleTopology> {};

TEST_P(SampleValidation, MatchesPublishedTopology) {
  const SampleTopology& expected = GetParam();
  TriMeshLoad load = loadTriMesh(samplePath(expected.file));
  const ValidationReport& r = load.report;
  EXPECT_EQ(r.vertices, expected.vertices);
  EXPECT_EQ(r.faces, expected.faces);
  EXPECT_EQ(r.eulerCharacteristic, expected.eulerCharacteristic);
  EXPECT_EQ(r.genus, expected.genus);
  EXPECT_EQ(r.boundaryLoops, expected.boundaryLoops);
  EXPECT_EQ(r.components, 1);
  EXPECT_TRUE(r.manifold);
  EXPECT_TRUE(r.orientable);
  EXPECT_FALSE(r.hasErrors());
  EXPECT_EQ(static_cast<int64_t>(load.mesh.n_vertices()), expected.vertices);
  EXPECT_EQ(static_cast<int64_t>(load.mesh.n_faces()), expected.faces);
  // The OpenMesh mesh has the same topology as the report says.
  int64_t chi = static_cast<int64_t>(load.mesh.n_vertices()) - static_cast<int64_t>(load.mesh.n_edges()) +
                static_cast<int64_t>(load.mesh.n_faces());
  EXPECT_EQ(chi, expected.eulerCharacteristic);
}

INSTANTIATE_TEST_SUITE_P(Samples, SampleValidation,
                         ::testing::Values(SampleTopology{"bob_small.obj", 250, 500, 0, 1, 0},
                                           SampleTopology{"kitten.obj", 1850, 3700, 0, 1, 0},
                                           SampleTopology{"torus.obj", 2304, 4608, 0, 1, 0},
                                           SampleTopology{"spot.obj", 2930, 5856, 2, 0, 0},
                                           SampleTopology{"fertility.obj", 4494, 9000, -6, 4, 0},
                                           SampleTopology{"fandisk.obj", 6475, 12946, 2, 0, 0},
                                           SampleTopology{"camelhead.obj", 11381, 22704, 1, 0, 1}),
                         [](const auto& info) {
                           std::string name = info.param.file;
                           return name.substr(0, name.find('.'));
                         });

std::string writeTemp(const std::string& test, const std::string& name, const std::string& content) {
  std::string path = scratchDir(test) + "/" + name;
  writeFile(path, content);
  return path;
}

MeshErrorKind loadErrorKind(const std::string& path) {
  try {
    loadTriMesh(path);
  } catch (const MeshError& e) {
    // One line that names the file.
    std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_NE(message.find(path), std::string::npos) << message;
    return e.kind();
  }
  ADD_FAILURE() << "no error for " << path;
  return MeshErrorKind::WriteFailed;
}

}  // namespace

TEST(MeshLoad, MissingFile) { EXPECT_EQ(loadErrorKind("/nonexistent/quadcage/mesh.obj"), MeshErrorKind::FileNotFound); }

TEST(MeshLoad, UnknownExtension) {
  EXPECT_EQ(loadErrorKind(writeTemp("UnknownExtension", "mesh.xyz", "v 0 0 0\n")), MeshErrorKind::UnknownFormat);
}

TEST(MeshLoad, EmptyFile) { EXPECT_EQ(loadErrorKind(writeTemp("EmptyFile", "empty.obj", "")), MeshErrorKind::Empty); }

TEST(MeshLoad, FileWithoutFaces) {
  EXPECT_EQ(loadErrorKind(writeTemp("FileWithoutFaces", "points.obj", "v 0 0 0\nv 1 0 0\n")), MeshErrorKind::Empty);
}

TEST(MeshLoad, NaNCoordinate) {
  std::string path = writeTemp("NaN", "nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 1\nf 1 2 3\nf 1 3 4\n");
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::NonFiniteCoordinate);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  ASSERT_NE(report.find(ProblemKind::NonFiniteCoordinate), nullptr);
  EXPECT_EQ(report.find(ProblemKind::NonFiniteCoordinate)->firstIndex, 3);
}

TEST(MeshLoad, InfinityInBinaryPly) {
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string body;
  auto put = [&](const void* data, size_t n) { body.append(static_cast<const char*>(data), n); };
  float p[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, std::numeric_limits<float>::infinity(), 0}};
  for (auto& v : p) put(v, sizeof(v));
  unsigned char n = 3;
  int face[3] = {0, 1, 2};
  put(&n, 1);
  put(face, sizeof(face));
  std::string path = writeTemp("InfPly", "inf.ply", header + body);
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::NonFiniteCoordinate);
  EXPECT_EQ(validateSoup(readPolygonSoup(path)).find(ProblemKind::NonFiniteCoordinate)->firstIndex, 2);
}

TEST(MeshLoad, TruncatedObjFaceIndexPastEnd) {
  std::string path = writeTemp("Truncated", "trunc.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 7\n");
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::IndexOutOfRange);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  EXPECT_EQ(report.find(ProblemKind::IndexOutOfRange)->firstIndex, 1);
}

TEST(MeshLoad, TruncatedOff) {
  // OpenMesh's reader returns uninitialised face indices here: the line count catches it.
  std::string path = writeTemp("TruncatedOff", "trunc.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n");
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::Unreadable);
  // A comment and a blank line do not count; one face missing.
  std::string cut =
      writeTemp("TruncatedOffComment", "trunc.off", "OFF\n3 2 0\n# comment\n0 0 0\n\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(loadErrorKind(cut), MeshErrorKind::Unreadable);
  // Counts on the keyword line: OpenMesh would read the first vertex as the counts.
  std::string inlineCounts =
      writeTemp("OffInlineCounts", "inline.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(loadErrorKind(inlineCounts), MeshErrorKind::Unreadable);
  // Complete, it loads.
  std::string whole = writeTemp("CompleteOff", "whole.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(loadTriMesh(whole).mesh.n_faces(), 1u);
}

TEST(MeshLoad, NonManifoldEdgeIsReportedNotDropped) {
  // Three faces on edge (0,1): OpenMesh alone would silently drop the third.
  std::string path = writeTemp("NonManifoldEdge", "nme.obj",
                               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::NonManifoldEdge);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  EXPECT_EQ(report.fileFaces, 3);
  EXPECT_EQ(report.faces, 3);
  EXPECT_FALSE(report.manifold);
  ASSERT_NE(report.find(ProblemKind::NonManifoldEdge), nullptr);
  EXPECT_EQ(report.find(ProblemKind::NonManifoldEdge)->count, 1);
}

TEST(MeshLoad, BowTieVertex) {
  std::string path =
      writeTemp("BowTie", "bowtie.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n");
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::NonManifoldVertex);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  ASSERT_NE(report.find(ProblemKind::NonManifoldVertex), nullptr);
  EXPECT_EQ(report.find(ProblemKind::NonManifoldVertex)->firstIndex, 0);
  EXPECT_FALSE(report.manifold);
}

TEST(MeshLoad, RepeatedIndexFace) {
  std::string path = writeTemp("Degenerate", "degen.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 4\n");
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::DegenerateFace);
}

TEST(MeshLoad, DuplicateFace) {
  std::string path = writeTemp("Duplicate", "dup.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 2 3 1\n");
  EXPECT_EQ(loadErrorKind(path), MeshErrorKind::DuplicateFace);
}

TEST(MeshLoad, PolygonsAreTriangulatedAndSaid) {
  std::string path = writeTemp("Polygons", "quads.obj",
                               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 3 0.5 0\n"
                               "f 1 2 3 4\nf 2 5 7 6 3\n");
  TriMeshLoad load = loadTriMesh(path);
  EXPECT_EQ(load.mesh.n_faces(), 5u);  // 2 + 3 triangles
  ASSERT_NE(load.report.find(ProblemKind::Polygon), nullptr);
  EXPECT_EQ(load.report.find(ProblemKind::Polygon)->count, 2);
  ASSERT_FALSE(load.repairs.empty());
  EXPECT_NE(load.repairs.front().find("triangulated 2 polygon"), std::string::npos);
  EXPECT_EQ(load.report.boundaryLoops, 1);
  EXPECT_EQ(load.report.eulerCharacteristic, 1);
  // Triangulation keeps the polygon's orientation: all normals point to +z.
  for (auto f : load.mesh.faces()) {
    auto h = load.mesh.halfedge_handle(f);
    Vec3 a = load.mesh.point(load.mesh.from_vertex_handle(h));
    Vec3 b = load.mesh.point(load.mesh.to_vertex_handle(h));
    Vec3 c = load.mesh.point(load.mesh.to_vertex_handle(load.mesh.next_halfedge_handle(h)));
    EXPECT_GT(cross(b - a, c - a)[2], 0);
  }
  // The PolyMesh loader keeps them.
  PolyMeshLoad poly = loadPolyMesh(path);
  EXPECT_EQ(poly.mesh.n_faces(), 2u);
}

TEST(MeshLoad, NonConvexPolygonEarClipping) {
  // An L-shaped hexagon: a fan from vertex 0 would produce a triangle outside it.
  PolygonSoup soup;
  soup.positions = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  auto tris = triangulatePolygon({0, 1, 2, 3, 4, 5}, soup.positions);
  ASSERT_EQ(tris.size(), 4u);
  double area = 0;
  for (const auto& t : tris) {
    const auto &a = soup.positions[t[0]], &b = soup.positions[t[1]], &c = soup.positions[t[2]];
    double signedArea = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    EXPECT_GT(signedArea, 0);
    area += signedArea;
  }
  EXPECT_DOUBLE_EQ(area, 3.0);
}

TEST(MeshLoad, ZeroAreaFaceIsReported) {
  std::string path = writeTemp("ZeroArea", "zero.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n");
  TriMeshLoad load = loadTriMesh(path);
  const MeshProblem* zero = load.report.find(ProblemKind::ZeroAreaFace);
  ASSERT_NE(zero, nullptr);
  EXPECT_EQ(zero->count, 1);
  EXPECT_EQ(zero->firstIndex, 0);
  EXPECT_EQ(zero->severity, Severity::Warning);
}

TEST(MeshLoad, InconsistentOrientationIsRepaired) {
  std::string path = writeTemp("Orientation", "flip.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n");
  TriMeshLoad load = loadTriMesh(path);
  EXPECT_EQ(load.mesh.n_faces(), 2u);
  const MeshProblem* p = load.report.find(ProblemKind::InconsistentOrientation);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 1);
  EXPECT_EQ(p->severity, Severity::Repaired);
  EXPECT_EQ(load.report.boundaryLoops, 1);
}

TEST(MeshLoad, MoebiusStripIsNonOrientable) {
  // Three quads t_i b_i t_{i+1} b_{i+1} around a loop (vertices t0 b0 t1 b1 t2 b2 = 1..6);
  // the closing quad either keeps the sides (annulus) or swaps them (half twist).
  const std::string vertices = "v 1 0 1\nv 1 0 -1\nv -0.5 0.87 1\nv -0.5 0.87 -1\nv -0.5 -0.87 1\nv -0.5 -0.87 -1\n";
  const std::string sides = "f 1 2 4\nf 1 4 3\nf 3 4 6\nf 3 6 5\n";
  std::string annulus = writeTemp("Annulus", "annulus.obj", vertices + sides + "f 5 6 2\nf 5 2 1\n");
  std::string moebius = writeTemp("Moebius", "moebius.obj", vertices + sides + "f 5 6 1\nf 5 1 2\n");
  ValidationReport ok = validateSoup(readPolygonSoup(annulus));
  EXPECT_TRUE(ok.orientable);
  EXPECT_EQ(ok.boundaryLoops, 2);
  EXPECT_EQ(ok.eulerCharacteristic, 0);
  ValidationReport twisted = validateSoup(readPolygonSoup(moebius));
  EXPECT_FALSE(twisted.orientable);
  EXPECT_EQ(twisted.boundaryLoops, 1);
  EXPECT_EQ(loadErrorKind(moebius), MeshErrorKind::NonOrientable);
}

TEST(MeshLoad, UnreferencedVerticesDropped) {
  std::string path = writeTemp("Unreferenced", "unref.obj", "v 5 5 5\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 2 3 4\n");
  TriMeshLoad load = loadTriMesh(path);
  EXPECT_EQ(load.mesh.n_vertices(), 3u);
  EXPECT_EQ(load.report.find(ProblemKind::UnreferencedVertex)->count, 1);
  EXPECT_EQ(load.report.find(ProblemKind::UnreferencedVertex)->firstIndex, 0);
  EXPECT_EQ(load.mesh.point(OpenMesh::VertexHandle(0)), Vec3(0, 0, 0));
}

TEST(MeshLoad, CoincidentVerticesReported) {
  std::string path =
      writeTemp("Coincident", "coin.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 4 5 3\n");
  ValidationReport report = validateSoup(readPolygonSoup(path));
  ASSERT_NE(report.find(ProblemKind::CoincidentVertices), nullptr);
  EXPECT_EQ(report.find(ProblemKind::CoincidentVertices)->count, 1);
  EXPECT_EQ(report.components, 2);  // not welded: two components
}

TEST(MeshLoad, FormatsRoundTrip) {
  TriMeshLoad spot = loadTriMesh(samplePath("spot.obj"));
  std::string dir = scratchDir("FormatsRoundTrip");
  for (const char* ext : {".off", ".ply", ".stl", ".obj"}) {
    std::string path = dir + "/spot" + ext;
    writeMesh(spot.mesh, path);
    TriMeshLoad back = loadTriMesh(path);
    EXPECT_EQ(back.mesh.n_faces(), spot.mesh.n_faces()) << ext;
    EXPECT_EQ(back.report.eulerCharacteristic, 2) << ext;
    EXPECT_EQ(back.report.genus, 0) << ext;
  }
}

TEST(MeshLoad, BinaryPly) {
  // A binary little-endian PLY tetrahedron with double coordinates.
  std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\n"
      "property double z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
  std::string body;
  auto put = [&](const void* data, size_t n) { body.append(static_cast<const char*>(data), n); };
  double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (auto& v : p) put(v, sizeof(v));
  int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  for (auto& t : f) {
    unsigned char n = 3;
    put(&n, 1);
    put(t, sizeof(t));
  }
  std::string path = writeTemp("BinaryPly", "tet.ply", header + body);
  TriMeshLoad load = loadTriMesh(path);
  EXPECT_EQ(load.mesh.n_faces(), 4u);
  EXPECT_EQ(load.report.eulerCharacteristic, 2);
  EXPECT_GT(load.report.signedVolume, 0);
  // Truncated binary PLY is refused, not half-read.
  std::string cut = writeTemp("BinaryPlyCut", "tet.ply", header + body.substr(0, body.size() - 7));
  EXPECT_THROW(loadTriMesh(cut), MeshError);
}

namespace {

// Two quads sharing both edges at vertex 5 (valence 2), as quad extraction makes them.
// Both contain vertices 1 and 3 at opposite corners, and in the plane diagonal 1-3 is the
// shorter one of both quads: a triangulation by shorter diagonals duplicates triangle
// (1, 3, 5). The first quad is a dart (5 is its reflex corner).
const char* kValenceTwoQuads =
    "v 0 0 0\nv 0.5 -3 0\nv 1 0 0\nv 0.5 3 0\nv 0.5 -0.01 0\n"
    "f 1 2 3 5\nf 3 4 1 5\n";

// Each edge on at most two triangles, no triangle twice (OpenMesh would have refused
// the face otherwise, but check the result, not the loader).
void expectManifoldTriangulation(const TriMesh& mesh) {
  std::set<std::array<int, 3>> seen;
  for (auto f : mesh.faces()) {
    std::array<int, 3> key{};
    int k = 0;
    for (auto v : f.vertices()) key[k++] = v.idx();
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(seen.insert(key).second) << "duplicate triangle " << key[0] << " " << key[1] << " " << key[2];
  }
  for (auto e : mesh.edges()) EXPECT_TRUE(e.is_valid());
  int64_t chi = static_cast<int64_t>(mesh.n_vertices()) - static_cast<int64_t>(mesh.n_edges()) +
                static_cast<int64_t>(mesh.n_faces());
  EXPECT_EQ(chi, 1);
}

std::string quadSoupError(const std::string& test, const std::string& content, MeshErrorKind expected) {
  std::string path = writeTemp(test, "quads.obj", content);
  EXPECT_EQ(loadErrorKind(path), expected);
  try {
    loadPolyMesh(path);
    ADD_FAILURE() << "loadPolyMesh accepted " << path;
  } catch (const MeshError& e) {
    EXPECT_EQ(e.kind(), expected) << e.what();
  }
  return path;
}

}  // namespace

TEST(MeshLoad, QuadsSharingTwoEdgesAtValenceTwoVertexAreValid) {
  std::string path = writeTemp("ValenceTwoQuads", "quads.obj", kValenceTwoQuads);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  EXPECT_FALSE(report.hasErrors()) << report.firstErrorMessage();
  EXPECT_EQ(report.find(ProblemKind::DuplicateFace), nullptr);
  EXPECT_EQ(report.find(ProblemKind::NonManifoldEdge), nullptr);
  EXPECT_TRUE(report.manifold);
  EXPECT_EQ(report.components, 1);
  EXPECT_EQ(report.boundaryLoops, 1);
  EXPECT_EQ(report.eulerCharacteristic, 1);
  EXPECT_EQ(report.faces, 4);  // as triangles

  PolyMeshLoad poly = loadPolyMesh(path);
  EXPECT_EQ(poly.mesh.n_faces(), 2u);
  EXPECT_EQ(poly.mesh.n_vertices(), 5u);
  EXPECT_EQ(poly.mesh.n_edges(), 6u);

  TriMeshLoad tri = loadTriMesh(path);
  EXPECT_EQ(tri.mesh.n_faces(), 4u);
  expectManifoldTriangulation(tri.mesh);
  // The dart is split along its inside diagonal (2-5): every triangle faces +z.
  for (auto f : tri.mesh.faces()) {
    auto h = tri.mesh.halfedge_handle(f);
    Vec3 a = tri.mesh.point(tri.mesh.from_vertex_handle(h));
    Vec3 b = tri.mesh.point(tri.mesh.to_vertex_handle(h));
    Vec3 c = tri.mesh.point(tri.mesh.to_vertex_handle(tri.mesh.next_halfedge_handle(h)));
    EXPECT_GT(cross(b - a, c - a)[2], 0);
  }
}

TEST(MeshLoad, ValenceTwoQuadsPassInfoAndStats) {
  std::string path = writeTemp("ValenceTwoQuadsCli", "quads.obj", kValenceTwoQuads);
  std::string out;
  EXPECT_EQ(quadcage::test::runCommand("'" + quadcage::test::cliPath() + "' info '" + path + "'", &out), 0) << out;
  EXPECT_EQ(out.find("error"), std::string::npos) << out;
  EXPECT_EQ(quadcage::test::runCommand("'" + quadcage::test::cliPath() + "' stats --json '" + path + "'", &out), 0)
      << out;
  EXPECT_NE(out.find("\"faces\": 2"), std::string::npos) << out;
}

TEST(MeshLoad, FoldedQuadsSharingADiagonalPickTheOtherOne) {
  // Like kValenceTwoQuads with vertex 5 lifted: both quads are split fine either way and
  // both prefer their shorter diagonal 1-3; one of them must take the other diagonal.
  const std::string content =
      "v 0 0 0\nv 0.5 -3 0\nv 1 0 0\nv 0.5 3 0\nv 0.5 0 1\n"
      "f 1 2 3 5\nf 3 4 1 5\n";
  PolygonSoup soup;
  soup.positions = {{0, 0, 0}, {0.5, -3, 0}, {1, 0, 0}, {0.5, 3, 0}, {0.5, 0, 1}};
  auto uses13 = [](const std::vector<std::array<int64_t, 3>>& tris) {
    for (const auto& t : tris) {
      int hits = 0;
      for (int64_t v : t) hits += v == 0 || v == 2;
      if (hits == 2) return true;
    }
    return false;
  };
  ASSERT_TRUE(uses13(triangulatePolygon({0, 1, 2, 4}, soup.positions)));  // the conflict is real
  ASSERT_TRUE(uses13(triangulatePolygon({2, 3, 0, 4}, soup.positions)));

  std::string path = writeTemp("FoldedQuads", "quads.obj", content);
  EXPECT_FALSE(validateSoup(readPolygonSoup(path)).hasErrors());
  EXPECT_EQ(loadPolyMesh(path).mesh.n_faces(), 2u);
  TriMeshLoad tri = loadTriMesh(path);
  EXPECT_EQ(tri.mesh.n_faces(), 4u);
  expectManifoldTriangulation(tri.mesh);
}

TEST(MeshLoad, QuadWhoseDiagonalIsAMeshEdgeTakesTheOther) {
  // A tetrahedron made of one quad and two triangles: the triangles hold edge 1-3, the
  // quad's shorter diagonal.
  const std::string content =
      "v 0 0 0\nv 2 0 0\nv 1 0.2 0\nv 0 2 0\n"
      "f 1 2 3 4\nf 2 1 3\nf 4 3 1\n";
  std::string path = writeTemp("QuadDiagonalIsEdge", "tet.obj", content);
  TriMeshLoad tri = loadTriMesh(path);
  EXPECT_EQ(tri.mesh.n_faces(), 4u);
  EXPECT_EQ(tri.report.eulerCharacteristic, 2);
  EXPECT_EQ(tri.report.boundaryLoops, 0);
  std::set<std::array<int, 3>> seen;
  for (auto f : tri.mesh.faces()) {
    std::array<int, 3> key{};
    int k = 0;
    for (auto v : f.vertices()) key[k++] = v.idx();
    std::sort(key.begin(), key.end());
    EXPECT_TRUE(seen.insert(key).second);
  }
  for (auto v : tri.mesh.vertices()) EXPECT_FALSE(tri.mesh.is_boundary(v));
}

TEST(MeshLoad, PentagonAvoidsADiagonalThatIsAMeshEdge) {
  // A convex pentagon whose first ear (0: diagonal 4-1) is an edge of the triangle glued
  // on edges 4-0 and 0-1; ear clipping must go around it.
  PolygonSoup soup;
  for (int k = 0; k < 5; ++k)
    soup.positions.push_back({std::cos(2 * M_PI * k / 5), std::sin(2 * M_PI * k / 5), 0});
  bool usesDiagonal14 = false;
  for (const auto& t : triangulatePolygon({0, 1, 2, 3, 4}, soup.positions)) {
    std::array<int64_t, 3> k = t;
    std::sort(k.begin(), k.end());
    usesDiagonal14 = usesDiagonal14 || k == std::array<int64_t, 3>{0, 1, 4};
  }
  ASSERT_TRUE(usesDiagonal14);
  std::string content;
  for (const auto& p : soup.positions)
    content += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " 0\n";
  content += "f 1 2 3 4 5\nf 2 1 5\n";
  std::string path = writeTemp("PentagonDiagonal", "penta.obj", content);
  TriMeshLoad tri = loadTriMesh(path);
  EXPECT_EQ(tri.mesh.n_faces(), 4u);
  expectManifoldTriangulation(tri.mesh);
  // The pentagon's own triangles still face +z (ear clipping, not a folded fan).
  for (auto f : tri.mesh.faces()) {
    std::array<int, 3> key{};
    int k = 0;
    for (auto v : f.vertices()) key[k++] = v.idx();
    std::sort(key.begin(), key.end());
    if (key == std::array<int, 3>{0, 1, 4}) continue;  // the glued triangle
    auto h = tri.mesh.halfedge_handle(f);
    Vec3 a = tri.mesh.point(tri.mesh.from_vertex_handle(h));
    Vec3 b = tri.mesh.point(tri.mesh.to_vertex_handle(h));
    Vec3 c = tri.mesh.point(tri.mesh.to_vertex_handle(tri.mesh.next_halfedge_handle(h)));
    EXPECT_GT(cross(b - a, c - a)[2], 0);
  }
}

TEST(MeshLoad, TorusWhereNoQuadCanBeTriangulated) {
  // Five quads (v, v+1, v+3, v+2) mod 5: a valid torus whose edges are all ten vertex
  // pairs, so both diagonals of every quad are edges. The PolyMesh loads; the TriMesh
  // cannot exist, and the error names the face.
  std::string content;
  for (int k = 0; k < 5; ++k)
    content += "v " + std::to_string(std::cos(2 * M_PI * k / 5)) + " " + std::to_string(std::sin(2 * M_PI * k / 5)) +
               " " + std::to_string(0.1 * k) + "\n";
  for (int v = 0; v < 5; ++v)
    content += "f " + std::to_string(v + 1) + " " + std::to_string((v + 1) % 5 + 1) + " " +
               std::to_string((v + 3) % 5 + 1) + " " + std::to_string((v + 2) % 5 + 1) + "\n";
  std::string path = writeTemp("UntriangulableTorus", "torus.obj", content);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  EXPECT_FALSE(report.hasErrors()) << report.firstErrorMessage();
  EXPECT_EQ(report.genus, 1);
  EXPECT_EQ(report.eulerCharacteristic, 0);
  PolyMeshLoad poly = loadPolyMesh(path);
  EXPECT_EQ(poly.mesh.n_faces(), 5u);
  EXPECT_EQ(poly.mesh.n_edges(), 10u);
  try {
    loadTriMesh(path);
    ADD_FAILURE() << "a TriMesh was built";
  } catch (const MeshError& e) {
    EXPECT_EQ(e.kind(), MeshErrorKind::NotTriangulable);
    EXPECT_EQ(e.index(), 0);
    std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("face 0"), std::string::npos) << message;
  }
}

TEST(MeshLoad, DuplicateQuadRotatedIsRefused) {
  std::string path = quadSoupError("DuplicateQuadRotated",
                                   "v 0 0 0\nv 1 0 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4\nf 3 4 1 2\n",
                                   MeshErrorKind::DuplicateFace);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  ASSERT_NE(report.find(ProblemKind::DuplicateFace), nullptr);
  EXPECT_EQ(report.find(ProblemKind::DuplicateFace)->count, 1);
  EXPECT_EQ(report.find(ProblemKind::DuplicateFace)->firstIndex, 1);
}

TEST(MeshLoad, QuadAndItsReverseAreDuplicates) {
  // Reversed and rotated: the same cycle the other way round.
  std::string path = quadSoupError("QuadReversed", "v 0 0 0\nv 1 0 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4\nf 2 1 4 3\n",
                                   MeshErrorKind::DuplicateFace);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  ASSERT_NE(report.find(ProblemKind::DuplicateFace), nullptr);
  EXPECT_EQ(report.find(ProblemKind::DuplicateFace)->firstIndex, 1);
  // Plainly reversed as well, with a third unrelated quad in between.
  quadSoupError("QuadReversedPlain",
                "v 0 0 0\nv 1 0 0\nv 1 2 0\nv 0 1 0\nv 2 0 0\nv 2 2 0\nf 1 2 3 4\nf 2 5 6 3\nf 4 3 2 1\n",
                MeshErrorKind::DuplicateFace);
}

TEST(MeshLoad, SameVerticesDifferentCycleIsNoDuplicate) {
  // Quads 1 2 3 4 and 1 2 4 3 share all vertices but not the cycle: not a duplicate
  // (the pair is refused for its orientation, not as a duplicate).
  std::string path =
      writeTemp("SameVertexSet", "quads.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nf 1 2 4 3\n");
  ValidationReport report = validateSoup(readPolygonSoup(path));
  EXPECT_EQ(report.find(ProblemKind::DuplicateFace), nullptr);
  EXPECT_NE(report.find(ProblemKind::NonOrientable), nullptr);
}

TEST(MeshLoad, ThreeQuadsOnOneEdgeAreNonManifold) {
  // A book of three quads on edge 1-2.
  std::string path = quadSoupError("ThreeQuadsOneEdge",
                                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 -1 0\nv 0 -1 0\nv 1 0 1\nv 0 0 1\n"
                                   "f 1 2 3 4\nf 2 1 6 5\nf 1 2 7 8\n",
                                   MeshErrorKind::NonManifoldEdge);
  ValidationReport report = validateSoup(readPolygonSoup(path));
  ASSERT_NE(report.find(ProblemKind::NonManifoldEdge), nullptr);
  EXPECT_EQ(report.find(ProblemKind::NonManifoldEdge)->count, 1);
  EXPECT_EQ(report.find(ProblemKind::NonManifoldEdge)->firstIndex, 0);
  EXPECT_EQ(report.find(ProblemKind::DuplicateFace), nullptr);
  EXPECT_FALSE(report.manifold);
}

TEST(MeshLoad, QuadBowTieVertexIsRefused) {
  // Two quads meeting at vertex 1 only.
  quadSoupError("QuadBowTie",
                "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0 0\nv -1 -1 0\nv 0 -1 0\n"
                "f 1 2 3 4\nf 1 5 6 7\n",
                MeshErrorKind::NonManifoldVertex);
}

TEST(MeshLoad, QuadOrientationIsRepairedOnPolygonEdges) {
  // Two quads sharing edge 2-3 in the same direction: the second is reversed.
  std::string path = writeTemp("QuadOrientation", "quads.obj",
                               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nf 1 2 3 4\nf 2 3 6 5\n");
  PolyMeshLoad poly = loadPolyMesh(path);
  EXPECT_EQ(poly.mesh.n_faces(), 2u);
  const MeshProblem* p = poly.report.find(ProblemKind::InconsistentOrientation);
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->count, 1);
  EXPECT_EQ(p->firstIndex, 1);
  TriMeshLoad tri = loadTriMesh(path);
  EXPECT_EQ(tri.mesh.n_faces(), 4u);
}

TEST(AtomicFile, FailedWriteLeavesTargetUntouched) {
  std::string dir = scratchDir("AtomicFile");
  std::string target = dir + "/out.txt";
  writeTextFileAtomically(target, "good");
  EXPECT_THROW(writeFileAtomically(target,
                                   [](const std::string& tmp) {
                                     writeFile(tmp, "half");
                                     throw std::runtime_error("killed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(quadcage::test::readFile(target), "good");
  // No temporary left behind.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);
}
