// The adaptive probability of one binary decision: the model shared by both directions of the
// range coder (decoder/range_decoder.h, encoder/range_encoder.h), so that encoder and decoder
// update it identically, in integers only.
//
// p is the probability that the next bit is 0, in units of 2^-kProbBits (15 bits). After each
// bit p moves 2^-shift of the way towards that bit: an exponentially decaying average over about
// 2^shift recent bits. The shift grows with the bits seen, 1 for the first, up to kMaxShift (7)
// from the 64th on (a count-based rate, as in AV1's and Daala's coders), so that a context learns
// its probability from its first few bits and then settles on a long average: on a stationary
// source that costs about 1 % over the entropy, where LZMA's fixed shift of 5 costs 3 to 10 % on
// skewed bits. The integer steps stop at p = 2^shift - 1 from either end (a step of p >> shift
// is 0 below that), so neither symbol gets an empty interval or costs more than 8 bits.
#pragma once

#include <cstdint>

namespace tetspray {

constexpr unsigned kProbBits = 15;
constexpr uint32_t kProbOne = 1u << kProbBits;
constexpr unsigned kMaxShift = 7;

namespace bit_model_detail {

// The shift after `seen` bits (seen < 256): 1 for 0 or 1 bit, then one more at every doubling,
// up to kMaxShift from 64 on. Natively a table: the comparisons sat in the decoder's innermost
// loop (the table saves 1.6 % of a decode's instructions). The WebAssembly build keeps the
// comparisons: with the table the module was 600 bytes larger gzipped, through what the lookup
// changed in inlining, and its budget is 40 KB. Both give the same shift.
#if defined(__EMSCRIPTEN__)
inline unsigned shiftAfter(unsigned seen) {
  return seen < 2    ? 1
         : seen < 4  ? 2
         : seen < 8  ? 3
         : seen < 16 ? 4
         : seen < 32 ? 5
         : seen < 64 ? 6
                     : kMaxShift;
}
#else
struct ShiftTable {
  uint8_t shift[256];
  constexpr ShiftTable() : shift() {
    for (unsigned seen = 0; seen < 256; ++seen) {
      unsigned s = 1;  // seen < 2
      while (s < kMaxShift && seen >= (1u << s)) ++s;
      shift[seen] = uint8_t(s);
    }
  }
};
inline constexpr ShiftTable kShifts{};
inline unsigned shiftAfter(unsigned seen) {
  return kShifts.shift[seen];
}
#endif

}  // namespace bit_model_detail

struct BitModel {
  uint16_t p = kProbOne / 2;
  // Bits coded so far, saturating at 255. 16 bits wide although 8 would do (the struct is 4 bytes
  // either way): a store through an 8-bit type may alias any object, so after each coded bit the
  // compiler would reload every pointer and size the caller's loop had in registers.
  uint16_t seen = 0;

  void update(uint32_t bit) {
    const unsigned shift = bit_model_detail::shiftAfter(seen);
    if (bit)
      p = uint16_t(p - (p >> shift));
    else
      p = uint16_t(p + ((kProbOne - p) >> shift));
    if (seen < 255) ++seen;
  }
};

}  // namespace tetspray
