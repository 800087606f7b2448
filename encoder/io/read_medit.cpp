// medit / libMeshb ASCII .mesh reader.
//
// Format (P. Frey, "MEDIT: an interactive mesh visualization software", INRIA RT-0253, appendix
// on the .mesh file; libMeshb keyword table): free-format tokens, '#' comments,
//   MeshVersionFormatted <1|2>     (2 = double precision; the ASCII text is the same)
//   Dimension <3>                  (the value may sit on the next line)
//   Vertices <n>      then n rows "x y z ref"
//   Tetrahedra <n>    then n rows "v1 v2 v3 v4 ref", 1-based vertex numbers
//   ... other sections "<Keyword> <n>" followed by n rows of a width fixed by the keyword ...
//   End               (optional; many writers omit it)
// Only the vertices and tetrahedra are kept, with each tet's reference number (its region label in
// libMeshb's int, so int32) as the region set "medit:ref"; vertex references and the other
// elements are dropped. A section whose keyword is unknown cannot be skipped, because its row width
// is unknown, so it is an error.
#include <algorithm>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "encoder/io/mesh_io.h"
#include "encoder/io/quote.h"
#include "encoder/io/text_cursor.h"

namespace tetspray::io {

namespace {

// Sections skipped by row width (values per row, including the trailing reference where the
// keyword has one). `element` marks the ones counted in ReadStats::skippedElements.
struct SkippedSection {
  const char* keyword;
  int width;
  bool element;
};

constexpr SkippedSection kSkipped[] = {
    {"Edges", 3, true},
    {"Triangles", 4, true},
    {"Quadrilaterals", 5, true},
    {"Pyramids", 6, true},
    {"Prisms", 7, true},
    {"Hexahedra", 9, true},
    {"EdgesP2", 4, true},
    {"TrianglesP2", 7, true},
    {"QuadrilateralsQ2", 10, true},
    {"HexahedraQ2", 28, true},
    {"Corners", 1, false},
    {"Ridges", 1, false},
    {"RequiredVertices", 1, false},
    {"RequiredEdges", 1, false},
    {"RequiredTriangles", 1, false},
    {"RequiredQuadrilaterals", 1, false},
    {"RequiredTetrahedra", 1, false},
    {"RequiredHexahedra", 1, false},
    {"Normals", 3, false},
    {"Tangents", 3, false},
    {"NormalAtVertices", 2, false},
    {"NormalAtTriangleVertices", 3, false},
    {"NormalAtQuadrilateralVertices", 3, false},
    {"TangentAtVertices", 2, false},
    {"TangentAtEdges", 3, false},
};

// Throws unless `count` rows of `width` values could fit in what is left of the file (each value
// needs at least one character and a separator).
void checkCountFits(TextCursor& cur, uint64_t count, uint64_t width, std::string_view section) {
  uint64_t remaining = cur.size() - cur.offset();
  uint64_t maxRows = (remaining + 1) / (2 * width);
  if (count > maxRows)
    cur.fail("section " + std::string(section) + " declares " + std::to_string(count) +
             " rows, but the rest of the file (" + std::to_string(remaining) +
             " bytes) can hold at most " + std::to_string(maxRows));
}

void checkRowStart(TextCursor& cur, uint64_t row, uint64_t count, std::string_view section) {
  if (cur.atEnd())
    cur.fail("the file ends after " + std::to_string(row) + " of the " + std::to_string(count) +
             " rows of section " + std::string(section));
}

int32_t tetReference(TextCursor& cur) {
  int64_t ref = cur.integer("the element reference");
  if (ref < INT32_MIN || ref > INT32_MAX)
    cur.fail("element reference " + std::to_string(ref) + " does not fit a 32-bit int");
  return static_cast<int32_t>(ref);
}

}  // namespace

void readMedit(const std::string& name, const std::string& data, ReadResult& result,
               const ProgressFn& progress) {
  TetMesh& mesh = result.mesh;
  ReadStats& stats = result.stats;
  TextCursor cur(name, data, '#');
  const double total = data.empty() ? 1.0 : static_cast<double>(data.size());
  size_t nextProgress = 0;
  auto tick = [&]() {
    if (progress && cur.offset() >= nextProgress) {
      progress(static_cast<double>(cur.offset()) / total);
      nextProgress = cur.offset() + data.size() / 50 + 1;
    }
  };

  std::string_view first = cur.peek();
  if (first == "MFEM")
    cur.fail("this is an MFEM mesh of a kind tetspray does not read (only 'MFEM mesh v1.x')");
  if (!equalsIgnoreCase(first, "MeshVersionFormatted"))
    cur.fail("expected 'MeshVersionFormatted' (a medit .mesh file), got " +
             (first.empty() ? std::string("end of file") : quoted(first)));

  int64_t version = 0, dimension = 0;
  bool haveVertices = false, haveTets = false;
  std::vector<std::string> sectionsSeen;
  // Tetrahedra may come before Vertices; then their indices are checked at the end.
  uint64_t maxVertexRef = 0;
  size_t maxVertexRefLine = 0;
  std::vector<int32_t> tetRefs;  // one per tet, of every tet section

  auto readTets = [&](std::string_view keyword, size_t nodes) {
    uint64_t count = cur.unsignedInteger("the number of tetrahedra");
    checkCountFits(cur, count, nodes + 1, keyword);
    const uint64_t nv = mesh.positions.size();
    size_t start = mesh.tets.size();
    mesh.tets.resize(start + count);
    for (uint64_t i = 0; i < count; ++i) {
      checkRowStart(cur, i, count, keyword);
      Tet& t = mesh.tets[start + i];
      for (size_t k = 0; k < nodes; ++k) {
        int64_t v = cur.integer("a vertex number");
        if (v < 1 || (haveVertices && static_cast<uint64_t>(v) > nv) || v > 0xFFFFFFFFll)
          cur.fail(std::string(keyword) + " row " + std::to_string(i + 1) + " names vertex " +
                   std::to_string(v) + ", but vertices are numbered 1.." +
                   (haveVertices ? std::to_string(nv) : std::string("<count>")));
        if (static_cast<uint64_t>(v) > maxVertexRef) {
          maxVertexRef = static_cast<uint64_t>(v);
          maxVertexRefLine = cur.line();
        }
        if (k < 4) t[k] = static_cast<uint32_t>(v - 1);
      }
      tetRefs.push_back(tetReference(cur));
      if ((i & 1023) == 0) tick();
    }
    haveTets = true;
  };

  while (!cur.atEnd()) {
    const size_t keywordLine = cur.line();
    std::string_view keyword = cur.token("a section keyword");
    std::string kw(keyword);
    sectionsSeen.push_back(kw);
    if (equalsIgnoreCase(keyword, "End")) break;
    if (equalsIgnoreCase(keyword, "MeshVersionFormatted")) {
      version = cur.integer("the mesh version");
      // Versions 3 and 4 only widen integers in the binary .meshb form.
      if (version < 1 || version > 4)
        cur.fail("unsupported MeshVersionFormatted " + std::to_string(version) +
                 " (expected 1 or 2)");
    } else if (equalsIgnoreCase(keyword, "Dimension")) {
      dimension = cur.integer("the dimension");
      if (dimension != 3)
        cur.fail("Dimension " + std::to_string(dimension) +
                 ": only 3D medit meshes hold tetrahedra");
    } else if (equalsIgnoreCase(keyword, "Vertices")) {
      if (dimension != 3) cur.fail("the Vertices section comes before 'Dimension 3'");
      if (haveVertices) cur.fail("a second Vertices section");
      uint64_t count = cur.unsignedInteger("the number of vertices");
      checkCountFits(cur, count, 4, "Vertices");
      if (count > 0xFFFFFFFEull) cur.fail("too many vertices (" + std::to_string(count) + ")");
      mesh.positions.resize(count);
      for (uint64_t i = 0; i < count; ++i) {
        checkRowStart(cur, i, count, "Vertices");
        Vec3& p = mesh.positions[i];
        p[0] = cur.real("the x coordinate");
        p[1] = cur.real("the y coordinate");
        p[2] = cur.real("the z coordinate");
        cur.integer("the vertex reference");
        if ((i & 1023) == 0) tick();
      }
      haveVertices = true;
      if (maxVertexRef > count)
        throw MeshIoError(name + ":" + std::to_string(maxVertexRefLine) +
                          ": a tetrahedron names vertex " + std::to_string(maxVertexRef) +
                          ", but the Vertices section (line " + std::to_string(keywordLine) +
                          ") numbers its vertices 1.." + std::to_string(count));
    } else if (equalsIgnoreCase(keyword, "Tetrahedra")) {
      readTets("Tetrahedra", 4);
    } else if (equalsIgnoreCase(keyword, "TetrahedraP2")) {
      // Quadratic tets: 4 corners, then 6 mid-edge vertices; the corners are kept.
      readTets("TetrahedraP2", 10);
      stats.notes.push_back("TetrahedraP2: only the 4 corner vertices of each tet are kept");
    } else {
      const SkippedSection* section = nullptr;
      for (const SkippedSection& s : kSkipped)
        if (equalsIgnoreCase(keyword, s.keyword)) section = &s;
      if (!section)
        throw MeshIoError(name + ":" + std::to_string(keywordLine) + ": unknown medit section " +
                          quoted(kw) + " (its row width is unknown, so it cannot be skipped)");
      uint64_t count = cur.unsignedInteger("the number of rows");
      checkCountFits(cur, count, static_cast<uint64_t>(section->width), keyword);
      for (uint64_t i = 0; i < count; ++i) {
        checkRowStart(cur, i, count, kw);
        // Every value must be a number, so that a wrong row width shows up as an error at the
        // next keyword instead of silently misreading the rest of the file.
        for (int k = 0; k < section->width; ++k) cur.real("a value");
        if ((i & 1023) == 0) tick();
      }
      if (section->element) stats.skippedElements += count;
    }
  }

  if (version == 0) cur.fail("no MeshVersionFormatted line");
  if (!haveVertices || !haveTets) {
    std::string seen;
    // Named once each, and only the first few: a broken file can repeat a keyword endlessly.
    std::vector<std::string> names;
    for (const std::string& s : sectionsSeen)
      if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
    for (size_t i = 0; i < names.size() && i < 8; ++i)
      seen += (seen.empty() ? "" : ", ") + printable(names[i]);
    if (names.size() > 8) seen += ", ...";
    throw MeshIoError(name + ": no " + std::string(haveVertices ? "Tetrahedra" : "Vertices") +
                      " section (the file has: " + (seen.empty() ? "nothing" : seen) + ")");
  }
  mesh.regions.push_back({"medit:ref", std::move(tetRefs)});
  stats.format = "medit .mesh ascii (version " + std::to_string(version) + ")";
}

}  // namespace tetspray::io
