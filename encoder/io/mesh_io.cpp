// Format dispatch, whole-file I/O and the post-processing every reader shares.
#include "encoder/io/mesh_io.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "encoder/io/quote.h"

namespace tetspray::io {

MeshIoError::MeshIoError(const std::string& message)
    : std::runtime_error(printable(message, std::string::npos)) {}

namespace {

std::string extensionOf(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::string stemOf(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path;
  return path.substr(0, dot);
}

bool fileExists(const std::string& path) {
  return std::ifstream(path).good();
}

}  // namespace

Format formatFromPath(const std::string& path) {
  std::string ext = extensionOf(path);
  if (ext == "node" || ext == "ele") return Format::TetGen;
  if (ext == "mesh") return Format::Medit;  // readMesh() tells MFEM from medit by the first line
  if (ext == "msh") return Format::Gmsh;
  if (ext == "vtk") return Format::VtkLegacy;
  if (ext == "vtu") return Format::Vtu;
  if (ext.empty() && fileExists(path + ".node") && fileExists(path + ".ele")) return Format::TetGen;
  throw MeshIoError(path + ": unknown mesh format '." + ext +
                    "' (known: .node/.ele, .mesh, .msh, .vtk, .vtu)");
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshIoError(path + ": cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw MeshIoError(path + ": read error");
  return std::move(ss).str();
}

void writeFileAtomic(const std::string& path, const std::string& data) {
  std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw MeshIoError(path + ": cannot open '" + tmp + "' for writing");
    out.write(data.data(), static_cast<std::streamsize>(data.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw MeshIoError(path + ": write error (disk full?)");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw MeshIoError(path + ": cannot rename '" + tmp + "' into place");
  }
}

void finishMesh(const std::string& name, ReadResult& result) {
  TetMesh& m = result.mesh;
  const uint64_t nv = m.vertexCount();
  if (nv > 0xFFFFFFFEull)
    throw MeshIoError(name + ": too many vertices (" + std::to_string(nv) + ")");
  for (size_t i = 0; i < nv; ++i) {
    const Vec3& p = m.positions[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw MeshIoError(name + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const Tet& tet = m.tets[t];
    for (int k = 0; k < 4; ++k) {
      if (tet[k] >= nv)
        throw MeshIoError(name + ": tet " + std::to_string(t) + " names vertex " +
                          std::to_string(tet[k]) + " (0-based), but there are only " +
                          std::to_string(nv) + " vertices");
      for (int j = 0; j < k; ++j)
        if (tet[j] == tet[k])
          throw MeshIoError(name + ": tet " + std::to_string(t) + " names vertex " +
                            std::to_string(tet[k]) + " twice");
    }
  }
  for (const Field& f : m.fields) {
    if (f.components < 1 || f.values.size() != static_cast<uint64_t>(f.components) * nv)
      throw MeshIoError(name + ": field '" + f.name + "' has " + std::to_string(f.values.size()) +
                        " values, expected " + std::to_string(f.components) + " x " +
                        std::to_string(nv));
  }
  const uint64_t nt = m.tetCount();
  for (const Field& f : m.cellFields)
    if (f.components < 1 || f.values.size() != static_cast<uint64_t>(f.components) * nt)
      throw MeshIoError(name + ": cell field '" + f.name + "' has " +
                        std::to_string(f.values.size()) + " values, expected " +
                        std::to_string(f.components) + " x " + std::to_string(nt) + " tets");
  for (const CellLabels& r : m.regions)
    if (r.labels.size() != nt)
      throw MeshIoError(name + ": region labels '" + r.name + "' have " +
                        std::to_string(r.labels.size()) + " values, expected one per tet (" +
                        std::to_string(nt) + ")");
  for (std::string& note : result.stats.notes) note = printable(note, std::string::npos);
  result.stats.flippedTets += fixOrientation(m);
  result.stats.droppedVertices += dropUnreferencedVertices(m);
}

ReadResult readMesh(const std::string& path, Format format, const ProgressFn& progress) {
  if (format == Format::Auto) format = formatFromPath(path);
  ReadResult result;
  if (format == Format::TetGen) {
    std::string ext = extensionOf(path);
    std::string stem = (ext == "node" || ext == "ele") ? stemOf(path) : path;
    std::string nodePath = stem + ".node", elePath = stem + ".ele";
    std::string nodeData = readFile(nodePath), eleData = readFile(elePath);
    readTetGen(nodePath, nodeData, elePath, eleData, result, progress);
    finishMesh(elePath, result);
    return result;
  }
  std::string data = readFile(path);
  switch (format) {
    case Format::Medit:
    case Format::Mfem:
      if (data.compare(0, 9, "MFEM mesh") == 0)
        readMfem(path, data, result, progress);
      else
        readMedit(path, data, result, progress);
      break;
    case Format::Gmsh:
      readGmsh(path, data, result, progress);
      break;
    case Format::VtkLegacy:
      readVtkLegacy(path, data, result, progress);
      break;
    case Format::Vtu:
      readVtu(path, data, result, progress);
      break;
    default:
      break;
  }
  finishMesh(path, result);
  if (progress) progress(1.0);
  return result;
}

void writeMesh(const std::string& path, const TetMesh& mesh) {
  std::string ext = extensionOf(path);
  if (ext == "vtu") {
    writeFileAtomic(path, writeVtu(mesh));
  } else if (ext == "node" || ext == "ele" || ext.empty()) {
    std::string stem = ext.empty() ? path : stemOf(path);
    std::string node, ele;
    writeTetGen(mesh, node, ele);
    writeFileAtomic(stem + ".node", node);
    writeFileAtomic(stem + ".ele", ele);
  } else {
    throw MeshIoError(path + ": cannot write format '." + ext + "' (writable: .vtu, .node/.ele)");
  }
}

}  // namespace tetspray::io
