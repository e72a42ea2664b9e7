// The one-pass reader of plain OBJ files (mesh/PlainObjReader.h): the soup it gives is
// the two-reader path's bit for bit (positions as OpenMesh's floats, faces as the
// census's), and every file it does not call plain goes the general way with the same
// soup or the same error.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "TestPaths.h"
#include "mesh/MeshError.h"
#include "mesh/MeshIO.h"
#include "mesh/PlainObjReader.h"

using namespace quadcage;
using quadcage::test::samplePath;
using quadcage::test::scratchDir;
using quadcage::test::writeFile;

namespace {

ReadOptions generalPath() {
  ReadOptions o;
  o.plainObjFastPath = false;
  return o;
}

void expectSameSoup(const PolygonSoup& a, const PolygonSoup& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  // Bit for bit: memcmp, so that -0 and 0 differ.
  EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(a.positions[0])), 0);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.sourcePath, b.sourcePath);
}

// The soup of both paths, or the same error (kind and message) from both.
void expectSameOutcome(const std::string& path) {
  std::string fastError, generalError;
  MeshErrorKind fastKind{}, generalKind{};
  PolygonSoup fast, general;
  try {
    fast = readPolygonSoup(path);
  } catch (const MeshError& e) {
    fastError = e.what();
    fastKind = e.kind();
  }
  try {
    general = readPolygonSoup(path, generalPath());
  } catch (const MeshError& e) {
    generalError = e.what();
    generalKind = e.kind();
  }
  EXPECT_EQ(fastError, generalError) << path;
  EXPECT_EQ(fastKind, generalKind) << path;
  if (fastError.empty()) expectSameSoup(fast, general);
}

std::string writeObj(const std::string& test, const std::string& content) {
  const std::string path = scratchDir(test) + "/mesh.obj";
  writeFile(path, content);
  return path;
}

}  // namespace

TEST(PlainObj, SamplesAreReadInOnePassAsByBothReaders) {
  for (const char* name : {"bob_small.obj", "kitten.obj", "torus.obj", "spot.obj", "fertility.obj", "fandisk.obj",
                           "camelhead.obj", "beetle.obj", "cube_cage.obj"}) {
    SCOPED_TRACE(name);
    PolygonSoup plain;
    EXPECT_TRUE(readPlainObj(samplePath(name), plain));
    PolygonSoup general = readPolygonSoup(samplePath(name), generalPath());
    expectSameSoup(plain, general);
    expectSameSoup(readPolygonSoup(samplePath(name)), general);
  }
}

// The shared collection, when it is there (not bundled: big files).
TEST(PlainObj, SharedMeshesGiveTheSameSoup) {
  const std::filesystem::path shared = "/work/shared/meshes";
  if (!std::filesystem::is_directory(shared)) GTEST_SKIP() << "no " << shared;
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(shared)) {
    if (entry.path().extension() != ".obj") continue;
    SCOPED_TRACE(entry.path().string());
    expectSameOutcome(entry.path().string());
    ++files;
  }
  EXPECT_GT(files, 0);
}

// CRLF, comments, blanks, ignored keywords, v/t/n indices, polygons, colours after the
// position, exponents and signs: plain, and float-rounded like OpenMesh's.
TEST(PlainObj, PlainVariantsMatchTheTwoReaders) {
  const std::string path = writeObj("PlainVariants",
                                    "# comment\r\n"
                                    "\r\n"
                                    "o thing\r\n"
                                    "g group\r\n"
                                    "  v 0.1 -2.5e-1 +3.\r\n"
                                    "v\t1 0 0 0.5 0.5 0.5\r\n"
                                    "vn 0 0 1\r\n"
                                    "vt 0.5 0.25\r\n"
                                    "v .3 1E2 -0\r\n"
                                    "v 1 1 0\r\n"
                                    "s off\r\n"
                                    "f 1/1/1 2//1 3\r\n"
                                    "f 2 4 3 1\r\n"
                                    "f 1 2 4");
  // An index past the end is the same for both readers (validation names it).
  PolygonSoup plain;
  ASSERT_TRUE(readPlainObj(path, plain));
  ASSERT_EQ(plain.positions.size(), 4u);
  EXPECT_EQ(plain.positions[0][0], double(0.1f));  // OpenMesh's float, not strtod's 0.1
  EXPECT_EQ(plain.faces.size(), 3u);
  expectSameOutcome(path);
  const std::string pastEnd = writeObj("PlainIndexPastEnd", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_TRUE(readPlainObj(pastEnd, plain));
  expectSameOutcome(pastEnd);
}

// What the one pass cannot vouch for goes the general way: the same soup or error.
TEST(PlainObj, OtherFilesGoTheGeneralWay) {
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::vector<std::pair<const char*, std::string>> cases = {
      {"NaN", "v nan 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 2 3 4\n"},
      {"Overflow", "v 1e39 0 0\n" + triangle + "f 2 3 4\n"},
      {"Hex", "v 0x1p0 0 0\n" + triangle + "f 2 3 4\n"},
      {"TwoNumbers", "v 0 0\n" + triangle + "f 2 3 4\n"},
      {"NegativeIndex", triangle + "f -3 -2 -1\n"},
      {"RepeatedIndex", triangle + "v 1 1 0\nf 1 2 2 3\n"},
      {"ZeroIndex", triangle + "f 0 1 2\n"},
      {"TwoIndices", triangle + "f 1 2\n"},
      {"TextureLine", triangle + "vt 0\nf 1 2 3\n"},
      {"TextureOverflow", triangle + "vt 0 1e39\nf 1 2 3\n"},
      {"Material", "mtllib none.mtl\n" + triangle + "f 1 2 3\n"},
      {"CommentAfterFace", triangle + "f 1 2 3 # done\n"},
      {"VerticalTab", "v\v0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"},
      {"NoFaces", triangle},
  };
  for (const auto& [name, content] : cases) {
    SCOPED_TRACE(name);
    const std::string path = writeObj(std::string("OtherFiles") + name, content);
    PolygonSoup plain;
    EXPECT_FALSE(readPlainObj(path, plain));
    expectSameOutcome(path);
  }
}
