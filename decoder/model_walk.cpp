// Candidate orders of the version-2 skirt walk (decoder/model_walk.h explains why these).
#include "decoder/model_walk.h"

#include <algorithm>

#include "decoder/orient.h"

namespace tetspray {

namespace {

uint64_t distance2(const GridPoint& a, const GridPoint& b) {
  uint64_t s = 0;
  for (int k = 0; k < 3; ++k) {
    const int64_t d = int64_t(a[k]) - int64_t(b[k]);
    s += uint64_t(d * d);  // < 2^48 each: coordinates have at most 24 bits
  }
  return s;
}

// Sorts `list` by |d(x, new)^2 - d(x, v)^2|, the distance from the plane that bisects the edge
// (v, new) (times twice the edge's length), ties by local number. After the collapse that the
// split undoes, v's link holds the removed vertex's neighbours (the cap beyond it, nearest to it),
// v's own (beyond v) and, between them, the ring of the edge: the vertices about as near to one
// end as to the other. Measured on the shared meshes this order puts the true start first 45 % of
// the time, against 27 % for the distance to the new vertex alone.
void rankByDistance(const Link& link, const WalkGeometry& g, std::vector<uint32_t>& list,
                    std::vector<uint64_t>& scratch) {
  const std::vector<GridPoint>& q = *g.q;
  scratch.resize(link.size());
  const GridPoint& pv = q[g.v];
  for (uint32_t x : list) {
    const GridPoint& p = q[link.verts[x]];
    const int64_t diff = int64_t(distance2(p, g.created)) - int64_t(distance2(p, pv));
    scratch[x] = uint64_t(diff < 0 ? -diff : diff);
  }
  std::sort(list.begin(), list.end(), [&](uint32_t a, uint32_t b) {
    return scratch[a] != scratch[b] ? scratch[a] < scratch[b] : a < b;
  });
}

// The vertex of triangle t that is neither a nor b.
uint32_t third(const Link& link, uint32_t t, uint32_t a, uint32_t b) {
  for (uint32_t x : link.tris[t])
    if (x != a && x != b) return x;
  return kNone;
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
  // `list` is ascending; stable-partition it into the turning order, then the others.
  // turnPos is all kNone between calls (entries set here are reset below), so that a step costs
  // O(degree), not O(link size).
  std::vector<uint32_t>& pos = link.turnPos;
  if (pos.size() != link.size()) pos.assign(link.size(), kNone);
  for (uint32_t i = 0; i < order.size(); ++i)
    if (pos[order[i]] == kNone) pos[order[i]] = i;
  std::stable_sort(list.begin(), list.end(),
                   [&](uint32_t a, uint32_t b) { return pos[a] < pos[b]; });
  for (uint32_t y : order) pos[y] = kNone;
}

}  // namespace

void rankStart(const Link& link, bool open, const WalkGeometry* g, std::vector<uint32_t>& out) {
  WalkCoding coding;
  coding.openStartOnBorder = true;
  startChoices(link, open, coding, out);
  if (g) rankByDistance(link, *g, out, link.scores);
}

void rankSteps(const Link& link, const Walk& walk, const WalkGeometry* g,
               std::vector<uint32_t>& out, std::vector<uint64_t>& scratch) {
  WalkCoding coding;
  coding.pruneVisited = true;
  walkChoices(link, walk, coding, out);
  const uint32_t x = walk.verts.back();
  if (g) {
    // Each step x -> y makes the tet (new, y, x, v): it must be positive.
    const std::vector<GridPoint>& q = *g->q;
    const GridPoint& px = q[link.verts[x]];
    const GridPoint& pv = q[g->v];
    out.erase(std::remove_if(out.begin(), out.end(),
                             [&](uint32_t y) {
                               return orient3dExact(g->created, q[link.verts[y]], px, pv) <= 0;
                             }),
              out.end());
    rankByDistance(link, *g, out, scratch);
    return;
  }
  if (walk.verts.size() >= 2) rankByTurn(link, walk.verts[walk.verts.size() - 2], x, out);
}

}  // namespace tetspray
