// The mesh the simplifier collapses edges in (paper section 3, the half-edge collapse): the tets
// with each vertex's star, and the boundary faces through each vertex, kept up to date through
// every collapse. It knows nothing of costs or of which collapses are allowed (collapse_check.h
// decides that); it only performs them and records what the inverse split needs.
#pragma once

#include <cstdint>
#include <vector>

#include "encoder/simplify.h"

namespace tetspray {

// An unordered pair of vertex numbers as one sortable key.
inline uint64_t packPair(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
}

inline bool hasTetVertex(const Tet& t, uint32_t v) {
  return t[0] == v || t[1] == v || t[2] == v || t[3] == v;
}

class CollapseMesh {
 public:
  explicit CollapseMesh(const QuantizedMesh& m);

  uint32_t vertexSlots() const { return uint32_t(star_.size()); }
  uint32_t aliveVertices() const { return aliveVertices_; }
  uint64_t aliveTets() const { return aliveTets_; }
  // How many collapses were made: what was read off the mesh stays true while this stays.
  uint64_t collapses() const { return collapses_; }
  bool alive(uint32_t v) const { return vAlive_[v]; }
  bool onBoundary(uint32_t v) const { return boundary_[v]; }
  const Tet& tet(uint32_t t) const { return tets_[t]; }
  const std::vector<uint32_t>& star(uint32_t v) const { return star_[v]; }  // v's tets
  // The boundary faces through v, oriented outward.
  const std::vector<Tri>& boundaryFaces(uint32_t v) const { return bf_[v]; }
  // Every boundary face of the input, in the order initial quadrics are built from.
  const std::vector<Tri>& inputBoundary() const { return inputBoundary_; }

  // The vertices sharing a tet with v (v itself excluded), in no particular order. Kept from one
  // call to the next until a collapse changes v's star.
  const std::vector<uint32_t>& neighbours(uint32_t v) const;
  bool neighboursKnown(uint32_t v) const { return nbKnown_[v]; }
  // Asks the memory early for v's star, for a loop over many vertices that reads theirs: call it
  // with stage 0 (the star and the neighbour list) some iterations ahead, then with stage 1 (the
  // star's tets, read from the star) a few iterations ahead. A star scattered over the mesh is
  // read several times faster so.
  void prefetchStar(uint32_t v, int stage) const;

  // Collapses `removed` into `keep` (which keeps its position) and returns what the inverse
  // split needs. The caller has checked the collapse.
  Collapse collapse(uint32_t removed, uint32_t keep);

  // The surviving tets and vertices (the base mesh, when simplification ends).
  void survivors(std::vector<Tet>& tets, std::vector<uint32_t>& vertices) const;

 private:
  void findBoundary();
  void computeBoundaryFaces(uint32_t v, std::vector<Tri>& out) const;

  std::vector<Tet> tets_;
  std::vector<uint8_t> tetAlive_;
  std::vector<std::vector<uint32_t>> star_;
  std::vector<uint8_t> vAlive_, boundary_;
  std::vector<std::vector<Tri>> bf_;
  std::vector<Tri> inputBoundary_;
  uint32_t aliveVertices_ = 0;
  uint64_t aliveTets_ = 0;
  uint64_t collapses_ = 0;
  // The neighbours of each vertex, computed on demand: the simplifier asks for them several
  // times per vertex and batch (its costs, its checks, requirement 1), while a collapse only
  // changes those of the vertices in the removed vertex's star. A stamp per vertex dedups them
  // instead of a sort.
  mutable std::vector<std::vector<uint32_t>> nb_;
  mutable std::vector<uint8_t> nbKnown_;
  mutable std::vector<uint32_t> stamp_;
  mutable uint32_t stampNow_ = 0;
  mutable std::vector<std::pair<uint64_t, uint32_t>> faceScratch_;
};

}  // namespace tetspray
