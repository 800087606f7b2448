// The skirt walk that undoes a collapse (docs/FORMAT.md §6), as the LOD writer codes it.
#include <algorithm>
#include <stdexcept>

#include "encoder/stages/stages.h"

namespace tetspray::stages {

// The walk for a collapse: the link's cut edges, directed so that the removed vertex's side is on
// their left (see Walk in decoder/refine.h), chained from start to end. The cut's vertices are
// looked up in the link (whose vertices are the decoder's, ascending) rather than every link edge
// in the cut: a cut has a handful of edges, a link some forty.
void walkFor(const Link& link, const Collapse& c, const std::vector<uint32_t>& toInput,
             const std::vector<uint32_t>& toDecoder, Walk& w) {
  const uint32_t d = link.size();
  auto local = [&](uint32_t input) {
    const auto it = std::lower_bound(link.verts.begin(), link.verts.end(), toDecoder[input]);
    if (it == link.verts.end() || toInput[*it] != input)
      throw std::logic_error("tetspray encoder: skirt edges missing from the link");
    return uint32_t(it - link.verts.begin());
  };
  auto removedSide = [&](uint32_t t) {
    Tri k{toInput[link.verts[link.tris[t][0]]], toInput[link.verts[link.tris[t][1]]],
          toInput[link.verts[link.tris[t][2]]]};
    std::sort(k.begin(), k.end());
    return std::binary_search(c.removedSide.begin(), c.removedSide.end(), k);
  };
  std::vector<uint32_t> next(d, kNone), prev(d, kNone);
  for (const Edge& e : c.cut) {
    uint32_t a = local(e[0]), b = local(e[1]);
    if (a > b) std::swap(a, b);  // the direction rule below reads an edge from its lower end
    if (!link.adjacent(a, b))
      throw std::logic_error("tetspray encoder: skirt edges missing from the link");
    const uint32_t left = link.triangleWith(a, b), right = link.triangleWith(b, a);
    bool forward;
    if (left != kNone && removedSide(left))
      forward = true;
    else if (right != kNone && removedSide(right))
      forward = false;
    else
      forward = left == kNone;  // the removed side is empty: leave the outside on the left
    const uint32_t x = forward ? a : b, y = forward ? b : a;
    if (next[x] != kNone || prev[y] != kNone)
      throw std::logic_error("tetspray encoder: the skirt is not a simple walk");
    next[x] = y;
    prev[y] = x;
  }
  const size_t found = c.cut.size();
  if (found == 0) throw std::logic_error("tetspray encoder: skirt edges missing from the link");
  w.verts.clear();
  w.onWalk.assign(d, 0);
  uint32_t start = kNone;
  for (uint32_t i = 0; i < d && start == kNone; ++i)
    if (next[i] != kNone && prev[i] == kNone) start = i;
  w.open = start != kNone;
  if (!w.open)
    for (uint32_t i = 0; i < d && start == kNone; ++i)
      if (next[i] != kNone) start = i;
  for (uint32_t x = start;;) {
    w.push(x);
    x = next[x];
    if (x == kNone || x == start) break;
    if (w.verts.size() > d) throw std::logic_error("tetspray encoder: skirt walk loops");
  }
  if ((w.open ? w.verts.size() - 1 : w.verts.size()) != found)
    throw std::logic_error("tetspray encoder: the skirt is not one walk");
}

}  // namespace tetspray::stages
