// The encoder's pipeline (encoder/encode.cpp runs it), one stage per file:
//   check_input.cpp      refuse what no stream can hold
//   quantize.cpp         positions onto the integer grid (encoder/quantize.cpp)
//   quantize_fields.cpp  field values onto 2^bits - 1 steps
//   simplify.cpp         batches of collapses (encoder/simplify.cpp)
//   number_vertices.cpp  the decoder's numbering of the base mesh
//   write_base.cpp       the BASE chunk
//   write_lods.cpp       one LOD chunk per batch, coarsest first
//   write_header.cpp     the header, the PERMUTATION chunk, and the stream put together
// The state they hand on is EncodeState.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "decoder/format.h"
#include "decoder/mesh.h"
#include "decoder/model_walk.h"  // GridPoint
#include "decoder/refine.h"
#include "encoder/encode.h"
#include "encoder/simplify.h"

namespace tetspray::stages {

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
  std::string baseChunk;
};

void checkInput(const TetMesh& mesh, const EncodeOptions& opt);
void quantizeFields(const TetMesh& mesh, unsigned bits, EncodeState& s);
void numberVertices(bool breadthFirst, EncodeState& s);
void writeBase(bool paper, EncodeState& s);

struct LodsWritten {
  std::string chunks;
  uint64_t splits = 0;
};
// The LOD chunks (the mesh after them must be the input). `geometryFirst` in default mode only.
LodsWritten writeLods(bool paper, bool geometryFirst, const EncodeState& s,
                      std::vector<uint32_t>& toInput);

std::string writeStream(const EncodeState& s, const std::string& body,
                        const std::vector<uint32_t>& toInput, bool keepOrder);

// Chunk framing shared by the writers.
void putChunk(std::string& out, uint8_t type, const std::string& payload);
std::string sectionsPayload(const std::vector<uint32_t>& counts,
                            const std::vector<const std::vector<uint8_t>*>& sections);

}  // namespace tetspray::stages
