// Binary range encoder: the other direction of decoder/range_decoder.h, with the same model
// (decoder/bit_model.h). LZMA's carry handling: `low` keeps 32 bits plus a carry, and a run of
// 0xFF bytes waits in `cache`/`pending` until a carry can no longer reach it.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/bit_model.h"

namespace tetspray {

class RangeEncoder {
 public:
  void bit(BitModel& m, uint32_t b) {
    const uint32_t bound = (range_ >> kProbBits) * m.p;
    if (!b) {
      range_ = bound;
    } else {
      low_ += bound;
      range_ -= bound;
    }
    m.update(b);
    normalize();
  }

  // The low n bits of v, most significant first, each at probability 1/2.
  void direct(uint32_t v, unsigned n) {
    for (unsigned i = n; i-- > 0;) {
      range_ >>= 1;
      if ((v >> i) & 1u) low_ += range_;
      normalize();
    }
  }

  // The bytes a decoder has read once it has decoded every bit coded so far: the 4 that fill its
  // code register, then one per normalisation shift (decoder/range_decoder.h). After finish(),
  // exactly the bytes written.
  uint64_t decoderBytes() const { return 4 + shifts_; }

  // Flushes the coder; the section is complete. Call once.
  const std::vector<uint8_t>& finish() {
    for (int i = 0; i < 5; ++i) shiftLow();
    return bytes_;
  }

 private:
  static constexpr uint32_t kTop = 1u << 24;

  void normalize() {
    while (range_ < kTop) {
      range_ <<= 8;
      ++shifts_;
      shiftLow();
    }
  }
  // Moves the top byte of low out, once no carry can change it.
  void shiftLow() {
    if (uint32_t(low_) < 0xFF000000u || (low_ >> 32) != 0) {
      const uint8_t carry = uint8_t(low_ >> 32);
      uint8_t out = cache_;
      do {
        emit(uint8_t(out + carry));
        out = 0xFF;
      } while (--pending_ != 0);
      cache_ = uint8_t(low_ >> 24);
    }
    ++pending_;
    low_ = (low_ & 0x00FFFFFFu) << 8;
  }
  // The very first byte is always 0 (the code stays inside the initial interval), so it is not
  // written; the decoder starts one byte later.
  void emit(uint8_t b) {
    if (first_)
      first_ = false;
    else
      bytes_.push_back(b);
  }

  uint64_t low_ = 0;
  uint32_t range_ = 0xFFFFFFFFu;
  uint8_t cache_ = 0;
  uint64_t pending_ = 1;
  uint64_t shifts_ = 0;
  bool first_ = true;
  std::vector<uint8_t> bytes_;
};

}  // namespace tetspray
