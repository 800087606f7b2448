// Helpers shared by the codec suites (test_codec_roundtrip, test_decoder_stream, test_golden,
// test_cli_codec): stream framing, per-level snapshots of a decoder, tets compared up to their
// orientation-preserving rotations, quantization as the encoder does it, FNV-1a hashes and a
// small JSON reader for the CLI's output. Header-only, so that each suite stays one executable.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/format.h"
#include "decoder/stream_bytes.h"
#include "decoder/mesh.h"
#include "encoder/io/mesh_io.h"
#include "encoder/quantize.h"

namespace tetspray::test {

// The suites also run in a Debug build under AddressSanitizer and UndefinedBehaviorSanitizer,
// about ten times slower; the largest inputs are trimmed there.
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

inline const uint8_t* bytesOf(const std::string& s) {
  return reinterpret_cast<const uint8_t*>(s.data());
}

inline uint32_t getU32(const std::string& s, size_t off) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | uint8_t(s[off + i]);
  return v;
}
inline void putU32At(std::string& s, size_t off, uint32_t v) {
  for (int i = 0; i < 4; ++i) s[off + i] = char((v >> (8 * i)) & 0xFF);
}
inline void putU16At(std::string& s, size_t off, uint16_t v) {
  s[off] = char(v & 0xFF);
  s[off + 1] = char(v >> 8);
}
inline void putU64At(std::string& s, size_t off, uint64_t v) {
  for (int i = 0; i < 8; ++i) s[off + i] = char((v >> (8 * i)) & 0xFF);
}

// Recomputes the header check (bytes 34..35, version 5: 12..13) after a test changed other header
// bytes on purpose, so that the change reaches the check it is aimed at.
inline void resealHeader(std::string& s) {
  const uint32_t h = uint32_t(uint8_t(s[8])) | uint32_t(uint8_t(s[9])) << 8 |
                     uint32_t(uint8_t(s[10])) << 16 | uint32_t(uint8_t(s[11])) << 24;
  const uint16_t version = uint16_t(uint8_t(s[4]) | uint8_t(s[5]) << 8);
  const size_t at = format::headerCheckAt(version);
  const uint16_t c = format::headerCheck(reinterpret_cast<const uint8_t*>(s.data()), h, at);
  s[at] = char(c & 0xFF);
  s[at + 1] = char(c >> 8);
}

// The header's counts, in any version's layout: versions 2 to 4 at fixed offsets (stream length
// u64 at 12, vertices, tets, LODs u32 at 20, 24, 28), version 5 as varints from byte 14.
enum class HeaderField { StreamBytes, Vertices, Tets, Lods };

struct CompactHeader {  // version 5: the varints and what surrounds them
  uint64_t values[4] = {0, 0, 0, 0};
  size_t end = 0;  // where the coordinate bits follow the varints
};
inline CompactHeader readCompactHeader(const std::string& s) {
  CompactHeader c;
  const auto* p = reinterpret_cast<const uint8_t*>(s.data());
  size_t pos = format::kCompactHeaderVarintsAt;
  readVarint64(p, s.size(), pos, c.values[0]);
  for (int i = 1; i < 4; ++i) {
    uint32_t v = 0;
    readVarint(p, s.size(), pos, v);
    c.values[i] = v;
  }
  c.end = pos;
  return c;
}
inline bool compactHeader(const std::string& s) {
  return (uint8_t(s[4]) | uint8_t(s[5]) << 8) >= 5;
}

// Sets one header count to v exactly, moving everything after it when a version-5 varint changes
// length (the header length follows; the stream length too, unless it is the field set). The
// header check is left as it was: resealHeader() when a test wants the change to pass it.
inline void setHeaderField(std::string& s, HeaderField f, uint64_t v) {
  if (!compactHeader(s)) {
    static const size_t at[4] = {12, 20, 24, 28};
    if (f == HeaderField::StreamBytes)
      putU64At(s, 12, v);
    else
      putU32At(s, at[int(f)], uint32_t(v));
    return;
  }
  const CompactHeader c = readCompactHeader(s);
  const uint32_t oldHeader = getU32(s, 8);
  uint64_t values[4] = {c.values[0], c.values[1], c.values[2], c.values[3]};
  values[int(f)] = v;
  for (int round = 0; round < 3; ++round) {
    std::string varints;
    for (uint64_t x = values[0]; ; x >>= 7) {
      if (x < 0x80) { varints.push_back(char(x)); break; }
      varints.push_back(char(0x80 | (x & 0x7F)));
    }
    for (int i = 1; i < 4; ++i)
      for (uint64_t x = values[i]; ; x >>= 7) {
        if (x < 0x80) { varints.push_back(char(x)); break; }
        varints.push_back(char(0x80 | (x & 0x7F)));
      }
    std::string out = s.substr(0, format::kCompactHeaderVarintsAt) + varints + s.substr(c.end);
    const int64_t delta = int64_t(out.size()) - int64_t(s.size());
    putU32At(out, 8, uint32_t(int64_t(oldHeader) + delta));
    if (f != HeaderField::StreamBytes && values[0] != uint64_t(int64_t(c.values[0]) + delta)) {
      values[0] = uint64_t(int64_t(c.values[0]) + delta);
      continue;  // the stream length's own varint may have changed length: again
    }
    s = out;
    return;
  }
}

// Sets the header's stream length to the stream's size (after a test changed it).
inline void matchStreamLength(std::string& s) {
  for (int round = 0; round < 3; ++round) setHeaderField(s, HeaderField::StreamBytes, s.size());
}

// Where the fixed part of the header ends (the field descriptions begin).
inline size_t fixedHeaderEnd(const std::string& s) {
  if (!compactHeader(s))
    return format::fixedHeaderBytes(uint16_t(uint8_t(s[4]) | uint8_t(s[5]) << 8));
  return readCompactHeader(s).end + 26;
}

// The framing of a well-formed stream: the header's length, then each chunk's offset, type and
// payload length ([u32 length][u8 type][payload]).
struct ChunkInfo {
  size_t offset = 0;                          // of the chunk's length prefix
  size_t prefix = format::kChunkPrefixBytes;  // its bytes: version 6's varint is 1 to 5
  uint8_t type = 0;                           // version 6: from the chunk's place
  uint32_t payload = 0;
  size_t end() const { return offset + prefix + payload; }
  size_t payloadOffset() const { return offset + prefix; }
};
struct Framing {
  size_t headerBytes = 0;
  std::vector<ChunkInfo> chunks;
};

// Parses the framing; throws std::runtime_error where it does not add up (the suites call it on
// streams the encoder wrote, so that would be an encoder bug).
inline Framing parseFraming(const std::string& s) {
  if (s.size() < format::kFixedHeaderBytes)
    throw std::runtime_error("stream shorter than a header");
  Framing f;
  f.headerBytes = getU32(s, 8);
  const uint16_t version = uint16_t(uint8_t(s[4]) | uint8_t(s[5]) << 8);
  const bool permutation = uint8_t(s[6]) & format::kFlagPermutation;
  size_t off = f.headerBytes;
  while (off < s.size()) {
    ChunkInfo c;
    c.offset = off;
    if (!chunkPrefix(reinterpret_cast<const uint8_t*>(s.data()) + off, s.size() - off, version,
                     c.payload, c.prefix))
      throw std::runtime_error("chunk prefix cut short at " + std::to_string(off));
    // Version 6: the type by place (the permutation, if any, comes last).
    c.type = version < 6         ? uint8_t(s[off + 4])
             : f.chunks.empty() ? format::kChunkBase
                                : format::kChunkLod;
    if (c.end() > s.size())
      throw std::runtime_error("chunk at " + std::to_string(off) + " cut short");
    f.chunks.push_back(c);
    off = c.end();
  }
  if (version >= 6 && permutation && f.chunks.size() > 1)
    f.chunks.back().type = format::kChunkPermutation;
  return f;
}

// Number of complete levels (BASE and LOD chunks) in the first `bytes` bytes of a stream.
inline uint32_t levelsWithin(const Framing& f, size_t bytes) {
  uint32_t n = 0;
  for (const ChunkInfo& c : f.chunks)
    if (c.end() <= bytes && (c.type == format::kChunkBase || c.type == format::kChunkLod)) ++n;
  return n;
}

// What a decoder shows at its current level: connectivity, quantized positions, field values.
struct Snapshot {
  uint32_t levels = 0;
  std::vector<Tet> tets;
  std::vector<std::array<uint32_t, 3>> q;
  std::vector<std::vector<float>> fields;
  std::vector<std::vector<int32_t>> regions;   // per region set: one label per tet
  std::vector<std::vector<float>> cellFields;  // per cell field: components per tet
  bool operator==(const Snapshot& o) const {
    return levels == o.levels && tets == o.tets && q == o.q && fields == o.fields &&
           regions == o.regions && cellFields == o.cellFields;
  }
  bool operator!=(const Snapshot& o) const { return !(*this == o); }
};

inline Snapshot snapshot(Decoder& d) {
  Snapshot s;
  s.levels = d.levelCount();
  s.tets = d.tets();
  s.q = d.quantizedPositions();
  if (d.hasHeader())
    for (size_t i = 0; i < d.header().fields.size(); ++i) s.fields.push_back(d.fieldValues(i));
  if (d.hasHeader()) {
    for (size_t i = 0; i < d.header().regionSets.size(); ++i)
      s.regions.push_back(d.regionLabels(i));
    for (size_t i = 0; i < d.header().cellFields.size(); ++i)
      s.cellFields.push_back(d.cellFieldValues(i));
  }
  return s;
}

// Describes the first difference between two snapshots, for assertion messages.
inline std::string firstDifference(const Snapshot& a, const Snapshot& b) {
  if (a.levels != b.levels)
    return "levels " + std::to_string(a.levels) + " vs " + std::to_string(b.levels);
  if (a.q.size() != b.q.size())
    return "vertices " + std::to_string(a.q.size()) + " vs " + std::to_string(b.q.size());
  if (a.tets.size() != b.tets.size())
    return "tets " + std::to_string(a.tets.size()) + " vs " + std::to_string(b.tets.size());
  for (size_t i = 0; i < a.tets.size(); ++i)
    if (a.tets[i] != b.tets[i]) return "tet " + std::to_string(i) + " differs";
  for (size_t i = 0; i < a.q.size(); ++i)
    if (a.q[i] != b.q[i]) return "position of vertex " + std::to_string(i) + " differs";
  if (a.fields != b.fields) return "field values differ";
  if (a.regions != b.regions) return "region labels differ";
  if (a.cellFields != b.cellFields) return "cell field values differ";
  return "equal";
}

inline DecodeStatus appendAll(Decoder& d, const std::string& s) {
  return d.append(bytesOf(s), s.size());
}

// Decodes `s` chunk by chunk (at the framing of a well-formed stream) and snapshots every level:
// result[k] is level k. `final` receives the last status.
inline std::vector<Snapshot> levelSnapshots(const std::string& s, DecodeStatus* final = nullptr,
                                            std::vector<uint32_t>* permutation = nullptr) {
  const Framing f = parseFraming(s);
  Decoder d;
  std::vector<Snapshot> out;
  DecodeStatus st = d.append(bytesOf(s), f.headerBytes);
  for (const ChunkInfo& c : f.chunks) {
    if (st == DecodeStatus::Error) break;
    const uint32_t before = d.levelCount();
    st = d.append(bytesOf(s) + c.offset, c.end() - c.offset);
    if (d.levelCount() != before) out.push_back(snapshot(d));
  }
  if (final) *final = st;
  if (permutation) *permutation = d.permutation();
  return out;
}

// ---- Tets up to orientation-preserving relabelling -------------------------------------------

// The representative of t's class under the 12 even permutations: the smallest vertex first
// (moved there by a double transposition), then the other three rotated so the smallest of them
// comes second. Two tets are the same oriented tet iff their representatives are equal.
// Works for any ordered corner type: vertex numbers, or quantized positions where numberings
// differ.
template <typename T>
std::array<T, 4> canonicalOriented(std::array<T, 4> t) {
  const size_t m = size_t(std::min_element(t.begin(), t.end()) - t.begin());
  switch (m) {
    case 1:
      t = {t[1], t[0], t[3], t[2]};
      break;
    case 2:
      t = {t[2], t[3], t[0], t[1]};
      break;
    case 3:
      t = {t[3], t[2], t[1], t[0]};
      break;
    default:
      break;
  }
  while (t[2] < t[1] || t[3] < t[1]) t = {t[0], t[2], t[3], t[1]};
  return t;
}

inline std::vector<Tet> canonicalTets(const std::vector<Tet>& tets) {
  std::vector<Tet> out;
  out.reserve(tets.size());
  for (const Tet& t : tets) out.push_back(canonicalOriented(t));
  std::sort(out.begin(), out.end());
  return out;
}

inline std::vector<Tet> mapTets(const std::vector<Tet>& tets, const std::vector<uint32_t>& map) {
  std::vector<Tet> out;
  out.reserve(tets.size());
  for (const Tet& t : tets) out.push_back({map[t[0]], map[t[1]], map[t[2]], map[t[3]]});
  return out;
}

// ---- Quantization as the encoder does it ------------------------------------------------------

inline void boundingBox(const TetMesh& m, double lo[3], double hi[3]) {
  for (int k = 0; k < 3; ++k) {
    lo[k] = INFINITY;
    hi[k] = -INFINITY;
  }
  for (const Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
}

// The input's positions rounded to the nearest point of the grid with corners lo, hi.
inline std::vector<std::array<uint32_t, 3>> roundToGrid(const TetMesh& m, unsigned bits,
                                                        const double lo[3], const double hi[3]) {
  const double steps = double((uint64_t(1) << bits) - 1);
  std::vector<std::array<uint32_t, 3>> q(m.vertexCount());
  for (size_t v = 0; v < m.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k)
      q[v][k] = hi[k] > lo[k]
                    ? uint32_t(std::llround((m.positions[v][k] - lo[k]) / (hi[k] - lo[k]) * steps))
                    : 0;
  return q;
}
// The same on the grid spanning the input's bounding box.
inline std::vector<std::array<uint32_t, 3>> roundToGrid(const TetMesh& m, unsigned bits) {
  double lo[3], hi[3];
  boundingBox(m, lo, hi);
  return roundToGrid(m, bits, lo, hi);
}

// The grid positions the encoder gives the input: the nearest grid point, except for the vertices
// of slivers that rounding would flatten (encoder/quantize.h; tests/test_quantize.cpp checks it
// against roundToGrid).
inline std::vector<std::array<uint32_t, 3>> quantize(const TetMesh& m, unsigned bits) {
  const Quantization qz = quantizePositions(m, bits);
  std::vector<std::array<uint32_t, 3>> q(qz.q.size());
  for (size_t v = 0; v < q.size(); ++v)
    for (int k = 0; k < 3; ++k) q[v][k] = uint32_t(qz.q[v][k]);
  return q;
}

// Half a step of the grid with corners lo, hi per axis, plus room for the rounding of the
// dequantization itself.
inline std::array<double, 3> halfStep(const double lo[3], const double hi[3], unsigned bits) {
  std::array<double, 3> h{};
  for (int k = 0; k < 3; ++k) {
    const double range = hi[k] - lo[k];
    h[k] = range / double((uint64_t(1) << bits) - 1) / 2 +
           1e-12 * (range + std::fabs(lo[k]) + std::fabs(hi[k]));
  }
  return h;
}
// The same on the grid spanning the input's bounding box.
inline std::array<double, 3> halfStep(const TetMesh& m, unsigned bits) {
  double lo[3], hi[3];
  boundingBox(m, lo, hi);
  return halfStep(lo, hi, bits);
}

// ---- Hashes and files -------------------------------------------------------------------------

struct Fnv1a64 {
  uint64_t h = 0xcbf29ce484222325ull;
  void byte(uint8_t b) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) byte(uint8_t(v >> (8 * i)));
  }
  void f32(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(u);
  }
};

// Hash of the decoder's connectivity and quantized positions: every tet's four u32 in decoded
// order, then every vertex's three quantized coordinates, little-endian, FNV-1a 64.
inline uint64_t meshHash(const std::vector<Tet>& tets,
                         const std::vector<std::array<uint32_t, 3>>& q) {
  Fnv1a64 f;
  for (const Tet& t : tets)
    for (uint32_t v : t) f.u32(v);
  for (const auto& p : q)
    for (uint32_t c : p) f.u32(c);
  return f.h;
}

// Hash of per-tet data: every region set's labels (u32 of the int32, little-endian), then every
// cell field's values (IEEE bits of each float), in header order, tet-major, FNV-1a 64.
inline uint64_t cellHash(const std::vector<std::vector<int32_t>>& regions,
                         const std::vector<std::vector<float>>& cellFields) {
  Fnv1a64 f;
  for (const auto& r : regions)
    for (int32_t x : r) f.u32(uint32_t(x));
  for (const auto& c : cellFields)
    for (float x : c) f.f32(x);
  return f.h;
}

inline std::string hex64(uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// The largest distance between an input vertex and its place on the encoder's grid.
inline double quantizationError(const TetMesh& m, unsigned bits) {
  const Quantization qz = quantizePositions(m, bits);
  double worst = 0;
  for (size_t v = 0; v < m.vertexCount(); ++v) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const double x = format::dequantize(uint32_t(qz.q[v][k]), qz.lo[k], qz.hi[k], bits);
      d2 += (x - m.positions[v][k]) * (x - m.positions[v][k]);
    }
    worst = std::max(worst, std::sqrt(d2));
  }
  return worst;
}

inline TetMesh readMeshOrFail(const std::string& path) {
  try {
    return io::readMesh(path).mesh;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "cannot read " << path << ": " << e.what();
    return {};
  }
}

// Boundary edges (a < b) that are not in exactly two boundary triangles.
inline size_t nonManifoldBoundaryEdges(const std::vector<Tri>& tris) {
  std::map<std::pair<uint32_t, uint32_t>, int> count;
  for (const Tri& t : tris)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      ++count[{a, b}];
    }
  size_t bad = 0;
  for (const auto& [e, n] : count) bad += n != 2;
  return bad;
}

inline std::string firstFinding(const ValidationReport& r) {
  return r.findings.empty() ? "" : r.findings[0].message;
}

// ---- A small JSON reader for the CLI's output -------------------------------------------------

struct Json {
  enum Kind { Null, Bool, Number, String, Array, Object } kind = Null;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> members;

  bool has(const std::string& key) const {
    for (const auto& m : members)
      if (m.first == key) return true;
    return false;
  }
  const Json& operator[](const std::string& key) const {
    for (const auto& m : members)
      if (m.first == key) return m.second;
    throw std::runtime_error("JSON: no key '" + key + "'");
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& text) : s_(text) {}
  Json parse() {
    Json v = value();
    space();
    if (i_ != s_.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("JSON: " + what + " at character " + std::to_string(i_));
  }
  void space() {
    while (i_ < s_.size() && std::strchr(" \t\r\n", s_[i_])) ++i_;
  }
  bool eat(char c) {
    space();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  std::string string() {
    if (!eat('"')) fail("expected a string");
    std::string out;
    while (i_ < s_.size() && s_[i_] != '"') {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) fail("bad escape");
        const char e = s_[i_++];
        switch (e) {
          case 'n':
            out += '\n';
            break;
          case 't':
            out += '\t';
            break;
          case 'r':
            out += '\r';
            break;
          case 'b':
            out += '\b';
            break;
          case 'f':
            out += '\f';
            break;
          case 'u':
            if (i_ + 4 > s_.size()) fail("bad \\u escape");
            out += char(std::stoi(s_.substr(i_, 4), nullptr, 16) & 0x7F);
            i_ += 4;
            break;
          default:
            out += e;
        }
      } else {
        out += c;
      }
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  Json value() {
    space();
    if (i_ >= s_.size()) fail("unexpected end");
    Json v;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      v.kind = Json::Object;
      if (eat('}')) return v;
      do {
        std::string k = string();
        if (!eat(':')) fail("expected ':'");
        v.members.push_back({k, value()});
      } while (eat(','));
      if (!eat('}')) fail("expected '}'");
    } else if (c == '[') {
      ++i_;
      v.kind = Json::Array;
      if (eat(']')) return v;
      do v.items.push_back(value());
      while (eat(','));
      if (!eat(']')) fail("expected ']'");
    } else if (c == '"') {
      v.kind = Json::String;
      v.str = string();
    } else if (s_.compare(i_, 4, "true") == 0 || s_.compare(i_, 5, "false") == 0) {
      v.kind = Json::Bool;
      v.b = c == 't';
      i_ += v.b ? 4 : 5;
    } else if (s_.compare(i_, 4, "null") == 0) {
      i_ += 4;
    } else {
      size_t used = 0;
      try {
        v.num = std::stod(s_.substr(i_), &used);
      } catch (const std::exception&) {
        fail("expected a value");
      }
      v.kind = Json::Number;
      i_ += used;
    }
    return v;
  }

  const std::string& s_;
  size_t i_ = 0;
};

inline Json parseJson(const std::string& text) {
  return JsonParser(text).parse();
}

}  // namespace tetspray::test
