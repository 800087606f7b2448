// Skirt walks of stream versions 2 to 6 (docs/FORMAT.md §6): the open/closed bit, the start
// vertex, every step and the stop bits of an open walk, each context-modelled.
//
// Candidate order. Every choice is coded as a rank in an ordered candidate list (RankModel in
// decoder/model_integers.h), so the better the order, the cheaper the walk:
//  - geometry first (header flag 4): the new vertex's position is known before its walk. The
//    walk runs around the edge (v, new) (its vertices are the link of that edge), and each walk
//    edge x -> y makes the tet (new, y, x, v), which must be positive (§6.5). So a step candidate
//    y after x is dropped unless orient3dExact(new, y, x, v) > 0 — the true walk never needs it
//    — and the rest, like the start candidates, are ranked by their distance from the plane that
//    bisects the edge (v, new), computed as |d(y, new)^2 - d(y, v)^2| (ties by local number):
//    the ring of the edge lies between the removed vertex's cap and v's side of the link.
//    An open walk's stop bit is not sent when no candidate would continue it.
//  - walk first (flag clear): no geometry is known. The start candidates keep local order; a step
//    after the first lists the neighbours of the walk's last vertex x in the order met turning
//    left from the edge it came in by (the new vertex's triangles lie left of the walk, so the
//    walk bends around them), then any not met (beyond a border) in local order.
// A closed walk may start anywhere on its cycle; the encoder starts it at the vertex of best rank.
//
// Contexts: the open bit 1 model (version 5: 40, by v's boundary degree in the 5 classes of a
// boundary vertex, decoder/model_marks.h, crossed with its star size in 8, both as for the marks:
// a vertex that absorbed a boundary collapse has more boundary triangles than its star size
// implies, and its new vertex is then on the boundary; 0.09 - 0.12 bits per vertex less on the
// shared meshes of >= 1,000 vertices, 31 - 38 % of the open bits); the start rank 2 (open or
// closed walk); a step rank 6 (first step, later step of a closed walk of 3 or more vertices,
// which may close; open or closed); the stop bit 2 (walk of 2 vertices or longer).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "decoder/model_integers.h"
#include "decoder/refine.h"
#include "decoder/sort.h"

namespace tetspray {

using GridPoint = std::array<uint32_t, 3>;

// The positions a geometry-first walk is ranked with: every existing vertex's, the split vertex
// v (global number) and the new vertex's.
struct WalkGeometry {
  const std::vector<GridPoint>* q = nullptr;
  uint32_t v = 0;
  GridPoint created{};
};

struct WalkModel {
  // The open bit: [boundary-degree class][star class] in version 5 (decoder/model_marks.h), [0][0]
  // in versions 2 to 4.
  BitModel open[6][8];
  RankModel start[2];
  RankModel step[18];
  BitModel stop[2];
};

// Where the costs of each kind of walk symbol go (CostMeter sinks; null: not counted).
struct WalkSinks {
  uint64_t *open = nullptr, *start = nullptr, *step = nullptr, *stop = nullptr;
};

// The candidate lists (decoder/model_walk.cpp), each candidate x scored in scores[x] (link.scores):
// the candidates ranked by (score, local number) ascending are the list in rank order. The list
// itself is left unsorted: the decoder needs only the candidate of the rank it reads, the encoder
// only the rank of the candidate it writes, and a sort at every step would cost more than both.
void rankStart(const Link& link, bool open, const WalkGeometry* g, std::vector<uint32_t>& out);
void rankSteps(const Link& link, const Walk& walk, const WalkGeometry* g,
               std::vector<uint32_t>& out);

namespace walk_detail {
struct ByScore {
  const std::vector<uint64_t>& scores;
  bool operator()(uint32_t a, uint32_t b) const {
    return scores[a] != scores[b] ? scores[a] < scores[b] : a < b;
  }
};
// The rank of x among the candidates, or list.size() if it is not one.
inline uint32_t rankOf(const std::vector<uint32_t>& list, const std::vector<uint64_t>& scores,
                       uint32_t x) {
  const ByScore less{scores};
  uint32_t before = 0;
  bool found = false;
  for (uint32_t y : list) {
    found = found || y == x;
    before += less(y, x);
  }
  return found ? before : uint32_t(list.size());
}
// The candidate of rank r < list.size() (reorders the list).
inline uint32_t ofRank(std::vector<uint32_t>& list, const std::vector<uint64_t>& scores,
                       uint32_t r) {
  const ByScore less{scores};
  if (r == 0) return *std::min_element(list.begin(), list.end(), less);
  return nthElement(list.begin(), list.end(), r, less);
}
}  // namespace walk_detail

// Codes a walk on `link`. Decoding (truth == nullptr) fills `walk`; encoding codes *truth (and
// leaves the walk as coded, which for a closed walk may start elsewhere on the same cycle).
// codedOpen: the open bit if the caller coded it already (version 4, geometry first), else -1.
// False on an invalid code (decoding) or a walk the model cannot express (encoding: a bug).
template <class C>
bool codeWalk(C& c, WalkModel& m, const Link& link, const WalkGeometry* g, Walk& walk,
              const Walk* truth, const WalkSinks& sinks, int codedOpen = -1) {
  using walk_detail::ofRank;
  using walk_detail::rankOf;
  std::vector<uint32_t>& list = link.choices;
  std::vector<uint64_t>& scratch = link.scores;
  uint32_t open = codedOpen > 0 ? 1u : 0u;
  if (link.open && codedOpen < 0) {
    c.cost.sink = sinks.open;
    open = c.bit(m.open[0][0], truth && truth->open ? 1u : 0u);
  }
  walk.reset(link.size(), open != 0);
  rankStart(link, open != 0, g, list);
  if (list.empty()) return false;
  // Encoding: the truth's vertex of best rank starts a closed walk.
  uint32_t target = 0, rot = 0;
  const size_t n = truth ? truth->verts.size() : 0;
  if (truth) {
    target = uint32_t(list.size());
    for (size_t i = 0; i < n; ++i) {
      const uint32_t r = rankOf(list, scratch, truth->verts[i]);
      if (r < target && (i == 0 || !truth->open)) target = r, rot = uint32_t(i);
    }
    if (target == list.size()) return false;
  }
  c.cost.sink = sinks.start;
  const uint32_t s = codeRank(c, m.start[open], uint32_t(list.size()), target);
  if (!c.ok() || s >= list.size()) return false;
  walk.push(ofRank(list, scratch, s));
  for (size_t i = 1;; ++i) {
    rankSteps(link, walk, g, list);
    const size_t len = walk.verts.size();
    if (list.empty()) return false;
    const bool closing = !walk.open && len >= 3;
    const unsigned many = list.size() <= 2 ? 0u : list.size() == 3 ? 1u : 2u;
    const unsigned ctx = (len == 1 ? 0u : closing ? 2u : 1u) + 3u * open + 6u * many;
    if (truth) {
      const uint32_t next = i < n ? truth->verts[(rot + i) % n] : truth->verts[rot];
      target = rankOf(list, scratch, next);
      if (target == list.size()) return false;
    }
    c.cost.sink = sinks.step;
    const uint32_t r = codeRank(c, m.step[ctx], uint32_t(list.size()), target);
    if (!c.ok() || r >= list.size()) return false;
    const uint32_t next = ofRank(list, scratch, r);
    if (!walk.open && next == walk.verts[0]) break;  // the cycle closed (only offered at len >= 3)
    if (walk.contains(next)) return false;
    walk.push(next);
    if (walk.verts.size() > link.size()) return false;
    if (!walk.open || !link.onBorder[next]) continue;
    // An open walk may stop at a border vertex; no bit when it could not go on.
    rankSteps(link, walk, g, list);
    uint32_t stop = 1;
    if (!list.empty()) {
      c.cost.sink = sinks.stop;
      stop = c.bit(m.stop[walk.verts.size() > 2 ? 1 : 0], truth && i + 1 == n ? 1u : 0u);
      if (!c.ok()) return false;
    }
    if (stop) break;
  }
  if (walk.open && !link.onBorder[walk.verts[0]]) return false;
  if (truth && walk.verts.size() != n) return false;
  return true;
}

}  // namespace tetspray
