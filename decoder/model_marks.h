// Marking bits of stream versions 2 to 4 (docs/FORMAT.md §5): which vertices of a level are split
// in the next step (paper section 4.2, Algorithm 3).
//
// Exclusion. The encoder builds each batch under the paper's requirement 1 (section 4.2): the
// stars of the two endpoints of different collapses share no tet. Seen from the decoder, which
// visits the vertices in increasing number and splits the marked ones at once, a vertex that is a
// neighbour of a vertex split earlier in this step, or of that split's new vertex, therefore
// cannot be marked: it costs no bit. The decoder blocks those neighbours after each split.
//
// Context of the other marking bits: the vertex's star size (number of tets, in 8 classes; a vertex
// that absorbed a collapse has a larger star than its neighbours), crossed with its age: whether it
// was created by the previous step, split by it, or neither (3 classes). 24 adaptive bits in all.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/bit_model.h"

namespace tetspray {

struct MarkModel {
  static constexpr unsigned kStarClasses = 8;
  static constexpr unsigned kAges = 3;
  BitModel bits[kAges][kStarClasses];

  // Star classes: < 12, 12-15, 16-19, 20-23, 24-27, 28-31, 32-39, >= 40 tets.
  static unsigned starClass(size_t tets) {
    if (tets >= 40) return 7;
    if (tets >= 32) return 6;
    return tets < 12 ? 0 : unsigned(tets / 4 - 2);
  }
};

// What the marking contexts need to know of each vertex: the step that created it and the last
// step that split it (0 for none; steps are numbered from 1).
struct MarkHistory {
  std::vector<uint32_t> createdIn, splitIn;
  std::vector<uint32_t> blockedIn;  // the step in which the vertex was blocked (exclusion)

  void resize(size_t vertices) {
    createdIn.resize(vertices, 0);
    splitIn.resize(vertices, 0);
    blockedIn.resize(vertices, 0);
  }
  unsigned age(uint32_t v, uint32_t step) const {
    if (step > 1 && createdIn[v] == step - 1) return 1;
    if (step > 1 && splitIn[v] == step - 1) return 2;
    return 0;
  }
};

template <class C>
uint32_t codeMark(C& c, MarkModel& m, unsigned age, size_t starTets, uint32_t marked) {
  return c.bit(m.bits[age][MarkModel::starClass(starTets)], marked);
}

}  // namespace tetspray
