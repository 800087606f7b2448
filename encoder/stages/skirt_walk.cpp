// The skirt walk that undoes a collapse (docs/FORMAT.md §6), as the LOD writer codes it.
#include <algorithm>
#include <stdexcept>

#include "encoder/stages/stages.h"

namespace tetspray::stages {

// The walk for a collapse: the link's cut edges, directed so that the removed vertex's side is on
// their left (see Walk in decoder/refine.h), chained from start to end.
Walk walkFor(const Link& link, const Collapse& c, const std::vector<uint32_t>& toInput) {
  const uint32_t d = link.size();
  std::vector<uint32_t> orig(d);
  for (uint32_t i = 0; i < d; ++i) orig[i] = toInput[link.verts[i]];
  std::vector<uint8_t> removedSide(link.tris.size(), 0);
  for (size_t t = 0; t < link.tris.size(); ++t) {
    Tri k{orig[link.tris[t][0]], orig[link.tris[t][1]], orig[link.tris[t][2]]};
    std::sort(k.begin(), k.end());
    removedSide[t] = std::binary_search(c.removedSide.begin(), c.removedSide.end(), k);
  }
  std::vector<uint32_t> next(d, kNone), prev(d, kNone);
  size_t found = 0;
  for (uint32_t a = 0; a < d; ++a)
    for (uint32_t i = link.nbrStart[a]; i < link.nbrStart[a + 1]; ++i) {
      const uint32_t b = link.nbrs[i];
      if (b < a) continue;
      Edge e{std::min(orig[a], orig[b]), std::max(orig[a], orig[b])};
      if (!std::binary_search(c.cut.begin(), c.cut.end(), e)) continue;
      ++found;
      const uint32_t left = link.triangleWith(a, b), right = link.triangleWith(b, a);
      bool forward;
      if (left != kNone && removedSide[left])
        forward = true;
      else if (right != kNone && removedSide[right])
        forward = false;
      else
        forward = left == kNone;  // the removed side is empty: leave the outside on the left
      const uint32_t x = forward ? a : b, y = forward ? b : a;
      if (next[x] != kNone || prev[y] != kNone)
        throw std::logic_error("tetspray encoder: the skirt is not a simple walk");
      next[x] = y;
      prev[y] = x;
    }
  if (found != c.cut.size() || found == 0)
    throw std::logic_error("tetspray encoder: skirt edges missing from the link");
  Walk w;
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
  return w;
}

}  // namespace tetspray::stages
