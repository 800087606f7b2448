// Marking bits of stream versions 2 to 6 (docs/FORMAT.md §5): which vertices of a level are split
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
//
// Version 5 crosses that context with the vertex's boundary degree: the number of boundary
// triangles through it, in 6 classes (0: inside the mesh; <= 4, 5, 6, 7, >= 8). On a boundary
// vertex the star size says little, since it is at least as much the number of boundary
// neighbours as what the vertex absorbed: the boundary degree says that (a boundary vertex of a
// regular surface has 6; one that absorbed a boundary collapse has more), and boundary and inside
// vertices are split at different rates (the simplifier keeps the boundary longer). Version 5
// also codes no marking bit once the step has all its splits (the LOD chunk gives their number),
// so the vertices after the last split cost nothing. Measured on the shared meshes of >= 1,000
// vertices: the marking bits cost 9 - 11 % less (monkey 47,461 -> 43,221 bits).
//
// Both sides keep every vertex's boundary degree through the splits (updateBorderDegrees below,
// from the split's link and walk alone), so that the context costs no pass over a star.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/bit_model.h"
#include "decoder/refine.h"

namespace tetspray {

struct MarkModel {
  static constexpr unsigned kStarClasses = 8;
  static constexpr unsigned kAges = 3;
  static constexpr unsigned kBorderClasses = 6;
  // [age][star class][boundary-degree class]; versions 2 to 4 use boundary-degree class 0 only.
  BitModel bits[kAges][kStarClasses][kBorderClasses];

  // Star classes: < 12, 12-15, 16-19, 20-23, 24-27, 28-31, 32-39, >= 40 tets.
  static unsigned starClass(size_t tets) {
    if (tets >= 40) return 7;
    if (tets >= 32) return 6;
    return tets < 12 ? 0 : unsigned(tets / 4 - 2);
  }
  // Boundary-degree classes: 0 (inside), then <= 4, 5, 6, 7, >= 8 boundary triangles.
  static unsigned borderClass(unsigned degree) {
    if (degree == 0) return 0;
    return degree <= 4 ? 1 : degree >= 8 ? 5 : degree - 3;
  }
};

// What the marking contexts need to know of each vertex: the step that created it and the last
// step that split it (0 for none; steps are numbered from 1).
struct MarkHistory {
  std::vector<uint32_t> createdIn, splitIn;
  std::vector<uint32_t> blockedIn;  // the step in which the vertex was blocked (exclusion)
  // Version 5: each vertex's boundary degree, the number of boundary triangles through it (filled
  // by initBorderDegrees before the first step).
  std::vector<uint32_t> borderDegree;
  bool borderReady = false;

  void resize(size_t vertices) {
    createdIn.resize(vertices, 0);
    splitIn.resize(vertices, 0);
    blockedIn.resize(vertices, 0);
    if (borderReady) borderDegree.resize(vertices, 0);
  }
  unsigned age(uint32_t v, uint32_t step) const {
    if (step > 1 && createdIn[v] == step - 1) return 1;
    if (step > 1 && splitIn[v] == step - 1) return 2;
    return 0;
  }
};

// The boundary degrees of every vertex of `mesh` (the base level), from its boundary triangles.
void initBorderDegrees(const RefineMesh& mesh, MarkHistory& h);

// Updates the boundary degrees after applySplit split v along `walk` into v and `created` (with
// link.side and link.walkPos as applySplit left them). Only v, created and the ends of an open
// walk change (decoder/model_marks.cpp says why).
void updateBorderDegrees(const Link& link, const Walk& walk, uint32_t v, uint32_t created,
                         MarkHistory& h);

// borderClass: version 5's MarkModel::borderClass() of the vertex, 0 in versions 2 to 4.
template <class C>
uint32_t codeMark(C& c, MarkModel& m, unsigned age, size_t starTets, unsigned borderClass,
                  uint32_t marked) {
  return c.bit(m.bits[age][MarkModel::starClass(starTets)][borderClass], marked);
}

}  // namespace tetspray
