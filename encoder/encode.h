// tetspray's encoder: quantize, simplify by batches of collapses, then write the .spray stream
// (docs/FORMAT.md): the base mesh and one implant spray per level of detail.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "decoder/mesh.h"

namespace tetspray {

// Default mode's order of a split's position and skirt walk (docs/FORMAT.md §6): Auto writes
// both and keeps the smaller stream.
enum class WalkOrder { Auto, GeometryFirst, WalkFirst };

struct EncodeOptions {
  bool paper = false;       // --mode paper: the paper's constraints and fixed-length codes
  unsigned coordBits = 16;  // 8..24
  unsigned fieldBits = 16;  // 1..16, per field component
  WalkOrder walkOrder = WalkOrder::Auto;
  uint32_t baseVertices = 0;  // 0: defaultBaseVertices() (encoder/simplify.h)
  bool keepOrder = false;     // store the permutation back to the input's vertex numbering
  // Progress per LOD: (lod, vertices, tets, elapsed seconds).
  std::function<void(uint32_t, uint32_t, uint64_t, double)> progress;
};

struct EncodeReport {
  uint32_t lods = 0, baseVertices = 0, baseTets = 0;
  uint64_t collapses = 0;
  uint64_t featureEdges = 0, corners = 0;
  uint64_t degenerateAfterQuantization = 0;  // input tets that rounding made non-positive
  uint64_t verticesMovedByQuantization = 0;  // moved off their nearest grid point to fix them
  double simplifySeconds = 0, writeSeconds = 0;
  bool geometryFirst = false;  // the stream's walk order (default mode)
  // The LOD chunks' bytes in each order tried (0: not tried).
  uint64_t geometryFirstLodBytes = 0, walkFirstLodBytes = 0;
};

// Throws std::runtime_error for meshes it cannot encode (empty, too large, bad options).
std::string encodeMesh(const TetMesh& mesh, const EncodeOptions& options,
                       EncodeReport* report = nullptr);

}  // namespace tetspray
