// Hand-made hostile .spray streams (hostile_streams.h).
//
// Coordinates are given directly on the 16-bit grid, with the bounding box [0, 65535]^3, so that a
// quantized coordinate and its position are the same number.
#include "tests/tools/hostile_streams.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "decoder/base_stage.h"
#include "decoder/format.h"
#include "decoder/lod_stage.h"
#include "decoder/orient.h"
#include "decoder/refine.h"
#include "encoder/bit_writer.h"
#include "encoder/encoding_coder.h"

namespace tetspray::hostile {

namespace {

using Q = std::array<uint32_t, 3>;
constexpr unsigned kBits = 16;

// Bytes 34..35 of a header (docs/FORMAT.md §3), after any change to its other bytes.
void setHeaderCheck(std::string& s) {
  const uint16_t c =
      format::headerCheck(reinterpret_cast<const uint8_t*>(s.data()), format::kFixedHeaderBytesV2);
  s[34] = char(c & 0xFF);
  s[35] = char(c >> 8);
}

void putChunk(std::string& out, uint8_t type, const std::string& payload) {
  putU32(out, uint32_t(payload.size()));
  putU8(out, type);
  out += payload;
}

std::string sections(std::initializer_list<uint32_t> counts, const std::vector<uint8_t>& conn,
                     const std::vector<uint8_t>& geom) {
  std::string p;
  for (uint32_t c : counts) putU32(p, c);
  putU32(p, uint32_t(conn.size()));
  putU32(p, uint32_t(geom.size()));
  putU32(p, 0);  // no fields
  putBytes(p, conn);
  putBytes(p, geom);
  return p;
}

// The one split of a hand-made LOD, for the shared model (decoder/lod_stage.h) to code.
struct OneSplit {
  uint32_t v;
  const Walk* walkToCode;
  Q at;
  uint32_t marked(uint32_t u) const { return u == v; }
  const Walk* walk(uint32_t, const Link&) const { return walkToCode; }
  Q position(uint32_t) const { return at; }
  int64_t field(uint32_t, size_t, unsigned) const { return 0; }
  void split(uint32_t, uint32_t) {}
};

// A stream being built: the decoder's mesh replayed alongside, as the encoder does. Splits are
// coded walk first (no geometric filter on the walk), so that a split may make inverted tets
// for the decoder's check to find. `plainBase` writes the base in paper mode's plain layout, the
// only one that can state a tet's orientation or repeat a tet (the default base is canonical).
struct Builder {
  std::vector<Q> q;
  RefineMesh mesh;
  std::string body;
  uint32_t lods = 0;
  bool plainBase = false;
  LodModels models;
  LodCosts costs;

  void base(const std::vector<Q>& positions, const std::vector<Tet>& tets) {
    q = positions;
    mesh.tets = tets;
    if (plainBase) {
      BitWriter conn, geom;
      const unsigned ib = bitsFor(q.size());
      for (const Tet& t : tets)
        for (uint32_t x : t) conn.bits(x, ib);
      for (const Q& p : q)
        for (uint32_t c : p) geom.bits(c, kBits);
      putChunk(body, format::kChunkBase,
               sections({uint32_t(q.size()), uint32_t(tets.size())}, conn.bytes(), geom.bytes()));
      mesh.rebuildIncidence(uint32_t(q.size()));
      return;
    }
    canonicalBaseTets(mesh.tets);
    EncodingCoder conn, geom, fld;
    BaseModels m;
    BaseCosts c;
    struct Positions {
      const std::vector<Q>& q;
      Q position(uint32_t i) const { return q[i]; }
      int64_t field(uint32_t, size_t, unsigned) const { return 0; }
    } src{positions};
    std::vector<std::vector<uint16_t>> noFields;
    const uint32_t grid[3] = {65535, 65535, 65535};
    if (codeBase(conn, geom, fld, m, c, uint32_t(q.size()), uint32_t(mesh.tets.size()), mesh.tets,
                 q, noFields, {}, {}, grid, src) != BaseFailure::None)
      throw std::logic_error("hostile: the base cannot be coded");
    putChunk(
        body, format::kChunkBase,
        sections({uint32_t(q.size()), uint32_t(mesh.tets.size())}, conn.finish(), geom.finish()));
    mesh.rebuildIncidence(uint32_t(q.size()));
  }

  // One LOD with a single split of v along `walk` (global vertices), the new vertex at `at`.
  void split(uint32_t v, const std::vector<uint32_t>& walkGlobal, bool open, const Q& at) {
    Link link;
    if (!buildLink(mesh, v, link)) throw std::logic_error("hostile: bad link");
    Walk walk;
    walk.reset(link.size(), open);
    for (uint32_t g : walkGlobal) {
      const auto it = std::lower_bound(link.verts.begin(), link.verts.end(), g);
      walk.push(uint32_t(it - link.verts.begin()));
    }
    const uint32_t v0 = mesh.vertexCount();
    const size_t edges = open ? walk.verts.size() - 1 : walk.verts.size();
    OneSplit src{v, &walk, at};
    LodTarget t;
    t.mesh = &mesh;
    t.q = &q;
    std::vector<std::vector<uint16_t>> noFields;
    t.fields = &noFields;
    t.gridMax[0] = t.gridMax[1] = t.gridMax[2] = 65535;
    t.step = lods + 1;
    EncodingCoder conn, geom, fld;
    Walk coded;
    lod_detail::Scratch scratch;
    costs.fields.clear();
    const LodOutcome o = codeLod(conn, geom, fld, models, t, costs, link, coded, scratch, src, 1,
                                 mesh.tets.size() + edges);
    if (o.failure != LodFailure::None) throw std::logic_error("hostile: the split cannot be coded");
    std::vector<uint8_t> connBytes = conn.finish();
    // Padded to the decoder's minimums: a byte per kMarksPerByte vertices visited, and a payload
    // byte per kMaxNewTetsPerChunkByte new tets (a long ring walk codes in very few bytes).
    size_t minimum = (v0 + format::kMarksPerByte - 1) / format::kMarksPerByte;
    const size_t tetBytes =
        (edges + format::kMaxNewTetsPerChunkByte - 1) / format::kMaxNewTetsPerChunkByte;
    if (tetBytes > format::kLodFixedBytes + 1) minimum = std::max(minimum, tetBytes - 24);
    if (connBytes.size() < minimum) connBytes.resize(minimum, 0);
    putChunk(
        body, format::kChunkLod,
        sections({1, mesh.vertexCount(), uint32_t(mesh.tets.size())}, connBytes, geom.finish()));
    ++lods;
  }

  std::string finish() const {
    std::string out(reinterpret_cast<const char*>(format::kMagic), 4);
    putU16(out, 2);  // the version 2 layout: u32 counts, a section each
    putU16(out, plainBase ? format::kFlagPaperCodes : 0);
    putU32(out, uint32_t(format::kFixedHeaderBytesV2));
    putU64(out, format::kFixedHeaderBytesV2 + body.size());
    putU32(out, mesh.vertexCount());
    putU32(out, uint32_t(mesh.tets.size()));
    putU32(out, lods);
    putU8(out, kBits);
    putU8(out, 0);
    putU16(out, 0);
    for (int k = 0; k < 3; ++k) putF64(out, 0.0);
    for (int k = 0; k < 3; ++k) putF64(out, 65535.0);
    setHeaderCheck(out);
    return out + body;
  }
};

Tet positive(Tet t, const std::vector<Q>& q) {
  if (orient3dExact(q[t[0]], q[t[1]], q[t[2]], q[t[3]]) < 0) std::swap(t[0], t[1]);
  return t;
}

// Bipyramid: vertex 0 the top apex, 1 the bottom one, 2.. the ring.
void bipyramidBase(Builder& b, uint32_t ring) {
  std::vector<Q> q = {{32768, 32768, 2000}, {32768, 32768, 0}};
  for (uint32_t i = 0; i < ring; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / ring;
    q.push_back({uint32_t(std::lround(32768 + 30000 * std::cos(a))),
                 uint32_t(std::lround(32768 + 30000 * std::sin(a))), 1000});
  }
  std::vector<Tet> tets;
  for (uint32_t i = 0; i < ring; ++i)
    tets.push_back(positive({0, 1, 2 + i, 2 + (i + 1) % ring}, q));
  b.base(q, tets);
}

// The ring's walk for splitting `apex`, directed so that the link's triangles are on its right
// (the new vertex then takes none of them and caps the ring from outside).
std::vector<uint32_t> ringWalk(const Builder& b, uint32_t apex, uint32_t ring) {
  std::vector<uint32_t> w;
  for (uint32_t i = 0; i < ring; ++i) w.push_back(2 + i);
  Link link;
  buildLink(b.mesh, apex, link);
  auto local = [&](uint32_t g) {
    return uint32_t(std::lower_bound(link.verts.begin(), link.verts.end(), g) - link.verts.begin());
  };
  if (link.triangleWith(local(w[0]), local(w[1])) != kNone) std::reverse(w.begin(), w.end());
  return w;
}

std::string bipyramidWith(uint32_t ring, uint32_t splits, int32_t step) {
  Builder b;
  bipyramidBase(b, ring);
  uint32_t apex = 0;
  for (uint32_t s = 0; s < splits; ++s) {
    Q at = b.q[apex];
    at[2] = uint32_t(int32_t(at[2]) + step);
    b.split(apex, ringWalk(b, apex, ring), true, at);
    apex = b.mesh.vertexCount() - 1;
  }
  return b.finish();
}

void setU32(std::string& s, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) s[at + i] = char((v >> (8 * i)) & 0xFF);
}
void setU64(std::string& s, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) s[at + i] = char((v >> (8 * i)) & 0xFF);
}
uint32_t getU32(const std::string& s, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= uint32_t(uint8_t(s[at + i])) << (8 * i);
  return v;
}

// The first LOD chunk's length set to `len` and its connectivity length to what makes the
// sections add up to it, with the declared stream length 2^64 - 1: on a 32-bit size_t,
// prefix + len wraps for len >= 2^32 - 5, and a decoder that adds instead of subtracting decodes
// the chunk from the few bytes it has.
std::string wrappedLength(uint32_t len) {
  std::string s = bipyramidWith(6, 2, 1000);
  setU64(s, 12, ~uint64_t(0));
  setHeaderCheck(s);
  const size_t base = format::kFixedHeaderBytesV2;
  const size_t lod = base + format::kChunkPrefixBytes + getU32(s, base);
  const uint32_t geom = getU32(s, lod + format::kChunkPrefixBytes + 16);
  setU32(s, lod, len);
  setU32(s, lod + format::kChunkPrefixBytes + 12, len - uint32_t(format::kLodFixedBytes) - geom);
  return s;
}

// Bases only the plain (paper-mode) layout can state: repeated or inverted tets.
std::string tetraBase(const std::vector<Q>& q, const std::vector<Tet>& tets) {
  Builder b;
  b.plainBase = true;
  b.base(q, tets);
  return b.finish();
}

// A LOD chunk that declares far more new tets than its bytes can code.
std::string tooManyTetsPerByte() {
  std::string s = bipyramidWith(6, 1, 1000);
  const size_t base = format::kFixedHeaderBytesV2;
  const size_t lod = base + format::kChunkPrefixBytes + getU32(s, base);
  const uint32_t payload = getU32(s, lod);
  const uint32_t t0 = 6, tets = t0 + payload * 40;
  setU32(s, lod + format::kChunkPrefixBytes + 8, tets);
  setU32(s, 24, tets);  // the header's final count, so that only the chunk's rule is broken
  setHeaderCheck(s);
  return s;
}

}  // namespace

std::string bipyramidStream(uint32_t ring, uint32_t splits) {
  return bipyramidWith(ring, splits, 1000);
}

std::vector<NamedStream> allHostileStreams() {
  const std::vector<Q> tetra = {
      {0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {0, 0, 1000}, {900, 900, 900}};
  const Tet t{0, 1, 2, 3};
  std::vector<NamedStream> out;
  out.push_back({"bipyramid_valid", bipyramidStream(6, 3)});
  out.push_back({"bipyramid_long_walks", bipyramidStream(3000, 12)});
  out.push_back({"wrap_ffffffff", wrappedLength(0xFFFFFFFFu)});
  out.push_back({"wrap_fffffffb", wrappedLength(0xFFFFFFFBu)});
  out.push_back({"wrap_fffffffd", wrappedLength(0xFFFFFFFDu)});
  out.push_back({"base_identical_tets", tetraBase(tetra, {t, t, t})});
  out.push_back(
      {"base_inverted_tet", tetraBase({tetra[0], tetra[1], tetra[2], tetra[3]}, {{1, 0, 2, 3}})});
  out.push_back({"base_flat_tet", tetraBase({{0, 0, 0}, {1000, 0, 0}, {0, 1000, 0}, {500, 500, 0}},
                                            {{0, 1, 2, 3}})});
  // Two positive tets on the same side of the face (0, 1, 2): they overlap.
  out.push_back({"base_same_side", tetraBase(tetra, {t, {0, 1, 2, 4}})});
  out.push_back({"split_inverts", bipyramidWith(6, 1, -1500)});
  out.push_back({"lod_too_many_tets", tooManyTetsPerByte()});
  return out;
}

}  // namespace tetspray::hostile
