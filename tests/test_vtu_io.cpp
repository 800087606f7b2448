// Tests of the VTK XML UnstructuredGrid (.vtu) reader and writer: the real VTK file in the shared
// data, one small mesh written by the test in every array encoding the format allows, round trips
// through writeVtu(), and bad input with the messages it must produce.
#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <sstream>
#include <typeinfo>

#include "decoder/mesh.h"
#include "encoder/io/base64.h"
#include "encoder/io/mesh_io.h"
#include "tests/test_util.h"

namespace tetspray {
namespace {

using io::MeshIoError;
using io::ReadResult;
using test::TempDir;

// ---- Helpers -----------------------------------------------------------------------------------

// A readable description of how two meshes differ, for failure messages.
std::string meshDiff(const TetMesh& a, const TetMesh& b) {
  std::ostringstream s;
  s << "V " << a.vertexCount() << " vs " << b.vertexCount() << ", T " << a.tetCount() << " vs "
    << b.tetCount() << ", fields " << a.fields.size() << " vs " << b.fields.size();
  for (size_t i = 0; i < std::min(a.vertexCount(), b.vertexCount()); ++i)
    if (a.positions[i] != b.positions[i]) {
      s << "; first position difference at vertex " << i;
      break;
    }
  for (size_t i = 0; i < std::min(a.tetCount(), b.tetCount()); ++i)
    if (a.tets[i] != b.tets[i]) {
      s << "; first tet difference at tet " << i;
      break;
    }
  for (size_t i = 0; i < std::min(a.fields.size(), b.fields.size()); ++i)
    if (!(a.fields[i] == b.fields[i]))
      s << "; field " << i << " '" << a.fields[i].name << "' vs '" << b.fields[i].name << "'";
  s << ", cell fields " << a.cellFields.size() << " vs " << b.cellFields.size();
  for (size_t i = 0; i < std::min(a.cellFields.size(), b.cellFields.size()); ++i)
    if (!(a.cellFields[i] == b.cellFields[i]))
      s << "; cell field " << i << " '" << a.cellFields[i].name << "' vs '" << b.cellFields[i].name
        << "'";
  s << ", region sets " << a.regions.size() << " vs " << b.regions.size();
  for (size_t i = 0; i < std::min(a.regions.size(), b.regions.size()); ++i)
    if (!(a.regions[i] == b.regions[i]))
      s << "; region set " << i << " '" << a.regions[i].name << "' vs '" << b.regions[i].name
        << "'";
  return s.str();
}

size_t lineOf(const std::string& text, size_t pos) {
  return 1 + static_cast<size_t>(std::count(text.begin(), text.begin() + pos, '\n'));
}

// Runs readMesh() on `path` and returns the message it throws ("" if it does not throw).
std::string readError(const std::string& path) {
  try {
    io::readMesh(path);
  } catch (const MeshIoError& e) {
    return e.what();
  }
  return "";
}

void replaceOnce(std::string& s, const std::string& from, const std::string& to) {
  size_t p = s.find(from);
  ASSERT_NE(p, std::string::npos) << "'" << from << "' not in the test file";
  s.replace(p, from.size(), to);
}

// Six Kuhn tets filling a box, all corners used; coordinates exact in Float32; two fields whose
// names need XML escaping.
TetMesh boxMesh() {
  TetMesh m;
  for (int v = 0; v < 8; ++v)
    m.positions.push_back(
        {-3.0 + 1.5 * (v & 1), 0.25 * ((v >> 1) & 1), 0.5 + 2.0 * ((v >> 2) & 1)});
  const uint32_t perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (const auto& p : perms) {
    Tet t{0, p[0], p[0] + p[1], 7};
    if (signedVolume6(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], m.positions[t[3]]) <
        0)
      std::swap(t[1], t[2]);
    m.tets.push_back(t);
  }
  Field s{"temperature & pressure", 1, {}}, v{"flow <velocity>", 3, {}};
  for (int i = 0; i < 8; ++i) {
    s.values.push_back(0.5f * i - 1.0f);
    v.values.insert(v.values.end(), {float(i), -0.25f * i, 2.0f});
  }
  m.fields = {s, v};
  return m;
}

// boxMesh() with per-tet data: two materials (one label beyond what a float holds exactly), a
// scalar and a vector cell field, names that need XML escaping.
TetMesh boxWithCellData() {
  TetMesh m = boxMesh();
  m.regions = {{"material <id>", {1, 1, 1, 2, 2, 2}}, {"big & small", {-5, 16777217, 0, 0, 7, 7}}};
  Field q{"cell quality", 1, {0.5f, 0.25f, 1, 2, 4, 8}}, f{"cell \"flux\"", 3, {}};
  for (int t = 0; t < 6; ++t) f.values.insert(f.values.end(), {float(t), -1.5f, 0.125f * t});
  m.cellFields = {q, f};
  return m;
}

// A jittered grid of Kuhn tets with coordinates that need all 64 bits of a double, and fields.
TetMesh gridMesh(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  TetMesh m;
  auto id = [&](int x, int y, int z) {
    return static_cast<uint32_t>((z * (n + 1) + y) * (n + 1) + x);
  };
  for (int z = 0; z <= n; ++z)
    for (int y = 0; y <= n; ++y)
      for (int x = 0; x <= n; ++x)
        m.positions.push_back({x + jitter(rng), y + jitter(rng), z + jitter(rng)});
  const int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (const auto& p : perms) {
          auto corner = [&](int bits) {
            return id(x + (bits & 1), y + ((bits >> 1) & 1), z + ((bits >> 2) & 1));
          };
          Tet t{corner(0), corner(p[0]), corner(p[0] + p[1]), corner(7)};
          if (signedVolume6(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]],
                            m.positions[t[3]]) < 0)
            std::swap(t[1], t[2]);
          m.tets.push_back(t);
        }
  std::uniform_real_distribution<float> u(-10.0f, 10.0f);
  Field s{"pressure", 1, {}}, v{"a \"quoted\" <name> & more", 3, {}};
  for (size_t i = 0; i < m.vertexCount(); ++i) {
    s.values.push_back(u(rng));
    for (int k = 0; k < 3; ++k) v.values.push_back(u(rng));
  }
  m.fields = {s, v};
  return m;
}

// ---- A test-side .vtu writer that can emit every encoding ---------------------------------------

struct Array {
  std::string name, type;
  int components = 0;  // 0: no NumberOfComponents attribute
  std::vector<double> values;
};

struct Grid {
  size_t numPoints = 0, numCells = 0;
  Array points, connectivity, offsets, types;
  std::vector<Array> pointData, cellData;
};

enum class Kind { Ascii, Base64, AppendedRaw, AppendedBase64 };

struct Variant {
  std::string label;
  Kind kind = Kind::Ascii;
  bool zlib = false, header64 = false, bigEndian = false;
  bool separateHeader = false;  // base64 of an uncompressed header encoded on its own
  bool headerTypeAttribute = true;
  size_t blockSize = 64;
  long firstBlockDelta = 0;  // block 0 compressed from this many more (or fewer) bytes than claimed
  std::string pointsType = "Float32", intType = "Int64";
  std::string format;  // the stats.format expected
};

void PrintTo(const Variant& v, std::ostream* os) {
  *os << v.label;
}

struct Written {
  std::string text;
  std::map<std::string, size_t> start;  // where each array's header begins in the file
};

template <typename T>
void put(std::string& out, T v, bool bigEndian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (bigEndian) std::reverse(b, b + sizeof(T));  // the test host is little-endian (checked)
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

std::string bytesOf(const Array& a, bool be) {
  std::string s;
  for (double v : a.values) {
    if (a.type == "Float32")
      put<float>(s, static_cast<float>(v), be);
    else if (a.type == "Float64")
      put<double>(s, v, be);
    else if (a.type == "Int32")
      put<int32_t>(s, static_cast<int32_t>(v), be);
    else if (a.type == "UInt32")
      put<uint32_t>(s, static_cast<uint32_t>(v), be);
    else if (a.type == "Int64")
      put<int64_t>(s, static_cast<int64_t>(v), be);
    else if (a.type == "UInt8")
      put<uint8_t>(s, static_cast<uint8_t>(v), be);
    else if (a.type == "Int16")
      put<int16_t>(s, static_cast<int16_t>(v), be);
    else
      ADD_FAILURE() << "test writer: type " << a.type;
  }
  return s;
}

// Standard base64, written here independently of the library's encoder.
std::string b64(const std::string& in) {
  static const char* A = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  auto at = [&](size_t k) { return static_cast<uint32_t>(static_cast<unsigned char>(in[k])); };
  for (; i + 2 < in.size(); i += 3) {
    uint32_t v = at(i) << 16 | at(i + 1) << 8 | at(i + 2);
    for (int s = 18; s >= 0; s -= 6) out += A[(v >> s) & 63];
  }
  if (in.size() - i == 1) {
    uint32_t v = at(i) << 16;
    out += A[v >> 18];
    out += A[(v >> 12) & 63];
    out += "==";
  } else if (in.size() - i == 2) {
    uint32_t v = at(i) << 16 | at(i + 1) << 8;
    out += A[v >> 18];
    out += A[(v >> 12) & 63];
    out += A[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

// The header and body of one binary array.
std::pair<std::string, std::string> binaryParts(const std::string& bytes, const Variant& v) {
  auto hdr = [&](std::string& out, uint64_t x) {
    if (v.header64)
      put<uint64_t>(out, x, v.bigEndian);
    else
      put<uint32_t>(out, static_cast<uint32_t>(x), v.bigEndian);
  };
  std::string header, body;
  if (!v.zlib) {
    hdr(header, bytes.size());
    return {header, bytes};
  }
  size_t n = (bytes.size() + v.blockSize - 1) / v.blockSize;
  std::vector<uint64_t> sizes;
  for (size_t i = 0; i < n; ++i) {
    size_t len = std::min(v.blockSize, bytes.size() - i * v.blockSize);
    if (i == 0)
      len = static_cast<size_t>(std::clamp<long>(static_cast<long>(len) + v.firstBlockDelta, 1,
                                                 static_cast<long>(bytes.size())));
    uLongf clen = compressBound(len);
    std::string buf(clen, '\0');
    compress2(reinterpret_cast<Bytef*>(&buf[0]), &clen,
              reinterpret_cast<const Bytef*>(bytes.data() + i * v.blockSize), len, 9);
    body.append(buf.data(), clen);
    sizes.push_back(clen);
  }
  hdr(header, n);
  hdr(header, v.blockSize);
  hdr(header, bytes.size() % v.blockSize);
  for (uint64_t s : sizes) hdr(header, s);
  return {header, body};
}

std::string asciiOf(const Array& a, const std::string& indent) {
  std::string s;
  char buf[64];
  for (size_t i = 0; i < a.values.size(); ++i) {
    if (i % 6 == 0)
      s += (i ? "\n" : "") + indent;
    else
      s += ' ';
    std::snprintf(buf, sizeof buf, "%.17g", a.values[i]);
    s += buf;
  }
  return s;
}

Written writeVariant(const Grid& g, const Variant& v) {
  Written w;
  std::string appended;
  std::vector<std::pair<std::string, size_t>> appendedStarts;  // relative to the '_'
  std::string& x = w.text;
  auto array = [&](const Array& a, const std::string& indent, bool informationKey) {
    x += indent + "<DataArray type=\"" + a.type + "\" Name=\"";
    for (char c : a.name)
      x += c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '"' ? "&quot;" : std::string(1, c);
    x += "\"";
    if (a.components) x += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
    const std::string bytes = bytesOf(a, v.bigEndian);
    auto [header, body] = binaryParts(bytes, v);
    switch (v.kind) {
      case Kind::Ascii:
        x += " format=\"ascii\">\n" + asciiOf(a, indent + "  ") + "\n";
        break;
      case Kind::Base64:
        x += " format=\"binary\">\n" + indent + "  ";
        w.start[a.name] = x.size();
        x += (v.zlib || v.separateHeader) ? b64(header) + b64(body) : b64(header + body);
        x += "\n";
        break;
      case Kind::AppendedRaw:
        x += " format=\"appended\" offset=\"" + std::to_string(appended.size()) + "\">\n";
        appendedStarts.push_back({a.name, appended.size()});
        appended += header + body;
        break;
      case Kind::AppendedBase64:
        x += " format=\"appended\" offset=\"" + std::to_string(appended.size()) + "\">\n";
        appended += (v.zlib || v.separateHeader) ? b64(header) + b64(body) : b64(header + body);
        break;
    }
    if (informationKey)  // as VTK writes after the data of Points (see the shared .vtu)
      x += indent + "  <InformationKey name=\"L2_NORM_RANGE\" location=\"vtkDataArray\" " +
           "length=\"2\">\n" + indent + "    <Value index=\"0\">\n" + indent + "      0.5\n" +
           indent + "    </Value>\n" + indent + "  </InformationKey>\n";
    x += indent + "</DataArray>\n";
  };
  x += "<?xml version=\"1.0\"?>\n<!-- written by test_vtu_io -->\n";
  x += std::string("<VTKFile type=\"UnstructuredGrid\" version=\"") +
       (v.headerTypeAttribute ? "1.0" : "0.1") + "\" byte_order=\"" +
       (v.bigEndian ? "BigEndian" : "LittleEndian") + "\"";
  if (v.headerTypeAttribute)
    x += std::string(" header_type=\"") + (v.header64 ? "UInt64" : "UInt32") + "\"";
  if (v.zlib) x += " compressor=\"vtkZLibDataCompressor\"";
  x += ">\n  <UnstructuredGrid>\n";
  x += "    <Piece NumberOfPoints=\"" + std::to_string(g.numPoints) + "\" NumberOfCells=\"" +
       std::to_string(g.numCells) + "\">\n";
  x += "      <PointData>\n";
  for (const Array& a : g.pointData) array(a, "        ", false);
  x += "      </PointData>\n";
  x += "      <CellData>\n";
  for (const Array& a : g.cellData) array(a, "        ", false);
  x += "      </CellData>\n";
  x += "      <Points>\n";
  array(g.points, "        ", true);
  x += "      </Points>\n      <Cells>\n";
  array(g.connectivity, "        ", false);
  array(g.offsets, "        ", false);
  array(g.types, "        ", false);
  x += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
  if (v.kind == Kind::AppendedRaw || v.kind == Kind::AppendedBase64) {
    x += std::string("  <AppendedData encoding=\"") +
         (v.kind == Kind::AppendedRaw ? "raw" : "base64") + "\">\n   _";
    for (auto& [name, off] : appendedStarts) w.start[name] = x.size() + off;
    x += appended + "\n  </AppendedData>\n";
  }
  x += "</VTKFile>\n";
  return w;
}

// The grid of `m`, plus a 2-component point array and a 2-component integer cell array the reader
// must skip. Region labels are written in the variant's integer type (signed: the labels may be
// negative), cell fields in its point type.
Grid gridOf(const TetMesh& m, const Variant& v) {
  Grid g;
  g.numPoints = m.vertexCount();
  g.numCells = m.tetCount();
  g.points = {"Points", v.pointsType, 3, {}};
  for (const Vec3& p : m.positions)
    g.points.values.insert(g.points.values.end(), p.begin(), p.end());
  g.connectivity = {"connectivity", v.intType, 0, {}};
  g.offsets = {"offsets", v.intType, 0, {}};
  g.types = {"types", "UInt8", 0, {}};
  for (size_t t = 0; t < m.tetCount(); ++t) {
    for (uint32_t i : m.tets[t]) g.connectivity.values.push_back(i);
    g.offsets.values.push_back(4.0 * (t + 1));
    g.types.values.push_back(10);
  }
  for (const Field& f : m.fields)
    g.pointData.push_back({f.name, "Float32", f.components, {f.values.begin(), f.values.end()}});
  Array uv{"uv", "Float32", 2, {}};
  for (size_t i = 0; i < 2 * m.vertexCount(); ++i) uv.values.push_back(0.5 * i);
  g.pointData.insert(g.pointData.begin() + 1, uv);
  for (const CellLabels& r : m.regions)
    g.cellData.push_back({r.name,
                          v.intType == "UInt32" ? "Int32" : v.intType,
                          1,
                          {r.labels.begin(), r.labels.end()}});
  g.cellData.push_back({"pair", "Int32", 2, std::vector<double>(2 * m.tetCount(), 3)});
  for (const Field& f : m.cellFields)
    g.cellData.push_back({f.name, v.pointsType, f.components, {f.values.begin(), f.values.end()}});
  return g;
}

std::vector<Variant> variants() {
  std::vector<Variant> v;
  auto add = [&](Variant x) { v.push_back(x); };
  Variant a;
  a.label = "ascii";
  a.kind = Kind::Ascii;
  a.headerTypeAttribute = false;
  a.pointsType = "Float64";
  a.intType = "Int32";
  a.format = "vtu ascii";
  add(a);
  Variant b;
  b.label = "base64_uint32";
  b.kind = Kind::Base64;
  b.headerTypeAttribute = false;  // UInt32 by default (version 0.1)
  b.format = "vtu base64 uint32";
  add(b);
  b.label = "base64_uint32_separate_header";
  b.separateHeader = true;
  b.intType = "Int32";
  add(b);
  Variant c;
  c.label = "base64_zlib_uint32";
  c.kind = Kind::Base64;
  c.zlib = true;
  c.blockSize = 32;  // the last block of connectivity and points is full: [#p-size] = 0
  c.format = "vtu base64 zlib uint32";
  add(c);
  c.label = "base64_zlib_uint64";
  c.header64 = true;
  c.blockSize = 40;
  c.pointsType = "Float64";
  c.format = "vtu base64 zlib uint64";
  add(c);
  Variant d;
  d.label = "appended_raw_uint64";
  d.kind = Kind::AppendedRaw;
  d.header64 = true;
  d.pointsType = "Float64";
  d.format = "vtu appended raw uint64";
  add(d);
  d.label = "appended_raw_zlib_uint32";
  d.header64 = false;
  d.zlib = true;
  d.intType = "UInt32";
  d.format = "vtu appended raw zlib uint32";
  add(d);
  Variant e;
  e.label = "appended_base64_uint32";
  e.kind = Kind::AppendedBase64;
  e.format = "vtu appended base64 uint32";
  add(e);
  e.label = "appended_base64_zlib_uint64";
  e.zlib = true;
  e.header64 = true;
  e.format = "vtu appended base64 zlib uint64";
  add(e);
  Variant f;
  f.label = "big_endian_base64_zlib_uint64";
  f.kind = Kind::Base64;
  f.zlib = true;
  f.header64 = true;
  f.bigEndian = true;
  f.pointsType = "Float64";
  f.format = "vtu base64 zlib uint64 big-endian";
  add(f);
  f.label = "big_endian_appended_raw_uint32";
  f.kind = Kind::AppendedRaw;
  f.zlib = false;
  f.header64 = false;
  f.intType = "Int32";
  f.format = "vtu appended raw uint32 big-endian";
  add(f);
  return v;
}

Variant variantNamed(const std::string& label) {
  for (const Variant& v : variants())
    if (v.label == label) return v;
  ADD_FAILURE() << "no variant " << label;
  return {};
}

// ---- The real file ------------------------------------------------------------------------------

std::string unb64(const std::string& in) {
  std::string out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : in) {
    const char* A = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* p = std::strchr(A, c);
    if (c == '\0' || !p) continue;  // padding and white space
    acc = acc << 6 | static_cast<uint32_t>(p - A);
    if ((bits += 6) >= 8) out += static_cast<char>((acc >> (bits -= 8)) & 0xFF);
  }
  return out;
}

// The values of the shared .vtu's one CellData array (Float32, base64, zlib, UInt32 header).
std::vector<float> kieferStress(const std::string& file) {
  const size_t cellData = file.find("<CellData");
  const size_t begin = file.find('>', file.find("<DataArray", cellData)) + 1;
  std::string text = file.substr(begin, file.find("</DataArray>", begin) - begin);
  text.erase(std::remove_if(text.begin(), text.end(), [](char c) { return std::isspace(c); }),
             text.end());
  uint32_t blocks;
  std::memcpy(&blocks, unb64(text.substr(0, 8)).data(), 4);
  const size_t headerChars = (4 * (3 + blocks) + 2) / 3 * 4;
  const std::string header = unb64(text.substr(0, headerChars));
  const std::string body = unb64(text.substr(headerChars));
  uint32_t blockSize, lastSize;
  std::memcpy(&blockSize, header.data() + 4, 4);
  std::memcpy(&lastSize, header.data() + 8, 4);
  std::string raw;
  size_t at = 0;
  for (uint32_t b = 0; b < blocks; ++b) {
    uint32_t compressed;
    std::memcpy(&compressed, header.data() + 12 + 4 * b, 4);
    uLongf size = b + 1 == blocks && lastSize ? lastSize : blockSize;
    std::string out(size, '\0');
    EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(&out[0]), &size,
                         reinterpret_cast<const Bytef*>(body.data() + at), compressed),
              Z_OK);
    raw += out.substr(0, size);
    at += compressed;
  }
  std::vector<float> v(raw.size() / 4);
  std::memcpy(v.data(), raw.data(), 4 * v.size());
  return v;
}

TEST(VtuRealFile, KieferQuadraticTets) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  std::vector<double> fractions;
  ReadResult r = io::readMesh(dir + "/vtkdata_kiefer_dataset.vtu", io::Format::Auto,
                              [&](double f) { fractions.push_back(f); });
  EXPECT_EQ(r.mesh.vertexCount(), 16468u);
  EXPECT_EQ(r.mesh.tetCount(), 56786u);
  EXPECT_EQ(r.stats.droppedVertices, 102578u - 16468u);
  EXPECT_EQ(r.stats.skippedElements, 0u);
  EXPECT_EQ(r.stats.format, "vtu base64 zlib uint32");
  EXPECT_TRUE(r.mesh.fields.empty());
  std::string notes;
  for (const std::string& n : r.stats.notes) notes += n + "\n";
  EXPECT_NE(notes.find("56786 quadratic tets (VTK type 24)"), std::string::npos) << notes;
  // The per-cell stress, decoded here independently (base64, a separately encoded UInt32 header,
  // zlib blocks); every cell is a tet, so the values are the file's, in order.
  const std::vector<float> stress =
      kieferStress(test::readText(dir + "/vtkdata_kiefer_dataset.vtu"));
  ASSERT_EQ(stress.size(), 56786u);
  ASSERT_EQ(r.mesh.cellFields.size(), 1u);
  EXPECT_EQ(r.mesh.cellFields[0], (Field{"Equivalent (von-Mises) Stress (psi)", 1, stress}));
  std::vector<float> distinct = stress;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  EXPECT_EQ(distinct.size(), 43774u);  // as meshio and a Python decode of the file count them
  EXPECT_TRUE(r.mesh.regions.empty());
  ValidationReport rep = validate(r.mesh);
  EXPECT_TRUE(rep.ok()) << (rep.findings.empty() ? "" : rep.findings[0].message);
  // Progress: several calls, increasing, within [0, 1], ending at 1.
  ASSERT_GE(fractions.size(), 5u);
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  EXPECT_GE(fractions.front(), 0.0);
  EXPECT_EQ(fractions.back(), 1.0);
}

// ---- Every encoding of one small mesh -----------------------------------------------------------

class VtuVariantTest : public ::testing::TestWithParam<Variant> {};

TEST_P(VtuVariantTest, ReadsTheSameMesh) {
  const Variant& v = GetParam();
  TempDir dir;
  const TetMesh expected = boxWithCellData();
  const std::string path = dir.file(v.label + ".vtu");
  test::writeText(path, writeVariant(gridOf(expected, v), v).text);
  ReadResult r = io::readMesh(path);
  EXPECT_EQ(r.mesh, expected) << meshDiff(r.mesh, expected);
  EXPECT_EQ(r.stats.format, v.format);
  EXPECT_EQ(r.stats.flippedTets, 0u);
  EXPECT_EQ(r.stats.droppedVertices, 0u);
  EXPECT_EQ(r.stats.skippedElements, 0u);
  std::string notes;
  for (const std::string& n : r.stats.notes) notes += n + "\n";
  EXPECT_NE(notes.find("point data 'uv' skipped: it has 2 components"), std::string::npos) << notes;
  EXPECT_NE(notes.find("cell data 'pair' skipped: an integer array of 2 components is not region "
                       "labels"),
            std::string::npos)
      << notes;
}

INSTANTIATE_TEST_SUITE_P(Encodings, VtuVariantTest, ::testing::ValuesIn(variants()),
                         [](const ::testing::TestParamInfo<Variant>& i) { return i.param.label; });

TEST(VtuRead, TriangleAndQuadraticTet) {
  // Points 0-3: a linear tet, and a triangle on three of them; points 4-7: corners of a quadratic
  // tet, 8-13 its mid-edge points (VTK order: edges 01 12 20 03 13 23).
  TetMesh expected;
  expected.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                        {2, 0, 0}, {3, 0, 0}, {2, 1, 0}, {2, 0, 1}};
  expected.tets = {{0, 1, 2, 3}, {4, 5, 6, 7}};
  Field s{"s", 1, {1, 2, 3, 4, 5, 6, 7, 8}};
  expected.fields = {s};
  expected.regions = {{"zone", {-5, 7}}};
  expected.cellFields = {Field{"heat", 1, {0.5f, 1.5f}}};
  for (const char* label : {"ascii", "appended_raw_zlib_uint32", "base64_zlib_uint64"}) {
    SCOPED_TRACE(label);
    Variant v = variantNamed(label);
    Grid g;
    g.numPoints = 14;
    g.numCells = 3;
    g.points = {"Points", v.pointsType, 3, {}};
    for (const Vec3& p : expected.positions)
      g.points.values.insert(g.points.values.end(), p.begin(), p.end());
    const int edges[6][2] = {{4, 5}, {5, 6}, {6, 4}, {4, 7}, {5, 7}, {6, 7}};
    Array field{"s", "Float32", 1, {1, 2, 3, 4, 5, 6, 7, 8}};
    for (const auto& e : edges) {
      for (int k = 0; k < 3; ++k)
        g.points.values.push_back(0.5 *
                                  (expected.positions[e[0]][k] + expected.positions[e[1]][k]));
      field.values.push_back(-1);
    }
    g.connectivity = {
        "connectivity", v.intType, 0, {0, 1, 2, 3, 0, 1, 2, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13}};
    g.offsets = {"offsets", v.intType, 0, {4, 7, 17}};
    g.types = {"types", "UInt8", 0, {10, 5, 24}};
    g.pointData = {field};
    // Per cell; the triangle's values are dropped with it.
    g.cellData = {{"zone", "Int16", 0, {-5, 6, 7}},
                  {"heat", "Float64", 1, {0.5, 9, 1.5}},
                  {"wide", "UInt32", 1, {1, 2, 4294967295.0}}};
    TempDir dir;
    test::writeText(dir.file("mixed.vtu"), writeVariant(g, v).text);
    ReadResult r = io::readMesh(dir.file("mixed.vtu"));
    EXPECT_EQ(r.mesh, expected) << meshDiff(r.mesh, expected);
    EXPECT_EQ(r.stats.skippedElements, 1u);
    EXPECT_EQ(r.stats.droppedVertices, 6u);
    std::string notes;
    for (const std::string& n : r.stats.notes) notes += n + "\n";
    EXPECT_NE(notes.find("skipped 1 cells of VTK type 5 (triangle)"), std::string::npos) << notes;
    EXPECT_NE(notes.find("1 quadratic tets (VTK type 24)"), std::string::npos) << notes;
    EXPECT_NE(notes.find("cell data 'wide' skipped: value 4294967295 does not fit a 32-bit region "
                         "label"),
              std::string::npos)
        << notes;
  }
}

TEST(VtuRead, UnescapedQuotesInNames) {
  // VTK 9.1's writer puts array names into attributes as they are: Name="a "q" <b> & 'c'".
  TetMesh expected = boxMesh();
  expected.fields[0].name = "a \"q\" <b> & 'c'";
  Variant v = variantNamed("base64_zlib_uint32");
  std::string text = writeVariant(gridOf(boxMesh(), v), v).text;
  replaceOnce(text, "Name=\"temperature &amp; pressure\"", "Name=\"a \"q\" <b> & 'c'\"");
  TempDir dir;
  test::writeText(dir.file("q.vtu"), text);
  ReadResult r = io::readMesh(dir.file("q.vtu"));
  EXPECT_EQ(r.mesh, expected) << meshDiff(r.mesh, expected);
}

TEST(VtuRead, OffsetsWithLeadingZeroAndTwoPieces) {
  TetMesh box = boxWithCellData();
  Variant v = variantNamed("ascii");
  Grid g = gridOf(box, v);
  g.offsets.values.insert(g.offsets.values.begin(), 0.0);
  std::string one = writeVariant(g, v).text;
  // Two copies of the piece: the second's indices are offset by the first's points.
  size_t b = one.find("    <Piece"), e = one.find("  </UnstructuredGrid>");
  std::string two = one, second = one.substr(b, e - b);
  replaceOnce(second, "Name=\"flow &lt;velocity>\"", "Name=\"other\"");
  replaceOnce(second, "Name=\"big &amp; small\"", "Name=\"big\"");
  replaceOnce(second, "Name=\"cell quality\"", "Name=\"quality\"");
  two.insert(e, second);
  TempDir dir;
  test::writeText(dir.file("two.vtu"), two);
  ReadResult r = io::readMesh(dir.file("two.vtu"));
  ASSERT_EQ(r.mesh.vertexCount(), 16u);
  ASSERT_EQ(r.mesh.tetCount(), 12u);
  for (size_t t = 0; t < 6; ++t) {
    EXPECT_EQ(r.mesh.tets[t], box.tets[t]);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(r.mesh.tets[t + 6][k], box.tets[t][k] + 8);
  }
  // The scalar is in both pieces; the vector only in the first, 'other' only in the second.
  ASSERT_EQ(r.mesh.fields.size(), 1u);
  EXPECT_EQ(r.mesh.fields[0].name, "temperature & pressure");
  EXPECT_EQ(r.mesh.fields[0].values.size(), 16u);
  std::string notes;
  for (const std::string& n : r.stats.notes) notes += n + "\n";
  EXPECT_NE(notes.find("point data 'flow <velocity>' skipped: not every piece has it\n"
                       "point data 'other' skipped: not every piece has it\n"
                       "cell data 'cell quality' skipped: not every piece has it\n"
                       "cell data 'quality' skipped: not every piece has it\n"
                       "cell data 'big & small' skipped: not every piece has it\n"
                       "cell data 'big' skipped: not every piece has it\n"
                       "2 pieces joined into one mesh\n"),
            std::string::npos)
      << notes;
  // The cell data both pieces have, joined in piece order.
  std::vector<int32_t> material = box.regions[0].labels;
  material.insert(material.end(), material.begin(), material.end());
  EXPECT_EQ(r.mesh.regions, (std::vector<CellLabels>{{"material <id>", material}}));
  std::vector<float> flux = box.cellFields[1].values;
  flux.insert(flux.end(), flux.begin(), flux.end());
  EXPECT_EQ(r.mesh.cellFields, (std::vector<Field>{{"cell \"flux\"", 3, flux}}));
  EXPECT_TRUE(validate(r.mesh).ok());
}

// ---- Round trips through writeVtu ---------------------------------------------------------------

void expectRoundTrip(const TetMesh& mesh, const std::string& what) {
  SCOPED_TRACE(what);
  TempDir dir;
  const std::string path = dir.file("out.vtu");
  io::writeMesh(path, mesh);
  ReadResult back = io::readMesh(path);
  EXPECT_EQ(back.mesh, mesh) << meshDiff(back.mesh, mesh);
  EXPECT_EQ(back.stats.format, "vtu appended raw zlib uint64");
  EXPECT_EQ(back.stats.flippedTets, 0u);
  EXPECT_EQ(back.stats.droppedVertices, 0u);
  EXPECT_EQ(io::writeVtu(mesh), test::readText(path)) << "output is not deterministic";
}

TEST(VtuRoundTrip, WriterLayout) {
  std::string x = io::writeVtu(boxMesh());
  EXPECT_NE(x.find("<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
                   "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">"),
            std::string::npos);
  EXPECT_NE(x.find("<DataArray type=\"Float32\" Name=\"temperature &amp; pressure\" "
                   "NumberOfComponents=\"1\" format=\"appended\" offset=\"0\">"),
            std::string::npos);
  EXPECT_NE(x.find("Name=\"flow &lt;velocity&gt;\" NumberOfComponents=\"3\""), std::string::npos);
  EXPECT_NE(x.find("<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\""),
            std::string::npos);
  EXPECT_NE(x.find("<DataArray type=\"Int64\" Name=\"connectivity\""), std::string::npos);
  EXPECT_NE(x.find("<DataArray type=\"UInt8\" Name=\"types\""), std::string::npos);
  EXPECT_NE(x.find("<AppendedData encoding=\"raw\">\n   _"), std::string::npos);
  EXPECT_EQ(x.substr(x.size() - 11), "</VTKFile>\n");
  // Cell data: the region sets as Int32, then the cell fields as Float32.
  x = io::writeVtu(boxWithCellData());
  const size_t cells = x.find("<CellData>");
  ASSERT_NE(cells, std::string::npos);
  const size_t a = x.find(
      "<DataArray type=\"Int32\" Name=\"material &lt;id&gt;\" "
      "NumberOfComponents=\"1\"",
      cells);
  const size_t b = x.find("<DataArray type=\"Int32\" Name=\"big &amp; small\"", cells);
  const size_t c = x.find("<DataArray type=\"Float32\" Name=\"cell quality\"", cells);
  const size_t d = x.find(
      "<DataArray type=\"Float32\" Name=\"cell &quot;flux&quot;\" "
      "NumberOfComponents=\"3\"",
      cells);
  EXPECT_TRUE(a < b && b < c && c < d && d < x.find("</CellData>")) << x.substr(cells, 800);
  TetMesh bad = boxWithCellData();
  bad.regions[1].labels.pop_back();
  try {
    io::writeVtu(bad);
    ADD_FAILURE() << "no error";
  } catch (const MeshIoError& e) {
    EXPECT_STREQ(e.what(), "vtu writer: region labels 'big & small' have 5 values, expected 6");
  }
}

TEST(VtuRoundTrip, SmallAndGeneratedMeshes) {
  expectRoundTrip(boxMesh(), "box");
  expectRoundTrip(boxWithCellData(), "box with cell data");
  expectRoundTrip(gridMesh(12, 7), "grid 12^3");  // arrays of several 32 KiB blocks
  expectRoundTrip(TetMesh(), "empty");
}

TEST(VtuRoundTrip, TetgenRandomPoints) {
  TempDir dir;
  std::string stem = test::tetgenRandomPoints(dir.file("pts"), 2000, 42);
  TetMesh mesh = io::readMesh(stem + ".node").mesh;
  ASSERT_GT(mesh.tetCount(), 10000u);
  Field s{"x + y z", 1, {}}, v{"swirl & drift", 3, {}};
  for (const Vec3& p : mesh.positions) {
    s.values.push_back(static_cast<float>(p[0] + p[1] * p[2]));
    v.values.insert(v.values.end(), {static_cast<float>(-p[1]), static_cast<float>(p[0]),
                                     static_cast<float>(std::sin(p[2]))});
  }
  mesh.fields = {s, v};
  // Per-tet data too: labels by octant, the centroid as a vector, its distance as a scalar.
  CellLabels octant{"octant", {}};
  Field centroid{"centroid", 3, {}}, distance{"distance", 1, {}};
  for (const Tet& t : mesh.tets) {
    Vec3 c{0, 0, 0};
    for (uint32_t i : t)
      for (int k = 0; k < 3; ++k) c[k] += mesh.positions[i][k] / 4;
    octant.labels.push_back((c[0] > 0.5) + 2 * (c[1] > 0.5) + 4 * (c[2] > 0.5) - 100000);
    for (double x : c) centroid.values.push_back(static_cast<float>(x));
    distance.values.push_back(static_cast<float>(std::sqrt(c[0] * c[0] + c[1] * c[1])));
  }
  mesh.regions = {octant};
  mesh.cellFields = {centroid, distance};
  expectRoundTrip(mesh, "tetgen 2000 points");
}

TEST(VtuRoundTrip, EverySharedMesh) {
  std::string dir = test::sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(test::kNoSharedData);
  for (const char* file :
       {"mfem_beam-tet.mesh", "sfepy_octahedron.node", "vtkdata_CylinderLinear.vtk",
        "sfepy_elbow.mesh", "ipc_monkey8K.msh", "vtkdata_kiefer_dataset.vtu"}) {
    ReadResult r;
    try {
      r = io::readMesh(dir + "/" + file);
    } catch (const MeshIoError& e) {
      ADD_FAILURE() << file << " could not be read: " << e.what();
      continue;
    }
    EXPECT_GT(r.mesh.tetCount(), 0u) << file;
    expectRoundTrip(r.mesh, file);
  }
}

// ---- Base64
// --------------------------------------------------------------------------------------

TEST(Base64, EncodeMatchesIndependentEncoderAndDecodesInParts) {
  std::string all;
  for (int n = 0; n < 20; ++n) {
    std::string bytes;
    for (int i = 0; i < n; ++i) bytes += static_cast<char>(i * 37 + n);
    EXPECT_EQ(io::base64Encode(bytes), b64(bytes));
    all += bytes;
  }
  // The parts encoded separately (each padded), read back as one stream, with line breaks.
  std::string text;
  for (int n = 0, at = 0; n < 20; at += n, ++n)
    text += b64(all.substr(at, n)) + (n % 3 ? "" : "\n ");
  io::Base64Reader r("f", text, 100);
  std::string out;
  r.read(all.size(), "everything", out);
  EXPECT_EQ(out, all);
  try {
    io::Base64Reader bad("f.vtu", "QUJD\nQU*D", 50);
    bad.read(6, "x", out);
    ADD_FAILURE() << "no error";
  } catch (const MeshIoError& e) {
    EXPECT_STREQ(e.what(), "f.vtu: byte offset 57: invalid character '*' in base64 data");
  }
}

// ---- Bad input ----------------------------------------------------------------------------------

struct BadFile {
  TempDir dir;
  std::string path;
  Written w;
  explicit BadFile(const std::string& variant) : path(dir.file("bad.vtu")) {
    Variant v = variantNamed(variant);
    w = writeVariant(gridOf(boxMesh(), v), v);
  }
  std::string& text() { return w.text; }
  size_t line(const std::string& needle) const {
    size_t p = w.text.find(needle);
    EXPECT_NE(p, std::string::npos) << needle;
    return lineOf(w.text, p);
  }
  std::string error() {
    test::writeText(path, w.text);
    return readError(path);
  }
};

TEST(VtuBadInput, TruncatedBase64) {
  BadFile f("base64_uint32");
  size_t start = f.w.start.at("Points");
  size_t end = f.text().find('\n', start);
  f.text().erase(start + 20, end - (start + 20));  // 15 of the 100 bytes of header and data left
  std::string e = f.error();
  EXPECT_NE(
      e.find(f.path + ": byte offset " + std::to_string(start + 20) +
             ": base64 data ends before the 96 bytes of the data of DataArray 'Points' (line " +
             std::to_string(f.line("Name=\"Points\"")) + ")"),
      std::string::npos)
      << e;
}

TEST(VtuBadInput, TruncatedCompressedBase64) {
  BadFile f("base64_zlib_uint64");
  size_t start = f.w.start.at("connectivity");
  size_t end = f.text().find('\n', start);
  f.text().erase(end - 8, 8);
  std::string e = f.error();
  EXPECT_NE(e.find(f.path + ": byte offset " + std::to_string(end - 8) + ": base64 data ends"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("DataArray 'connectivity'"), std::string::npos) << e;
}

TEST(VtuBadInput, CorruptZlibStream) {
  BadFile f("appended_raw_zlib_uint32");
  // The Points header is 3 + #blocks UInt32s; block 0 follows.
  const size_t h = f.w.start.at("Points");
  const size_t block0 = h + (3 + static_cast<unsigned char>(f.text()[h])) * 4;
  ASSERT_EQ(static_cast<unsigned char>(f.text()[block0]), 0x78);  // zlib header
  f.text()[block0 + 1] = 0;  // breaks the header check (RFC 1950)
  std::string e = f.error();
  EXPECT_NE(e.find(f.path + ": byte offset " + std::to_string(block0) +
                   ": corrupt zlib stream in block 0 of DataArray 'Points'"),
            std::string::npos)
      << e;
}

TEST(VtuBadInput, CompressedSizesDisagreeWithNumberOfPoints) {
  BadFile f("appended_raw_zlib_uint32");
  // Points: 192 bytes (Float64) in 3 full blocks of 64; claim the last one holds 16.
  const size_t h = f.w.start.at("Points");
  ASSERT_EQ(f.text()[h], 3);
  f.text()[h + 8] = 16;
  std::string e = f.error();
  EXPECT_EQ(e, f.path + ": byte offset " + std::to_string(h) + ": DataArray 'Points' (line " +
                   std::to_string(f.line("Name=\"Points\"")) +
                   ") holds 144 bytes, but it should hold 3 x NumberOfPoints = 3 x 8 = 24 Float64 "
                   "values (192 bytes)");
}

TEST(VtuBadInput, CompressedBlockInflatesToOtherSize) {
  for (long delta : {-8L, 8L}) {
    Variant v = variantNamed("appended_raw_zlib_uint32");
    v.firstBlockDelta = delta;
    TempDir dir;
    Written w = writeVariant(gridOf(boxMesh(), v), v);
    test::writeText(dir.file("b.vtu"), w.text);
    std::string e = readError(dir.file("b.vtu"));
    // Points: 192 bytes (Float64) in 3 blocks of 64; the header is 6 UInt32s.
    const size_t h = w.start.at("Points");
    const size_t block0 = h + 6 * 4;
    const std::string arr = "block 0 of DataArray 'Points' (line " +
                            std::to_string(lineOf(w.text, w.text.find("Name=\"Points\""))) + ") ";
    std::string expect = arr + (delta < 0 ? "inflates to 56 bytes, but its header says 64"
                                          : "inflates to more than the 64 bytes its header claims");
    EXPECT_EQ(e, dir.file("b.vtu") + ": byte offset " + std::to_string(block0) + ": " + expect);
  }
}

TEST(VtuBadInput, HeaderClaimsMoreThanPresent) {
  BadFile f("appended_raw_uint64");
  const size_t h = f.w.start.at("connectivity");
  std::string claim;
  put<uint64_t>(claim, 1000000, false);
  f.text().replace(h, 8, claim);
  std::string e = f.error();
  EXPECT_NE(e.find(f.path + ": byte offset " + std::to_string(h + 8) +
                   ": expected the data of DataArray 'connectivity' (line " +
                   std::to_string(f.line("Name=\"connectivity\"")) +
                   "), as its header claims (1000000 bytes), but only "),
            std::string::npos)
      << e;
}

TEST(VtuBadInput, CompressedHeaderClaimsMoreBlocksThanPresent) {
  BadFile f("appended_raw_zlib_uint32");
  const size_t h = f.w.start.at("offsets");
  std::string claim;
  put<uint32_t>(claim, 4000000000u, false);
  f.text().replace(h, 4, claim);
  std::string e = f.error();
  EXPECT_NE(e.find(f.path + ": byte offset " + std::to_string(h + 12) +
                   ": expected the 4000000000 block sizes of DataArray 'offsets'"),
            std::string::npos)
      << e;
}

TEST(VtuBadInput, AppendedOffsetPastTheEnd) {
  BadFile f("appended_raw_uint64");
  const size_t line = f.line("Name=\"connectivity\"");
  size_t p = f.text().find("offset=\"", f.text().find("Name=\"connectivity\""));
  size_t q = f.text().find('"', p + 8);
  f.text().replace(p + 8, q - p - 8, "999999");
  std::string e = f.error();
  EXPECT_NE(
      e.find(f.path + ":" + std::to_string(line) + ": DataArray 'connectivity' (line " +
             std::to_string(line) + ") has offset=\"999999\", past the end of the appended data"),
      std::string::npos)
      << e;
}

TEST(VtuBadInput, MissingConnectivity) {
  BadFile f("base64_zlib_uint32");
  replaceOnce(f.text(), "Name=\"connectivity\"", "Name=\"connections\"");
  std::string e = f.error();
  EXPECT_EQ(e, f.path + ":" + std::to_string(f.line("<Cells>")) +
                   ": <Cells> has no DataArray named 'connectivity', but NumberOfCells is 6");
}

TEST(VtuBadInput, NonNumericAsciiToken) {
  BadFile f("ascii");
  size_t tag = f.text().find("Name=\"Points\"");
  size_t secondLine = f.text().find('\n', f.text().find('\n', tag) + 1) + 1;
  size_t tok = f.text().find_first_not_of(' ', secondLine);
  f.text().insert(tok, "x");  // value 6 of Points
  std::string e = f.error();
  EXPECT_NE(e.find(f.path + ":" + std::to_string(lineOf(f.text(), tok)) +
                   ": expected value 6 of DataArray 'Points' (line " +
                   std::to_string(lineOf(f.text(), tag)) + ") (a number), got 'x"),
            std::string::npos)
      << e;
}

TEST(VtuBadInput, TooFewAsciiValues) {
  BadFile f("ascii");
  replaceOnce(f.text(), "\n          4 8 12 16 20 24\n", "\n          4 8 12 16 20\n");
  std::string e = f.error();
  EXPECT_NE(e.find("DataArray 'offsets' (line " + std::to_string(f.line("Name=\"offsets\"")) +
                   ") ends after 5 values, but it should hold NumberOfCells = 6"),
            std::string::npos)
      << e;
}

TEST(VtuBadInput, HugeNumberOfPointsInATinyFile) {
  {
    BadFile f("ascii");
    replaceOnce(f.text(), "NumberOfPoints=\"8\"", "NumberOfPoints=\"4000000000\"");
    std::string e = f.error();
    const size_t line = f.line("Name=\"Points\"");
    EXPECT_NE(e.find(f.path + ":" + std::to_string(line) + ": DataArray 'Points' (line " +
                     std::to_string(line) + ") holds at most "),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("but it should hold 3 x NumberOfPoints = 3 x 4000000000 = 12000000000"),
              std::string::npos)
        << e;
  }
  {
    // A compressed block that claims to inflate to the 48 GB 4e9 points need.
    Variant v = variantNamed("appended_raw_zlib_uint32");
    v.header64 = true;
    v.pointsType = "Float32";
    v.blockSize = 1 << 16;  // one block per array
    TempDir dir;
    Written w = writeVariant(gridOf(boxMesh(), v), v);
    const size_t h = w.start.at("Points");
    std::string claim;
    put<uint64_t>(claim, 48000000000ull, false);
    w.text.replace(h + 8, 8, claim);
    w.text.replace(h + 16, 8, claim);
    replaceOnce(w.text, "NumberOfPoints=\"8\"", "NumberOfPoints=\"4000000000\"");
    test::writeText(dir.file("huge.vtu"), w.text);
    std::string e = readError(dir.file("huge.vtu"));
    EXPECT_NE(e.find("block 0 of DataArray 'Points'"), std::string::npos) << e;
    EXPECT_NE(e.find(" to 48000000000 bytes, more than zlib can"), std::string::npos) << e;
  }
  {
    BadFile f("base64_uint32");
    replaceOnce(f.text(), "NumberOfPoints=\"8\"", "NumberOfPoints=\"1000000000000\"");
    std::string e = f.error();
    EXPECT_EQ(e, f.path + ":" + std::to_string(f.line("<Piece")) +
                     ": NumberOfPoints = 1000000000000 is more than tetspray's limit of "
                     "4294967294");
  }
}

TEST(VtuBadInput, ConnectivityIndexOutOfRange) {
  {
    BadFile f("ascii");
    size_t tag = f.text().find("Name=\"connectivity\"");
    size_t secondLine = f.text().find('\n', f.text().find('\n', tag) + 1) + 1;
    size_t tok = f.text().find_first_not_of(' ', secondLine);  // value 6: cell 1, corner 2
    size_t tokEnd = f.text().find_first_of(" \n", tok);
    f.text().replace(tok, tokEnd - tok, "8");
    std::string e = f.error();
    EXPECT_EQ(e, f.path + ":" + std::to_string(lineOf(f.text(), tok)) +
                     ": value 6 of DataArray 'connectivity' (line " +
                     std::to_string(lineOf(f.text(), tag)) +
                     ") (cell 1, corner 2) is point 8, but NumberOfPoints is 8");
  }
  {
    BadFile f("appended_raw_uint64");
    const size_t data = f.w.start.at("connectivity") + 8;
    std::string bad;
    put<int64_t>(bad, -1, false);
    f.text().replace(data + 5 * 8, 8, bad);
    std::string e = f.error();
    EXPECT_EQ(e, f.path + ": byte offset " + std::to_string(data + 40) +
                     ": value 5 of DataArray 'connectivity' (line " +
                     std::to_string(f.line("Name=\"connectivity\"")) +
                     ") (cell 1, corner 1) is point -1, but NumberOfPoints is 8");
  }
}

TEST(VtuBadInput, OffsetsNotIncreasing) {
  BadFile f("ascii");
  replaceOnce(f.text(), "\n          4 8 12 16 20 24\n", "\n          4 8 12 11 20 24\n");
  std::string e = f.error();
  EXPECT_EQ(e, f.path + ":" + std::to_string(f.line(" 4 8 12 11")) +
                   ": DataArray 'offsets' (line " + std::to_string(f.line("Name=\"offsets\"")) +
                   ") is not increasing: value 3 is 11, after 12");
}

TEST(VtuBadInput, CellWithWrongPointCount) {
  BadFile f("ascii");
  replaceOnce(f.text(), "\n          4 8 12 16 20 24\n", "\n          4 8 13 16 20 24\n");
  std::string e = f.error();
  EXPECT_NE(e.find(": cell 2 has VTK type 10 (tetra) but 5 points in 'connectivity', expected 4"),
            std::string::npos)
      << e;
}

TEST(VtuBadInput, StructureErrors) {
  {
    BadFile f("base64_zlib_uint32");
    replaceOnce(f.text(), "compressor=\"vtkZLibDataCompressor\"",
                "compressor=\"vtkLZ4DataCompressor\"");
    EXPECT_NE(f.error().find(f.path + ":3: compressor \"vtkLZ4DataCompressor\" is not supported"),
              std::string::npos)
        << f.error();
  }
  {
    BadFile f("ascii");
    replaceOnce(f.text(), "      </Points>\n", "");
    EXPECT_EQ(f.error(), f.path + ":" + std::to_string(f.line("</Piece>")) +
                             ": expected </Points> (for the <Points> on line " +
                             std::to_string(f.line("<Points>")) + "), got </Piece>");
  }
  {
    BadFile f("ascii");
    replaceOnce(f.text(), "type=\"UnstructuredGrid\"", "type=\"PolyData\"");
    EXPECT_EQ(f.error(), f.path +
                             ":3: this is a VTK XML 'PolyData' file; tetspray reads only "
                             "type=\"UnstructuredGrid\" (.vtu)");
  }
  {
    BadFile f("ascii");
    size_t cut = f.text().find("<Cells>");
    f.text().resize(cut);
    EXPECT_EQ(f.error(), f.path + ":" + std::to_string(lineOf(f.text(), cut)) +
                             ": the file ends inside <Piece> (opened on line " +
                             std::to_string(f.line("<Piece")) + ")");
  }
  {
    BadFile f("ascii");
    replaceOnce(f.text(), "Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">",
                "Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\"");
    // The tag runs on into the numbers on the next line.
    EXPECT_EQ(f.error(), f.path + ":" + std::to_string(f.line("Name=\"Points\"") + 1) +
                             ": expected '=' after attribute '-3' in <DataArray>");
  }
}

// Random byte changes, insertions and cuts in every encoding: the reader either reads a mesh or
// throws MeshIoError naming the file; it never crashes, hangs or throws anything else (bad_alloc
// included). In memory, as readMesh() does after reading the file.
TEST(VtuBadInput, RandomCorruptionGivesMeshIoErrorOnly) {
  std::mt19937_64 rng(123);
  const std::string name = "fuzz.vtu";
  size_t errors = 0, reads = 0;
  for (const Variant& v : variants()) {
    const std::string good = writeVariant(gridOf(boxMesh(), v), v).text;
    for (int iter = 0; iter < 1000; ++iter) {
      std::string s = good;
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < edits && !s.empty(); ++k) {
        const size_t at = rng() % s.size();
        switch (rng() % 4) {
          case 0:
            s[at] = static_cast<char>(rng());
            break;
          case 1:
            s[at] = "0123456789<>=\"_ \n-"[rng() % 18];
            break;
          case 2:
            s.insert(at, 1, static_cast<char>(rng()));
            break;
          case 3:
            s.resize(at);
            break;
        }
      }
      try {
        ReadResult r;
        io::readVtu(name, s, r, nullptr);
        io::finishMesh(name, r);
        ++reads;
      } catch (const MeshIoError& e) {
        ++errors;
        EXPECT_EQ(std::string(e.what()).rfind(name + ":", 0), 0u)
            << "message does not start with the file name: " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << v.label << ": " << typeid(e).name() << ": " << e.what();
      }
    }
  }
  EXPECT_GT(errors, 5000u);
  EXPECT_GT(reads, 0u);
}

TEST(VtuBadInput, TestHostIsLittleEndian) {
  // The test writer's put() assumes it; the library itself does not.
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  EXPECT_EQ(first, 1);
}

}  // namespace
}  // namespace tetspray
