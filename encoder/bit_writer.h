// Bit packing that mirrors decoder/bit_reader.h: least-significant bit first within each byte.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "decoder/bit_reader.h"

namespace tetspray {

class BitWriter {
 public:
  void bit(uint32_t b) {
    if ((count_ & 7) == 0) bytes_.push_back(0);
    if (b) bytes_.back() |= uint8_t(1u << (count_ & 7));
    ++count_;
  }
  // The low n bits of v, n in [0, 32].
  void bits(uint32_t v, unsigned n) {
    for (unsigned i = 0; i < n; ++i) bit((v >> i) & 1u);
  }
  // Mirrors readTruncated(): value in [0, n).
  void truncated(uint32_t value, uint32_t n) {
    if (n <= 1) return;
    const unsigned k = bitsFor(n);
    const uint32_t u = (uint32_t(1) << k) - n;
    if (value < u) {
      bits(value, k - 1);
    } else {
      const uint32_t w = value + u;
      bits(w >> 1, k - 1);
      bit(w & 1u);
    }
  }
  uint64_t bitCount() const { return count_; }
  const std::vector<uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<uint8_t> bytes_;
  uint64_t count_ = 0;
};

// Little-endian byte output for headers and chunk framing.
inline void putU8(std::string& s, uint8_t v) {
  s.push_back(char(v));
}
inline void putU16(std::string& s, uint16_t v) {
  for (int i = 0; i < 2; ++i) s.push_back(char((v >> (8 * i)) & 0xFF));
}
inline void putU32(std::string& s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(char((v >> (8 * i)) & 0xFF));
}
inline void putU64(std::string& s, uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(char((v >> (8 * i)) & 0xFF));
}
void putF32(std::string& s, float v);
void putF64(std::string& s, double v);
// An unsigned LEB128 varint, minimal (decoder/stream_bytes.h readVarint is the other direction).
inline void putVarint(std::string& s, uint32_t v) {
  for (; v >= 0x80; v >>= 7) s.push_back(char(0x80 | (v & 0x7F)));
  s.push_back(char(v));
}
inline void putVarint64(std::string& s, uint64_t v) {
  for (; v >= 0x80; v >>= 7) s.push_back(char(0x80 | (v & 0x7F)));
  s.push_back(char(v));
}
inline size_t varint64Bytes(uint64_t v) {
  size_t n = 1;
  for (; v >= 0x80; v >>= 7) ++n;
  return n;
}
inline size_t varintBytes(uint32_t v) {
  size_t n = 1;
  for (; v >= 0x80; v >>= 7) ++n;
  return n;
}
inline void putBytes(std::string& s, const std::vector<uint8_t>& b) {
  s.append(b.begin(), b.end());
}

}  // namespace tetspray
