// Reader for VTK XML UnstructuredGrid files (.vtu).
//
// Format references: "VTK File Formats", section "XML File Formats" (docs.vtk.org,
// vtk_file_formats/vtkxml_file_format.html) for the element structure, and the KitwarePublic wiki
// page "VTK XML Formats" for the binary layout that document leaves out:
//  * Every binary array starts with a header of `header_type` integers (UInt32 unless the VTKFile
//    element says header_type="UInt64"), in the file's byte_order.
//  * Uncompressed: header = [#bytes], followed by the data.
//  * compressor="vtkZLibDataCompressor": header = [#blocks][block size][last block size, 0 when the
//    last block is full][compressed size of each block], followed by the blocks, each a complete
//    zlib stream that inflates to the block size.
//  * format="binary": header and data inside the <DataArray> element, base64 encoded. VTK encodes
//    the compression header separately from the blocks ("...==eJx..."), and writers differ on
//    whether the uncompressed header is encoded separately; Base64Reader accepts both.
//  * format="appended": the data lives in <AppendedData>, starting after its '_' marker;
//    offset="N" counts bytes (encoding="raw") or base64 characters (encoding="base64") from there.
// Only <Points>, <Cells> (connectivity, offsets, types), <PointData> and <CellData> are read;
// connectivity holds each cell's point ids back to back and offsets[i] is where cell i ends.
// CellData arrays of an integer type and one component become region labels, Float32/Float64 ones
// of 1 or 3 components cell fields, both cut down to the cells that are tets.
#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <string_view>

#include "encoder/io/base64.h"
#include "encoder/io/byte_cursor.h"
#include "encoder/io/cell_data.h"
#include "encoder/io/mesh_io.h"
#include "encoder/io/quote.h"
#include "encoder/io/text_cursor.h"
#include "encoder/io/xml_lite.h"

namespace tetspray::io {

namespace {

constexpr uint64_t kMaxPoints = 0xFFFFFFFEull;  // tetspray's vertex limit (uint32 indices)
constexpr uint64_t kMaxCells = uint64_t{1} << 40;
// Deflate cannot expand data by more than about 1032:1 (a 258-byte match costs at least 2 bits),
// so a block claiming more is corrupt; checked before allocating the inflated block.
constexpr uint64_t kMaxInflateRatio = 1032;

// VTK cell types (vtkCellType.h) tetspray keeps, and names of common others for notes.
constexpr int64_t kVtkTetra = 10, kVtkQuadraticTetra = 24;
const char* cellTypeName(int64_t t) {
  switch (t) {
    case 1:
      return "vertex";
    case 2:
      return "poly-vertex";
    case 3:
      return "line";
    case 4:
      return "poly-line";
    case 5:
      return "triangle";
    case 6:
      return "triangle strip";
    case 7:
      return "polygon";
    case 8:
      return "pixel";
    case 9:
      return "quad";
    case 11:
      return "voxel";
    case 12:
      return "hexahedron";
    case 13:
      return "wedge";
    case 14:
      return "pyramid";
    case 21:
      return "quadratic edge";
    case 22:
      return "quadratic triangle";
    case 23:
      return "quadratic quad";
    case 25:
      return "quadratic hexahedron";
    case 42:
      return "polyhedron";
    case 71:
      return "Lagrange tetrahedron";
    default:
      return nullptr;
  }
}

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct ScalarInfo {
  const char* name;
  Scalar type;
  int size;
  bool integer;
};
constexpr ScalarInfo kScalars[] = {
    {"Int8", Scalar::Int8, 1, true},        {"UInt8", Scalar::UInt8, 1, true},
    {"Int16", Scalar::Int16, 2, true},      {"UInt16", Scalar::UInt16, 2, true},
    {"Int32", Scalar::Int32, 4, true},      {"UInt32", Scalar::UInt32, 4, true},
    {"Int64", Scalar::Int64, 8, true},      {"UInt64", Scalar::UInt64, 8, true},
    {"Float32", Scalar::Float32, 4, false}, {"Float64", Scalar::Float64, 8, false},
};
const ScalarInfo* findScalar(std::string_view name) {
  for (const ScalarInfo& s : kScalars)
    if (name == s.name) return &s;
  return nullptr;
}

bool hostBigEndian() {
  const uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

template <typename T>
T load(const char* p, bool swap) {
  unsigned char buf[sizeof(T)];
  std::memcpy(buf, p, sizeof(T));
  if (swap) std::reverse(buf, buf + sizeof(T));
  T v;
  std::memcpy(&v, buf, sizeof(T));
  return v;
}

double loadReal(const char* p, Scalar t, bool swap) {
  switch (t) {
    case Scalar::Int8:
      return load<int8_t>(p, swap);
    case Scalar::UInt8:
      return load<uint8_t>(p, swap);
    case Scalar::Int16:
      return load<int16_t>(p, swap);
    case Scalar::UInt16:
      return load<uint16_t>(p, swap);
    case Scalar::Int32:
      return load<int32_t>(p, swap);
    case Scalar::UInt32:
      return load<uint32_t>(p, swap);
    case Scalar::Int64:
      return static_cast<double>(load<int64_t>(p, swap));
    case Scalar::UInt64:
      return static_cast<double>(load<uint64_t>(p, swap));
    case Scalar::Float32:
      return load<float>(p, swap);
    case Scalar::Float64:
      return load<double>(p, swap);
  }
  return 0;
}

// Integer types only. UInt64 values beyond int64 saturate (they are out of range anyway).
int64_t loadInt(const char* p, Scalar t, bool swap) {
  switch (t) {
    case Scalar::Int8:
      return load<int8_t>(p, swap);
    case Scalar::UInt8:
      return load<uint8_t>(p, swap);
    case Scalar::Int16:
      return load<int16_t>(p, swap);
    case Scalar::UInt16:
      return load<uint16_t>(p, swap);
    case Scalar::Int32:
      return load<int32_t>(p, swap);
    case Scalar::UInt32:
      return load<uint32_t>(p, swap);
    case Scalar::Int64:
      return load<int64_t>(p, swap);
    case Scalar::UInt64: {
      uint64_t v = load<uint64_t>(p, swap);
      return v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())
                 ? std::numeric_limits<int64_t>::max()
                 : static_cast<int64_t>(v);
    }
    default:
      return 0;
  }
}

uint64_t saturatingMul(uint64_t a, uint64_t b) {
  if (a != 0 && b > std::numeric_limits<uint64_t>::max() / a)
    return std::numeric_limits<uint64_t>::max();
  return a * b;
}

bool parseUnsigned(std::string_view s, uint64_t& out) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

enum class Encoding { Ascii, Binary, Appended };

struct ArrayDesc {
  std::string name;  // the Name attribute, "" when absent
  std::string typeName;
  const ScalarInfo* scalar = nullptr;  // nullptr for types tetspray does not read (String, Bit)
  uint64_t components = 1;
  Encoding encoding = Encoding::Ascii;
  uint64_t offset = 0;                // appended only
  size_t line = 0;                    // line of the <DataArray> tag
  size_t textBegin = 0, textEnd = 0;  // character data of the element (ascii and binary)
  // Set while decoding: the file offset of value 0 when the values lie uncompressed and raw in
  // the file, so messages can give the exact byte offset of a value.
  bool rawContiguous = false;
  size_t dataFileOffset = 0;
};

struct PieceDesc {
  size_t line = 0;
  uint64_t numPoints = 0, numCells = 0;
  size_t pointsLine = 0, cellsLine = 0;
  std::optional<ArrayDesc> points, connectivity, offsets, types;
  std::vector<ArrayDesc> pointData, cellData;
};

// What a piece contributes beside its points and tets.
struct PieceData {
  std::vector<Field> fields, cellFields;
  std::vector<CellLabels> regions;
};

// Values of an integer array: raw bytes converted on access (half the memory of a copy), or
// parsed from ASCII.
class IntArray {
 public:
  IntArray() = default;
  IntArray(std::string bytes, const ScalarInfo* s, bool swap)
      : bytes_(std::move(bytes)), scalar_(s), swap_(swap), size_(bytes_.size() / s->size) {}
  explicit IntArray(std::vector<int64_t> values)
      : parsed_(std::move(values)), size_(parsed_.size()) {}
  size_t size() const { return size_; }
  int64_t operator[](size_t i) const {
    return scalar_ ? loadInt(bytes_.data() + i * scalar_->size, scalar_->type, swap_) : parsed_[i];
  }

 private:
  std::string bytes_;
  const ScalarInfo* scalar_ = nullptr;
  bool swap_ = false;
  std::vector<int64_t> parsed_;
  size_t size_ = 0;
};

// Bytes of uncompressed, unencoded appended data, with ByteCursor's "byte offset" messages.
class RawSource {
 public:
  RawSource(const std::string& name, std::string_view data, size_t base)
      : cursor_(name, data, base) {}
  void read(uint64_t n, const std::string& what, std::string& out) {
    std::string_view b = cursor_.bytes(n, what.c_str());
    out.append(b.data(), b.size());
  }
  void need(uint64_t n, const std::string& what) const { cursor_.need(n, what.c_str()); }
  uint64_t maxRemaining() const { return cursor_.remaining(); }
  size_t fileOffset() const { return cursor_.fileOffset(); }
  static constexpr bool kRaw = true;

 private:
  ByteCursor cursor_;
};

class Base64Source {
 public:
  Base64Source(const std::string& name, std::string_view text, size_t base)
      : reader_(name, text, base) {}
  void read(uint64_t n, const std::string& what, std::string& out) { reader_.read(n, what, out); }
  void need(uint64_t n, const std::string& what) const { reader_.need(n, what); }
  uint64_t maxRemaining() const { return reader_.maxRemaining(); }
  size_t fileOffset() const { return reader_.fileOffset(); }
  static constexpr bool kRaw = false;

 private:
  Base64Reader reader_;
};

// How many values an array must have: `count`, or `altCount` (the offsets array may carry a
// leading 0, as VTK's legacy 5.x format does).
struct Expected {
  uint64_t count;
  uint64_t altCount;
  std::string why;  // completes "it should hold ...", e.g. "3 x NumberOfPoints = 3 x 10 = 30"
};

class VtuReader {
 public:
  VtuReader(const std::string& name, const std::string& data, ReadResult& result,
            const ProgressFn& progress)
      : name_(name), data_(data), result_(result), progress_(progress) {}

  void run() {
    parseStructure();
    std::vector<PieceData> pieceData;
    TetMesh& mesh = result_.mesh;
    uint64_t totalPoints = 0;
    for (PieceDesc& p : pieces_) {
      totalPoints += p.numPoints;
      if (totalPoints > kMaxPoints)
        failLine(p.line, "the pieces hold " + std::to_string(totalPoints) +
                             " points in all, more than tetspray's limit of " +
                             std::to_string(kMaxPoints));
    }
    for (PieceDesc& p : pieces_) pieceData.push_back(readPiece(p, mesh));
    mergePieces(pieceData);
    finishStats();
  }

 private:
  // ---- Messages ----
  [[noreturn]] void failLine(size_t line, const std::string& message) const {
    throw MeshIoError(name_ + ":" + std::to_string(line) + ": " + message);
  }
  [[noreturn]] void failAt(size_t offset, const std::string& message) const {
    throw MeshIoError(name_ + ": byte offset " + std::to_string(offset) + ": " + message);
  }
  static std::string label(const ArrayDesc& a) {
    return "DataArray " + quoted(a.name) + " (line " + std::to_string(a.line) + ")";
  }
  // Where value `k` of `a` is, as a message prefix: the line for ASCII, the byte offset for raw
  // uncompressed data, else the line of the <DataArray> tag.
  std::string locate(const ArrayDesc& a, uint64_t k) const {
    if (a.encoding == Encoding::Ascii) {
      TextCursor tc(name_, std::string_view(data_).substr(0, a.textEnd));
      tc.seek(a.textBegin);
      for (uint64_t i = 0; i < k && !tc.atEnd(); ++i) tc.token("value");
      tc.skipSpace();
      return name_ + ":" + std::to_string(tc.line());
    }
    if (a.rawContiguous)
      return name_ + ": byte offset " + std::to_string(a.dataFileOffset + k * a.scalar->size);
    return name_ + ":" + std::to_string(a.line);
  }
  void tick(size_t fileOffset) {
    if (!progress_ || data_.empty()) return;
    if (fileOffset > lastTick_ + data_.size() / 50) {
      lastTick_ = fileOffset;
      progress_(
          std::min(0.99, static_cast<double>(fileOffset) / static_cast<double>(data_.size())));
    }
  }

  // ---- XML structure ----
  void parseVtkFile(const xml::Tag& tag) {
    vtkFileLine_ = tag.line;
    const std::string* type = tag.find("type");
    if (!type) failLine(tag.line, "<VTKFile> has no type attribute");
    if (*type == "PUnstructuredGrid")
      failLine(tag.line,
               "this is a parallel .pvtu index (type=\"PUnstructuredGrid\"); read the "
               ".vtu piece files it names instead");
    if (*type != "UnstructuredGrid")
      failLine(tag.line, "this is a VTK XML " + quoted(*type) +
                             " file; tetspray reads only type=\"UnstructuredGrid\" (.vtu)");
    if (const std::string* v = tag.find("version")) {
      if (*v != "0.1" && *v != "1.0" && *v != "2.0" && *v != "2.1" && *v != "2.2")
        result_.stats.notes.push_back("VTKFile version \"" + printable(*v) +
                                      "\" is not one tetspray knows; read as version 2.2");
    }
    if (const std::string* bo = tag.find("byte_order")) {
      if (*bo == "BigEndian")
        bigEndian_ = true;
      else if (*bo != "LittleEndian")
        failLine(tag.line, "byte_order must be LittleEndian or BigEndian, got " + quoted(*bo));
    }
    swap_ = bigEndian_ != hostBigEndian();
    if (const std::string* ht = tag.find("header_type")) {
      if (*ht == "UInt64")
        headerSize_ = 8;
      else if (*ht != "UInt32")
        failLine(tag.line, "header_type must be UInt32 or UInt64, got " + quoted(*ht));
    }
    if (const std::string* c = tag.find("compressor")) {
      compressor_ = *c;
      if (c->empty()) {
        compression_ = Compression::None;
      } else if (*c == "vtkZLibDataCompressor") {
        compression_ = Compression::Zlib;
      } else {
        // Reported when a binary array is read, so files whose arrays are all ASCII still read.
        compression_ = Compression::Unsupported;
      }
    }
  }

  ArrayDesc parseArray(const xml::Tag& tag) const {
    ArrayDesc a;
    a.line = tag.line;
    if (const std::string* n = tag.find("Name")) a.name = *n;
    const std::string* type = tag.find("type");
    if (!type)
      failLine(tag.line, "<DataArray" +
                             (a.name.empty() ? "" : " Name=\"" + printable(a.name) + "\"") +
                             "> has no type attribute");
    a.typeName = *type;
    a.scalar = findScalar(*type);
    if (const std::string* nc = tag.find("NumberOfComponents")) {
      if (!parseUnsigned(*nc, a.components) || a.components == 0 || a.components > 4096)
        failLine(tag.line,
                 "expected NumberOfComponents to be an integer from 1 to 4096, got " + quoted(*nc));
    }
    const std::string* format = tag.find("format");
    if (!format)
      failLine(tag.line, "<DataArray Name=\"" + printable(a.name) + "\"> has no format attribute");
    if (*format == "ascii") {
      a.encoding = Encoding::Ascii;
    } else if (*format == "binary") {
      a.encoding = Encoding::Binary;
    } else if (*format == "appended") {
      a.encoding = Encoding::Appended;
      const std::string* off = tag.find("offset");
      if (!off || !parseUnsigned(*off, a.offset))
        failLine(tag.line, "format=\"appended\" DataArray " + quoted(a.name) +
                               " needs an offset attribute holding a non-negative integer");
    } else {
      failLine(tag.line, "format must be ascii, binary or appended, got " + quoted(*format));
    }
    return a;
  }

  uint64_t countAttribute(const xml::Tag& tag, const char* attr) const {
    const std::string* v = tag.find(attr);
    if (!v) failLine(tag.line, std::string("<Piece> has no ") + attr + " attribute");
    uint64_t n;
    if (!parseUnsigned(*v, n))
      failLine(tag.line, std::string("expected ") + attr + " to be a non-negative integer, got " +
                             quoted(*v));
    return n;
  }

  void parseStructure() {
    xml::Scanner sc(name_, data_);
    xml::Tag tag;
    if (!sc.next(tag)) failLine(sc.line(), "no XML element found: not a VTK XML file");
    if (tag.closing || tag.name != "VTKFile")
      failLine(tag.line, "expected <VTKFile> as the root element, got <" +
                             std::string(tag.closing ? "/" : "") + printable(tag.name) + ">");
    parseVtkFile(tag);
    if (tag.selfClosing) failLine(tag.line, "<VTKFile/> is empty");
    struct Open {
      std::string name;
      size_t line;
    };
    std::vector<Open> stack{{tag.name, tag.line}};
    ArrayDesc* pending = nullptr;  // the DataArray whose character data comes next
    bool sawGrid = false;
    while (true) {
      if (!sc.next(tag))
        failLine(sc.line(), "the file ends inside <" + printable(stack.back().name) +
                                "> (opened on line " + std::to_string(stack.back().line) + ")");
      if (pending) {
        pending->textBegin = sc.textBegin();
        pending->textEnd = sc.textEnd();
        pending = nullptr;
      }
      if (tag.closing) {
        if (tag.name != stack.back().name)
          failLine(tag.line, "expected </" + printable(stack.back().name) + "> (for the <" +
                                 printable(stack.back().name) + "> on line " +
                                 std::to_string(stack.back().line) + "), got </" +
                                 printable(tag.name) + ">");
        stack.pop_back();
        if (stack.empty()) break;  // </VTKFile>
        continue;
      }
      const size_t depth = stack.size();
      const std::string& parent = stack.back().name;
      // Inside a <Piece> that was recorded: only those directly in <UnstructuredGrid> are.
      const bool inPiece =
          depth >= 3 && stack[1].name == "UnstructuredGrid" && stack[2].name == "Piece";
      if (depth == 1 && tag.name == "AppendedData") {
        parseAppended(tag);
        break;  // raw bytes follow; nothing after them is parsed as XML
      }
      if (depth == 1 && tag.name == "UnstructuredGrid") {
        sawGrid = true;
      } else if (depth == 2 && parent == "UnstructuredGrid" && tag.name == "Piece") {
        PieceDesc p;
        p.line = tag.line;
        p.numPoints = countAttribute(tag, "NumberOfPoints");
        p.numCells = countAttribute(tag, "NumberOfCells");
        if (p.numPoints > kMaxPoints)
          failLine(tag.line, "NumberOfPoints = " + std::to_string(p.numPoints) +
                                 " is more than tetspray's limit of " + std::to_string(kMaxPoints));
        if (p.numCells > kMaxCells)
          failLine(tag.line, "NumberOfCells = " + std::to_string(p.numCells) +
                                 " is implausibly large (the limit is 2^40)");
        pieces_.push_back(std::move(p));
      } else if (depth == 3 && inPiece) {
        if (tag.name == "Points") pieces_.back().pointsLine = tag.line;
        if (tag.name == "Cells") pieces_.back().cellsLine = tag.line;
      } else if (depth == 4 && inPiece && tag.name == "DataArray") {
        PieceDesc& p = pieces_.back();
        ArrayDesc a = parseArray(tag);
        ArrayDesc* stored = nullptr;
        if (parent == "Points") {
          if (p.points)
            failLine(tag.line, "<Points> has a second DataArray (the first is on line " +
                                   std::to_string(p.points->line) + ")");
          if (a.name.empty()) a.name = "Points";
          stored = &p.points.emplace(std::move(a));
        } else if (parent == "Cells") {
          std::optional<ArrayDesc>* slot = a.name == "connectivity" ? &p.connectivity
                                           : a.name == "offsets"    ? &p.offsets
                                           : a.name == "types"      ? &p.types
                                                                    : nullptr;
          if (slot) {  // others (faces, faceoffsets of polyhedra) are not needed
            if (*slot)
              failLine(tag.line, "<Cells> has a second DataArray named " + quoted(a.name) +
                                     " (the first is on line " + std::to_string((*slot)->line) +
                                     ")");
            stored = &slot->emplace(std::move(a));
          }
        } else if (parent == "PointData") {
          if (a.name.empty()) a.name = "PointData " + std::to_string(p.pointData.size());
          p.pointData.push_back(std::move(a));
          stored = &p.pointData.back();
        } else if (parent == "CellData") {
          if (a.name.empty()) a.name = "CellData " + std::to_string(p.cellData.size());
          p.cellData.push_back(std::move(a));
          stored = &p.cellData.back();
        }
        if (!tag.selfClosing) pending = stored;
      }
      if (!tag.selfClosing) stack.push_back({tag.name, tag.line});
    }
    if (!sawGrid) failLine(vtkFileLine_, "<VTKFile> has no <UnstructuredGrid> element");
    if (pieces_.empty()) failLine(vtkFileLine_, "<UnstructuredGrid> has no <Piece> element");
  }

  void parseAppended(const xml::Tag& tag) {
    hasAppended_ = true;
    const std::string* enc = tag.find("encoding");
    if (!enc || *enc == "raw") {
      appendedBase64_ = false;
    } else if (*enc == "base64") {
      appendedBase64_ = true;
    } else {
      failLine(tag.line, "AppendedData encoding must be raw or base64, got " + quoted(*enc));
    }
    if (tag.selfClosing) failLine(tag.line, "<AppendedData/> is empty");
    // "The appended data section begins with the first character after the underscore."
    size_t p = tag.end;
    while (p < data_.size() &&
           (data_[p] == ' ' || data_[p] == '\t' || data_[p] == '\r' || data_[p] == '\n'))
      ++p;
    if (p >= data_.size() || data_[p] != '_')
      failAt(p, "expected the '_' that starts the appended data after <AppendedData> (line " +
                    std::to_string(tag.line) + ")");
    appendedBegin_ = p + 1;
    // Raw data may contain any bytes, so the end is the last closing tag, or the end of the file.
    size_t close = std::string_view(data_).rfind("</AppendedData>");
    appendedEnd_ =
        (close != std::string_view::npos && close >= appendedBegin_) ? close : data_.size();
  }

  // ---- Arrays ----
  enum class Compression { None, Zlib, Unsupported };

  void noteEncoding(const ArrayDesc& a) {
    std::string e = a.encoding == Encoding::Ascii    ? "ascii"
                    : a.encoding == Encoding::Binary ? "base64"
                    : appendedBase64_                ? "appended base64"
                                                     : "appended raw";
    if (std::find(encodings_.begin(), encodings_.end(), e) == encodings_.end())
      encodings_.push_back(e);
    if (a.encoding != Encoding::Ascii) anyBinary_ = true;
  }

  uint64_t headerInt(const std::string& bytes, size_t i) const {
    return headerSize_ == 8 ? load<uint64_t>(bytes.data() + 8 * i, swap_)
                            : load<uint32_t>(bytes.data() + 4 * i, swap_);
  }

  // Reads the header and data of a binary array from `src` and returns the (inflated) bytes. Every
  // size the header claims is checked against the bytes present before anything is allocated.
  template <typename Src>
  std::string readStream(Src& src, ArrayDesc& a, const Expected& ex) {
    const uint64_t elem = static_cast<uint64_t>(a.scalar->size);
    const uint64_t want = saturatingMul(ex.count, elem), alt = saturatingMul(ex.altCount, elem);
    const std::string arr = label(a);
    auto checkTotal = [&](uint64_t total, size_t at) {
      if (total != want && total != alt)
        failAt(at, arr + " holds " + std::to_string(total) + " bytes, but it should hold " +
                       ex.why + " " + printable(a.typeName) + " values (" + std::to_string(want) +
                       " bytes)");
    };
    std::string header;
    const size_t headerAt = src.fileOffset();
    if (compression_ == Compression::None) {
      src.read(headerSize_, "the byte-count header of " + arr, header);
      const uint64_t nbytes = headerInt(header, 0);
      src.need(nbytes, "the data of " + arr + ", as its header claims");
      checkTotal(nbytes, headerAt);
      a.rawContiguous = Src::kRaw;
      a.dataFileOffset = src.fileOffset();
      std::string out;
      src.read(nbytes, "the data of " + arr, out);
      tick(src.fileOffset());
      return out;
    }
    src.read(3 * headerSize_, "the compression header of " + arr, header);
    const uint64_t nblocks = headerInt(header, 0), blockSize = headerInt(header, 1),
                   lastSize = headerInt(header, 2);
    src.need(saturatingMul(nblocks, headerSize_),
             "the " + std::to_string(nblocks) + " block sizes of " + arr);
    if (lastSize > blockSize)
      failAt(headerAt, "the compression header of " + arr + " has a last block of " +
                           std::to_string(lastSize) + " bytes, larger than its block size " +
                           std::to_string(blockSize));
    uint64_t total = 0;
    if (nblocks > 0) {
      // [#p-size] is 0 when the last block is full.
      total = saturatingMul(nblocks - 1, blockSize);
      const uint64_t last = lastSize ? lastSize : blockSize;
      total = total > std::numeric_limits<uint64_t>::max() - last
                  ? std::numeric_limits<uint64_t>::max()
                  : total + last;
    }
    checkTotal(total, headerAt);
    std::string sizes;
    src.read(nblocks * headerSize_, "the block sizes of " + arr, sizes);
    uint64_t compressedTotal = 0;
    for (uint64_t i = 0; i < nblocks; ++i) {
      // Saturating: each term is capped just above what could be present.
      compressedTotal += std::min<uint64_t>(headerInt(sizes, i), src.maxRemaining() + 1);
      compressedTotal = std::min<uint64_t>(compressedTotal, src.maxRemaining() + 1);
    }
    src.need(compressedTotal, "the compressed blocks of " + arr + ", as its header claims");
    // The output grows block by block, so no more is allocated than the blocks really inflate to.
    std::string out, block;
    for (uint64_t i = 0; i < nblocks; ++i) {
      const uint64_t csize = headerInt(sizes, i);
      const uint64_t usize = (i + 1 == nblocks && lastSize) ? lastSize : blockSize;
      const size_t at = src.fileOffset();
      const std::string what = "block " + std::to_string(i) + " of " + arr;
      if (usize > csize * kMaxInflateRatio + 64)
        failAt(at, what + " claims to inflate from " + std::to_string(csize) + " to " +
                       std::to_string(usize) + " bytes, more than zlib can");
      block.clear();
      src.read(csize, what, block);
      inflateBlock(block, usize, out, at, what);
      tick(src.fileOffset());
    }
    return out;
  }

  void inflateBlock(const std::string& in, uint64_t usize, std::string& out, size_t at,
                    const std::string& what) {
    z_stream zs{};
    if (inflateInit(&zs) != Z_OK) failAt(at, "cannot start zlib for " + what);
    const size_t start = out.size();
    out.resize(start + usize);
    size_t inPos = 0, outPos = 0;
    int r = Z_OK;
    while (true) {
      const uInt chunk = std::numeric_limits<uInt>::max();
      zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data() + inPos));
      zs.avail_in = static_cast<uInt>(std::min<size_t>(in.size() - inPos, chunk));
      zs.next_out = reinterpret_cast<Bytef*>(&out[start] + outPos);
      zs.avail_out = static_cast<uInt>(std::min<uint64_t>(usize - outPos, chunk));
      const uInt inBefore = zs.avail_in, outBefore = zs.avail_out;
      r = inflate(&zs, Z_NO_FLUSH);
      inPos += inBefore - zs.avail_in;
      outPos += outBefore - zs.avail_out;
      if (r == Z_STREAM_END) break;
      if (r == Z_OK) continue;
      std::string msg = zs.msg ? zs.msg : "";
      inflateEnd(&zs);
      if (r == Z_BUF_ERROR && outPos == usize)
        failAt(at, what + " inflates to more than the " + std::to_string(usize) +
                       " bytes its header claims");
      if (r == Z_BUF_ERROR)
        failAt(at, "zlib stream of " + what + " is cut short: " + std::to_string(in.size()) +
                       " compressed bytes inflate to only " + std::to_string(outPos) + " of " +
                       std::to_string(usize) + " bytes");
      failAt(at, "corrupt zlib stream in " + what + (msg.empty() ? "" : " (zlib: " + msg + ")"));
    }
    inflateEnd(&zs);
    // Bytes after the end of the zlib stream are ignored, as zlib's uncompress() (used by VTK)
    // ignores them.
    if (outPos != usize)
      failAt(at, what + " inflates to " + std::to_string(outPos) + " bytes, but its header says " +
                     std::to_string(usize));
  }

  std::string readBinary(ArrayDesc& a, const Expected& ex) {
    if (compression_ == Compression::Unsupported)
      failLine(vtkFileLine_, "compressor \"" + printable(compressor_) +
                                 "\" is not supported: tetspray reads vtkZLibDataCompressor or "
                                 "uncompressed binary data (needed for " +
                                 label(a) + ")");
    if (a.encoding == Encoding::Binary) {
      Base64Source src(name_, std::string_view(data_).substr(a.textBegin, a.textEnd - a.textBegin),
                       a.textBegin);
      return readStream(src, a, ex);
    }
    if (!hasAppended_)
      failLine(a.line, label(a) + " is format=\"appended\", but the file has no <AppendedData>");
    const uint64_t size = appendedEnd_ - appendedBegin_;
    if (a.offset >= size)
      failLine(a.line, label(a) + " has offset=\"" + std::to_string(a.offset) +
                           "\", past the end of the appended data (" + std::to_string(size) +
                           (appendedBase64_ ? " characters" : " bytes") + " from byte offset " +
                           std::to_string(appendedBegin_) + ")");
    std::string_view rest = std::string_view(data_).substr(appendedBegin_ + a.offset);
    rest = rest.substr(0, size - a.offset);
    if (appendedBase64_) {
      Base64Source src(name_, rest, appendedBegin_ + a.offset);
      return readStream(src, a, ex);
    }
    RawSource src(name_, rest, appendedBegin_ + a.offset);
    return readStream(src, a, ex);
  }

  // Parses the character data of an ASCII array; `parse` reads one value from the cursor.
  template <typename T, typename Parse>
  std::vector<T> readAscii(const ArrayDesc& a, const Expected& ex, Parse parse) {
    const size_t chars = a.textEnd - a.textBegin;
    const uint64_t most = (static_cast<uint64_t>(chars) + 1) / 2;  // "1 2 3": a digit and a space
    if (ex.count > most && ex.altCount > most)
      failLine(a.line, label(a) + " holds at most " + std::to_string(most) + " numbers in its " +
                           std::to_string(chars) + " characters, but it should hold " + ex.why);
    const uint64_t limit = std::max(ex.count, ex.altCount);
    TextCursor tc(name_, std::string_view(data_).substr(0, a.textEnd));
    tc.seek(a.textBegin);
    std::vector<T> values;
    values.reserve(std::min(ex.count, most));
    while (!tc.atEnd()) {
      if (values.size() == limit)
        tc.fail(label(a) + " has more values than it should hold (" + ex.why + ")");
      values.push_back(parse(tc, values.size()));
      if ((values.size() & 0xFFFF) == 0) tick(tc.offset());
    }
    if (values.size() != ex.count && values.size() != ex.altCount)
      tc.fail(label(a) + " ends after " + std::to_string(values.size()) +
              " values, but it should hold " + ex.why);
    return values;
  }

  std::vector<double> readReals(ArrayDesc& a, const Expected& ex) {
    if (!a.scalar)
      failLine(a.line, label(a) + " has type " + quoted(a.typeName) + ", not a number type");
    noteEncoding(a);
    std::vector<double> v;
    if (a.encoding == Encoding::Ascii) {
      v = readAscii<double>(a, ex, [&](TextCursor& tc, size_t i) {
        return tc.real(("value " + std::to_string(i) + " of " + label(a)).c_str());
      });
    } else {
      std::string bytes = readBinary(a, ex);
      const size_t n = bytes.size() / a.scalar->size;
      v.resize(n);
      for (size_t i = 0; i < n; ++i)
        v[i] = loadReal(bytes.data() + i * a.scalar->size, a.scalar->type, swap_);
    }
    tick(a.textEnd);
    return v;
  }

  IntArray readInts(ArrayDesc& a, const Expected& ex) {
    if (!a.scalar || !a.scalar->integer)
      failLine(a.line, label(a) + " has type " + quoted(a.typeName) + ", expected an integer type");
    noteEncoding(a);
    if (a.encoding == Encoding::Ascii) {
      return IntArray(readAscii<int64_t>(a, ex, [&](TextCursor& tc, size_t i) {
        return tc.integer(("value " + std::to_string(i) + " of " + label(a)).c_str());
      }));
    }
    return IntArray(readBinary(a, ex), a.scalar, swap_);
  }

  // ---- Pieces ----
  // Appends the piece's points and tets to `mesh`; returns its point and cell data.
  PieceData readPiece(PieceDesc& p, TetMesh& mesh) {
    const uint64_t np = p.numPoints;
    const uint64_t base = mesh.positions.size();
    PieceData data;
    std::vector<Field>& fields = data.fields;
    if (np > 0 || p.points) {
      if (!p.points)
        failLine(
            p.pointsLine ? p.pointsLine : p.line,
            "<Piece> has NumberOfPoints=\"" + std::to_string(np) + "\" but no <Points> DataArray");
      ArrayDesc& a = *p.points;
      if (a.components != 3)
        failLine(a.line, "the <Points> DataArray has NumberOfComponents=\"" +
                             std::to_string(a.components) + "\", expected 3");
      std::vector<double> xyz = readReals(
          a, {3 * np, 3 * np,
              "3 x NumberOfPoints = 3 x " + std::to_string(np) + " = " + std::to_string(3 * np)});
      mesh.positions.reserve(base + np);
      for (uint64_t i = 0; i < np; ++i)
        mesh.positions.push_back({xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]});
    }
    std::vector<uint8_t> isTet;
    readCells(p, mesh, base, isTet);
    for (ArrayDesc& a : p.pointData) {
      if (!a.scalar) {
        result_.stats.notes.push_back("point data " + quoted(a.name) + " skipped: type " +
                                      quoted(a.typeName) + " is not numeric");
        continue;
      }
      if (a.components != 1 && a.components != 3) {
        result_.stats.notes.push_back("point data " + quoted(a.name) + " skipped: it has " +
                                      std::to_string(a.components) +
                                      " components (tetspray keeps scalars and 3-vectors)");
        continue;
      }
      std::vector<double> v = readReals(
          a, {a.components * np, a.components * np,
              std::to_string(a.components) + " x NumberOfPoints = " + std::to_string(a.components) +
                  " x " + std::to_string(np) + " = " + std::to_string(a.components * np)});
      Field f;
      f.name = a.name;
      f.components = static_cast<int>(a.components);
      f.values.assign(v.begin(), v.end());
      fields.push_back(std::move(f));
    }
    for (ArrayDesc& a : p.cellData) readCellArray(p, a, isTet, data);
    return data;
  }

  // One <CellData> array: region labels, a cell field, or a note saying why it is skipped.
  void readCellArray(const PieceDesc& p, ArrayDesc& a, const std::vector<uint8_t>& isTet,
                     PieceData& data) {
    const uint64_t nc = p.numCells, comps = a.components;
    std::string why;
    if (!a.scalar)
      why = "type " + quoted(a.typeName) + " is not numeric";
    else if (a.scalar->integer && comps != 1)
      why = "an integer array of " + std::to_string(comps) + " components is not region labels";
    else if (!a.scalar->integer && comps != 1 && comps != 3)
      why =
          "it has " + std::to_string(comps) + " components (tetspray keeps scalars and 3-vectors)";
    if (!why.empty()) {
      result_.stats.notes.push_back("cell data " + quoted(a.name) + " skipped: " + why);
      return;
    }
    const Expected ex{comps * nc, comps * nc,
                      std::to_string(comps) + " x NumberOfCells = " + std::to_string(comps) +
                          " x " + std::to_string(nc) + " = " + std::to_string(comps * nc)};
    if (a.scalar->integer) {
      IntArray v = readInts(a, ex);
      std::vector<int64_t> kept;
      for (size_t c = 0; c < isTet.size(); ++c)
        if (isTet[c]) kept.push_back(v[c]);
      size_t bad = 0;
      if (!fitsLabels(kept, &bad)) {
        result_.stats.notes.push_back("cell data " + quoted(a.name) + " skipped: value " +
                                      std::to_string(kept[bad]) +
                                      " does not fit a 32-bit region label");
        return;
      }
      data.regions.push_back({a.name, std::vector<int32_t>(kept.begin(), kept.end())});
      return;
    }
    std::vector<double> v = readReals(a, ex);
    const std::vector<double> kept = keepTetRows(v, isTet, static_cast<size_t>(comps));
    data.cellFields.push_back(
        {a.name, static_cast<int>(comps), std::vector<float>(kept.begin(), kept.end())});
  }

  // Fills `isTet` with one entry per cell of the piece (left empty for an empty piece).
  void readCells(PieceDesc& p, TetMesh& mesh, uint64_t base, std::vector<uint8_t>& isTet) {
    const uint64_t np = p.numPoints, nc = p.numCells;
    const size_t where = p.cellsLine ? p.cellsLine : p.line;
    const char* const names[] = {"connectivity", "offsets", "types"};
    std::optional<ArrayDesc>* slots[] = {&p.connectivity, &p.offsets, &p.types};
    // An empty piece may leave its cell arrays out; when present they are read and checked.
    if (nc == 0 && (!p.connectivity || !p.offsets || !p.types)) return;
    for (int i = 0; i < 3; ++i)
      if (!*slots[i])
        failLine(where, std::string(p.cellsLine ? "<Cells>" : "<Piece> (which has no <Cells>)") +
                            " has no DataArray named " + quoted(names[i]) +
                            ", but NumberOfCells is " + std::to_string(nc));
    ArrayDesc &connA = *p.connectivity, &offA = *p.offsets, &typeA = *p.types;
    const std::string ncs = "NumberOfCells = " + std::to_string(nc);
    IntArray offsets = readInts(offA, {nc, nc + 1, ncs});
    IntArray types = readInts(typeA, {nc, nc, ncs});
    // VTK XML offsets give where each cell ends; a leading 0 (legacy 5.x style) is accepted.
    const size_t lead = offsets.size() == nc + 1 ? 1 : 0;
    if (lead && offsets[0] != 0)
      failLine(offA.line, label(offA) + " has NumberOfCells + 1 values but does not start with 0");
    int64_t prev = 0;
    for (size_t i = lead; i < offsets.size(); ++i) {
      int64_t o = offsets[i];
      if (o < 0)
        throw MeshIoError(locate(offA, i) + ": value " + std::to_string(i) + " of " + label(offA) +
                          " is negative (" + std::to_string(o) + ")");
      if (o < prev)
        throw MeshIoError(locate(offA, i) + ": " + label(offA) + " is not increasing: value " +
                          std::to_string(i) + " is " + std::to_string(o) + ", after " +
                          std::to_string(prev));
      prev = o;
    }
    const uint64_t connCount = static_cast<uint64_t>(prev);
    IntArray conn = readInts(connA, {connCount, connCount,
                                     std::to_string(connCount) + " (the last value of 'offsets')"});
    std::map<int64_t, uint64_t> skipped;
    uint64_t quadratic = 0;
    mesh.tets.reserve(mesh.tets.size() + nc);
    isTet.assign(nc, 0);
    for (uint64_t c = 0; c < nc; ++c) {
      const uint64_t begin = static_cast<uint64_t>(c + lead == 0 ? 0 : offsets[c + lead - 1]);
      const uint64_t end = static_cast<uint64_t>(offsets[c + lead]);
      const int64_t type = types[c];
      if (type != kVtkTetra && type != kVtkQuadraticTetra) {
        ++skipped[type];
        continue;
      }
      const uint64_t need = type == kVtkTetra ? 4 : 10;
      if (end - begin != need)
        throw MeshIoError(locate(typeA, c) + ": cell " + std::to_string(c) + " has VTK type " +
                          std::to_string(type) + " (" +
                          (type == kVtkTetra ? "tetra" : "quadratic tetra") + ") but " +
                          std::to_string(end - begin) + " points in 'connectivity', expected " +
                          std::to_string(need));
      if (type == kVtkQuadraticTetra) ++quadratic;
      // The first four points of a quadratic tet are its corners, in linear-tet order
      // (vtkQuadraticTetra).
      Tet t;
      for (int k = 0; k < 4; ++k) {
        const int64_t id = conn[begin + k];
        if (id < 0 || static_cast<uint64_t>(id) >= np)
          throw MeshIoError(locate(connA, begin + k) + ": value " + std::to_string(begin + k) +
                            " of " + label(connA) + " (cell " + std::to_string(c) + ", corner " +
                            std::to_string(k) + ") is point " + std::to_string(id) +
                            ", but NumberOfPoints is " + std::to_string(np));
        t[k] = static_cast<uint32_t>(base + static_cast<uint64_t>(id));
      }
      mesh.tets.push_back(t);
      isTet[c] = 1;
    }
    if (quadratic)
      result_.stats.notes.push_back(
          std::to_string(quadratic) +
          " quadratic tets (VTK type 24) read as linear tets on their corner points; their "
          "mid-edge points are dropped as unreferenced");
    for (const auto& [type, count] : skipped) {
      result_.stats.skippedElements += count;
      const char* tn = cellTypeName(type);
      result_.stats.notes.push_back("skipped " + std::to_string(count) + " cells of VTK type " +
                                    std::to_string(type) +
                                    (tn ? std::string(" (") + tn + ")" : ""));
    }
  }

  // Keeps the point data, cell fields and region labels that every piece has (same name, and
  // same component count for fields), concatenated in piece order.
  void mergePieces(std::vector<PieceData>& pieces) {
    std::vector<std::vector<Field>> fields, cellFields;
    std::vector<std::vector<CellLabels>> regions;
    for (PieceData& d : pieces) {
      fields.push_back(std::move(d.fields));
      cellFields.push_back(std::move(d.cellFields));
      regions.push_back(std::move(d.regions));
    }
    auto sameField = [](const Field& a, const Field& b) {
      return a.name == b.name && a.components == b.components;
    };
    auto appendField = [](Field& to, Field& from) {
      to.values.insert(to.values.end(), from.values.begin(), from.values.end());
    };
    auto sameLabels = [](const CellLabels& a, const CellLabels& b) { return a.name == b.name; };
    auto appendLabels = [](CellLabels& to, CellLabels& from) {
      to.labels.insert(to.labels.end(), from.labels.begin(), from.labels.end());
    };
    mergeAcross(fields, result_.mesh.fields, "point data", sameField, appendField);
    // Cell data go through the helpers that keep the first of two arrays of the same name.
    std::vector<Field> keptFields;
    std::vector<CellLabels> keptRegions;
    mergeAcross(cellFields, keptFields, "cell data", sameField, appendField);
    mergeAcross(regions, keptRegions, "cell data", sameLabels, appendLabels);
    for (Field& f : keptFields)
      addCellField(result_, std::move(f.name), f.components, std::move(f.values));
    for (CellLabels& r : keptRegions) addRegions(result_, std::move(r.name), std::move(r.labels));
    if (pieces_.size() > 1)
      result_.stats.notes.push_back(std::to_string(pieces_.size()) +
                                    " pieces joined into one mesh");
  }

  // Moves into `out` each item of the first piece that every other piece has too (`same`),
  // joined by `append`; the others are named in a note each.
  template <typename T, typename Same, typename Append>
  void mergeAcross(std::vector<std::vector<T>>& per, std::vector<T>& out, const std::string& kind,
                   Same same, Append append) {
    if (per.empty()) return;
    std::vector<std::vector<uint8_t>> used(per.size());
    for (size_t p = 0; p < per.size(); ++p) used[p].assign(per[p].size(), 0);
    std::vector<std::string> noted;
    auto skip = [&](const std::string& name) {
      if (std::find(noted.begin(), noted.end(), name) != noted.end()) return;
      noted.push_back(name);
      result_.stats.notes.push_back(kind + " " + quoted(name) + " skipped: not every piece has it");
    };
    for (T& item : per[0]) {
      std::vector<size_t> match(per.size(), 0);
      bool everywhere = true;
      for (size_t p = 1; p < per.size() && everywhere; ++p) {
        match[p] = per[p].size();
        for (size_t j = 0; j < per[p].size() && match[p] == per[p].size(); ++j)
          if (!used[p][j] && same(per[p][j], item)) match[p] = j;
        everywhere = match[p] < per[p].size();
      }
      if (!everywhere) {
        skip(item.name);
        continue;
      }
      for (size_t p = 1; p < per.size(); ++p) {
        append(item, per[p][match[p]]);
        used[p][match[p]] = 1;
      }
      out.push_back(std::move(item));
    }
    for (size_t p = 1; p < per.size(); ++p)
      for (size_t j = 0; j < per[p].size(); ++j)
        if (!used[p][j]) skip(per[p][j].name);
  }

  void finishStats() {
    std::string f = "vtu";
    for (size_t i = 0; i < encodings_.size(); ++i) f += (i ? "+" : " ") + encodings_[i];
    if (encodings_.empty()) f += " (empty)";
    if (anyBinary_) {
      if (compression_ == Compression::Zlib) f += " zlib";
      f += headerSize_ == 8 ? " uint64" : " uint32";
      if (bigEndian_) f += " big-endian";
    }
    result_.stats.format = f;
  }

  const std::string& name_;
  const std::string& data_;
  ReadResult& result_;
  const ProgressFn& progress_;
  size_t lastTick_ = 0;

  size_t vtkFileLine_ = 1;
  bool bigEndian_ = false, swap_ = false;
  uint64_t headerSize_ = 4;
  Compression compression_ = Compression::None;
  std::string compressor_;
  std::vector<PieceDesc> pieces_;
  bool hasAppended_ = false, appendedBase64_ = false;
  size_t appendedBegin_ = 0, appendedEnd_ = 0;
  std::vector<std::string> encodings_;
  bool anyBinary_ = false;
};

}  // namespace

void readVtu(const std::string& name, const std::string& data, ReadResult& result,
             const ProgressFn& progress) {
  VtuReader(name, data, result, progress).run();
}

}  // namespace tetspray::io
