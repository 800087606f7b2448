// Stage 1: refuse what no stream can hold, naming the problem, before any work is done.
#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include "decoder/format.h"
#include "decoder/level_check.h"
#include "encoder/io/quote.h"
#include "encoder/stages/stages.h"

namespace tetspray::stages {

namespace {

// The per-tet data a stream can describe (docs/FORMAT.md §13.1).
void checkCellData(const TetMesh& mesh) {
  if (mesh.regions.size() > format::kMaxRegionSets ||
      mesh.cellFields.size() > format::kMaxCellFields)
    throw std::runtime_error("at most " + std::to_string(format::kMaxRegionSets) +
                             " region sets and " + std::to_string(format::kMaxCellFields) +
                             " cell fields");
  for (const CellLabels& r : mesh.regions)
    if (r.name.empty() || r.name.size() > 255)
      throw std::runtime_error("region set " + io::quoted(r.name) + ": names of 1..255 bytes");
  for (const Field& f : mesh.cellFields)
    if (f.name.empty() || f.name.size() > 255 || (f.components != 1 && f.components != 3))
      throw std::runtime_error("cell field " + io::quoted(f.name) +
                               ": only 1- or 3-component fields with 1..255 byte names");
}

}  // namespace

void checkInput(const TetMesh& mesh, const EncodeOptions& opt) {
  if (opt.coordBits < format::kMinCoordBits || opt.coordBits > format::kMaxCoordBits)
    throw std::runtime_error("--bits must be between 8 and 24");
  if (opt.fieldBits < 1 || opt.fieldBits > format::kMaxFieldBits)
    throw std::runtime_error("--field-bits must be between 1 and 16");
  if (mesh.vertexCount() < 4 || mesh.tets.empty())
    throw std::runtime_error("the mesh has no tets to encode");
  if (mesh.vertexCount() >= (1u << 31) || mesh.tets.size() >= (1u << 31))
    throw std::runtime_error("the mesh is too large for a tetspray stream (2^31 vertices or tets)");
  // The stream keeps the bounding box as 32-bit floats (docs/FORMAT.md §3).
  for (size_t v = 0; v < mesh.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k)
      if (std::fabs(mesh.positions[v][k]) > 1e38)
        throw std::runtime_error("vertex " + std::to_string(v) +
                                 " (0-based): coordinates beyond 1e38 in magnitude cannot be "
                                 "stored (the stream's bounding box is 32-bit floats)");
  const ValidationReport vr = validate(mesh, 1);
  for (Problem p :
       {Problem::IndexOutOfRange, Problem::RepeatedVertex, Problem::NegativeOrientation,
        Problem::UnreferencedVertex, Problem::NonFiniteCoordinate, Problem::FieldSizeMismatch,
        Problem::CellDataSizeMismatch, Problem::DuplicateTet, Problem::NonManifoldFace})
    if (vr.count(p)) {
      std::string where;
      for (const Finding& f : vr.findings)
        if (f.problem == p) where = f.message;
      throw std::runtime_error(std::string("cannot encode a mesh with a ") + problemName(p) + " (" +
                               where + ")");
    }
  // What the decoder checks of every level (decoder/level_check.h) must hold of the input: two
  // tets on the same side of a face overlap, and no level could show them.
  const std::string faces = checkManifoldFaces(mesh.tets);
  if (!faces.empty()) throw std::runtime_error("cannot encode this mesh: " + faces);
  for (const Field& f : mesh.fields)
    if (f.name.empty() || f.name.size() > 255 || (f.components != 1 && f.components != 3))
      throw std::runtime_error("field " + io::quoted(f.name) +
                               ": only 1- or 3-component fields with 1..255 byte names");
  if (mesh.fields.size() > 255) throw std::runtime_error("at most 255 fields");
  checkCellData(mesh);
}

}  // namespace tetspray::stages
