// The encoder's pipeline (encoder/encode.cpp runs it), one stage per file:
//   check_input.cpp      refuse what no stream can hold
//   quantize.cpp         positions onto the integer grid (encoder/quantize.cpp)
//   quantize_fields.cpp  field values onto 2^bits - 1 steps
//   simplify.cpp         batches of collapses (encoder/simplify.cpp)
//   number_vertices.cpp  the decoder's numbering of the base mesh
//   write_base.cpp       the BASE chunk
//   write_lods.cpp       one LOD chunk per batch, coarsest first (skirt_walk.cpp: its walks)
//   write_cells.cpp      the per-tet data: a cell section added to every chunk (default mode)
//   write_header.cpp     the header, the PERMUTATION chunk, and the stream put together
// quantize_cells.cpp prepares the per-tet data next to quantize_fields.cpp.
// The state they hand on is EncodeState.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "decoder/format.h"
#include "decoder/mesh.h"
#include "decoder/model_walk.h"  // GridPoint
#include "decoder/refine.h"
#include "encoder/encode.h"
#include "encoder/encoding_coder.h"
#include "encoder/simplify.h"

namespace tetspray::stages {

// A BASE or LOD payload before it is put together: its counts and its sections. Compact (default
// mode, docs/FORMAT.md §4): varint counts, the varint lengths of all sections but the last, then
// the sections; otherwise (paper mode) u32 counts and the u32 lengths of all sections.
struct ChunkParts {
  std::vector<uint32_t> counts;
  std::vector<std::vector<uint8_t>> sections;
  bool compact = false;
  uint32_t verticesBefore = 0;  // a LOD chunk's: the level's vertices before it (its marks)
};

struct EncodeState {
  format::Header header;
  QuantizedMesh qm;                       // input numbering
  std::vector<std::vector<uint16_t>> qf;  // quantized fields, input numbering
  std::vector<uint8_t> fieldComponents;   // per field
  std::vector<uint32_t> fieldMax;         // per field: 2^bits - 1
  SimplifyResult simplified;
  // The decoder's numbering: toInput[decoder vertex] = input vertex, and back.
  std::vector<uint32_t> toInput, toDecoder;
  // The decoder's state after the base mesh (replayed by the LOD writer).
  RefineMesh base;
  std::vector<GridPoint> baseQ;
  std::vector<std::vector<uint16_t>> baseFields;
  ChunkParts baseParts;
  std::string baseChunk;
  // Per-tet data (default mode only), in input tet order.
  bool cells = false;
  std::vector<std::vector<int32_t>> regions;       // per region set: one label per tet
  std::vector<std::vector<int32_t>> regionTables;  // per region set: its labels, ascending
  std::vector<std::vector<uint16_t>> qcells;       // per cell field: components per tet
  std::vector<uint8_t> cellComponents;             // per cell field
  std::vector<uint32_t> cellMax;                   // per cell field: 2^bits - 1
};

void checkInput(const TetMesh& mesh, const EncodeOptions& opt);
void quantizeFields(const TetMesh& mesh, unsigned bits, EncodeState& s);
// One field's components quantized to 2^bits - 1 steps over their ranges, which `info` receives.
void quantizeField(const Field& f, unsigned bits, format::FieldInfo& info,
                   std::vector<uint16_t>& q);
void quantizeCells(const TetMesh& mesh, const EncodeOptions& opt, EncodeState& s);
void numberVertices(bool breadthFirst, EncodeState& s);
void writeBase(bool paper, EncodeState& s);
// Default mode: the base's symbols into `coder` (again, for version 6's base with per-tet data,
// whose cell symbols follow them in the same section): `tets` canonical (canonicalBaseTets) on
// entry, the decoder's (positive) after, as q and fields; and the section set into s.baseParts
// (padded to the decoder's bound).
void codeBaseSymbols(const EncodeState& s, EncodingCoder& coder, std::vector<Tet>& tets,
                     std::vector<GridPoint>& q, std::vector<std::vector<uint16_t>>& fields);
void setBaseSection(EncodeState& s, std::vector<uint8_t> bytes);

struct LodsWritten {
  std::string chunks;
  uint64_t splits = 0;
  std::vector<ChunkParts> parts;  // of each LOD chunk, for write_cells.cpp
  // With per-tet data: each tet's known face neighbours (decoder/cell_stage.h) on the level that
  // made it (kept for the LOD tets only), the tets after each step and the final tets.
  std::vector<std::array<uint32_t, 4>> neighbours;
  std::vector<uint8_t> neighbourCount;
  std::vector<uint32_t> tetsAfter;
  std::vector<Tet> finalTets;
};
// The LOD chunks (the mesh after them must be the input). `geometryFirst` in default mode only.
LodsWritten writeLods(bool paper, bool geometryFirst, const EncodeState& s,
                      std::vector<uint32_t>& toInput);

// The walk that undoes collapse c on v's link, into w (encoder/stages/skirt_walk.cpp). toInput
// and toDecoder: the decoder's numbering of the level, and its inverse.
void walkFor(const Link& link, const Collapse& c, const std::vector<uint32_t>& toInput,
             const std::vector<uint32_t>& toDecoder, Walk& w);

// Codes the per-tet data into a cell section of the BASE chunk and of each LOD chunk, and puts
// those chunks together again (s.baseChunk, lods.chunks). toInput: the decoder's final numbering.
void writeCells(EncodeState& s, LodsWritten& lods, const std::vector<uint32_t>& toInput);

std::string writeStream(const EncodeState& s, const std::string& body,
                        const std::vector<uint32_t>& toInput, bool keepOrder);

// Chunk framing shared by the writers.
void putChunk(std::string& out, uint8_t type, const std::string& payload);
std::string sectionsPayload(const std::vector<uint32_t>& counts,
                            const std::vector<const std::vector<uint8_t>*>& sections);
std::string partsPayload(const ChunkParts& parts);

}  // namespace tetspray::stages
