// Binary range decoder (LZMA's, after G. N. N. Martin 1979): decodes bits under adaptive
// probabilities (decoder/bit_model.h) or equiprobable "direct" bits from one byte section.
// encoder/range_encoder.h is the other direction; docs/FORMAT.md describes the arithmetic.
//
// Integers only (32-bit range and code), so every platform decodes the same bits. The encoder
// never needs more bytes than it wrote, so a decoder that runs past the section's end is reading
// a corrupt or truncated section: it gets zero bytes and ok() turns false (callers check it once
// per unit of work), and nothing is ever read outside [data, data + size).
#pragma once

#include <cstddef>
#include <cstdint>

#include "decoder/bit_model.h"

namespace tetspray {

class RangeDecoder {
 public:
  RangeDecoder() = default;
  // The encoder's first 4 bytes fill the code register.
  RangeDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
    for (int i = 0; i < 4; ++i) code_ = (code_ << 8) | next();
  }

  // Version 6 (docs/FORMAT.md §12.8): the next section of a coder that runs on across chunks,
  // with the range and code registers it had at the end of the last; the bytes now come from
  // [data, data + size).
  void resume(uint32_t range, uint32_t code, const uint8_t* data, size_t size) {
    range_ = range;
    code_ = code;
    data_ = data;
    size_ = size;
    pos_ = 0;
    overrun_ = false;
  }
  void registers(uint32_t& range, uint32_t& code) const {
    range = range_;
    code = code_;
  }

  bool ok() const { return !overrun_; }
  // Bytes read so far (the section is exactly used up once every symbol is decoded).
  size_t consumed() const { return pos_; }

  uint32_t bit(BitModel& m) {
    const uint32_t bound = (range_ >> kProbBits) * m.p;
    uint32_t b;
    if (code_ < bound) {
      range_ = bound;
      b = 0;
    } else {
      code_ -= bound;
      range_ -= bound;
      b = 1;
    }
    m.update(b);
    normalize();
    return b;
  }

  // n equiprobable bits, most significant first, n in [0, 32].
  uint32_t direct(unsigned n) {
    uint32_t v = 0;
    for (unsigned i = 0; i < n; ++i) {
      range_ >>= 1;
      uint32_t b = code_ >= range_ ? 1u : 0u;
      if (b) code_ -= range_;
      v = (v << 1) | b;
      normalize();
    }
    return v;
  }

 private:
  static constexpr uint32_t kTop = 1u << 24;

  uint32_t next() {
    if (pos_ < size_) return data_[pos_++];
    overrun_ = true;
    return 0;
  }
  void normalize() {
    while (range_ < kTop) {
      range_ <<= 8;
      code_ = (code_ << 8) | next();
    }
  }

  const uint8_t* data_ = nullptr;
  size_t size_ = 0, pos_ = 0;
  uint32_t range_ = 0xFFFFFFFFu, code_ = 0;
  bool overrun_ = false;
};

}  // namespace tetspray
