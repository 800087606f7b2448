// The encoding side of the symbol coder interface (decoder/symbol_coder.h): the same models,
// called with the values to write.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/symbol_coder.h"
#include "encoder/range_encoder.h"

namespace tetspray {

class EncodingCoder {
 public:
  uint32_t bit(BitModel& m, uint32_t b) {
    used_ = true;
    cost.add(m, b);
    re_.bit(m, b);
    return b;
  }
  uint32_t direct(uint32_t v, unsigned n) {
    used_ = used_ || n > 0;
    cost.addDirect(n);
    re_.direct(v, n);
    return n ? v & (n >= 32 ? 0xFFFFFFFFu : ((1u << n) - 1u)) : 0;
  }
  bool ok() const { return true; }
  // Flushes the coder and returns the section's bytes. Call once. A section in which nothing was
  // coded is empty (the decoder never reads it).
  const std::vector<uint8_t>& finish() { return used_ ? re_.finish() : empty_; }

  CostMeter cost;

 private:
  RangeEncoder re_;
  bool used_ = false;
  std::vector<uint8_t> empty_;
};

}  // namespace tetspray
