// Tests of the Gmsh .msh reader: the shared real mesh, one small mesh written by the test itself in
// every supported variant (2.2, 4.0 and 4.1; ASCII and binary; byte-swapped), a TetGen mesh
// converted to 4.1 binary, and bad input with the messages it must give.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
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
using test::TempDir;

// ---- A small .msh writer, following the Gmsh manual's "MSH file format" sections ----------------

struct GNode {
  uint64_t tag;
  double x, y, z;
};
struct GElement {
  int type;
  int dim;
  int entity;
  std::vector<uint64_t> nodes;
};
struct GData {
  std::string name;
  int components;
  int step;
  double time;
  std::vector<std::pair<uint64_t, std::vector<double>>> values;  // node tag -> components
};
struct GModel {
  std::vector<GNode> nodes;
  std::vector<GElement> elements;
  std::vector<GData> nodeData;
  bool extras = false;       // $PhysicalNames, $Comments, $Entities, $ElementData, $ElementNodeData
  bool partitioned = false;  // $PartitionedEntities (4.x)
};

enum class Variant { V22Ascii, V22Binary, V40Ascii, V41Ascii, V41Binary };

const char* variantName(Variant v) {
  switch (v) {
    case Variant::V22Ascii:
      return "2.2 ascii";
    case Variant::V22Binary:
      return "2.2 binary";
    case Variant::V40Ascii:
      return "4.0 ascii";
    case Variant::V41Ascii:
      return "4.1 ascii";
    case Variant::V41Binary:
      return "4.1 binary";
  }
  return "?";
}

// Text plus raw values; `swap` writes every binary value byte-reversed, as a machine of the other
// endianness would.
class Out {
 public:
  Out(bool binary, bool swap) : binary_(binary), swap_(swap) {}
  void text(const std::string& s) { s_ += s; }
  template <typename T>
  void put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (swap_) std::reverse(b, b + sizeof(T));
    s_.append(reinterpret_cast<const char*>(b), sizeof(T));
  }
  // An int: binary int32 or ASCII followed by `sep`.
  void i(int64_t v, const char* sep = " ") {
    if (binary_)
      put<int32_t>(static_cast<int32_t>(v));
    else
      s_ += std::to_string(v) + sep;
  }
  // A size_t (4.1): binary uint64 or ASCII.
  void z(uint64_t v, const char* sep = " ") {
    if (binary_)
      put<uint64_t>(v);
    else
      s_ += std::to_string(v) + sep;
  }
  void d(double v, const char* sep = " ") {
    if (binary_) {
      put<double>(v);
    } else {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", v);
      s_ += buf;
      s_ += sep;
    }
  }
  void eol() {
    if (!binary_) s_ += "\n";
  }
  bool binary() const { return binary_; }
  std::string& str() { return s_; }

 private:
  bool binary_, swap_;
  std::string s_;
};

void writeEntities(Out& o, bool v40) {
  o.text("$Entities\n");
  if (o.binary()) {
    for (int k = 0; k < 4; ++k) o.z(1);
    o.i(1), o.d(0), o.d(0), o.d(0), o.z(0);  // point 1
    o.i(5);                                  // curve 5
    for (int k = 0; k < 6; ++k) o.d(k < 3 ? 0 : 1);
    o.z(1), o.i(7), o.z(2), o.i(1), o.i(-1);
    o.i(1);  // surface 1
    for (int k = 0; k < 6; ++k) o.d(k < 3 ? 0 : 1);
    o.z(1), o.i(7), o.z(1), o.i(5);
    o.i(1);  // volume 1
    for (int k = 0; k < 6; ++k) o.d(k < 3 ? 0 : 1);
    o.z(1), o.i(9), o.z(1), o.i(1);
    o.text("\n");
  } else {
    o.text("1 1 1 1\n");
    o.text(v40 ? "1 0 0 0 0 0 0 0\n" : "1 0 0 0 0\n");
    o.text("5 0 0 0 1 1 1 1 7 2 1 -1\n1 0 0 0 1 1 1 1 7 1 5\n1 0 0 0 1 1 1 1 9 1 1\n");
  }
  o.text("$EndEntities\n");
}

void writePartitionedEntities(Out& o) {
  o.text("$PartitionedEntities\n");
  if (o.binary()) {
    o.z(2), o.z(1), o.i(3), o.i(2);           // 2 partitions, 1 ghost entity
    o.z(1), o.z(0), o.z(0), o.z(1);           // 1 point, 1 volume
    o.i(11), o.i(0), o.i(1), o.z(1), o.i(1);  // point 11, parent (0, 1), partition 1
    o.d(0), o.d(0), o.d(0), o.z(0);
    o.i(12), o.i(3), o.i(1), o.z(2), o.i(1), o.i(2);  // volume 12, partitions 1 and 2
    for (int k = 0; k < 6; ++k) o.d(k < 3 ? 0 : 1);
    o.z(1), o.i(9), o.z(1), o.i(1);
    o.text("\n");
  } else {
    o.text("2\n1 3 2\n1 0 0 1\n11 0 1 1 1 0 0 0 0\n12 3 1 2 1 2 0 0 0 1 1 1 1 9 1 1\n");
  }
  o.text("$EndPartitionedEntities\n");
}

void writeNodes(Out& o, const GModel& m, Variant v) {
  o.text("$Nodes\n");
  const size_t n = m.nodes.size();
  if (v == Variant::V22Ascii || v == Variant::V22Binary) {
    o.text(std::to_string(n) + "\n");
    for (const GNode& p : m.nodes) {
      o.i(static_cast<int64_t>(p.tag)), o.d(p.x), o.d(p.y), o.d(p.z, "\n");
    }
  } else {
    // Two entity blocks: a volume without parametric coordinates, then a curve with one (u).
    const size_t split = (n + 1) / 2;
    uint64_t minTag = ~0ull, maxTag = 0;
    for (const GNode& p : m.nodes)
      minTag = std::min(minTag, p.tag), maxTag = std::max(maxTag, p.tag);
    const bool v40 = v == Variant::V40Ascii;
    o.z(split < n ? 2 : 1), o.z(n, v40 ? "\n" : " ");
    if (!v40) o.z(minTag), o.z(maxTag, "\n");
    for (int block = 0; block < 2; ++block) {
      size_t lo = block == 0 ? 0 : split, hi = block == 0 ? split : n;
      if (lo == hi) continue;
      const int dim = block == 0 ? 3 : 1, entity = block == 0 ? 1 : 5, parametric = block;
      if (v40)
        o.i(entity), o.i(dim), o.i(parametric), o.z(hi - lo, "\n");
      else
        o.i(dim), o.i(entity), o.i(parametric), o.z(hi - lo, "\n");
      if (!v40)
        for (size_t k = lo; k < hi; ++k) o.z(m.nodes[k].tag, "\n");
      for (size_t k = lo; k < hi; ++k) {
        const GNode& p = m.nodes[k];
        if (v40) o.z(p.tag);
        o.d(p.x), o.d(p.y), o.d(p.z, parametric ? " " : "\n");
        if (parametric) o.d(0.5, "\n");
      }
    }
  }
  if (o.binary()) o.text("\n");
  o.text("$EndNodes\n");
}

void writeElements(Out& o, const GModel& m, Variant v) {
  o.text("$Elements\n");
  const std::vector<GElement>& es = m.elements;
  const uint64_t firstTag = 101;  // element tags are irrelevant; make them not start at 1
  // Runs of consecutive elements with the same (dim, entity, type).
  std::vector<std::pair<size_t, size_t>> runs;
  for (size_t k = 0; k < es.size(); ++k) {
    if (runs.empty() || es[k].type != es[runs.back().first].type ||
        es[k].dim != es[runs.back().first].dim || es[k].entity != es[runs.back().first].entity)
      runs.push_back({k, k});
    runs.back().second = k + 1;
  }
  if (v == Variant::V22Ascii || v == Variant::V22Binary) {
    o.text(std::to_string(es.size()) + "\n");
    for (auto [lo, hi] : runs) {
      // 2.2 binary: a header "type count number-of-tags" per run of one type.
      if (o.binary()) o.i(es[lo].type), o.i(static_cast<int64_t>(hi - lo)), o.i(2);
      for (size_t k = lo; k < hi; ++k) {
        const GElement& e = es[k];
        o.i(static_cast<int64_t>(firstTag + k));
        if (!o.binary()) o.i(e.type), o.i(2);
        o.i(e.dim == 3 ? 9 : 7), o.i(e.entity);  // physical and elementary tags
        for (size_t j = 0; j < e.nodes.size(); ++j)
          o.i(static_cast<int64_t>(e.nodes[j]), j + 1 == e.nodes.size() ? "\n" : " ");
      }
    }
  } else {
    const bool v40 = v == Variant::V40Ascii;
    o.z(runs.size()), o.z(es.size(), v40 ? "\n" : " ");
    if (!v40) o.z(firstTag), o.z(firstTag + es.size() - 1, "\n");
    for (auto [lo, hi] : runs) {
      const GElement& h = es[lo];
      if (v40)
        o.i(h.entity), o.i(h.dim), o.i(h.type), o.z(hi - lo, "\n");
      else
        o.i(h.dim), o.i(h.entity), o.i(h.type), o.z(hi - lo, "\n");
      for (size_t k = lo; k < hi; ++k) {
        o.z(firstTag + k);
        for (size_t j = 0; j < es[k].nodes.size(); ++j)
          o.z(es[k].nodes[j], j + 1 == es[k].nodes.size() ? "\n" : " ");
      }
    }
  }
  if (o.binary()) o.text("\n");
  o.text("$EndElements\n");
}

void writeDataHeader(Out& o, const std::string& name, double time, int step, int comps,
                     size_t count) {
  char t[40];
  std::snprintf(t, sizeof t, "%.17g", time);
  o.text("1\n\"" + name + "\"\n1\n" + t + "\n3\n" + std::to_string(step) + "\n" +
         std::to_string(comps) + "\n" + std::to_string(count) + "\n");
}

void writeNodeData(Out& o, const GData& f) {
  o.text("$NodeData\n");
  writeDataHeader(o, f.name, f.time, f.step, f.components, f.values.size());
  for (const auto& [tag, vals] : f.values) {
    o.i(static_cast<int64_t>(tag));  // an int in every version (Gmsh's PViewDataGModel::writeMSH)
    for (size_t c = 0; c < vals.size(); ++c) o.d(vals[c], c + 1 == vals.size() ? "\n" : " ");
  }
  if (o.binary()) o.text("\n");
  o.text("$EndNodeData\n");
}

void writeElementData(Out& o, const GModel& m) {
  o.text("$ElementData\n");
  writeDataHeader(o, "element id", 0, 0, 1, m.elements.size());
  for (size_t k = 0; k < m.elements.size(); ++k) o.i(static_cast<int64_t>(101 + k)), o.d(k, "\n");
  if (o.binary()) o.text("\n");
  o.text("$EndElementData\n$ElementNodeData\n");
  size_t tets = 0;
  for (const GElement& e : m.elements) tets += e.type == 4;
  writeDataHeader(o, "corner values", 0, 0, 1, tets);
  for (size_t k = 0; k < m.elements.size(); ++k) {
    if (m.elements[k].type != 4) continue;
    o.i(static_cast<int64_t>(101 + k)), o.i(4);
    for (int c = 0; c < 4; ++c) o.d(c * 0.5, c == 3 ? "\n" : " ");
  }
  if (o.binary()) o.text("\n");
  o.text("$EndElementNodeData\n");
}

std::string writeMsh(const GModel& m, Variant v, bool swap = false) {
  const bool binary = v == Variant::V22Binary || v == Variant::V41Binary;
  const bool v2 = v == Variant::V22Ascii || v == Variant::V22Binary;
  Out o(binary, swap);
  o.text("$MeshFormat\n");
  o.text(v2 ? "2.2" : v == Variant::V40Ascii ? "4" : "4.1");
  o.text(binary ? " 1 8\n" : " 0 8\n");
  if (binary) {
    o.put<int32_t>(1);  // the endianness marker
    o.text("\n");
  }
  o.text("$EndMeshFormat\n");
  if (m.extras) {
    o.text("$PhysicalNames\n2\n2 7 \"boundary\"\n3 9 \"solid\"\n$EndPhysicalNames\n");
    o.text("$Comments\nwritten by the tetspray tests\n$Nodes here is no section\n$EndComments\n");
    if (!v2) writeEntities(o, v == Variant::V40Ascii);
  }
  if (m.partitioned && !v2) writePartitionedEntities(o);
  writeNodes(o, m, v);
  writeElements(o, m, v);
  for (const GData& f : m.nodeData) writeNodeData(o, f);
  if (m.extras) writeElementData(o, m);
  return o.str();
}

// ---- The test mesh --------------------------------------------------------------------------

// A unit cube split into 6 tets (around the diagonal 0-6), plus one 10-node tet beside it, 12
// triangles, 8 lines and a point; sparse, unordered node tags; an unreferenced node; a scalar
// field with two time steps, a 3-vector field and a 9-component field.
GModel cubeModel() {
  GModel m;
  const double c[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                          {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  auto corner = [](int i) { return static_cast<uint64_t>(10 * (i + 1)); };
  const double q[4][3] = {{2, 0, 0}, {3, 0, 0}, {2, 1, 0}, {2, 0, 1}};
  const int edges[6][2] = {{0, 1}, {1, 2}, {2, 0}, {3, 0}, {3, 2}, {3, 1}};  // Gmsh TET_10 order

  m.nodes.push_back({999999, 9, 9, 9});  // in no element: dropped
  for (int i = 0; i < 4; ++i) m.nodes.push_back({corner(i), c[i][0], c[i][1], c[i][2]});
  for (int e = 0; e < 6; ++e) {
    const double* a = q[edges[e][0]];
    const double* b = q[edges[e][1]];
    m.nodes.push_back(
        {static_cast<uint64_t>(2001 + e), (a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2});
  }
  for (int i = 4; i < 8; ++i) m.nodes.push_back({corner(i), c[i][0], c[i][1], c[i][2]});
  for (int i = 0; i < 4; ++i)
    m.nodes.push_back({static_cast<uint64_t>(1001 + i), q[i][0], q[i][1], q[i][2]});

  m.elements.push_back({15, 0, 1, {corner(0)}});
  const int lines[8][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}};
  for (auto& l : lines) m.elements.push_back({1, 1, 5, {corner(l[0]), corner(l[1])}});
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                           {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  for (auto& f : faces) {
    m.elements.push_back({2, 2, 1, {corner(f[0]), corner(f[1]), corner(f[2])}});
    m.elements.push_back({2, 2, 1, {corner(f[0]), corner(f[2]), corner(f[3])}});
  }
  const int tets[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6},
                          {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
  for (auto& t : tets)
    m.elements.push_back({4, 3, 1, {corner(t[0]), corner(t[1]), corner(t[2]), corner(t[3])}});
  GElement t10{11, 3, 1, {1001, 1002, 1003, 1004}};
  for (int e = 0; e < 6; ++e) t10.nodes.push_back(static_cast<uint64_t>(2001 + e));
  m.elements.push_back(t10);

  GData t0{"temperature", 1, 0, 0.0, {}}, vel{"velocity", 3, 0, 0.0, {}};
  GData t1{"temperature", 1, 1, 0.5, {}}, stress{"stress", 9, 0, 0.0, {}};
  for (const GNode& p : m.nodes) {
    t0.values.push_back({p.tag, {100.0 + static_cast<double>(p.tag)}});
    vel.values.push_back({p.tag, {p.x, p.y, -p.z}});
    t1.values.push_back({p.tag, {p.x + 2 * p.y + 3 * p.z + 0.1}});
    stress.values.push_back({p.tag, std::vector<double>(9, p.x)});
  }
  m.nodeData = {t0, vel, t1, stress};
  m.extras = true;
  return m;
}

// What the reader must produce for cubeModel() written as `v`: tets (corners only), the kept
// fields and per-tet data, then the shared finishMesh() post-processing.
ReadResult expectedCube(const GModel& m, Variant v) {
  ReadResult r;
  std::map<uint64_t, uint32_t> index;
  for (const GNode& p : m.nodes) {
    index[p.tag] = static_cast<uint32_t>(r.mesh.positions.size());
    r.mesh.positions.push_back({p.x, p.y, p.z});
  }
  // Physical tag 9 for volumes (2.x writes it per element; 4.x's $Entities gives it to volume 1),
  // else the elementary entity tag; $ElementData "element id" is the element's index.
  const bool v2 = v == Variant::V22Ascii || v == Variant::V22Binary;
  CellLabels tags{v2 || m.extras ? "gmsh:physical" : "gmsh:geometrical", {}};
  Field elementId{"element id", 1, {}};
  for (size_t k = 0; k < m.elements.size(); ++k) {
    const GElement& e = m.elements[k];
    if (e.type != 4 && e.type != 11) continue;
    r.mesh.tets.push_back(
        {index[e.nodes[0]], index[e.nodes[1]], index[e.nodes[2]], index[e.nodes[3]]});
    tags.labels.push_back(tags.name == "gmsh:physical" ? 9 : e.entity);
    elementId.values.push_back(static_cast<float>(k));
  }
  r.mesh.regions = {tags};
  if (m.extras) r.mesh.cellFields = {elementId};
  for (size_t d : {size_t(2), size_t(1)}) {  // the last "temperature" step, then "velocity"
    const GData& g = m.nodeData[d];
    Field f;
    f.name = g.name;
    f.components = g.components;
    for (const auto& [tag, vals] : g.values)
      for (double v : vals) f.values.push_back(static_cast<float>(v));
    r.mesh.fields.push_back(f);
  }
  io::finishMesh("expected", r);
  return r;
}

bool hasNote(const ReadResult& r, const std::string& part) {
  for (const std::string& n : r.stats.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

std::string allNotes(const ReadResult& r) {
  std::string s;
  for (const std::string& n : r.stats.notes) s += "  " + n + "\n";
  return s;
}

ReadResult readString(const TempDir& dir, const std::string& name, const std::string& data) {
  std::string path = dir.file(name);
  test::writeText(path, data);
  return io::readMesh(path);
}

// The message readMesh() throws for `data`, or "" (and a test failure) when it does not throw.
std::string errorOf(const std::string& path, const std::string& data) {
  test::writeText(path, data);
  try {
    io::readMesh(path);
  } catch (const MeshIoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error reading " << path;
  return "";
}

// ---- The real mesh --------------------------------------------------------------------------

TEST(GmshIo, RealMonkeyMesh) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  std::vector<double> fractions;
  ReadResult r = io::readMesh(dir + "/ipc_monkey8K.msh", io::Format::Auto,
                              [&](double f) { fractions.push_back(f); });
  EXPECT_EQ(r.mesh.vertexCount(), 12448u);
  EXPECT_EQ(r.mesh.tetCount(), 52864u);
  EXPECT_EQ(r.stats.format, "gmsh 4.1 ascii");
  EXPECT_EQ(r.stats.skippedElements, 0u);
  EXPECT_EQ(r.stats.droppedVertices, 0u);
  EXPECT_TRUE(hasNote(r, "skipped section $Surface")) << allNotes(r);
  // No physical groups: each tet's label is the entity tag of its $Elements block, read here by
  // walking the block headers ("entityDim entityTag elementType count", then count lines).
  std::istringstream in(test::readText(dir + "/ipc_monkey8K.msh"));
  std::string line;
  while (std::getline(in, line) && line != "$Elements") {
  }
  size_t blocks = 0, total = 0;
  in >> blocks >> total;
  std::getline(in, line);
  std::vector<int32_t> entityTags;
  for (size_t b = 0; b < blocks; ++b) {
    int dim = 0, entity = 0, type = 0;
    size_t n = 0;
    in >> dim >> entity >> type >> n;
    std::getline(in, line);
    for (size_t k = 0; k < n && std::getline(in, line); ++k)
      if (type == 4) entityTags.push_back(entity);
  }
  ASSERT_EQ(entityTags.size(), 52864u);
  ASSERT_EQ(r.mesh.regions.size(), 1u);
  EXPECT_EQ(r.mesh.regions[0], (CellLabels{"gmsh:geometrical", entityTags}));
  EXPECT_TRUE(r.mesh.cellFields.empty());
  ValidationReport report = validate(r.mesh);
  EXPECT_TRUE(report.ok()) << (report.findings.empty() ? "" : report.findings[0].message);
  // Progress: a few dozen calls, nondecreasing, within [0, 1].
  EXPECT_GE(fractions.size(), 20u);
  EXPECT_LE(fractions.size(), 200u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_GE(fractions.front(), 0.0);
  EXPECT_DOUBLE_EQ(fractions.back(), 1.0);
}

// ---- All variants of one mesh ---------------------------------------------------------------

TEST(GmshIo, AllVariantsReadToTheSameMesh) {
  TempDir dir;
  const GModel m = cubeModel();
  for (Variant v : {Variant::V22Ascii, Variant::V22Binary, Variant::V40Ascii, Variant::V41Ascii,
                    Variant::V41Binary}) {
    SCOPED_TRACE(variantName(v));
    const ReadResult expected = expectedCube(m, v);
    ASSERT_EQ(expected.mesh.vertexCount(), 12u);  // 8 cube corners + 4 tet corners
    ASSERT_EQ(expected.mesh.tetCount(), 7u);
    ASSERT_EQ(expected.stats.droppedVertices, 7u);  // 6 mid-edge nodes + the lone node
    ReadResult r = readString(dir, "cube.msh", writeMsh(m, v));
    EXPECT_EQ(r.stats.format, std::string("gmsh ") + variantName(v));
    EXPECT_EQ(r.mesh, expected.mesh);
    ASSERT_EQ(r.mesh.fields.size(), 2u);
    EXPECT_EQ(r.mesh.fields[0].name, "temperature");
    EXPECT_EQ(r.mesh.fields[1].components, 3);
    EXPECT_EQ(r.stats.skippedElements, 21u);
    EXPECT_EQ(r.stats.droppedVertices, 7u);
    EXPECT_EQ(r.stats.flippedTets, expected.stats.flippedTets);
    EXPECT_TRUE(hasNote(r, "skipped 12 triangles, 8 lines, 1 point")) << allNotes(r);
    EXPECT_TRUE(hasNote(r, "kept the 4 corners of 1 10-node tetrahedron")) << allNotes(r);
    EXPECT_TRUE(hasNote(r, "skipped field 'stress': 9 components")) << allNotes(r);
    EXPECT_TRUE(hasNote(r,
                        "field 'temperature': 2 time steps in the file; kept the last one "
                        "read (time step 1, time 0.5)"))
        << allNotes(r);
    EXPECT_TRUE(hasNote(r,
                        "cell field 'element id': 21 values for elements that are not "
                        "tetrahedra ignored"))
        << allNotes(r);
    EXPECT_TRUE(hasNote(r, "skipped element data 'corner values' ($ElementNodeData"))
        << allNotes(r);
    EXPECT_TRUE(hasNote(r, "skipped section $Comments")) << allNotes(r);
    EXPECT_FALSE(hasNote(r, "byte-swapped")) << allNotes(r);
  }
}

TEST(GmshIo, ByteSwappedBinaryIsDetected) {
  TempDir dir;
  const GModel m = cubeModel();
  for (Variant v : {Variant::V22Binary, Variant::V41Binary}) {
    SCOPED_TRACE(variantName(v));
    const ReadResult expected = expectedCube(m, v);
    std::string data = writeMsh(m, v, /*swap=*/true);
    ASSERT_NE(data, writeMsh(m, v, false));
    ReadResult r = readString(dir, "swapped.msh", data);
    EXPECT_EQ(r.mesh, expected.mesh);
    EXPECT_EQ(r.stats.skippedElements, 21u);
    EXPECT_TRUE(hasNote(r, "byte-swapped")) << allNotes(r);
  }
}

TEST(GmshIo, PartitionedEntitiesAreRead) {
  TempDir dir;
  GModel m = cubeModel();
  m.partitioned = true;
  for (Variant v : {Variant::V41Ascii, Variant::V41Binary}) {
    SCOPED_TRACE(variantName(v));
    const ReadResult expected = expectedCube(m, v);
    ReadResult r = readString(dir, "parts.msh", writeMsh(m, v));
    EXPECT_EQ(r.mesh, expected.mesh);
    EXPECT_TRUE(hasNote(r, "the mesh is partitioned")) << allNotes(r);
  }
  // Tets in the partition's volume 12 (whose physical tag only $PartitionedEntities gives).
  m.extras = false;
  for (GElement& e : m.elements)
    if (e.dim == 3) e.entity = 12;
  for (Variant v : {Variant::V41Ascii, Variant::V41Binary}) {
    SCOPED_TRACE(variantName(v));
    ReadResult r = readString(dir, "parts.msh", writeMsh(m, v));
    ASSERT_EQ(r.mesh.regions.size(), 1u);
    EXPECT_EQ(r.mesh.regions[0], (CellLabels{"gmsh:physical", std::vector<int32_t>(7, 9)}));
  }
}

TEST(GmshIo, MinimalFileWithoutExtras) {
  TempDir dir;
  GModel m = cubeModel();
  m.extras = false;
  m.nodeData.clear();
  for (Variant v : {Variant::V22Binary, Variant::V41Binary}) {
    ReadResult r = readString(dir, "plain.msh", writeMsh(m, v));
    EXPECT_EQ(r.mesh.tetCount(), 7u);
    EXPECT_TRUE(r.mesh.fields.empty());
    // 2.2 gives every element its physical tag; 4.1 without $Entities has the entity tags only.
    const CellLabels labels = v == Variant::V22Binary
                                  ? CellLabels{"gmsh:physical", std::vector<int32_t>(7, 9)}
                                  : CellLabels{"gmsh:geometrical", std::vector<int32_t>(7, 1)};
    EXPECT_EQ(r.mesh.regions, std::vector<CellLabels>{labels});
    EXPECT_TRUE(r.mesh.cellFields.empty());
  }
}

// ---- A TetGen mesh through 4.1 binary -------------------------------------------------------

TEST(GmshIo, TetgenMeshRoundTripsThroughBinary41) {
  TempDir dir;
  std::string stem = test::tetgenRandomPoints(dir.file("pts"), 1000, 20240611);
  ReadResult ref = io::readMesh(stem + ".node");
  ASSERT_GT(ref.mesh.tetCount(), 4000u);
  GModel m;
  for (size_t i = 0; i < ref.mesh.vertexCount(); ++i) {
    const Vec3& p = ref.mesh.positions[i];
    m.nodes.push_back({3 * i + 5, p[0], p[1], p[2]});  // sparse tags
  }
  for (const Tet& t : ref.mesh.tets)
    m.elements.push_back(
        {4, 3, 1, {3ull * t[0] + 5, 3ull * t[1] + 5, 3ull * t[2] + 5, 3ull * t[3] + 5}});
  ReadResult r = readString(dir, "pts.msh", writeMsh(m, Variant::V41Binary));
  EXPECT_EQ(r.stats.format, "gmsh 4.1 binary");
  EXPECT_EQ(r.mesh.positions, ref.mesh.positions);
  EXPECT_EQ(r.mesh.tets, ref.mesh.tets);
  EXPECT_EQ(r.stats.flippedTets, 0u);
  EXPECT_EQ(r.stats.droppedVertices, 0u);
}

// ---- Bad input ------------------------------------------------------------------------------

const char* const kHead22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";  // lines 1-3
const char* const kHead41 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

// A 4.1 ASCII file with one tet block whose single element line (line 19) is `element`.
std::string oneTet41(const std::string& element, int type = 4) {
  return std::string(kHead41) +
         "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n"   // lines 4-10
         "0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"  // lines 11-15
         "$Elements\n1 1 1 1\n3 1 " +
         std::to_string(type) + " 1\n" +  // lines 16-18
         element + "\n$EndElements\n";    // line 19
}

// Three nodes in 2.2 ASCII (lines 4-9), then `rest`.
std::string threeNodes22(const std::string& rest) {
  return std::string(kHead22) + "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n" + rest;
}

// ---- Region labels and cell fields ----------------------------------------------------------

// 2.2 ASCII, four nodes (lines 4-10), then the $Elements lines given.
std::string tets22(const std::string& elements, size_t count) {
  return std::string(kHead22) +
         "$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n$Elements\n" +
         std::to_string(count) + "\n" + elements + "$EndElements\n";
}

TEST(GmshIo, PhysicalTagsElseGeometrical) {
  TempDir dir;
  // Physical tags where given; an element in no physical group (tag 0) is labelled 0.
  ReadResult r = readString(dir, "p.msh",
                            tets22("1 4 2 7 3 1 2 3 4\n2 2 2 5 1 1 2 3\n3 4 2 0 3 2 3 4 5\n", 3));
  ASSERT_EQ(r.mesh.regions.size(), 1u);
  EXPECT_EQ(r.mesh.regions[0], (CellLabels{"gmsh:physical", {7, 0}}));
  EXPECT_TRUE(hasNote(r, "1 of 2 tets are in no physical group: labelled 0")) << allNotes(r);
  // No physical tags at all: the elementary tags.
  r = readString(dir, "g.msh", tets22("1 4 2 0 3 1 2 3 4\n3 4 2 0 -4 2 3 4 5\n", 2));
  ASSERT_EQ(r.mesh.regions.size(), 1u);
  EXPECT_EQ(r.mesh.regions[0], (CellLabels{"gmsh:geometrical", {3, -4}}));
  // Only a physical tag, or no tags: what there is.
  r = readString(dir, "one.msh", tets22("1 4 1 8 1 2 3 4\n", 1));
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"gmsh:physical", {8}}}));
  r = readString(dir, "none.msh", tets22("1 4 0 1 2 3 4\n", 1));
  EXPECT_TRUE(r.mesh.regions.empty());
  // A tag beyond int32: not labels, and a note says so.
  r = readString(dir, "big.msh", tets22("1 4 2 4294967296 1 1 2 3 4\n", 1));
  EXPECT_TRUE(r.mesh.regions.empty());
  EXPECT_TRUE(hasNote(r, "gmsh:physical skipped: value 4294967296 does not fit")) << allNotes(r);
}

// 4.1 ASCII: volumes 1 (physical 5 and 6) and 2 (none) in $Entities, a tet in each.
std::string twoVolumes41(const std::string& entities) {
  return std::string(kHead41) + "$Entities\n" + entities + "$EndEntities\n" +
         "$Nodes\n1 5 1 5\n3 1 0 5\n1\n2\n3\n4\n5\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n"
         "$EndNodes\n$Elements\n2 2 1 2\n3 1 4 1\n1 1 2 3 4\n3 2 4 1\n2 2 3 4 5\n$EndElements\n";
}

TEST(GmshIo, PhysicalTagsOfVolumeEntities) {
  TempDir dir;
  ReadResult r = readString(dir, "v.msh",
                            twoVolumes41("0 0 0 2\n1 0 0 0 1 1 1 2 5 6 0\n"
                                         "2 0 0 0 1 1 1 0 0\n"));
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"gmsh:physical", {5, 0}}}));
  EXPECT_TRUE(hasNote(r, "1 tets lie in volumes of several physical groups")) << allNotes(r);
  EXPECT_TRUE(hasNote(r, "1 of 2 tets are in no physical group")) << allNotes(r);
  // Without physical groups, the entity tags.
  r = readString(dir, "w.msh", twoVolumes41("0 0 0 2\n1 0 0 0 1 1 1 0 0\n2 0 0 0 1 1 1 0 0\n"));
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"gmsh:geometrical", {1, 2}}}));
  // A truncated entity names its line.
  const std::string path = dir.file("bad.msh");
  std::string msg = errorOf(path, twoVolumes41("0 0 0 2\n1 0 0 0 1 1 1 2 5\n"));
  EXPECT_NE(
      msg.find(
          path +
          ":7: expected physical tag (an integer), got '$EndEntities': the section ends early"),
      std::string::npos)
      << msg;
  msg = errorOf(path, twoVolumes41("0 0 0 1\n1 0 0 0 1 1 1 99999999 5\n"));
  EXPECT_NE(
      msg.find(path + ":6: $Entities declares 99999999 physical tags, but the 156 bytes left"),
      std::string::npos)
      << msg;
}

// $ElementData: vectors, values for some tets only, a second time step, before $Elements.
TEST(GmshIo, ElementDataBecomesCellFields) {
  TempDir dir;
  const std::string data =
      "$ElementData\n1\n\"flux\"\n1\n0\n3\n0\n3\n2\n1 1 2 3\n9 4 5 6\n$EndElementData\n"
      "$ElementData\n1\n\"heat\"\n1\n0\n3\n0\n1\n1\n3 0.5\n$EndElementData\n"
      "$ElementData\n1\n\"heat\"\n1\n1\n3\n1\n1\n2\n3 1.5\n1 -2\n$EndElementData\n"
      "$ElementData\n1\n\"tensor\"\n1\n0\n3\n0\n9\n1\n1 1 2 3 4 5 6 7 8 9\n$EndElementData\n";
  std::string file = tets22("1 4 2 1 1 1 2 3 4\n2 2 2 1 1 1 2 3\n3 4 2 1 1 2 3 4 5\n", 3);
  file.insert(file.find("$Elements"), data);
  ReadResult r = readString(dir, "d.msh", file);
  ASSERT_EQ(r.mesh.cellFields.size(), 2u);
  EXPECT_EQ(r.mesh.cellFields[0], (Field{"flux", 3, {1, 2, 3, 0, 0, 0}}));
  EXPECT_EQ(r.mesh.cellFields[1], (Field{"heat", 1, {-2, 1.5f}}));
  EXPECT_TRUE(hasNote(r, "cell field 'flux': 1 values for elements that are not tetrahedra"))
      << allNotes(r);
  EXPECT_TRUE(hasNote(r, "cell field 'flux' has values for 1 of 2 tets; the others are set to 0"))
      << allNotes(r);
  EXPECT_TRUE(hasNote(r, "cell field 'heat': 2 time steps in the file; kept the last one read"))
      << allNotes(r);
  EXPECT_TRUE(hasNote(r, "skipped element data 'tensor': 9 components per element")) << allNotes(r);
  // A value that is not a number names its line.
  const std::string path = dir.file("bad.msh");
  file.replace(file.find("9 4 5 6"), 7, "9 4 x 6");
  std::string msg = errorOf(path, file);
  EXPECT_NE(msg.find(path + ":22: expected element value (a number), got 'x' (value 2 of 2)"),
            std::string::npos)
      << msg;
}

// Partial NodeData: nodes without a value get 0, and the reader says so.
TEST(GmshIo, PartialNodeDataIsZeroFilled) {
  TempDir dir;
  GModel m = cubeModel();
  m.extras = false;
  GData f{"pressure", 1, 0, 0.0, {}};
  f.values.push_back({10, {7.0}});  // only corner 0 (tag 10)
  m.nodeData = {f};
  ReadResult r = readString(dir, "partial.msh", writeMsh(m, Variant::V41Ascii));
  ASSERT_EQ(r.mesh.fields.size(), 1u);
  const std::vector<float>& vals = r.mesh.fields[0].values;
  EXPECT_EQ(std::count(vals.begin(), vals.end(), 7.0f), 1);
  EXPECT_EQ(std::count(vals.begin(), vals.end(), 0.0f), static_cast<long>(vals.size()) - 1);
  EXPECT_TRUE(hasNote(r, "field 'pressure' has values for 1 of 19 nodes; the others are set to 0"))
      << allNotes(r);
}

TEST(GmshIoErrors, TemplatesAreValid) {
  // The bad files below differ from these in one place only.
  TempDir dir;
  ReadResult a = readString(dir, "a.msh", oneTet41("1 1 2 3 4"));
  EXPECT_EQ(a.mesh.tetCount(), 1u);
  ReadResult b = readString(dir, "b.msh",
                            std::string(kHead22) +
                                "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
                                "$Elements\n1\n1 4 2 0 1 1 2 3 4\n$EndElements\n");
  EXPECT_EQ(b.mesh.tetCount(), 1u);
}

TEST(GmshIoErrors, TruncatedAsciiNamesTheLine) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  std::string msg = errorOf(path, std::string(kHead22) +
                                      "$Nodes\n3\n1 0 0 0\n2 1 0 0\n$EndNodes\n"
                                      "$Elements\n0\n$EndElements\n");
  EXPECT_NE(msg.find(path + ":8: expected node tag (a non-negative integer), got '$EndNodes': "
                            "the section ends early (node 3 of 3)"),
            std::string::npos)
      << msg;
  // The file ends where a number was expected (long coordinates, so the node count still fits).
  msg = errorOf(path, std::string(kHead22) + "$Nodes\n3\n1 0.125 0.25 0.5\n2 1.125 0.25 0.5\n");
  EXPECT_NE(msg.find(path + ":8: expected node tag, got end of file (node 3 of 3)"),
            std::string::npos)
      << msg;
  // Cut inside the coordinates of a 4.1 file: the declared count no longer fits what is left.
  std::string full = oneTet41("1 1 2 3 4");
  msg = errorOf(path, full.substr(0, full.find("0 1 0")));
  EXPECT_NE(msg.find(path + ":5: $Nodes declares 4 nodes, but the 29 bytes left in the file can "
                            "hold at most 3"),
            std::string::npos)
      << msg;
}

TEST(GmshIoErrors, TruncatedBinaryNamesTheByteOffset) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  GModel m = cubeModel();
  const std::string n = std::to_string(m.nodes.size());

  // 4.1: cut inside the coordinates; the node count in the $Nodes header no longer fits.
  std::string full = writeMsh(m, Variant::V41Binary);
  size_t nodes = full.find("$Nodes\n") + 7;
  std::string msg = errorOf(path, full.substr(0, nodes + 32 + 20 + 50));
  EXPECT_NE(msg.find(path + ": byte offset " + std::to_string(nodes + 8) + ": $Nodes declares " +
                     n + " nodes, but the "),
            std::string::npos)
      << msg;

  // 4.1: cut right before $EndElements.
  size_t end = full.find("$EndElements");
  msg = errorOf(path, full.substr(0, end));
  EXPECT_NE(msg.find(path + ": byte offset " + std::to_string(end) +
                     ": expected '$EndElements', got end of file"),
            std::string::npos)
      << msg;

  // 4.1: cut inside an element block (the block's own count no longer fits).
  size_t elements = full.find("$Elements\n") + 10;
  msg = errorOf(path, full.substr(0, elements + 32 + 20 + 12));
  EXPECT_NE(
      msg.find(path + ": byte offset " + std::to_string(elements + 8) + ": $Elements declares "),
      std::string::npos)
      << msg;

  // 2.2: the ASCII node count, then too few binary records.
  full = writeMsh(m, Variant::V22Binary);
  nodes = full.find("$Nodes\n") + 7;
  msg = errorOf(path, full.substr(0, nodes + 40));
  EXPECT_NE(msg.find(path + ": byte offset " + std::to_string(nodes) + ": $Nodes declares " + n +
                     " nodes, but the "),
            std::string::npos)
      << msg;
}

TEST(GmshIoErrors, UnknownNodeTagInElement) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  std::string msg = errorOf(path, oneTet41("1 1 2 3 99"));
  EXPECT_NE(msg.find(path + ":19: element 1 (4-node tetrahedron) names node tag 99, which $Nodes "
                            "does not define"),
            std::string::npos)
      << msg;

  msg = errorOf(path, threeNodes22("$Elements\n1\n7 2 2 0 1 1 2 30\n$EndElements\n"));
  EXPECT_NE(msg.find(path + ":12: element 7 (3-node triangle) names node tag 30"),
            std::string::npos)
      << msg;

  // Binary: the message names the element's byte offset.
  GModel m = cubeModel();
  m.elements.back().nodes[2] = 4242;
  for (Variant v : {Variant::V22Binary, Variant::V41Binary}) {
    msg = errorOf(path, writeMsh(m, v));
    EXPECT_NE(msg.find(path + ": byte offset "), std::string::npos) << msg;
    EXPECT_NE(msg.find("(10-node tetrahedron) names node tag 4242, which $Nodes does not define"),
              std::string::npos)
        << msg;
  }
}

TEST(GmshIoErrors, NonNumericToken) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  std::string msg = errorOf(
      path, std::string(kHead22) + "$Nodes\n3\n1 0 0 0\n2 1 0.5abc 0\n3 0 1 0\n$EndNodes\n");
  EXPECT_NE(msg.find(path + ":7: expected y coordinate (a number), got '0.5abc' (node 2 of 3)"),
            std::string::npos)
      << msg;
  msg = errorOf(path, oneTet41("1 1 2 x 4"));
  EXPECT_NE(msg.find(path + ":19: expected node tag (a non-negative integer), got 'x'"),
            std::string::npos)
      << msg;
  msg = errorOf(path, oneTet41("1 1 2 3 4").replace(oneTet41("").find("3 1 0 4"), 7, "3 1 0 four"));
  EXPECT_NE(msg.find(path + ":6: expected number of nodes in the block (a non-negative integer), "
                            "got 'four'"),
            std::string::npos)
      << msg;
}

TEST(GmshIoErrors, HugeCountsAreRejectedBeforeAllocating) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  std::string msg = errorOf(path, std::string(kHead41) +
                                      "$Nodes\n1 1000000000000 1 1000000000000\n"
                                      "3 1 0 1000000000000\n1\n$EndNodes\n");
  EXPECT_NE(msg.find(path + ":5: $Nodes declares 1000000000000 nodes, but the "), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("bytes left in the file can hold at most"), std::string::npos) << msg;

  msg = errorOf(path, threeNodes22("$Elements\n999999999999999\n1 4 0 1 2 3 1\n$EndElements\n"));
  EXPECT_NE(msg.find(path + ":11: $Elements declares 999999999999999 elements"), std::string::npos)
      << msg;

  msg = errorOf(path, threeNodes22("$NodeData\n1\n\"p\"\n1\n0\n3\n0\n1\n88888888888\n1 0\n"
                                   "$EndNodeData\n"));
  EXPECT_NE(msg.find(path + ":18: $NodeData 'p' declares 88888888888 values"), std::string::npos)
      << msg;

  // Binary 4.1: a node count of 2^60 in the $Nodes header.
  GModel m = cubeModel();
  std::string data = writeMsh(m, Variant::V41Binary);
  size_t nodes = data.find("$Nodes\n") + 7;
  uint64_t huge = 1ull << 60;
  std::memcpy(&data[nodes + 8], &huge, 8);
  msg = errorOf(path, data);
  EXPECT_NE(msg.find(path + ": byte offset " + std::to_string(nodes + 8) + ": $Nodes declares " +
                     std::to_string(huge) + " nodes"),
            std::string::npos)
      << msg;

  // Binary 4.1: an entity block claiming more nodes than the header.
  data = writeMsh(m, Variant::V41Binary);
  std::memcpy(&data[nodes + 32 + 12], &huge, 8);
  msg = errorOf(path, data);
  EXPECT_NE(msg.find(path + ": byte offset " + std::to_string(nodes + 32) +
                     ": entity block 1 "
                     "holds " +
                     std::to_string(huge) + " nodes, more than the"),
            std::string::npos)
      << msg;
}

TEST(GmshIoErrors, MissingEndNodes) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  std::string msg = errorOf(path, std::string(kHead22) +
                                      "$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n"
                                      "$Elements\n0\n$EndElements\n");
  EXPECT_NE(msg.find(path + ":9: expected '$EndNodes', got '$Elements'"), std::string::npos) << msg;
  // One node more than declared reads as a missing end marker too.
  msg = errorOf(path, std::string(kHead22) + "$Nodes\n2\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n");
  EXPECT_NE(msg.find(path + ":8: expected '$EndNodes', got '3'"), std::string::npos) << msg;
  // An unknown section without its end.
  msg = errorOf(path, threeNodes22("$Comments\nno end\n"));
  EXPECT_NE(msg.find(path + ":10: section $Comments has no '$EndComments'"), std::string::npos)
      << msg;
}

TEST(GmshIoErrors, UnsupportedVersionsAndFormats) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  std::string msg = errorOf(path, "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n");
  EXPECT_NE(msg.find(path + ":2: MSH version 3.0 is not supported (tetspray reads 2.x, 4.0 ASCII "
                            "and 4.1)"),
            std::string::npos)
      << msg;
  msg = errorOf(path, "$MeshFormat\n4 1 8\n");
  EXPECT_NE(msg.find("MSH 4.0 binary is not supported"), std::string::npos) << msg;
  msg = errorOf(path, "$NOD\n1\n1 0 0 0\n$ENDNOD\n");
  EXPECT_NE(msg.find(path + ":1: this is an MSH 1.0 file"), std::string::npos) << msg;
  msg = errorOf(path, "solid cube\nfacet normal 0 0 1\n");
  EXPECT_NE(msg.find(path + ":1: expected '$MeshFormat' (a Gmsh .msh file starts with it), got "
                            "'solid'"),
            std::string::npos)
      << msg;
  // Binary with a broken endianness marker.
  std::string data = writeMsh(cubeModel(), Variant::V41Binary);
  size_t marker = data.find("4.1 1 8\n") + 8;
  data[marker] = 7;
  msg = errorOf(path, data);
  EXPECT_NE(msg.find(path + ": byte offset " + std::to_string(marker) +
                     ": the endianness marker after the $MeshFormat line reads 0x00000007"),
            std::string::npos)
      << msg;
}

TEST(GmshIoErrors, ElementWithTooFewNodes) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  std::string msg = errorOf(path, oneTet41("1 1 2 3"));
  EXPECT_NE(msg.find(path + ":19: element 1 (4-node tetrahedron) lists 3 nodes, expected 4"),
            std::string::npos)
      << msg;
  msg = errorOf(path, oneTet41("5 1 2 3 4 1 2 3 4 1", 11));
  EXPECT_NE(msg.find(path + ":19: element 5 (10-node tetrahedron) lists 9 nodes, expected 10"),
            std::string::npos)
      << msg;
  msg = errorOf(path, std::string(kHead22) +
                          "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
                          "$Elements\n2\n1 4 2 0 1 1 2 3\n2 4 2 0 1 1 2 3 4\n$EndElements\n");
  EXPECT_NE(msg.find(path + ":13: element 1 (4-node tetrahedron) lists 3 nodes, expected 4 "
                            "(element 1 of 2)"),
            std::string::npos)
      << msg;
}

TEST(GmshIoErrors, OtherStructuralProblems) {
  TempDir dir;
  std::string path = dir.file("bad.msh");
  // Node data for a node $Nodes does not define.
  std::string msg = errorOf(path, threeNodes22("$NodeData\n1\n\"p\"\n1\n0\n3\n0\n1\n1\n8 2.5\n"
                                               "$EndNodeData\n"));
  EXPECT_NE(msg.find(path + ":19: $NodeData 'p' gives a value for node tag 8, which $Nodes does "
                            "not define"),
            std::string::npos)
      << msg;
  // Node data before any nodes.
  msg =
      errorOf(path, std::string(kHead22) + "$NodeData\n1\n\"p\"\n1\n0\n3\n0\n1\n0\n$EndNodeData\n");
  EXPECT_NE(msg.find(path + ":5: $NodeData 'p' comes before any $Nodes section"), std::string::npos)
      << msg;
  // The same node tag twice.
  msg = errorOf(path, std::string(kHead22) + "$Nodes\n2\n5 0 0 0\n5 1 0 0\n$EndNodes\n");
  EXPECT_NE(msg.find(path + ": node tag 5 is defined twice in $Nodes"), std::string::npos) << msg;
  // Block sizes that do not add up to the header's count.
  msg = errorOf(path, oneTet41("1 1 2 3 4").replace(oneTet41("").find("1 4 1 4"), 7, "1 5 1 4"));
  EXPECT_NE(
      msg.find(path + ":5: the entity blocks hold 4 nodes, but the section header declares 5"),
      std::string::npos)
      << msg;
  // No tetrahedra at all.
  msg = errorOf(path, threeNodes22("$Elements\n1\n1 2 2 0 1 1 2 3\n$EndElements\n"));
  EXPECT_NE(msg.find(path + ": no tetrahedra in the file (only 1 triangle); tetspray needs a "
                            "tetrahedral volume mesh"),
            std::string::npos)
      << msg;
  // An unknown element type cannot be skipped in binary data.
  GModel m = cubeModel();
  m.elements[0].type = 77;
  msg = errorOf(path, writeMsh(m, Variant::V41Binary));
  EXPECT_NE(msg.find("element type 77 is unknown, so its size in binary data is unknown"),
            std::string::npos)
      << msg;
  // ... but is skipped (and counted) in ASCII.
  ReadResult r = readString(dir, "ok.msh", writeMsh(m, Variant::V41Ascii));
  EXPECT_EQ(r.stats.skippedElements, 21u);
  EXPECT_TRUE(hasNote(r, "1 element of unknown type 77")) << allNotes(r);
}

}  // namespace
}  // namespace tetspray
