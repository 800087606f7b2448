// Predicted values of stream versions 2 to 6 (docs/FORMAT.md §7): vertex positions, in the base
// mesh and at every split, and per-vertex field values are coded as residuals from a prediction
// made of vertices both coder sides already know, under a context chosen by how well those vertices
// agree.
//
// Prediction: the rounded mean of the known neighbours' values (the "Laplacian" predictor of
// single-rate mesh coders), per coordinate or field component. Context: the class of the
// neighbours' mean absolute deviation from that mean (its bit length, 0 .. kSpreadClasses - 2):
// where the neighbours agree the residual is small, and each class learns its own distribution.
// Class kSpreadClasses - 1 is for a value with fewer than two known neighbours. The residual is
// coded by an IntModel (decoder/model_integers.h) of that class. Integers only.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "decoder/model_integers.h"

namespace tetspray {

constexpr unsigned kSpreadClasses = 26;

struct ValueModel {
  IntModel residual[kSpreadClasses];
};

struct Prediction {
  int64_t value = 0;
  unsigned spreadClass = kSpreadClasses - 1;
};

inline unsigned bitLength(uint64_t x) {
  unsigned k = 0;
  for (; x; x >>= 1) ++k;
  return k;
}

// Floor of the square root of x < 2^62. The double square root only proposes a value (IEEE
// sqrt is correctly rounded everywhere, but x itself may round on conversion); the integer
// corrections make the result exactly floor(sqrt(x)) on every platform, so both coder sides
// compute the same number whatever the floating-point unit does.
inline uint64_t isqrt64(uint64_t x) {
  uint64_t r = uint64_t(std::sqrt(double(x)));
  while (r * r > x) --r;
  while ((r + 1) * (r + 1) <= x) ++r;
  return r;
}

// The mean of get(nbrs[i]) over the n neighbours, rounded half up, and its spread class. With no
// neighbour the prediction is `fallback`.
template <class Get>
Prediction predictMean(const uint32_t* nbrs, size_t n, Get get, int64_t fallback) {
  Prediction p;
  if (n == 0) {
    p.value = fallback;
    return p;
  }
  int64_t sum = 0;
  for (size_t i = 0; i < n; ++i) sum += get(nbrs[i]);
  const int64_t count = int64_t(n);
  p.value = (2 * sum + count) / (2 * count);  // values are >= 0, so this rounds half up
  if (n < 2) return p;
  uint64_t deviation = 0;
  for (size_t i = 0; i < n; ++i) {
    const int64_t d = get(nbrs[i]) - p.value;
    deviation += uint64_t(d < 0 ? -d : d);
  }
  const unsigned k = bitLength(deviation / uint64_t(n));
  p.spreadClass = k < kSpreadClasses - 1 ? k : kSpreadClasses - 2;
  return p;
}

// Codes value (encoding) or decodes it; the caller checks the result against [0, max] (values
// and predictions lie in [0, 2^24], so every residual fits the 31-bit magnitude of IntModel).
template <class C>
int64_t codeValue(C& c, ValueModel& m, const Prediction& p, int64_t value) {
  const int32_t r = codeSigned(c, m.residual[p.spreadClass], int32_t(value - p.value));
  return p.value + r;
}

}  // namespace tetspray
