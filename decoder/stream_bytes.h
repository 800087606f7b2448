// Little-endian reads of the stream's fixed-size fields (docs/FORMAT.md §1).
#pragma once

#include <cstdint>
#include <cstring>

namespace tetspray {

inline uint16_t le16(const uint8_t* p) {
  return uint16_t(p[0] | (p[1] << 8));
}
inline uint32_t le32(const uint8_t* p) {
  return uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24);
}
inline uint64_t le64(const uint8_t* p) {
  return uint64_t(le32(p)) | (uint64_t(le32(p + 4)) << 32);
}
inline double leDouble(const uint8_t* p) {
  uint64_t u = le64(p);
  double d;
  std::memcpy(&d, &u, 8);
  return d;
}
inline float leFloat(const uint8_t* p) {
  uint32_t u = le32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
// An unsigned LEB128 varint (7 bits a byte, least significant first, the top bit set on every
// byte but the last) of a value < 2^32 at p[pos], at most 5 bytes and minimal: a last byte of 0
// after others is refused, so that every value has one encoding. Advances pos; false (pos
// unchanged) if it runs past `size`, is longer than 5 bytes, is not minimal or exceeds 2^32 - 1.
inline bool readVarint(const uint8_t* p, size_t size, size_t& pos, uint32_t& out) {
  uint64_t v = 0;
  for (size_t i = 0; i < 5; ++i) {
    if (pos + i >= size) return false;
    const uint8_t b = p[pos + i];
    v |= uint64_t(b & 0x7F) << (7 * i);
    if (!(b & 0x80)) {
      if ((b == 0 && i > 0) || v > 0xFFFFFFFFu) return false;
      pos += i + 1;
      out = uint32_t(v);
      return true;
    }
  }
  return false;
}

// The same for a value < 2^64 (version 5's header: the stream length), at most 10 bytes.
inline bool readVarint64(const uint8_t* p, size_t size, size_t& pos, uint64_t& out) {
  uint64_t v = 0;
  for (size_t i = 0; i < 10; ++i) {
    if (pos + i >= size) return false;
    const uint8_t b = p[pos + i];
    if (i == 9 && b > 1) return false;  // beyond 2^64 - 1
    v |= uint64_t(b & 0x7F) << (7 * i);
    if (!(b & 0x80)) {
      if (b == 0 && i > 0) return false;
      pos += i + 1;
      out = v;
      return true;
    }
  }
  return false;
}

// A chunk's prefix at p (docs/FORMAT.md §4): its payload length and the prefix's own bytes
// (versions 2 to 5: [u32 length][u8 type]; version 6: a varint). False if `size` bytes do not hold
// it or it is malformed. For tools that walk a stream written by the encoder; the decoder judges
// hostile prefixes byte by byte (Decoder::readChunkPrefix).
inline bool chunkPrefix(const uint8_t* p, size_t size, uint16_t version, uint32_t& length,
                        size_t& prefix) {
  if (version < 6) {
    if (size < 5) return false;
    length = le32(p);
    prefix = 5;
    return true;
  }
  size_t pos = 0;
  if (!readVarint(p, size, pos, length)) return false;
  prefix = pos;
  return true;
}

// Where the header or the chunk that starts at `offset` of a stream ends, from its framing (the
// header length at byte 8, then each chunk's prefix, chunkPrefix()): where a client that shows
// every level stops its appends. The end of the data where the framing is not all there yet or is
// nonsense, since the decoder judges the bytes, not this. For tools that walk a stream written by
// the encoder (lod_hashes, tetspray info, bench_codec).
inline size_t pieceEnd(const uint8_t* s, size_t size, size_t offset) {
  uint64_t end = size;
  uint32_t length = 0;
  size_t prefix = 0;
  if (offset == 0) {
    if (size >= 12) end = le32(s + 8);
  } else if (size >= 6 && offset < size &&
             chunkPrefix(s + offset, size - offset, le16(s + 4), length, prefix)) {
    end = offset + prefix + uint64_t(length);
  }
  if (end <= offset || end > size) end = size;
  return static_cast<size_t>(end);
}

inline uint64_t bytesForBits(uint64_t bits) {
  return (bits + 7) / 8;
}

}  // namespace tetspray
