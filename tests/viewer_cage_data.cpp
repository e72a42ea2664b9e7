// The viewer's quad-cage draw data (viewer/CageData.cpp) without a window: the cage's
// faces, edge segments and irregular-vertex points built from a PolyMesh, the defect
// triangles of the input, and that the Remesh view draws what core computed.
// CageData.cpp needs core, RenderData.cpp (compiled in here), FieldData.cpp and
// ParamData.cpp (compiled into viewer_field_data.cpp and viewer_param_data.cpp), so it
// is compiled into this test directly (the viewer is an executable, not a library).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../viewer/CageData.cpp"   // NOLINT(bugprone-suspicious-include)
#include "../viewer/RenderData.cpp"  // NOLINT(bugprone-suspicious-include)
#include "../viewer/Style.h"
#include "TestPaths.h"
#include "mesh/MeshIO.h"

namespace {

using quadcage::PolyMesh;
using quadcage::TriMesh;
using quadcage::Vec3;
using quadcage::viewer::CageDrawData;
using quadcage::viewer::kPointDisc;
using quadcage::viewer::kPointFloats;
using quadcage::viewer::kPointSquare;
using quadcage::viewer::kSegmentFloats;
using quadcage::viewer::makeCageDrawData;
using quadcage::viewer::makeDefectTriangles;
namespace style = quadcage::viewer::style;

// Two unit quads side by side in z = 0: (0, 1, 4, 3) and (1, 2, 5, 4) over the vertices
// 0 (0,0) 1 (1,0) 2 (2,0) 3 (0,1) 4 (1,1) 5 (2,1).
PolyMesh twoQuads() {
  PolyMesh mesh;
  std::vector<PolyMesh::VertexHandle> v;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) v.push_back(mesh.add_vertex(Vec3(x, y, 0)));
  mesh.add_face(std::vector<PolyMesh::VertexHandle>{v[0], v[1], v[4], v[3]});
  mesh.add_face(std::vector<PolyMesh::VertexHandle>{v[1], v[2], v[5], v[4]});
  return mesh;
}

std::array<float, 3> colourOf(const std::vector<float>& points, size_t i) {
  return {points[kPointFloats * i + 3], points[kPointFloats * i + 4], points[kPointFloats * i + 5]};
}

TEST(ViewerCageData, TwoQuadsGiveSevenEdgesFourTrianglesAndFourCorners) {
  const PolyMesh mesh = twoQuads();
  const CageDrawData d = makeCageDrawData(mesh);

  // Faces: the cage's own vertices, each quad fanned into two triangles, the polygon
  // edges (never the fan diagonals) for the edge list.
  EXPECT_EQ(d.faces.vertexCount(), 6u);
  EXPECT_EQ(d.faces.triangleCount(), 4u);
  EXPECT_EQ(d.faces.edgeCount(), 7u);
  for (size_t i = 0; i < d.faces.vertexCount(); ++i) EXPECT_NEAR(d.faces.normals[3 * i + 2], 1.0f, 1e-6f);

  // Edge segments: one per cage edge, unit length, in the cage colour, width factor 1;
  // no segment is a diagonal of a quad.
  ASSERT_EQ(d.edgeCount(), 7u);
  ASSERT_EQ(d.edges.size(), 7 * kSegmentFloats);
  const auto edgeColour = style::toFloat(style::kCageEdgeRGB8);
  for (size_t s = 0; s < d.edgeCount(); ++s) {
    const float* e = &d.edges[kSegmentFloats * s];
    const float dx = e[3] - e[0], dy = e[4] - e[1], dz = e[5] - e[2];
    EXPECT_FLOAT_EQ(std::sqrt(dx * dx + dy * dy + dz * dz), 1.0f) << "segment " << s;
    EXPECT_TRUE(dx == 0.0f || dy == 0.0f) << "segment " << s << " is a diagonal";
    for (int k = 0; k < 3; ++k) EXPECT_FLOAT_EQ(e[6 + k], edgeColour[k]);
    EXPECT_FLOAT_EQ(e[9], 1.0f);
  }
  EXPECT_FLOAT_EQ(d.meanEdgeLength, 1.0f);

  // Every vertex is on the boundary: the four corners have valence 2 (irregular: a
  // boundary vertex is regular with 3 edges), the two middle ones valence 3 (regular).
  // Corners are squares in the colour of index 3 - 2 = +1/4 (valence 3's blue).
  EXPECT_EQ(d.irregularInterior, 0);
  EXPECT_EQ(d.irregularBoundary, 4);
  ASSERT_EQ(d.irregularCount(), 4u);
  const auto blue = style::toFloat(style::kSingularity3RGB8);
  for (size_t i = 0; i < d.irregularCount(); ++i) {
    const float x = d.irregular[kPointFloats * i], y = d.irregular[kPointFloats * i + 1];
    EXPECT_TRUE((x == 0.0f || x == 2.0f) && (y == 0.0f || y == 1.0f)) << "point " << i << " is no corner";
    EXPECT_EQ(colourOf(d.irregular, i), blue);
    EXPECT_EQ(d.irregular[kPointFloats * i + 6], kPointSquare);
  }
  ASSERT_EQ(d.irregularCounts.size(), 1u);
  EXPECT_EQ(d.irregularCounts[0].valence, 2);
  EXPECT_TRUE(d.irregularCounts[0].boundary);
  EXPECT_EQ(d.irregularCounts[0].count, 4);
}

TEST(ViewerCageData, CubeCornersAreInteriorValenceThreeDiscs) {
  // A closed cube of six quads: eight interior vertices of valence 3, twelve edges.
  PolyMesh mesh;
  std::vector<PolyMesh::VertexHandle> v;
  for (int i = 0; i < 8; ++i) v.push_back(mesh.add_vertex(Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)));
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) mesh.add_face(std::vector<PolyMesh::VertexHandle>{v[f[0]], v[f[1]], v[f[2]], v[f[3]]});
  ASSERT_EQ(mesh.n_faces(), 6u);
  mesh.add_vertex(Vec3(5, 5, 5));  // isolated: no point for it

  const CageDrawData d = makeCageDrawData(mesh);
  EXPECT_EQ(d.edgeCount(), 12u);
  EXPECT_EQ(d.irregularInterior, 8);
  EXPECT_EQ(d.irregularBoundary, 0);
  ASSERT_EQ(d.irregularCount(), 8u);
  for (size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(colourOf(d.irregular, i), style::toFloat(style::kSingularity3RGB8));
    EXPECT_EQ(d.irregular[kPointFloats * i + 6], kPointDisc);
  }
  ASSERT_EQ(d.irregularCounts.size(), 1u);
  EXPECT_EQ(d.irregularCounts[0].valence, 3);
  EXPECT_FALSE(d.irregularCounts[0].boundary);
}

TEST(ViewerCageData, DefectTrianglesAreUnsharedCornersInListOrder) {
  TriMesh mesh;
  std::vector<TriMesh::VertexHandle> v;
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}) v.push_back(mesh.add_vertex(p));
  mesh.add_face(v[0], v[1], v[2]);
  mesh.add_face(v[0], v[2], v[3]);
  // Duplicates and ids outside the mesh are skipped.
  const std::vector<float> t = makeDefectTriangles(mesh, {1, 1, 5, -1, 0});
  ASSERT_EQ(t.size(), 18u);
  // Triangle 1 first: its corners are vertices 0, 2, 3 in some rotation; no corner is (1, 0).
  for (int c = 0; c < 3; ++c) EXPECT_FALSE(t[3 * c] == 1.0f && t[3 * c + 1] == 0.0f);
  float sumX = 0;
  for (int c = 3; c < 6; ++c) sumX += t[3 * c];
  EXPECT_FLOAT_EQ(sumX, 2.0f) << "triangle 0 = vertices 0, 1, 2";
  EXPECT_TRUE(makeDefectTriangles(mesh, {}).empty());
}

TEST(ViewerCageData, TorusRemeshDrawsWhatCoreComputed) {
  const quadcage::TriMeshLoad load = quadcage::loadTriMesh(quadcage::test::samplePath("torus.obj"));
  quadcage::viewer::ParamSettings settings;
  settings.targetFaces = 300;
  quadcage::QuadMeshQualityOptions quality;
  quality.measureDistance = false;  // the distances are core's business (and slow)
  const quadcage::viewer::RemeshOutput out = quadcage::viewer::computeRemeshView(load.mesh, {}, settings, quality);
  ASSERT_TRUE(out.cage);
  EXPECT_EQ(out.inputFaces, load.mesh.n_faces());
  EXPECT_GT(out.cage->n_faces(), 150u);
  EXPECT_EQ(static_cast<size_t>(out.quality.topology.faces), out.cage->n_faces());
  EXPECT_EQ(out.draw.faces.vertexCount(), out.cage->n_vertices());
  EXPECT_EQ(out.draw.edgeCount(), out.cage->n_edges());
  // The points drawn are the quality report's irregular vertices.
  EXPECT_EQ(out.draw.irregularInterior, out.quality.irregularVertices);
  EXPECT_EQ(out.draw.irregularBoundary, out.quality.irregularBoundaryVertices);
  // A torus needs no singularity: a clean, all-quad, regular grid, genus kept.
  EXPECT_TRUE(out.clean) << quadcage::viewer::extractionDefects(out.extraction, out.defectTriangles);
  EXPECT_EQ(out.quality.nonQuads, 0);
  EXPECT_EQ(out.defectTriangles, 0u);
  EXPECT_TRUE(out.defects.empty());
  EXPECT_EQ(out.quality.topology.genus, 1);
  EXPECT_GT(out.secondsTotal, 0.0);
  const std::string line = quadcage::viewer::remeshSummary(out);
  EXPECT_EQ(line.rfind("remesh: " + std::to_string(out.cage->n_faces()) + " faces, 0 non-quads, ", 0), 0u) << line;
  EXPECT_NE(line.find("extraction clean"), std::string::npos) << line;

  quadcage::viewer::ParamSettings bad;
  bad.targetFaces = 0;
  EXPECT_THROW(quadcage::viewer::computeRemeshView(load.mesh, {}, bad, quality), std::invalid_argument);
}

TEST(ViewerCageData, ExtractionDefectsListsOnlyNonZeroCounts) {
  quadcage::extract::ExtractionStats s;
  EXPECT_EQ(quadcage::viewer::extractionDefects(s, 0), "0 defect triangles");
  s.failedTraces = 3;
  s.unwantedHoles = 1;
  EXPECT_EQ(quadcage::viewer::extractionDefects(s, 7), "3 failed traces, 1 unwanted holes; 7 defect triangles");
}

// The Remesh button gives the cage `quadcage remesh` writes, near-degenerate quads
// relaxed as there: the same vertices at the same places, to the OBJ file's digits.
TEST(ViewerCageData, RemeshGivesTheCliCage) {
  const std::string dir = quadcage::test::scratchDir("ViewerRemeshIsCli");
  const std::string cli = dir + "/cage.obj", report = dir + "/report.json";
  std::string text;
  ASSERT_EQ(quadcage::test::runCommand(quadcage::test::cliPath() + " remesh \"" +
                                           quadcage::test::samplePath("camelhead.obj") + "\" --faces 2000 -o \"" + cli +
                                           "\" --report \"" + report + "\"",
                                       &text),
            0)
      << text;
  EXPECT_NE(quadcage::test::readFile(report).find("\"near_degenerate_after\""), std::string::npos);
  const quadcage::TriMeshLoad load = quadcage::loadTriMesh(quadcage::test::samplePath("camelhead.obj"));
  quadcage::viewer::ParamSettings settings;
  settings.targetFaces = 2000;
  quadcage::QuadMeshQualityOptions quality;
  quality.measureDistance = false;
  const quadcage::viewer::RemeshOutput out = quadcage::viewer::computeRemeshView(load.mesh, {}, settings, quality);
  ASSERT_TRUE(out.cage);
  const quadcage::PolyMeshLoad written = quadcage::loadPolyMesh(cli);
  ASSERT_EQ(out.cage->n_vertices(), written.mesh.n_vertices());
  ASSERT_EQ(out.cage->n_faces(), written.mesh.n_faces());
  double largest = 0;
  for (auto v : out.cage->vertices())
    largest = std::max(largest, static_cast<double>((out.cage->point(v) - written.mesh.point(v)).norm()));
  EXPECT_LT(largest, 1e-5) << "the viewer's cage is not the CLI's";
  EXPECT_EQ(out.quality.nearDegenerateQuads, 0);
}

}  // namespace
