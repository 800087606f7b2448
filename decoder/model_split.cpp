// The tet of v's old star that a split's new vertex falls in, and its barycentric weights
// (decoder/model_split.h says why and which tet).
#include "decoder/model_split.h"

namespace tetspray {

namespace {

using split_detail::absValue;
using split_detail::shiftDown;

// a x b and a . b of vectors below 2^18 in magnitude: cross products below 2^37, dot products
// of those with such vectors below 2^57.
void cross(const int64_t a[3], const int64_t b[3], int64_t out[3]) {
  out[0] = a[1] * b[2] - a[2] * b[1];
  out[1] = a[2] * b[0] - a[0] * b[2];
  out[2] = a[0] * b[1] - a[1] * b[0];
}
int64_t dot(const int64_t a[3], const int64_t b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Shifts x (and y alongside) down until |x| and |y| are below 2^bits.
void reduce(int64_t& x, int64_t& y, unsigned bits) {
  unsigned s = 0;
  while ((absValue(x) >> s) >= (int64_t(1) << bits) || (absValue(y) >> s) >= (int64_t(1) << bits))
    ++s;
  x = shiftDown(x, s);
  y = shiftDown(y, s);
}

struct Candidate {
  int64_t weight[4];  // v, a, b, c
  int64_t det;        // their sum, > 0
};

// The weights of p (relative to v, like a, b, c) in the tet (v, a, b, c), made positive-volume:
// the determinants of the tet with p in place of each corner, det(A-P, B-P, C-P), det(P, B, C),
// det(A, P, C), det(A, B, P), which sum to det(A, B, C) exactly (so the first is computed as
// what the other three leave). False for a flat tet, or, with `insideOnly`, as soon as a weight
// shows that p is outside it.
bool barycentric(const int64_t a[3], const int64_t b[3], const int64_t c[3], const int64_t p[3],
                 bool insideOnly, Candidate& out) {
  int64_t n[3];
  cross(b, c, n);
  out.det = dot(a, n);
  if (out.det == 0) return false;
  const int64_t sign = out.det < 0 ? -1 : 1;
  out.det *= sign;
  out.weight[1] = sign * dot(p, n);
  if (insideOnly && out.weight[1] < 0) return false;
  cross(c, a, n);
  out.weight[2] = sign * dot(p, n);
  if (insideOnly && out.weight[2] < 0) return false;
  cross(a, b, n);
  out.weight[3] = sign * dot(p, n);
  out.weight[0] = out.det - out.weight[1] - out.weight[2] - out.weight[3];
  return !insideOnly || (out.weight[3] >= 0 && out.weight[0] >= 0);
}

int64_t smallest(const Candidate& c) {
  int64_t m = c.weight[0];
  for (int i = 1; i < 4; ++i) m = c.weight[i] < m ? c.weight[i] : m;
  return m;
}

// Whether candidate x's smallest weight, relative to its det, is larger than y's (both reduced
// to 30 bits, so that the cross products fit 64 bits; a det reduced to 0 never wins).
bool fitsBetter(const Candidate& x, const Candidate& y) {
  int64_t xm = smallest(x), xd = x.det, ym = smallest(y), yd = y.det;
  reduce(xm, xd, 30);
  reduce(ym, yd, 30);
  if (xd == 0) return false;
  if (yd == 0) return true;
  return xm * yd > ym * xd;
}

}  // namespace

void boundaryFrame(const Link& link, const std::vector<GridPoint>& q, unsigned gridBits,
                   BoundaryFrame& out) {
  const unsigned shift = split_detail::gridShift(gridBits);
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
  int64_t* n = out.normal;
  for (int k = 0; k < 3; ++k)  // (-2^63 left out, so that its magnitude is defined)
    n[k] = sum[k] == uint64_t(1) << 63 ? -INT64_MAX : int64_t(sum[k]);
  int64_t largest = 0;
  out.axis = -1;
  for (int k = 0; k < 3; ++k)
    if (absValue(n[k]) > largest) largest = absValue(n[k]), out.axis = k;
  // Slopes of 24 bits are plenty; their products with 25-bit residuals then fit 64 bits.
  unsigned s = 0;
  while ((largest >> s) >= (int64_t(1) << 24)) ++s;
  for (int k = 0; k < 3; ++k) n[k] = shiftDown(n[k], s);
  if (out.axis >= 0 && n[out.axis] == 0) out.axis = -1;
}

// The offset and the triangles' corners relative to v, projected along k onto axes a and b, with
// differences shifted below 2^18: the 2 x 2 determinants are below 2^37, their products with a
// height below 2^56. The triangle (v, x, y) holds the offset p where its barycentric weights
// det(p, y), det(x, p) (and what they leave of det(x, y)) are all >= 0.
bool boundaryFanHeight(const Link& link, const std::vector<GridPoint>& q, uint32_t v, int a, int b,
                       int k, const int64_t r[3], unsigned gridBits, int64_t& out) {
  const unsigned shift = split_detail::gridShift(gridBits);
  auto rel = [&](uint32_t x, int j) { return shiftDown(int64_t(q[x][j]) - q[v][j], shift); };
  const int64_t pa = shiftDown(r[a], shift), pb = shiftDown(r[b], shift);
  for (const auto& tri : link.tris)
    for (int e = 0; e < 3; ++e) {
      const uint32_t x = tri[e], y = tri[(e + 1) % 3];
      if (link.triangleWith(y, x) != kNone) continue;  // not a border edge
      const uint32_t gx = link.verts[x], gy = link.verts[y];
      const int64_t xa = rel(gx, a), xb = rel(gx, b), ya = rel(gy, a), yb = rel(gy, b);
      int64_t det = xa * yb - xb * ya, wx = pa * yb - pb * ya, wy = xa * pb - xb * pa;
      if (det == 0) continue;
      if (det < 0) det = -det, wx = -wx, wy = -wy;
      if (wx < 0 || wy < 0 || wx + wy > det) continue;
      out = q[v][k] +
            split_detail::roundDiv(wx * rel(gx, k) + wy * rel(gy, k), det) * (int64_t(1) << shift);
      return true;
    }
  return false;
}

NearPlane nearPlane(const SplitPositionModel& sm, const Link& link, const std::vector<GridPoint>& q,
                    uint32_t v, const int64_t n[3], int a, int b, int k, const int64_t r[3],
                    unsigned gridBits, bool version5) {
  const int64_t keep = q[v][k];
  const int64_t plane =
      keep +
      split_detail::roundDiv(-(n[a] * r[a] + n[b] * r[b]) * (n[k] < 0 ? -1 : 1), absValue(n[k]));
  NearPlane np{{plane, plane, plane, keep}, plane};
  if (!version5) {
    np.prediction = sm.scorePlane <= sm.scoreKeep ? plane : keep;
    return np;
  }
  int64_t fan = plane;
  boundaryFanHeight(link, q, v, a, b, k, r, gridBits, fan);
  np.candidates[1] = fan;
  np.candidates[2] = split_detail::roundDiv(plane + fan, 2);
  unsigned best = 0;
  for (unsigned i = 1; i < 4; ++i)
    if (sm.scores[i] < sm.scores[best]) best = i;
  np.prediction = np.candidates[best];
  return np;
}

void scoreNearPlane(SplitPositionModel& sm, const NearPlane& np, int64_t value, bool version5) {
  auto length = [&](int i) { return bitLength(uint64_t(absValue(value - np.candidates[i]))); };
  if (version5) {
    for (int i = 0; i < 4; ++i) sm.scores[i] += 64 * length(i) - sm.scores[i] / 64;
  } else {
    sm.scorePlane += 16 * length(0) - sm.scorePlane / 16;
    sm.scoreKeep += 16 * length(3) - sm.scoreKeep / 16;
  }
}

bool starWeights(const Link& link, const std::vector<GridPoint>& q, uint32_t v, const GridPoint& p,
                 unsigned gridBits, StarWeights& out) {
  const unsigned shift = split_detail::gridShift(gridBits);
  auto relative = [&](const GridPoint& x, int64_t d[3]) {
    for (int k = 0; k < 3; ++k) {
      const int64_t diff = int64_t(x[k]) - int64_t(q[v][k]);
      d[k] = shift ? shiftDown(diff, shift) : diff;
    }
  };
  int64_t rp[3];
  relative(p, rp);
  Candidate best{}, c{};
  size_t bestTri = link.tris.size();
  // Visits the triangles in the order of decoder/model_split.h (those the new vertex took first)
  // until one gives `stop` true.
  auto visit = [&](auto stop) {
    for (int took = 1; took >= 0; --took)
      for (size_t t = 0; t < link.tris.size(); ++t) {
        if ((link.side[t] != 0) != (took != 0)) continue;
        int64_t a[3], b[3], d[3];
        relative(q[link.verts[link.tris[t][0]]], a);
        relative(q[link.verts[link.tris[t][1]]], b);
        relative(q[link.verts[link.tris[t][2]]], d);
        if (stop(t, a, b, d)) return;
      }
  };
  // The first tet that holds p (nearly always one the new vertex took: the first few tried) ...
  visit([&](size_t t, const int64_t* a, const int64_t* b, const int64_t* d) {
    if (!barycentric(a, b, d, rp, true, c)) return false;
    best = c, bestTri = t;
    return true;
  });
  // ... else the one p is least far outside.
  if (bestTri == link.tris.size())
    visit([&](size_t t, const int64_t* a, const int64_t* b, const int64_t* d) {
      if (barycentric(a, b, d, rp, false, c) &&
          (bestTri == link.tris.size() || fitsBetter(c, best)))
        best = c, bestTri = t;
      return false;
    });
  if (bestTri == link.tris.size()) return false;
  // Weights below 2^40, so that a sum of four products with values below 2^16 fits 64 bits.
  int64_t largest = 0;
  for (int64_t w : best.weight) largest = absValue(w) > largest ? absValue(w) : largest;
  unsigned s = 0;
  while ((largest >> s) >= (int64_t(1) << 40)) ++s;
  out.sum = 0;
  for (int i = 0; i < 4; ++i) out.sum += out.weight[i] = shiftDown(best.weight[i], s);
  out.corner[0] = v;
  for (int i = 0; i < 3; ++i) out.corner[i + 1] = link.verts[link.tris[bestTri][i]];
  return out.sum > 0;
}

int64_t interpolate(const StarWeights* w, int64_t mean, const std::vector<uint16_t>& values,
                    unsigned comps, unsigned k, int64_t max) {
  if (!w) return mean;
  int64_t num = 0;
  for (int i = 0; i < 4; ++i) num += w->weight[i] * values[size_t(w->corner[i]) * comps + k];
  const int64_t x = split_detail::roundDiv(num, w->sum);
  return x < 0 ? 0 : x > max ? max : x;
}

}  // namespace tetspray
