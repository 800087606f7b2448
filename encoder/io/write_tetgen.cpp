// TetGen .node/.ele writer (file formats as in the TetGen 1.5 user manual, section 5.2).
//
// .node: 0-based, "<#points> 3 <#attributes> 0", then "<index> x y z <attributes>". Coordinates
// are printed with %.17g, which round-trips every double exactly; field values with %.9g, which
// round-trips every float. Fields are flattened into point attributes, vertex-major, in field
// order, and a comment line before the header records how to regroup them:
//   # tetspray-fields: <name>:<components> ...
// Names are percent-encoded (%XX) for bytes that would break the comment's syntax: whitespace and
// other control bytes, '%', ':' and '#'. read_tetgen.cpp parses that comment.
// .ele: 0-based, "<#tets> 4 <0 or 1>", then "<index> n0 n1 n2 n3 [region]": the first region set,
// if the mesh has one, as TetGen's region attribute, named by a comment before the header,
//   # tetspray-region: <name>
// (percent-encoded as field names are). The format has no place for more region sets or for cell
// fields; they are not written.
#include <cstdio>
#include <string>

#include "encoder/io/mesh_io.h"

namespace tetspray::io {

namespace {

std::string percentEncode(const std::string& name) {
  static const char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (char ch : name) {
    unsigned char c = static_cast<unsigned char>(ch);
    if (c <= 0x20 || c == 0x7F || c == '%' || c == ':' || c == '#') {
      out += '%';
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += ch;
    }
  }
  return out;
}

void appendf(std::string& out, const char* format, double v) {
  char buf[64];
  int n = std::snprintf(buf, sizeof buf, format, v);
  out.append(buf, static_cast<size_t>(n));
}

}  // namespace

void writeTetGen(const TetMesh& mesh, std::string& nodeData, std::string& eleData) {
  const size_t nv = mesh.vertexCount();
  size_t attrs = 0;
  for (const Field& f : mesh.fields) {
    if ((f.components != 1 && f.components != 3) ||
        f.values.size() != static_cast<size_t>(f.components) * nv)
      throw MeshIoError("cannot write field '" + f.name + "': " + std::to_string(f.values.size()) +
                        " values with " + std::to_string(f.components) + " components for " +
                        std::to_string(nv) + " vertices");
    attrs += static_cast<size_t>(f.components);
  }

  nodeData.clear();
  nodeData.reserve(nv * (24 + 18 * 3 + 16 * attrs) + 64);
  if (!mesh.fields.empty()) {
    nodeData += "# tetspray-fields:";
    for (const Field& f : mesh.fields)
      nodeData += " " + percentEncode(f.name) + ":" + std::to_string(f.components);
    nodeData += '\n';
  }
  nodeData += std::to_string(nv) + " 3 " + std::to_string(attrs) + " 0\n";
  for (size_t i = 0; i < nv; ++i) {
    nodeData += std::to_string(i);
    for (int k = 0; k < 3; ++k) {
      nodeData += ' ';
      appendf(nodeData, "%.17g", mesh.positions[i][k]);
    }
    for (const Field& f : mesh.fields) {
      const size_t c = static_cast<size_t>(f.components);
      for (size_t j = 0; j < c; ++j) {
        nodeData += ' ';
        appendf(nodeData, "%.9g", static_cast<double>(f.values[i * c + j]));
      }
    }
    nodeData += '\n';
  }

  eleData.clear();
  eleData.reserve(mesh.tetCount() * 48 + 32);
  const CellLabels* region = mesh.regions.empty() ? nullptr : &mesh.regions[0];
  if (region && region->labels.size() != mesh.tetCount())
    throw MeshIoError("cannot write region labels '" + region->name +
                      "': " + std::to_string(region->labels.size()) + " labels for " +
                      std::to_string(mesh.tetCount()) + " tets");
  if (region) eleData += "# tetspray-region: " + percentEncode(region->name) + "\n";
  eleData += std::to_string(mesh.tetCount()) + (region ? " 4 1\n" : " 4 0\n");
  for (size_t t = 0; t < mesh.tetCount(); ++t) {
    eleData += std::to_string(t);
    for (uint32_t v : mesh.tets[t]) {
      eleData += ' ';
      eleData += std::to_string(v);
    }
    if (region) {
      eleData += ' ';
      eleData += std::to_string(region->labels[t]);
    }
    eleData += '\n';
  }
}

}  // namespace tetspray::io
