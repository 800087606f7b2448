// Tests of the VTK legacy (.vtk) reader: a real BINARY 2.0 file, one small mesh written in five
// version/encoding variants that must all read to the same TetMesh, a TetGen round trip through
// 5.1 BINARY, and bad input with the error messages it must produce.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "decoder/mesh.h"
#include "encoder/io/mesh_io.h"
#include "tests/test_util.h"

namespace tetspray {
namespace {

using io::MeshIoError;
using io::ReadResult;

// ---- A small VTK legacy writer for the tests ---------------------------------------------------

// Appends `v` big-endian (the byte order of VTK legacy BINARY files), via an unsigned integer U of
// the same size so the result does not depend on the host's byte order.
template <typename U, typename T>
void putBigEndian(std::string& out, T v) {
  static_assert(sizeof(U) == sizeof(T), "size mismatch");
  U u;
  std::memcpy(&u, &v, sizeof u);
  for (int shift = 8 * static_cast<int>(sizeof(U) - 1); shift >= 0; shift -= 8)
    out += static_cast<char>((u >> shift) & 0xFF);
}

// Text with arrays in between: ASCII values separated by spaces, or BINARY values right after the
// keyword line. Either way a newline follows the array, as VTK's writer does.
class VtkOut {
 public:
  explicit VtkOut(bool binary) : binary_(binary) {}
  VtkOut& text(const std::string& s) {
    out_ += s;
    return *this;
  }
  // `type` is the VTK data type name the values are written as.
  VtkOut& values(const std::vector<double>& v, const std::string& type) {
    if (binary_) {
      for (double x : v) {
        if (type == "double")
          putBigEndian<uint64_t>(out_, x);
        else if (type == "float")
          putBigEndian<uint32_t>(out_, static_cast<float>(x));
        else if (type == "int")
          putBigEndian<uint32_t>(out_, static_cast<int32_t>(x));
        else if (type == "vtktypeint64")
          putBigEndian<uint64_t>(out_, static_cast<int64_t>(x));
        else if (type == "unsigned_char")
          out_ += static_cast<char>(static_cast<uint8_t>(x));
        else
          ADD_FAILURE() << "test writer: unknown type " << type;
      }
    } else {
      std::ostringstream ss;
      ss.precision(17);
      for (size_t i = 0; i < v.size(); ++i) ss << (i ? " " : "") << v[i];
      out_ += ss.str();
    }
    out_ += '\n';
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  bool binary_;
  std::string out_;
};

struct VtkCell {
  int type;
  std::vector<int64_t> ids;
};

std::string header(const std::string& version, bool binary) {
  return "# vtk DataFile Version " + version + "\ntetspray test mesh\n" +
         (binary ? "BINARY\n" : "ASCII\n") + "DATASET UNSTRUCTURED_GRID\n";
}

std::vector<double> flatten(const std::vector<Vec3>& points) {
  std::vector<double> v;
  for (const Vec3& p : points) v.insert(v.end(), p.begin(), p.end());
  return v;
}

// CELLS (in the layout of `version`) and CELL_TYPES.
void writeCells(VtkOut& o, const std::vector<VtkCell>& cells, const std::string& version) {
  std::vector<double> types;
  for (const VtkCell& c : cells) types.push_back(c.type);
  if (version[0] == '5') {
    std::vector<double> offsets{0}, conn;
    for (const VtkCell& c : cells) {
      conn.insert(conn.end(), c.ids.begin(), c.ids.end());
      offsets.push_back(static_cast<double>(conn.size()));
    }
    o.text("CELLS " + std::to_string(offsets.size()) + " " + std::to_string(conn.size()) + "\n");
    o.text("OFFSETS vtktypeint64\n").values(offsets, "vtktypeint64");
    o.text("CONNECTIVITY vtktypeint64\n").values(conn, "vtktypeint64");
  } else {
    std::vector<double> list;
    for (const VtkCell& c : cells) {
      list.push_back(static_cast<double>(c.ids.size()));
      list.insert(list.end(), c.ids.begin(), c.ids.end());
    }
    o.text("CELLS " + std::to_string(cells.size()) + " " + std::to_string(list.size()) + "\n");
    o.values(list, "int");
  }
  o.text("CELL_TYPES " + std::to_string(cells.size()) + "\n").values(types, "int");
}

// ---- The small mesh ----------------------------------------------------------------------------

// Seven corner points used by three linear tets and one quadratic tet (VTK type 24), then the
// quadratic tet's six mid-edge points, which nothing else uses; plus a triangle and a vertex
// cell that the reader skips.
struct SmallMesh {
  std::vector<Vec3> points;
  std::vector<VtkCell> cells;
  std::vector<Tet> tets;  // the tets the reader must produce, in cell order
};

SmallMesh smallMesh() {
  SmallMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {1, 0, 1}, {0, 1, 1}};
  std::vector<Tet> corners = {{0, 1, 2, 3}, {1, 2, 3, 4}, {2, 3, 4, 6}, {1, 3, 5, 4}};
  // Positively oriented as written, so the reader's output needs no flips.
  for (Tet& t : corners) {
    auto vol = [&] {
      return signedVolume6(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
    };
    if (vol() < 0) std::swap(t[0], t[1]);
    EXPECT_GT(vol(), 0);
  }
  m.tets = corners;
  // Mid-edge points of the quadratic tet, in VTK's order: edges 01, 12, 20, 03, 13, 23.
  const Tet& q = corners[2];
  const int edgeEnds[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
  std::vector<int64_t> quadIds(q.begin(), q.end());
  for (const auto& e : edgeEnds) {
    const Vec3& a = m.points[q[e[0]]];
    const Vec3& b = m.points[q[e[1]]];
    quadIds.push_back(static_cast<int64_t>(m.points.size()));
    m.points.push_back({(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2});
  }
  auto ids = [](const Tet& t) { return std::vector<int64_t>(t.begin(), t.end()); };
  m.cells = {{10, ids(corners[0])}, {5, {0, 1, 2}},       {10, ids(corners[1])}, {1, {3}},
             {24, quadIds},         {10, ids(corners[3])}};
  return m;
}

// Per-point values of the small mesh's arrays, by point index.
double temperature(size_t i) {
  return 0.5 * static_cast<double>(i);
}
double density(size_t i) {
  return 3.0 - 0.25 * static_cast<double>(i);
}
Vec3 velocity(size_t i) {
  double x = static_cast<double>(i);
  return {x, -x, 0.25 * x};
}
double pressure(size_t i) {
  return 100.0 + static_cast<double>(i);
}
Vec3 heatFlux(size_t i) {
  return {0.5 * static_cast<double>(i), 1.0, -2.0};
}

std::vector<double> perPoint(size_t n, double (*f)(size_t)) {
  std::vector<double> v;
  for (size_t i = 0; i < n; ++i) v.push_back(f(i));
  return v;
}
std::vector<double> perPoint3(size_t n, Vec3 (*f)(size_t)) {
  std::vector<double> v;
  for (size_t i = 0; i < n; ++i) {
    Vec3 x = f(i);
    v.insert(v.end(), x.begin(), x.end());
  }
  return v;
}

// The small mesh as a VTK legacy file, with CELL_DATA (integer SCALARS and a FIELD array as region
// labels, VECTORS and a real FIELD array as cell fields, a 2-component SCALARS skipped) before
// POINT_DATA holding
// SCALARS with the default and with a named lookup table (whose own LOOKUP_TABLE section follows),
// VECTORS, TENSORS (skipped) and a FIELD with two arrays, one of them percent-encoded. Version 5
// files also get dataset-level FIELD data and a METADATA block, as VTK 9 writes them.
std::string smallMeshFile(const std::string& version, bool binary) {
  SmallMesh m = smallMesh();
  const size_t np = m.points.size(), nc = m.cells.size();
  const bool v5 = version[0] == '5';
  VtkOut o(binary);
  o.text(header(version, binary));
  if (v5) o.text("FIELD FieldData 1\nTIME 1 1 double\n").values({2.5}, "double");
  o.text("POINTS " + std::to_string(np) + " double\n").values(flatten(m.points), "double");
  if (v5)
    o.text("METADATA\nINFORMATION 1\nNAME L2_NORM_RANGE LOCATION vtkDataArray\nDATA 2 0 1.7\n\n");
  writeCells(o, m.cells, version);

  o.text("CELL_DATA " + std::to_string(nc) + "\n");
  o.text("SCALARS material int 1\nLOOKUP_TABLE mats\n").values({0, 1, 0, 1, 0, 1}, "int");
  o.text("LOOKUP_TABLE mats 2\n");
  if (binary)
    o.values({255, 0, 0, 255, 0, 0, 255, 255}, "unsigned_char");
  else
    o.values({1, 0, 0, 1, 0, 0, 1, 1}, "float");
  o.text("SCALARS zone unsigned_char\nLOOKUP_TABLE default\n")
      .values({3, 4, 5, 6, 7, 8}, "unsigned_char");
  o.text("VECTORS flow float\n")
      .values({0, 0, 0.5, 1, -1, 0.5, 2, -2, 0.5, 3, -3, 0.5, 4, -4, 0.5, 5, -5, 0.5}, "float");
  o.text("SCALARS pair float 2\nLOOKUP_TABLE default\n")
      .values(std::vector<double>(12, 0.25), "float");
  o.text("FIELD cellFields 2\nquality 1 6 double\n").values({1, 2, 3, 4, 5, 6}, "double");
  o.text("mat%20id 1 6 int\n").values({10, 11, 12, 13, 14, 15}, "int");

  o.text("POINT_DATA " + std::to_string(np) + "\n");
  o.text("SCALARS temperature float 1\nLOOKUP_TABLE default\n")
      .values(perPoint(np, temperature), "float");
  o.text("SCALARS density double\nLOOKUP_TABLE dens\n").values(perPoint(np, density), "double");
  o.text("LOOKUP_TABLE dens 1\n");
  if (binary)
    o.values({10, 20, 30, 255}, "unsigned_char");
  else
    o.values({0.1, 0.2, 0.3, 1}, "float");
  o.text("VECTORS velocity double\n").values(perPoint3(np, velocity), "double");
  o.text("TENSORS stress float\n").values(std::vector<double>(9 * np, 1.5), "float");
  o.text("FIELD FieldData 2\n");
  o.text("pressure 1 " + std::to_string(np) + " float\n").values(perPoint(np, pressure), "float");
  if (v5) o.text("METADATA\nCOMPONENT_NAMES\np\n\n");
  o.text("heat%20flux 3 " + std::to_string(np) + " double\n")
      .values(perPoint3(np, heatFlux), "double");
  return o.str();
}

// What every variant must read to: the corner points (the mid-edge points are unreferenced and
// dropped), the tets, and the point data of 1 and 3 components in file order.
TetMesh expectedSmallMesh() {
  SmallMesh m = smallMesh();
  TetMesh e;
  const size_t n = 7;
  e.positions.assign(m.points.begin(), m.points.begin() + n);
  e.tets = m.tets;
  auto field = [&](const char* name, int comps, std::vector<double> v) {
    Field f;
    f.name = name;
    f.components = comps;
    for (double x : v) f.values.push_back(static_cast<float>(x));
    e.fields.push_back(f);
  };
  field("temperature", 1, perPoint(n, temperature));
  field("density", 1, perPoint(n, density));
  field("velocity", 3, perPoint3(n, velocity));
  field("pressure", 1, perPoint(n, pressure));
  field("heat flux", 3, perPoint3(n, heatFlux));
  // The CELL_DATA of the tets: cells 0, 2, 4 and 5.
  e.regions = {{"material", {0, 0, 0, 1}}, {"zone", {3, 5, 7, 8}}, {"mat id", {10, 12, 14, 15}}};
  e.cellFields = {Field{"flow", 3, {0, 0, 0.5f, 2, -2, 0.5f, 4, -4, 0.5f, 5, -5, 0.5f}},
                  Field{"quality", 1, {1, 3, 5, 6}}};
  return e;
}

::testing::AssertionResult contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

bool hasNote(const ReadResult& r, const std::string& text) {
  for (const std::string& n : r.stats.notes)
    if (n.find(text) != std::string::npos) return true;
  return false;
}

// ---- Real file
// -----------------------------------------------------------------------------------

TEST(VtkLegacyReal, CylinderLinearBinary) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  ReadResult r = io::readMesh(dir + "/vtkdata_CylinderLinear.vtk");
  EXPECT_EQ(r.stats.format, "vtk legacy 2.0 binary");
  EXPECT_EQ(r.mesh.vertexCount(), 465u);
  EXPECT_EQ(r.mesh.tetCount(), 1522u);
  EXPECT_EQ(r.stats.skippedElements, 0u);
  ASSERT_EQ(r.mesh.fields.size(), 2u);
  int velNorm = r.mesh.findField("vel_norm"), vel = r.mesh.findField("velocity");
  ASSERT_GE(velNorm, 0);
  ASSERT_GE(vel, 0);
  EXPECT_EQ(r.mesh.fields[velNorm].components, 1);
  EXPECT_EQ(r.mesh.fields[vel].components, 3);
  // The file has no CELL_DATA section, so no per-tet data.
  EXPECT_EQ(test::readText(dir + "/vtkdata_CylinderLinear.vtk").find("CELL_DATA"),
            std::string::npos);
  EXPECT_TRUE(r.mesh.regions.empty());
  EXPECT_TRUE(r.mesh.cellFields.empty());
  for (const Field& f : r.mesh.fields) {
    ASSERT_EQ(f.values.size(), f.components * r.mesh.vertexCount()) << f.name;
    for (float v : f.values) ASSERT_TRUE(std::isfinite(v)) << f.name;
  }
  // vel_norm is the length of velocity wherever both are given (both were written as doubles).
  const Field& a = r.mesh.fields[velNorm];
  const Field& b = r.mesh.fields[vel];
  for (size_t i = 0; i < r.mesh.vertexCount(); ++i) {
    double x = b.values[3 * i], y = b.values[3 * i + 1], z = b.values[3 * i + 2];
    ASSERT_NEAR(a.values[i], std::sqrt(x * x + y * y + z * z), 1e-4) << "vertex " << i;
  }
  ValidationReport report = validate(r.mesh);
  EXPECT_TRUE(report.ok()) << (report.findings.empty() ? "" : report.findings[0].message);
}

// ---- Synthetic variants ------------------------------------------------------------------------

struct Variant {
  const char* version;
  bool binary;
  const char* format;
};

class VtkLegacyVariants : public ::testing::TestWithParam<Variant> {};

TEST_P(VtkLegacyVariants, ReadsTheSmallMesh) {
  const Variant& v = GetParam();
  test::TempDir dir;
  std::string path = dir.file("small.vtk");
  test::writeText(path, smallMeshFile(v.version, v.binary));
  ReadResult r = io::readMesh(path);
  EXPECT_EQ(r.stats.format, v.format);
  TetMesh expected = expectedSmallMesh();
  EXPECT_EQ(r.mesh.positions, expected.positions);
  EXPECT_EQ(r.mesh.tets, expected.tets);
  ASSERT_EQ(r.mesh.fields.size(), expected.fields.size());
  for (size_t i = 0; i < expected.fields.size(); ++i) {
    EXPECT_EQ(r.mesh.fields[i].name, expected.fields[i].name);
    EXPECT_EQ(r.mesh.fields[i].components, expected.fields[i].components);
    EXPECT_EQ(r.mesh.fields[i].values, expected.fields[i].values) << expected.fields[i].name;
  }
  EXPECT_EQ(r.mesh, expected);
  EXPECT_EQ(r.stats.skippedElements, 2u);  // the triangle and the vertex
  EXPECT_TRUE(hasNote(r, "1 VTK_TRIANGLE cell")) << ::testing::PrintToString(r.stats.notes);
  EXPECT_TRUE(hasNote(r, "1 VTK_VERTEX cell")) << ::testing::PrintToString(r.stats.notes);
  EXPECT_TRUE(hasNote(r, "1 VTK_QUADRATIC_TETRA cell")) << ::testing::PrintToString(r.stats.notes);
  EXPECT_TRUE(hasNote(r, "'stress' (TENSORS)")) << ::testing::PrintToString(r.stats.notes);
  EXPECT_TRUE(hasNote(r, "cell data 'pair' (SCALARS with 2 components) skipped"))
      << ::testing::PrintToString(r.stats.notes);
  EXPECT_EQ(r.stats.flippedTets, 0u);
  EXPECT_EQ(r.stats.droppedVertices, 6u);  // the quadratic tet's mid-edge points
}

INSTANTIATE_TEST_SUITE_P(AllLayouts, VtkLegacyVariants,
                         ::testing::Values(Variant{"2.0", false, "vtk legacy 2.0 ascii"},
                                           Variant{"2.0", true, "vtk legacy 2.0 binary"},
                                           Variant{"4.2", false, "vtk legacy 4.2 ascii"},
                                           Variant{"5.1", false, "vtk legacy 5.1 ascii"},
                                           Variant{"5.1", true, "vtk legacy 5.1 binary"}),
                         [](const ::testing::TestParamInfo<Variant>& info) {
                           std::string s = std::string("v") + info.param.version +
                                           (info.param.binary ? "Binary" : "Ascii");
                           for (char& c : s)
                             if (c == '.') c = '_';
                           return s;
                         });

const std::string kFourPoints = "POINTS 4 float\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";

TEST(VtkLegacy, AllVariantsReadIdentically) {
  ReadResult first;
  io::readVtkLegacy("a.vtk", smallMeshFile("2.0", false), first, nullptr);
  io::finishMesh("a.vtk", first);
  for (const auto& [version, binary] : std::vector<std::pair<std::string, bool>>{
           {"2.0", true}, {"3.0", false}, {"4.2", true}, {"5.1", false}, {"5.1", true}}) {
    ReadResult r;
    io::readVtkLegacy("b.vtk", smallMeshFile(version, binary), r, nullptr);
    io::finishMesh("b.vtk", r);
    EXPECT_EQ(r.mesh, first.mesh) << version << (binary ? " binary" : " ascii");
  }
}

TEST(VtkLegacy, FieldArraysOfOtherShapes) {
  // NULL_ARRAY stands for a missing array; 2-component arrays are skipped; integer data become
  // float fields; SCALARS without numComp (the pre-2.3 form) have one component.
  std::string data = header("4.2", false) +
                     "POINTS 4 float\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                     "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n"
                     "POINT_DATA 4\nFIELD FieldData 3\nNULL_ARRAY\nuv 2 4 float\n0 0 1 0 0 1 1 1\n"
                     "region%2Did 1 4 unsigned_short\n7 7 8 65535\n"
                     "SCALARS s double\nLOOKUP_TABLE default\n-1 -2 -3 -4\n";
  ReadResult r;
  io::readVtkLegacy("f.vtk", data, r, nullptr);
  ASSERT_EQ(r.mesh.fields.size(), 2u);
  EXPECT_EQ(r.mesh.fields[0].name, "region-id");
  EXPECT_EQ(r.mesh.fields[0].values, (std::vector<float>{7, 7, 8, 65535}));
  EXPECT_EQ(r.mesh.fields[1].name, "s");
  EXPECT_EQ(r.mesh.fields[1].values, (std::vector<float>{-1, -2, -3, -4}));
  EXPECT_TRUE(hasNote(r, "'uv' (FIELD array with 2 components) skipped"))
      << ::testing::PrintToString(r.stats.notes);
  EXPECT_EQ(r.stats.format, "vtk legacy 4.2 ascii");
}

// CELL_DATA may come before the cells (kept per cell until CELL_TYPES says which are tets);
// integer labels beyond int32 are not labels; a count that does not match the cells is an error.
TEST(VtkLegacy, CellDataBeforeTheCells) {
  const std::string cells = "CELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 2\n10 5\n";
  const std::string cellData =
      "CELL_DATA 2\nSCALARS big long 1\nLOOKUP_TABLE default\n4294967296 1\n"
      "SCALARS id short\nLOOKUP_TABLE default\n-3 4\nNORMALS n int\n1 2 3 4 5 6\n";
  ReadResult r;
  io::readVtkLegacy("c.vtk", header("4.2", false) + kFourPoints + cellData + cells, r, nullptr);
  io::finishMesh("c.vtk", r);
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"id", {-3}}}));
  EXPECT_EQ(r.mesh.cellFields, (std::vector<Field>{{"n", 3, {1, 2, 3}}}));
  EXPECT_TRUE(hasNote(r,
                      "CELL_DATA SCALARS 'big' skipped: value 4294967296 does not fit a 32-bit "
                      "region label"))
      << ::testing::PrintToString(r.stats.notes);
  ReadResult bad;
  std::string data = header("4.2", false) + kFourPoints + cellData;
  data.replace(data.find("CELL_DATA 2"), 11, "CELL_DATA 3");
  data.replace(data.find("4294967296 1"), 12, "1 2 3");
  data.replace(data.find("-3 4"), 4, "-3 4 5");
  data.replace(data.find("1 2 3 4 5 6"), 11, "1 2 3 4 5 6 7 8 9");
  try {
    io::readVtkLegacy("c.vtk", data + cells, bad, nullptr);
    ADD_FAILURE() << "no error";
  } catch (const MeshIoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "c.vtk: CELL_DATA declares 3 values, but CELLS declares 2 cells");
  }
}

// ---- TetGen round trip
// ---------------------------------------------------------------------------

TEST(VtkLegacy, TetgenMeshRoundTripsThrough51Binary) {
  test::TempDir dir;
  std::string stem = test::tetgenRandomPoints(dir.file("pts"), 1000, 20240611);
  ReadResult tg = io::readMesh(stem + ".node");
  ASSERT_EQ(tg.mesh.vertexCount(), 1000u);
  ASSERT_GT(tg.mesh.tetCount(), 4000u);

  std::vector<VtkCell> cells;
  for (const Tet& t : tg.mesh.tets) cells.push_back({10, {t[0], t[1], t[2], t[3]}});
  VtkOut o(true);
  o.text(header("5.1", true));
  o.text("POINTS " + std::to_string(tg.mesh.vertexCount()) + " double\n")
      .values(flatten(tg.mesh.positions), "double");
  writeCells(o, cells, "5.1");
  std::string path = dir.file("pts.vtk");
  test::writeText(path, o.str());

  std::vector<double> fractions;
  ReadResult back = io::readMesh(path, io::Format::Auto, [&](double f) { fractions.push_back(f); });
  EXPECT_EQ(back.stats.format, "vtk legacy 5.1 binary");
  EXPECT_EQ(back.mesh, tg.mesh);
  EXPECT_EQ(back.stats.flippedTets, 0u);
  EXPECT_EQ(back.stats.droppedVertices, 0u);
  // Progress was reported, in order, within [0, 1].
  ASSERT_GE(fractions.size(), 3u);
  for (size_t i = 0; i < fractions.size(); ++i) {
    EXPECT_GE(fractions[i], 0.0);
    EXPECT_LE(fractions[i], 1.0);
    if (i > 0) {
      EXPECT_GE(fractions[i], fractions[i - 1]);
    }
  }
}

// ---- Bad input ---------------------------------------------------------------------------------

// The message of the MeshIoError reading `data` throws ("no error" if none). Any other exception
// (std::bad_alloc from an unchecked count, say) escapes and fails the test.
std::string readError(const std::string& data) {
  try {
    ReadResult r;
    io::readVtkLegacy("bad.vtk", data, r, nullptr);
  } catch (const MeshIoError& e) {
    return e.what();
  }
  return "no error";
}

const std::string kTetPoints = "POINTS 4 float\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";  // lines 5-9

TEST(VtkLegacyErrors, TruncatedBinaryPoints) {
  std::string head = header("2.0", true) + "POINTS 8 double\n";
  std::string data = head + std::string(100, '\0');
  EXPECT_EQ(readError(data), "bad.vtk: byte offset " + std::to_string(head.size()) +
                                 ": expected 24 double values of POINTS (192 bytes), but only "
                                 "100 remain");
}

TEST(VtkLegacyErrors, TruncatedBinaryConnectivity) {
  VtkOut o(true);
  o.text(header("5.1", true) + "POINTS 4 float\n")
      .values({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, "float");
  o.text("CELLS 2 4\nOFFSETS vtktypeint64\n").values({0, 4}, "vtktypeint64");
  o.text("CONNECTIVITY vtktypeint64\n");
  std::string data = o.str();
  size_t start = data.size();
  data += std::string(20, '\0');  // 4 ids need 32 bytes
  EXPECT_EQ(readError(data), "bad.vtk: byte offset " + std::to_string(start) +
                                 ": expected 4 vtktypeint64 values of CONNECTIVITY (32 bytes), but "
                                 "only 20 remain");
}

TEST(VtkLegacyErrors, NonNumericTokenNamesTheLine) {
  std::string data = header("2.0", false) + "POINTS 4 float\n0 0 0\n1 0 0\n0 x1 0\n0 0 1\n";
  std::string msg = readError(data);
  EXPECT_TRUE(contains(msg, "bad.vtk:8: "));
  EXPECT_TRUE(contains(msg, "POINTS"));
  EXPECT_TRUE(contains(msg, "'x1'"));

  data = header("2.0", false) + kTetPoints + "CELLS 1 5\n4 0 1 2.5 3\n";
  msg = readError(data);
  EXPECT_TRUE(contains(msg, "bad.vtk:11: "));
  EXPECT_TRUE(contains(msg, "an integer"));
  EXPECT_TRUE(contains(msg, "'2.5'"));
}

TEST(VtkLegacyErrors, CellIndexOutOfRange) {
  std::string data =
      header("2.0", false) + kTetPoints + "CELLS 2 10\n4 0 1 2 3\n4 0 1 2 9\nCELL_TYPES 2\n10 10\n";
  EXPECT_EQ(readError(data),
            "bad.vtk:12: cell 1 names point 9, but there are only 4 points (ids are 0-based)");

  data = header("5.1", false) + kTetPoints +
         "CELLS 3 8\nOFFSETS vtktypeint64\n0 4 8\nCONNECTIVITY vtktypeint64\n0 1 2 3\n3 2 -1 0\n";
  EXPECT_EQ(readError(data), "bad.vtk:15: cell 1 names point -1, which is negative");

  // BINARY: the message names the byte offset of the bad id.
  VtkOut o(true);
  o.text(header("2.0", true) + "POINTS 4 float\n")
      .values({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}, "float");
  o.text("CELLS 1 5\n");
  size_t cellsStart = o.str().size();
  o.values({4, 0, 1, 4, 3}, "int");
  EXPECT_EQ(readError(o.str()), "bad.vtk: byte offset " + std::to_string(cellsStart + 12) +
                                    ": cell 0 names point 4, but there are only 4 points (ids "
                                    "are 0-based)");
}

TEST(VtkLegacyErrors, WrongDatasetType) {
  std::string data =
      "# vtk DataFile Version 2.0\nvolume\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 3 4 6\n"
      "ORIGIN 0 0 0\nSPACING 1 1 1\n";
  std::string msg = readError(data);
  EXPECT_TRUE(contains(msg, "bad.vtk:4: "));
  EXPECT_TRUE(contains(msg, "'STRUCTURED_POINTS'"));
  EXPECT_TRUE(contains(msg, "UNSTRUCTURED_GRID only"));
  EXPECT_TRUE(contains(readError("# vtk DataFile Version 3.0\nx\nBINARY\nDATASET POLYDATA\n"),
                       "'POLYDATA' is not supported"));
}

TEST(VtkLegacyErrors, UnsupportedVersion) {
  EXPECT_EQ(readError("# vtk DataFile Version 1.0\nold\nASCII\nDATASET UNSTRUCTURED_GRID\n"),
            "bad.vtk:1: VTK legacy file version 1.0 is not supported (tetspray reads versions 2.0 "
            "to 5.1)");
  EXPECT_TRUE(
      contains(readError("# vtk DataFile Version 5.2\nnew\nASCII\nDATASET UNSTRUCTURED_GRID\n"),
               "version 5.2 is not supported"));
  EXPECT_TRUE(contains(readError("# vtk DataFile Version two\nx\nASCII\n"),
                       "cannot read the VTK legacy file version 'two'"));
  EXPECT_TRUE(
      contains(readError("solid cube\nfacet normal 0 0 1\n"), "bad.vtk:1: not a VTK legacy file"));
}

TEST(VtkLegacyErrors, HugeCountsInATinyFileAreErrorsNotAllocations) {
  std::string msg = readError(header("2.0", false) + "POINTS 1000000000 float\n0 0 0\n");
  EXPECT_TRUE(contains(msg, "bad.vtk:5: POINTS: 3000000000 values declared, but the 7 bytes"));

  msg = readError(header("2.0", true) + "POINTS 1000000000 double\n" + std::string(24, '\0'));
  EXPECT_TRUE(contains(msg,
                       "expected 3000000000 double values of POINTS (24000000000 bytes), "
                       "but only 24 remain"));

  msg = readError(header("2.0", false) + "POINTS 1000000000000 float\n0 0 0\n");
  EXPECT_TRUE(contains(msg, "bad.vtk:5: POINTS 1000000000000: too many points"));
  msg = readError(header("2.0", true) + "POINTS 9223372036854775807 double\n");
  EXPECT_TRUE(contains(msg, "too many points"));

  msg = readError(header("4.2", false) + kTetPoints + "CELLS 4000000000 4000000000\n4 0 1 2 3\n");
  EXPECT_TRUE(contains(msg, "bad.vtk:10: CELLS: 4000000000 values declared"));

  msg = readError(header("5.1", false) + kTetPoints +
                  "CELLS 900000000000 3600000000000\nOFFSETS vtktypeint64\n0 4\n");
  EXPECT_TRUE(contains(msg, "bad.vtk:11: OFFSETS: 900000000000 values declared"));

  msg = readError(header("2.0", false) + kTetPoints +
                  "POINT_DATA 4\nFIELD f 1\nbig 1000000000 4 float\n0 0 0 0\n");
  EXPECT_TRUE(contains(msg, "FIELD array 'big': 4000000000 values declared"));
}

TEST(VtkLegacyErrors, CellTypesCountMismatch) {
  std::string data =
      header("2.0", false) + kTetPoints + "CELLS 2 9\n4 0 1 2 3\n3 0 1 2\nCELL_TYPES 3\n10\n5\n5\n";
  EXPECT_EQ(readError(data), "bad.vtk:13: CELL_TYPES declares 3 cells, but CELLS declares 2");
}

TEST(VtkLegacyErrors, PointDataCountMismatch) {
  std::string data = header("2.0", false) + kTetPoints +
                     "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nPOINT_DATA 5\n"
                     "SCALARS s float\nLOOKUP_TABLE default\n1 2 3 4 5\n";
  EXPECT_EQ(readError(data),
            "bad.vtk:14: POINT_DATA declares 5 values, but POINTS declares 4 points");
}

TEST(VtkLegacyErrors, InconsistentCells) {
  // A tet cell that does not have 4 points.
  std::string data = header("2.0", false) + kTetPoints + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n10\n";
  EXPECT_EQ(readError(data), "bad.vtk:13: cell 0 is a VTK_TETRA with 3 points, expected 4");
  // A row longer than the declared list.
  data = header("2.0", false) + kTetPoints + "CELLS 1 4\n4 0 1 2 3\n";
  EXPECT_TRUE(contains(readError(data), "bad.vtk:11: cell 0 declares 4 points"));
  // Offsets that go backwards.
  data = header("5.1", false) + kTetPoints +
         "CELLS 3 4\nOFFSETS vtktypeint64\n0 4 2\nCONNECTIVITY vtktypeint64\n0 1 2 3\n";
  EXPECT_EQ(readError(data), "bad.vtk:12: offset 2 is 2, less than the offset before it (4)");
  // No CELL_TYPES at all.
  data = header("2.0", false) + kTetPoints + "CELLS 1 5\n4 0 1 2 3\n";
  EXPECT_EQ(readError(data), "bad.vtk: the file has CELLS but no CELL_TYPES section");
}

TEST(VtkLegacyErrors, UnsupportedDataTypeAndKeyword) {
  EXPECT_TRUE(contains(readError(header("2.0", false) + "POINTS 1 bit\n0 0 0\n"),
                       "bad.vtk:5: data type 'bit' is not supported"));
  EXPECT_TRUE(contains(readError(header("2.0", false) + kTetPoints + "POLYGONS 1 4\n3 0 1 2\n"),
                       "bad.vtk:10: unexpected keyword 'POLYGONS'"));
}

}  // namespace
}  // namespace tetspray
