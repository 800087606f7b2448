// Default-mode LOD chunks of stream versions 2 to 6 (docs/FORMAT.md §4.2, §5 – §7): the checks
// around the stage that decoder/lod_stage.h shares with the encoder. The payload layouts and the
// base chunk, which run once per chunk or once per stream, are in decoder/decode_v2_base.cpp.
#include <string>

#include "decoder/decoder.h"
#include "decoder/level_check.h"
#include "decoder/payload.h"

namespace tetspray {

namespace {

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

}  // namespace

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
  SectionCoders coders(pl, symbolCosts_);
  const bool carried = format::carriedCoders(header_.version);
  if (carried) sharedCoder_.hand(coders.own[0], pl.section[0], pl.sectionBytes[0]);
  DecodingCoder &conn = coders.conn, &geom = coders.geom, &fld = coders.fld;
  const LodCosts before = stats_.lodCosts;
  LodTarget t;
  t.mesh = &mesh_;
  t.q = &qpos_;
  t.fields = &qfields_;
  t.fieldComponents = fieldComponents_;
  t.fieldMax = fieldMax_;
  for (int k = 0; k < 3; ++k) t.gridMax[k] = gridMax(k);
  t.gridBits = header_.coordBits;
  t.geometryFirst = header_.flags & format::kFlagGeometryFirst;
  t.starPredictors = header_.version >= 4;
  t.version5 = header_.version >= 5;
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
  if (carried) sharedCoder_.keep(conn);
  undo_.clear();
  const LodCosts& c = stats_.lodCosts;
  stats_.markBits = c.marks >> kCostShift;
  stats_.startBits = (c.open + c.start) >> kCostShift;
  stats_.loopBits = (c.step + c.stop) >> kCostShift;
  stats_.splits += splits;
  countSections(pl,
                (c.marks + c.open + c.start + c.step + c.stop) -
                    (before.marks + before.open + before.start + before.step + before.stop),
                c.geometry - before.geometry, costSum(c.fields) - costSum(before.fields), 0);
  ++levels_;
  invalidateCaches();
  return true;
}

}  // namespace tetspray
