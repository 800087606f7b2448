// VTK legacy (.vtk) reader: DATASET UNSTRUCTURED_GRID, ASCII or BINARY, file versions 2.0 to 5.1.
//
// The layout follows the VTK file-formats document ("Simple Legacy Formats"): a version line, a
// title line, ASCII or BINARY, "DATASET <type>", then keyword sections (POINTS, CELLS,
// CELL_TYPES, POINT_DATA, CELL_DATA). Keywords are case-insensitive. Binary data are big-endian
// and start right after the newline that ends the keyword line. Three details the document does
// not spell out come from what VTK's own legacy writer emits and its reader accepts:
//  - from file version 5.0 on, CELLS is "CELLS <offset count> <connectivity size>" followed by an
//    "OFFSETS <type>" array (cell count + 1 values) and a "CONNECTIVITY <type>" array;
//  - an array may be followed by a METADATA block that ends at an empty line (VTK's "Legacy
//    Reader/Writer Information Format");
//  - array names are percent-encoded ("%20" for a space).
// Binary data cannot be searched for keywords, so every section, including the ones tetspray
// skips (tensors, lookup tables, dataset-level FIELD data), is parsed to its end.
//
// CELL_DATA: integer SCALARS (and FIELD arrays) of one component become region labels, real ones
// of 1 or 3 components cell fields, as do VECTORS and NORMALS; each named by its array. They are
// read per cell of the file and cut down to the tets at the end (CELL_DATA may come before
// CELL_TYPES says which cells are tets).
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "encoder/io/byte_cursor.h"
#include "encoder/io/cell_data.h"
#include "encoder/io/mesh_io.h"
#include "encoder/io/quote.h"
#include "encoder/io/text_cursor.h"

namespace tetspray::io {

namespace {

enum class Kind { Signed, Unsigned, Real };

struct DataType {
  const char* name;
  int size;  // bytes per value in BINARY files
  Kind kind;
};

// The document's dataType list plus the fixed-width names VTK's writer uses. "long" and
// "unsigned_long" are written with the writing machine's sizeof(long); 8 is what the LP64 systems
// (Linux, macOS) that write nearly all such files use. VTK writes "vtkIdType" arrays as 32-bit
// ints. "bit" and the string types are recognised only to be rejected with a clear message.
constexpr DataType kTypes[] = {
    {"unsigned_char", 1, Kind::Unsigned},
    {"char", 1, Kind::Signed},
    {"unsigned_short", 2, Kind::Unsigned},
    {"short", 2, Kind::Signed},
    {"unsigned_int", 4, Kind::Unsigned},
    {"int", 4, Kind::Signed},
    {"unsigned_long", 8, Kind::Unsigned},
    {"long", 8, Kind::Signed},
    {"float", 4, Kind::Real},
    {"double", 8, Kind::Real},
    {"vtktypeint64", 8, Kind::Signed},
    {"vtktypeuint64", 8, Kind::Unsigned},
    {"vtktypeint32", 4, Kind::Signed},
    {"vtktypeuint32", 4, Kind::Unsigned},
    {"vtkidtype", 4, Kind::Signed},
};
// Cell lists and cell types before version 5 are always "int" (the document: "Cell types and
// indices are of type int").
constexpr DataType kInt32 = {"int", 4, Kind::Signed};
// Lookup tables and color scalars: unsigned chars in BINARY files, floats in (0, 1) in ASCII ones.
constexpr DataType kUChar = {"unsigned_char", 1, Kind::Unsigned};
constexpr DataType kFloat = {"float", 4, Kind::Real};

constexpr int64_t kVtkTetra = 10;
constexpr int64_t kVtkQuadraticTetra = 24;

// Names from vtkCellType.h, for the notes about skipped cells.
std::string cellTypeName(int64_t type) {
  static const std::map<int64_t, const char*> kNames = {
      {0, "VTK_EMPTY_CELL"},
      {1, "VTK_VERTEX"},
      {2, "VTK_POLY_VERTEX"},
      {3, "VTK_LINE"},
      {4, "VTK_POLY_LINE"},
      {5, "VTK_TRIANGLE"},
      {6, "VTK_TRIANGLE_STRIP"},
      {7, "VTK_POLYGON"},
      {8, "VTK_PIXEL"},
      {9, "VTK_QUAD"},
      {10, "VTK_TETRA"},
      {11, "VTK_VOXEL"},
      {12, "VTK_HEXAHEDRON"},
      {13, "VTK_WEDGE"},
      {14, "VTK_PYRAMID"},
      {15, "VTK_PENTAGONAL_PRISM"},
      {16, "VTK_HEXAGONAL_PRISM"},
      {21, "VTK_QUADRATIC_EDGE"},
      {22, "VTK_QUADRATIC_TRIANGLE"},
      {23, "VTK_QUADRATIC_QUAD"},
      {24, "VTK_QUADRATIC_TETRA"},
      {25, "VTK_QUADRATIC_HEXAHEDRON"},
      {26, "VTK_QUADRATIC_WEDGE"},
      {27, "VTK_QUADRATIC_PYRAMID"},
      {28, "VTK_BIQUADRATIC_QUAD"},
      {29, "VTK_TRIQUADRATIC_HEXAHEDRON"},
      {30, "VTK_QUADRATIC_LINEAR_QUAD"},
      {31, "VTK_QUADRATIC_LINEAR_WEDGE"},
      {32, "VTK_BIQUADRATIC_QUADRATIC_WEDGE"},
      {33, "VTK_BIQUADRATIC_QUADRATIC_HEXAHEDRON"},
      {34, "VTK_BIQUADRATIC_TRIANGLE"},
      {35, "VTK_CUBIC_LINE"},
      {36, "VTK_QUADRATIC_POLYGON"},
      {37, "VTK_TRIQUADRATIC_PYRAMID"},
      {42, "VTK_POLYHEDRON"},
      {68, "VTK_LAGRANGE_CURVE"},
      {69, "VTK_LAGRANGE_TRIANGLE"},
      {70, "VTK_LAGRANGE_QUADRILATERAL"},
      {71, "VTK_LAGRANGE_TETRAHEDRON"},
      {72, "VTK_LAGRANGE_HEXAHEDRON"},
      {73, "VTK_LAGRANGE_WEDGE"},
      {74, "VTK_LAGRANGE_PYRAMID"},
      {75, "VTK_BEZIER_CURVE"},
      {76, "VTK_BEZIER_TRIANGLE"},
      {77, "VTK_BEZIER_QUADRILATERAL"},
      {78, "VTK_BEZIER_TETRAHEDRON"},
      {79, "VTK_BEZIER_HEXAHEDRON"},
      {80, "VTK_BEZIER_WEDGE"},
      {81, "VTK_BEZIER_PYRAMID"},
  };
  auto it = kNames.find(type);
  return it != kNames.end() ? it->second : "cell type " + std::to_string(type);
}

std::string plural(uint64_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

// a * b, or UINT64_MAX when that overflows (which no remaining-bytes check can then pass).
uint64_t mulSat(uint64_t a, uint64_t b) {
  if (a != 0 && b > std::numeric_limits<uint64_t>::max() / a)
    return std::numeric_limits<uint64_t>::max();
  return a * b;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// VTK's writer percent-encodes names so they hold no whitespace ("heat%20flux"); decode them.
// A '%' not followed by two hex digits is kept as is.
std::string percentDecode(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      int hi = hexDigit(s[i + 1]), lo = hexDigit(s[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
        continue;
      }
    }
    out += s[i];
  }
  return out;
}

bool isBlank(std::string_view s) {
  for (char c : s)
    if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') return false;
  return true;
}

// A cell as far as tetspray needs it: its point count and its first four point ids (the corners
// of a linear or quadratic tet).
struct CellInfo {
  uint64_t points = 0;
  Tet first{};
};

// A CELL_DATA array, one value (labels) or `components` values (fields) per cell of the file.
struct CellArray {
  std::string name;
  std::string what;  // for notes, e.g. "CELL_DATA SCALARS 'mat_id'"
  bool labels = false;
  int components = 1;
  std::vector<int64_t> ints;  // labels
  std::vector<float> reals;   // fields
};

class VtkLegacyReader {
 public:
  VtkLegacyReader(const std::string& name, const std::string& data, ReadResult& result,
                  const ProgressFn& progress)
      : name_(name), data_(data), tc_(name, data), result_(result), progress_(progress) {}

  void read() {
    readHeader();
    while (tc_.skipSpace()) {
      std::string_view kw = word("a section keyword");
      if (equalsIgnoreCase(kw, "POINTS")) {
        readPoints();
      } else if (equalsIgnoreCase(kw, "CELLS")) {
        if (major_ >= 5)
          readCellsOffsets();
        else
          readCellsLegacy();
      } else if (equalsIgnoreCase(kw, "CELL_TYPES")) {
        readCellTypes();
      } else if (equalsIgnoreCase(kw, "POINT_DATA")) {
        readAttributes(true);
      } else if (equalsIgnoreCase(kw, "CELL_DATA")) {
        readAttributes(false);
      } else if (equalsIgnoreCase(kw, "FIELD")) {
        // Field data of the dataset as a whole (VTK writes e.g. TIME here), not per vertex.
        std::string fieldName = readFieldData(false, 0, "dataset FIELD");
        note("dataset-level FIELD data " + quoted(fieldName) + " skipped");
      } else if (equalsIgnoreCase(kw, "METADATA")) {
        skipMetadata();
      } else {
        fail("unexpected keyword " + quoted(kw) +
             " (expected POINTS, CELLS, CELL_TYPES, POINT_DATA, CELL_DATA, FIELD or METADATA)");
      }
    }
    if (!havePoints_) failAtEnd("the file has no POINTS section");
    if (haveCells_ && !haveCellTypes_) failAtEnd("the file has CELLS but no CELL_TYPES section");
    keepCellArrays();
    result_.stats.format = "vtk legacy " + version_ + (binary_ ? " binary" : " ascii");
  }

 private:
  // ---- Errors and positions --------------------------------------------------------------------

  // Errors point at the last thing read: a line in ASCII files; a byte offset in BINARY ones,
  // where line numbers would count newline bytes inside the binary data.
  void mark() {
    markLine_ = tc_.line();
    markOffset_ = tc_.offset();
  }
  std::string where() const {
    if (binary_) return name_ + ": byte offset " + std::to_string(markOffset_) + ": ";
    return name_ + ":" + std::to_string(markLine_) + ": ";
  }
  [[noreturn]] void fail(const std::string& message) const { throw MeshIoError(where() + message); }
  [[noreturn]] void failAtEnd(const std::string& message) const {
    throw MeshIoError(name_ + ": " + message);
  }
  void note(const std::string& text) { result_.stats.notes.push_back(text); }

  void reportProgress() {
    if (!progress_ || data_.empty()) return;
    size_t at = bc_ ? bc_->fileOffset() : tc_.offset();
    if (at < nextProgress_) return;
    progress_(static_cast<double>(at) / static_cast<double>(data_.size()));
    nextProgress_ = at + data_.size() / 50 + 1;
  }

  // ---- Keyword-level tokens --------------------------------------------------------------------

  std::string_view word(const char* what) {
    if (!tc_.skipSpace()) {
      mark();
      fail(std::string("expected ") + what + ", got end of file");
    }
    mark();
    return tc_.token(what);
  }

  void expectWord(const char* keyword) {
    std::string_view w = word(keyword);
    if (!equalsIgnoreCase(w, keyword))
      fail(std::string("expected '") + keyword + "', got " + quoted(w));
  }

  uint64_t count(const char* what) {
    std::string_view w = word(what);
    int64_t v;
    if (!parseInt64(w, v) || v < 0)
      fail(std::string("expected ") + what + " (a non-negative integer), got " + quoted(w));
    return static_cast<uint64_t>(v);
  }

  const DataType& dataType(const char* what) {
    std::string_view w = word(what);
    for (const DataType& t : kTypes)
      if (equalsIgnoreCase(w, t.name)) return t;
    if (equalsIgnoreCase(w, "bit"))
      fail("data type 'bit' is not supported (tetspray reads numeric arrays only)");
    if (equalsIgnoreCase(w, "string") || equalsIgnoreCase(w, "utf8_string") ||
        equalsIgnoreCase(w, "variant"))
      fail("data type " + quoted(w) + " is not supported (tetspray reads numeric arrays only)");
    fail(std::string("expected ") + what +
         " (unsigned_char, char, unsigned_short, short, unsigned_int, int, unsigned_long, long, "
         "float, double, vtktypeint64 or vtktypeuint64), got " +
         quoted(w));
  }

  const DataType& integerType(const char* what) {
    const DataType& t = dataType(what);
    if (t.kind == Kind::Real)
      fail(std::string(what) + " must be an integer type, got " + quoted(t.name));
    return t;
  }

  // ---- Array values ----------------------------------------------------------------------------
  // beginValues() checks that the rest of the file can hold `n` values before anything is
  // allocated for them, then nextReal()/nextInteger() read them one by one and endValues()
  // moves the text cursor past them.

  void beginValues(uint64_t n, const DataType& type, const std::string& section) {
    section_ = section;
    type_ = &type;
    left_ = n;
    if (binary_) {
      // "Binary data must be placed into the file immediately after the newline character from
      // the previous ASCII keyword and parameter sequence."
      std::string_view rest = tc_.restOfLine();
      if (!isBlank(rest)) fail("unexpected " + quoted(rest) + " before the binary " + section);
      size_t start = tc_.offset();
      bc_.emplace(name_, std::string_view(data_).substr(start), start, true);
      uint64_t bytes = mulSat(n, static_cast<uint64_t>(type.size));
      std::string what = std::to_string(n) + " " + type.name + " values of " + section;
      bc_->need(bytes, what.c_str());
    } else {
      // In ASCII every value takes at least one character and one separator.
      uint64_t remaining = tc_.size() - tc_.offset();
      if (n > (remaining + 1) / 2)
        fail(section + ": " + std::to_string(n) + " values declared, but the " +
             std::to_string(remaining) + " bytes left in the file cannot hold them");
    }
    valueWhat_ = "a value of " + section;
  }

  double nextReal() {
    if ((left_-- & 0xFFF) == 0) reportProgress();
    if (!binary_) {
      tc_.skipSpace();
      mark();
      return tc_.real(valueWhat_.c_str());
    }
    markOffset_ = bc_->fileOffset();
    const char* w = valueWhat_.c_str();
    switch (type_->kind) {
      case Kind::Real:
        return type_->size == 4 ? static_cast<double>(bc_->read<float>(w)) : bc_->read<double>(w);
      case Kind::Signed:
        return static_cast<double>(readSigned());
      case Kind::Unsigned:
        return static_cast<double>(readUnsigned());
    }
    return 0.0;
  }

  // For integer arrays (checked by integerType() or fixed by the format).
  int64_t nextInteger() {
    if ((left_-- & 0xFFF) == 0) reportProgress();
    if (!binary_) {
      tc_.skipSpace();
      mark();
      return tc_.integer(valueWhat_.c_str());
    }
    markOffset_ = bc_->fileOffset();
    if (type_->kind == Kind::Signed) return readSigned();
    uint64_t v = readUnsigned();
    return v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())
               ? std::numeric_limits<int64_t>::max()
               : static_cast<int64_t>(v);
  }

  int64_t readSigned() {
    const char* w = valueWhat_.c_str();
    switch (type_->size) {
      case 1:
        return bc_->read<int8_t>(w);
      case 2:
        return bc_->read<int16_t>(w);
      case 4:
        return bc_->read<int32_t>(w);
      default:
        return bc_->read<int64_t>(w);
    }
  }
  uint64_t readUnsigned() {
    const char* w = valueWhat_.c_str();
    switch (type_->size) {
      case 1:
        return bc_->read<uint8_t>(w);
      case 2:
        return bc_->read<uint16_t>(w);
      case 4:
        return bc_->read<uint32_t>(w);
      default:
        return bc_->read<uint64_t>(w);
    }
  }

  // Consumes the values not read yet; ASCII ones are still checked to be numbers.
  void skipValues() {
    if (binary_) {
      bc_->bytes(left_ * static_cast<uint64_t>(type_->size), section_.c_str());
      left_ = 0;
    } else {
      while (left_ > 0) nextReal();
    }
  }

  void endValues() {
    if (bc_) {
      tc_.seek(bc_->fileOffset());
      bc_.reset();
    }
    reportProgress();
  }

  void skipArray(uint64_t n, const DataType& type, const std::string& section) {
    beginValues(n, type, section);
    skipValues();
    endValues();
  }

  // Reads `tuples` x `components` values into a new per-vertex field.
  void readPointField(const std::string& fieldName, int components, uint64_t tuples,
                      const DataType& type, const std::string& section) {
    uint64_t n = mulSat(tuples, static_cast<uint64_t>(components));
    beginValues(n, type, section);
    Field f;
    f.name = fieldName;
    f.components = components;
    f.values.resize(n);
    for (uint64_t i = 0; i < n; ++i) f.values[i] = static_cast<float>(nextReal());
    endValues();
    if (result_.mesh.findField(f.name) >= 0) {
      note("point data " + quoted(f.name) + " appears more than once; only the first is kept");
      return;
    }
    result_.mesh.fields.push_back(std::move(f));
  }

  // Which CELL_DATA SCALARS and FIELD arrays are kept: integer ones of one component as labels,
  // real ones of 1 or 3 components as fields (VECTORS and NORMALS are always kept as fields).
  static bool keepsCellArray(const DataType& type, uint64_t comps) {
    if (type.kind != Kind::Real) return comps == 1;
    return comps == 1 || comps == 3;
  }

  // Reads `tuples` x `components` values of a CELL_DATA array, kept per cell until the tets are
  // known (keepCellArrays()).
  void readCellArray(const std::string& arrayName, int components, uint64_t tuples,
                     const DataType& type, const std::string& what, bool vectors) {
    CellArray a;
    a.name = arrayName;
    a.what = what;
    a.labels = !vectors && type.kind != Kind::Real;
    a.components = components;
    const uint64_t n = mulSat(tuples, static_cast<uint64_t>(components));
    beginValues(n, type, what);
    if (a.labels) {
      a.ints.resize(n);
      for (uint64_t i = 0; i < n; ++i) a.ints[i] = nextInteger();
    } else {
      a.reals.resize(n);
      for (uint64_t i = 0; i < n; ++i) a.reals[i] = static_cast<float>(nextReal());
    }
    endValues();
    cellArrays_.push_back(std::move(a));
  }

  // Cuts the CELL_DATA arrays down to the tets and adds them to the mesh.
  void keepCellArrays() {
    if (cellArrays_.empty()) return;
    if (!haveCellTypes_) failAtEnd("the file has CELL_DATA but no CELLS and CELL_TYPES sections");
    if (cellDataCount_ != cellCount_)
      failAtEnd("CELL_DATA declares " + std::to_string(cellDataCount_) +
                " values, but CELLS declares " + plural(cellCount_, "cell"));
    for (CellArray& a : cellArrays_) {
      if (a.labels)
        addRegionsFromCells(result_, a.name, a.ints, isTet_, a.what);
      else
        addCellField(result_, a.name, a.components,
                     keepTetRows(a.reals, isTet_, static_cast<size_t>(a.components)));
    }
    cellArrays_.clear();
  }

  // A METADATA block follows an array and ends at an empty line ("VTK Legacy Reader/Writer
  // Information Format"); tetspray has no use for component names or information keys.
  void skipMetadata() {
    tc_.restOfLine();  // the rest of the METADATA line
    while (tc_.offset() < tc_.size()) {
      if (isBlank(tc_.restOfLine())) break;
    }
  }
  void skipOptionalMetadata() {
    if (equalsIgnoreCase(tc_.peek(), "METADATA")) {
      word("METADATA");
      skipMetadata();
    }
  }

  // ---- Sections --------------------------------------------------------------------------------

  void readHeader() {
    mark();
    std::string_view first = tc_.restOfLine();
    // "# vtk DataFile Version x.x"
    size_t p = 0;
    auto skipBlanks = [&] {
      while (p < first.size() && (first[p] == ' ' || first[p] == '\t')) ++p;
    };
    const std::string_view magic = "vtk DataFile Version";
    bool ok = !first.empty() && first[0] == '#';
    if (ok) {
      p = 1;
      skipBlanks();
      ok = first.size() >= p + magic.size() &&
           equalsIgnoreCase(first.substr(p, magic.size()), magic);
    }
    if (!ok)
      fail("not a VTK legacy file: the first line must be '# vtk DataFile Version X.Y', got " +
           quoted(first));
    p += magic.size();
    skipBlanks();
    size_t end = p;
    while (end < first.size() && first[end] != ' ' && first[end] != '\t') ++end;
    std::string_view ver = first.substr(p, end - p);
    size_t dot = ver.find('.');
    int64_t major = -1, minor = -1;
    if (dot == std::string_view::npos || !parseInt64(ver.substr(0, dot), major) ||
        !parseInt64(ver.substr(dot + 1), minor) || major < 0 || minor < 0)
      fail("cannot read the VTK legacy file version " + quoted(ver) + " (expected X.Y)");
    // 2.0 (the oldest with today's attribute layout) up to 5.1 (what VTK 9 writes).
    bool supported = major >= 2 && (major < 5 || (major == 5 && minor <= 1));
    if (!supported)
      fail("VTK legacy file version " + std::string(ver) +
           " is not supported (tetspray reads versions 2.0 to 5.1)");
    major_ = static_cast<int>(major);
    version_ = std::to_string(major) + "." + std::to_string(minor);

    tc_.restOfLine();  // the title ("header" in the document), up to 256 characters

    std::string_view fmt = word("ASCII or BINARY");
    if (equalsIgnoreCase(fmt, "BINARY"))
      binary_ = true;
    else if (!equalsIgnoreCase(fmt, "ASCII"))
      fail("expected ASCII or BINARY, got " + quoted(fmt));

    std::string_view ds = word("DATASET");
    if (!equalsIgnoreCase(ds, "DATASET"))
      fail("expected 'DATASET UNSTRUCTURED_GRID', got " + quoted(ds));
    std::string_view type = word("a dataset type");
    if (!equalsIgnoreCase(type, "UNSTRUCTURED_GRID"))
      fail("dataset type " + quoted(type) +
           " is not supported: tetspray reads tetrahedra from DATASET UNSTRUCTURED_GRID only");
  }

  void readPoints() {
    if (havePoints_) fail("a second POINTS section");
    uint64_t n = count("the number of points");
    if (n > 0xFFFFFFFEull) fail("POINTS " + std::to_string(n) + ": too many points");
    const DataType& type = dataType("the POINTS data type");
    beginValues(mulSat(n, 3), type, "POINTS");
    std::vector<Vec3>& pos = result_.mesh.positions;
    pos.resize(n);
    for (uint64_t i = 0; i < n; ++i)
      for (int k = 0; k < 3; ++k) pos[i][k] = nextReal();
    endValues();
    havePoints_ = true;
    pointCount_ = n;
  }

  void checkPointId(uint64_t cell, int64_t id) {
    if (id < 0)
      fail("cell " + std::to_string(cell) + " names point " + std::to_string(id) +
           ", which is negative");
    if (havePoints_ && static_cast<uint64_t>(id) >= pointCount_)
      fail("cell " + std::to_string(cell) + " names point " + std::to_string(id) +
           ", but there are only " + std::to_string(pointCount_) + " points (ids are 0-based)");
  }

  // Versions before 5: "CELLS n size" and n rows "numPoints i0 i1 ...".
  void readCellsLegacy() {
    if (haveCells_) fail("a second CELLS section");
    uint64_t n = count("the number of cells");
    uint64_t size = count("the size of the cell list");
    if (size < n)
      fail("CELLS " + std::to_string(n) + " " + std::to_string(size) +
           ": the list size cannot be smaller than the cell count");
    beginValues(size, kInt32, "CELLS");
    cells_.resize(n);  // n <= size, which beginValues() checked against the file size
    uint64_t used = 0;
    for (uint64_t c = 0; c < n; ++c) {
      int64_t np = nextInteger();
      ++used;
      if (np < 0 || static_cast<uint64_t>(np) > size - used)
        fail("cell " + std::to_string(c) + " declares " + std::to_string(np) +
             " points, more than the " + std::to_string(size - used) +
             " values left of the declared list size " + std::to_string(size));
      cells_[c].points = static_cast<uint64_t>(np);
      for (int64_t k = 0; k < np; ++k) {
        int64_t id = nextInteger();
        checkPointId(c, id);
        if (k < 4) cells_[c].first[k] = static_cast<uint32_t>(id);
      }
      used += static_cast<uint64_t>(np);
    }
    if (used != size)
      fail("CELLS declares a list size of " + std::to_string(size) + ", but its " +
           plural(n, "cell") + " hold " + std::to_string(used) + " values");
    endValues();
    haveCells_ = true;
    cellCount_ = cells_.size();
  }

  // Versions 5.x: "CELLS offsetCount connectivitySize", then OFFSETS and CONNECTIVITY arrays.
  void readCellsOffsets() {
    if (haveCells_) fail("a second CELLS section");
    uint64_t nOffsets = count("the number of offsets");
    uint64_t nConn = count("the connectivity size");
    expectWord("OFFSETS");
    const DataType& offType = integerType("the OFFSETS data type");
    beginValues(nOffsets, offType, "OFFSETS");
    std::vector<uint64_t> offsets(nOffsets);
    for (uint64_t i = 0; i < nOffsets; ++i) {
      int64_t v = nextInteger();
      if (i == 0 && v != 0) fail("the first offset must be 0, got " + std::to_string(v));
      if (i > 0 && (v < 0 || static_cast<uint64_t>(v) < offsets[i - 1]))
        fail("offset " + std::to_string(i) + " is " + std::to_string(v) +
             ", less than the offset before it (" + std::to_string(offsets[i - 1]) + ")");
      if (v > 0 && static_cast<uint64_t>(v) > nConn)
        fail("offset " + std::to_string(i) + " is " + std::to_string(v) +
             ", past the connectivity size " + std::to_string(nConn));
      offsets[i] = static_cast<uint64_t>(v);
    }
    if (nOffsets > 0 && offsets.back() != nConn)
      fail("the last offset is " + std::to_string(offsets.back()) +
           ", but the connectivity size is " + std::to_string(nConn));
    if (nOffsets == 0 && nConn != 0)
      fail("CELLS declares no offsets but a connectivity size of " + std::to_string(nConn));
    endValues();
    skipOptionalMetadata();

    expectWord("CONNECTIVITY");
    const DataType& connType = integerType("the CONNECTIVITY data type");
    beginValues(nConn, connType, "CONNECTIVITY");
    uint64_t n = nOffsets > 0 ? nOffsets - 1 : 0;
    cells_.resize(n);
    uint64_t c = 0;
    for (uint64_t k = 0; k < nConn; ++k) {
      while (k >= offsets[c + 1]) ++c;  // terminates: offsets.back() == nConn > k
      int64_t id = nextInteger();
      checkPointId(c, id);
      uint64_t slot = k - offsets[c];
      if (slot < 4) cells_[c].first[slot] = static_cast<uint32_t>(id);
    }
    for (uint64_t i = 0; i < n; ++i) cells_[i].points = offsets[i + 1] - offsets[i];
    endValues();
    haveCells_ = true;
    cellCount_ = cells_.size();
  }

  void readCellTypes() {
    if (haveCellTypes_) fail("a second CELL_TYPES section");
    uint64_t n = count("the number of cell types");
    if (!haveCells_) fail("CELL_TYPES comes before CELLS");
    if (n != cells_.size())
      fail("CELL_TYPES declares " + plural(n, "cell") + ", but CELLS declares " +
           std::to_string(cells_.size()));
    beginValues(n, kInt32, "CELL_TYPES");
    std::map<int64_t, uint64_t> skipped;
    uint64_t quadratic = 0;
    std::vector<Tet>& tets = result_.mesh.tets;
    isTet_.assign(n, 0);
    for (uint64_t c = 0; c < n; ++c) {
      int64_t type = nextInteger();
      const CellInfo& cell = cells_[c];
      if (type == kVtkTetra || type == kVtkQuadraticTetra) {
        isTet_[c] = 1;
        uint64_t expected = type == kVtkTetra ? 4 : 10;
        if (cell.points != expected)
          fail("cell " + std::to_string(c) + " is a " + cellTypeName(type) + " with " +
               plural(cell.points, "point") + ", expected " + std::to_string(expected));
        tets.push_back(cell.first);  // a quadratic tet's first 4 points are its corners
        if (type == kVtkQuadraticTetra) ++quadratic;
      } else {
        ++skipped[type];
      }
    }
    endValues();
    haveCellTypes_ = true;
    cells_.clear();
    cells_.shrink_to_fit();
    if (quadratic > 0)
      note("read " + plural(quadratic, "VTK_QUADRATIC_TETRA cell") +
           " as linear tets (corner points only)");
    for (const auto& [type, num] : skipped) {
      result_.stats.skippedElements += num;
      note("skipped " + plural(num, (cellTypeName(type) + " cell").c_str()) + " (type " +
           std::to_string(type) + ")");
    }
  }

  // POINT_DATA (kept as fields where they have 1 or 3 components) or CELL_DATA (see the top).
  void readAttributes(bool pointData) {
    const char* section = pointData ? "POINT_DATA" : "CELL_DATA";
    uint64_t n =
        count(pointData ? "the number of POINT_DATA values" : "the number of CELL_DATA values");
    // "The number of data values defined in the data attribute part must exactly match the
    // number of points or cells defined in the geometry/topology part."
    if (pointData) {
      if (!havePoints_) fail("POINT_DATA comes before POINTS");
      if (n != pointCount_)
        fail("POINT_DATA declares " + std::to_string(n) + " values, but POINTS declares " +
             plural(pointCount_, "point"));
    } else if (haveCells_ && n != cellCount_) {
      fail("CELL_DATA declares " + std::to_string(n) + " values, but CELLS declares " +
           plural(cellCount_, "cell"));
    } else {
      if (haveCellData_ && n != cellDataCount_)
        fail("CELL_DATA declares " + std::to_string(n) + " values, but an earlier CELL_DATA " +
             std::to_string(cellDataCount_));
      haveCellData_ = true;
      cellDataCount_ = n;
    }
    const std::string kind = pointData ? "point data " : "cell data ";
    auto skippedPointData = [&](const std::string& what, const std::string& why) {
      note(kind + what + " skipped: " + why);
    };
    for (;;) {
      std::string_view kw = tc_.peek();
      if (equalsIgnoreCase(kw, "SCALARS")) {
        word("SCALARS");
        std::string arr = percentDecode(word("a SCALARS name"));
        const DataType& type = dataType("the SCALARS data type");
        // numComp is optional (default 1); VTK's reader tells it from LOOKUP_TABLE the same way.
        uint64_t comps = 1;
        if (!equalsIgnoreCase(tc_.peek(), "LOOKUP_TABLE")) {
          comps = count("the SCALARS component count");
          if (comps < 1 || comps > 4)
            fail("SCALARS " + quoted(arr) + " has " + std::to_string(comps) +
                 " components (the document allows 1 to 4)");
        }
        expectWord("LOOKUP_TABLE");  // required after SCALARS; "default" or a table's name
        word("a lookup table name");
        std::string what = "SCALARS " + quoted(arr);
        if (pointData && (comps == 1 || comps == 3)) {
          readPointField(arr, static_cast<int>(comps), n, type, what);
        } else if (!pointData && keepsCellArray(type, comps)) {
          readCellArray(arr, static_cast<int>(comps), n, type, "CELL_DATA " + what, false);
        } else {
          skipArray(mulSat(n, comps), type, what);
          skippedPointData(quoted(arr) + " (SCALARS with " + std::to_string(comps) + " components)",
                           pointData ? "tetspray keeps 1- and 3-component data only"
                                     : "tetspray keeps 1-component integer (region) and 1- or "
                                       "3-component real data only");
        }
      } else if (equalsIgnoreCase(kw, "VECTORS") || equalsIgnoreCase(kw, "NORMALS")) {
        std::string key(word("VECTORS"));
        std::string arr = percentDecode(word("a name"));
        const DataType& type = dataType("the data type");
        std::string what = key + " " + quoted(arr);
        if (pointData)
          readPointField(arr, 3, n, type, what);
        else
          readCellArray(arr, 3, n, type, "CELL_DATA " + what, true);
      } else if (equalsIgnoreCase(kw, "TENSORS") || equalsIgnoreCase(kw, "TENSORS6")) {
        std::string key(word("TENSORS"));
        std::string arr = percentDecode(word("a TENSORS name"));
        const DataType& type = dataType("the TENSORS data type");
        uint64_t comps = equalsIgnoreCase(key, "TENSORS") ? 9 : 6;  // TENSORS6: symmetric form
        skipArray(mulSat(n, comps), type, key + " " + quoted(arr));
        skippedPointData(quoted(arr) + " (" + key + ")", "tetspray keeps scalars and vectors only");
      } else if (equalsIgnoreCase(kw, "TEXTURE_COORDINATES")) {
        word("TEXTURE_COORDINATES");
        std::string arr = percentDecode(word("a TEXTURE_COORDINATES name"));
        uint64_t dim = count("the texture dimension");
        if (dim < 1 || dim > 3)
          fail("TEXTURE_COORDINATES " + quoted(arr) + " has dimension " + std::to_string(dim) +
               " (the document allows 1 to 3)");
        const DataType& type = dataType("the TEXTURE_COORDINATES data type");
        skipArray(mulSat(n, dim), type, "TEXTURE_COORDINATES " + quoted(arr));
        skippedPointData(quoted(arr) + " (TEXTURE_COORDINATES)",
                         "texture coordinates are not kept");
      } else if (equalsIgnoreCase(kw, "COLOR_SCALARS")) {
        word("COLOR_SCALARS");
        std::string arr = percentDecode(word("a COLOR_SCALARS name"));
        uint64_t values = count("the COLOR_SCALARS value count");
        skipArray(mulSat(n, values), binary_ ? kUChar : kFloat, "COLOR_SCALARS " + quoted(arr));
        skippedPointData(quoted(arr) + " (COLOR_SCALARS)", "colors are not kept");
      } else if (equalsIgnoreCase(kw, "LOOKUP_TABLE")) {
        // A table of its own: "LOOKUP_TABLE name size" with size RGBA entries.
        word("LOOKUP_TABLE");
        std::string table = percentDecode(word("a lookup table name"));
        uint64_t size = count("the lookup table size");
        skipArray(mulSat(size, 4), binary_ ? kUChar : kFloat, "LOOKUP_TABLE " + quoted(table));
      } else if (equalsIgnoreCase(kw, "GLOBAL_IDS") || equalsIgnoreCase(kw, "PEDIGREE_IDS") ||
                 equalsIgnoreCase(kw, "EDGE_FLAGS")) {
        std::string key(word("GLOBAL_IDS"));
        std::string arr = percentDecode(word("a name"));
        const DataType& type = dataType("the data type");
        skipArray(n, type, key + " " + quoted(arr));
        skippedPointData(quoted(arr) + " (" + key + ")", "ids are not kept");
      } else if (equalsIgnoreCase(kw, "FIELD")) {
        word("FIELD");
        readFieldData(pointData, n, section);
      } else if (equalsIgnoreCase(kw, "METADATA")) {
        word("METADATA");
        skipMetadata();
      } else {
        break;
      }
    }
  }

  // "FIELD dataName numArrays", then per array "arrayName numComponents numTuples dataType" and
  // its values. In POINT_DATA (`pointData`), arrays of 1 or 3 components become fields; in
  // CELL_DATA, region labels or cell fields as SCALARS do; in both, every array must have `tuples`
  // tuples. For the dataset's FIELD (section "dataset FIELD") nothing is kept. Returns the field
  // data's name.
  std::string readFieldData(bool pointData, uint64_t tuples, const char* section) {
    const bool cellData = !pointData && std::string_view(section) == "CELL_DATA";
    std::string fieldName = percentDecode(word("a FIELD name"));
    uint64_t arrays = count("the number of FIELD arrays");
    for (uint64_t a = 0; a < arrays; ++a) {
      std::string_view rawName = word("a FIELD array name");
      // VTK's writer puts NULL_ARRAY where an array of the field data is missing.
      if (rawName == "NULL_ARRAY") continue;
      std::string arr = percentDecode(rawName);
      uint64_t comps = count("the FIELD array component count");
      uint64_t num = count("the FIELD array tuple count");
      const DataType& type = dataType("the FIELD array data type");
      std::string what = "FIELD array " + quoted(arr);
      if ((pointData || cellData) && num != tuples)
        fail(what + " has " + std::to_string(num) + " tuples, but " + section + " declares " +
             std::to_string(tuples));
      if (pointData && (comps == 1 || comps == 3)) {
        readPointField(arr, static_cast<int>(comps), num, type, what);
      } else if (cellData && keepsCellArray(type, comps)) {
        readCellArray(arr, static_cast<int>(comps), num, type, "CELL_DATA " + what, false);
      } else {
        skipArray(mulSat(comps, num), type, what);
        if (pointData)
          note("point data " + quoted(arr) + " (FIELD array with " + std::to_string(comps) +
               " components) skipped: tetspray keeps 1- and 3-component data only");
        if (cellData)
          note("cell data " + quoted(arr) + " (FIELD array with " + std::to_string(comps) +
               " components) skipped: tetspray keeps 1-component integer (region) and 1- or "
               "3-component real data only");
      }
      skipOptionalMetadata();
    }
    return fieldName;
  }

  const std::string& name_;
  const std::string& data_;
  TextCursor tc_;
  ReadResult& result_;
  const ProgressFn& progress_;
  size_t nextProgress_ = 0;

  bool binary_ = false;
  int major_ = 0;
  std::string version_;
  size_t markLine_ = 1;
  size_t markOffset_ = 0;

  // The array being read (beginValues .. endValues).
  std::optional<ByteCursor> bc_;
  const DataType* type_ = &kInt32;
  uint64_t left_ = 0;
  std::string section_;
  std::string valueWhat_;

  bool havePoints_ = false, haveCells_ = false, haveCellTypes_ = false;
  uint64_t pointCount_ = 0, cellCount_ = 0;
  std::vector<CellInfo> cells_;  // from CELLS, until CELL_TYPES says which are tets
  std::vector<uint8_t> isTet_;   // per cell, from CELL_TYPES
  bool haveCellData_ = false;
  uint64_t cellDataCount_ = 0;
  std::vector<CellArray> cellArrays_;
};

}  // namespace

void readVtkLegacy(const std::string& name, const std::string& data, ReadResult& result,
                   const ProgressFn& progress) {
  VtkLegacyReader(name, data, result, progress).read();
}

}  // namespace tetspray::io
