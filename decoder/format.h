// The .spray stream format, version 6, and the versions 5, 4, 3 and 2 it grew from
// (docs/FORMAT.md is the full description).
//
// Little-endian throughout. A fixed header (magic, version, counts, bounding box, quantization,
// field descriptions), then chunks, each [u32 payload bytes][u8 type][payload] (version 6:
// [varint payload bytes][payload], the type given by the chunk's place): one BASE chunk (LOD 0),
// one LOD chunk per level of detail, and an optional PERMUTATION chunk last.
//
// Versions 2 and 3 code the same symbols with the same models; they differ only in how a
// default-mode BASE or LOD payload is laid out. Version 2 gives every payload fixed u32 counts and
// three (four with per-tet data) range-coded sections, about 45 bytes a level before any content;
// version 3 gives varint counts and one range-coded section (two with per-tet data), about 10. A
// deep simplification makes dozens of levels, some of a few splits, so that overhead was up to a
// third of a small mesh's stream. Version 4 keeps version 3's layouts and changes predictions:
// a base coordinate may be coded as 0 or gridMax in two bits (decoder/base_stage.h); in LOD
// chunks (decoder/model_split.h) a geometry-first position comes after the open bit and is coded
// with the lean of v's link and in v's boundary frame, and field values are interpolated in v's
// old star. Version 5 keeps version 4's chunk layouts, compacts the header (the stream length and
// counts as varints: 16 bytes less, which is up to 1 % of a small mesh's stream) and refines three
// contexts and a prediction (decoder/model_marks.h, model_walk.h, model_split.h): marking and open
// bits by the vertex's boundary degree, no marking bits after a step's last split, the magnitudes
// a geometry-first lean codes by half-bit spread classes, and a new boundary vertex's normal axis
// predicted by v's boundary fan too. Version 6 keeps version 5's symbols and cuts the framing that
// every level pays, 6 - 8 bytes of about 12 (3.5 % of the 1,823-vertex elbow's stream, 15 % of the
// 330-vertex octahedron's): a chunk's length is a varint and its type byte is gone (the order of
// chunks is fixed), the LOD chunks' shared sections continue one range coder (as do their cell
// sections), so that only the last one is flushed, and the base's cell symbols share its one
// section (docs/FORMAT.md §4, §12.8, §13.2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tetspray::format {

constexpr uint8_t kMagic[4] = {'T', 'S', 'P', 'R'};
constexpr uint16_t kVersion = 6;        // what the encoder writes
constexpr uint16_t kOldestVersion = 2;  // the oldest the decoder reads
// Version 3's default-mode payload counts: LEB128 varints, at most 5 bytes, minimal (§4).
constexpr size_t kMaxVarintBytes = 5;

// Header flags.
constexpr uint16_t kFlagPaperCodes = 1;     // fixed-length codes and plain positions (--mode paper)
constexpr uint16_t kFlagPermutation = 2;    // a PERMUTATION chunk follows the last LOD chunk
constexpr uint16_t kFlagGeometryFirst = 4;  // default mode: positions before walks (§6)
// Default mode: per-tet data (region label sets, cell fields). The header describes them after
// the field descriptions, and every BASE and LOD payload gets a fourth section for them (§13).
constexpr uint16_t kFlagCellData = 8;

constexpr uint8_t kChunkBase = 1;
constexpr uint8_t kChunkLod = 2;
constexpr uint8_t kChunkPermutation = 3;

// The header up to the field descriptions: version 3 stores the bounding box as f32 (the encoder
// puts the grid's corners on float values), version 2 as f64.
constexpr size_t kFixedHeaderBytes = 60;
constexpr size_t kFixedHeaderBytesV2 = 84;
// Version 5 keeps bytes 0 .. 11 (magic, version, flags, header length), moves the header check to
// 12 .. 13 and gives the stream length and the three counts as varints after it, then the
// coordinate bits, the field count and the f32 bounding box: 44 bytes with one-byte varints, 16
// fewer than version 3's 60, which is up to 1 % of a small mesh's stream (docs/FORMAT.md §3).
constexpr size_t kCompactHeaderVarintsAt = 14;
constexpr size_t kCompactHeaderMinBytes = kCompactHeaderVarintsAt + 4 + 2 + 24;
inline size_t fixedHeaderBytes(uint16_t version) {
  return version >= 5   ? kCompactHeaderMinBytes
         : version >= 3 ? kFixedHeaderBytes
                        : kFixedHeaderBytesV2;
}
// Where the header check is: bytes 34..35 in versions 2 to 4, 12..13 in version 5.
inline size_t headerCheckAt(uint16_t version) {
  return version >= 5 ? 12 : 34;
}
constexpr size_t kChunkPrefixBytes = 5;  // u32 length + u8 type (versions 2 to 5)
// Version 6: a chunk's prefix is its payload length alone, a minimal varint of 1 to 5 bytes.
inline size_t minChunkPrefixBytes(uint16_t version) {
  return version >= 6 ? 1 : kChunkPrefixBytes;
}
// Version 6: the LOD chunks' shared sections continue one range coder from the first LOD chunk to
// the last, flushed only there, and so do their cell sections (docs/FORMAT.md §12.8).
inline bool carriedCoders(uint16_t version) {
  return version >= 6;
}
// Version 6: with per-tet data, the BASE chunk's cell symbols follow its other symbols in its one
// section (no cell section of its own), which spares the base a second coder's 4 bytes.
inline bool mergedBaseCells(uint16_t version) {
  return version >= 6;
}
// Version 2 payloads and paper-mode payloads of either version:
constexpr size_t kLodFixedBytes = 24;   // six u32 counts at the start of a LOD payload
constexpr size_t kBaseFixedBytes = 20;  // five u32 counts at the start of a BASE payload
constexpr size_t kCellCountBytes = 4;   // with kFlagCellData: the u32 length of the cell section
// With kFlagCellData: at most this many region sets and cell fields (each), so that the per-tet
// state a hostile stream can make the decoder keep stays a small multiple of its tets.
constexpr unsigned kMaxRegionSets = 8, kMaxCellFields = 8;

constexpr unsigned kMaxFieldBits = 16;  // per-vertex field values: 1 .. 16 bits (--field-bits)
// A default-mode LOD chunk's connectivity section has at least one byte per kMarksPerByte
// vertices visited, so that the time spent on marking bits is bounded per byte received.
constexpr uint64_t kMarksPerByte = 256;
constexpr unsigned kMinCoordBits = 8, kMaxCoordBits = 24;
// Hostile-stream limits. No stream may declare more tets than kMaxTetsPerByte per byte of its
// length, and no LOD chunk may add more tets than kMaxNewTetsPerChunkByte per byte of its payload
// (0.25 bits a tet; encoded streams spend 2 or more), which bounds the decoder's memory by a
// multiple of the bytes it has received. Counts stay below 2^31.
constexpr uint64_t kMaxTetsPerByte = 1024;
constexpr uint64_t kMaxNewTetsPerChunkByte = 32;
constexpr uint32_t kMaxCount = 0x7FFFFFFFu;

struct FieldInfo {
  std::string name;
  uint8_t components = 1;       // 1 or 3
  uint8_t bits = 16;            // quantization bits per component, 1 .. 16
  std::vector<float> min, max;  // per component: the quantization range
};

struct Header {
  uint16_t version = kVersion;
  uint16_t flags = 0;
  uint32_t headerBytes = 0;  // total header length, magic included
  uint64_t streamBytes = 0;  // total stream length
  uint32_t vertices = 0;     // final LOD
  uint32_t tets = 0;
  uint32_t lods = 0;  // number of LOD chunks (refinement steps); levels are 0..lods
  uint8_t coordBits = 16;
  double bboxMin[3] = {0, 0, 0}, bboxMax[3] = {0, 0, 0};
  std::vector<FieldInfo> fields;
  // kFlagCellData: the names of the region label sets and the cell fields (quantized per tet).
  std::vector<std::string> regionSets;
  std::vector<FieldInfo> cellFields;
};

// The header check (bytes `at` .. at + 1: headerCheckAt(version), docs/FORMAT.md §3):
// CRC-16/CCITT-FALSE (polynomial 0x1021, initial value 0xFFFF, no reflection) of the header's
// bytes 0 .. headerBytes - 1 with the check's two bytes taken as zero. Header bits steer
// everything after them (the grid, the walk order, the field layout), yet many of their
// corruptions would still decode to a valid mesh; a CRC-16 catches every flip of up to 3 bits and
// every burst of up to 16.
inline uint16_t headerCheck(const uint8_t* header, size_t headerBytes, size_t at = 34) {
  uint16_t crc = 0xFFFF;
  for (size_t i = 0; i < headerBytes; ++i) {
    crc ^= uint16_t((i == at || i == at + 1 ? 0 : header[i]) << 8);
    for (int b = 0; b < 8; ++b) crc = uint16_t(crc & 0x8000 ? (crc << 1) ^ 0x1021 : crc << 1);
  }
  return crc;
}

// Dequantization shared by both sides: q in [0, 2^bits - 1] over [lo, hi].
inline double dequantize(uint32_t q, double lo, double hi, unsigned bits) {
  const double steps = double((uint64_t(1) << bits) - 1);
  return hi > lo ? lo + (hi - lo) * (double(q) / steps) : lo;
}

// A cache of dequantized values that only grows with the levels (vertices and tets keep their
// values): cut to q's length when a rollback shortened q, then extended with the values of the
// entries it does not hold yet. q holds f.components values per vertex or tet.
inline void extendDequantized(std::vector<float>& out, const std::vector<uint16_t>& q,
                              const FieldInfo& f) {
  if (out.size() > q.size()) out.resize(q.size());
  const size_t done = out.size();
  out.resize(q.size());
  for (size_t j = done; j < out.size(); ++j) {
    const unsigned c = unsigned(j % f.components);
    out[j] = float(dequantize(q[j], f.min[c], f.max[c], f.bits));
  }
}

}  // namespace tetspray::format
