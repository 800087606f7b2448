// Candidate orders of the version-2 skirt walk (decoder/model_walk.h explains why these).
#include "decoder/model_walk.h"

#include <algorithm>

#include "decoder/model_values.h"
#include "decoder/orient.h"

namespace tetspray {

namespace {

unsigned bitsOf(uint64_t x) {
  unsigned k = 0;
  for (; x; x >>= 1) ++k;
  return k;
}

// x / 2^shift, rounded toward zero as integer division is (the format's definition), by a shift
// of |x| (a division by a variable is the slowest instruction of the ranking; |x| < 2^62 here).
int64_t divPow2(int64_t x, unsigned shift) {
  return x < 0 ? -int64_t(uint64_t(-x) >> shift) : int64_t(uint64_t(x) >> shift);
}

// Geometry first: scores `list` so that the likeliest vertices of the ring of the edge (v, new)
// come first (ties by local number). After the collapse the split undoes, v's link holds the
// removed vertex's neighbours (the cap beyond it), v's own (beyond v) and, between them, the ring:
// vertices near the plane that bisects the edge and near its axis. A vertex y at height h above
// that plane and distance r from the axis, on an edge of length L, scores
//     h / r  +  (3/4) r / L,
// the tangent of its elevation seen from the edge's middle plus a penalty for lying far out.
// Measured on a Delaunay mesh of 10,000 points, this order costs 1.76 refinement bits per tet,
// against 1.92 for |h| alone and 2.40 for local order. It is computed in integers: the vectors
// are shifted down to 14 bits (the same shift for all candidates of the call, so that their
// scores compare), square roots are integer square roots, and the two terms are 16-bit fixed
// point.
// The largest |component| of the doubled offset 2 y - v - new of link vertex y from the edge's
// middle, for every link vertex (link.ringReach), and that of the doubled edge vector 2 (new - v)
// as the result: what the shift of any candidate list is made of.
uint32_t measureRingReach(const Link& link, const WalkGeometry& g) {
  const std::vector<GridPoint>& q = *g.q;
  const GridPoint& pv = q[g.v];
  auto reach = [&](int64_t x, int64_t r) { return std::max(r, x < 0 ? -x : x); };
  int64_t edge = 0;
  for (int k = 0; k < 3; ++k) edge = reach(2 * (int64_t(g.created[k]) - int64_t(pv[k])), edge);
  link.ringReach.resize(link.size());
  for (uint32_t x = 0; x < link.size(); ++x) {
    const GridPoint& p = q[link.verts[x]];
    int64_t r = 0;
    for (int k = 0; k < 3; ++k)
      r = reach(2 * int64_t(p[k]) - int64_t(pv[k]) - int64_t(g.created[k]), r);
    link.ringReach[x] = uint32_t(r);  // < 2^26 on a grid of up to 24 bits
  }
  return uint32_t(edge);
}

constexpr unsigned kRingBits = 14;  // the ranking's vectors are shifted down to this many bits

void rankByRing(const Link& link, const WalkGeometry& g, const std::vector<uint32_t>& list) {
  std::vector<uint64_t>& scratch = link.scores;
  if (scratch.size() < link.size()) scratch.resize(link.size());
  // With one candidate (often so once the orientation tests have run) there is nothing to rank:
  // its score is never compared, so it is left as it is.
  if (list.size() <= 1) return;
  const std::vector<GridPoint>& q = *g.q;
  const GridPoint& pv = q[g.v];
  // Twice the offsets from the edge's middle, so that they stay integers.
  auto offset = [&](const GridPoint& p, int k) {
    return 2 * int64_t(p[k]) - int64_t(pv[k]) - int64_t(g.created[k]);
  };
  // The shift of this list (none at all when the whole link fits, as rankStart found out).
  unsigned shift = 0;
  if (!link.ringUnshifted) {
    uint32_t reach = link.edgeReach;
    for (uint32_t x : list) reach = std::max(reach, link.ringReach[x]);
    const unsigned bits = bitsOf(reach);
    shift = bits > kRingBits ? bits - kRingBits : 0;
  }
  int64_t d[3];
  for (int k = 0; k < 3; ++k) d[k] = divPow2(2 * (int64_t(g.created[k]) - int64_t(pv[k])), shift);
  const int64_t dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  // A vertex's score depends only on the walk's edge (v, new) and the shift, so the scores of
  // the start list are reused by the steps (which nearly always have the same shift).
  std::vector<uint16_t>& known = link.ringShift;
  for (uint32_t x : list) {
    if (known[x] == shift + 1) continue;
    known[x] = uint16_t(shift + 1);
    int64_t y[3];
    const GridPoint& p = q[link.verts[x]];
    if (shift == 0) {  // the common case, without the shifts' sign tests
      for (int k = 0; k < 3; ++k) y[k] = offset(p, k);
    } else {
      for (int k = 0; k < 3; ++k) y[k] = divPow2(offset(p, k), shift);
    }
    const int64_t dot = y[0] * d[0] + y[1] * d[1] + y[2] * d[2];  // h L
    const int64_t yy = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
    const int64_t rl2 = yy * dd - dot * dot;  // (r L)^2, < 2^60 with 15-bit components
    const uint64_t rl = isqrt64(uint64_t(rl2 > 0 ? rl2 : 0));
    const uint64_t h = uint64_t(dot < 0 ? -dot : dot);
    const uint64_t elevation = (h << 16) / (rl ? rl : 1);
    const uint64_t spread = dd ? (rl << 16) / uint64_t(dd) : 0;
    scratch[x] = elevation + (3 * spread >> 2);
  }
}

// The vertex of triangle t that is neither a nor b, where a -> b or b -> a is an edge of t (the
// triangle was found by that edge): the three are distinct, so the others cancel out of the
// exclusive or (no branch to mispredict in the fan loops).
uint32_t third(const Link& link, uint32_t t, uint32_t a, uint32_t b) {
  const auto& tri = link.tris[t];
  return tri[0] ^ tri[1] ^ tri[2] ^ a ^ b;
}

// Scores the list in its present order (walk first, where the order is the ranking).
void scoreInOrder(const std::vector<uint32_t>& list, std::vector<uint64_t>& scores, uint32_t d) {
  if (scores.size() < d) scores.resize(d);
  for (uint32_t i = 0; i < list.size(); ++i) scores[list[i]] = i;
}

// Walk first: the neighbours of x in the order met turning left from the edge prev -> x (the
// fan (prev, x, y1), (y1, x, y2), ... of triangles left of the walk), then the rest in local order.
void rankByTurn(const Link& link, uint32_t prev, uint32_t x, std::vector<uint32_t>& list) {
  std::vector<uint32_t>& order = link.stack;
  order.clear();
  uint32_t y = prev;
  for (uint32_t guard = 0; guard <= link.size(); ++guard) {
    const uint32_t t = link.triangleWith(y, x);
    if (t == kNone) break;
    y = third(link, t, x, y);
    if (y == prev || y == kNone) break;
    order.push_back(y);
  }
  // `list` is ascending; stable-partition it into the turning order, then the others: those
  // move, in order, to the back, and the front is refilled from `order`. turnPos is all kNone
  // between calls (entries set here are reset below), so that a step costs O(degree), not
  // O(link size), and no sort (and no sort's buffer) is needed.
  std::vector<uint32_t>& pos = link.turnPos;
  if (pos.size() != link.size()) pos.assign(link.size(), kNone);
  constexpr uint32_t kListed = 0x80000000u;  // marks a turning-order vertex that is in `list`
  for (uint32_t i = 0; i < order.size(); ++i)
    if (pos[order[i]] == kNone) pos[order[i]] = i;
  size_t front = list.size();
  for (size_t i = list.size(); i-- > 0;) {
    if (pos[list[i]] == kNone)
      list[--front] = list[i];
    else
      pos[list[i]] |= kListed;
  }
  size_t j = 0;
  for (uint32_t i = 0; i < order.size() && j < front; ++i)
    if (pos[order[i]] == (i | kListed)) list[j++] = order[i];
  for (uint32_t y : order) pos[y] = kNone;
}

}  // namespace

void rankStart(const Link& link, bool open, const WalkGeometry* g, std::vector<uint32_t>& out) {
  WalkCoding coding;
  coding.openStartOnBorder = true;
  startChoices(link, open, coding, out);
  if (g) {  // a new walk: nothing asked or scored yet
    link.relabelMemo.assign(link.tris.size(), 0);
    link.ringShift.assign(link.size(), 0);
    link.edgeReach = measureRingReach(link, *g);
    uint32_t reach = link.edgeReach;
    for (uint32_t r : link.ringReach) reach = std::max(reach, r);
    link.ringUnshifted = bitsOf(reach) <= kRingBits;
  }
  if (g)
    rankByRing(link, *g, out);
  else
    scoreInOrder(out, link.scores, link.size());
}

void rankSteps(const Link& link, const Walk& walk, const WalkGeometry* g,
               std::vector<uint32_t>& out) {
  WalkCoding coding;
  coding.pruneVisited = true;
  walkChoices(link, walk, coding, out);
  const uint32_t x = walk.verts.back();
  if (g) {
    // Each step x -> y makes the tet (new, y, x, v): it must be positive.
    const std::vector<GridPoint>& q = *g->q;
    const GridPoint& px = q[link.verts[x]];
    const GridPoint& pv = q[g->v];
    // And every triangle left of the walk goes to the new vertex: its tet, with v replaced by the
    // new vertex, must stay positive (the new vertex on v's side of the triangle). Past the first
    // step, the triangles left of x are the fan met turning left from the edge the walk came in
    // by, up to the edge it leaves by; so once that fan meets a triangle that could not be
    // relabelled, every vertex after it in the fan is impossible.
    // The new vertex is fixed for the whole walk, so each triangle's answer is kept
    // (relabelMemo: 0 not asked yet, 1 relabels, 2 does not; reset by rankStart).
    std::vector<uint16_t>& memo = link.relabelMemo;
    auto relabels = [&](uint32_t t) {
      if (!memo[t]) {
        const auto& tri = link.tris[t];
        memo[t] = orient3dExact(q[link.verts[tri[0]]], q[link.verts[tri[1]]], q[link.verts[tri[2]]],
                                g->created) < 0
                      ? 1
                      : 2;
      }
      return memo[t] == 1;
    };
    const OrientWithFixedACD<GridPoint> newTet(g->created, px, pv);  // (new, y, x, v)
    auto impossible = [&](uint32_t y) {
      if (newTet(q[link.verts[y]]) <= 0) return true;
      const uint32_t t = link.triangleWith(x, y);
      return t != kNone && !relabels(t);
    };
    out.erase(std::remove_if(out.begin(), out.end(), impossible), out.end());
    // The fan test only when it could still choose between candidates (it never drops the true
    // one, so a list of one stays as it is).
    if (out.size() >= 2 && walk.verts.size() >= 2) {
      std::vector<uint32_t>& beyond = link.stack;  // fan vertices past a bad triangle
      beyond.clear();
      const uint32_t prev = walk.verts[walk.verts.size() - 2];
      bool bad = false;
      uint32_t y = prev;
      for (uint32_t guard = 0; guard <= link.size(); ++guard) {
        const uint32_t t = link.triangleWith(y, x);
        if (t == kNone) break;
        bad = bad || !relabels(t);
        y = third(link, t, x, y);
        if (y == prev || y == kNone) break;
        if (bad) beyond.push_back(y);
      }
      std::vector<uint32_t>& excluded = link.turnPos;  // all kNone between uses
      if (excluded.size() != link.size()) excluded.assign(link.size(), kNone);
      for (uint32_t z : beyond) excluded[z] = 0;
      out.erase(
          std::remove_if(out.begin(), out.end(), [&](uint32_t z) { return excluded[z] != kNone; }),
          out.end());
      for (uint32_t z : beyond) excluded[z] = kNone;
    }
    rankByRing(link, *g, out);
    return;
  }
  if (walk.verts.size() >= 2) rankByTurn(link, walk.verts[walk.verts.size() - 2], x, out);
  scoreInOrder(out, link.scores, link.size());
}

}  // namespace tetspray
