// Default-mode chunks of stream version 2 (docs/FORMAT.md §4 – §7): the byte framing and the checks
// around the stages that decoder/base_stage.h and decoder/lod_stage.h share with the encoder.
#include <algorithm>

#include "decoder/decoder.h"
#include "decoder/level_check.h"
#include "decoder/stream_bytes.h"
#include "decoder/symbol_coder.h"

namespace tetspray {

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
    case LodFailure::CountMismatch:
      return "split or tet count differs from the chunk's counts";
    case LodFailure::None:
      break;
  }
  return "invalid split";
}

}  // namespace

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
  const size_t fixed = format::kBaseFixedBytes + (cells ? format::kCellCountBytes : 0);
  if (size < fixed) return fail(DecodeError::BadChunk, "base chunk too short");
  const uint32_t nv = le32(p), nt = le32(p + 4);
  const uint32_t connBytes = le32(p + 8), geomBytes = le32(p + 12), fieldBytes = le32(p + 16);
  const uint32_t cellBytes = cells ? le32(p + 20) : 0;
  if (nv < 4 || nt < 1 || nv > header_.vertices || nt > header_.tets)
    return fail(DecodeError::BadChunk, "base mesh counts out of range");
  if (nt > format::kMaxNewTetsPerChunkByte * size || nv > 4ull * nt)
    return fail(DecodeError::LimitExceeded, "a base chunk of " + std::to_string(size) +
                                                " bytes cannot hold " + std::to_string(nt) +
                                                " tets on " + std::to_string(nv) + " vertices");
  if (uint64_t(connBytes) + geomBytes + fieldBytes + cellBytes + fixed != size)
    return fail(DecodeError::BadChunk, "base chunk section sizes do not add up");
  const uint8_t* s = p + fixed;
  DecodingCoder conn(s, connBytes), geom(s + connBytes, geomBytes),
      fld(s + connBytes + geomBytes, fieldBytes);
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
  if (cells && !decodeCells(s + connBytes + geomBytes + fieldBytes, cellBytes, 0, true)) {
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
  stats_.connectivityBytes += connBytes;
  stats_.geometryBytes += geomBytes;
  stats_.fieldBytes += fieldBytes;
  stats_.framingBytes += fixed;
  levels_ = 1;
  invalidateCaches();
  return true;
}

bool Decoder::decodeLodV2(const uint8_t* p, uint32_t size) {
  const bool cells = header_.flags & format::kFlagCellData;
  const size_t fixed = format::kLodFixedBytes + (cells ? format::kCellCountBytes : 0);
  if (size < fixed) return fail(DecodeError::BadChunk, "LOD chunk too short");
  const uint32_t splits = le32(p), vAfter = le32(p + 4), tAfter = le32(p + 8);
  const uint32_t connBytes = le32(p + 12), geomBytes = le32(p + 16), fieldBytes = le32(p + 20);
  const uint32_t cellBytes = cells ? le32(p + 24) : 0;
  const uint32_t v0 = mesh_.vertexCount();
  const size_t t0 = mesh_.tets.size();
  if (splits < 1 || splits > v0 || uint64_t(vAfter) != uint64_t(v0) + splits ||
      vAfter > header_.vertices || tAfter > header_.tets || tAfter <= t0)
    return fail(DecodeError::BadChunk, "LOD chunk counts out of range");
  if (tAfter - t0 > format::kMaxNewTetsPerChunkByte * size)
    return fail(DecodeError::LimitExceeded, "a LOD chunk of " + std::to_string(size) +
                                                " bytes cannot add " + std::to_string(tAfter - t0) +
                                                " tets");
  if (uint64_t(connBytes) + geomBytes + fieldBytes + cellBytes + fixed != size)
    return fail(DecodeError::BadChunk, "LOD chunk section sizes do not add up");
  if (uint64_t(connBytes) * format::kMarksPerByte < v0)
    return fail(DecodeError::BadChunk, "LOD chunk too short for its marking bits");
  reserveBoundaryFaces(tAfter);
  const uint8_t* s = p + fixed;
  DecodingCoder conn(s, connBytes), geom(s + connBytes, geomBytes),
      fld(s + connBytes + geomBytes, fieldBytes);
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
  if (!checkSplits(t0) || (cells && !decodeCells(s + connBytes + geomBytes + fieldBytes, cellBytes,
                                                 uint32_t(t0), false))) {
    rollback(v0, t0);
    return false;
  }
  undo_.clear();
  const LodCosts& c = stats_.lodCosts;
  stats_.markBits = c.marks >> kCostShift;
  stats_.startBits = (c.open + c.start) >> kCostShift;
  stats_.loopBits = (c.step + c.stop) >> kCostShift;
  stats_.splits += splits;
  stats_.connectivityBytes += connBytes;
  stats_.geometryBytes += geomBytes;
  stats_.fieldBytes += fieldBytes;
  stats_.framingBytes += fixed;
  ++levels_;
  invalidateCaches();
  return true;
}

}  // namespace tetspray
