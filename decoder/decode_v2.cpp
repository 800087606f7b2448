// Default-mode chunks of stream versions 2 and 3 (docs/FORMAT.md §4 – §7): the payload layouts and
// the checks around the stages that decoder/base_stage.h and decoder/lod_stage.h share with the
// encoder. The two versions code the same symbols with the same models; version 3 packs a
// payload's counts as varints and its connectivity, geometry and fields into one range-coded
// section, where version 2 has u32 counts and a section for each.
#include <algorithm>

#include "decoder/decoder.h"
#include "decoder/level_check.h"
#include "decoder/stream_bytes.h"
#include "decoder/symbol_coder.h"

namespace tetspray {

// A default-mode BASE or LOD payload taken apart: its counts, its sections, its cell section.
struct Payload {
  uint32_t counts[3] = {0, 0, 0};
  // Version 2: connectivity, geometry, fields. Version 3: section 0 holds all three.
  const uint8_t* section[3] = {nullptr, nullptr, nullptr};
  uint32_t sectionBytes[3] = {0, 0, 0};
  const uint8_t* cells = nullptr;
  uint32_t cellBytes = 0;
  size_t fixed = 0;     // bytes of counts and section lengths
  bool shared = false;  // version 3: one coder for connectivity, geometry and fields
};

namespace {

// The decoding side's source of truth knows nothing: every value comes from the stream.
struct StreamSource {
  uint32_t marked(uint32_t) { return 0; }
  const Walk* walk(uint32_t, const Link&) { return nullptr; }
  GridPoint position(uint32_t) { return {0, 0, 0}; }
  int64_t field(uint32_t, size_t, unsigned) { return 0; }
  void split(uint32_t, uint32_t) {}
};

const char* lodFailureMessage(LodFailure f) {
  switch (f) {
    case LodFailure::TooManyMarks:
      return "more marked vertices than the chunk's split count";
    case LodFailure::BadLink:
      return "a marked vertex's link is not a 2-manifold of 3 or more vertices";
    case LodFailure::BadWalk:
      return "malformed skirt code";
    case LodFailure::TooManyTets:
      return "splits make more tets than the chunk declares";
    case LodFailure::NoSeparation:
      return "a skirt does not cut its link in two";
    case LodFailure::BadValue:
      return "a new vertex's position or field value lies outside its range";
    case LodFailure::CutShort:
      return "a section of the chunk is cut short";
    case LodFailure::NotPositive:
      return "the split leaves a tet flat or inverted";
    case LodFailure::CountMismatch:
      return "split or tet count differs from the chunk's counts";
    case LodFailure::None:
      break;
  }
  return "invalid split";
}

// The coders of a payload's connectivity, geometry and fields: one for each (version 2), or one
// that all three share (version 3).
struct SectionCoders {
  DecodingCoder own[3];
  DecodingCoder &conn, &geom, &fld;
  explicit SectionCoders(const Payload& pl)
      : own{{pl.section[0], pl.sectionBytes[0]},
            {pl.section[1], pl.sectionBytes[1]},
            {pl.section[2], pl.sectionBytes[2]}},
        conn(own[0]),
        geom(pl.shared ? own[0] : own[1]),
        fld(pl.shared ? own[0] : own[2]) {}
};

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

// Version 3 attributes the shared section's bytes to connectivity, geometry and fields in
// proportion to the bits each coded there (statistics only: no decision reads them).
void attributeShared(uint32_t bytes, uint64_t conn, uint64_t geom, uint64_t fld, DecodeStats& st) {
  const double total = double(conn) + double(geom) + double(fld);
  auto share = [&](uint64_t part) {
    return total > 0 ? uint64_t(double(bytes) * (double(part) / total) + 0.5) : 0;
  };
  const uint64_t f = std::min<uint64_t>(bytes, share(fld));
  const uint64_t g = std::min<uint64_t>(bytes - f, share(geom));
  st.connectivityBytes += bytes - f - g;  // the rest: marks and walks are never absent
  st.geometryBytes += g;
  st.fieldBytes += f;
}

uint64_t sum(const std::vector<uint64_t>& v) {
  uint64_t s = 0;
  for (uint64_t x : v) s += x;
  return s;
}

}  // namespace

bool Decoder::parsePayload(const uint8_t* p, uint32_t size, unsigned counts, bool base,
                           Payload& out) {
  const bool cells = header_.flags & format::kFlagCellData;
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
  SectionCoders coders(pl);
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
  if (cells && !decodeCells(pl.cells, pl.cellBytes, 0, true)) {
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
                sum(stats_.baseCosts.fields));
  levels_ = 1;
  invalidateCaches();
  return true;
}

bool Decoder::decodeLodV2(const uint8_t* p, uint32_t size) {
  const bool cells = header_.flags & format::kFlagCellData;
  Payload pl;
  if (!parsePayload(p, size, header_.version >= 3 ? 2 : 3, false, pl)) return false;
  const uint32_t v0 = mesh_.vertexCount();
  const size_t t0 = mesh_.tets.size();
  const uint32_t splits = pl.counts[0];
  // Version 2 sends the counts after the step, version 3 what the step adds to the tets (the
  // vertices it adds are the splits).
  const uint64_t vAfter = pl.shared ? uint64_t(v0) + splits : pl.counts[1];
  const uint64_t tAfter = pl.shared ? uint64_t(t0) + pl.counts[1] : pl.counts[2];
  if (splits < 1 || splits > v0 || vAfter != uint64_t(v0) + splits || vAfter > header_.vertices ||
      tAfter > header_.tets || tAfter <= t0)
    return fail(DecodeError::BadChunk, "LOD chunk counts out of range");
  if (tAfter - t0 > format::kMaxNewTetsPerChunkByte * size)
    return fail(DecodeError::LimitExceeded, "a LOD chunk of " + std::to_string(size) +
                                                " bytes cannot add " + std::to_string(tAfter - t0) +
                                                " tets");
  if (uint64_t(pl.sectionBytes[0]) * format::kMarksPerByte < v0)
    return fail(DecodeError::BadChunk, "LOD chunk too short for its marking bits");
  reserveBoundaryFaces(size_t(tAfter));
  SectionCoders coders(pl);
  DecodingCoder &conn = coders.conn, &geom = coders.geom, &fld = coders.fld;
  const LodCosts before = stats_.lodCosts;
  LodTarget t;
  t.mesh = &mesh_;
  t.q = &qpos_;
  t.fields = &qfields_;
  t.fieldComponents = fieldComponents_;
  t.fieldMax = fieldMax_;
  for (int k = 0; k < 3; ++k) t.gridMax[k] = gridMax(k);
  t.geometryFirst = header_.flags & format::kFlagGeometryFirst;
  t.step = levels_;
  t.undo = &undo_;
  t.checkOrientation = true;  // each split's tets, at once (no checkSplits() pass at the end)
  undo_.clear();
  StreamSource src;
  const LodOutcome o = codeLod(conn, geom, fld, lodModels_, t, stats_.lodCosts, link_, walk_,
                               scratch_, src, splits, tAfter);
  if (o.failure != LodFailure::None) {
    rollback(v0, t0);
    const DecodeError e =
        o.failure == LodFailure::BadValue ? DecodeError::BadChunk : DecodeError::BadSplit;
    return fail(e, std::string(lodFailureMessage(o.failure)) + " (vertex " +
                       std::to_string(o.vertex) + ")");
  }
  if (cells && !decodeCells(pl.cells, pl.cellBytes, uint32_t(t0), false)) {
    rollback(v0, t0);
    return false;
  }
  undo_.clear();
  const LodCosts& c = stats_.lodCosts;
  stats_.markBits = c.marks >> kCostShift;
  stats_.startBits = (c.open + c.start) >> kCostShift;
  stats_.loopBits = (c.step + c.stop) >> kCostShift;
  stats_.splits += splits;
  countSections(pl,
                (c.marks + c.open + c.start + c.step + c.stop) -
                    (before.marks + before.open + before.start + before.step + before.stop),
                c.geometry - before.geometry, sum(c.fields) - sum(before.fields));
  ++levels_;
  invalidateCaches();
  return true;
}

// The payload's bytes in the statistics; conn, geom and fld are the costs the chunk coded.
void Decoder::countSections(const Payload& pl, uint64_t conn, uint64_t geom, uint64_t fld) {
  if (pl.shared) {
    attributeShared(pl.sectionBytes[0], conn, geom, fld, stats_);
  } else {
    stats_.connectivityBytes += pl.sectionBytes[0];
    stats_.geometryBytes += pl.sectionBytes[1];
    stats_.fieldBytes += pl.sectionBytes[2];
  }
  stats_.framingBytes += pl.fixed;
}

}  // namespace tetspray
