// Predictions of stream versions 4 and 5 for the vertex a split creates (docs/FORMAT.md §7.3 -
// §7.5): its position in geometry-first streams, from v's boundary frame, and its field values,
// interpolated in v's star as it was before the split. Versions 2 and 3 predict the position by v
// and the values by the new vertex's neighbours' mean (decoder/lod_stage.h). Integers only.
//
// Position (geometry first). The new vertex w was v's neighbour before the collapse, in a
// direction the decoder does not know, so v predicts it. Two things hint at the direction:
//  - the lean: w's old neighbours are v's now, so v's link leans w's way. Along each axis the
//    residual is negated where the link's offsets from v sum below 0, and its sign is coded
//    under the class of how strongly they lean (|sum| against the sum of |offsets|); for a new
//    boundary vertex only the link's border vertices (v's boundary neighbours) count. The
//    magnitude's context is, as in versions 2 and 3, the class of those neighbours' mean
//    distance from v along the axis;
//  - v's boundary, where v is on it: the open bit is sent first in version 4. The normal of v's
//    boundary, summed from the area vectors of v's link triangles (for a link with a border they
//    add up to the border loop's, which points into the mesh), picks the axis c it is largest
//    along; the other two coordinates are coded first (with the lean), then c:
//    - open walk: w is a boundary vertex, near the tangent plane at v. The prediction along c is
//      v's, or v's moved to that plane given the other two residuals
//      (-(N_a r_a + N_b r_b) / N_c), whichever has coded the recent residuals more cheaply (a
//      running score of each one's residual bit lengths, kept by both sides); its own model,
//      the context the class of |r_a| + |r_b| (where the tangent step is long the plane is far
//      off); the residual negated where most of v's boundary neighbours lie below the plane
//      along c (the boundary bends that way, and so its sign bit learns the bend);
//    - closed walk: w is inside the mesh, so along c it lies on the inward side of v. The
//      residual is negated when N_c < 0, so that its sign bit learns "inward"; its own model.
// Measured on the shared meshes with >= 300 vertices (geometry bits per vertex): the frame
// 0.8 - 2 less on all but the 465-vertex Cylinder (+0.3; the plane alone, always taken, was worse
// on two of them), the lean 0.6 - 0.9 less on every one, the bend 0.03 - 0.34 less on every
// one. (Moving the prediction towards the link's centroid instead, by scores as for the plane,
// helped the monkey and the elbow by 0.3 and cost the structured meshes 0.2 - 0.6: it loses
// their exact zero residuals; with a "same as v" bit first, 0.2 - 0.5 on the three large
// meshes, and still 0.2 - 0.5 more on the octahedron and the Cylinder.)
//
// Version 5 adds two things:
//  - the magnitudes along the lean get half-bit classes of the neighbours' mean distance
//    (fineClassOf): it predicts the length of the edge the split restores more finely than to a
//    factor of 2. Geometry bits per vertex, 16-bit: monkey 33.30 -> 33.19, elbow 39.86 -> 39.80,
//    kiefer 28.95 -> 28.80; the small octahedron and Cylinder lose 0.15 and 0.07 (more models
//    to learn);
//  - the normal's axis of a new boundary vertex has two more candidates: v's boundary fan (the
//    plane of the boundary triangle (v, x, y) whose projection holds the tangent offset, as the
//    level before showed the boundary there) and the mean of the fan and the tangent plane. On a
//    piecewise-flat boundary the fan is exact where the tangent plane, an average over v's
//    faces, is not (at creases and corners); on a smooth one the surface passes between the two
//    (the tangent plane at v lies on one side of it, the chord triangle on the other), so their
//    mean is closest. The candidate is chosen by the same running scores, now over all four and
//    decaying by 1/64 (the 1/16 of version 4 switched too often between close candidates).
//    Geometry bits per vertex: octahedron 36.27 -> 31.71, kiefer 28.80 -> 27.79, monkey 33.19 ->
//    32.97, Cylinder 39.66 -> 39.64, elbow 39.80 -> 39.82. (The fan alone: octahedron and kiefer
//    as well, the monkey and the elbow 0.03 and 0.25 worse; the mean alone: the monkey 32.95,
//    the octahedron 35.85. A quadratic blend by the offset's barycentric distance from v, and
//    the fan as the reference of a new inside vertex's normal axis, gained nothing.)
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
  static constexpr unsigned kFineClasses = 52;  // half-bit classes of values below 2^25, + none
  ValueModel normalOpen, normalClosed;
  uint32_t scorePlane = 0, scoreKeep = 0;  // running residual bit lengths, in 1/16 bits
  // Version 5: the same for the tangent plane, the fan, their mean and v, in 1/64 bits.
  uint32_t scores[4] = {0, 0, 0, 0};
  BitModel leanSign[4];                  // the other axes' sign, by lean class
  IntModel leanMagnitude[kFineClasses];  // version 5: the other axes' magnitude, by fine class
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

// The shift that brings grid differences below 2^18.
inline unsigned gridShift(unsigned gridBits) {
  return gridBits > 18 ? gridBits - 18 : 0;
}

inline unsigned spreadClassOf(uint64_t meanDeviation) {
  const unsigned k = bitLength(meanDeviation);
  return k < kSpreadClasses - 1 ? k : kSpreadClasses - 2;
}

// Version 5's half-bit classes: 0 and 1 for 0 and 1, then two per bit length, by the bit below
// the leading one (2 for 2, 3 for 3, 4 for 4 - 5, 5 for 6 - 7, ...), up to kFineClasses - 2.
inline unsigned fineClassOf(uint64_t meanDeviation) {
  const unsigned k = bitLength(meanDeviation);
  if (k < 2) return k;
  const unsigned c = 2 * k - 2 + unsigned((meanDeviation >> (k - 2)) & 1u);
  return c < SplitPositionModel::kFineClasses - 1 ? c : SplitPositionModel::kFineClasses - 2;
}

// The version 2/3 context of coordinate k: the class of v's link vertices' mean distance from v
// along k.
inline unsigned linkSpreadClass(const Link& link, const std::vector<GridPoint>& q, uint32_t v,
                                int k) {
  uint64_t deviation = 0;
  for (uint32_t x : link.verts) deviation += uint64_t(absValue(int64_t(q[x][k]) - q[v][k]));
  return spreadClassOf(deviation / link.verts.size());
}

// How far v's neighbours lean to one side of v along axis k: the class (0 .. 3) of |sum| against
// the sum of the distances (below 1/8, 1/4, 1/2 of it, or more) and the side (true: below v). The
// neighbours: the border vertices of v's link when the new vertex is a boundary vertex (open
// walk), else all of the link.
struct Lean {
  unsigned cls = 0;
  bool below = false;
  unsigned spreadClass = kSpreadClasses - 1;  // of the neighbours' mean distance from v along k
  unsigned fineClass = SplitPositionModel::kFineClasses - 1;  // the same in half-bit classes
};
inline Lean leanAlong(const Link& link, const std::vector<GridPoint>& q, uint32_t v, int k,
                      bool borderOnly) {
  int64_t sum = 0;
  uint64_t dev = 0, count = 0;
  for (uint32_t i = 0; i < link.size(); ++i) {
    if (borderOnly && !link.onBorder[i]) continue;
    const int64_t d = int64_t(q[link.verts[i]][k]) - int64_t(q[v][k]);
    sum += d;
    dev += uint64_t(absValue(d));
    ++count;
  }
  const uint64_t a = uint64_t(absValue(sum));
  return {8 * a < dev   ? 0u
          : 4 * a < dev ? 1u
          : 2 * a < dev ? 2u
                        : 3u,
          sum < 0, count ? spreadClassOf(dev / count) : kSpreadClasses - 2,
          count ? fineClassOf(dev / count) : SplitPositionModel::kFineClasses - 1};
}

}  // namespace split_detail

// The boundary normal at a vertex with an open link: the sum of its link triangles' area vectors
// (each difference shifted below 2^18 first; the sums wrap, alike on both sides, only for a
// hostile link of over 2^26 triangles), shifted down to below 2^24 along its largest axis, and
// that axis (-1 for a zero normal).
struct BoundaryFrame {
  int64_t normal[3] = {0, 0, 0};
  int axis = -1;
};
void boundaryFrame(const Link& link, const std::vector<GridPoint>& q, unsigned gridBits,
                   BoundaryFrame& out);

// Version 5: the height along axis k of v's boundary fan at the tangent offset (r_a, r_b) from v:
// of the plane of the first boundary triangle (v, x, y) (x -> y a border edge of v's link, in link
// order) whose projection along k holds the offset. False if none does.
bool boundaryFanHeight(const Link& link, const std::vector<GridPoint>& q, uint32_t v, int a, int b,
                       int k, const int64_t r[3], unsigned gridBits, int64_t& out);

// The predictions of a new boundary vertex's normal axis k (the tangent axes a and b coded, their
// residuals r_a, r_b): the tangent plane, the fan (the plane where there is none), their mean and
// v (version 4: the plane three times, and v), and the one the scores choose.
struct NearPlane {
  int64_t candidates[4];
  int64_t prediction;
};
NearPlane nearPlane(const SplitPositionModel& sm, const Link& link, const std::vector<GridPoint>& q,
                    uint32_t v, const int64_t n[3], int a, int b, int k, const int64_t r[3],
                    unsigned gridBits, bool version5);
// Both sides score the predictions by the bit length of the residual each would have left (the
// scores decay by 1/16 a split; version 5's by 1/64, steadier).
void scoreNearPlane(SplitPositionModel& sm, const NearPlane& np, int64_t value, bool version5);

namespace split_detail {

// One coordinate under the lean: the magnitude as in versions 2 and 3 (the class of the
// neighbours' spread; version 5: its half-bit class, `fine`), the sign relative to the side they
// lean to, under the lean's class.
template <class C>
int64_t codeLeaning(C& c, ValueModel& m, SplitPositionModel& sm, const Lean& lean, bool fine,
                    int64_t keep, int64_t truth) {
  const int64_t t = lean.below ? 2 * keep - truth : truth;
  IntModel& im = fine ? sm.leanMagnitude[lean.fineClass] : m.residual[lean.spreadClass];
  const uint32_t magnitude = codeUnsigned(c, im, uint32_t(absValue(t - keep)));
  const bool negative = magnitude && c.bit(sm.leanSign[lean.cls], t < keep ? 1u : 0u);
  const int64_t residual = negative ? -int64_t(magnitude) : int64_t(magnitude);
  return lean.below ? keep - residual : keep + residual;
}

// Whether more of v's boundary neighbours (the border of its link) lie on the normal's side of
// the tangent plane at v than on the other: the boundary bends that way there.
inline bool bendsInward(const Link& link, const std::vector<GridPoint>& q, uint32_t v,
                        const int64_t n[3]) {
  int64_t side = 0;
  for (uint32_t i = 0; i < link.size(); ++i) {
    if (!link.onBorder[i]) continue;
    int64_t d = 0;  // below 3 * 2^24 * 2^25
    for (int j = 0; j < 3; ++j) d += n[j] * (int64_t(q[link.verts[i]][j]) - int64_t(q[v][j]));
    side += d > 0 ? 1 : d < 0 ? -1 : 0;
  }
  return side >= 0;
}

// The normal's axis k of a new boundary vertex: predicted by the tangent plane, given the other
// two axes' residuals r_a and r_b, or by v, whichever has lately done better (version 5: by the
// tangent plane, v's boundary fan, their mean or v); the residual is negated where the boundary
// bends against the axis, so that its sign bit learns the bend. The predictions and their scores
// are model_split.cpp's (nearPlane, scoreNearPlane).
template <class C>
int64_t codeNearPlane(C& c, SplitPositionModel& sm, const NearPlane& np, const int64_t r[3], int a,
                      int b, bool normalNegative, int64_t truth, bool inward) {
  const Prediction p{np.prediction, spreadClassOf(uint64_t(absValue(r[a]) + absValue(r[b])) >> 3)};
  const bool flip = inward != !normalNegative;
  const int64_t coded = codeValue(c, sm.normalOpen, p, flip ? 2 * p.value - truth : truth);
  return flip ? 2 * p.value - coded : coded;
}

}  // namespace split_detail

// Geometry first: codes the new vertex's position (see the top of this file). `frame`: version
// 4's lean and boundary frame (else every coordinate is predicted by v's under m, as in versions
// 2 and 3); `version5`: its half-bit classes for the lean's magnitudes and its boundary fan; `open`
// is the walk's open bit, already coded (false when v is inside the mesh).
template <class C>
bool codeSplitPosition(C& c, ValueModel& m, SplitPositionModel& sm, const std::vector<GridPoint>& q,
                       uint32_t v, const Link& link, bool frame, bool version5, bool open,
                       const GridPoint& truth, const uint32_t gridMax[3], GridPoint& out) {
  using namespace split_detail;
  BoundaryFrame f;
  const unsigned gridBits = bitLength(gridMax[0] | gridMax[1] | gridMax[2]);
  if (frame && link.open) boundaryFrame(link, q, gridBits, f);
  static constexpr int kOrder[4][3] = {{1, 2, 0}, {0, 2, 1}, {0, 1, 2}, {0, 1, 2}};
  const int* order = kOrder[f.axis < 0 ? 3 : f.axis];
  int64_t r[3] = {0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    const int k = order[i];
    const int64_t keep = q[v][k];
    int64_t value;
    if (frame && k != f.axis) {
      value = codeLeaning(c, m, sm, leanAlong(link, q, v, k, link.open && open), version5, keep,
                          truth[k]);
    } else if (frame && open) {
      const NearPlane np =
          nearPlane(sm, link, q, v, f.normal, order[0], order[1], k, r, gridBits, version5);
      value = codeNearPlane(c, sm, np, r, order[0], order[1], f.normal[k] < 0, truth[k],
                            bendsInward(link, q, v, f.normal));
      scoreNearPlane(sm, np, value, version5);
    } else {
      // Versions 2 and 3, or the normal's axis of a new inside vertex: then inward (the
      // normal's direction) is coded as a positive residual, under its own model.
      const bool inward = frame && f.normal[k] < 0;
      const Prediction p{keep, linkSpreadClass(link, q, v, k)};
      const int64_t coded = codeValue(c, frame ? sm.normalClosed : m, p,
                                      inward ? 2 * keep - int64_t(truth[k]) : int64_t(truth[k]));
      value = inward ? 2 * keep - coded : coded;
    }
    if (value < 0 || value > gridMax[k]) return false;
    out[k] = uint32_t(value);
    r[k] = value - keep;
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

// The prediction of component k of a field with `comps` components per vertex (values below
// 2^16): sum(weight_i * value(corner_i)) / sum rounded, clamped to [0, max]; `mean` when w is
// null (no usable tet, or version 2 or 3).
int64_t interpolate(const StarWeights* w, int64_t mean, const std::vector<uint16_t>& values,
                    unsigned comps, unsigned k, int64_t max);

}  // namespace tetspray
