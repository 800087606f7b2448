// Validity checks of decoded levels (level_check.h).
#include "decoder/level_check.h"

#include <algorithm>
#include <limits>

#include "decoder/faces.h"
#include "decoder/orient.h"

namespace tetspray {

namespace {

bool positive(const Tet& t, const QuantizedPositions& q) {
  return orient3dExact(q[t[0]], q[t[1]], q[t[2]], q[t[3]]) > 0;
}

// The parity of the permutation that sorts the face as tetFace() lists it: two tets on opposite
// sides of a face list it with opposite parities (tetFace orients it outward from each).
uint32_t parity(const Tri& f) {
  return uint32_t(f[0] > f[1]) ^ uint32_t(f[1] > f[2]) ^ uint32_t(f[0] > f[2]);
}

uint32_t parityOf(const std::vector<Tet>& tets, const FaceRef& f) {
  return parity(tetFace(tets[f.tet()], f.face()));
}

}  // namespace

uint32_t firstNonPositive(const std::vector<Tet>& tets, const QuantizedPositions& q,
                          const std::vector<std::pair<uint32_t, Tet>>& relabelled, size_t first) {
  for (size_t i = first; i < relabelled.size(); ++i)
    if (!positive(tets[relabelled[i].first], q)) return uint32_t(i);
  return kNone;
}

uint32_t firstNonPositiveFrom(const std::vector<Tet>& tets, const QuantizedPositions& q,
                              size_t first) {
  for (size_t t = first; t < tets.size(); ++t)
    if (!positive(tets[t], q)) return uint32_t(t);
  return kNone;
}

std::string checkManifoldFaces(const std::vector<Tet>& tets) {
  const std::vector<FaceRef> faces = sortedFaces(tets, std::numeric_limits<size_t>::max());
  for (size_t i = 0; i + 1 < faces.size(); ++i) {
    if (!faces[i].sameKey(faces[i + 1])) continue;
    const uint32_t t = faces[i + 1].tet();
    if (i + 2 < faces.size() && faces[i].sameKey(faces[i + 2]))
      return "tet " + std::to_string(t) + " shares a face with two other tets";
    if (parityOf(tets, faces[i]) == parityOf(tets, faces[i + 1]))
      return "tets " + std::to_string(faces[i].tet()) + " and " + std::to_string(t) +
             " lie on the same side of a shared face";
    ++i;  // a manifold pair: skip its second face
  }
  return "";
}

}  // namespace tetspray
