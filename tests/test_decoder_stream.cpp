// The incremental decoder on good streams fed in pieces of every size and cut anywhere, and on
// hostile streams: bit flips everywhere in the header and the chunk starts and at random places,
// truncation with garbage, wrong magic and version, impossible counts and lengths, trailing bytes.
// A malformed stream must end in an error with a message, never a crash or a hang, and leave the
// mesh at the last complete level. Last, the flat C API of decoder/tetspray.h.
//
// These also run under AddressSanitizer and UndefinedBehaviorSanitizer, so every loop is bounded
// and the meshes are small.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/format.h"
#include "decoder/mesh.h"
#include "decoder/stream_bytes.h"
#include "decoder/tetspray.h"
#include "encoder/encode.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::test;

namespace tetspray {
struct DecoderTestAccess {
  static const MarkHistory& history(const Decoder& d) { return d.lodModels_.history; }
};
}  // namespace tetspray

namespace {

// A 150-point Delaunay mesh with a scalar and a vector field: small, since the hostile tests
// decode it some ten thousand times.
TetMesh smallMesh() {
  TempDir dir;
  const std::string stem = tetgenRandomPoints(dir.file("pts"), 150, 42);
  TetMesh m = readMeshOrFail(stem + ".node");
  Field s{"temperature", 1, {}}, v{"flow", 3, {}};
  for (const Vec3& p : m.positions) {
    s.values.push_back(float(p[0] * p[0] + p[1] - 0.5 * p[2]));
    for (int k = 0; k < 3; ++k) v.values.push_back(float(p[(k + 1) % 3] * (k + 1)));
  }
  m.fields = {s, v};
  return m;
}

struct TestStream {
  std::string bytes;
  Framing framing;
  std::vector<Snapshot> levels;  // reference: levels[k] is level k
  std::vector<uint32_t> permutation;
  bool geometryFirst = false;  // header flag 4: positions order the walks
};

// A stream and its reference levels.
TestStream streamOf(std::string bytes) {
  TestStream t;
  t.bytes = std::move(bytes);
  t.geometryFirst = (uint8_t(t.bytes[6]) & format::kFlagGeometryFirst) != 0;
  t.framing = parseFraming(t.bytes);
  DecodeStatus st;
  t.levels = levelSnapshots(t.bytes, &st, &t.permutation);
  EXPECT_EQ(st, DecodeStatus::Complete);
  return t;
}

TestStream makeStream(const TetMesh& m, bool paper, bool keepOrder,
                      WalkOrder order = WalkOrder::GeometryFirst) {
  EncodeOptions o;
  o.paper = paper;
  o.keepOrder = keepOrder;
  o.walkOrder = order;
  return streamOf(encodeMesh(m, o));
}

// Built once per process: the stream suites share them.
const TetMesh& mesh() {
  static const TetMesh m = smallMesh();
  return m;
}
const TestStream& defaultStream() {  // default mode, keepOrder, fields
  static const TestStream s = makeStream(mesh(), false, true);
  return s;
}
const TestStream& paperStream() {  // paper mode, no permutation, fields
  static const TestStream s = makeStream(mesh(), true, false);
  return s;
}
const char* streamName(const TestStream& t);
const TestStream& walkFirstStream() {  // default mode, walks before positions, no permutation
  static const TestStream s = makeStream(mesh(), false, false, WalkOrder::WalkFirst);
  return s;
}

// The version 5 golden stream (tests/golden/v5_small.spray), for what only versions 2 to 5 have:
// the u32 chunk length and the chunk type byte.
const TestStream& version5Stream() {
  static const TestStream s =
      streamOf(readText(std::string(TETSPRAY_SOURCE_DIR) + "/tests/golden/v5_small.spray"));
  return s;
}

// The stream with chunk c's payload length replaced (the prefix rewritten; in version 6 a varint,
// so the bytes after it may move).
std::string withChunkLength(const std::string& s, const ChunkInfo& c, uint32_t length) {
  if ((getU32(s, 4) & 0xFFFFu) < 6) {
    std::string out = s;
    putU32At(out, c.offset, length);
    return out;
  }
  std::string prefix;
  for (uint32_t v = length;; v >>= 7) {
    prefix += char((v & 0x7F) | (v >= 0x80 ? 0x80 : 0));
    if (v < 0x80) break;
  }
  return s.substr(0, c.offset) + prefix + s.substr(c.payloadOffset());
}

const char* streamName(const TestStream& t) {
  return &t == &paperStream()       ? "paper stream"
         : &t == &walkFirstStream() ? "walk-first stream"
                                    : "default stream";
}

// The decoder's state is internally consistent: tets name existing, distinct vertices, and every
// per-vertex array has one entry per vertex.
void expectConsistent(Decoder& d, const std::string& what) {
  const uint32_t nv = d.vertexCount();
  EXPECT_EQ(d.quantizedPositions().size(), nv) << what;
  EXPECT_EQ(d.positions().size(), size_t(nv) * 3) << what;
  size_t bad = 0;
  for (const Tet& t : d.tets())
    for (int i = 0; i < 4; ++i) {
      bad += t[i] >= nv;
      for (int j = 0; j < i; ++j) bad += t[i] == t[j];
    }
  EXPECT_EQ(bad, 0u) << what << ": tets name vertices out of range or twice";
  if (d.hasHeader()) {
    for (size_t i = 0; i < d.header().fields.size(); ++i)
      EXPECT_EQ(d.fieldValues(i).size(), size_t(nv) * d.header().fields[i].components) << what;
  }
  if (d.levelCount() == 0) {
    EXPECT_EQ(nv, 0u) << what;
    EXPECT_TRUE(d.tets().empty()) << what;
  }
}

// ---- Regions of a stream, to judge what a flipped bit may legally do ---------------------------

enum class Region {
  HeaderFixed,  // magic, version, flags, lengths, counts, bits: any change must be refused
  Reserved,     // the u16 after the field count: the header check (CRC-16) in version 2
  HeaderBBox,   // any finite box is a legal value
  FieldName,    // any name is legal
  FieldLayout,  // components, bits: must be refused
  FieldRange,   // legal values unless min > max
  ChunkPrefix,  // length and type
  ChunkCounts,  // the fixed counts at the start of BASE and LOD payloads
  Connectivity,
  Geometry,
  Fields,
  Shared,  // version 3, default mode: connectivity, geometry and fields in one range-coded section
  Permutation,
};
const char* regionName(Region r) {
  switch (r) {
    case Region::HeaderFixed:
      return "header fixed part";
    case Region::Reserved:
      return "reserved header bytes";
    case Region::HeaderBBox:
      return "header bounding box";
    case Region::FieldName:
      return "field name";
    case Region::FieldLayout:
      return "field layout";
    case Region::FieldRange:
      return "field range";
    case Region::ChunkPrefix:
      return "chunk prefix";
    case Region::ChunkCounts:
      return "chunk counts";
    case Region::Connectivity:
      return "connectivity";
    case Region::Geometry:
      return "geometry";
    case Region::Fields:
      return "fields";
    case Region::Shared:
      return "shared section";
    case Region::Permutation:
      return "permutation";
  }
  return "?";
}

std::vector<Region> regions(const TestStream& t) {
  const std::string& s = t.bytes;
  std::vector<Region> r(s.size(), Region::HeaderFixed);
  const uint16_t version = uint16_t(uint8_t(s[4]) | uint8_t(s[5]) << 8);
  const size_t check = format::headerCheckAt(version);
  r[check] = r[check + 1] = Region::Reserved;
  size_t off = fixedHeaderEnd(s);
  for (size_t i = off - 24; i < off; ++i) r[i] = Region::HeaderBBox;
  while (off < t.framing.headerBytes) {
    const size_t n = uint8_t(s[off]);
    r[off] = Region::FieldLayout;  // the name length
    for (size_t i = 0; i < n; ++i) r[off + 1 + i] = Region::FieldName;
    off += 1 + n;
    const unsigned comps = uint8_t(s[off]);
    r[off] = r[off + 1] = Region::FieldLayout;
    off += 2;
    for (size_t i = 0; i < 8u * comps; ++i) r[off + i] = Region::FieldRange;
    off += 8u * comps;
  }
  for (const ChunkInfo& c : t.framing.chunks) {
    for (size_t i = c.offset; i < c.payloadOffset(); ++i) r[i] = Region::ChunkPrefix;
    size_t p = c.payloadOffset();
    if (c.type == format::kChunkPermutation) {
      for (size_t i = p; i < c.end(); ++i) r[i] = Region::Permutation;
      continue;
    }
    if (!(uint8_t(s[6]) & format::kFlagPaperCodes)) {
      // Version 3's compact payload: two varint counts, then the shared section (these streams
      // carry no per-tet data, so no section length).
      size_t at = p;
      uint32_t count = 0;
      for (int k = 0; k < 2; ++k)
        if (!readVarint(reinterpret_cast<const uint8_t*>(s.data()), c.end(), at, count))
          throw std::runtime_error("malformed varint count at " + std::to_string(at));
      for (size_t i = p; i < at; ++i) r[i] = Region::ChunkCounts;
      for (size_t i = at; i < c.end(); ++i) r[i] = Region::Shared;
      continue;
    }
    const size_t fixed = c.type == format::kChunkBase ? 20 : format::kLodFixedBytes;
    const size_t sizes = fixed - 12;  // the three section sizes end the fixed part
    for (size_t i = p; i < p + fixed; ++i) r[i] = Region::ChunkCounts;
    const uint32_t conn = getU32(s, p + sizes), geom = getU32(s, p + sizes + 4);
    size_t q = p + fixed;
    for (size_t i = 0; i < conn; ++i) r[q++] = Region::Connectivity;
    for (size_t i = 0; i < geom; ++i) r[q++] = Region::Geometry;
    while (q < c.end()) r[q++] = Region::Fields;
  }
  return r;
}

// ---- Decoding a damaged stream --------------------------------------------------------------

struct Outcome {
  DecodeStatus status = DecodeStatus::NeedMoreData;
  DecodeError error = DecodeError::None;
  std::string message;
  uint32_t levels = 0;
  Snapshot last;  // the mesh at the end
};

// Feeds `bad` at the good stream's chunk boundaries and checks what must hold whatever the
// damage at byte `damaged` (everything before it is the good stream): never a crash; the levels
// before the damage decode as the reference; on an error the message is set, and the mesh is the
// one of the last complete level, with the reference's content if no damaged chunk decoded.
Outcome decodeDamaged(const std::string& bad, const TestStream& good, size_t damaged,
                      const std::string& what) {
  std::vector<size_t> cuts{good.framing.headerBytes};
  for (const ChunkInfo& c : good.framing.chunks) cuts.push_back(c.end());
  Decoder d;
  size_t off = 0;
  Snapshot afterDamage;  // the last level completed from damaged bytes, if any
  bool haveAfter = false;
  for (size_t i = 0; i <= cuts.size() && off < bad.size(); ++i) {
    const size_t end = i < cuts.size() ? std::min(cuts[i], bad.size()) : bad.size();
    if (end <= off) continue;
    const uint32_t before = d.levelCount();
    const DecodeStatus st = d.append(bytesOf(bad) + off, end - off);
    off = end;
    if (st == DecodeStatus::Error) break;
    if (d.levelCount() != before && end > damaged) {
      afterDamage = snapshot(d);
      haveAfter = true;
    }
  }
  Outcome o;
  o.status = d.status();
  o.error = d.error();
  o.message = d.errorMessage();
  o.levels = d.levelCount();
  o.last = snapshot(d);
  expectConsistent(d, what);
  const uint32_t intact = levelsWithin(good.framing, damaged);
  EXPECT_GE(o.levels, intact) << what << ": levels before the damage were lost";
  if (o.levels > 0 && o.levels <= intact) {
    EXPECT_TRUE(o.last == good.levels[o.levels - 1])
        << what << ": " << firstDifference(o.last, good.levels[o.levels - 1]);
  }
  if (o.status == DecodeStatus::Error) {
    EXPECT_NE(o.error, DecodeError::None) << what;
    EXPECT_FALSE(o.message.empty()) << what;
    if (haveAfter && afterDamage.levels == o.levels) {
      EXPECT_TRUE(o.last == afterDamage)
          << what
          << ": the failed chunk was not rolled back: " << firstDifference(o.last, afterDamage);
    }
    // An error is final.
    const uint8_t more[3] = {1, 2, 3};
    EXPECT_EQ(d.append(more, 3), DecodeStatus::Error) << what;
    EXPECT_EQ(d.levelCount(), o.levels) << what;
    EXPECT_EQ(d.errorMessage(), o.message) << what;
  } else {
    EXPECT_EQ(o.error, DecodeError::None) << what;
    EXPECT_TRUE(o.message.empty()) << what;
  }
  if (o.status == DecodeStatus::Complete) {
    EXPECT_EQ(o.levels, d.header().lods + 1) << what;
    EXPECT_EQ(d.vertexCount(), d.header().vertices)
        << what << ": complete, but not the header's vertex count";
    EXPECT_EQ(d.tetCount(), d.header().tets)
        << what << ": complete, but not the header's tet count";
  }
  return o;
}

std::string flipBit(const std::string& s, size_t bit) {
  std::string t = s;
  t[bit / 8] = char(uint8_t(t[bit / 8]) ^ (1u << (bit % 8)));
  return t;
}

// Per region: how single-bit flips ended.
struct FlipTally {
  std::map<Region, std::array<size_t, 3>> counts;  // NeedMoreData, Complete, Error
  // Accepted flips whose last level is not a valid mesh on the quantized coordinates (duplicate
  // tets, non-manifold faces, unused vertices, inverted or zero-volume tets, bad indices): the
  // decoder must reject those, since it hands out only valid levels. The first is kept verbatim.
  size_t acceptedBroken = 0;
  std::map<Region, size_t> brokenByRegion;
  std::string firstBroken;
  // Prints the tally and fails if any damaged stream was accepted with an invalid last level.
  void report(const std::string& what) const {
    std::cout << what << ":\n";
    for (const auto& [r, c] : counts)
      std::cout << "  " << regionName(r) << ": " << c[2] << " errors, " << c[1] << " complete, "
                << c[0] << " waiting for more data\n";
    std::cout << "  accepted damage with an invalid last level: " << acceptedBroken << "\n";
    for (const auto& [r, n] : brokenByRegion)
      std::cout << "    in " << regionName(r) << ": " << n << "\n";
    EXPECT_EQ(acceptedBroken, 0u) << what << ": accepted damaged streams whose last level is not "
                                  << "a valid mesh; the first: " << firstBroken;
  }
};

// The findings that make a decoded level invalid, on its quantized coordinates (integers, so the
// orientation test is exact).
ValidationReport levelDefects(const Snapshot& s) {
  TetMesh m;
  for (const auto& q : s.q) m.positions.push_back({double(q[0]), double(q[1]), double(q[2])});
  m.tets = s.tets;
  return validate(m, 1);
}

void tallyIfInvalid(const Snapshot& s, Region r, const std::string& what, FlipTally& tally) {
  const ValidationReport v = levelDefects(s);
  if (v.ok()) return;
  ++tally.brokenByRegion[r];
  if (tally.acceptedBroken++ == 0) tally.firstBroken = what + ": " + firstFinding(v);
}

// Flips bit `bit` of the stream and judges the outcome by the region it hit.
void checkFlip(const TestStream& t, const std::vector<Region>& reg, size_t bit, FlipTally& tally) {
  const size_t byte = bit / 8;
  const Region r = reg[byte];
  const std::string what = std::string("bit ") + std::to_string(bit % 8) + " of byte " +
                           std::to_string(byte) + " (" + regionName(r) + ")";
  const Outcome o = decodeDamaged(flipBit(t.bytes, bit), t, byte, what);
  ++tally.counts[r][size_t(o.status)];
  // The whole stream was given: the decoder knows its declared length, so it must have decided.
  EXPECT_NE(o.status, DecodeStatus::NeedMoreData) << what << ": undecided after the whole stream";
  if (o.status != DecodeStatus::Complete) return;
  const Snapshot& ref = t.levels.back();
  switch (r) {
    case Region::HeaderBBox:
    case Region::FieldRange:
      // Only dequantization changes.
      EXPECT_TRUE(o.last.tets == ref.tets && o.last.q == ref.q) << what;
      break;
    case Region::FieldName:
      EXPECT_TRUE(o.last == ref) << what;
      break;
    case Region::Geometry:
      // In walk-first and paper streams geometry never steers connectivity; in geometry-first
      // streams the positions order the walk candidates, so a damaged position may decode to
      // another walk. Either way moved vertices must still leave every tet positive.
      if (!t.geometryFirst) {
        EXPECT_TRUE(o.last.tets == ref.tets) << what << ": a geometry bit changed the connectivity";
      }
      tallyIfInvalid(o.last, r, what, tally);
      break;
    case Region::Fields:
      EXPECT_TRUE(o.last.tets == ref.tets && o.last.q == ref.q) << what;
      break;
    case Region::Reserved:
      ADD_FAILURE() << what << ": a non-zero reserved field was accepted";
      break;
    case Region::Connectivity:
    case Region::Shared:
      // A different walk may be accepted (or a padding bit), or other positions and field values,
      // but only if they give a valid mesh.
      tallyIfInvalid(o.last, r, what, tally);
      break;
    case Region::Permutation:
      // Padding bits after the last entry are the only ones a permutation can absorb.
      {
        const uint64_t used = uint64_t(ref.q.size()) * bitsFor(ref.q.size());
        EXPECT_GE(bit - t.framing.chunks.back().payloadOffset() * 8, used)
            << what << ": a damaged permutation was accepted";
        EXPECT_TRUE(o.last == ref) << what;
      }
      break;
    default:
      ADD_FAILURE() << what << ": accepted as a complete stream";
  }
}

}  // namespace

// ---- Good streams in pieces -------------------------------------------------------------------

TEST(DecoderStream, StopAfterLevelMatchesChunkByChunk) {
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    ASSERT_GE(t->levels.size(), 5u);
    for (uint32_t k = 0; k < t->levels.size(); ++k) {
      Decoder d(k);
      EXPECT_EQ(appendAll(d, t->bytes), DecodeStatus::Complete)
          << "stop after " << k << ": " << d.errorMessage();
      EXPECT_EQ(d.levelCount(), k + 1);
      EXPECT_TRUE(snapshot(d) == t->levels[k])
          << "level " << k << ": " << firstDifference(snapshot(d), t->levels[k]);
      // The permutation belongs to the last level only.
      EXPECT_EQ(d.permutation(),
                k + 1 == t->levels.size() ? t->permutation : std::vector<uint32_t>());
      // A decoder told to stop ignores what follows.
      const uint8_t extra[4] = {0xFF, 0xFF, 0xFF, 0xFF};
      EXPECT_EQ(d.append(extra, 4), DecodeStatus::Complete);
      EXPECT_EQ(d.levelCount(), k + 1);
    }
  }
}

// The tools that show every level (lod_hashes, tetspray info, bench_codec) split a stream with
// pieceEnd: its pieces must be the header and the chunks, so that each LOD piece brings exactly
// one level (bench_codec once split version-6 streams by version 2's prefixes, and its
// level-by-level figures measured one or two levels).
TEST(DecoderStream, PieceEndSplitsAtTheHeaderAndEachChunk) {
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const uint8_t* b = bytesOf(t->bytes);
    const size_t size = t->bytes.size();
    std::vector<size_t> ends;
    for (size_t at = 0; at < size;) ends.push_back(at = pieceEnd(b, size, at));
    const Framing& f = t->framing;
    ASSERT_EQ(ends.size(), f.chunks.size() + 1);
    EXPECT_EQ(ends[0], f.headerBytes);
    for (size_t i = 0; i < f.chunks.size(); ++i) EXPECT_EQ(ends[i + 1], f.chunks[i].end());
    Decoder d;
    size_t at = 0;
    for (size_t i = 0; i < ends.size(); ++i) {
      const uint32_t before = d.levelCount();
      d.append(b + at, ends[i] - at);
      at = ends[i];
      const bool level = i > 0 && (f.chunks[i - 1].type == format::kChunkBase ||
                                   f.chunks[i - 1].type == format::kChunkLod);
      EXPECT_EQ(d.levelCount(), before + (level ? 1u : 0u)) << "piece " << i;
    }
    EXPECT_EQ(d.status(), DecodeStatus::Complete) << d.errorMessage();
    EXPECT_EQ(d.levelCount(), t->levels.size());
  }
  // Framing that is not all there, or runs past the data, ends the piece at the data's end.
  const std::string& s = defaultStream().bytes;
  EXPECT_EQ(pieceEnd(bytesOf(s), 8, 0), 8u);
  const size_t header = defaultStream().framing.headerBytes;
  EXPECT_EQ(pieceEnd(bytesOf(s), header + 1, header), header + 1);
}

// The symbol-cost meter is statistics only: without it every level is the same, chunk by
// chunk, and the costs it would have measured stay zero.
TEST(DecoderStream, LevelsDoNotDependOnTheCostMeter) {
  for (const TestStream* t : {&defaultStream(), &walkFirstStream()}) {
    Decoder metered, unmetered;
    unmetered.countSymbolCosts(false);
    const Framing& f = t->framing;
    size_t at = 0;
    std::vector<size_t> ends = {f.headerBytes};
    for (const ChunkInfo& c : f.chunks) ends.push_back(c.end());
    for (size_t k = 0; k < ends.size(); ++k) {
      const size_t end = ends[k];
      const auto* p = reinterpret_cast<const uint8_t*>(t->bytes.data()) + at;
      metered.append(p, end - at);
      unmetered.append(p, end - at);
      at = end;
      ASSERT_EQ(unmetered.levelCount(), metered.levelCount()) << streamName(*t);
      EXPECT_TRUE(snapshot(unmetered) == snapshot(metered))
          << streamName(*t) << ", chunk " << k << ": "
          << firstDifference(snapshot(unmetered), snapshot(metered));
    }
    EXPECT_EQ(unmetered.status(), DecodeStatus::Complete) << unmetered.errorMessage();
    EXPECT_GT(metered.stats().lodCosts.marks + metered.stats().lodCosts.step, 0u);
    EXPECT_EQ(unmetered.stats().lodCosts.marks + unmetered.stats().lodCosts.step +
                  unmetered.stats().lodCosts.geometry,
              0u);
  }
}

// Version 5's boundary degrees (decoder/model_marks.h), kept through the splits from each split's
// link and walk, equal the number of boundary triangles through each vertex counted afresh at
// every level, in both walk orders and on a mesh of 1,500 points (streams of version 5 or later).
TEST(DecoderStream, BoundaryDegreesFollowTheSplits) {
  TempDir dir;
  const TestStream larger = makeStream(
      readMeshOrFail(tetgenRandomPoints(dir.file("pts"), 1500, 9) + ".node"), false, true);
  for (const TestStream* t : {&defaultStream(), &walkFirstStream(), &larger, &version5Stream()}) {
    ASSERT_GE(getU32(t->bytes, 4) & 0xFFFFu, 5u);
    Decoder d;
    const Framing& f = t->framing;
    size_t at = 0, checked = 0;
    for (const ChunkInfo& c : f.chunks) {
      d.append(bytesOf(t->bytes) + at, c.end() - at);
      at = c.end();
      if (d.levelCount() < 2) continue;  // the degrees start with the first refinement
      const MarkHistory& h = DecoderTestAccess::history(d);
      ASSERT_TRUE(h.borderReady);
      std::vector<unsigned> fresh(d.vertexCount(), 0);
      for (const Tri& tri : boundaryTriangles(d.tets(), d.vertexCount()))
        for (uint32_t x : tri) ++fresh[x];
      ASSERT_GE(h.borderDegree.size(), fresh.size());
      for (uint32_t x = 0; x < d.vertexCount(); ++x)
        ASSERT_EQ(h.borderDegree[x], fresh[x])
            << streamName(*t) << ", level " << d.levelCount() - 1 << ", vertex " << x;
      ++checked;
    }
    EXPECT_EQ(d.status(), DecodeStatus::Complete) << d.errorMessage();
    EXPECT_GT(checked, 10u) << streamName(*t);
  }
}

TEST(DecoderStream, PiecesOfAnySizeGiveTheSameLevels) {
  std::mt19937_64 rng(2024);
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const std::string& s = t->bytes;
    for (int mode = 0; mode < 3; ++mode) {
      SCOPED_TRACE(mode == 0 ? "1-byte pieces" : mode == 1 ? "7-byte pieces" : "random pieces");
      Decoder d;
      std::uniform_int_distribution<size_t> size(1, 400);
      size_t off = 0, checked = 0;
      DecodeStatus st = DecodeStatus::NeedMoreData;
      while (off < s.size()) {
        const size_t n = std::min(s.size() - off, mode == 0   ? size_t(1)
                                                  : mode == 1 ? size_t(7)
                                                              : size(rng));
        const uint32_t before = d.levelCount();
        st = d.append(bytesOf(s) + off, n);
        off += n;
        ASSERT_NE(st, DecodeStatus::Error) << "at byte " << off << ": " << d.errorMessage();
        if (st == DecodeStatus::NeedMoreData) {
          ASSERT_LT(off, s.size());
        }
        if (d.levelCount() != before) {
          // A piece smaller than every chunk completes at most one.
          if (mode < 2) {
            EXPECT_EQ(d.levelCount(), before + 1);
          }
          const uint32_t k = d.levelCount() - 1;
          ASSERT_LT(k, t->levels.size());
          const Snapshot now = snapshot(d);
          EXPECT_TRUE(now == t->levels[k])
              << "level " << k << ": " << firstDifference(now, t->levels[k]);
          ++checked;
        }
      }
      EXPECT_EQ(st, DecodeStatus::Complete);
      EXPECT_EQ(d.levelCount(), t->levels.size());
      EXPECT_EQ(d.permutation(), t->permutation);
      EXPECT_EQ(d.bytesConsumed(), s.size());
      if (mode < 2) {
        EXPECT_EQ(checked, t->levels.size());
      }
    }
  }
}

TEST(DecoderStream, EmptyAppendsChangeNothing) {
  const TestStream& t = defaultStream();
  Decoder d;
  EXPECT_EQ(d.append(nullptr, 0), DecodeStatus::NeedMoreData);
  EXPECT_EQ(d.levelCount(), 0u);
  EXPECT_FALSE(d.hasHeader());
  EXPECT_EQ(d.append(bytesOf(t.bytes), t.framing.headerBytes), DecodeStatus::NeedMoreData);
  EXPECT_TRUE(d.hasHeader());
  EXPECT_EQ(d.append(nullptr, 0), DecodeStatus::NeedMoreData);
  EXPECT_EQ(d.levelCount(), 0u);
  EXPECT_EQ(
      d.append(bytesOf(t.bytes) + t.framing.headerBytes, t.bytes.size() - t.framing.headerBytes),
      DecodeStatus::Complete);
  EXPECT_EQ(d.append(nullptr, 0), DecodeStatus::Complete);
  EXPECT_TRUE(snapshot(d) == t.levels.back());
}

// Cut at every chunk boundary (and one byte either side) and at random places: the decoder waits
// for more, shows the last complete level, and finishes when given the rest.
TEST(DecoderStream, CutAnywhere) {
  std::mt19937_64 rng(77);
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const std::string& s = t->bytes;
    std::vector<size_t> cuts{
        0, 1, 4, 7, 8, 11, 12, t->framing.headerBytes - 1, t->framing.headerBytes};
    for (const ChunkInfo& c : t->framing.chunks)
      for (size_t x : {c.offset + 1, c.offset + 4, c.offset + 5, c.end() - 1, c.end()})
        cuts.push_back(x);
    std::uniform_int_distribution<size_t> at(0, s.size() - 1);
    for (int i = 0; i < 200; ++i) cuts.push_back(at(rng));
    for (size_t cut : cuts) {
      if (cut >= s.size()) continue;
      SCOPED_TRACE("cut at byte " + std::to_string(cut) + " of " + std::to_string(s.size()));
      Decoder d;
      ASSERT_EQ(d.append(bytesOf(s), cut), DecodeStatus::NeedMoreData) << d.errorMessage();
      const uint32_t levels = levelsWithin(t->framing, cut);
      ASSERT_EQ(d.levelCount(), levels);
      // Consumed: the header and the whole chunks before the cut.
      size_t consumed = cut >= t->framing.headerBytes ? t->framing.headerBytes : 0;
      for (const ChunkInfo& c : t->framing.chunks)
        if (c.end() <= cut) consumed = c.end();
      EXPECT_EQ(d.bytesConsumed(), consumed);
      if (levels > 0) {
        const Snapshot now = snapshot(d);
        EXPECT_TRUE(now == t->levels[levels - 1]) << firstDifference(now, t->levels[levels - 1]);
      } else {
        EXPECT_EQ(d.vertexCount(), 0u);
        EXPECT_EQ(d.tetCount(), 0u);
      }
      expectConsistent(d, "cut");
      ASSERT_EQ(d.append(bytesOf(s) + cut, s.size() - cut), DecodeStatus::Complete)
          << d.errorMessage();
      EXPECT_TRUE(snapshot(d) == t->levels.back());
      EXPECT_EQ(d.permutation(), t->permutation);
    }
  }
}

// ---- Hostile streams --------------------------------------------------------------------------

TEST(DecoderHostile, EveryBitOfTheHeader) {
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const std::vector<Region> reg = regions(*t);
    FlipTally tally;
    for (size_t bit = 0; bit < t->framing.headerBytes * 8; ++bit) checkFlip(*t, reg, bit, tally);
    tally.report(std::string("header flips, ") + streamName(*t));
  }
}

TEST(DecoderHostile, EveryBitOfEachChunkStart) {
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const std::vector<Region> reg = regions(*t);
    FlipTally tally;
    // Under the sanitizers every third bit (a different third in each chunk) keeps the time sane.
    const size_t stride = kSanitized ? 3 : 1;
    for (size_t i = 0; i < t->framing.chunks.size(); ++i) {
      const ChunkInfo& c = t->framing.chunks[i];
      const size_t end = std::min(c.end(), c.offset + 64) * 8;
      for (size_t bit = c.offset * 8 + i % stride; bit < end; bit += stride)
        checkFlip(*t, reg, bit, tally);
    }
    tally.report(std::string("chunk-start flips, ") + streamName(*t));
  }
}

TEST(DecoderHostile, RandomBitFlips) {
  std::mt19937_64 rng(99);
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const std::vector<Region> reg = regions(*t);
    FlipTally tally;
    std::uniform_int_distribution<size_t> at(0, t->bytes.size() * 8 - 1);
    const int flips = kSanitized ? 400 : 1000;  // 2,000 natively over the two streams
    for (int i = 0; i < flips; ++i) checkFlip(*t, reg, at(rng), tally);
    tally.report(std::string("random flips, ") + streamName(*t));
  }
}

// Several flipped bits at once in one chunk's payload.
TEST(DecoderHostile, BurstsOfFlips) {
  std::mt19937_64 rng(5);
  const TestStream& t = defaultStream();
  for (int i = 0; i < 300; ++i) {
    const ChunkInfo& c = t.framing.chunks[rng() % t.framing.chunks.size()];
    std::string bad = t.bytes;
    size_t first = bad.size();
    for (int k = 0; k < 8; ++k) {
      const size_t byte = c.payloadOffset() + rng() % c.payload;
      bad[byte] = char(rng());
      first = std::min(first, byte);
    }
    decodeDamaged(bad, t, first, "burst " + std::to_string(i));
  }
}

TEST(DecoderHostile, TruncationPlusGarbage) {
  std::mt19937_64 rng(31);
  const TestStream& t = defaultStream();
  size_t errors = 0, cases = 0;
  for (int i = 0; i < 300; ++i) {
    const size_t cut = rng() % t.bytes.size();
    std::string bad = t.bytes.substr(0, cut);
    const size_t n = 1 + rng() % 300;
    for (size_t k = 0; k < n; ++k) bad += char(rng());
    const Outcome o = decodeDamaged(
        bad, t, cut,
        "cut at " + std::to_string(cut) + " + " + std::to_string(n) + " garbage bytes");
    ++cases;
    errors += o.status == DecodeStatus::Error;
    EXPECT_NE(o.status, DecodeStatus::Complete) << "garbage accepted after a cut at " << cut;
  }
  // Garbage that reads as a chunk still to come leaves the decoder waiting; most is refused.
  EXPECT_GT(errors, cases / 2);
}

TEST(DecoderHostile, WrongMagic) {
  const TestStream& t = defaultStream();
  for (size_t i = 0; i < 4; ++i) {
    std::string bad = t.bytes;
    bad[i] = 'X';
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_EQ(d.error(), DecodeError::BadMagic);
    EXPECT_NE(d.errorMessage().find("magic"), std::string::npos) << d.errorMessage();
    EXPECT_EQ(d.levelCount(), 0u);
  }
  // The magic is judged as soon as it arrives: one wrong byte is enough.
  Decoder d;
  const uint8_t x = 'X';
  EXPECT_EQ(d.append(&x, 1), DecodeStatus::Error);
  EXPECT_EQ(d.error(), DecodeError::BadMagic);
  Decoder partial;
  EXPECT_EQ(partial.append(bytesOf(t.bytes), 3), DecodeStatus::NeedMoreData);
  // Not a stream at all: a mesh file's text.
  Decoder text;
  const std::string mesh = "MeshVersionFormatted 2\nDimension 3\n";
  EXPECT_EQ(appendAll(text, mesh), DecodeStatus::Error);
  EXPECT_EQ(text.error(), DecodeError::BadMagic);
}

TEST(DecoderHostile, UnsupportedVersions) {
  const TestStream& t = defaultStream();
  for (uint16_t v : {uint16_t(0), uint16_t(1), uint16_t(format::kVersion + 1), uint16_t(0x0100),
                     uint16_t(0xFFFF)}) {
    std::string bad = t.bytes;
    putU16At(bad, 4, v);
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_EQ(d.error(), DecodeError::UnsupportedVersion);
    EXPECT_NE(d.errorMessage().find("version " + std::to_string(v) + " is not supported"),
              std::string::npos)
        << d.errorMessage();
    EXPECT_EQ(d.levelCount(), 0u);
    // Judged as soon as the version arrives.
    Decoder early;
    EXPECT_EQ(early.append(bytesOf(bad), 8), DecodeStatus::Error);
    EXPECT_EQ(early.error(), DecodeError::UnsupportedVersion);
  }
}

TEST(DecoderHostile, HugeDeclaredCounts) {
  const TestStream& t = defaultStream();
  {
    std::string bad = t.bytes;
    setHeaderField(bad, HeaderField::Tets, 0xFFFFFFF0u);
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_EQ(d.error(), DecodeError::LimitExceeded) << d.errorMessage();
    EXPECT_NE(d.errorMessage().find("4294967280"), std::string::npos) << d.errorMessage();
  }
  {
    std::string bad = t.bytes;
    setHeaderField(bad, HeaderField::Vertices, 0xFFFFFFF0u);
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_FALSE(d.errorMessage().empty());
    EXPECT_EQ(d.levelCount(), 0u);
  }
  {
    std::string bad = t.bytes;
    setHeaderField(bad, HeaderField::Lods, 0xFFFFFFF0u);
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_FALSE(d.errorMessage().empty());
  }
  {
    std::string bad = t.bytes;
    setHeaderField(bad, HeaderField::StreamBytes, ~uint64_t(0));
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_FALSE(d.errorMessage().empty());
  }
  {
    std::string bad = t.bytes;
    putU32At(bad, 8, 0xFFFFFFF0u);  // header length
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_EQ(d.error(), DecodeError::BadHeader);
  }
  // The base chunk's vertex and tet counts.
  for (size_t field : {0u, 4u}) {
    std::string bad = t.bytes;
    putU32At(bad, t.framing.chunks[0].payloadOffset() + field, 0xFFFFFFF0u);
    Decoder d;
    EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
    EXPECT_FALSE(d.errorMessage().empty());
    EXPECT_EQ(d.levelCount(), 0u);
  }
}

TEST(DecoderHostile, ChunkLengthAllOnes) {
  const TestStream& t = defaultStream();
  for (size_t i :
       {size_t(0), size_t(1), t.framing.chunks.size() / 2, t.framing.chunks.size() - 1}) {
    const ChunkInfo& c = t.framing.chunks[i];
    std::string bad = t.bytes;
    putU32At(bad, c.offset, 0xFFFFFFFFu);
    const Outcome o =
        decodeDamaged(bad, t, c.offset, "chunk " + std::to_string(i) + " length 0xFFFFFFFF");
    EXPECT_EQ(o.status, DecodeStatus::Error);
    EXPECT_EQ(o.error, DecodeError::BadChunk) << o.message;
    EXPECT_EQ(o.levels, levelsWithin(t.framing, c.offset));
  }
}

// A declared stream length far above 4 GiB with a chunk length of 0xFFFFFFFB or more: the chunk's
// end is past 2^32, so an offset sum in a 32-bit size_t wraps (the WebAssembly build has one). The
// chunk fits in the declared length, so the decoder must wait for its bytes, with the levels
// before it intact; with a declared length the chunk overruns, it is an error that says so.
TEST(DecoderHostile, ChunkEndPastFourGigabytes) {
  const TestStream& t = defaultStream();
  for (size_t i : {size_t(0), size_t(1), t.framing.chunks.size() - 1})
    for (uint32_t length : {0xFFFFFFFBu, 0xFFFFFFFCu, 0xFFFFFFFEu, 0xFFFFFFFFu}) {
      const ChunkInfo& c = t.framing.chunks[i];
      const std::string what = "chunk " + std::to_string(i) + " length " + std::to_string(length);
      std::string bad = withChunkLength(t.bytes, c, length);
      setHeaderField(bad, HeaderField::StreamBytes, uint64_t(1) << 40);
      resealHeader(bad);
      Decoder d;
      EXPECT_EQ(appendAll(d, bad), DecodeStatus::NeedMoreData) << what << ": " << d.errorMessage();
      EXPECT_EQ(d.levelCount(), levelsWithin(t.framing, c.offset)) << what;
      const std::string more(1 << 16, '\0');
      EXPECT_EQ(appendAll(d, more), DecodeStatus::NeedMoreData) << what << ": " << d.errorMessage();

      setHeaderField(bad, HeaderField::StreamBytes, (uint64_t(1) << 32) + 100);
      resealHeader(bad);
      Decoder e;
      EXPECT_EQ(appendAll(e, bad), DecodeStatus::Error) << what;
      EXPECT_EQ(e.error(), DecodeError::BadChunk) << what << ": " << e.errorMessage();
      EXPECT_NE(e.errorMessage().find("runs past the declared stream length"), std::string::npos)
          << what << ": " << e.errorMessage();
      EXPECT_EQ(e.levelCount(), levelsWithin(t.framing, c.offset)) << what;
    }
}

// Version 6's chunk length, a varint: one that is not minimal, runs to 6 bytes or exceeds 2^32 - 1
// is refused where it stands, with the levels before it kept, whatever the pieces.
TEST(DecoderHostile, ChunkLengthVarintMalformed) {
  const TestStream& t = defaultStream();
  ASSERT_GE(getU32(t.bytes, 4) & 0xFFFFu, 6u);
  const std::vector<ChunkInfo>& ch = t.framing.chunks;
  for (size_t i : {size_t(0), size_t(1), ch.size() / 2, ch.size() - 1}) {
    const ChunkInfo& c = ch[i];
    std::string minimal = t.bytes.substr(c.offset, c.prefix);
    std::string longer = minimal;
    longer.back() = char(uint8_t(longer.back()) | 0x80);
    longer.push_back('\0');  // the same value, one byte longer
    const std::pair<const char*, std::string> cases[] = {
        {"not minimal", longer},
        {"six bytes", std::string("\xFF\xFF\xFF\xFF\xFF\x01", 6)},
        {"2^32", std::string("\x80\x80\x80\x80\x10", 5)}};
    for (const auto& [name, prefix] : cases) {
      const std::string what = "chunk " + std::to_string(i) + " length " + name;
      const std::string bad =
          t.bytes.substr(0, c.offset) + prefix + t.bytes.substr(c.payloadOffset());
      const Outcome o = decodeDamaged(bad, t, c.offset, what);
      EXPECT_EQ(o.status, DecodeStatus::Error) << what;
      EXPECT_EQ(o.error, DecodeError::BadChunk) << what << ": " << o.message;
      EXPECT_NE(o.message.find("not a minimal varint"), std::string::npos)
          << what << ": " << o.message;
      EXPECT_EQ(o.levels, levelsWithin(t.framing, c.offset)) << what;
    }
  }
}

// A declared stream length that ends inside a chunk's varint length: refused as running past it,
// whether the bytes come at once or one at a time.
TEST(DecoderHostile, DeclaredLengthEndsInsideAChunkLength) {
  const TestStream& t = defaultStream();
  const std::vector<ChunkInfo>& ch = t.framing.chunks;
  const auto it =
      std::find_if(ch.begin() + 1, ch.end(), [](const ChunkInfo& c) { return c.prefix >= 2; });
  ASSERT_NE(it, ch.end()) << "no chunk of 128 bytes or more";
  std::string bad = t.bytes;
  int64_t delta = 0;
  for (int round = 0; round < 3; ++round) {  // the header's own length may change with the value
    bad = t.bytes;
    setHeaderField(bad, HeaderField::StreamBytes, uint64_t(int64_t(it->offset) + delta + 1));
    delta = int64_t(bad.size()) - int64_t(t.bytes.size());
  }
  resealHeader(bad);
  ASSERT_EQ(readCompactHeader(bad).values[0], uint64_t(int64_t(it->offset) + delta + 1));
  for (bool byByte : {false, true}) {
    Decoder d;
    DecodeStatus st = DecodeStatus::NeedMoreData;
    if (byByte)
      for (size_t k = 0; k < bad.size() && st == DecodeStatus::NeedMoreData; ++k)
        st = d.append(bytesOf(bad) + k, 1);
    else
      st = appendAll(d, bad);
    EXPECT_EQ(st, DecodeStatus::Error) << (byByte ? "byte by byte" : "at once");
    EXPECT_EQ(d.error(), DecodeError::BadChunk) << d.errorMessage();
    EXPECT_NE(d.errorMessage().find("runs past the declared stream length"), std::string::npos)
        << d.errorMessage();
    EXPECT_EQ(d.levelCount(), size_t(it - ch.begin()));
  }
}

// Versions 2 to 5 (version 6 has no type byte: a chunk's type is its place).
TEST(DecoderHostile, UnknownChunkType) {
  const TestStream& t = version5Stream();
  for (uint8_t type :
       {uint8_t(0), uint8_t(4), uint8_t(0xFF), format::kChunkBase, format::kChunkPermutation}) {
    std::string bad = t.bytes;
    const ChunkInfo& c = t.framing.chunks[1];  // the first LOD chunk
    bad[c.offset + 4] = char(type);
    const Outcome o = decodeDamaged(bad, t, c.offset, "chunk type " + std::to_string(type));
    EXPECT_EQ(o.status, DecodeStatus::Error);
    EXPECT_EQ(o.error, DecodeError::BadChunk) << o.message;
    EXPECT_EQ(o.levels, 1u);
  }
}

// A LOD chunk whose split count is one more or one less than the splits it codes.
TEST(DecoderHostile, SplitCountPatched) {
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const std::vector<ChunkInfo>& ch = t->framing.chunks;
    for (size_t i : {size_t(1), ch.size() / 2, size_t(t->levels.size() - 1)}) {
      ASSERT_EQ(ch[i].type, format::kChunkLod);
      for (int delta : {-1, +1}) {
        std::string bad = t->bytes;
        const size_t at = ch[i].payloadOffset();
        putU32At(bad, at, getU32(bad, at) + uint32_t(delta));
        const std::string what =
            "LOD chunk " + std::to_string(i) + " split count " + (delta > 0 ? "+1" : "-1");
        const Outcome o = decodeDamaged(bad, *t, at, what);
        EXPECT_EQ(o.status, DecodeStatus::Error) << what;
        EXPECT_EQ(o.levels, i) << what;
        // The same, with the vertex count after the LOD patched to match the split count.
        putU32At(bad, at + 4, getU32(bad, at + 4) + uint32_t(delta));
        const Outcome o2 = decodeDamaged(bad, *t, at, what + ", vertex count patched too");
        EXPECT_EQ(o2.status, DecodeStatus::Error) << what;
        EXPECT_EQ(o2.levels, i) << what;
      }
    }
  }
}

TEST(DecoderHostile, TrailingBytes) {
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    // In the same piece as the end of the stream.
    {
      Decoder d;
      const std::string bad = t->bytes + std::string(1, '\0');
      EXPECT_EQ(appendAll(d, bad), DecodeStatus::Error);
      EXPECT_EQ(d.error(), DecodeError::TrailingData) << d.errorMessage();
      EXPECT_FALSE(d.errorMessage().empty());
      EXPECT_EQ(d.levelCount(), t->levels.size());
      EXPECT_TRUE(snapshot(d) == t->levels.back());
    }
    // In a later piece.
    {
      Decoder d;
      EXPECT_EQ(appendAll(d, t->bytes), DecodeStatus::Complete);
      const uint8_t extra[2] = {0, 0};
      EXPECT_EQ(d.append(extra, 2), DecodeStatus::Error);
      EXPECT_EQ(d.error(), DecodeError::TrailingData);
      EXPECT_TRUE(snapshot(d) == t->levels.back());
    }
    // A whole second stream.
    {
      Decoder d;
      EXPECT_EQ(appendAll(d, t->bytes + t->bytes), DecodeStatus::Error);
      EXPECT_EQ(d.error(), DecodeError::TrailingData);
    }
  }
}

// The declared stream length one byte off in either direction.
TEST(DecoderHostile, DeclaredLengthOffByOne) {
  const TestStream& t = defaultStream();
  for (int delta : {-1, +1}) {
    std::string bad = t.bytes;
    setHeaderField(bad, HeaderField::StreamBytes, t.bytes.size() + delta);
    const Outcome o = decodeDamaged(bad, t, 12, "stream length " + std::to_string(delta));
    EXPECT_EQ(o.status, DecodeStatus::Error);
  }
}

// ---- The C API --------------------------------------------------------------------------------

TEST(DecoderCApi, ErrorCodesMatch) {
  EXPECT_EQ(int(DecodeError::None), TETSPRAY_OK);
  EXPECT_EQ(int(DecodeError::BadMagic), TETSPRAY_E_BAD_MAGIC);
  EXPECT_EQ(int(DecodeError::UnsupportedVersion), TETSPRAY_E_UNSUPPORTED_VERSION);
  EXPECT_EQ(int(DecodeError::BadHeader), TETSPRAY_E_BAD_HEADER);
  EXPECT_EQ(int(DecodeError::BadChunk), TETSPRAY_E_BAD_CHUNK);
  EXPECT_EQ(int(DecodeError::BadBaseMesh), TETSPRAY_E_BAD_BASE_MESH);
  EXPECT_EQ(int(DecodeError::BadSplit), TETSPRAY_E_BAD_SPLIT);
  EXPECT_EQ(int(DecodeError::LimitExceeded), TETSPRAY_E_LIMIT);
  EXPECT_EQ(int(DecodeError::TrailingData), TETSPRAY_E_TRAILING_DATA);
}

TEST(DecoderCApi, GoodStream) {
  for (const TestStream* t : {&defaultStream(), &paperStream(), &walkFirstStream()}) {
    const bool keepOrder = !t->permutation.empty();
    SCOPED_TRACE(keepOrder ? "keepOrder stream" : "plain stream");
    tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
    ASSERT_NE(d, nullptr);
    // Before any data.
    EXPECT_EQ(tetspray_decoder_status(d), TETSPRAY_NEED_MORE_DATA);
    EXPECT_EQ(tetspray_decoder_lod_count(d), 0u);
    EXPECT_EQ(tetspray_decoder_total_lods(d), 0u);
    EXPECT_EQ(tetspray_decoder_vertex_count(d), 0u);
    EXPECT_EQ(tetspray_decoder_tet_count(d), 0u);
    EXPECT_EQ(tetspray_decoder_tets(d), nullptr);
    EXPECT_EQ(tetspray_decoder_field_count(d), 0u);
    EXPECT_EQ(tetspray_decoder_field_name(d, 0), nullptr);
    EXPECT_STREQ(tetspray_decoder_error_message(d), "");
    EXPECT_EQ(tetspray_decoder_append(d, nullptr, 0), TETSPRAY_NEED_MORE_DATA);

    // In two pieces: header and base, then the rest.
    const size_t split = t->framing.chunks[0].end();
    EXPECT_EQ(tetspray_decoder_append(d, bytesOf(t->bytes), split), TETSPRAY_NEED_MORE_DATA);
    EXPECT_EQ(tetspray_decoder_lod_count(d), 1u);
    EXPECT_EQ(tetspray_decoder_vertex_count(d), t->levels[0].q.size());
    EXPECT_EQ(tetspray_decoder_total_lods(d), t->levels.size());
    uint32_t count = 123;
    EXPECT_EQ(tetspray_decoder_permutation(d, &count), nullptr);
    EXPECT_EQ(count, 0u);
    EXPECT_EQ(tetspray_decoder_append(d, bytesOf(t->bytes) + split, t->bytes.size() - split),
              TETSPRAY_COMPLETE);
    EXPECT_EQ(tetspray_decoder_status(d), TETSPRAY_COMPLETE);
    EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_OK);
    EXPECT_STREQ(tetspray_decoder_error_message(d), "");

    Decoder ref;
    ASSERT_EQ(appendAll(ref, t->bytes), DecodeStatus::Complete);
    const TetMesh m = ref.toMesh();
    EXPECT_EQ(tetspray_decoder_lod_count(d), t->levels.size());
    EXPECT_EQ(tetspray_decoder_total_lods(d), t->levels.size());
    EXPECT_EQ(tetspray_decoder_final_vertex_count(d), mesh().vertexCount());
    EXPECT_EQ(tetspray_decoder_final_tet_count(d), mesh().tetCount());
    EXPECT_EQ(tetspray_decoder_stream_bytes(d), t->bytes.size());
    double box[6];
    tetspray_decoder_bounds(d, box);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(box[k], ref.header().bboxMin[k]);
      EXPECT_EQ(box[3 + k], ref.header().bboxMax[k]);
    }
    const uint32_t nv = tetspray_decoder_vertex_count(d), nt = tetspray_decoder_tet_count(d);
    ASSERT_EQ(nv, m.vertexCount());
    ASSERT_EQ(nt, m.tetCount());
    const uint32_t* tets = tetspray_decoder_tets(d);
    ASSERT_NE(tets, nullptr);
    EXPECT_EQ(std::memcmp(tets, m.tets.data(), sizeof(Tet) * nt), 0);
    const double* p64 = tetspray_decoder_positions_f64(d);
    const float* p32 = tetspray_decoder_positions_f32(d);
    ASSERT_NE(p64, nullptr);
    ASSERT_NE(p32, nullptr);
    for (uint32_t v = 0; v < nv; ++v)
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(p64[3 * v + k], m.positions[v][k]);
        ASSERT_EQ(p32[3 * v + k], float(m.positions[v][k]));
      }
    uint32_t nb = 0;
    const uint32_t* tris = tetspray_decoder_boundary_triangles(d, &nb);
    const std::vector<Tri> bt = boundaryTriangles(m);
    ASSERT_EQ(nb, bt.size());
    ASSERT_NE(tris, nullptr);
    EXPECT_EQ(std::memcmp(tris, bt.data(), sizeof(Tri) * nb), 0);
    EXPECT_EQ(nonManifoldBoundaryEdges(bt), 0u);

    ASSERT_EQ(tetspray_decoder_field_count(d), 2u);
    EXPECT_STREQ(tetspray_decoder_field_name(d, 0), "temperature");
    EXPECT_STREQ(tetspray_decoder_field_name(d, 1), "flow");
    EXPECT_EQ(tetspray_decoder_field_name(d, 2), nullptr);
    EXPECT_EQ(tetspray_decoder_field_components(d, 0), 1u);
    EXPECT_EQ(tetspray_decoder_field_components(d, 1), 3u);
    EXPECT_EQ(tetspray_decoder_field_components(d, 2), 0u);
    EXPECT_EQ(tetspray_decoder_field_values(d, 2), nullptr);
    for (uint32_t f = 0; f < 2; ++f) {
      const float* vals = tetspray_decoder_field_values(d, f);
      ASSERT_NE(vals, nullptr);
      EXPECT_EQ(
          std::memcmp(vals, m.fields[f].values.data(), sizeof(float) * m.fields[f].values.size()),
          0);
    }

    const uint32_t* perm = tetspray_decoder_permutation(d, &count);
    if (keepOrder) {
      ASSERT_NE(perm, nullptr);
      ASSERT_EQ(count, nv);
      EXPECT_TRUE(std::equal(perm, perm + count, t->permutation.begin()));
    } else {
      EXPECT_EQ(perm, nullptr);
      EXPECT_EQ(count, 0u);
    }
    // Trailing bytes after completion are an error, and the mesh stays.
    const uint8_t extra = 0;
    EXPECT_EQ(tetspray_decoder_append(d, &extra, 1), TETSPRAY_ERROR);
    EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_E_TRAILING_DATA);
    EXPECT_EQ(tetspray_decoder_tet_count(d), nt);
    tetspray_decoder_destroy(d);
  }
  tetspray_decoder_destroy(nullptr);
}

TEST(DecoderCApi, MaxLod) {
  const TestStream& t = defaultStream();
  tetspray_decoder* d = tetspray_decoder_create(2);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(tetspray_decoder_append(d, bytesOf(t.bytes), t.bytes.size()), TETSPRAY_COMPLETE);
  EXPECT_EQ(tetspray_decoder_lod_count(d), 3u);
  EXPECT_EQ(tetspray_decoder_total_lods(d), t.levels.size());
  EXPECT_EQ(tetspray_decoder_vertex_count(d), t.levels[2].q.size());
  EXPECT_EQ(tetspray_decoder_tet_count(d), t.levels[2].tets.size());
  uint32_t count = 1;
  EXPECT_EQ(tetspray_decoder_permutation(d, &count), nullptr);
  EXPECT_EQ(count, 0u);
  tetspray_decoder_destroy(d);
}

TEST(DecoderCApi, BadStreams) {
  const TestStream& t = defaultStream();
  {
    tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
    const char junk[] = "not a stream at all";
    EXPECT_EQ(tetspray_decoder_append(d, reinterpret_cast<const uint8_t*>(junk), sizeof junk),
              TETSPRAY_ERROR);
    EXPECT_EQ(tetspray_decoder_status(d), TETSPRAY_ERROR);
    EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_E_BAD_MAGIC);
    EXPECT_NE(std::string(tetspray_decoder_error_message(d)).find("magic"), std::string::npos);
    EXPECT_EQ(tetspray_decoder_lod_count(d), 0u);
    EXPECT_EQ(tetspray_decoder_vertex_count(d), 0u);
    EXPECT_EQ(tetspray_decoder_tets(d), nullptr);
    uint32_t nb = 7;
    EXPECT_EQ(tetspray_decoder_boundary_triangles(d, &nb), nullptr);
    EXPECT_EQ(nb, 0u);
    // Further data changes nothing.
    EXPECT_EQ(tetspray_decoder_append(d, bytesOf(t.bytes), t.bytes.size()), TETSPRAY_ERROR);
    EXPECT_EQ(tetspray_decoder_lod_count(d), 0u);
    tetspray_decoder_destroy(d);
  }
  {
    std::string bad = t.bytes;
    putU16At(bad, 4, format::kVersion + 1);
    tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
    EXPECT_EQ(tetspray_decoder_append(d, bytesOf(bad), bad.size()), TETSPRAY_ERROR);
    EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_E_UNSUPPORTED_VERSION);
    EXPECT_NE(std::string(tetspray_decoder_error_message(d))
                  .find("version " + std::to_string(format::kVersion + 1)),
              std::string::npos);
    tetspray_decoder_destroy(d);
  }
  {
    // A damaged LOD chunk: the decoder keeps the levels before it.
    std::string bad = t.bytes;
    const ChunkInfo& c = t.framing.chunks[3];
    putU32At(bad, c.payloadOffset(), getU32(bad, c.payloadOffset()) + 1);
    tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
    EXPECT_EQ(tetspray_decoder_append(d, bytesOf(bad), bad.size()), TETSPRAY_ERROR);
    EXPECT_NE(tetspray_decoder_error(d), TETSPRAY_OK);
    EXPECT_GT(std::strlen(tetspray_decoder_error_message(d)), 0u);
    EXPECT_EQ(tetspray_decoder_lod_count(d), 3u);
    EXPECT_EQ(tetspray_decoder_vertex_count(d), t.levels[2].q.size());
    EXPECT_EQ(tetspray_decoder_tet_count(d), t.levels[2].tets.size());
    EXPECT_EQ(std::memcmp(tetspray_decoder_tets(d), t.levels[2].tets.data(),
                          sizeof(Tet) * t.levels[2].tets.size()),
              0);
    uint32_t nb = 0;
    EXPECT_NE(tetspray_decoder_boundary_triangles(d, &nb), nullptr);
    EXPECT_GT(nb, 0u);
    tetspray_decoder_destroy(d);
  }
}
