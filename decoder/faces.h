// Faces of tets sorted so that equal faces meet: one sort shared by the boundary (mesh.cpp), the
// validation of meshes (mesh.cpp) and the check of a decoded base (level_check.cpp), so that the
// decoder carries one sorting routine for faces, not one per caller.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "decoder/mesh.h"

namespace tetspray {

// A face with its vertices sorted, packed into two integers so that sorting millions of them
// compares machine words, and the tet and face (tet * 4 + face) it comes from.
struct FaceRef {
  uint64_t hi;  // first two sorted vertices
  uint32_t lo;  // third
  uint32_t ref;
  uint32_t tet() const { return ref >> 2; }
  uint8_t face() const { return uint8_t(ref & 3); }
  Tri key() const { return {uint32_t(hi >> 32), uint32_t(hi), lo}; }
  bool sameKey(const FaceRef& o) const { return hi == o.hi && lo == o.lo; }
  // By face, then by where it comes from: a total order, so the result never depends on how the
  // sort treats ties.
  bool operator<(const FaceRef& o) const {
    if (hi != o.hi) return hi < o.hi;
    return lo != o.lo ? lo < o.lo : ref < o.ref;
  }
};

// The four faces of every tet whose indices are below nv and distinct (others are skipped), in
// ascending order. Linear time, but for sorting the faces that share a lowest vertex; 16 bytes
// per face and at most a size_t per vertex.
std::vector<FaceRef> sortedFaces(const std::vector<Tet>& tets, size_t nv);

// Calls fn(begin, end) for each run of equal faces in sorted faces.
template <typename Fn>
void forEachFaceRun(const std::vector<FaceRef>& faces, Fn fn) {
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].sameKey(faces[i])) ++j;
    fn(i, j);
    i = j;
  }
}

}  // namespace tetspray
