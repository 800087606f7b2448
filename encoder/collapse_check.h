// Which half-edge collapses keep a level valid and its splits codable (paper section 4.2):
//  - geometric validity: every tet the collapse changes keeps a strictly positive volume, decided
//    exactly on the quantized integer coordinates the decoder will have;
//  - the links of both vertices are 2-manifolds (a sphere inside, a disc on the boundary), so that
//    the split is codable as a skirt walk (docs/FORMAT.md section 6.1);
//  - requirements 2 and 3 of section 4.2 (common vertices of v1 and v2 span faces with the edge,
//    common edges span tets with it), with the boundary closed by a virtual vertex joined to every
//    boundary face, which makes them the link condition of Dey et al. for vertices and edges; and
//    optionally its triangle part (no triangle in both vertex links).
// Requirement 1 (which collapses may share a batch) is the batch builder's business.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "encoder/collapse_mesh.h"

namespace tetspray {

class CollapseCheck {
 public:
  CollapseCheck(const CollapseMesh& mesh, const std::vector<std::array<int32_t, 3>>& q);

  // Every tet of v2's star that survives keeps a positive volume with v2 moved onto v1.
  bool staysPositive(uint32_t v2, uint32_t v1) const;
  // v's link is a sphere or a disc (remembered until forget(v)).
  bool manifold(uint32_t v);
  // Requirements 2 and 3; with `triangles`, also no triangle in both links.
  bool linkCondition(uint32_t v1, uint32_t v2, bool triangles);
  // All of the above.
  bool valid(uint32_t v2, uint32_t v1, bool triangles) {
    return staysPositive(v2, v1) && manifold(v1) && manifold(v2) &&
           linkCondition(v1, v2, triangles);
  }

  // The star of v changed: its link must be looked at again.
  void forget(uint32_t v) { manifoldState_[v] = 0; }

 private:
  void gatherStar(uint32_t v2) const;
  bool manifoldLink(uint32_t v) const;
  uint32_t numberLink(uint32_t v) const;
  void groupArcs(uint32_t n) const;
  bool linkConnected(uint32_t n) const;
  void linkOf(uint32_t v, std::vector<uint32_t>& verts, std::vector<uint64_t>& edges) const;
  bool sharedLinkTriangle(uint32_t v1, uint32_t v2) const;

  const CollapseMesh& mesh_;
  const std::vector<std::array<int32_t, 3>>& q_;
  std::vector<uint8_t> manifoldState_;  // 0 unknown, 1 manifold link, 2 not
  // Scratch space, reused to keep allocation out of the inner loops.
  std::vector<uint32_t> lv1_, lv2_, lev_;
  std::vector<uint64_t> le1_, le2_, lee_;
  mutable std::vector<std::pair<uint64_t, uint32_t>> keys_;
  // staysPositive()'s copy of a tet of v2's star: its vertices, their positions, v2's slot.
  struct StarTet {
    Tet tet;
    std::array<std::array<int32_t, 3>, 4> p;
    int slot = 0;
  };
  mutable std::vector<StarTet> starTets_;
  mutable uint32_t starOf_ = kNone;  // the vertex starTets_ holds the star of
  mutable uint64_t starAt_ = 0;      // mesh_.collapses() when it was gathered
  // manifoldLink() works on the link in its own numbering (numberLink()), which turns its
  // lookups into array reads instead of searches in sorted lists.
  mutable std::vector<std::pair<uint32_t, uint32_t>> localOf_;  // (stamp, link number) per vertex
  mutable uint32_t localStamp_ = 0;
  mutable std::vector<Tri> linkTris_;
  mutable std::vector<uint32_t> arcStart_, arcFill_, arcAt_, fanOwner_;
  mutable std::vector<std::array<uint32_t, 2>> arcs_;
  mutable std::vector<uint8_t> arcHit_;
};

}  // namespace tetspray
