// MFEM mesh v1.0 / v1.1 / v1.2 reader (straight meshes only).
//
// Format (MFEM documentation, "MFEM mesh formats", https://mfem.org/mesh-formats/, and
// Mesh::ReadMFEMMesh in mfem/mesh/mesh_readers.cpp):
//   MFEM mesh v1.0
//   dimension
//   3
//   elements
//   <n>
//   <attribute> <geometry> <vertex ids ...>     (n rows, 0-based ids)
//   boundary
//   <n>
//   <attribute> <geometry> <vertex ids ...>
//   vertices
//   <n>
//   <space dimension>
//   <coordinates ...>                           (n rows)
// Geometry types (mfem/fem/geom.hpp): 0 point, 1 segment, 2 triangle, 3 square,
// 4 tetrahedron, 5 cube, 6 prism, 7 pyramid. Lines starting with '#' are comments. v1.1 differs
// only by optional nonconforming-refinement sections (vertex_parents, coarse_elements); v1.2 may
// end with "mfem_mesh_end". A curved mesh has "nodes" followed by a FiniteElementSpace and a
// GridFunction in place of the vertex coordinates. Each tet's attribute (MFEM's material id, an
// int) is kept as the region set "mfem:attribute".
#include <cstdint>
#include <string>
#include <string_view>

#include "encoder/io/mesh_io.h"
#include "encoder/io/quote.h"
#include "encoder/io/text_cursor.h"

namespace tetspray::io {

namespace {

constexpr int kTetrahedron = 4;

// Vertex count per geometry type, or -1 for an unknown type.
int verticesOf(int64_t geometry) {
  static constexpr int kCounts[] = {1, 2, 3, 4, 4, 8, 6, 5};
  return geometry >= 0 && geometry < 8 ? kCounts[geometry] : -1;
}

void checkCountFits(TextCursor& cur, uint64_t count, uint64_t valuesPerRow, const char* what) {
  uint64_t remaining = cur.size() - cur.offset();
  uint64_t maxRows = (remaining + 1) / (2 * valuesPerRow);
  if (count > maxRows)
    cur.fail("declared " + std::to_string(count) + " " + what + ", but the rest of the file (" +
             std::to_string(remaining) + " bytes) can hold at most " + std::to_string(maxRows));
}

}  // namespace

void readMfem(const std::string& name, const std::string& data, ReadResult& result,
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

  // The header is a whole line; "MFEM NC mesh", "MFEM NURBS mesh" and later versions differ.
  std::string header(cur.restOfLine());
  while (!header.empty() && (header.back() == ' ' || header.back() == '\t')) header.pop_back();
  int version = 0;
  if (header == "MFEM mesh v1.0")
    version = 10;
  else if (header == "MFEM mesh v1.1")
    version = 11;
  else if (header == "MFEM mesh v1.2")
    version = 12;
  else
    throw MeshIoError(name + ":1: unsupported MFEM mesh header " + quoted(header) +
                      " (tetspray reads 'MFEM mesh v1.0', 'v1.1' and 'v1.2')");

  int64_t dimension = 0;
  bool haveElements = false, haveVertices = false;
  size_t elementsLine = 0;
  uint64_t maxVertexId = 0;  // the largest id a tet names, and where, for the check below
  size_t maxVertexIdLine = 0;
  std::vector<int32_t> attributes;  // per tet: MFEM's element attribute (material id)

  auto readElementRows = [&](const char* section, bool keep) {
    uint64_t count =
        cur.unsignedInteger(keep ? "the number of elements" : "the number of boundary elements");
    // The smallest row is "<attribute> 0 <id>".
    checkCountFits(cur, count, 3, keep ? "elements" : "boundary elements");
    for (uint64_t i = 0; i < count; ++i) {
      if (cur.atEnd())
        cur.fail("the file ends after " + std::to_string(i) + " of the " + std::to_string(count) +
                 " rows of section " + section);
      int64_t attribute = cur.integer("an element attribute");
      int64_t geometry = cur.integer("a geometry type");
      int nverts = verticesOf(geometry);
      if (nverts < 0)
        cur.fail("unknown MFEM geometry type " + std::to_string(geometry) +
                 " (expected 0..7, see mfem/fem/geom.hpp)");
      const bool tet = keep && geometry == kTetrahedron;
      if (tet && (attribute < INT32_MIN || attribute > INT32_MAX))
        cur.fail("element attribute " + std::to_string(attribute) + " does not fit a 32-bit int");
      Tet t{};
      for (int k = 0; k < nverts; ++k) {
        int64_t v = cur.integer("a vertex id");
        if (v < 0 || v > 0xFFFFFFFEll)
          cur.fail(std::string(section) + " row " + std::to_string(i + 1) + " names vertex " +
                   std::to_string(v) + " (ids are 0-based)");
        if (tet) {
          t[k] = static_cast<uint32_t>(v);
          if (static_cast<uint64_t>(v) >= maxVertexId) {
            maxVertexId = static_cast<uint64_t>(v);
            maxVertexIdLine = cur.line();
          }
        }
      }
      if (tet) {
        mesh.tets.push_back(t);
        attributes.push_back(static_cast<int32_t>(attribute));
      } else if (keep) {
        ++stats.skippedElements;
      }
      if ((i & 1023) == 0) tick();
    }
  };

  while (!cur.atEnd()) {
    const size_t keywordLine = cur.line();
    std::string keyword(cur.token("a section keyword"));
    if (keyword == "dimension") {
      dimension = cur.integer("the dimension");
      if (dimension != 3)
        cur.fail("MFEM mesh of dimension " + std::to_string(dimension) +
                 ": only dimension 3 (tetrahedral) meshes are supported");
    } else if (keyword == "elements") {
      if (dimension != 3) cur.fail("the elements section comes before 'dimension 3'");
      if (haveElements) cur.fail("a second elements section");
      elementsLine = keywordLine;
      readElementRows("elements", true);
      haveElements = true;
    } else if (keyword == "boundary") {
      readElementRows("boundary", false);
    } else if (keyword == "vertices") {
      if (haveVertices) cur.fail("a second vertices section");
      uint64_t count = cur.unsignedInteger("the number of vertices");
      cur.skipSpace();  // so that an error names the line of the next token
      if (cur.peek() == "nodes")
        cur.fail(
            "curved MFEM meshes ('nodes' with a FiniteElementSpace instead of vertex "
            "coordinates) are not supported");
      int64_t sdim = cur.integer("the space dimension");
      if (sdim != 3)
        cur.fail("vertices of space dimension " + std::to_string(sdim) +
                 ": only 3D coordinates are supported");
      checkCountFits(cur, count, 3, "vertices");
      mesh.positions.resize(count);
      for (uint64_t i = 0; i < count; ++i) {
        if (cur.atEnd())
          cur.fail("the file ends after " + std::to_string(i) + " of the " + std::to_string(count) +
                   " vertices declared on line " + std::to_string(keywordLine));
        Vec3& p = mesh.positions[i];
        p[0] = cur.real("the x coordinate");
        p[1] = cur.real("the y coordinate");
        p[2] = cur.real("the z coordinate");
        if ((i & 1023) == 0) tick();
      }
      haveVertices = true;
    } else if (keyword == "vertex_parents" || keyword == "coarse_elements") {
      cur.fail("nonconforming MFEM meshes (" + quoted(keyword) + ") are not supported");
    } else if (keyword == "nodes") {
      cur.fail("curved MFEM meshes ('nodes' with a FiniteElementSpace) are not supported");
    } else if (keyword == "mfem_mesh_end" && version == 12) {
      break;
    } else {
      throw MeshIoError(name + ":" + std::to_string(keywordLine) + ": unexpected " +
                        quoted(keyword) + " (expected dimension, elements, boundary or vertices)");
    }
  }

  if (!haveElements) throw MeshIoError(name + ": no elements section");
  if (!haveVertices) throw MeshIoError(name + ": no vertices section");
  if (mesh.positions.empty() && !mesh.tets.empty())
    throw MeshIoError(name + ":" + std::to_string(elementsLine) +
                      ": elements name vertices, but the vertices section is empty");
  if (!mesh.tets.empty() && maxVertexId >= mesh.positions.size())
    throw MeshIoError(name + ":" + std::to_string(maxVertexIdLine) + ": an element names vertex " +
                      std::to_string(maxVertexId) + ", but the vertices section declares " +
                      std::to_string(mesh.positions.size()) + " vertices (ids 0.." +
                      std::to_string(mesh.positions.size() - 1) + ")");
  mesh.regions.push_back({"mfem:attribute", std::move(attributes)});
  stats.format = "mfem mesh v1." + std::to_string(version % 10);
}

}  // namespace tetspray::io
