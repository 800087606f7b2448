// Writer for VTK XML UnstructuredGrid files (.vtu) in one of the layouts VTK's
// vtkXMLUnstructuredGridWriter writes: all arrays in one <AppendedData encoding="raw"> section,
// each zlib-compressed in 32 KiB blocks (VTK's default block size) behind a UInt64 header
// [#blocks][block size][last block size, 0 if full][compressed size of each block]
// (KitwarePublic wiki, "VTK XML Formats"). Points are Float64, so coordinates survive a round trip
// exactly; connectivity and offsets are Int64 (vtkIdType), cell types UInt8 (10 = VTK_TETRA);
// point fields are Float32, as tetspray keeps them; so are cell fields, and region labels are Int32
// CellData (the region sets first, then the cell fields, so the reader, which tells them apart by
// type, gets both back in order). Names are XML-escaped. The output is a function of the mesh only.
#include <zlib.h>

#include <algorithm>
#include <cstring>

#include "encoder/io/mesh_io.h"
#include "encoder/io/xml_lite.h"

namespace tetspray::io {

namespace {

constexpr size_t kBlockSize = 32768;  // VTK's default compression block size
constexpr uint8_t kVtkTetra = 10;

bool hostBigEndian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

// Appends `v` in little-endian byte order.
template <typename T>
void putLE(std::string& out, T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (hostBigEndian()) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// Appends one compressed array (header and blocks) to `appended`.
void appendCompressed(const std::string& raw, std::string& appended) {
  const size_t nblocks = (raw.size() + kBlockSize - 1) / kBlockSize;
  const size_t last = raw.size() % kBlockSize;  // 0 when the last block is full (or no blocks)
  std::string blocks, sizes;
  std::string buf;
  for (size_t i = 0; i < nblocks; ++i) {
    const size_t begin = i * kBlockSize, n = std::min(kBlockSize, raw.size() - begin);
    uLongf len = compressBound(static_cast<uLong>(n));
    buf.resize(len);
    if (compress2(reinterpret_cast<Bytef*>(&buf[0]), &len,
                  reinterpret_cast<const Bytef*>(raw.data() + begin), static_cast<uLong>(n),
                  Z_DEFAULT_COMPRESSION) != Z_OK)
      throw MeshIoError("vtu writer: zlib compression failed");
    blocks.append(buf.data(), len);
    putLE<uint64_t>(sizes, len);
  }
  putLE<uint64_t>(appended, nblocks);
  putLE<uint64_t>(appended, kBlockSize);
  putLE<uint64_t>(appended, last);
  appended += sizes;
  appended += blocks;
}

struct ArrayEntry {
  std::string type, name;
  int components;  // 0: no NumberOfComponents attribute
  size_t offset;
};

std::string arrayXml(const ArrayEntry& a, const char* indent) {
  std::string s = indent;
  s += "<DataArray type=\"" + a.type + "\" Name=\"" + xml::escape(a.name) + "\"";
  if (a.components) s += " NumberOfComponents=\"" + std::to_string(a.components) + "\"";
  s += " format=\"appended\" offset=\"" + std::to_string(a.offset) + "\">\n";
  s += indent;
  s += "</DataArray>\n";
  return s;
}

void checkSizes(const TetMesh& mesh) {
  const size_t nv = mesh.vertexCount(), nt = mesh.tetCount();
  for (const Field& f : mesh.fields)
    if (f.components < 1 || f.values.size() != static_cast<size_t>(f.components) * nv)
      throw MeshIoError("vtu writer: field '" + f.name + "' has " +
                        std::to_string(f.values.size()) + " values, expected " +
                        std::to_string(f.components) + " x " + std::to_string(nv));
  for (const Field& f : mesh.cellFields)
    if (f.components < 1 || f.values.size() != static_cast<size_t>(f.components) * nt)
      throw MeshIoError("vtu writer: cell field '" + f.name + "' has " +
                        std::to_string(f.values.size()) + " values, expected " +
                        std::to_string(f.components) + " x " + std::to_string(nt));
  for (const CellLabels& r : mesh.regions)
    if (r.labels.size() != nt)
      throw MeshIoError("vtu writer: region labels '" + r.name + "' have " +
                        std::to_string(r.labels.size()) + " values, expected " +
                        std::to_string(nt));
}

}  // namespace

std::string writeVtu(const TetMesh& mesh) {
  checkSizes(mesh);
  const size_t nv = mesh.vertexCount(), nt = mesh.tetCount();
  std::string appended, raw;
  auto add = [&](std::vector<ArrayEntry>& list, std::string type, std::string name, int comps) {
    list.push_back({std::move(type), std::move(name), comps, appended.size()});
    appendCompressed(raw, appended);
    raw.clear();
  };

  std::vector<ArrayEntry> pointData, cellData, points, cells;
  for (const Field& f : mesh.fields) {
    raw.reserve(f.values.size() * 4);
    for (float v : f.values) putLE<float>(raw, v);
    add(pointData, "Float32", f.name, f.components);
  }
  for (const CellLabels& r : mesh.regions) {
    raw.reserve(r.labels.size() * 4);
    for (int32_t v : r.labels) putLE<int32_t>(raw, v);
    add(cellData, "Int32", r.name, 1);
  }
  for (const Field& f : mesh.cellFields) {
    raw.reserve(f.values.size() * 4);
    for (float v : f.values) putLE<float>(raw, v);
    add(cellData, "Float32", f.name, f.components);
  }
  raw.reserve(nv * 24);
  for (const Vec3& p : mesh.positions)
    for (double c : p) putLE<double>(raw, c);
  add(points, "Float64", "Points", 3);
  raw.reserve(nt * 32);
  for (const Tet& t : mesh.tets)
    for (uint32_t v : t) putLE<int64_t>(raw, v);
  add(cells, "Int64", "connectivity", 0);
  raw.reserve(nt * 8);
  for (size_t i = 0; i < nt; ++i) putLE<int64_t>(raw, static_cast<int64_t>(4 * (i + 1)));
  add(cells, "Int64", "offsets", 0);
  raw.assign(nt, static_cast<char>(kVtkTetra));
  add(cells, "UInt8", "types", 0);

  const char* in5 = "          ";
  std::string x;
  x += "<?xml version=\"1.0\"?>\n";
  x += "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
       "header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\">\n";
  x += "  <UnstructuredGrid>\n";
  x += "    <Piece NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" +
       std::to_string(nt) + "\">\n";
  x += "      <PointData>\n";
  for (const ArrayEntry& a : pointData) x += arrayXml(a, in5);
  x += "      </PointData>\n";
  x += "      <CellData>\n";
  for (const ArrayEntry& a : cellData) x += arrayXml(a, in5);
  x += "      </CellData>\n";
  x += "      <Points>\n";
  x += arrayXml(points[0], in5);
  x += "      </Points>\n";
  x += "      <Cells>\n";
  for (const ArrayEntry& a : cells) x += arrayXml(a, in5);
  x += "      </Cells>\n";
  x += "    </Piece>\n";
  x += "  </UnstructuredGrid>\n";
  x += "  <AppendedData encoding=\"raw\">\n";
  x += "   _";
  x += appended;
  x += "\n  </AppendedData>\n";
  x += "</VTKFile>\n";
  return x;
}

}  // namespace tetspray::io
