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

struct BitModel {
  uint16_t p = kProbOne / 2;
  // Bits coded so far, saturating at 255. 16 bits wide although 8 would do (the struct is 4 bytes
  // either way): a store through an 8-bit type may alias any object, so after each coded bit the
  // compiler would reload every pointer and size the caller's loop had in registers.
  uint16_t seen = 0;

  void update(uint32_t bit) {
    const unsigned shift = seen < 2    ? 1
                           : seen < 4  ? 2
                           : seen < 8  ? 3
                           : seen < 16 ? 4
                           : seen < 32 ? 5
                           : seen < 64 ? 6
                                       : kMaxShift;
    if (bit)
      p = uint16_t(p - (p >> shift));
    else
      p = uint16_t(p + ((kProbOne - p) >> shift));
    if (seen < 255) ++seen;
  }
};

}  // namespace tetspray
