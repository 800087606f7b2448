// The encoding side of the symbol coder interface (decoder/symbol_coder.h): the same models,
// called with the values to write.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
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
  // The bytes the decoder has read after the symbols coded so far: none before the first.
  uint64_t decoderBytes() const { return used_ ? re_.decoderBytes() : 0; }

  CostMeter cost;

 private:
  RangeEncoder re_;
  bool used_ = false;
  std::vector<uint8_t> empty_;
};

// Version 6 (docs/FORMAT.md §12.8): one coder runs through the sections of all LOD chunks, and
// each section holds the bytes that the decoder reads while it decodes that chunk's symbols, so
// that only the last is flushed. Those bytes may leave the encoder only later (a carry can still
// change them), so the sections are cut once the coder is finished.
class CarriedSections {
 public:
  EncodingCoder& coder() { return coder_; }
  // Ends the current chunk's section.
  void cut() { ends_.push_back(coder_.decoderBytes()); }
  // The sections, one per cut(); the last holds the flush.
  std::vector<std::vector<uint8_t>> finish() {
    const std::vector<uint8_t>& bytes = coder_.finish();
    std::vector<std::vector<uint8_t>> out;
    uint64_t from = 0;
    for (size_t k = 0; k < ends_.size(); ++k) {
      // The decoder reads all of the flush (decoder/range_decoder.h): the last cut is the end.
      const uint64_t to = ends_[k];
      if (to < from || to > bytes.size() || (k + 1 == ends_.size() && to != bytes.size()))
        throw std::logic_error("tetspray encoder: a carried section ends outside the coder's bytes");
      out.emplace_back(bytes.begin() + std::ptrdiff_t(from), bytes.begin() + std::ptrdiff_t(to));
      from = to;
    }
    return out;
  }

 private:
  EncodingCoder coder_;
  std::vector<uint64_t> ends_;
};

}  // namespace tetspray
