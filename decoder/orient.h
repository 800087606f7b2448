// Exact orientation of four points with integer coordinates of up to 24 bits (the quantized grid
// of a .spray stream). Both coder sides decide with it — the encoder when it rejects a collapse,
// the decoder when it checks a level — so it must give the same answer on every platform: it uses
// 64-bit integers only (no __int128, no floating point), which WebAssembly and 32-bit builds have.
#pragma once

#include <array>
#include <cstdint>

namespace tetspray {

namespace orient_detail {

constexpr int64_t kHalf = int64_t(1) << 25;

// floor(x / 2^25) and the remainder in [0, 2^25), without relying on shifts of negative values.
inline void split25(int64_t x, int64_t& high, int64_t& low) {
  high = x >= 0 ? x / kHalf : -((-x + kHalf - 1) / kHalf);
  low = x - high * kHalf;
}

}  // namespace orient_detail

// Sign of det[b - a, c - a, d - a]: +1 when (a, b, c, d) is positively oriented (d on the side of
// plane abc its normal (b - a) x (c - a) points to), -1 when negative, 0 when the four are
// coplanar. Coordinates must lie in [0, 2^24].
//
// Why it is exact in 64 bits: the differences have at most 25 bits, so each 2x2 minor fits in 51
// bits; a minor m is split as m = mh * 2^25 + ml with 0 <= ml < 2^25, so that every product with a
// difference has at most 51 bits and the determinant is 2^25 * H + L with H and L sums of three
// such products. Carrying L's excess into H leaves 0 <= L < 2^25, and then the sign of H, or of L
// when H is 0, is the determinant's.
//
// Fast path: when every difference is below 2^19 in magnitude (all of a 16-bit grid, and nearly
// every tet of a finer one), a minor has at most 39 bits and each product 58, so the determinant
// is computed directly.
template <class P>
int orient3dExact(const P& a, const P& b, const P& c, const P& d) {
  using orient_detail::split25;
  int64_t u[3], v[3], w[3];
  uint64_t spread = 0;
  for (int k = 0; k < 3; ++k) {
    u[k] = int64_t(b[k]) - int64_t(a[k]);
    v[k] = int64_t(c[k]) - int64_t(a[k]);
    w[k] = int64_t(d[k]) - int64_t(a[k]);
    spread |= uint64_t(u[k] + (int64_t(1) << 19)) | uint64_t(v[k] + (int64_t(1) << 19)) |
              uint64_t(w[k] + (int64_t(1) << 19));
  }
  const int64_t minor[3] = {v[1] * w[2] - v[2] * w[1], v[2] * w[0] - v[0] * w[2],
                            v[0] * w[1] - v[1] * w[0]};
  if (spread < (uint64_t(1) << 20)) {  // every difference in [-2^19, 2^19)
    const int64_t det = u[0] * minor[0] + u[1] * minor[1] + u[2] * minor[2];
    return det > 0 ? 1 : det < 0 ? -1 : 0;
  }
  int64_t high = 0, low = 0;
  for (int k = 0; k < 3; ++k) {
    int64_t mh, ml;
    split25(minor[k], mh, ml);
    high += u[k] * mh;
    low += u[k] * ml;
  }
  int64_t carry, rest;
  split25(low, carry, rest);
  high += carry;
  if (high != 0) return high > 0 ? 1 : -1;
  return rest > 0 ? 1 : 0;
}

// orient3dExact(a, b, c, d) for many b with a, c and d fixed (a walk step's candidates): the
// fast path's minor (c - a) x (d - a) is computed once. Same result as orient3dExact for every b.
template <class P>
class OrientWithFixedACD {
 public:
  OrientWithFixedACD(const P& a, const P& c, const P& d) : a_(a), c_(c), d_(d) {
    int64_t v[3], w[3];
    uint64_t spread = 0;
    for (int k = 0; k < 3; ++k) {
      v[k] = int64_t(c[k]) - int64_t(a[k]);
      w[k] = int64_t(d[k]) - int64_t(a[k]);
      spread |= uint64_t(v[k] + (int64_t(1) << 19)) | uint64_t(w[k] + (int64_t(1) << 19));
    }
    fast_ = spread < (uint64_t(1) << 20);
    minor_[0] = v[1] * w[2] - v[2] * w[1];
    minor_[1] = v[2] * w[0] - v[0] * w[2];
    minor_[2] = v[0] * w[1] - v[1] * w[0];
  }
  int operator()(const P& b) const {
    if (fast_) {
      int64_t u[3];
      uint64_t spread = 0;
      for (int k = 0; k < 3; ++k) {
        u[k] = int64_t(b[k]) - int64_t(a_[k]);
        spread |= uint64_t(u[k] + (int64_t(1) << 19));
      }
      if (spread < (uint64_t(1) << 20)) {
        const int64_t det = u[0] * minor_[0] + u[1] * minor_[1] + u[2] * minor_[2];
        return det > 0 ? 1 : det < 0 ? -1 : 0;
      }
    }
    return orient3dExact(a_, b, c_, d_);
  }

 private:
  const P &a_, &c_, &d_;
  int64_t minor_[3];
  bool fast_;
};

}  // namespace tetspray
