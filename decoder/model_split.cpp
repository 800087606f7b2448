// The tet of v's old star that a split's new vertex falls in, and its barycentric weights
// (decoder/model_split.h says why and which tet).
#include "decoder/model_split.h"

namespace tetspray {

namespace {

using split_detail::absValue;
using split_detail::shiftDown;

// det[a, b, c] of vectors below 2^19 in magnitude: minors below 2^39, the result below 2^61.
int64_t det3(const int64_t a[3], const int64_t b[3], const int64_t c[3]) {
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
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

// The weights of p (relative to v, like a, b, c) in the tet (v, a, b, c), made positive-volume.
// False for a flat tet.
bool barycentric(const int64_t a[3], const int64_t b[3], const int64_t c[3], const int64_t p[3],
                 Candidate& out) {
  int64_t pa[3], pb[3], pc[3];
  for (int k = 0; k < 3; ++k) pa[k] = a[k] - p[k], pb[k] = b[k] - p[k], pc[k] = c[k] - p[k];
  out.det = det3(a, b, c);
  if (out.det == 0) return false;
  // The four sub-tets with p in place of one corner; they sum to det exactly.
  out.weight[0] = det3(pa, pb, pc);
  out.weight[1] = det3(p, b, c);
  out.weight[2] = det3(a, p, c);
  out.weight[3] = det3(a, b, p);
  if (out.det < 0) {
    out.det = -out.det;
    for (int64_t& w : out.weight) w = -w;
  }
  return true;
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

bool starWeights(const Link& link, const std::vector<GridPoint>& q, uint32_t v, const GridPoint& p,
                 unsigned gridBits, StarWeights& out) {
  const unsigned shift = split_detail::gridShift(gridBits);
  auto relative = [&](const GridPoint& x, int64_t d[3]) {
    for (int k = 0; k < 3; ++k) d[k] = shiftDown(int64_t(x[k]) - int64_t(q[v][k]), shift);
  };
  int64_t rp[3];
  relative(p, rp);
  Candidate best{}, c{};
  size_t bestTri = link.tris.size();
  // Scans the triangles the new vertex took (took = 1) or the others; true once one holds p.
  auto scan = [&](bool took) {
    for (size_t t = 0; t < link.tris.size(); ++t) {
      if ((link.side[t] != 0) != took) continue;
      int64_t a[3], b[3], d[3];
      relative(q[link.verts[link.tris[t][0]]], a);
      relative(q[link.verts[link.tris[t][1]]], b);
      relative(q[link.verts[link.tris[t][2]]], d);
      if (!barycentric(a, b, d, rp, c)) continue;
      const bool inside = smallest(c) >= 0;
      if (inside || bestTri == link.tris.size() || fitsBetter(c, best)) best = c, bestTri = t;
      if (inside) return true;
    }
    return false;
  };
  // The triangles the new vertex took first: the one it falls in is nearly always among them.
  if (!scan(true)) scan(false);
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

}  // namespace tetspray
