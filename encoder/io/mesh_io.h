// Reading and writing tet meshes in the formats tetspray knows. Native only (encoder/).
//
// Readers keep per-tet data too: region labels (TetMesh::regions) and float cell fields
// (TetMesh::cellFields), filtered to the tets kept when other cells are skipped.
//
// Every reader either returns a whole, checked mesh or throws MeshIoError whose message names the
// file, the place (line, or byte offset for binary data) and what was expected. It never returns a
// silently partial mesh. After parsing, finishMesh() fixes negatively oriented tets and drops
// unreferenced vertices, and counts both in ReadStats.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "decoder/mesh.h"

namespace tetspray::io {

// Its message never carries raw bytes of a file: whatever a reader quotes, every byte that is
// not printable ASCII comes out as \xNN (readers also cut what they quote, see io/quote.h).
class MeshIoError : public std::runtime_error {
 public:
  explicit MeshIoError(const std::string& message);
};

// Progress callback: fraction in [0, 1] of the input consumed. Readers call it at most every few
// percent; the CLI turns it into a line on stderr.
using ProgressFn = std::function<void(double fraction)>;

struct ReadStats {
  std::string format;              // e.g. "gmsh 4.1 binary", "vtk legacy 5.1 ascii"
  uint64_t flippedTets = 0;        // negatively oriented tets fixed by swapping two indices
  uint64_t droppedVertices = 0;    // unreferenced vertices removed (fields kept consistent)
  uint64_t skippedElements = 0;    // non-tet elements/cells skipped (triangles, lines, points, ...)
  std::vector<std::string> notes;  // other things worth telling the user, one line each
};

struct ReadResult {
  TetMesh mesh;
  ReadStats stats;
};

enum class Format { Auto, TetGen, Medit, Mfem, Gmsh, VtkLegacy, Vtu };

// Picks the format from the file name (.node/.ele, .mesh [medit or MFEM by its first line], .msh,
// .vtk, .vtu). Throws MeshIoError for an unknown extension.
Format formatFromPath(const std::string& path);

// Reads any supported format. For TetGen, `path` may name the .node or the .ele file (or the
// common stem); the other is found beside it.
ReadResult readMesh(const std::string& path, Format format = Format::Auto,
                    const ProgressFn& progress = nullptr);

// Writes .vtu or TetGen .node/.ele, chosen from the extension. Output goes to a temporary file
// beside the target which is renamed into place only when complete.
void writeMesh(const std::string& path, const TetMesh& mesh);

// ---- Per-format entry points (one source file each) -------------------------------------------
// Each parses `data` (the whole file) and fills result.mesh and result.stats.format; `name` is
// used in error messages. readMesh() calls finishMesh() afterwards.
void readTetGen(const std::string& nodeName, const std::string& nodeData,
                const std::string& eleName, const std::string& eleData, ReadResult& result,
                const ProgressFn& progress);
void readMedit(const std::string& name, const std::string& data, ReadResult& result,
               const ProgressFn& progress);
void readMfem(const std::string& name, const std::string& data, ReadResult& result,
              const ProgressFn& progress);
void readGmsh(const std::string& name, const std::string& data, ReadResult& result,
              const ProgressFn& progress);
void readVtkLegacy(const std::string& name, const std::string& data, ReadResult& result,
                   const ProgressFn& progress);
void readVtu(const std::string& name, const std::string& data, ReadResult& result,
             const ProgressFn& progress);

// Writers return the file contents; writeMesh() does the atomic file handling.
std::string writeVtu(const TetMesh& mesh);
// TetGen writes two files: .node (with fields as attributes) and .ele.
void writeTetGen(const TetMesh& mesh, std::string& nodeData, std::string& eleData);

// Shared post-processing: checks tets' indices against the vertex count, and the sizes of fields
// and per-tet data (throws MeshIoError naming `name`), rejects non-finite coordinates, rejects
// repeated vertices within a tet, then fixes orientation and drops unreferenced vertices, counting
// both.
void finishMesh(const std::string& name, ReadResult& result);

// Whole-file helpers.
std::string readFile(const std::string& path);                           // throws MeshIoError
void writeFileAtomic(const std::string& path, const std::string& data);  // temp file + rename

}  // namespace tetspray::io
