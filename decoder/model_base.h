// The base mesh of stream versions 2 to 6 (docs/FORMAT.md §4.1): connectivity as a sorted list of
// sorted vertex quadruples, delta-coded; positions and fields predicted along the vertex order.
//
// Connectivity. Both sides bring the base tets to a canonical form: each tet's vertices in
// increasing order (a < b < c < d), the tets in increasing lexicographic order. The encoder
// numbers the base vertices in breadth-first order of the base mesh (encoder/number_vertices.cpp),
// so the vertices of a tet have close numbers and consecutive tets share vertices. A tet is then
//   a - a_prev                      (IntModel "a")
//   if it is 0:  b - b_prev          ("same a"),   else b - a - 1 ("b")
//   if both 0:   c - c_prev          ("same ab"),  else c - b - 1 ("c")
//   if all 0:    d - d_prev - 1      ("same abc"), else d - c - 1 ("d")
// with a_prev = b_prev = c_prev = d_prev = 0 before the first tet, whose a is coded from 0 with the
// "a" model and the rest as if a changed. The orientation is not sent: once the positions are
// known, a tet whose quadruple is negatively oriented swaps its last two vertices (a valid base
// has no flat tet; a flat one makes the stream invalid).
//
// Positions and fields: vertex i is predicted from its neighbours j < i in the base mesh
// (decoder/model_values.h), or, with none, from vertex i - 1 (vertex 0: from the middle of the
// grid, or of the field's range).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "decoder/mesh.h"
#include "decoder/model_values.h"
#include "decoder/sort.h"

namespace tetspray {

struct BaseModel {
  IntModel a, sameA, b, sameAB, c, sameABC, d;
};

// Sorts each tet's vertices and the tets themselves.
inline void canonicalBaseTets(std::vector<Tet>& tets) {
  for (Tet& t : tets) sortAscending(t.begin(), t.end());
  sortAscending(tets.begin(), tets.end());
}

// Codes `count` canonical tets on `vertices` vertices. Decoding resizes `tets`; false when a
// decoded tet names a vertex >= vertices (by construction its vertices ascend and the list is
// strictly increasing, so no tet repeats a vertex and no tet repeats).
template <class C>
bool codeBaseTets(C& c, BaseModel& m, uint32_t vertices, uint32_t count, std::vector<Tet>& tets) {
  tets.resize(count);
  Tet prev{0, 0, 0, 0};
  for (uint32_t i = 0; i < count; ++i) {
    const Tet& t = tets[i];  // the encoder's tet; overwritten when decoding
    Tet out;
    const uint32_t da = codeUnsigned(c, m.a, t[0] - prev[0]);
    out[0] = prev[0] + da;
    bool same = da == 0 && i > 0;
    uint32_t db = codeUnsigned(c, same ? m.sameA : m.b, same ? t[1] - prev[1] : t[1] - t[0] - 1);
    out[1] = same ? prev[1] + db : out[0] + 1 + db;
    same = same && db == 0;
    uint32_t dc = codeUnsigned(c, same ? m.sameAB : m.c, same ? t[2] - prev[2] : t[2] - t[1] - 1);
    out[2] = same ? prev[2] + dc : out[1] + 1 + dc;
    same = same && dc == 0;
    uint32_t dd =
        codeUnsigned(c, same ? m.sameABC : m.d, same ? t[3] - prev[3] - 1 : t[3] - t[2] - 1);
    out[3] = same ? prev[3] + 1 + dd : out[2] + 1 + dd;
    if (!c.ok()) return false;
    for (uint32_t x : out)
      if (x >= vertices || x < out[0]) return false;  // also catches a wrapped sum
    if (out[1] <= out[0] || out[2] <= out[1] || out[3] <= out[2]) return false;
    tets[i] = out;
    prev = out;
  }
  return true;
}

// Vertex adjacency of the base mesh, neighbours j < i of each vertex i: lower[start[i] ..
// start[i + 1]), ascending.
struct LowerNeighbours {
  std::vector<uint32_t> start, lower;
  void build(const std::vector<Tet>& tets, uint32_t vertices) {
    // Each pair (i, j) as the integer (i << 32) | j, so that sorting orders them by i, then j.
    std::vector<uint64_t> pairs;
    pairs.reserve(tets.size() * 6);
    for (const Tet& t : tets)
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          if (t[j] < t[i]) pairs.push_back(uint64_t(t[i]) << 32 | t[j]);
    sortAscending(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    start.assign(size_t(vertices) + 1, 0);
    for (uint64_t p : pairs) ++start[uint32_t(p >> 32) + 1];
    for (uint32_t i = 0; i < vertices; ++i) start[i + 1] += start[i];
    lower.resize(pairs.size());
    for (size_t k = 0; k < pairs.size(); ++k) lower[k] = uint32_t(pairs[k]);
  }
  const uint32_t* of(uint32_t i) const { return lower.data() + start[i]; }
  size_t count(uint32_t i) const { return start[i + 1] - start[i]; }
};

}  // namespace tetspray
