// Default-mode chunks of stream versions 2 to 6 (docs/FORMAT.md §4): the payload layouts, the
// models and the base chunk, the parts that run once per chunk or once per stream. The two
// versions code the same symbols with the same models; version 3 packs a payload's counts as
// varints and its connectivity, geometry and fields into one range-coded section, where version 2
// has u32 counts and a section for each. The LOD chunks, the inner loop, are in
// decoder/decode_v2.cpp: apart, so that the WebAssembly build compiles this file for size and
// that one for speed (CMakeLists.txt).
#include <algorithm>

#include "decoder/decoder.h"
#include "decoder/payload.h"
#include "decoder/stream_bytes.h"

namespace tetspray {

namespace {

// Version 2 (§4.1, §4.2 of version 2): `n` u32 counts, then the u32 lengths of three sections (and
// of the cell section), then the sections, which must fill the payload exactly.
const char* parseFixed(const uint8_t* p, uint32_t size, unsigned n, bool cells, Payload& out) {
  out.fixed = 4 * (n + 3) + (cells ? format::kCellCountBytes : 0);
  if (size < out.fixed) return "too short";
  for (unsigned i = 0; i < n; ++i) out.counts[i] = le32(p + 4 * i);
  uint64_t sum = out.fixed;
  for (unsigned k = 0; k < 3; ++k) sum += out.sectionBytes[k] = le32(p + 4 * (n + k));
  out.cellBytes = cells ? le32(p + 4 * (n + 3)) : 0;
  if (sum + out.cellBytes != size) return "section sizes do not add up";
  const uint8_t* at = p + out.fixed;
  for (unsigned k = 0; k < 3; ++k) out.section[k] = at, at += out.sectionBytes[k];
  out.cells = at;
  return nullptr;
}

// Version 3 (§4.1, §4.2): `n` varint counts, with per-tet data the varint length of the shared
// section, then the shared section (the rest of the payload without per-tet data) and the cell
// section (the rest).
const char* parseCompact(const uint8_t* p, uint32_t size, unsigned n, bool cells, Payload& out) {
  size_t pos = 0;
  for (unsigned i = 0; i < n; ++i)
    if (!readVarint(p, size, pos, out.counts[i])) return "counts cut short or malformed";
  uint32_t shared = 0;
  if (cells && !readVarint(p, size, pos, shared)) return "section length cut short or malformed";
  const uint32_t rest = uint32_t(size - pos);
  if (!cells) shared = rest;
  if (shared > rest) return "section sizes do not add up";
  out.fixed = pos;
  out.shared = true;
  out.section[0] = p + pos;
  out.sectionBytes[0] = shared;
  out.cells = p + pos + shared;
  out.cellBytes = rest - shared;
  return nullptr;
}

// Version 3 attributes the shared section's bytes to connectivity, geometry and fields (and in
// version 6's base to the per-tet data) in proportion to the bits each coded there (statistics
// only: no decision reads them).
void attributeShared(uint32_t bytes, uint64_t conn, uint64_t geom, uint64_t fld, uint64_t cells,
                     DecodeStats& st) {
  const double total = double(conn) + double(geom) + double(fld) + double(cells);
  auto share = [&](uint64_t part) {
    return total > 0 ? uint64_t(double(bytes) * (double(part) / total) + 0.5) : 0;
  };
  const uint64_t c = std::min<uint64_t>(bytes, share(cells));
  const uint64_t f = std::min<uint64_t>(bytes - c, share(fld));
  const uint64_t g = std::min<uint64_t>(bytes - c - f, share(geom));
  st.cellBytes += c;
  st.connectivityBytes += bytes - c - f - g;  // the rest: marks and walks are never absent
  st.geometryBytes += g;
  st.fieldBytes += f;
}

}  // namespace

void Decoder::CarriedCoder::hand(DecodingCoder& d, const uint8_t* data, uint32_t size) const {
  if (started) d.carryOn(range, code, data, size);
}

void Decoder::CarriedCoder::keep(const DecodingCoder& d) {
  if (!d.started()) return;
  d.registers(range, code);
  started = true;
}

uint64_t Decoder::cellCostTotal() const {
  return costSum(stats_.cellCosts.regions) + costSum(stats_.cellCosts.fields);
}

bool Decoder::parsePayload(const uint8_t* p, uint32_t size, unsigned counts, bool base,
                           Payload& out) {
  // Version 6's base has no cell section of its own (§13.2).
  const bool cells = (header_.flags & format::kFlagCellData) &&
                     !(base && format::mergedBaseCells(header_.version));
  const char* e = header_.version >= 3 ? parseCompact(p, size, counts, cells, out)
                                       : parseFixed(p, size, counts, cells, out);
  if (!e) return true;
  return fail(DecodeError::BadChunk, std::string(base ? "base" : "LOD") + " chunk " + e);
}

// The adaptive models and cost counters, sized once the header is known.
void Decoder::prepareModels() {
  size_t components = 0;
  fieldComponents_.clear();
  fieldMax_.clear();
  for (const format::FieldInfo& f : header_.fields) {
    components += f.components;
    fieldComponents_.push_back(f.components);
    fieldMax_.push_back(uint32_t((1u << f.bits) - 1));
  }
  baseModels_.fields.assign(components, ValueModel());
  baseModels_.extremes = header_.version >= 4;
  lodModels_.fields.assign(components, ValueModel());
  stats_.baseCosts.fields.assign(header_.fields.size(), 0);
  stats_.lodCosts.fields.assign(header_.fields.size(), 0);
}

bool Decoder::decodeBaseV2(const uint8_t* p, uint32_t size) {
  const bool cells = header_.flags & format::kFlagCellData;
  Payload pl;
  if (!parsePayload(p, size, 2, true, pl)) return false;
  const uint32_t nv = pl.counts[0], nt = pl.counts[1];
  if (nv < 4 || nt < 1 || nv > header_.vertices || nt > header_.tets)
    return fail(DecodeError::BadChunk, "base mesh counts out of range");
  if (nt > format::kMaxNewTetsPerChunkByte * size || nv > 4ull * nt)
    return fail(DecodeError::LimitExceeded, "a base chunk of " + std::to_string(size) +
                                                " bytes cannot hold " + std::to_string(nt) +
                                                " tets on " + std::to_string(nv) + " vertices");
  SectionCoders coders(pl, symbolCosts_);
  DecodingCoder &conn = coders.conn, &geom = coders.geom, &fld = coders.fld;
  StreamSource src;
  const uint32_t grid[3] = {gridMax(0), gridMax(1), gridMax(2)};
  const BaseFailure f = codeBase(conn, geom, fld, baseModels_, stats_.baseCosts, nv, nt, mesh_.tets,
                                 qpos_, qfields_, fieldComponents_, fieldMax_, grid, src);
  if (f != BaseFailure::None || !mesh_.rebuildIncidence(nv)) {
    mesh_.tets.clear();
    mesh_.vertexTets.clear();
    qpos_.clear();
    for (auto& v : qfields_) v.clear();
    return fail(f == BaseFailure::CutShort ? DecodeError::BadChunk : DecodeError::BadBaseMesh,
                f == BaseFailure::BadTets    ? "a base tet names a vertex out of range"
                : f == BaseFailure::BadValue ? "a base vertex lies outside the bounding box or a "
                                               "field value outside its range"
                : f == BaseFailure::FlatTet  ? "invalid base mesh: a base tet is flat"
                                             : "base chunk section cut short");
  }
  if (!checkBase()) return false;
  // Version 6: the cell symbols follow in the same section (§13.2); their share of its bytes goes
  // to the per-tet data's (statistics).
  const bool merged = cells && format::mergedBaseCells(header_.version);
  const uint64_t cellCostBefore = kCountsCosts && merged ? cellCostTotal() : 0;
  if (cells && !decodeCells(pl.cells, pl.cellBytes, 0, true, merged ? &conn : nullptr)) {
    mesh_.tets.clear();
    mesh_.vertexTets.clear();
    qpos_.clear();
    for (auto& v : qfields_) v.clear();
    truncateCells(0);
    return false;
  }
  stats_.baseTetBits = stats_.baseCosts.connectivity >> kCostShift;
  stats_.baseVertices = nv;
  stats_.baseTets = nt;
  countSections(pl, stats_.baseCosts.connectivity, stats_.baseCosts.geometry,
                costSum(stats_.baseCosts.fields),
                kCountsCosts && merged ? cellCostTotal() - cellCostBefore : 0);
  levels_ = 1;
  invalidateCaches();
  return true;
}

// The payload's bytes in the statistics; conn, geom and fld are the costs the chunk coded.
void Decoder::countSections(const Payload& pl, uint64_t conn, uint64_t geom, uint64_t fld,
                            uint64_t cells) {
  if (pl.shared) {
    attributeShared(pl.sectionBytes[0], conn, geom, fld, cells, stats_);
  } else {
    stats_.connectivityBytes += pl.sectionBytes[0];
    stats_.geometryBytes += pl.sectionBytes[1];
    stats_.fieldBytes += pl.sectionBytes[2];
  }
  stats_.framingBytes += pl.fixed;
}

}  // namespace tetspray
