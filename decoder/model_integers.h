// Adaptive binarisation of integers and ranks, shared by every stream-version-2 model
// (decoder/symbol_coder.h explains the two directions; docs/FORMAT.md §7 the bit layout).
//
// IntModel codes an unsigned u < 2^31 as its *class* k = bit length of u (0 for u = 0, else
// 1 + floor(log2 u)), then the k - 1 bits below u's leading one:
//  - k through a 5-level binary tree of adaptive bits (LZMA's "bit tree"), most significant bit
//    first, node n = 1, then 2n + bit: one decision per level, so any distribution of classes
//    is learnt at a fixed cost of 5 binary decisions;
//  - the first two bits below the leading one with adaptive models per class (nodes 1, 2 + bit),
//    because residuals are Laplacian-like and the top mantissa bits are still skewed;
//  - the rest as direct (equiprobable) bits, most significant first.
// A signed value is its magnitude as above, then for a nonzero one a sign bit (1 = negative)
// under its own adaptive model. Callers keep one IntModel per context they distinguish.
//
// RankModel codes an index r into a list of n ranked candidates, 0 the most likely: unary,
// "r > j?" for j = 0, 1, ... with an adaptive model per j up to kUnary - 1, no bit once only one
// candidate is left; an r of kUnary or more continues as r - kUnary in bitsFor(n - kUnary)
// direct bits, and a value >= n there makes the stream invalid (the caller checks r < n).
#pragma once

#include <cstdint>

#include "decoder/bit_model.h"
#include "decoder/bit_reader.h"

namespace tetspray {

struct IntModel {
  static constexpr unsigned kClassBits = 5;  // classes 0 .. 31
  BitModel classTree[1u << kClassBits];      // nodes 1 .. 31
  BitModel mantissa[1u << kClassBits][4];    // per class: nodes 1, 2, 3 of the top two bits
  BitModel sign;
};

// Returns the value coded (u when encoding), < 2^31.
template <class C>
uint32_t codeUnsigned(C& c, IntModel& m, uint32_t u) {
  uint32_t k = 0;
  for (uint32_t x = u; x; x >>= 1) ++k;
  uint32_t node = 1;
  for (unsigned i = IntModel::kClassBits; i-- > 0;)
    node = (node << 1) | c.bit(m.classTree[node], (k >> i) & 1u);
  k = node - (1u << IntModel::kClassBits);
  if (k <= 1) return k;  // 0 or 1: no bits below the leading one
  uint32_t value = 1;
  const unsigned below = k - 1;
  const unsigned modelled = below < 2 ? below : 2;
  uint32_t mnode = 1;
  for (unsigned i = 0; i < modelled; ++i) {
    const uint32_t b = c.bit(m.mantissa[k][mnode], (u >> (below - 1 - i)) & 1u);
    mnode = 2 + b;  // node 1 for the first bit, 2 or 3 for the second
    value = (value << 1) | b;
  }
  const unsigned rest = below - modelled;
  value = (value << rest) | c.direct(u, rest);
  return value;
}

template <class C>
int32_t codeSigned(C& c, IntModel& m, int32_t v) {
  const uint32_t magnitude = v < 0 ? uint32_t(-int64_t(v)) : uint32_t(v);
  const uint32_t u = codeUnsigned(c, m, magnitude);
  if (u == 0) return 0;
  const uint32_t negative = c.bit(m.sign, v < 0 ? 1u : 0u);
  return negative ? -int32_t(u) : int32_t(u);
}

struct RankModel {
  static constexpr unsigned kUnary = 8;
  BitModel more[kUnary];
};

// r in [0, n), n >= 1. Returns the rank coded; a decoded rank may be >= n (the caller rejects
// it as an invalid stream).
template <class C>
uint32_t codeRank(C& c, RankModel& m, uint32_t n, uint32_t r) {
  uint32_t j = 0;
  for (; j < RankModel::kUnary; ++j) {
    if (j + 1 >= n) return j;  // the last candidate left: no bit
    if (!c.bit(m.more[j], r > j ? 1u : 0u)) return j;
  }
  const unsigned bits = bitsFor(n - RankModel::kUnary);
  return RankModel::kUnary + c.direct(r - RankModel::kUnary, bits);
}

}  // namespace tetspray
