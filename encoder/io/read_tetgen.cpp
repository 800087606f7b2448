// TetGen .node/.ele reader.
//
// Format (TetGen 1.5 user manual, section 5.2 "File formats", .node and .ele):
//   .node: "<#points> <dimension (3)> <#attributes> <boundary markers (0 or 1)>", then one line
//          per point "<index> <x> <y> <z> [attributes] [boundary marker]".
//   .ele:  "<#tetrahedra> <nodes per tet (4 or 10)> <#region attributes>", then one line per tet
//          "<index> <node> <node> <node> <node> [6 more nodes] [attributes]". The attributes are
//          kept per tet (addTetAttributes below).
// '#' starts a comment running to the end of the line. Indices start at 0 or 1; like TetGen
// (tetgenio::load_node_call), the first point's index decides, and every node reference in the
// .ele file uses the same base. TetGen's own reader is line based, so this one is too: a row with
// too few or too many values is reported on its own line instead of shifting every later row.
//
// tetspray's writer (write_tetgen.cpp) adds a comment line before the header,
//   # tetspray-fields: <name>:<components> <name>:<components> ...
// naming the fields that the point attributes hold, in order, so that vector fields and field
// names survive a write/read round trip, and, in the .ele file when it writes a region attribute,
//   # tetspray-region: <name>
// naming the region set that attribute holds. Names are percent-encoded (see write_tetgen.cpp).
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "encoder/io/mesh_io.h"
#include "encoder/io/quote.h"
#include "encoder/io/text_cursor.h"

namespace tetspray::io {

namespace {

// More attributes than this per point or per tet is surely a corrupt header, and a limit keeps
// the per-row token count from overflowing in the size checks below.
constexpr uint64_t kMaxAttributes = 65536;

[[noreturn]] void failAt(const std::string& name, size_t line, const std::string& message) {
  throw MeshIoError(name + ":" + std::to_string(line) + ": " + message);
}

// One data line: its number and its whitespace-separated values (comment removed).
struct Row {
  size_t line = 0;
  std::vector<std::string_view> tokens;
};

void splitTokens(std::string_view text, std::vector<std::string_view>& out) {
  out.clear();
  size_t hash = text.find('#');
  if (hash != std::string_view::npos) text = text.substr(0, hash);
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' ||
                               text[i] == '\f' || text[i] == '\v'))
      ++i;
    size_t start = i;
    while (i < text.size() && !(text[i] == ' ' || text[i] == '\t' || text[i] == '\r' ||
                                text[i] == '\f' || text[i] == '\v'))
      ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
}

// Reads the next non-blank, non-comment line into `row`; false at end of input.
bool nextRow(TextCursor& cur, Row& row) {
  if (!cur.skipSpace()) return false;
  row.line = cur.line();
  splitTokens(cur.restOfLine(), row.tokens);
  return true;
}

int64_t rowInteger(const std::string& name, const Row& row, size_t i, const char* what) {
  int64_t v;
  if (!parseInt64(row.tokens[i], v))
    failAt(name, row.line,
           std::string("expected ") + what + " (an integer), got " + quoted(row.tokens[i]));
  return v;
}

double rowReal(const std::string& name, const Row& row, size_t i, const char* what) {
  double v;
  if (!parseDouble(row.tokens[i], v))
    failAt(name, row.line,
           std::string("expected ") + what + " (a number), got " + quoted(row.tokens[i]));
  return v;
}

// Throws unless `count` rows of at least `tokensPerRow` one-character values could fit in the
// `remaining` bytes (each value needs a character and a separator), so a corrupt count is an
// error instead of a huge allocation.
void checkCountFits(const std::string& name, size_t line, uint64_t count, uint64_t tokensPerRow,
                    uint64_t remaining, const char* what) {
  uint64_t bytesPerRow = 2 * tokensPerRow;
  if (count > (remaining + 1) / bytesPerRow)
    failAt(name, line,
           "the header declares " + std::to_string(count) + " " + what + ", but the rest of the " +
               "file (" + std::to_string(remaining) + " bytes) can hold at most " +
               std::to_string((remaining + 1) / bytesPerRow));
}

// Calls `progress` with the fraction of both files consumed, about every 2%.
class Progress {
 public:
  Progress(const ProgressFn& fn, uint64_t total) : fn_(fn), total_(total ? total : 1) {}
  void at(uint64_t consumed) {
    if (!fn_ || consumed < next_) return;
    fn_(static_cast<double>(consumed) / static_cast<double>(total_));
    next_ = consumed + total_ / 50 + 1;
  }

 private:
  const ProgressFn& fn_;
  uint64_t total_;
  uint64_t next_ = 0;
};

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool percentDecode(std::string_view s, std::string& out) {
  out.clear();
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '%') {
      out += s[i];
      continue;
    }
    if (i + 2 >= s.size()) return false;
    int hi = hexValue(s[i + 1]), lo = hexValue(s[i + 2]);
    if (hi < 0 || lo < 0) return false;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return true;
}

struct FieldSpec {
  std::string name;
  int components = 1;
};

// Finds "# tetspray-fields: ..." among the comment lines before the first point row and parses
// it. Returns false (with `problem` set when the comment exists but is malformed) otherwise.
bool findFieldComment(std::string_view data, std::vector<FieldSpec>& specs, size_t& commentLine,
                      std::string& problem) {
  static constexpr std::string_view kTag = "tetspray-fields:";
  size_t pos = 0, line = 1;
  int dataLines = 0;  // header and first point row end the search
  while (pos < data.size() && dataLines < 2) {
    size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) end = data.size();
    std::string_view text = data.substr(pos, end - pos);
    size_t first = text.find_first_not_of(" \t\r");
    if (first != std::string_view::npos) {
      if (text[first] != '#') {
        ++dataLines;
        // A comment may follow the header's values on the same line.
        size_t hash = text.find('#', first);
        text = hash == std::string_view::npos ? std::string_view() : text.substr(hash);
        first = 0;
      }
      if (!text.empty()) {
        std::string_view body = text.substr(first + 1);
        size_t b = body.find_first_not_of(" \t");
        if (b != std::string_view::npos && body.substr(b, kTag.size()) == kTag) {
          commentLine = line;
          std::vector<std::string_view> items;
          splitTokens(body.substr(b + kTag.size()), items);
          specs.clear();
          for (std::string_view item : items) {
            size_t colon = item.rfind(':');
            FieldSpec spec;
            std::string_view count =
                colon == std::string_view::npos ? std::string_view() : item.substr(colon + 1);
            if (count != "1" && count != "3") {
              problem = "entry " + quoted(item) + " is not <name>:<1 or 3>";
              return false;
            }
            spec.components = item[colon + 1] - '0';
            if (!percentDecode(item.substr(0, colon), spec.name)) {
              problem = "entry " + quoted(item) + " has a bad percent escape";
              return false;
            }
            for (const FieldSpec& s : specs)
              if (s.name == spec.name) {
                problem = "field " + quoted(spec.name) + " is named twice";
                return false;
              }
            specs.push_back(std::move(spec));
          }
          return true;
        }
      }
    }
    pos = end + 1;
    ++line;
  }
  return false;
}

// The name in a "# tetspray-region: <name>" comment before the .ele header, or "" when there is
// none (or its name is badly escaped).
std::string regionComment(std::string_view data) {
  static constexpr std::string_view kTag = "tetspray-region:";
  size_t pos = 0;
  while (pos < data.size()) {
    size_t end = data.find('\n', pos);
    if (end == std::string_view::npos) end = data.size();
    std::string_view text = data.substr(pos, end - pos);
    const size_t first = text.find_first_not_of(" \t\r");
    if (first != std::string_view::npos) {
      if (text[first] != '#') return "";  // the header: no comment before it
      std::string_view body = text.substr(first + 1);
      const size_t b = body.find_first_not_of(" \t");
      if (b != std::string_view::npos && body.substr(b, kTag.size()) == kTag) {
        std::vector<std::string_view> tokens;  // the writer's escapes leave no '#' or blank
        splitTokens(body.substr(b + kTag.size()), tokens);
        std::string name;
        if (tokens.size() == 1 && percentDecode(tokens[0], name)) return name;
        return "";
      }
    }
    pos = end + 1;
  }
  return "";
}

// The .ele attributes: the first is the region attribute TetGen's -A writes, named by a
// tetspray-region comment or "tetgen:region", any further ones "tetgen:attribute_<k>". A column of
// integers becomes region labels; TetGen stores attributes as doubles, so a column that is not all
// int32 values becomes a cell field instead.
void addTetAttributes(const std::vector<std::vector<double>>& attributes,
                      const std::string& firstName, ReadResult& result) {
  for (size_t k = 0; k < attributes.size(); ++k) {
    const std::vector<double>& a = attributes[k];
    std::string name = k == 0 ? firstName : "tetgen:attribute_" + std::to_string(k);
    bool integral = true;
    for (double v : a)
      integral = integral && v >= INT32_MIN && v <= INT32_MAX && v == std::floor(v);
    if (integral) {
      result.mesh.regions.push_back({name, std::vector<int32_t>(a.begin(), a.end())});
    } else {
      result.stats.notes.push_back("tet attribute " + std::to_string(k) +
                                   " holds non-integer values: kept as the cell field " +
                                   quoted(name));
      result.mesh.cellFields.push_back({name, 1, std::vector<float>(a.begin(), a.end())});
    }
  }
}

}  // namespace

void readTetGen(const std::string& nodeName, const std::string& nodeData,
                const std::string& eleName, const std::string& eleData, ReadResult& result,
                const ProgressFn& progress) {
  TetMesh& mesh = result.mesh;
  ReadStats& stats = result.stats;
  Progress prog(progress, nodeData.size() + eleData.size());
  Row row;

  // ---- .node header ----
  TextCursor node(nodeName, nodeData, '#');
  if (!nextRow(node, row)) failAt(nodeName, node.line(), "empty file: expected the .node header");
  const size_t headerLine = row.line;
  if (row.tokens.size() > 4)
    failAt(nodeName, row.line,
           "expected the .node header '<#points> <dimension> <#attributes> <#markers>', got " +
               std::to_string(row.tokens.size()) + " values");
  // Missing trailing header values take TetGen's defaults (dimension 3, no attributes, no
  // markers), as in tetgenio::load_node.
  int64_t pointCount = rowInteger(nodeName, row, 0, "the number of points");
  int64_t dim = row.tokens.size() > 1 ? rowInteger(nodeName, row, 1, "the dimension") : 3;
  int64_t attrCount =
      row.tokens.size() > 2 ? rowInteger(nodeName, row, 2, "the number of point attributes") : 0;
  int64_t markerFlag =
      row.tokens.size() > 3 ? rowInteger(nodeName, row, 3, "the boundary marker flag") : 0;
  if (pointCount < 0)
    failAt(nodeName, row.line, "negative number of points " + std::to_string(pointCount));
  if (dim != 3)
    failAt(nodeName, row.line,
           "dimension " + std::to_string(dim) + ": only 3D .node files hold tetrahedral meshes");
  if (attrCount < 0 || static_cast<uint64_t>(attrCount) > kMaxAttributes)
    failAt(nodeName, row.line,
           "bad number of point attributes " + std::to_string(attrCount) + " (expected 0.." +
               std::to_string(kMaxAttributes) + ")");
  if (markerFlag != 0 && markerFlag != 1)
    failAt(nodeName, row.line,
           "the boundary marker flag must be 0 or 1, got " + std::to_string(markerFlag));
  const uint64_t nv = static_cast<uint64_t>(pointCount);
  const size_t na = static_cast<size_t>(attrCount);
  const bool markers = markerFlag == 1;
  const size_t pointTokens = 4 + na + (markers ? 1 : 0);
  checkCountFits(nodeName, headerLine, nv, pointTokens, nodeData.size() - node.offset(), "points");
  if (nv > 0xFFFFFFFEull)
    failAt(nodeName, headerLine, "too many points (" + std::to_string(nv) + ")");

  // Point attributes become fields: grouped and named as the tetspray-fields comment says when
  // it matches the attribute count, else one scalar field "attribute_<k>" per attribute.
  std::vector<FieldSpec> specs;
  size_t commentLine = 0;
  std::string problem;
  bool haveSpecs = findFieldComment(nodeData, specs, commentLine, problem);
  if (!haveSpecs && !problem.empty())
    stats.notes.push_back(nodeName + ":" + std::to_string(commentLine) +
                          ": tetspray-fields comment ignored: " + problem);
  if (haveSpecs) {
    size_t total = 0;
    for (const FieldSpec& s : specs) total += static_cast<size_t>(s.components);
    if (total != na) {
      stats.notes.push_back(nodeName + ":" + std::to_string(commentLine) +
                            ": tetspray-fields comment describes " + std::to_string(total) +
                            " attribute values but the header declares " + std::to_string(na) +
                            "; attributes read as attribute_<k>");
      haveSpecs = false;
    }
  }
  if (!haveSpecs) {
    specs.assign(na, FieldSpec());
    for (size_t k = 0; k < na; ++k) specs[k].name = "attribute_" + std::to_string(k);
  }
  if (markers) {
    bool clash = false;
    for (const FieldSpec& s : specs) clash = clash || s.name == "boundary_marker";
    if (clash)
      failAt(nodeName, headerLine,
             "the file has boundary markers and also an attribute field named 'boundary_marker'");
  }

  mesh.positions.resize(nv);
  mesh.fields.clear();
  for (const FieldSpec& s : specs) {
    Field f;
    f.name = s.name;
    f.components = s.components;
    f.values.resize(nv * static_cast<uint64_t>(s.components));
    mesh.fields.push_back(std::move(f));
  }
  Field markerField;
  if (markers) {
    markerField.name = "boundary_marker";
    markerField.values.resize(nv);
  }

  // ---- .node points ----
  int64_t base = 0;
  for (uint64_t i = 0; i < nv; ++i) {
    if (!nextRow(node, row))
      failAt(nodeName, node.line(),
             "the file ends after " + std::to_string(i) + " of the " + std::to_string(nv) +
                 " points declared on line " + std::to_string(headerLine));
    if (row.tokens.size() != pointTokens)
      failAt(nodeName, row.line,
             "point row has " + std::to_string(row.tokens.size()) + " values, expected " +
                 std::to_string(pointTokens) + " (index, x, y, z, " + std::to_string(na) +
                 " attributes" + (markers ? ", boundary marker)" : ")"));
    int64_t index = rowInteger(nodeName, row, 0, "the point index");
    if (i == 0) {
      if (index != 0 && index != 1)
        failAt(nodeName, row.line,
               "the first point's index must be 0 or 1 (it sets the numbering base), got " +
                   std::to_string(index));
      base = index;
    } else if (index != base + static_cast<int64_t>(i)) {
      failAt(nodeName, row.line,
             "point index " + std::to_string(index) + " out of sequence, expected " +
                 std::to_string(base + static_cast<int64_t>(i)) +
                 " (points must be numbered consecutively)");
    }
    Vec3& p = mesh.positions[i];
    p[0] = rowReal(nodeName, row, 1, "the x coordinate");
    p[1] = rowReal(nodeName, row, 2, "the y coordinate");
    p[2] = rowReal(nodeName, row, 3, "the z coordinate");
    size_t t = 4;
    for (Field& f : mesh.fields)
      for (int c = 0; c < f.components; ++c)
        f.values[i * static_cast<uint64_t>(f.components) + static_cast<uint64_t>(c)] =
            static_cast<float>(rowReal(nodeName, row, t++, "a point attribute"));
    if (markers)
      markerField.values[i] =
          static_cast<float>(rowInteger(nodeName, row, t, "the boundary marker"));
    if ((i & 1023) == 0) prog.at(node.offset());
  }
  if (nextRow(node, row))
    failAt(nodeName, row.line,
           "unexpected data after the " + std::to_string(nv) + " points declared on line " +
               std::to_string(headerLine) + " (is the point count wrong?)");
  if (markers) mesh.fields.push_back(std::move(markerField));

  // ---- .ele header ----
  TextCursor ele(eleName, eleData, '#');
  if (!nextRow(ele, row)) failAt(eleName, ele.line(), "empty file: expected the .ele header");
  const size_t eleHeaderLine = row.line;
  if (row.tokens.size() > 3)
    failAt(eleName, row.line,
           "expected the .ele header '<#tetrahedra> <nodes per tet> <#attributes>', got " +
               std::to_string(row.tokens.size()) + " values");
  int64_t tetCount = rowInteger(eleName, row, 0, "the number of tetrahedra");
  int64_t corners = row.tokens.size() > 1 ? rowInteger(eleName, row, 1, "nodes per tet") : 4;
  int64_t regionCount =
      row.tokens.size() > 2 ? rowInteger(eleName, row, 2, "the number of region attributes") : 0;
  if (tetCount < 0)
    failAt(eleName, row.line, "negative number of tetrahedra " + std::to_string(tetCount));
  if (corners != 4 && corners != 10)
    failAt(eleName, row.line, "nodes per tet must be 4 or 10, got " + std::to_string(corners));
  if (regionCount < 0 || static_cast<uint64_t>(regionCount) > kMaxAttributes)
    failAt(eleName, row.line, "bad number of region attributes " + std::to_string(regionCount));
  const uint64_t nt = static_cast<uint64_t>(tetCount);
  const size_t npt = static_cast<size_t>(corners);
  const size_t tetTokens = 1 + npt + static_cast<size_t>(regionCount);
  checkCountFits(eleName, eleHeaderLine, nt, tetTokens, eleData.size() - ele.offset(),
                 "tetrahedra");
  if (npt == 10)
    stats.notes.push_back("10-node (quadratic) tets: only the 4 corner nodes are kept");

  // ---- .ele tetrahedra ----
  const int64_t firstNode = base, lastNode = base + static_cast<int64_t>(nv) - 1;
  const std::string range = nv == 0 ? std::string("there are no points")
                                    : "valid node indices are " + std::to_string(firstNode) + ".." +
                                          std::to_string(lastNode) + " (" + nodeName + ")";
  mesh.tets.resize(nt);
  std::vector<std::vector<double>> attributes(static_cast<size_t>(regionCount));
  for (std::vector<double>& a : attributes) a.resize(nt);
  const uint64_t nodeBytes = nodeData.size();
  for (uint64_t i = 0; i < nt; ++i) {
    if (!nextRow(ele, row))
      failAt(eleName, ele.line(),
             "the file ends after " + std::to_string(i) + " of the " + std::to_string(nt) +
                 " tetrahedra declared on line " + std::to_string(eleHeaderLine));
    if (row.tokens.size() != tetTokens)
      failAt(eleName, row.line,
             "tet row has " + std::to_string(row.tokens.size()) + " values, expected " +
                 std::to_string(tetTokens) + " (index, " + std::to_string(npt) + " nodes, " +
                 std::to_string(regionCount) + " attributes)");
    rowInteger(eleName, row, 0, "the tet index");
    for (size_t k = 0; k < npt; ++k) {
      int64_t v = rowInteger(eleName, row, 1 + k, "a node index");
      if (v < firstNode || v > lastNode)
        failAt(eleName, row.line, "node index " + std::to_string(v) + " out of range: " + range);
      if (k < 4) mesh.tets[i][k] = static_cast<uint32_t>(v - base);
    }
    for (size_t k = 0; k < static_cast<size_t>(regionCount); ++k)
      attributes[k][i] = rowReal(eleName, row, 1 + npt + k, "a region attribute");
    if ((i & 1023) == 0) prog.at(nodeBytes + ele.offset());
  }
  if (nextRow(ele, row))
    failAt(eleName, row.line,
           "unexpected data after the " + std::to_string(nt) + " tetrahedra declared on line " +
               std::to_string(eleHeaderLine) + " (is the tet count wrong?)");

  const std::string regionName = regionComment(eleData);
  addTetAttributes(attributes, regionName.empty() ? "tetgen:region" : regionName, result);
  if (progress) progress(1.0);
  stats.format = std::string("tetgen .node/.ele (") + (base == 0 ? "0" : "1") + "-based)";
}

}  // namespace tetspray::io
