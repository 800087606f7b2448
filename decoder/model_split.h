// Predictions of stream version 4 for the vertex a split creates (docs/FORMAT.md §7.3, §7.4): its
// position in geometry-first streams, from v's boundary frame, and its field values, interpolated
// in v's star as it was before the split. Versions 2 and 3 predict the position by v and the
// values by the new vertex's neighbours' mean (decoder/lod_stage.h). Integers only.
//
// Position (geometry first). The new vertex w was v's neighbour before the collapse, in a
// direction the decoder does not know, so v predicts it. Where v is on the boundary, one more
// thing is known: the open bit, sent first in version 4. The normal of v's boundary, summed from
// the area vectors of v's link triangles (for a link with a border they add up to the border
// loop's, which points into the mesh), picks the axis c it is largest along; the other two
// coordinates are coded first, then c:
//  - open walk: w is a boundary vertex, so it lies near the tangent plane at v. The prediction
//    along c is v's, or v's moved to that plane given the other two residuals
//    (-(N_a r_a + N_b r_b) / N_c), whichever has coded the recent residuals more cheaply (a
//    running score of each one's residual bit lengths, kept by both sides); its own model, the
//    context the class of |r_a| + |r_b| (where the tangent step is long the plane is far off);
//  - closed walk: w is inside the mesh, so along c it lies on the inward side of v. The residual
//    is negated when N_c < 0, so that its sign bit learns "inward"; its own model.
// Measured on the shared meshes: 0.8 - 2 bits per vertex less on all but the 465-vertex
// Cylinder (+0.3); the plane alone, always taken, was worse on two of them.
//
// Fields. Where w lies in the tet of v's old star, the field that the level before showed there
// is the linear interpolation of that tet's corner values, a far better guess for a smooth field
// than the mean of w's neighbours (it knows where w is). The tet: the first, among v's link
// triangles (those the new vertex took first, then the others, each group in link order), whose
// tet (v, a, b, c) has w's position on the inner side of all four faces; if none does (w is
// outside the old star: the boundary moved), the one whose smallest barycentric weight is
// largest, an extrapolation. The weights are orientation determinants of coordinates relative to
// v, shifted so that no product overflows. The mean's spread class stays the context.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/model_values.h"
#include "decoder/refine.h"

namespace tetspray {

using GridPoint = std::array<uint32_t, 3>;

// What version 4's position model keeps between splits (part of LodModels).
struct SplitPositionModel {
  ValueModel normalOpen, normalClosed;
  uint32_t scorePlane = 0, scoreKeep = 0;  // running residual bit lengths, in 1/16 bits
};

namespace split_detail {

inline int64_t absValue(int64_t x) {
  return x < 0 ? -x : x;
}
// x / 2^s rounded toward zero, the same for either sign.
inline int64_t shiftDown(int64_t x, unsigned s) {
  return x < 0 ? -((-x) >> s) : x >> s;
}
// Round-half-up of num / den for den > 0, num of either sign.
inline int64_t roundDiv(int64_t num, int64_t den) {
  const int64_t twice = 2 * num + den, d2 = 2 * den;
  return twice >= 0 ? twice / d2 : -((-twice + d2 - 1) / d2);
}

// The sum of v's link triangles' area vectors (twice their area), each difference shifted down
// by `shift` to below 2^18, so that every cross product is below 2^37. The sum wraps (unsigned)
// only for a hostile link of over 2^26 triangles, alike on both sides.
inline void boundaryNormal(const Link& link, const std::vector<GridPoint>& q, unsigned shift,
                           int64_t n[3]) {
  uint64_t sum[3] = {0, 0, 0};
  for (const auto& t : link.tris) {
    const GridPoint &p0 = q[link.verts[t[0]]], &p1 = q[link.verts[t[1]]], &p2 = q[link.verts[t[2]]];
    int64_t a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = shiftDown(int64_t(p1[k]) - int64_t(p0[k]), shift);
      b[k] = shiftDown(int64_t(p2[k]) - int64_t(p0[k]), shift);
    }
    sum[0] += uint64_t(a[1] * b[2] - a[2] * b[1]);
    sum[1] += uint64_t(a[2] * b[0] - a[0] * b[2]);
    sum[2] += uint64_t(a[0] * b[1] - a[1] * b[0]);
  }
  for (int k = 0; k < 3; ++k)  // (-2^63 left out, so that its magnitude is defined)
    n[k] = sum[k] == uint64_t(1) << 63 ? -INT64_MAX : int64_t(sum[k]);
}

// The shift that brings grid differences below 2^18.
inline unsigned gridShift(unsigned gridBits) {
  return gridBits > 18 ? gridBits - 18 : 0;
}

inline unsigned spreadClassOf(uint64_t meanDeviation) {
  const unsigned k = bitLength(meanDeviation);
  return k < kSpreadClasses - 1 ? k : kSpreadClasses - 2;
}

// The version 2/3 context of coordinate k: the class of v's link vertices' mean distance from v
// along k.
inline unsigned linkSpreadClass(const Link& link, const std::vector<GridPoint>& q, uint32_t v,
                                int k) {
  uint64_t deviation = 0;
  for (uint32_t x : link.verts) deviation += uint64_t(absValue(int64_t(q[x][k]) - q[v][k]));
  return spreadClassOf(deviation / link.verts.size());
}

}  // namespace split_detail

// Version 4, geometry first: codes the new vertex's position (see the top of this file). `open`
// is the walk's open bit, already coded (false when v is inside the mesh).
template <class C>
bool codeSplitPositionV4(C& c, ValueModel& m, SplitPositionModel& sm,
                         const std::vector<GridPoint>& q, uint32_t v, const Link& link, bool open,
                         const GridPoint& truth, const uint32_t gridMax[3], GridPoint& out) {
  using namespace split_detail;
  int64_t n[3] = {0, 0, 0};
  int axis = -1;  // c above; -1 inside the mesh or for a degenerate normal
  if (link.open) {
    boundaryNormal(link, q,
                   split_detail::gridShift(bitLength(gridMax[0] | gridMax[1] | gridMax[2])), n);
    int64_t largest = 0;
    for (int k = 0; k < 3; ++k)
      if (absValue(n[k]) > largest) largest = absValue(n[k]), axis = k;
    // Slopes of 24 bits are plenty; their products with 25-bit residuals then fit 64 bits.
    unsigned s = 0;
    while ((largest >> s) >= (int64_t(1) << 24)) ++s;
    for (int k = 0; k < 3; ++k) n[k] = shiftDown(n[k], s);
    if (axis >= 0 && n[axis] == 0) axis = -1;
  }
  static constexpr int kOrder[4][3] = {{1, 2, 0}, {0, 2, 1}, {0, 1, 2}, {0, 1, 2}};
  const int* order = kOrder[axis < 0 ? 3 : axis];
  int64_t r[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    const int k = order[i];
    Prediction p;
    p.value = q[v][k];
    p.spreadClass = linkSpreadClass(link, q, v, k);
    int64_t value;
    if (k != axis) {
      value = codeValue(c, m, p, truth[k]);
    } else if (open) {
      const int a = order[0], b = order[1];
      const int64_t plane =
          p.value + roundDiv(-(n[a] * r[a] + n[b] * r[b]) * (n[k] < 0 ? -1 : 1), absValue(n[k]));
      const bool usePlane = sm.scorePlane <= sm.scoreKeep;
      if (usePlane) p.value = plane;
      p.spreadClass = spreadClassOf(uint64_t(absValue(r[a]) + absValue(r[b])) >> 3);
      value = codeValue(c, sm.normalOpen, p, truth[k]);
      // Both sides score both predictions by the bit length of the residual they would have left
      // (scores decay by 1/16 a split).
      const int64_t keep = q[v][k];
      sm.scorePlane += 16 * bitLength(uint64_t(absValue(value - plane))) - sm.scorePlane / 16;
      sm.scoreKeep += 16 * bitLength(uint64_t(absValue(value - keep))) - sm.scoreKeep / 16;
    } else {
      // Inward (the normal's direction) coded as a positive residual.
      const bool flip = n[k] < 0;
      const int64_t coded = codeValue(c, sm.normalClosed, p,
                                      flip ? 2 * p.value - int64_t(truth[k]) : int64_t(truth[k]));
      value = flip ? 2 * p.value - coded : coded;
    }
    if (value < 0 || value > gridMax[k]) return false;
    out[k] = uint32_t(value);
    r[k] = value - int64_t(q[v][k]);
  }
  return true;
}

// The corners and integer barycentric weights (summing to `sum` > 0) of the tet of v's star that
// the split's new vertex, at p, falls in (or nearest to; see the top of this file). `link` is v's
// link before the split, with applySplit's side flags. False when no tet of the star is usable
// (the caller falls back to the mean).
struct StarWeights {
  uint32_t corner[4] = {0, 0, 0, 0};
  int64_t weight[4] = {0, 0, 0, 0};
  int64_t sum = 0;
};

bool starWeights(const Link& link, const std::vector<GridPoint>& q, uint32_t v, const GridPoint& p,
                 unsigned gridBits, StarWeights& out);

// sum(weight_i * value(corner_i)) / sum rounded, clamped to [0, max]; values below 2^16.
template <class Get>
int64_t interpolate(const StarWeights& w, Get value, int64_t max) {
  int64_t num = 0;
  for (int i = 0; i < 4; ++i) num += w.weight[i] * value(w.corner[i]);
  const int64_t x = split_detail::roundDiv(num, w.sum);
  return x < 0 ? 0 : x > max ? max : x;
}

}  // namespace tetspray
