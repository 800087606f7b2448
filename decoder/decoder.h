// The incremental .spray decoder: append() bytes in pieces of any size; every complete chunk is
// decoded at once, so the mesh is always at a whole level of detail. The stream is treated as
// hostile: every read is bounds-checked and every count is checked before anything is allocated.
// No exceptions, no floating point in connectivity decisions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "decoder/base_stage.h"
#include "decoder/cell_stage.h"
#include "decoder/format.h"
#include "decoder/lod_stage.h"
#include "decoder/refine.h"
#include "decoder/symbol_coder.h"

namespace tetspray {

enum class DecodeStatus { NeedMoreData, Complete, Error };

enum class DecodeError {
  None = 0,
  BadMagic,
  UnsupportedVersion,
  BadHeader,
  BadChunk,       // a chunk's framing or counts are inconsistent
  BadBaseMesh,    // the base mesh's tets are out of range or degenerate
  BadSplit,       // a vertex split's code does not describe a valid split
  LimitExceeded,  // a count exceeds what the stream's declared length can hold
  TrailingData,   // bytes after the last chunk
};

// Bits and bytes by kind, measured while decoding (the figures of `tetspray info`).
struct DecodeStats {
  uint64_t baseTetBits = 0;  // connectivity of the base mesh
  uint64_t markBits = 0;     // marking bits (paper mode: one per vertex per LOD; default mode:
                             // the models' information content, blocked vertices cost none)
  uint64_t startBits = 0;    // skirt walk starts (with the open/closed bit at the boundary)
  uint64_t loopBits = 0;     // skirt walk steps and stop bits
  uint64_t splits = 0;
  uint32_t baseVertices = 0, baseTets = 0;
  uint64_t connectivityBytes = 0;  // connectivity sections, base included
  uint64_t geometryBytes = 0;
  uint64_t fieldBytes = 0;
  uint64_t permutationBytes = 0;
  uint64_t cellBytes = 0;     // cell sections (kFlagCellData), base included
  uint64_t framingBytes = 0;  // header, chunk prefixes and counts
  // Version-2 default mode: the information content of each kind of symbol, in 2^-16 bits
  // (decoder/symbol_coder.h); paper mode counts exact bits in the fields above instead.
  BaseCosts baseCosts;
  LodCosts lodCosts;
  CellCosts cellCosts;  // per region set (its label table included) and per cell field
};

struct Payload;  // a default-mode payload taken apart (decoder/payload.h)

class Decoder {
 public:
  // stopAfterLevel: decode levels 0..stopAfterLevel only and ignore the rest of the stream.
  explicit Decoder(uint32_t stopAfterLevel = UINT32_MAX) : stopAfter_(stopAfterLevel) {}

  DecodeStatus append(const uint8_t* data, size_t size);
  DecodeStatus status() const { return status_; }

  bool hasHeader() const { return haveHeader_; }
  const format::Header& header() const { return header_; }
  // Complete levels of detail: 0 before the base mesh, 1 with it, header().lods + 1 at the end.
  uint32_t levelCount() const { return levels_; }
  uint64_t bytesConsumed() const { return consumed_; }

  // The mesh at the last complete level.
  uint32_t vertexCount() const { return mesh_.vertexCount(); }
  uint32_t tetCount() const { return static_cast<uint32_t>(mesh_.tets.size()); }
  const std::vector<Tet>& tets() const { return mesh_.tets; }
  const std::vector<std::array<uint32_t, 3>>& quantizedPositions() const { return qpos_; }
  // Dequantized positions, x y z per vertex. Computed on demand; a split never moves a vertex,
  // so each level dequantizes only the vertices added since the last call.
  const std::vector<double>& positions();
  const std::vector<float>& positionsF32();
  // Boundary triangles, oriented outward, in tet order (and face order within a tet), as
  // tetspray::boundaryTriangles() gives them. The first call computes them from scratch and from
  // then on the decoder keeps the boundary through every split (RefineMesh::boundaryFaces, one
  // byte a tet), so that reading each level costs a pass over those bytes, not a sort of all faces.
  const std::vector<Tri>& boundaryTriangles();
  // The tet of each boundary triangle, in the same order (so that per-tet data can colour the
  // surface). Computed only when asked, once per level, from the triangles: they come in tet
  // order, so one pass over the tets finds them.
  const std::vector<uint32_t>& boundaryTets();
  // Dequantized values of field i, components per vertex (on demand, incremental as positions).
  const std::vector<float>& fieldValues(size_t i);
  // Decoded final vertex i came from input vertex permutation()[i] (empty unless the stream
  // carries one and the decoder has reached it).
  const std::vector<uint32_t>& permutation() const { return permutation_; }
  // Per-tet data (kFlagCellData, decoder/decode_cells.cpp): the labels of region set i, one per
  // tet of the current level, and the dequantized values of cell field i, components per tet
  // (computed on demand, cached). Empty for a bad index.
  const std::vector<int32_t>& regionLabels(size_t i) const;
  const std::vector<float>& cellFieldValues(size_t i);

  DecodeError error() const { return error_; }
  const std::string& errorMessage() const { return message_; }
  const DecodeStats& stats() const { return stats_; }
  // Whether to measure each symbol kind's information content (DecodeStats' costs, and the split
  // of a shared section's bytes between connectivity, geometry and fields): on unless turned off
  // before the first append(). The C API turns it off, as it reports no statistics.
  void countSymbolCosts(bool on) { symbolCosts_ = on; }

  // The whole mesh at the current level as a TetMesh (a copy).
  TetMesh toMesh();

  // After an allocation failure (std::bad_alloc) escaped append(): restores the last complete
  // level, allocating nothing. The decoder is then to be treated as failed (the C API does).
  void recoverFromAllocationFailure();

 private:
  friend struct DecoderTestAccess;  // tests/test_decoder_stream.cpp reads the models' state
  // [[gnu::cold]] marks what runs once per stream (the header, the base) or only in paper mode,
  // a reference mode rather than a fast one: compilers optimise it for size and keep it out of
  // its callers, so that the inner loop's code stays small (a smaller WebAssembly module).
  [[gnu::cold]] bool parseHeader();
  [[gnu::cold]] bool parseCompactCounts(const uint8_t* p, uint32_t headerBytes, format::Header& h,
                                        uint8_t& fieldCount, size_t& off);
  // The next chunk's prefix at p (avail bytes): its payload length, type and prefix bytes. 1: read;
  // 0: more bytes needed; -1: refused (the error is set).
  int readChunkPrefix(const uint8_t* p, size_t avail, uint32_t& len, uint8_t& type, size_t& prefix);
  bool decodeChunk(uint8_t type, const uint8_t* p, uint32_t size);
  bool decodeChunkBody(uint8_t type, const uint8_t* p, uint32_t size);
  [[gnu::cold]] bool decodeBasePaper(const uint8_t* p, uint32_t size);  // decoder/decode_paper.cpp
  [[gnu::cold]] bool decodeLodPaper(const uint8_t* p, uint32_t size);
  // decoder/decode_v2_base.cpp and, for LOD chunks, decoder/decode_v2.cpp (versions 2, 3)
  [[gnu::cold]] bool decodeBaseV2(const uint8_t* p, uint32_t size);
  bool decodeLodV2(const uint8_t* p, uint32_t size);
  bool parsePayload(const uint8_t* p, uint32_t size, unsigned counts, bool base, Payload& out);
  void countSections(const Payload& pl, uint64_t conn, uint64_t geom, uint64_t fld, uint64_t cells);
  uint64_t cellCostTotal() const;
  void prepareModels();
  bool decodePermutation(const uint8_t* p, uint32_t size);
  // decoder/decode_cells.cpp
  bool parseCellDescriptions(const uint8_t* p, size_t& off, uint32_t headerBytes,
                             format::Header& h);
  void prepareCells();
  bool decodeCells(const uint8_t* s, uint32_t bytes, uint32_t from, bool base,
                   DecodingCoder* merged = nullptr);
  void truncateCells(size_t tets);  // shrinks only, so it never allocates
  [[gnu::cold]] bool checkBase();
  uint32_t gridMax(int axis) const;
  bool checkSplits(size_t tetsBefore);
  bool fail(DecodeError e, const std::string& message);            // sets the error; returns false
  DecodeStatus failed(DecodeError e, const std::string& message);  // the same, returns status
  void invalidateCaches();
  void stopTrackingBoundary();
  void reserveBoundaryFaces(size_t tetsAfter);
  void rollback(uint32_t vertices, size_t tets);

  uint32_t stopAfter_;
  DecodeStatus status_ = DecodeStatus::NeedMoreData;
  DecodeError error_ = DecodeError::None;
  std::string message_;
  std::vector<uint8_t> buffer_;  // bytes received but not yet decoded
  size_t bufferStart_ = 0;
  uint64_t consumed_ = 0;  // stream offset of buffer_[bufferStart_]
  bool haveHeader_ = false;
  bool symbolCosts_ = true;
  bool done_ = false;
  format::Header header_;
  uint32_t levels_ = 0;

  RefineMesh mesh_;
  std::vector<std::array<uint32_t, 3>> qpos_;
  std::vector<std::vector<uint16_t>> qfields_;  // per field: components per vertex
  std::vector<uint32_t> permutation_;
  std::vector<std::pair<uint32_t, Tet>> undo_;  // tets a LOD chunk relabelled, for rollback
  uint32_t chunkVertices_ = 0;                  // the counts before the chunk being decoded
  size_t chunkTets_ = 0;
  bool inChunk_ = false;

  // Version 6: a range coder that runs on from one LOD chunk's section to the next, once a
  // section with bytes has started it (docs/FORMAT.md §12.8): the shared sections' and the cell
  // sections'. hand() gives it to the coder of the next section, keep() takes it back.
  struct CarriedCoder {
    uint32_t range = 0, code = 0;
    bool started = false;
    // Out of line (decode_v2_base.cpp, compiled for size): once per chunk.
    void hand(DecodingCoder& d, const uint8_t* data, uint32_t size) const;
    void keep(const DecodingCoder& d);
  };
  CarriedCoder sharedCoder_, cellCoder_;

  Link link_;
  Walk walk_;
  BaseModels baseModels_;  // default mode: adaptive models, carried from chunk to chunk
  LodModels lodModels_;
  lod_detail::Scratch scratch_;
  std::vector<uint8_t> fieldComponents_;  // per field
  std::vector<uint32_t> fieldMax_;        // per field: 2^bits - 1
  DecodeStats stats_;

  // The dequantized caches hold the first size() / components vertices (they only grow with the
  // levels, and a rollback only truncates them); the boundary is redone at each level.
  bool boundaryValid_ = false;
  bool boundaryTetsValid_ = false;
  std::vector<double> positions_;
  std::vector<float> positionsF32_;
  std::vector<Tri> boundary_;
  std::vector<uint32_t> boundaryTets_;
  std::vector<std::vector<float>> fieldCache_;

  // Per-tet data: label tables, labels and quantized cell values of every tet so far.
  CellModels cellModels_;
  std::vector<std::vector<int32_t>> regionTables_, regionLabels_;
  std::vector<std::vector<uint16_t>> qcells_;
  std::vector<uint8_t> cellComponents_;
  std::vector<uint32_t> cellMax_;
  std::vector<std::vector<float>> cellCache_;  // like fieldCache_, for tets
};

const char* decodeErrorName(DecodeError e);

}  // namespace tetspray
