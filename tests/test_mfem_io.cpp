// MFEM mesh v1.x reading: the real beam mesh, mixed element types, versions, and errors.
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

// Two tets on five vertices, plus a prism, a cube and a triangle in the elements section that
// must be skipped, and a boundary section.
const std::string kBody =
    "\n#\n# comment\n#\n"
    "dimension\n3\n\n"
    "elements\n5\n"
    "1 4 0 1 2 3\n"
    "2 4 1 2 3 4\n"
    "1 6 0 1 2 3 4 0\n"
    "1 5 0 1 2 3 4 0 1 2\n"
    "1 2 0 1 2\n\n"
    "boundary\n2\n"
    "3 2 0 1 2\n"
    "3 2 1 2 4\n\n"
    "vertices\n5\n3\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n";

}  // namespace

TEST(MfemRead, RealBeam) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  ReadResult r = io::readMesh(dir + "/mfem_beam-tet.mesh");
  EXPECT_EQ(r.mesh.vertexCount(), 36u);
  EXPECT_EQ(r.mesh.tetCount(), 48u);
  EXPECT_EQ(r.stats.format, "mfem mesh v1.0");
  EXPECT_EQ(r.stats.skippedElements, 0u);  // boundary triangles are not elements
  EXPECT_EQ(r.stats.droppedVertices, 0u);
  ValidationReport v = validate(r.mesh);
  EXPECT_TRUE(v.ok()) << (v.findings.empty() ? "" : v.findings[0].message);
  // The file's first element: "1 4 28 0 19 18".
  EXPECT_EQ(sorted(r.mesh.tets[0]), (std::array<uint32_t, 4>{0, 18, 19, 28}));
  double volume = 0;
  for (const Tet& t : r.mesh.tets)
    volume += signedVolume6(r.mesh.positions[t[0]], r.mesh.positions[t[1]], r.mesh.positions[t[2]],
                            r.mesh.positions[t[3]]) /
              6;
  EXPECT_NEAR(volume, 8.0, 1e-12);  // the beam is 8 x 1 x 1
  // Each tet's attribute, read here from the file's elements section ("attribute geometry ...").
  std::istringstream in(test::readText(dir + "/mfem_beam-tet.mesh"));
  std::string word;
  while (in >> word && word != "elements") {
  }
  size_t count = 0;
  in >> count;
  std::vector<int32_t> attributes;
  std::string line;
  std::getline(in, line);
  for (size_t i = 0; i < count && std::getline(in, line); ++i) {
    std::istringstream row(line);
    int attribute = 0, geometry = 0;
    row >> attribute >> geometry;
    if (geometry == 4) attributes.push_back(attribute);
  }
  ASSERT_EQ(attributes.size(), 48u);
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"mfem:attribute", attributes}}));
}

TEST(MfemRead, MixedElementsAreSkippedAndCounted) {
  TempDir dir;
  ReadResult r = readText(dir, "MFEM mesh v1.0\n" + kBody);
  EXPECT_EQ(r.mesh.vertexCount(), 5u);
  ASSERT_EQ(r.mesh.tetCount(), 2u);
  EXPECT_EQ(sorted(r.mesh.tets[0]), (std::array<uint32_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(sorted(r.mesh.tets[1]), (std::array<uint32_t, 4>{1, 2, 3, 4}));
  EXPECT_EQ(r.stats.skippedElements, 3u);  // prism, cube, triangle; not the 2 boundary ones
  EXPECT_TRUE(r.stats.notes.empty()) << ::testing::PrintToString(r.stats.notes);
  // The attributes of the two tets; the skipped elements' attributes go with them.
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"mfem:attribute", {1, 2}}}));
  EXPECT_TRUE(validate(r.mesh).ok());
}

TEST(MfemRead, Versions11And12) {
  TempDir dir;
  ReadResult a = readText(dir, "MFEM mesh v1.1\n" + kBody);
  EXPECT_EQ(a.stats.format, "mfem mesh v1.1");
  EXPECT_EQ(a.mesh.tetCount(), 2u);
  ReadResult b = readText(dir, "MFEM mesh v1.2\r\n" + kBody + "\nmfem_mesh_end\n");
  EXPECT_EQ(b.stats.format, "mfem mesh v1.2");
  EXPECT_TRUE(a.mesh == b.mesh);
  // Explicit format selection reaches the same reader.
  EXPECT_TRUE(io::readMesh(dir.file("m.mesh"), io::Format::Mfem).mesh == b.mesh);
}

TEST(MfemErrors, UnsupportedDimension) {
  TempDir dir;
  std::string e = readError(dir,
                            "MFEM mesh v1.0\n\ndimension\n2\n\nelements\n1\n1 2 0 1 2\n"
                            "boundary\n0\nvertices\n3\n2\n0 0\n1 0\n0 1\n");
  EXPECT_NE(e.find("m.mesh:4: MFEM mesh of dimension 2: only dimension 3 (tetrahedral) meshes "
                   "are supported"),
            std::string::npos)
      << e;
  e = readError(dir,
                "MFEM mesh v1.0\ndimension\n3\nelements\n1\n1 4 0 1 2 3\nboundary\n0\n"
                "vertices\n4\n2\n0 0\n1 0\n0 1\n1 1\n");
  EXPECT_NE(e.find("m.mesh:11: vertices of space dimension 2: only 3D coordinates are supported"),
            std::string::npos)
      << e;
}

TEST(MfemErrors, CurvedMeshWithNodes) {
  TempDir dir;
  std::string e = readError(dir,
                            "MFEM mesh v1.0\ndimension\n3\nelements\n1\n1 4 0 1 2 3\n"
                            "boundary\n0\nvertices\n4\n\nnodes\nFiniteElementSpace\n"
                            "FiniteElementCollection: H1_3D_P2\nVDim: 3\nOrdering: 1\n");
  EXPECT_NE(e.find("m.mesh:12: curved MFEM meshes ('nodes' with a FiniteElementSpace instead of "
                   "vertex coordinates) are not supported"),
            std::string::npos)
      << e;
}

TEST(MfemErrors, BadElementsAndIds) {
  TempDir dir;
  std::string e = readError(dir, "MFEM mesh v1.0\ndimension\n3\nelements\n1\n1 9 0 1 2 3\n");
  EXPECT_NE(e.find("m.mesh:6: unknown MFEM geometry type 9 (expected 0..7"), std::string::npos)
      << e;
  e = readError(dir,
                "MFEM mesh v1.0\ndimension\n3\nelements\n2\n1 4 0 1 2 3\n1 4 1 2 3 5\n"
                "boundary\n0\nvertices\n5\n3\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n");
  EXPECT_NE(e.find("m.mesh:7: an element names vertex 5, but the vertices section declares 5 "
                   "vertices (ids 0..4)"),
            std::string::npos)
      << e;
  e = readError(dir, "MFEM mesh v1.0\ndimension\n3\nelements\n1\n1 4 0 -1 2 3\n");
  EXPECT_NE(e.find("m.mesh:6: elements row 1 names vertex -1"), std::string::npos) << e;
  e = readError(dir, "MFEM mesh v1.0\ndimension\n3\nelements\n3\n1 4 0 1 2 3\n1 4 1 2 3\n");
  EXPECT_NE(e.find("m.mesh:8: expected a vertex id, got end of file"), std::string::npos) << e;
}

TEST(MfemErrors, TruncatedAndHugeCounts) {
  TempDir dir;
  std::string e = readError(dir,
                            "MFEM mesh v1.0\ndimension\n3\nelements\n1\n1 4 0 1 2 3\n"
                            "boundary\n0\nvertices\n4\n3\n0.0 0.0 0.0\n1.0 0.0 0.0\n0.0 1.0 0.0\n");
  EXPECT_NE(e.find("m.mesh:15: the file ends after 3 of the 4 vertices declared on line 9"),
            std::string::npos)
      << e;
  e = readError(dir, "MFEM mesh v1.0\ndimension\n3\nelements\n1000000000000000\n1 4 0 1 2 3\n");
  EXPECT_NE(e.find("m.mesh:5: declared 1000000000000000 elements, but the rest of the file "
                   "(13 bytes) can hold at most 2"),
            std::string::npos)
      << e;
}

TEST(MfemErrors, UnsupportedHeadersAndSections) {
  TempDir dir;
  std::string e = readError(dir, "MFEM mesh v1.3\n" + kBody);
  EXPECT_NE(e.find("m.mesh:1: unsupported MFEM mesh header 'MFEM mesh v1.3'"), std::string::npos)
      << e;
  e = readError(dir,
                "MFEM mesh v1.1\ndimension\n3\nelements\n0\nboundary\n0\n"
                "vertex_parents\n0\n");
  EXPECT_NE(e.find("m.mesh:8: nonconforming MFEM meshes ('vertex_parents') are not supported"),
            std::string::npos)
      << e;
  e = readError(dir, "MFEM mesh v1.0\ndimension\n3\nextra\n");
  EXPECT_NE(e.find("m.mesh:4: unexpected 'extra' (expected dimension, elements, boundary or "
                   "vertices)"),
            std::string::npos)
      << e;
  e = readError(dir, "MFEM mesh v1.0\ndimension\n3\nelements\n0\nboundary\n0\n");
  EXPECT_NE(e.find("m.mesh: no vertices section"), std::string::npos) << e;
}

TEST(MfemErrors, EveryTruncationAndMutationFailsCleanly) {
  // Each prefix and each single-byte change either reads or throws MeshIoError, never another
  // exception, a crash or a hang.
  TempDir dir;
  const std::string text = "MFEM mesh v1.0\n" + kBody;
  auto attempt = [&](const std::string& t) -> bool {
    try {
      readText(dir, t);
      return true;
    } catch (const MeshIoError&) {
      return false;
    }
  };
  ASSERT_TRUE(attempt(text));
  const size_t lastVertexRow = text.rfind("1 1 1");
  for (size_t len = 0; len < text.size(); ++len) {
    bool ok = attempt(text.substr(0, len));
    if (len < lastVertexRow) {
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
