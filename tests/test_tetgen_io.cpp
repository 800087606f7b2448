// TetGen .node/.ele reading and writing: real and tetgen-made meshes, the numbering base,
// attributes and markers as fields, write/read round trips, and positional errors on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <map>
#include <set>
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

ReadResult readPair(const TempDir& dir, const std::string& node, const std::string& ele) {
  test::writeText(dir.file("m.node"), node);
  test::writeText(dir.file("m.ele"), ele);
  return io::readMesh(dir.file("m.node"));
}

std::string readPairError(const TempDir& dir, const std::string& node, const std::string& ele) {
  return errorOf([&] { readPair(dir, node, ele); });
}

std::string firstFinding(const ValidationReport& r) {
  return r.findings.empty() ? "" : r.findings[0].message;
}

std::array<uint32_t, 4> sorted(Tet t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Five points, two tets sharing the face (1, 2, 3).
const char* kNode0 =
    "5 3 0 0\n"
    "0 0 0 0\n"
    "1 1 0 0\n"
    "2 0 1 0\n"
    "3 0 0 1\n"
    "4 1 1 1\n";
const char* kEle0 =
    "2 4 0\n"
    "0 0 1 2 3\n"
    "1 1 2 3 4\n";

double totalVolume(const TetMesh& m) {
  double v = 0;
  for (const Tet& t : m.tets)
    v += signedVolume6(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], m.positions[t[3]]) /
         6;
  return v;
}

// Every directed edge of the boundary triangles appears once and its reverse once: the boundary
// is a closed, consistently oriented 2-manifold.
void expectClosedOrientedSurface(const std::vector<Tri>& tris) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (const Tri& t : tris)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  size_t bad = 0;
  for (const auto& [e, n] : directed) {
    auto rev = directed.find({e.second, e.first});
    if (n != 1 || rev == directed.end() || rev->second != 1) ++bad;
  }
  EXPECT_EQ(bad, 0u) << "edges not shared by exactly two consistently oriented triangles";
  EXPECT_EQ(directed.size(), tris.size() * 3);
}

TetMesh withTestFields(TetMesh m) {
  const size_t n = m.vertexCount();
  Field vel{"velocity", 3, {}}, dist{"wall distance", 1, {}}, odd{"100%: #odd\tname", 1, {}};
  for (size_t i = 0; i < n; ++i) {
    const Vec3& p = m.positions[i];
    vel.values.push_back(static_cast<float>(std::sin(p[0] * 7.1)));
    vel.values.push_back(static_cast<float>(p[1] / 3.0));
    vel.values.push_back(static_cast<float>(-p[2] * 1e-30));
    dist.values.push_back(static_cast<float>(std::sqrt(p[0] * p[0] + p[1] * p[1]) * 1e20));
    odd.values.push_back(i % 3 == 0 ? -0.0f : 1.0f / static_cast<float>(i + 1));
  }
  odd.values[0] = 1e-40f;  // a denormal float
  m.fields = {vel, dist, odd};
  return m;
}

// Write with writeTetGen, read back through readMesh, and expect the identical mesh.
void expectRoundTrip(const TetMesh& mesh, const std::string& label) {
  TempDir dir;
  std::string node, ele;
  io::writeTetGen(mesh, node, ele);
  test::writeText(dir.file("rt.node"), node);
  test::writeText(dir.file("rt.ele"), ele);
  ReadResult back = io::readMesh(dir.file("rt.node"));
  EXPECT_EQ(back.stats.flippedTets, 0u) << label;
  EXPECT_EQ(back.stats.droppedVertices, 0u) << label;
  EXPECT_TRUE(mesh == back.mesh) << label << ": the mesh read back differs";
  ASSERT_EQ(back.mesh.fields.size(), mesh.fields.size()) << label;
  for (size_t f = 0; f < mesh.fields.size(); ++f) {
    EXPECT_EQ(back.mesh.fields[f].name, mesh.fields[f].name) << label;
    EXPECT_EQ(back.mesh.fields[f].components, mesh.fields[f].components) << label;
  }
  // Writing is deterministic.
  std::string node2, ele2;
  io::writeTetGen(back.mesh, node2, ele2);
  EXPECT_EQ(node, node2) << label;
  EXPECT_EQ(ele, ele2) << label;
}

}  // namespace

// ---- Real and tetgen-made meshes ----------------------------------------------------------------

TEST(TetGenRead, RealOctahedron) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  ReadResult r = io::readMesh(dir + "/sfepy_octahedron.node");
  EXPECT_EQ(r.mesh.vertexCount(), 330u);
  EXPECT_EQ(r.mesh.tetCount(), 1224u);
  EXPECT_NE(r.stats.format.find("1-based"), std::string::npos) << r.stats.format;
  EXPECT_TRUE(r.stats.notes.empty()) << ::testing::PrintToString(r.stats.notes);
  EXPECT_TRUE(r.mesh.fields.empty());
  // The region attribute column, read here by splitting the .ele file's lines.
  std::istringstream ele(test::readText(dir + "/sfepy_octahedron.ele"));
  std::string line;
  std::getline(ele, line);
  std::vector<int32_t> column;
  while (std::getline(ele, line)) {
    std::istringstream row(line.substr(0, line.find('#')));
    std::vector<std::string> values{std::istream_iterator<std::string>(row), {}};
    if (values.size() == 6) column.push_back(std::stoi(values[5]));
  }
  ASSERT_EQ(column.size(), 1224u);
  ASSERT_EQ(r.mesh.regions.size(), 1u);
  EXPECT_EQ(r.mesh.regions[0], (CellLabels{"tetgen:region", column}));
  EXPECT_TRUE(r.mesh.cellFields.empty());
  EXPECT_EQ(r.stats.flippedTets, 0u);
  EXPECT_EQ(r.stats.droppedVertices, 0u);
  ValidationReport v = validate(r.mesh);
  EXPECT_TRUE(v.ok()) << firstFinding(v);
  // The first point "1 0 0 0" and the first tet "1 20 154 122 258" in 0-based form.
  EXPECT_EQ(r.mesh.positions[0], (Vec3{0, 0, 0}));
  EXPECT_EQ(sorted(r.mesh.tets[0]), (std::array<uint32_t, 4>{19, 121, 153, 257}));
  // The .ele name and the bare stem find the same pair of files.
  EXPECT_TRUE(io::readMesh(dir + "/sfepy_octahedron.ele").mesh == r.mesh);
  EXPECT_TRUE(io::readMesh(dir + "/sfepy_octahedron").mesh == r.mesh);
}

TEST(TetGenRead, DelaunayOfRandomPoints) {
  TempDir dir;
  std::string stem = test::tetgenRandomPoints(dir.file("pts"), 10000, 20240611);
  std::vector<double> fractions;
  ReadResult r =
      io::readMesh(stem + ".node", io::Format::Auto, [&](double f) { fractions.push_back(f); });
  EXPECT_EQ(r.mesh.vertexCount(), 10000u);
  double ratio = static_cast<double>(r.mesh.tetCount()) / r.mesh.vertexCount();
  EXPECT_GT(ratio, 6.2);
  EXPECT_LT(ratio, 7.0);
  EXPECT_NE(r.stats.format.find("0-based"), std::string::npos) << r.stats.format;
  ValidationReport v = validate(r.mesh);
  EXPECT_TRUE(v.ok()) << firstFinding(v);
  // The convex hull of points in the unit cube fills most of it.
  EXPECT_GT(totalVolume(r.mesh), 0.95);
  EXPECT_LT(totalVolume(r.mesh), 1.0);
  // Progress: called repeatedly, non-decreasing, within [0, 1].
  EXPECT_GE(fractions.size(), 10u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_GE(fractions.front(), 0.0);
  EXPECT_LE(fractions.back(), 1.0);
}

TEST(TetGenRead, QualityMeshOfLShapedPrism) {
  TempDir dir;
  // An L-shaped prism (area 3, height 1) as a piecewise linear complex; corner markers 5, facet
  // markers 1 (bottom), 2 (top), 3 (sides). TetGen manual section 5.2.2 (.poly files).
  std::ostringstream poly;
  const double xy[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  poly << "12 3 0 1\n";
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < 6; ++i)
      poly << z * 6 + i << ' ' << xy[i][0] << ' ' << xy[i][1] << ' ' << z << " 5\n";
  poly << "8 1\n";
  poly << "1 0 1\n6 0 1 2 3 4 5\n";
  poly << "1 0 2\n6 6 7 8 9 10 11\n";
  for (int i = 0; i < 6; ++i)
    poly << "1 0 3\n4 " << i << ' ' << (i + 1) % 6 << ' ' << (i + 1) % 6 + 6 << ' ' << i + 6
         << "\n";
  poly << "0\n0\n";
  test::writeText(dir.file("ell.poly"), poly.str());
  ASSERT_TRUE(test::runTetgen(dir.file("ell.poly"), "pq1.414a0.01"));

  ReadResult r = io::readMesh(dir.file("ell.1.node"));
  const TetMesh& m = r.mesh;
  EXPECT_GT(m.vertexCount(), 300u);  // max volume 0.01 over volume 3 needs >= 300 tets
  EXPECT_GT(m.tetCount(), 300u);
  EXPECT_LT(m.tetCount(), 20000u);
  EXPECT_NEAR(totalVolume(m), 3.0, 1e-12);
  ValidationReport v = validate(m);
  EXPECT_TRUE(v.ok()) << firstFinding(v);

  // -p makes tetgen write point boundary markers: nonzero exactly on the boundary.
  int mi = m.findField("boundary_marker");
  ASSERT_GE(mi, 0);
  const Field& markers = m.fields[mi];
  EXPECT_EQ(markers.components, 1);
  std::vector<Tri> boundary = boundaryTriangles(m);
  std::vector<bool> onBoundary(m.vertexCount(), false);
  for (const Tri& t : boundary)
    for (uint32_t i : t) onBoundary[i] = true;
  size_t interior = 0;
  std::set<float> seen;
  for (size_t i = 0; i < m.vertexCount(); ++i) {
    seen.insert(markers.values[i]);
    if (!onBoundary[i]) {
      ++interior;
      EXPECT_EQ(markers.values[i], 0.0f) << "interior vertex " << i;
    } else {
      EXPECT_NE(markers.values[i], 0.0f) << "boundary vertex " << i;
    }
  }
  EXPECT_GT(interior, 0u);
  EXPECT_TRUE(seen.count(5.0f) && seen.count(3.0f)) << "corner and side markers";

  // The tet mesh's boundary is the surface tetgen reports in .1.face, and it is closed.
  std::istringstream face(test::readText(dir.file("ell.1.face")));
  size_t faceCount = 0;
  face >> faceCount;
  EXPECT_EQ(boundary.size(), faceCount);
  expectClosedOrientedSurface(boundary);
  // Euler characteristic of a sphere-like surface: V - E + F = 2, with E = 3F/2.
  size_t bv = static_cast<size_t>(std::count(onBoundary.begin(), onBoundary.end(), true));
  EXPECT_EQ(static_cast<long>(bv) - static_cast<long>(boundary.size() * 3 / 2) +
                static_cast<long>(boundary.size()),
            2);

  expectRoundTrip(m, "tetgen quality mesh");
}

// ---- Synthetic files ------------------------------------------------------------------------

TEST(TetGenRead, ZeroBased) {
  TempDir dir;
  ReadResult r = readPair(dir, kNode0, kEle0);
  ASSERT_EQ(r.mesh.vertexCount(), 5u);
  ASSERT_EQ(r.mesh.tetCount(), 2u);
  EXPECT_EQ(r.mesh.positions[4], (Vec3{1, 1, 1}));
  EXPECT_EQ(sorted(r.mesh.tets[0]), (std::array<uint32_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(sorted(r.mesh.tets[1]), (std::array<uint32_t, 4>{1, 2, 3, 4}));
  EXPECT_EQ(r.stats.format, "tetgen .node/.ele (0-based)");
  EXPECT_TRUE(r.mesh.fields.empty());
  EXPECT_TRUE(validate(r.mesh).ok());
}

TEST(TetGenRead, OneBasedWithCommentsAndBlankLines) {
  TempDir dir;
  ReadResult r = readPair(dir,
                          "# five points\n\n5 3 0 0  # header\n"
                          "1 0 0 0\n2 1 0 0\n  # a comment line\n3 0 1 0\n4 0 0 1\n"
                          "5\t1\t1\t1\r\n# Generated by hand\n",
                          "2 4 0\n1 1 2 3 4\n2 2 3 4 5 # last\n");
  ASSERT_EQ(r.mesh.vertexCount(), 5u);
  EXPECT_EQ(r.stats.format, "tetgen .node/.ele (1-based)");
  EXPECT_EQ(r.mesh.positions[4], (Vec3{1, 1, 1}));
  EXPECT_EQ(sorted(r.mesh.tets[0]), (std::array<uint32_t, 4>{0, 1, 2, 3}));
  EXPECT_EQ(sorted(r.mesh.tets[1]), (std::array<uint32_t, 4>{1, 2, 3, 4}));
}

TEST(TetGenRead, HeaderDefaults) {
  // TetGen's reader lets the header end early: dimension 3, no attributes, no markers; and the
  // .ele header may give only the tet count (4 nodes, no attributes).
  TempDir dir;
  ReadResult r = readPair(dir, "4\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n", "1\n0 0 1 2 3\n");
  EXPECT_EQ(r.mesh.vertexCount(), 4u);
  EXPECT_EQ(r.mesh.tetCount(), 1u);
}

TEST(TetGenRead, AttributesAndMarkersBecomeFields) {
  TempDir dir;
  ReadResult r = readPair(dir,
                          "5 3 2 1\n"
                          "0 0 0 0  0.5 -1 3\n"
                          "1 1 0 0  1.5 -2 0\n"
                          "2 0 1 0  2.5 -3 0\n"
                          "3 0 0 1  3.5 -4 7\n"
                          "4 1 1 1  4.5 -5 1\n",
                          "2 4 1\n0 0 1 2 3 10\n1 1 2 3 4 20\n");
  const TetMesh& m = r.mesh;
  ASSERT_EQ(m.fields.size(), 3u);
  EXPECT_EQ(m.fields[0], (Field{"attribute_0", 1, {0.5f, 1.5f, 2.5f, 3.5f, 4.5f}}));
  EXPECT_EQ(m.fields[1], (Field{"attribute_1", 1, {-1, -2, -3, -4, -5}}));
  EXPECT_EQ(m.fields[2], (Field{"boundary_marker", 1, {3, 0, 0, 7, 1}}));
  EXPECT_TRUE(r.stats.notes.empty()) << ::testing::PrintToString(r.stats.notes);
  ASSERT_EQ(m.regions.size(), 1u);
  EXPECT_EQ(m.regions[0], (CellLabels{"tetgen:region", {10, 20}}));
}

// The first .ele attribute is the region set (named by a tetspray-region comment when there is
// one), further integer ones more region sets, and a column with a fraction a cell field.
TEST(TetGenRead, TetAttributesBecomeRegionsOrCellFields) {
  TempDir dir;
  ReadResult r = readPair(dir, kNode0,
                          "# tetspray-region: mat%20id\n"
                          "2 4 3\n0 0 1 2 3 -4 7 0.25\n1 1 2 3 4 2147483647 8 2\n");
  const TetMesh& m = r.mesh;
  ASSERT_EQ(m.regions.size(), 2u);
  EXPECT_EQ(m.regions[0], (CellLabels{"mat id", {-4, 2147483647}}));
  EXPECT_EQ(m.regions[1], (CellLabels{"tetgen:attribute_1", {7, 8}}));
  ASSERT_EQ(m.cellFields.size(), 1u);
  EXPECT_EQ(m.cellFields[0], (Field{"tetgen:attribute_2", 1, {0.25f, 2.0f}}));
  EXPECT_EQ(r.stats.notes, std::vector<std::string>{
                               "tet attribute 2 holds non-integer values: kept as the cell field "
                               "'tetgen:attribute_2'"});
  // Beyond int32, a column is not labels either; without the comment the name is TetGen's.
  r = readPair(dir, kNode0, "2 4 1\n0 0 1 2 3 1\n1 1 2 3 4 4294967296\n");
  EXPECT_TRUE(r.mesh.regions.empty());
  ASSERT_EQ(r.mesh.cellFields.size(), 1u);
  EXPECT_EQ(r.mesh.cellFields[0].name, "tetgen:region");
}

// A box of two materials: TetGen's -A labels each tet with the attribute of the region it lies
// in, so the labels follow the internal facet at x = 1.
TEST(TetGenRead, RegionAttributesOfATwoMaterialPoly) {
  TempDir dir;
  std::ostringstream poly;
  auto index = [](int x, int y, int z) { return z * 6 + y * 3 + x; };
  poly << "12 3 0 0\n";
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 3; ++x)
        poly << index(x, y, z) << ' ' << x << ' ' << y << ' ' << z << '\n';
  poly << "11 0\n";
  for (int x = 0; x < 3; ++x)  // the two ends and the interface
    poly << "1\n4 " << index(x, 0, 0) << ' ' << index(x, 1, 0) << ' ' << index(x, 1, 1) << ' '
         << index(x, 0, 1) << '\n';
  for (int x = 0; x < 2; ++x) {
    for (int z = 0; z < 2; ++z)
      poly << "1\n4 " << index(x, 0, z) << ' ' << index(x + 1, 0, z) << ' ' << index(x + 1, 1, z)
           << ' ' << index(x, 1, z) << '\n';
    for (int y = 0; y < 2; ++y)
      poly << "1\n4 " << index(x, y, 0) << ' ' << index(x + 1, y, 0) << ' ' << index(x + 1, y, 1)
           << ' ' << index(x, y, 1) << '\n';
  }
  poly << "0\n2\n1 0.5 0.5 0.5 1 0.05\n2 1.5 0.5 0.5 2 0.05\n";
  test::writeText(dir.file("two.poly"), poly.str());
  ASSERT_TRUE(test::runTetgen(dir.file("two.poly"), "pqAa0.05"));

  ReadResult r = io::readMesh(dir.file("two.1.ele"));
  const TetMesh& m = r.mesh;
  ASSERT_EQ(m.regions.size(), 1u);
  ASSERT_EQ(m.regions[0].labels.size(), m.tetCount());
  double volume[3] = {0, 0, 0};
  size_t misplaced = 0;
  for (size_t t = 0; t < m.tetCount(); ++t) {
    const int32_t label = m.regions[0].labels[t];
    ASSERT_TRUE(label == 1 || label == 2) << label;
    const Tet& tet = m.tets[t];
    double cx = 0;
    for (uint32_t v : tet) cx += m.positions[v][0] / 4;
    misplaced += (cx < 1) != (label == 1);
    volume[label] += signedVolume6(m.positions[tet[0]], m.positions[tet[1]], m.positions[tet[2]],
                                   m.positions[tet[3]]) /
                     6;
  }
  EXPECT_EQ(misplaced, 0u);
  EXPECT_NEAR(volume[1], 1.0, 1e-12);
  EXPECT_NEAR(volume[2], 1.0, 1e-12);
}

TEST(TetGenRead, FieldCommentGroupsAttributes) {
  TempDir dir;
  ReadResult r = readPair(dir,
                          "# tetspray-fields: velocity:3 wall%20distance:1 a%3Ab%25c%23:1\n"
                          "4 3 5 0\n"
                          "0 0 0 0  1 2 3  9  -1\n"
                          "1 1 0 0  4 5 6  8  -2\n"
                          "2 0 1 0  7 8 9  7  -3\n"
                          "3 0 0 1  10 11 12  6  -4\n",
                          "1 4 0\n0 0 1 2 3\n");
  const TetMesh& m = r.mesh;
  ASSERT_EQ(m.fields.size(), 3u);
  EXPECT_EQ(m.fields[0], (Field{"velocity", 3, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}}));
  EXPECT_EQ(m.fields[1], (Field{"wall distance", 1, {9, 8, 7, 6}}));
  EXPECT_EQ(m.fields[2], (Field{"a:b%c#", 1, {-1, -2, -3, -4}}));
  EXPECT_TRUE(r.stats.notes.empty());
}

TEST(TetGenRead, FieldCommentThatDoesNotMatchIsIgnoredWithANote) {
  TempDir dir;
  ReadResult r = readPair(dir,
                          "# tetspray-fields: velocity:3\n"
                          "4 3 2 0\n0 0 0 0 1 2\n1 1 0 0 3 4\n2 0 1 0 5 6\n3 0 0 1 7 8\n",
                          "1 4 0\n0 0 1 2 3\n");
  ASSERT_EQ(r.mesh.fields.size(), 2u);
  EXPECT_EQ(r.mesh.fields[0].name, "attribute_0");
  EXPECT_EQ(r.mesh.fields[1], (Field{"attribute_1", 1, {2, 4, 6, 8}}));
  ASSERT_EQ(r.stats.notes.size(), 1u);
  EXPECT_NE(r.stats.notes[0].find("m.node:1: tetspray-fields comment describes 3 attribute "
                                  "values but the header declares 2"),
            std::string::npos)
      << r.stats.notes[0];

  ReadResult bad = readPair(dir,
                            "# tetspray-fields: velocity:2 x:1\n"
                            "4 3 3 0\n0 0 0 0 1 2 3\n1 1 0 0 3 4 5\n2 0 1 0 5 6 7\n"
                            "3 0 0 1 7 8 9\n",
                            "1 4 0\n0 0 1 2 3\n");
  ASSERT_EQ(bad.mesh.fields.size(), 3u);
  EXPECT_EQ(bad.mesh.fields[2].name, "attribute_2");
  ASSERT_EQ(bad.stats.notes.size(), 1u);
  EXPECT_NE(bad.stats.notes[0].find("'velocity:2' is not <name>:<1 or 3>"), std::string::npos)
      << bad.stats.notes[0];
}

TEST(TetGenRead, TenNodeTetsKeepCorners) {
  // One quadratic tet: corners 0..3, then the six mid-edge nodes 4..9 (TetGen -o2 output).
  TempDir dir;
  ReadResult r = readPair(dir,
                          "10 3 1 0\n"
                          "0 0 0 0 0\n1 1 0 0 1\n2 0 1 0 2\n3 0 0 1 3\n"
                          "4 .5 0 0 4\n5 .5 .5 0 5\n6 0 .5 0 6\n"
                          "7 0 0 .5 7\n8 .5 0 .5 8\n9 0 .5 .5 9\n",
                          "1 10 0\n0 0 1 2 3 4 5 6 7 8 9\n");
  ASSERT_EQ(r.mesh.tetCount(), 1u);
  EXPECT_EQ(r.mesh.vertexCount(), 4u);
  EXPECT_EQ(r.stats.droppedVertices, 6u);  // the unreferenced mid-edge nodes
  EXPECT_EQ(sorted(r.mesh.tets[0]), (std::array<uint32_t, 4>{0, 1, 2, 3}));
  ASSERT_EQ(r.mesh.fields.size(), 1u);
  EXPECT_EQ(r.mesh.fields[0].values, (std::vector<float>{0, 1, 2, 3}));
  EXPECT_EQ(r.stats.notes,
            std::vector<std::string>{"10-node (quadratic) tets: only the 4 corner nodes are kept"});
}

// ---- Writing ----------------------------------------------------------------------------------

TEST(TetGenWrite, ExactText) {
  TetMesh m;
  m.positions = {{0, 0, 0}, {0.1, 0, 0}, {0, 1, 0}, {0, 0, -1e-300}};
  m.tets = {{0, 1, 2, 3}};
  m.fields = {Field{"v", 3, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 0.1f}},
              Field{"a b", 1, {0, -1, 0.5f, 1e30f}}};
  std::string node, ele;
  io::writeTetGen(m, node, ele);
  EXPECT_EQ(node,
            "# tetspray-fields: v:3 a%20b:1\n"
            "4 3 4 0\n"
            "0 0 0 0 1 2 3 0\n"
            "1 0.10000000000000001 0 0 4 5 6 -1\n"
            "2 0 1 0 7 8 9 0.5\n"
            "3 0 0 -1e-300 10 11 0.100000001 1.00000002e+30\n");
  EXPECT_EQ(ele, "1 4 0\n0 0 1 2 3\n");

  m.fields.clear();
  io::writeTetGen(m, node, ele);
  EXPECT_EQ(node.substr(0, 8), "4 3 0 0\n");
}

// The first region set is the .ele attribute, named by a comment; other per-tet data have no
// place in the format.
TEST(TetGenWrite, WritesTheFirstRegionSet) {
  TetMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}};
  m.regions = {{"gmsh:physical #1", {-7}}, {"other", {3}}};
  m.cellFields = {Field{"stress", 1, {2.5f}}};
  std::string node, ele;
  io::writeTetGen(m, node, ele);
  EXPECT_EQ(ele, "# tetspray-region: gmsh%3Aphysical%20%231\n1 4 1\n0 0 1 2 3 -7\n");
  TempDir dir;
  ReadResult r = readPair(dir, node, ele);
  ASSERT_EQ(r.mesh.regions.size(), 1u);
  EXPECT_EQ(r.mesh.regions[0], m.regions[0]);
  EXPECT_TRUE(r.mesh.cellFields.empty());
  m.regions[0].labels.clear();
  std::string e = errorOf([&] { io::writeTetGen(m, node, ele); });
  EXPECT_NE(e.find("region labels 'gmsh:physical #1': 0 labels for 1 tets"), std::string::npos)
      << e;
}

TEST(TetGenWrite, RejectsInconsistentField) {
  TetMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}};
  m.fields = {Field{"short", 1, {1, 2, 3}}};
  std::string node, ele;
  std::string e = errorOf([&] { io::writeTetGen(m, node, ele); });
  EXPECT_NE(e.find("field 'short': 3 values with 1 components for 4 vertices"), std::string::npos)
      << e;
}

TEST(TetGenWrite, RoundTripTetgenMeshWithFields) {
  TempDir dir;
  std::string stem = test::tetgenRandomPoints(dir.file("pts"), 2000, 7);
  ReadResult r = io::readMesh(stem + ".node");
  TetMesh m = withTestFields(r.mesh);
  // Coordinates that need all 17 significant digits; a uniform scale keeps every orientation.
  for (Vec3& p : m.positions)
    for (double& c : p) c = c / 3.0 + 0.1;
  ASSERT_EQ(validate(m).count(Problem::NegativeOrientation), 0u);
  expectRoundTrip(m, "tetgen mesh with fields");
  // Also through writeMesh (atomic files) and the bare stem.
  io::writeMesh(dir.file("out.node"), m);
  EXPECT_TRUE(io::readMesh(dir.file("out")).mesh == m);
}

TEST(TetGenWrite, RoundTripRealMeshes) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  for (const char* file : {"sfepy_octahedron.node", "sfepy_elbow.mesh", "mfem_beam-tet.mesh"}) {
    ReadResult r = io::readMesh(dir + "/" + file);
    expectRoundTrip(r.mesh, file);
    expectRoundTrip(withTestFields(r.mesh), std::string(file) + " with fields");
  }
}

// ---- Bad input --------------------------------------------------------------------------------

TEST(TetGenErrors, TruncatedNodeFile) {
  TempDir dir;
  // Rows long enough that the declared count could fit in the file's size.
  std::string e = readPairError(
      dir, "4 3 0 0\n0 0.125 0.25 0.5\n1 1.125 0.25 0.5\n2 0.125 1.25 0.5\n\n", kEle0);
  // At the end of input the line is the one after the last newline, as in every reader.
  EXPECT_NE(e.find("m.node:6: the file ends after 3 of the 4 points declared on line 1"),
            std::string::npos)
      << e;
  // Too short for even the declared count of minimal rows: caught before reading any row.
  e = readPairError(dir, "5 3 0 0\n0 0 0 0\n1 1 0 0\n", kEle0);
  EXPECT_NE(e.find("m.node:1: the header declares 5 points, but the rest of the file (16 bytes) "
                   "can hold at most 2"),
            std::string::npos)
      << e;
}

TEST(TetGenErrors, TooManyRowsMeansWrongCount) {
  TempDir dir;
  std::string e = readPairError(dir, std::string(kNode0) + "5 2 2 2\n", kEle0);
  EXPECT_NE(e.find("m.node:7: unexpected data after the 5 points declared on line 1"),
            std::string::npos)
      << e;
  e = readPairError(dir, kNode0, "1 4 0\n0 0 1 2 3\n1 1 2 3 4\n");
  EXPECT_NE(e.find("m.ele:3: unexpected data after the 1 tetrahedra declared on line 1"),
            std::string::npos)
      << e;
  e = readPairError(dir, kNode0, "3 4 0\n0    0 1 2 3\n1    1 2 3 4  # a comment\n");
  EXPECT_NE(e.find("m.ele:4: the file ends after 2 of the 3 tetrahedra declared on line 1"),
            std::string::npos)
      << e;
}

TEST(TetGenErrors, RowWithWrongValueCount) {
  TempDir dir;
  // The header promises a marker column that row 3 lacks.
  std::string e = readPairError(dir, "3 3 0 1\n0 0 0 0 1\n1 1 0 0 1\n2 0.5 1 0.25\n", "0 4 0\n");
  EXPECT_NE(e.find("m.node:4: point row has 4 values, expected 5 (index, x, y, z, 0 attributes, "
                   "boundary marker)"),
            std::string::npos)
      << e;
  e = readPairError(dir, kNode0, "2 4 1\n0 0 1 2 3 1\n1 1 2 3 4     \n");
  EXPECT_NE(e.find("m.ele:3: tet row has 5 values, expected 6 (index, 4 nodes, 1 attributes)"),
            std::string::npos)
      << e;
}

TEST(TetGenErrors, EleIndexOutOfRangeNamesLineAndRange) {
  TempDir dir;
  std::string e = readPairError(dir, kNode0, "2 4 0\n0 0 1 2 3\n1 1 2 3 5\n");
  EXPECT_NE(e.find("m.ele:3: node index 5 out of range: valid node indices are 0..4"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("m.node"), std::string::npos) << e;
  // 1-based .node: index 0 in the .ele is out of range.
  e = readPairError(dir, "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n", "1 4 0\n1 0 1 2 3\n");
  EXPECT_NE(e.find("m.ele:2: node index 0 out of range: valid node indices are 1..4"),
            std::string::npos)
      << e;
}

TEST(TetGenErrors, NonNumericToken) {
  TempDir dir;
  std::string e = readPairError(dir, "2 3 0 0\n0 0 0 0\n1 1 abc 0\n", kEle0);
  EXPECT_NE(e.find("m.node:3: expected the y coordinate (a number), got 'abc'"), std::string::npos)
      << e;
  e = readPairError(dir, kNode0, "2 4 0\n0 0 1 2 3\n1 1 2 3.5 4\n");
  EXPECT_NE(e.find("m.ele:3: expected a node index (an integer), got '3.5'"), std::string::npos)
      << e;
  e = readPairError(dir, "five 3 0 0\n", kEle0);
  EXPECT_NE(e.find("m.node:1: expected the number of points (an integer), got 'five'"),
            std::string::npos)
      << e;
}

TEST(TetGenErrors, HugeDeclaredCountsAreRejectedBeforeAllocating) {
  TempDir dir;
  std::string e = readPairError(dir, "1000000000000000 3 0 0\n0 0 0 0\n1 1 0 0\n", kEle0);
  EXPECT_NE(e.find("m.node:1: the header declares 1000000000000000 points, but the rest of the "
                   "file (16 bytes) can hold at most 2"),
            std::string::npos)
      << e;
  e = readPairError(dir, kNode0, "99999999999999 4 0\n0 0 1 2 3\n");
  EXPECT_NE(e.find("m.ele:1: the header declares 99999999999999 tetrahedra"), std::string::npos)
      << e;
  e = readPairError(dir, "1 3 4000000000 0\n0 0 0 0\n", kEle0);
  EXPECT_NE(e.find("m.node:1: bad number of point attributes 4000000000"), std::string::npos) << e;
}

TEST(TetGenErrors, BadNumbering) {
  TempDir dir;
  std::string e = readPairError(dir, "3 3 0 0\n0 0 0 0\n1 1 0 0\n3 0 1 0\n", "0 4 0\n");
  EXPECT_NE(e.find("m.node:4: point index 3 out of sequence, expected 2"), std::string::npos) << e;
  e = readPairError(dir, "2 3 0 0\n7 0 0 0\n8 1 0 0\n", "0 4 0\n");
  EXPECT_NE(e.find("m.node:2: the first point's index must be 0 or 1"), std::string::npos) << e;
}

TEST(TetGenErrors, BadHeaders) {
  TempDir dir;
  std::string e = readPairError(dir, "3 2 0 0\n0 0 0\n1 1 0\n2 0 1\n", "0 4 0\n");
  EXPECT_NE(e.find("m.node:1: dimension 2: only 3D .node files hold tetrahedral meshes"),
            std::string::npos)
      << e;
  e = readPairError(dir, kNode0, "# eight\n1 8 0\n0 0 1 2 3 4 0 1 2\n");
  EXPECT_NE(e.find("m.ele:2: nodes per tet must be 4 or 10, got 8"), std::string::npos) << e;
  e = readPairError(dir, "5 3 0 2\n", kEle0);
  EXPECT_NE(e.find("m.node:1: the boundary marker flag must be 0 or 1, got 2"), std::string::npos)
      << e;
  e = readPairError(dir, "# nothing\n", kEle0);
  EXPECT_NE(e.find("m.node:2: empty file: expected the .node header"), std::string::npos) << e;
  e = errorOf([&] { io::readMesh(dir.file("missing.node")); });
  EXPECT_NE(e.find("missing.node: cannot open"), std::string::npos) << e;
}

TEST(TetGenErrors, EveryTruncationAndMutationFailsCleanly) {
  // Each prefix of either file, and each single-byte change, either reads or throws MeshIoError
  // (never another exception, a crash or a hang). A prefix short of the last tet never reads.
  TempDir dir;
  const std::string node =
      "# tetspray-fields: v:1\n5 3 1 1\n0 0 0 0 1 1\n1 1 0 0 2 0\n"
      "2 0 1 0 3 0\n3 0 0 1 4 0\n4 1 1 1 5 1\n";
  const std::string ele = "2 4 1\n0 0 1 2 3 1\n1 1 2 3 4 1\n";
  auto attempt = [&](const std::string& n, const std::string& e) -> bool {
    try {
      readPair(dir, n, e);
      return true;
    } catch (const MeshIoError&) {
      return false;
    }
  };
  ASSERT_TRUE(attempt(node, ele));
  for (size_t len = 0; len + 1 < ele.size(); ++len)
    EXPECT_FALSE(attempt(node, ele.substr(0, len))) << "ele prefix " << len;
  for (size_t len = 0; len < node.size(); ++len) attempt(node.substr(0, len), ele);
  const char replacements[] = {'9', '-', 'x', '#', '\n', ' ', '.', 'e'};
  for (size_t i = 0; i < node.size(); ++i)
    for (char c : replacements) {
      std::string n = node;
      n[i] = c;
      attempt(n, ele);
    }
  for (size_t i = 0; i < ele.size(); ++i)
    for (char c : replacements) {
      std::string e = ele;
      e[i] = c;
      attempt(node, e);
    }
}
