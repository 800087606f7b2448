// medit .mesh reading: the real elbow mesh, skipped sections, and positional errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <sstream>

#include "decoder/mesh.h"
#include "encoder/io/mesh_io.h"
#include "tests/test_util.h"

using namespace tetspray;
using tetspray::io::MeshIoError;
using tetspray::io::ReadResult;
using tetspray::test::TempDir;

namespace {

std::string errorOf(const std::function<void()>& f) {
  return test::ioErrorOf(f);
}

ReadResult readText(const TempDir& dir, const std::string& text) {
  test::writeText(dir.file("m.mesh"), text);
  return io::readMesh(dir.file("m.mesh"));
}

std::string readError(const TempDir& dir, const std::string& text) {
  return errorOf([&] { readText(dir, text); });
}

std::array<uint32_t, 4> sorted(Tet t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Five vertices and two tets, followed by sections that must be skipped.
const std::string kVertices =
    "Vertices\n5\n"
    "0 0 0 1\n1 0 0 1\n0 1 0 2\n0 0 1 2\n1 1 1 3\n";
const std::string kTets = "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 5 8\n";

}  // namespace

TEST(MeditRead, RealElbow) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  ReadResult r = io::readMesh(dir + "/sfepy_elbow.mesh");
  EXPECT_EQ(r.mesh.vertexCount(), 1823u);
  EXPECT_EQ(r.mesh.tetCount(), 8161u);
  EXPECT_EQ(r.stats.format, "medit .mesh ascii (version 2)");
  EXPECT_EQ(r.stats.flippedTets, 0u);
  EXPECT_EQ(r.stats.droppedVertices, 0u);
  EXPECT_TRUE(r.mesh.fields.empty());
  ValidationReport v = validate(r.mesh);
  EXPECT_TRUE(v.ok()) << (v.findings.empty() ? "" : v.findings[0].message);
  // The file's first vertex row: "0.0000000000e+00 0.0000000000e+00 3.0000000000e-02 0".
  EXPECT_EQ(r.mesh.positions[0], (Vec3{0, 0, 0.03}));
  // The tets' reference numbers, read here as the 5th value of each Tetrahedra row.
  std::istringstream in(test::readText(dir + "/sfepy_elbow.mesh"));
  std::string word;
  while (in >> word && word != "Tetrahedra") {
  }
  size_t count = 0;
  in >> count;
  std::vector<int32_t> refs(count);
  for (int32_t& ref : refs) {
    int64_t vertex;
    for (int k = 0; k < 4; ++k) in >> vertex;
    in >> ref;
  }
  ASSERT_EQ(refs.size(), 8161u);
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"medit:ref", refs}}));
  EXPECT_TRUE(r.mesh.cellFields.empty());
}

TEST(MeditRead, SkipsOtherSectionsAndCountsSkippedElements) {
  TempDir dir;
  ReadResult r = readText(dir,
                          "# written by hand\n"
                          "MeshVersionFormatted 1\n"
                          "Dimension\n3\n" +
                              kVertices +
                              "Edges 2\n1 2 0\n2 3 0\n"
                              "Corners 2 1 5\n"  // rows need not be on lines of their own
                              "Triangles\n3\n1 2 3 1\n1 2 4 1\n2 3 5 1 # comment\n"
                              "Normals\n1\n0 0 1\n"
                              "NormalAtVertices\n1\n1 1\n"
                              "Ridges 1\n1\n" +
                              kTets +
                              "Quadrilaterals 1\n1 2 3 4 0\n"
                              "Hexahedra 1\n1 2 3 4 5 1 2 3 9\n"
                              "Prisms 1\n1 2 3 4 5 1 9\n"
                              "End\n"
                              "anything after End is ignored\n");
  EXPECT_EQ(r.mesh.vertexCount(), 5u);
  ASSERT_EQ(r.mesh.tetCount(), 2u);
  EXPECT_EQ(r.mesh.positions[4], (Vec3{1, 1, 1}));
  EXPECT_EQ(sorted(r.mesh.tets[0]), (std::array<uint32_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(sorted(r.mesh.tets[1]), (std::array<uint32_t, 4>{1, 2, 3, 4}));
  // 2 edges + 3 triangles + 1 quad + 1 hex + 1 prism; corners, normals and ridges are no elements.
  EXPECT_EQ(r.stats.skippedElements, 8u);
  EXPECT_EQ(r.stats.format, "medit .mesh ascii (version 1)");
  EXPECT_TRUE(r.mesh.fields.empty());  // vertex references are dropped
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"medit:ref", {7, 8}}}));
  EXPECT_TRUE(validate(r.mesh).ok());
}

TEST(MeditRead, TetrahedraBeforeVerticesAndNoEnd) {
  TempDir dir;
  ReadResult r = readText(dir, "MeshVersionFormatted 2\nDimension 3\n" + kTets + kVertices);
  EXPECT_EQ(r.mesh.vertexCount(), 5u);
  EXPECT_EQ(r.mesh.tetCount(), 2u);
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"medit:ref", {7, 8}}}));
}

TEST(MeditRead, ReferencesOfEveryTetSection) {
  // Linear and quadratic tets in one file: one label per tet, in file order.
  TempDir dir;
  ReadResult r = readText(dir,
                          "MeshVersionFormatted 2\nDimension 3\nVertices 10\n"
                          "0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n.5 0 0 0\n.5 .5 0 0\n0 .5 0 0\n"
                          "0 0 .5 0\n.5 0 .5 0\n0 .5 .5 0\n"
                          "Tetrahedra 1\n1 2 3 4 -2147483648\n"
                          "TetrahedraP2 1\n1 2 3 4 5 6 7 8 9 10 2147483647\n");
  EXPECT_EQ(r.mesh.regions,
            (std::vector<CellLabels>{{"medit:ref", {-2147483647 - 1, 2147483647}}}));
  std::string e = readError(dir, "MeshVersionFormatted 2\nDimension 3\n" + kVertices +
                                     "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 5 2147483648\n");
  EXPECT_NE(e.find("m.mesh:13: element reference 2147483648 does not fit a 32-bit int"),
            std::string::npos)
      << e;
}

TEST(MeditRead, QuadraticTetsKeepCorners) {
  TempDir dir;
  ReadResult r = readText(dir,
                          "MeshVersionFormatted 2\nDimension 3\nVertices 10\n"
                          "0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n.5 0 0 0\n.5 .5 0 0\n0 .5 0 0\n"
                          "0 0 .5 0\n.5 0 .5 0\n0 .5 .5 0\n"
                          "TetrahedraP2 1\n1 2 3 4 5 6 7 8 9 10 0\nEnd\n");
  EXPECT_EQ(r.mesh.tetCount(), 1u);
  EXPECT_EQ(r.mesh.vertexCount(), 4u);
  EXPECT_EQ(r.stats.droppedVertices, 6u);
}

TEST(MeditErrors, MissingTetrahedraSection) {
  TempDir dir;
  std::string e = readError(
      dir, "MeshVersionFormatted 2\nDimension 3\n" + kVertices + "Triangles 1\n1 2 3 0\nEnd\n");
  EXPECT_NE(e.find("m.mesh: no Tetrahedra section (the file has: MeshVersionFormatted, "
                   "Dimension, Vertices, Triangles, End)"),
            std::string::npos)
      << e;
  e = readError(dir, "MeshVersionFormatted 2\nDimension 3\n" + kTets);
  EXPECT_NE(e.find("m.mesh: no Vertices section"), std::string::npos) << e;
}

TEST(MeditErrors, TruncatedRow) {
  TempDir dir;
  // The second tet row lacks its reference and runs into End.
  std::string e = readError(dir, "MeshVersionFormatted 2\nDimension 3\n" + kVertices +
                                     "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 5\nEnd\n");
  EXPECT_NE(e.find("m.mesh:14: expected the element reference (an integer), got 'End'"),
            std::string::npos)
      << e;
  // The file stops in the middle of the vertices.
  e = readError(dir,
                "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0.0 0.0 0.0 1\n"
                "1.0 0.0 0.0 1\n0.0 1.0\n");
  EXPECT_NE(e.find("m.mesh:8: expected the z coordinate, got end of file"), std::string::npos) << e;
  e = readError(dir,
                "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0.0 0.0 0.0 1\n"
                "1.0 0.0 0.0 1\n");
  EXPECT_NE(e.find("m.mesh:7: the file ends after 2 of the 3 rows of section Vertices"),
            std::string::npos)
      << e;
}

TEST(MeditErrors, UnknownSectionNamesKeywordAndLine) {
  TempDir dir;
  std::string e = readError(dir, "MeshVersionFormatted 2\nDimension 3\n" + kVertices +
                                     "\nFancyData 2\n1 2\n3 4\n" + kTets);
  EXPECT_NE(e.find("m.mesh:11: unknown medit section 'FancyData' (its row width is unknown, so "
                   "it cannot be skipped)"),
            std::string::npos)
      << e;
}

TEST(MeditErrors, VertexNumberOutOfRange) {
  TempDir dir;
  std::string e = readError(dir, "MeshVersionFormatted 2\nDimension 3\n" + kVertices +
                                     "Tetrahedra\n2\n1 2 3 4 7\n2 3 4 6 8\n");
  EXPECT_NE(e.find("m.mesh:13: Tetrahedra row 2 names vertex 6, but vertices are numbered 1..5"),
            std::string::npos)
      << e;
  e = readError(dir,
                "MeshVersionFormatted 2\nDimension 3\n" + kVertices + "Tetrahedra\n1\n0 1 2 3 0\n");
  EXPECT_NE(e.find("m.mesh:12: Tetrahedra row 1 names vertex 0, but vertices are numbered 1..5"),
            std::string::npos)
      << e;
  // Tetrahedra first: checked when the Vertices section arrives.
  e = readError(dir,
                "MeshVersionFormatted 2\nDimension 3\nTetrahedra\n2\n1 2 3 4 7\n"
                "2 3 9 5 8\n" +
                    kVertices);
  EXPECT_NE(e.find("m.mesh:6: a tetrahedron names vertex 9, but the Vertices section (line 7) "
                   "numbers its vertices 1..5"),
            std::string::npos)
      << e;
}

TEST(MeditErrors, NonNumericTokenAndBadHeader) {
  TempDir dir;
  std::string e = readError(dir,
                            "MeshVersionFormatted 2\nDimension 3\nVertices\n2\n"
                            "0 0 0 0\n1 zero 0 0\n");
  EXPECT_NE(e.find("m.mesh:6: expected the y coordinate (a number), got 'zero'"), std::string::npos)
      << e;
  e = readError(dir, "MeshVersionFormatted 2\nDimension 2\nVertices\n1\n0 0 0\n");
  EXPECT_NE(e.find("m.mesh:2: Dimension 2: only 3D medit meshes hold tetrahedra"),
            std::string::npos)
      << e;
  e = readError(dir, "Vertices\n1\n0 0 0 0\n");
  EXPECT_NE(e.find("m.mesh:1: expected 'MeshVersionFormatted' (a medit .mesh file), got "
                   "'Vertices'"),
            std::string::npos)
      << e;
  e = readError(dir, "MeshVersionFormatted 7\n");
  EXPECT_NE(e.find("m.mesh:1: unsupported MeshVersionFormatted 7"), std::string::npos) << e;
}

TEST(MeditErrors, HugeDeclaredCount) {
  TempDir dir;
  std::string e = readError(dir,
                            "MeshVersionFormatted 2\nDimension 3\nVertices\n"
                            "1000000000000000\n0 0 0 0\n");
  EXPECT_NE(e.find("m.mesh:4: section Vertices declares 1000000000000000 rows, but the rest of "
                   "the file (9 bytes) can hold at most 1"),
            std::string::npos)
      << e;
  e = readError(dir, "MeshVersionFormatted 2\nDimension 3\n" + kVertices +
                         "Triangles 123456789012\n1 2 3 0\n");
  EXPECT_NE(e.find("section Triangles declares 123456789012 rows"), std::string::npos) << e;
}

TEST(MeditErrors, EveryTruncationAndMutationFailsCleanly) {
  // Each prefix and each single-byte change either reads or throws MeshIoError, never another
  // exception, a crash or a hang.
  TempDir dir;
  const std::string text = "MeshVersionFormatted 2\nDimension 3\n" + kVertices +
                           "Triangles 1\n1 2 3 0\n" + kTets + "End\n";
  auto attempt = [&](const std::string& t) -> bool {
    try {
      readText(dir, t);
      return true;
    } catch (const MeshIoError&) {
      return false;
    }
  };
  ASSERT_TRUE(attempt(text));
  const size_t lastTetRow = text.rfind("2 3 4 5 8");
  for (size_t len = 0; len < text.size(); ++len) {
    bool ok = attempt(text.substr(0, len));
    if (len < lastTetRow) {
      EXPECT_FALSE(ok) << "prefix " << len;
    }
  }
  const char replacements[] = {'9', '-', 'x', '#', '\n', ' ', '0'};
  for (size_t i = 0; i < text.size(); ++i)
    for (char c : replacements) {
      std::string t = text;
      t[i] = c;
      attempt(t);
    }
}
