// Gmsh .msh reader: MSH 2.x (ASCII and binary), 4.0 (ASCII) and 4.1 (ASCII and binary).
//
// The layout follows the Gmsh reference manual, chapter "Gmsh file formats": section "MSH file
// format" for version 4.1 (and its notes on 4.0), and "Legacy formats / MSH file format version 2"
// for 2.x (2.0, 2.1 and 2.2 share one layout). A file is a sequence of sections "$Name ...
// $EndName". tetspray reads $MeshFormat, $Nodes, $Elements, $NodeData and $ElementData, and the
// physical tags of the volumes in $Entities and $PartitionedEntities (4.1; 4.0 ASCII $Entities);
// it parses $ElementNodeData only to step over it, and skips any other section, as the manual says
// readers do ("any section with an unrecognized header is simply ignored").
//
// Region labels: each tet's physical tag ("gmsh:physical"; 2.x: its first tag, 4.x: the first
// physical tag of its volume entity; 0 for a tet in no physical group), or, in a file whose tets
// have no physical tags, its elementary entity tag ("gmsh:geometrical"; in a partitioned 4.1 file,
// the model entity the partition's entity comes from). $ElementData of 1 or 3 components become
// cell fields, their values matched to the tets by element tag.
//
// Binary files: everything outside the ASCII header lines is raw native-endian data. The int 1
// written after the "version file-type data-size" line tells the byte order of the writer. In 4.1,
// data-size is sizeof(size_t), the width of every count and tag; in 2.x all integers are 4-byte
// ints and data-size is sizeof(double). In both, $NodeData values are a 4-byte int node tag
// followed by the doubles (Gmsh's PViewDataGModel::writeMSH writes them so for every version).
//
// Only tetrahedra are kept: 4-node tets, and the 4 corners of the Lagrange tets (10, 20, 35 and 56
// nodes, types 11, 29, 30, 31), whose corner nodes come first in Gmsh's node ordering (manual,
// "Node ordering"). Their other nodes become unreferenced and finishMesh() drops them. All other
// elements are counted in ReadStats::skippedElements.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "encoder/io/byte_cursor.h"
#include "encoder/io/cell_data.h"
#include "encoder/io/mesh_io.h"
#include "encoder/io/quote.h"
#include "encoder/io/text_cursor.h"

namespace tetspray::io {

namespace {

enum class Family {
  Point,
  Line,
  Triangle,
  Quadrangle,
  Tetrahedron,
  Hexahedron,
  Prism,
  Pyramid,
  Unknown
};

struct FamilyName {
  const char* one;
  const char* many;
};
constexpr FamilyName kFamilyNames[] = {{"point", "points"},           {"line", "lines"},
                                       {"triangle", "triangles"},     {"quadrangle", "quadrangles"},
                                       {"tetrahedron", "tetrahedra"}, {"hexahedron", "hexahedra"},
                                       {"prism", "prisms"},           {"pyramid", "pyramids"},
                                       {"element", "elements"}};

struct ElementInfo {
  int nodes;  // 0 = a type the manual does not list
  Family family;
};

// The element types listed in the manual ("MSH file format", elementType), with their node counts.
ElementInfo elementInfo(int64_t type) {
  using F = Family;
  switch (type) {
    case 1:
      return {2, F::Line};
    case 2:
      return {3, F::Triangle};
    case 3:
      return {4, F::Quadrangle};
    case 4:
      return {4, F::Tetrahedron};
    case 5:
      return {8, F::Hexahedron};
    case 6:
      return {6, F::Prism};
    case 7:
      return {5, F::Pyramid};
    case 8:
      return {3, F::Line};
    case 9:
      return {6, F::Triangle};
    case 10:
      return {9, F::Quadrangle};
    case 11:
      return {10, F::Tetrahedron};
    case 12:
      return {27, F::Hexahedron};
    case 13:
      return {18, F::Prism};
    case 14:
      return {14, F::Pyramid};
    case 15:
      return {1, F::Point};
    case 16:
      return {8, F::Quadrangle};
    case 17:
      return {20, F::Hexahedron};
    case 18:
      return {15, F::Prism};
    case 19:
      return {13, F::Pyramid};
    case 20:
      return {9, F::Triangle};
    case 21:
      return {10, F::Triangle};
    case 22:
      return {12, F::Triangle};
    case 23:
      return {15, F::Triangle};
    case 24:
      return {15, F::Triangle};
    case 25:
      return {21, F::Triangle};
    case 26:
      return {4, F::Line};
    case 27:
      return {5, F::Line};
    case 28:
      return {6, F::Line};
    case 29:
      return {20, F::Tetrahedron};
    case 30:
      return {35, F::Tetrahedron};
    case 31:
      return {56, F::Tetrahedron};
    case 92:
      return {64, F::Hexahedron};
    case 93:
      return {125, F::Hexahedron};
    default:
      return {0, F::Unknown};
  }
}

// "10-node tetrahedron", or "element type 77" for types the manual does not list.
std::string typeName(int64_t type) {
  ElementInfo info = elementInfo(type);
  if (info.nodes == 0) return "element type " + std::to_string(type);
  return std::to_string(info.nodes) + "-node " + kFamilyNames[static_cast<int>(info.family)].one;
}

std::string shown(std::string_view t) {
  return t.empty() ? "end of file" : quoted(t);
}

bool isBlank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

void splitLine(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlank(line[i])) ++i;
    size_t start = i;
    while (i < line.size() && !isBlank(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && isBlank(s.front())) s.remove_prefix(1);
  while (!s.empty() && isBlank(s.back())) s.remove_suffix(1);
  return s;
}

std::string num(uint64_t v) {
  return std::to_string(v);
}

// Where an error is: a byte offset (binary files) or a line (ASCII files).
struct Loc {
  size_t offset = 0;
  size_t line = 0;
};

enum class Layout { V2, V40, V41 };

// A $NodeData field being collected; values are filled per node tag as the sections come.
struct PendingField {
  std::string name;
  int components = 1;
  int64_t step = 0;
  double time = 0;
  int steps = 1;  // distinct time steps seen under this name
  std::vector<float> values;
  std::vector<uint8_t> given;  // per node: a value was read
};

// An $ElementData field being collected: (element tag, values) pairs in file order, matched to the
// tets at the end, when every $Elements section has been read.
struct PendingCellField {
  std::string name;
  int components = 1;
  int64_t step = 0;
  double time = 0;
  int steps = 1;
  std::vector<uint64_t> tags;
  std::vector<float> values;  // components per tag
};

// A volume entity of $Entities or $PartitionedEntities, as far as the tets' labels need it.
constexpr int64_t kNoTag = INT64_MIN;
struct VolumeEntity {
  int64_t physical = kNoTag;  // the first physical tag
  uint64_t physicalCount = 0;
  int64_t parent = kNoTag;  // partitioned: the model entity it is part of
};

// The header shared by $NodeData, $ElementData and $ElementNodeData.
struct DataHeader {
  std::string name;
  double time = 0;
  std::vector<int64_t> ints;  // time step, components, number of entities, [partition]
  Loc at;                     // the first line of the header
  Loc countAt;                // the number of entities
};

class GmshReader {
 public:
  GmshReader(const std::string& name, const std::string& data, ReadResult& result,
             const ProgressFn& progress)
      : name_(name),
        data_(data),
        text_(name, data),
        bin_(name, data),
        result_(result),
        progress_(progress) {}

  void read() {
    readFormat();
    while (text_.skipSpace()) {
      std::string_view t = token("a section header");
      Loc at = tok_;
      if (t.size() < 2 || t[0] != '$')
        failAt(at, "expected a section header such as '$Nodes', got " + shown(t));
      std::string section(t.substr(1));
      text_.restOfLine();  // binary data, if any, starts on the next line
      if (section == "Nodes") {
        readNodes();
      } else if (section == "Elements") {
        readElements();
      } else if (section == "NodeData") {
        readNodeData();
      } else if (section == "ElementData") {
        readElementData();
      } else if (section == "ElementNodeData") {
        skipElementData(section);
      } else if ((section == "Entities" || section == "PartitionedEntities") &&
                 readsEntities(section == "PartitionedEntities")) {
        readEntities(section == "PartitionedEntities");
      } else if (section == "MeshFormat") {
        failAt(at, "a second $MeshFormat section");
      } else if (section.compare(0, 3, "End") == 0) {
        failAt(at,
               quoted(std::string(t)) + " without its opening " + quoted("$" + section.substr(3)));
      } else {
        skipSection(section, at);
      }
      tick(text_.offset());
    }
    finish();
  }

 private:
  // ---- Errors and tokens -------------------------------------------------------------------

  [[noreturn]] void failAt(const Loc& loc, const std::string& message) const {
    std::string where =
        binary_ ? name_ + ": byte offset " + num(loc.offset) : name_ + ":" + num(loc.line);
    std::string context;
    if (itemKind_)
      context = " (" + std::string(itemKind_) + " " + num(itemIndex_ + 1) + " of " +
                num(itemCount_) + ")";
    throw MeshIoError(where + ": " + message + context);
  }

  // Names the item being read in error messages ("node 7 of 8") while in scope; off() leaves
  // block headers out of it until the next at().
  class Item {
   public:
    Item(GmshReader* r, const char* kind, uint64_t count) : r_(r), kind_(kind) {
      r_->itemCount_ = count;
      at(0);
    }
    ~Item() { off(); }
    void at(uint64_t i) {
      r_->itemKind_ = kind_;
      r_->itemIndex_ = i;
    }
    void off() { r_->itemKind_ = nullptr; }

   private:
    GmshReader* r_;
    const char* kind_;
  };

  Loc endLoc() const { return {data_.size(), text_.line()}; }

  std::string_view token(const char* what) {
    if (!text_.skipSpace()) failAt(endLoc(), std::string("expected ") + what + ", got end of file");
    tok_ = {text_.offset(), text_.line()};
    return text_.token(what);
  }

  [[noreturn]] void badToken(const Loc& loc, const char* what, const char* kind,
                             std::string_view t) const {
    std::string message = std::string("expected ") + what + " (" + kind + "), got " + shown(t);
    if (!t.empty() && t[0] == '$') message += ": the section ends early";
    failAt(loc, message);
  }

  uint64_t parseCount(std::string_view t, const char* what, const Loc& loc) const {
    int64_t v;
    if (!parseInt64(t, v) || v < 0) badToken(loc, what, "a non-negative integer", t);
    return static_cast<uint64_t>(v);
  }
  int64_t parseInteger(std::string_view t, const char* what, const Loc& loc) const {
    int64_t v;
    if (!parseInt64(t, v)) badToken(loc, what, "an integer", t);
    return v;
  }
  double parseReal(std::string_view t, const char* what, const Loc& loc) const {
    double v;
    if (!parseDouble(t, v)) badToken(loc, what, "a number", t);
    return v;
  }

  uint64_t count(const char* what) { return parseCount(token(what), what, tok_); }
  int64_t integer(const char* what) { return parseInteger(token(what), what, tok_); }
  double real(const char* what) { return parseReal(token(what), what, tok_); }

  void expectEnd(const std::string& end) {
    std::string what = quoted(end);
    std::string_view t = token(what.c_str());
    if (t != end) failAt(tok_, "expected " + what + ", got " + shown(t));
  }

  // Fails unless `count` items of at least `bytesEach` bytes fit in the rest of the file (from
  // byte `from`), so a corrupt count never drives an allocation.
  void checkFits(uint64_t count, uint64_t bytesEach, size_t from, const Loc& loc,
                 const std::string& what, const char* noun) const {
    uint64_t remaining = data_.size() - std::min(from, data_.size());
    if (bytesEach != 0 && count > remaining / bytesEach)
      failAt(loc, what + " declares " + num(count) + " " + noun + ", but the " + num(remaining) +
                      " bytes left in the file can hold at most " + num(remaining / bytesEach));
  }

  // ---- Binary helpers ------------------------------------------------------------------------

  Loc binLoc() const { return {bin_.position(), 0}; }
  void enterBinary() { bin_.seek(text_.offset()); }
  void leaveBinary() { text_.seek(bin_.position()); }
  int32_t readInt(const char* what) { return bin_.read<int32_t>(what); }
  double readDouble(const char* what) { return bin_.read<double>(what); }
  uint64_t readSize(const char* what) {
    return sizeT_ == 8 ? bin_.read<uint64_t>(what) : bin_.read<uint32_t>(what);
  }
  void skipBytes(uint64_t n, const char* what) { bin_.bytes(n, what); }
  int32_t nonNegativeInt(const char* what) {
    Loc l = binLoc();
    int32_t v = readInt(what);
    if (v < 0)
      failAt(l, std::string("expected ") + what + " (a non-negative integer), got " +
                    std::to_string(v));
    return v;
  }

  void tick(size_t offset) {
    if (progress_ && offset >= nextProgress_) {
      progress_(static_cast<double>(offset) / static_cast<double>(data_.size()));
      nextProgress_ = offset + data_.size() / 50 + 1;
    }
  }
  size_t here() const { return binary_ ? bin_.position() : text_.offset(); }

  // ---- $MeshFormat ---------------------------------------------------------------------------

  void readFormat() {
    std::string_view t = token("'$MeshFormat'");
    if (t == "$NOD" || t == "$NOE")
      failAt(tok_,
             "this is an MSH 1.0 file ($NOD), which is not supported; re-save it from Gmsh "
             "as MSH 4.1 or 2.2");
    if (t != "$MeshFormat")
      failAt(tok_, "expected '$MeshFormat' (a Gmsh .msh file starts with it), got " + shown(t));
    text_.restOfLine();
    std::string_view v = token("MSH version number");
    Loc vat = tok_;
    versionText_ = std::string(v);
    double version = parseReal(v, "MSH version number", vat);
    uint64_t fileType = count("file type (0 = ASCII, 1 = binary)");
    if (fileType > 1)
      failAt(tok_, "file type " + num(fileType) + " is neither 0 (ASCII) nor 1 (binary)");
    uint64_t dataSize = count("data size");
    Loc dat = tok_;
    text_.restOfLine();
    if (version >= 2.0 && version < 3.0) {
      layout_ = Layout::V2;
    } else if (std::fabs(version - 4.0) < 1e-9) {
      layout_ = Layout::V40;
      if (fileType == 1)
        failAt(vat,
               "MSH 4.0 binary is not supported (4.0 ASCII, 4.1 and 2.x are); re-save the "
               "file from Gmsh as MSH 4.1");
    } else if (std::fabs(version - 4.1) < 1e-9) {
      layout_ = Layout::V41;
    } else {
      failAt(vat, "MSH version " + versionText_ +
                      " is not supported (tetspray reads 2.x, 4.0 ASCII and 4.1)");
    }
    if (fileType == 1) {
      if (layout_ == Layout::V41 && dataSize != 4 && dataSize != 8)
        failAt(dat, "data size " + num(dataSize) + " (sizeof(size_t)) must be 4 or 8");
      if (layout_ == Layout::V2 && dataSize != 8)
        failAt(dat, "data size " + num(dataSize) + " (sizeof(double)) must be 8 in binary MSH 2");
      sizeT_ = static_cast<int>(dataSize);
      binary_ = true;
      enterBinary();
      Loc mat = binLoc();
      std::string_view raw = bin_.bytes(4, "the endianness marker (int 1)");
      uint32_t native;
      std::memcpy(&native, raw.data(), 4);
      if (native == 1u) {
        swap_ = false;
      } else if (native == 0x01000000u) {
        swap_ = true;
      } else {
        char hex[16];
        std::snprintf(hex, sizeof hex, "0x%08x", static_cast<unsigned>(native));
        failAt(mat, std::string("the endianness marker after the $MeshFormat line reads ") + hex +
                        ", expected the int 1");
      }
      size_t pos = bin_.position();
      bin_ = ByteCursor(name_, data_, 0, swap_);
      bin_.seek(pos);
      leaveBinary();
    }
    expectEnd("$EndMeshFormat");
  }

  // ---- $Nodes --------------------------------------------------------------------------------

  void readNodes() {
    if (layout_ == Layout::V2)
      readNodesV2();
    else
      readNodesV4();
    expectEnd("$EndNodes");
    haveNodes_ = true;
    buildTagMap();
  }

  void addNode(uint64_t tag, double x, double y, double z) {
    nodeTags_.push_back(tag);
    result_.mesh.positions.push_back({x, y, z});
  }

  // 2.x: number-of-nodes, then "node-number x y z" per node (binary: int, 3 doubles).
  void readNodesV2() {
    uint64_t n = count("number of nodes");
    Loc at = tok_;
    Item item(this, "node", n);
    if (binary_) {
      text_.restOfLine();
      enterBinary();
      checkFits(n, 4 + 24, bin_.position(), at, "$Nodes", "nodes");
      reserveNodes(n);
      for (uint64_t i = 0; i < n; ++i) {
        item.at(i);
        int32_t tag = nonNegativeInt("node tag");
        double x = readDouble("x coordinate");
        double y = readDouble("y coordinate");
        double z = readDouble("z coordinate");
        addNode(static_cast<uint64_t>(tag), x, y, z);
        tick(bin_.position());
      }
      leaveBinary();
    } else {
      checkFits(n, 8, text_.offset(), at, "$Nodes", "nodes");
      reserveNodes(n);
      for (uint64_t i = 0; i < n; ++i) {
        item.at(i);
        uint64_t tag = count("node tag");
        double x = real("x coordinate");
        double y = real("y coordinate");
        double z = real("z coordinate");
        addNode(tag, x, y, z);
        tick(text_.offset());
      }
    }
  }

  void reserveNodes(uint64_t n) {
    result_.mesh.positions.reserve(result_.mesh.positions.size() + n);
    nodeTags_.reserve(nodeTags_.size() + n);
  }

  // 4.1: "numEntityBlocks numNodes minNodeTag maxNodeTag", then per block "entityDim entityTag
  // parametric numNodesInBlock", the block's tags, then its coordinates (x y z, plus entityDim
  // parametric coordinates when parametric = 1). 4.0 ASCII: "numEntityBlocks numNodes", blocks
  // "entityTag entityDim parametric numNodes", then "tag x y z [u v w]" per node.
  void readNodesV4() {
    const bool v41 = layout_ == Layout::V41;
    uint64_t numBlocks, numNodes;
    Loc at;
    if (binary_) {
      enterBinary();
      numBlocks = readSize("number of entity blocks");
      at = binLoc();
      numNodes = readSize("number of nodes");
      readSize("minimum node tag");
      readSize("maximum node tag");
    } else {
      numBlocks = count("number of entity blocks");
      numNodes = count("number of nodes");
      at = tok_;
      if (v41) {
        count("minimum node tag");
        count("maximum node tag");
      }
    }
    checkFits(numNodes, binary_ ? sizeT_ + 24 : 8, here(), at, "$Nodes", "nodes");
    checkFits(numBlocks, binary_ ? 12 + sizeT_ : 8, here(), at, "$Nodes", "entity blocks");
    reserveNodes(numNodes);
    uint64_t done = 0;
    Item item(this, "node", numNodes);
    for (uint64_t b = 0; b < numBlocks; ++b) {
      item.off();
      Loc bl;
      int64_t dim, parametric;
      uint64_t n;
      if (binary_) {
        bl = binLoc();
        dim = readInt("entity dimension");
        readInt("entity tag");
        parametric = readInt("parametric flag");
        n = readSize("number of nodes in the block");
      } else if (v41) {
        dim = integer("entity dimension");
        bl = tok_;
        integer("entity tag");
        parametric = integer("parametric flag");
        n = count("number of nodes in the block");
      } else {
        integer("entity tag");
        bl = tok_;
        dim = integer("entity dimension");
        parametric = integer("parametric flag");
        n = count("number of nodes in the block");
      }
      if (dim < 0 || dim > 3)
        failAt(bl, "entity dimension " + std::to_string(dim) + " is not 0, 1, 2 or 3");
      if (parametric != 0 && parametric != 1)
        failAt(bl, "parametric flag " + std::to_string(parametric) + " is neither 0 nor 1");
      if (n > numNodes - done)
        failAt(bl, "entity block " + num(b + 1) + " holds " + num(n) + " nodes, more than the " +
                       num(numNodes - done) + " left of the " + num(numNodes) +
                       " the section header declares");
      const int extra = parametric ? static_cast<int>(dim) : 0;  // u, v, w as the manual lists
      if (binary_) {
        checkFits(n, sizeT_ + 8 * (3 + extra), bin_.position(), bl, "the entity block", "nodes");
        for (uint64_t j = 0; j < n; ++j) {
          item.at(done + j);
          nodeTags_.push_back(readSize("node tag"));
        }
        for (uint64_t j = 0; j < n; ++j) {
          item.at(done + j);
          double x = readDouble("x coordinate");
          double y = readDouble("y coordinate");
          double z = readDouble("z coordinate");
          if (extra) skipBytes(8 * extra, "parametric coordinates");
          result_.mesh.positions.push_back({x, y, z});
          tick(bin_.position());
        }
      } else if (v41) {
        for (uint64_t j = 0; j < n; ++j) {
          item.at(done + j);
          nodeTags_.push_back(count("node tag"));
        }
        for (uint64_t j = 0; j < n; ++j) {
          item.at(done + j);
          double x = real("x coordinate");
          double y = real("y coordinate");
          double z = real("z coordinate");
          for (int e = 0; e < extra; ++e) real("parametric coordinate");
          result_.mesh.positions.push_back({x, y, z});
          tick(text_.offset());
        }
      } else {
        for (uint64_t j = 0; j < n; ++j) {
          item.at(done + j);
          uint64_t tag = count("node tag");
          double x = real("x coordinate");
          double y = real("y coordinate");
          double z = real("z coordinate");
          for (int e = 0; e < extra; ++e) real("parametric coordinate");
          addNode(tag, x, y, z);
          tick(text_.offset());
        }
      }
      done += n;
    }
    item.off();
    if (done != numNodes)
      failAt(at, "the entity blocks hold " + num(done) +
                     " nodes, but the section header declares " + num(numNodes));
    if (binary_) leaveBinary();
  }

  // Node tags are arbitrary positive integers, possibly sparse (manual: "Node and element tags
  // can be sparse"); index i is the i-th node in file order. Dense lookup while the tags are
  // reasonably compact, a hash map otherwise.
  void buildTagMap() {
    const uint64_t n = nodeTags_.size();
    if (n > 0xFFFFFFFEull) failAt(endLoc(), "too many nodes (" + num(n) + ")");
    uint64_t maxTag = 0;
    for (uint64_t t : nodeTags_) maxTag = std::max(maxTag, t);
    dense_.clear();
    sparse_.clear();
    useDense_ = maxTag <= 2 * n + (1u << 20);
    if (useDense_) {
      dense_.assign(maxTag + 1, kNone);
      for (uint64_t i = 0; i < n; ++i) {
        uint32_t& slot = dense_[nodeTags_[i]];
        if (slot != kNone) duplicateTag(nodeTags_[i]);
        slot = static_cast<uint32_t>(i);
      }
    } else {
      sparse_.reserve(n);
      for (uint64_t i = 0; i < n; ++i)
        if (!sparse_.emplace(nodeTags_[i], static_cast<uint32_t>(i)).second)
          duplicateTag(nodeTags_[i]);
    }
  }

  [[noreturn]] void duplicateTag(uint64_t tag) const {
    throw MeshIoError(name_ + ": node tag " + num(tag) + " is defined twice in $Nodes");
  }

  uint32_t lookup(uint64_t tag) const {
    if (useDense_) return tag < dense_.size() ? dense_[tag] : kNone;
    auto it = sparse_.find(tag);
    return it == sparse_.end() ? kNone : it->second;
  }

  // ---- $Elements -----------------------------------------------------------------------------

  void readElements() {
    if (layout_ == Layout::V2) {
      if (binary_)
        readElementsV2Binary();
      else
        readElementsV2Ascii();
    } else {
      readElementsV4();
    }
    expectEnd("$EndElements");
    haveElements_ = true;
  }

  // Keeps a tet (its first 4 nodes are the corners) or counts a skipped element. Every node tag
  // must be defined, as Gmsh itself requires ("Unknown node %lu in element %lu").
  // `physical` and `entity` are the tet's tags (kNoTag where the file gives none).
  void addElement(int64_t type, const ElementInfo& info, int64_t elementTag, const Loc& loc,
                  int64_t physical, int64_t entity) {
    for (int k = 0; k < info.nodes; ++k) {
      uint32_t idx = lookup(nodeBuf_[k]);
      if (idx == kNone)
        failAt(loc,
               "element " + std::to_string(elementTag) + " (" + typeName(type) +
                   ") names node tag " + num(nodeBuf_[k]) + ", which " +
                   (haveNodes_ ? "$Nodes does not define" : "no $Nodes section before it defines"));
      if (k < 4) nodeIdx_[k] = idx;
    }
    if (info.family == Family::Tetrahedron) {
      result_.mesh.tets.push_back({nodeIdx_[0], nodeIdx_[1], nodeIdx_[2], nodeIdx_[3]});
      tetElementTags_.push_back(static_cast<uint64_t>(elementTag));
      tetPhysical_.push_back(physical);
      tetEntity_.push_back(entity);
      if (info.nodes > 4) ++higherOrderTets_[type];
    } else {
      ++skipped_[type];
    }
  }

  // Reads the node tags of an element line into nodeBuf_, checking the count for the type.
  // Returns false for a type the manual does not list (the element is then skipped unchecked).
  bool elementNodesFromLine(int64_t type, int64_t elementTag, size_t first, const Loc& l,
                            ElementInfo& info) {
    info = elementInfo(type);
    size_t have = toks_.size() - first;
    if (info.nodes == 0) {
      ++skipped_[type];
      return false;
    }
    if (have != static_cast<size_t>(info.nodes))
      failAt(l, "element " + std::to_string(elementTag) + " (" + typeName(type) + ") lists " +
                    num(have) + " node" + (have == 1 ? "" : "s") + ", expected " +
                    std::to_string(info.nodes));
    for (int k = 0; k < info.nodes; ++k) nodeBuf_[k] = parseCount(toks_[first + k], "node tag", l);
    return true;
  }

  // Element lines are read whole, as Gmsh does (GModelIO_MSH4.cpp reads each with fgets), so a
  // missing node is reported on its own line instead of borrowing tokens from the next one.
  Loc nextLine() {
    if (!text_.skipSpace()) failAt(endLoc(), "expected an element line, got end of file");
    Loc l{text_.offset(), text_.line()};
    splitLine(text_.restOfLine(), toks_);
    return l;
  }

  // 2.x ASCII: "elm-number elm-type number-of-tags <tags> node-number-list" per line.
  void readElementsV2Ascii() {
    uint64_t n = count("number of elements");
    Loc at = tok_;
    checkFits(n, 8, text_.offset(), at, "$Elements", "elements");
    Item item(this, "element", n);
    for (uint64_t i = 0; i < n; ++i) {
      item.at(i);
      Loc l = nextLine();
      int64_t elementTag = parseInteger(toks_[0], "element number", l);
      if (toks_.size() < 3)
        failAt(l, "element " + std::to_string(elementTag) +
                      ": expected 'elm-number elm-type number-of-tags ...', got " +
                      num(toks_.size()) + " values");
      int64_t type = parseInteger(toks_[1], "element type", l);
      uint64_t ntags = parseCount(toks_[2], "number of tags", l);
      if (ntags > toks_.size() - 3)
        failAt(l, "element " + std::to_string(elementTag) + " declares " + num(ntags) +
                      " tags, but its line has only " + num(toks_.size() - 3) +
                      " values after them");
      const int64_t physical = ntags > 0 ? parseInteger(toks_[3], "physical tag", l) : kNoTag;
      const int64_t entity = ntags > 1 ? parseInteger(toks_[4], "elementary tag", l) : kNoTag;
      ElementInfo info;
      if (elementNodesFromLine(type, elementTag, 3 + ntags, l, info))
        addElement(type, info, elementTag, l, physical, entity);
      tick(text_.offset());
    }
  }

  // 2.x binary: number-of-elements (ASCII), then blocks of "elm-type num-elm-follow num-tags"
  // (ints) each followed by num-elm-follow records "elm-number <tags> node-number-list" (ints).
  void readElementsV2Binary() {
    uint64_t n = count("number of elements");
    Loc at = tok_;
    text_.restOfLine();
    enterBinary();
    checkFits(n, 8, bin_.position(), at, "$Elements", "elements");
    Item item(this, "element", n);
    uint64_t done = 0;
    while (done < n) {
      item.off();
      Loc hl = binLoc();
      int32_t type = readInt("element type");
      int32_t follow = readInt("number of elements in the block");
      int32_t ntags = readInt("number of tags");
      if (follow <= 0 || static_cast<uint64_t>(follow) > n - done)
        failAt(hl, "element block header declares " + std::to_string(follow) + " elements, but " +
                       num(n - done) + " of the " + num(n) + " remain");
      if (ntags < 0) failAt(hl, "element block header declares " + std::to_string(ntags) + " tags");
      ElementInfo info = elementInfo(type);
      if (info.nodes == 0)
        failAt(hl, "element type " + std::to_string(type) +
                       " is unknown, so its size in binary data is unknown");
      const uint64_t per = 4 * (1 + static_cast<uint64_t>(ntags) + info.nodes);
      checkFits(static_cast<uint64_t>(follow), per, bin_.position(), hl, "the element block",
                "elements");
      for (int32_t j = 0; j < follow; ++j) {
        item.at(done + j);
        Loc el = binLoc();
        int32_t elementTag = readInt("element number");
        const int64_t physical = ntags > 0 ? readInt("physical tag") : kNoTag;
        const int64_t entity = ntags > 1 ? readInt("elementary tag") : kNoTag;
        if (ntags > 2) skipBytes(4 * static_cast<uint64_t>(ntags - 2), "element tags");
        for (int k = 0; k < info.nodes; ++k)
          nodeBuf_[k] = static_cast<uint64_t>(nonNegativeInt("node tag"));
        addElement(type, info, elementTag, el, physical, entity);
        tick(bin_.position());
      }
      done += static_cast<uint64_t>(follow);
    }
    leaveBinary();
  }

  // 4.1: "numEntityBlocks numElements minElementTag maxElementTag", then per block "entityDim
  // entityTag elementType numElementsInBlock" and "elementTag nodeTag ..." per element (binary:
  // ints for the block's first three fields, size_t for the rest). 4.0 ASCII: "numEntityBlocks
  // numElements", blocks "entityTag entityDim elementType numElements".
  void readElementsV4() {
    const bool v41 = layout_ == Layout::V41;
    uint64_t numBlocks, numElements;
    Loc at;
    if (binary_) {
      enterBinary();
      numBlocks = readSize("number of entity blocks");
      at = binLoc();
      numElements = readSize("number of elements");
      readSize("minimum element tag");
      readSize("maximum element tag");
    } else {
      numBlocks = count("number of entity blocks");
      numElements = count("number of elements");
      at = tok_;
      if (v41) {
        count("minimum element tag");
        count("maximum element tag");
      }
    }
    checkFits(numElements, binary_ ? 2 * sizeT_ : 4, here(), at, "$Elements", "elements");
    checkFits(numBlocks, binary_ ? 12 + sizeT_ : 8, here(), at, "$Elements", "entity blocks");
    uint64_t done = 0;
    Item item(this, "element", numElements);
    for (uint64_t b = 0; b < numBlocks; ++b) {
      item.off();
      Loc bl;
      int64_t type, entity;
      uint64_t n;
      if (binary_) {
        bl = binLoc();
        readInt("entity dimension");
        entity = readInt("entity tag");
        type = readInt("element type");
        n = readSize("number of elements in the block");
      } else {
        int64_t first = integer(v41 ? "entity dimension" : "entity tag");
        bl = tok_;
        int64_t second = integer(v41 ? "entity tag" : "entity dimension");
        entity = v41 ? second : first;
        type = integer("element type");
        n = count("number of elements in the block");
      }
      if (n > numElements - done)
        failAt(bl, "entity block " + num(b + 1) + " holds " + num(n) + " elements, more than the " +
                       num(numElements - done) + " left of the " + num(numElements) +
                       " the section header declares");
      if (binary_) {
        ElementInfo info = elementInfo(type);
        if (info.nodes == 0)
          failAt(bl, "element type " + std::to_string(type) +
                         " is unknown, so its size in binary data is unknown");
        checkFits(n, sizeT_ * (1 + static_cast<uint64_t>(info.nodes)), bin_.position(), bl,
                  "the entity block", "elements");
        for (uint64_t j = 0; j < n; ++j) {
          item.at(done + j);
          Loc el = binLoc();
          uint64_t elementTag = readSize("element tag");
          for (int k = 0; k < info.nodes; ++k) nodeBuf_[k] = readSize("node tag");
          addElement(type, info, static_cast<int64_t>(elementTag), el, kNoTag, entity);
          tick(bin_.position());
        }
      } else {
        for (uint64_t j = 0; j < n; ++j) {
          item.at(done + j);
          Loc l = nextLine();
          int64_t elementTag = parseInteger(toks_[0], "element tag", l);
          ElementInfo info;
          if (elementNodesFromLine(type, elementTag, 1, l, info))
            addElement(type, info, elementTag, l, kNoTag, entity);
          tick(text_.offset());
        }
      }
      done += n;
    }
    item.off();
    if (done != numElements)
      failAt(at, "the entity blocks hold " + num(done) +
                     " elements, but the section header declares " + num(numElements));
    if (binary_) leaveBinary();
  }

  // ---- $NodeData and friends -----------------------------------------------------------------

  // numStringTags, one quoted string per line (the first is the name); numRealTags, reals (the
  // first is the time); numIntegerTags, ints (time step, components, number of entities,
  // [partition]). All ASCII, also in binary files.
  DataHeader readDataHeader(const std::string& section) {
    DataHeader h;
    uint64_t ns = count("number of string tags");
    h.at = tok_;
    checkFits(ns, 2, text_.offset(), tok_, section, "string tags");
    for (uint64_t i = 0; i < ns; ++i) {
      if (!text_.skipSpace()) failAt(endLoc(), "expected a string tag, got end of file");
      std::string_view s = trimmed(text_.restOfLine());
      if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
      if (i == 0) h.name = std::string(s);
    }
    uint64_t nr = count("number of real tags");
    checkFits(nr, 2, text_.offset(), tok_, section, "real tags");
    for (uint64_t i = 0; i < nr; ++i) {
      double r = real("real tag");
      if (i == 0) h.time = r;
    }
    uint64_t ni = count("number of integer tags");
    Loc iat = tok_;
    checkFits(ni, 2, text_.offset(), tok_, section, "integer tags");
    for (uint64_t i = 0; i < ni; ++i) {
      h.ints.push_back(integer("integer tag"));
      if (i == 2) h.countAt = tok_;
    }
    if (h.ints.size() < 3)
      failAt(iat, section +
                      " needs 3 integer tags (time step, number of components, number of "
                      "values), got " +
                      num(h.ints.size()));
    if (h.ints[1] < 1 || h.ints[1] > (1 << 20))
      failAt(iat, section + " declares " + std::to_string(h.ints[1]) + " components");
    if (h.ints[2] < 0) failAt(iat, section + " declares " + std::to_string(h.ints[2]) + " values");
    return h;
  }

  PendingField& fieldFor(const std::string& name, int components, int64_t step, double time) {
    const size_t nodes = nodeTags_.size();
    for (PendingField& f : fields_) {
      if (f.name != name) continue;
      if (f.step != step || f.components != components) {
        // A later time step of the same view: keep the last one read.
        ++f.steps;
        f.step = step;
        f.time = time;
        f.components = components;
        f.values.assign(static_cast<size_t>(components) * nodes, 0.0f);
        f.given.assign(nodes, 0);
      }
      // Same step again: another partition of the same data, merged in.
      f.values.resize(static_cast<size_t>(components) * nodes, 0.0f);
      f.given.resize(nodes, 0);
      return f;
    }
    PendingField f;
    f.name = name;
    f.components = components;
    f.step = step;
    f.time = time;
    f.values.assign(static_cast<size_t>(components) * nodes, 0.0f);
    f.given.assign(nodes, 0);
    fields_.push_back(std::move(f));
    return fields_.back();
  }

  void readNodeData() {
    DataHeader h = readDataHeader("$NodeData");
    const int64_t comps = h.ints[1];
    const uint64_t n = static_cast<uint64_t>(h.ints[2]);
    std::string name = h.name.empty() ? "field" + num(fields_.size() + skippedFields_) : h.name;
    if (!haveNodes_)
      failAt(h.at, "$NodeData " + quoted(name) +
                       " comes before any $Nodes section, so its node tags "
                       "cannot be resolved");
    if (binary_) {
      text_.restOfLine();
      enterBinary();
    }
    const uint64_t per = binary_ ? 4 + 8 * static_cast<uint64_t>(comps) : 2 * (1 + comps);
    checkFits(n, per, here(), h.countAt, "$NodeData " + quoted(name), "values");
    if (comps != 1 && comps != 3) {
      ++skippedFields_;
      result_.stats.notes.push_back("skipped field " + quoted(name) + ": " + std::to_string(comps) +
                                    " components per node (tetspray keeps 1- and 3-component "
                                    "fields)");
      skipDataValues(n, per, 1 + static_cast<uint64_t>(comps));
      expectEnd("$EndNodeData");
      return;
    }
    PendingField& f = fieldFor(name, static_cast<int>(comps), h.ints[0], h.time);
    Item item(this, "value", n);
    for (uint64_t i = 0; i < n; ++i) {
      item.at(i);
      Loc l;
      uint64_t tag;
      if (binary_) {
        l = binLoc();
        tag = static_cast<uint64_t>(nonNegativeInt("node tag"));
      } else {
        tag = count("node tag");
        l = tok_;
      }
      uint32_t idx = lookup(tag);
      if (idx == kNone)
        failAt(l, "$NodeData " + quoted(name) + " gives a value for node tag " + num(tag) +
                      ", which $Nodes does not define");
      for (int64_t c = 0; c < comps; ++c) {
        double v = binary_ ? readDouble("field value") : real("field value");
        f.values[static_cast<size_t>(idx) * comps + c] = static_cast<float>(v);
      }
      f.given[idx] = 1;
      tick(here());
    }
    if (binary_) leaveBinary();
    expectEnd("$EndNodeData");
  }

  // Steps over `n` entries of a data section whose fields tetspray does not keep: `per` bytes each
  // in a binary file (the size check is done), `tokens` numbers each in an ASCII one.
  void skipDataValues(uint64_t n, uint64_t per, uint64_t tokens) {
    if (binary_) {
      skipBytes(n * per, "field values");
      leaveBinary();
      return;
    }
    for (uint64_t i = 0; i < n * tokens; ++i) {
      std::string_view t = token("a field value");
      if (t[0] == '$') badToken(tok_, "a field value", "a number", t);
    }
  }

  PendingCellField& cellFieldFor(const std::string& name, int components, int64_t step,
                                 double time) {
    for (PendingCellField& f : cellFields_) {
      if (f.name != name) continue;
      if (f.step != step || f.components != components) {
        // A later time step: keep the last one read, as for $NodeData.
        ++f.steps;
        f.step = step;
        f.time = time;
        f.components = components;
        f.tags.clear();
        f.values.clear();
      }
      return f;  // same step again: another partition of the same data, appended
    }
    PendingCellField f;
    f.name = name;
    f.components = components;
    f.step = step;
    f.time = time;
    cellFields_.push_back(std::move(f));
    return cellFields_.back();
  }

  // $ElementData: "elementTag value ..." per entity (binary: int tag, doubles). The tags are
  // matched to the tets in finishCellFields(), so the section may come before $Elements.
  void readElementData() {
    DataHeader h = readDataHeader("$ElementData");
    const int64_t comps = h.ints[1];
    const uint64_t n = static_cast<uint64_t>(h.ints[2]);
    std::string name =
        h.name.empty() ? "cell_field" + num(cellFields_.size() + skippedFields_) : h.name;
    if (binary_) {
      text_.restOfLine();
      enterBinary();
    }
    const uint64_t per = binary_ ? 4 + 8 * static_cast<uint64_t>(comps) : 2 * (1 + comps);
    checkFits(n, per, here(), h.countAt, "$ElementData " + quoted(name), "values");
    if (comps != 1 && comps != 3) {
      ++skippedFields_;
      result_.stats.notes.push_back("skipped element data " + quoted(name) + ": " +
                                    std::to_string(comps) +
                                    " components per element (tetspray keeps 1- and 3-component "
                                    "cell fields)");
      skipDataValues(n, per, 1 + static_cast<uint64_t>(comps));
      expectEnd("$EndElementData");
      return;
    }
    PendingCellField& f = cellFieldFor(name, static_cast<int>(comps), h.ints[0], h.time);
    f.tags.reserve(f.tags.size() + n);
    f.values.reserve(f.values.size() + n * static_cast<uint64_t>(comps));
    Item item(this, "value", n);
    for (uint64_t i = 0; i < n; ++i) {
      item.at(i);
      const int64_t tag = binary_ ? readInt("element tag") : integer("element tag");
      f.tags.push_back(static_cast<uint64_t>(tag));
      for (int64_t c = 0; c < comps; ++c)
        f.values.push_back(
            static_cast<float>(binary_ ? readDouble("element value") : real("element value")));
      tick(here());
    }
    if (binary_) leaveBinary();
    expectEnd("$EndElementData");
  }

  // $ElementNodeData: "elementTag
  // numNodesPerElement value ...". Binary: int tag [, int count], doubles.
  void skipElementData(const std::string& section) {
    Loc at = tok_;
    DataHeader h = readDataHeader("$" + section);
    result_.stats.notes.push_back("skipped element data " + quoted(h.name) + " ($" + section +
                                  ": values per node of each element are not kept)");
    if (!binary_) {
      skipSection(section, at, /*note=*/false);
      return;
    }
    text_.restOfLine();
    enterBinary();
    const bool perNode = section == "ElementNodeData";
    const uint64_t comps = static_cast<uint64_t>(h.ints[1]);
    const uint64_t n = static_cast<uint64_t>(h.ints[2]);
    checkFits(n, 4 + (perNode ? 4 : 0) + 8 * comps, bin_.position(), h.countAt, "$" + section,
              "values");
    Item item(this, "value", n);
    for (uint64_t i = 0; i < n; ++i) {
      item.at(i);
      readInt("element tag");
      uint64_t mult = perNode ? static_cast<uint64_t>(nonNegativeInt("nodes per element")) : 1;
      Loc l = binLoc();
      checkFits(mult, 8 * comps, bin_.position(), l, "the entry", "nodes");
      skipBytes(8 * comps * mult, "element values");
    }
    leaveBinary();
    expectEnd("$End" + section);
  }

  // ---- Sections that are only stepped over -----------------------------------------------------

  // Whether readEntities() parses the section: 4.1 (either form) and 4.0 ASCII $Entities. 2.x
  // has no such sections, and 4.0's $PartitionedEntities is skipped (its tets are then labelled
  // by entity tag).
  bool readsEntities(bool partitioned) const {
    return layout_ == Layout::V41 || (layout_ == Layout::V40 && !partitioned);
  }

  // Values of $Entities / $PartitionedEntities, read as text or binary (4.1 binary writes them
  // binary, with ints for tags and size_t for counts).
  Loc entityLoc() const { return binary_ ? binLoc() : tok_; }
  int64_t entityInt(const char* what) { return binary_ ? readInt(what) : integer(what); }
  void entityReals(int n) {
    for (int k = 0; k < n; ++k) {
      if (binary_)
        readDouble("bounding box coordinate");
      else
        real("bounding box coordinate");
    }
  }
  // A count of ints to follow, checked against the rest of the file.
  uint64_t entityCount(const char* what, const char* noun, const char* section) {
    Loc l = entityLoc();
    uint64_t n = binary_ ? readSize(what) : count(what);
    if (!binary_) l = tok_;
    checkFits(n, binary_ ? 4 : 2, here(), l, section, noun);
    return n;
  }

  // The manual's layout: "numPoints numCurves numSurfaces numVolumes", then each entity: its
  // tag, [partitioned: parentDim parentTag numPartitions partitionTags...], its box (a point's is
  // X Y Z in 4.1, 6 values in 4.0), numPhysicalTags physicalTags..., [not points:
  // numBoundingEntities tags...]. Partitioned sections start with numPartitions and the ghost
  // entities (tag, partition pairs). Only the volumes are kept.
  void readEntities(bool partitioned) {
    const char* section = partitioned ? "$PartitionedEntities" : "$Entities";
    if (binary_) enterBinary();
    if (partitioned) {
      if (binary_)
        readSize("number of partitions");
      else
        count("number of partitions");
      uint64_t ghosts = entityCount("number of ghost entities", "ghost entities", section);
      for (uint64_t i = 0; i < 2 * ghosts; ++i) entityInt("ghost entity tag or partition");
      result_.stats.notes.push_back("the mesh is partitioned; its partitions are read as one mesh");
    }
    uint64_t counts[4];
    for (uint64_t& c : counts) c = entityCount("number of entities", "entities", section);
    for (int dim = 0; dim < 4; ++dim)
      for (uint64_t i = 0; i < counts[dim]; ++i) readEntity(dim, partitioned, section);
    if (binary_) leaveBinary();
    expectEnd(partitioned ? "$EndPartitionedEntities" : "$EndEntities");
  }

  void readEntity(int dim, bool partitioned, const char* section) {
    const int64_t tag = entityInt("entity tag");
    VolumeEntity e;
    if (partitioned) {
      entityInt("parent dimension");
      e.parent = entityInt("parent tag");
      const uint64_t parts = entityCount("number of partitions", "partition tags", section);
      for (uint64_t k = 0; k < parts; ++k) entityInt("partition tag");
    }
    entityReals(dim == 0 && layout_ == Layout::V41 ? 3 : 6);
    e.physicalCount = entityCount("number of physical tags", "physical tags", section);
    for (uint64_t k = 0; k < e.physicalCount; ++k) {
      const int64_t p = entityInt("physical tag");
      if (k == 0) e.physical = p;
    }
    if (dim > 0) {
      const uint64_t bounding =
          entityCount("number of bounding entities", "bounding entity tags", section);
      for (uint64_t k = 0; k < bounding; ++k) entityInt("bounding entity tag");
    }
    if (dim == 3) (partitioned ? partitionVolumes_ : volumes_)[tag] = e;
  }

  // Steps over a section tetspray does not read. ASCII content (all of an ASCII file, and the
  // sections the manual defines as ASCII in binary files) is skipped line by line up to the line
  // "$EndName". In a binary file, the layout of an unknown section is unknown, so its end is found
  // by searching for "$EndName": the manual delimits every section so, though binary data could in
  // principle contain those bytes; a note says so.
  void skipSection(const std::string& section, const Loc& at, bool note = true) {
    const std::string end = "$End" + section;
    const std::string shownSection = "$" + printable(section), shownEnd = quoted(end);
    static const char* const kAsciiInBinary[] = {"PhysicalNames", "InterpolationScheme"};
    bool ascii = !binary_;
    for (const char* s : kAsciiInBinary) ascii = ascii || section == s;
    bool searched = false;
    if (ascii) {
      while (true) {
        if (!text_.skipSpace())
          failAt(at,
                 "section " + shownSection + " has no " + shownEnd + " before the end of the file");
        splitLine(text_.restOfLine(), toks_);
        if (!toks_.empty() && toks_[0] == end) break;
        tick(text_.offset());
      }
    } else {
      size_t p = data_.find(end, text_.offset());
      if (p == std::string::npos)
        failAt(at,
               "section " + shownSection + " has no " + shownEnd + " before the end of the file");
      text_.seek(p + end.size());
      searched = true;
    }
    if (note && section != "PhysicalNames" && section != "Entities") {
      std::string s = "skipped section " + shownSection;
      if (searched) s += " (binary: its end was found by searching for " + shownEnd + ")";
      result_.stats.notes.push_back(s);
    }
  }

  // ---- Wrap-up -------------------------------------------------------------------------------

  void finish() {
    if (!haveNodes_) throw MeshIoError(name_ + ": no $Nodes section");
    if (!haveElements_) throw MeshIoError(name_ + ": no $Elements section");
    ReadStats& stats = result_.stats;
    // Gmsh writes the version with %g, so 4.0 appears as "4".
    stats.format = "gmsh " + (layout_ == Layout::V40 ? std::string("4.0") : versionText_) +
                   (binary_ ? " binary" : " ascii");
    if (swap_)
      stats.notes.push_back(
          "binary data is byte-swapped (written on a machine of the "
          "other endianness)");

    // "skipped 2048 triangles, 96 lines", largest group first.
    struct Group {
      std::string one, many;
      uint64_t count = 0;
      int order = 0;
    };
    std::vector<Group> groups;
    uint64_t skippedTotal = 0;
    for (const auto& [type, n] : skipped_) {
      ElementInfo info = elementInfo(type);
      Group g;
      g.order = static_cast<int>(info.family);
      if (info.nodes == 0) {
        g.one = "element of unknown type " + std::to_string(type);
        g.many = "elements of unknown type " + std::to_string(type);
      } else {
        g.one = kFamilyNames[g.order].one;
        g.many = kFamilyNames[g.order].many;
      }
      auto it = std::find_if(groups.begin(), groups.end(),
                             [&](const Group& o) { return o.many == g.many; });
      if (it == groups.end()) it = groups.insert(groups.end(), g);
      it->count += n;
      skippedTotal += n;
    }
    stats.skippedElements += skippedTotal;
    std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
      return a.count != b.count ? a.count > b.count : a.order < b.order;
    });
    std::string summary;
    for (const Group& g : groups) {
      if (!summary.empty()) summary += ", ";
      summary += num(g.count) + " " + (g.count == 1 ? g.one : g.many);
    }
    if (!summary.empty())
      stats.notes.push_back("skipped " + summary + " (tetspray keeps tetrahedra only)");
    for (const auto& [type, n] : higherOrderTets_)
      stats.notes.push_back(
          "kept the 4 corners of " + num(n) + " " + std::to_string(elementInfo(type).nodes) +
          "-node " + (n == 1 ? "tetrahedron" : "tetrahedra") + "; their other nodes are dropped");
    if (result_.mesh.tets.empty())
      throw MeshIoError(name_ + ": no tetrahedra in the file" +
                        (summary.empty() ? std::string() : " (only " + summary + ")") +
                        "; tetspray needs a tetrahedral volume mesh");

    const size_t nodes = nodeTags_.size();
    for (PendingField& f : fields_) {
      f.values.resize(static_cast<size_t>(f.components) * nodes, 0.0f);
      f.given.resize(nodes, 0);
      size_t given = 0;
      for (uint8_t g : f.given) given += g;
      if (f.steps > 1) {
        char time[32];
        std::snprintf(time, sizeof time, "%g", f.time);
        stats.notes.push_back("field " + quoted(f.name) + ": " + std::to_string(f.steps) +
                              " time steps in the file; kept the last one read (time step " +
                              std::to_string(f.step) + ", time " + time + ")");
      }
      if (given < nodes)
        stats.notes.push_back("field " + quoted(f.name) + " has values for " + num(given) + " of " +
                              num(nodes) + " nodes; the others are set to 0");
      Field out;
      out.name = f.name;
      out.components = f.components;
      out.values = std::move(f.values);
      result_.mesh.fields.push_back(std::move(out));
    }
    finishRegions();
    finishCellFields();
  }

  // The volume entity a 4.x tet's block names: a partition's entity first, else the model's.
  const VolumeEntity* volumeOf(int64_t entity) const {
    auto it = partitionVolumes_.find(entity);
    if (it != partitionVolumes_.end()) return &it->second;
    auto jt = volumes_.find(entity);
    return jt != volumes_.end() ? &jt->second : nullptr;
  }

  // Each tet's physical tag (0 for none), and whether any tet has one.
  bool physicalTags(std::vector<int64_t>& out) {
    const size_t nt = tetEntity_.size();
    out.assign(nt, 0);
    bool any = false;
    uint64_t none = 0, several = 0;
    for (size_t t = 0; t < nt; ++t) {
      int64_t p = tetPhysical_[t];
      if (layout_ != Layout::V2) {
        const VolumeEntity* e = volumeOf(tetEntity_[t]);
        p = e && e->physicalCount ? e->physical : kNoTag;
        several += e && e->physicalCount > 1;
      }
      // Gmsh writes 0 in 2.x for an element in no physical group.
      if (p == kNoTag || p == 0) {
        ++none;
        continue;
      }
      out[t] = p;
      any = true;
    }
    if (any && none)
      result_.stats.notes.push_back(num(none) + " of " + num(nt) +
                                    " tets are in no physical group: labelled 0 in gmsh:physical");
    if (any && several)
      result_.stats.notes.push_back(num(several) +
                                    " tets lie in volumes of several physical groups: labelled "
                                    "with the first in gmsh:physical");
    return any;
  }

  // The region set: physical tags where the tets have any, else their elementary entity tags.
  void finishRegions() {
    std::vector<int64_t> labels;
    if (physicalTags(labels)) {
      addRegionsChecked(result_, "gmsh:physical", labels, "gmsh:physical");
      return;
    }
    bool any = false;
    for (size_t t = 0; t < tetEntity_.size(); ++t) {
      int64_t e = tetEntity_[t];
      if (layout_ != Layout::V2) {
        auto it = partitionVolumes_.find(e);
        if (it != partitionVolumes_.end() && it->second.parent != kNoTag) e = it->second.parent;
      }
      labels[t] = e == kNoTag ? 0 : e;
      any = any || e != kNoTag;
    }
    if (any) addRegionsChecked(result_, "gmsh:geometrical", labels, "gmsh:geometrical");
  }

  // Matches the $ElementData values to the tets by element tag; tets without a value get 0.
  void finishCellFields() {
    if (cellFields_.empty()) return;
    const size_t nt = tetElementTags_.size();
    std::vector<std::pair<uint64_t, uint32_t>> byTag(nt);
    for (size_t t = 0; t < nt; ++t) byTag[t] = {tetElementTags_[t], static_cast<uint32_t>(t)};
    std::sort(byTag.begin(), byTag.end());
    ReadStats& stats = result_.stats;
    for (PendingCellField& f : cellFields_) {
      const size_t c = static_cast<size_t>(f.components);
      std::vector<float> values(nt * c, 0.0f);
      std::vector<uint8_t> given(nt, 0);
      uint64_t others = 0;
      for (size_t j = 0; j < f.tags.size(); ++j) {
        auto range =
            std::equal_range(byTag.begin(), byTag.end(), std::make_pair(f.tags[j], 0u),
                             [](const auto& a, const auto& b) { return a.first < b.first; });
        others += range.first == range.second;
        for (auto it = range.first; it != range.second; ++it) {
          std::copy_n(f.values.begin() + j * c, c, values.begin() + it->second * c);
          given[it->second] = 1;
        }
      }
      size_t have = 0;
      for (uint8_t g : given) have += g;
      const std::string what = "cell field " + quoted(f.name);
      if (f.steps > 1) {
        char time[32];
        std::snprintf(time, sizeof time, "%g", f.time);
        stats.notes.push_back(what + ": " + std::to_string(f.steps) +
                              " time steps in the file; kept the last one read (time step " +
                              std::to_string(f.step) + ", time " + time + ")");
      }
      if (others)
        stats.notes.push_back(what + ": " + num(others) +
                              " values for elements that are not tetrahedra ignored");
      if (have < nt)
        stats.notes.push_back(what + " has values for " + num(have) + " of " + num(nt) +
                              " tets; the others are set to 0");
      addCellField(result_, f.name, f.components, std::move(values));
    }
  }

  const std::string& name_;
  std::string_view data_;
  TextCursor text_;
  ByteCursor bin_;
  ReadResult& result_;
  const ProgressFn& progress_;
  size_t nextProgress_ = 0;

  Layout layout_ = Layout::V41;
  std::string versionText_;
  bool binary_ = false;
  bool swap_ = false;
  int sizeT_ = 8;
  Loc tok_;  // the last token read as text

  const char* itemKind_ = nullptr;
  uint64_t itemIndex_ = 0, itemCount_ = 0;

  bool haveNodes_ = false, haveElements_ = false;
  std::vector<uint64_t> nodeTags_;  // per node index
  bool useDense_ = true;
  std::vector<uint32_t> dense_;
  std::unordered_map<uint64_t, uint32_t> sparse_;

  std::vector<std::string_view> toks_;
  uint64_t nodeBuf_[128] = {};  // the largest listed element type has 125 nodes
  uint32_t nodeIdx_[4] = {};
  std::map<int64_t, uint64_t> skipped_;          // element type -> count
  std::map<int64_t, uint64_t> higherOrderTets_;  // element type -> count
  std::vector<PendingField> fields_;
  size_t skippedFields_ = 0;

  // Per tet, in tet order: its element tag (for $ElementData) and the tags $Elements gives it.
  std::vector<uint64_t> tetElementTags_;
  std::vector<int64_t> tetPhysical_;  // 2.x: the first tag; kNoTag without
  std::vector<int64_t> tetEntity_;    // 2.x: the second tag; 4.x: the block's entity tag
  std::map<int64_t, VolumeEntity> volumes_, partitionVolumes_;  // by entity tag
  std::vector<PendingCellField> cellFields_;
};

}  // namespace

void readGmsh(const std::string& name, const std::string& data, ReadResult& result,
              const ProgressFn& progress) {
  GmshReader(name, data, result, progress).read();
}

}  // namespace tetspray::io
