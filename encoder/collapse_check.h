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

// Numbers a few vertices 0, 1, ... (a vertex's neighbours, a link) in the order they are added,
// with a stamp per vertex slot so that starting afresh costs nothing.
class LocalNumbers {
 public:
  explicit LocalNumbers(size_t slots) : of_(slots) {}
  void clear();
  uint32_t add(uint32_t x) {
    std::pair<uint32_t, uint32_t>& l = of_[x];
    if (l.first != stamp_) l = {stamp_, size_++};
    return l.second;
  }
  uint32_t find(uint32_t x) const { return of_[x].first == stamp_ ? of_[x].second : kNone; }
  uint32_t size() const { return size_; }

 private:
  std::vector<std::pair<uint32_t, uint32_t>> of_;  // (stamp, number) per vertex slot
  uint32_t stamp_ = 0, size_ = 0;
};

// Pairs of numbers below n, as an n x n bit table.
class PairTable {
 public:
  void reset(uint32_t n) {
    words_ = (size_t(n) + 63) / 64;
    bits_.assign(size_t(n) * words_, 0);
  }
  void set(uint32_t i, uint32_t j) {
    bits_[i * words_ + j / 64] |= uint64_t(1) << (j % 64);
    bits_[j * words_ + i / 64] |= uint64_t(1) << (i % 64);
  }
  bool has(uint32_t i, uint32_t j) const { return (bits_[i * words_ + j / 64] >> (j % 64)) & 1; }

 private:
  size_t words_ = 0;
  std::vector<uint64_t> bits_;
};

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
  bool describeV1Link(uint32_t v1, uint32_t v2);
  bool sharedLinkTriangle(uint32_t v1, uint32_t v2) const;

  const CollapseMesh& mesh_;
  const std::vector<std::array<int32_t, 3>>& q_;
  std::vector<uint8_t> manifoldState_;  // 0 unknown, 1 manifold link, 2 not
  // linkCondition() reads v1's link in the numbering of v1's neighbours (describeV1Link()): its
  // edges and the edge link's as bit tables, and per neighbour the flags below.
  enum : uint8_t {
    kOmegaEdge = 1,       // the neighbour's edge to omega (closing the boundary) is in v1's link
    kEdgeLinkVertex = 2,  // the neighbour is a vertex of the edge's link
    kEdgeLinkOmega = 4,   // its edge to omega is in the edge's link
  };
  LocalNumbers v1Numbers_;
  PairTable v1Edges_, edgeLinkEdges_;
  std::vector<uint8_t> v1Flags_;
  bool edgeLinkOmega_ = false;  // omega is a vertex of the edge's link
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
  mutable LocalNumbers linkNumbers_;
  mutable std::vector<Tri> linkTris_;
  mutable std::vector<uint32_t> arcStart_, arcFill_, arcAt_, fanOwner_;
  mutable std::vector<std::array<uint32_t, 2>> arcs_;
  mutable std::vector<uint8_t> arcHit_;
};

}  // namespace tetspray
