// Validity checks of decoded levels (level_check.h).
#include "decoder/level_check.h"

#include <algorithm>

#include "decoder/orient.h"

namespace tetspray {

namespace {

bool positive(const Tet& t, const QuantizedPositions& q) {
  return orient3dExact(q[t[0]], q[t[1]], q[t[2]], q[t[3]]) > 0;
}

// A face as its sorted vertices and the parity of the sort: two tets on opposite sides of a face
// list it with opposite parities (tetFace orients it outward from each).
struct FaceKey {
  uint32_t v[3];
  uint32_t tetAndParity;  // tet * 2 + parity
  bool operator<(const FaceKey& o) const {
    if (v[0] != o.v[0]) return v[0] < o.v[0];
    if (v[1] != o.v[1]) return v[1] < o.v[1];
    if (v[2] != o.v[2]) return v[2] < o.v[2];
    return tetAndParity < o.tetAndParity;
  }
  bool sameFace(const FaceKey& o) const {
    return v[0] == o.v[0] && v[1] == o.v[1] && v[2] == o.v[2];
  }
};

FaceKey keyOf(const Tri& f, uint32_t tet) {
  uint32_t a = f[0], b = f[1], c = f[2], parity = 0;
  // Three compare-and-swaps sort the triangle; each swap flips the parity.
  if (a > b) std::swap(a, b), parity ^= 1;
  if (b > c) std::swap(b, c), parity ^= 1;
  if (a > b) std::swap(a, b), parity ^= 1;
  return {{a, b, c}, tet * 2 + parity};
}

}  // namespace

uint32_t firstNonPositive(const std::vector<Tet>& tets, const QuantizedPositions& q,
                          const std::vector<uint32_t>& ids) {
  for (size_t i = 0; i < ids.size(); ++i)
    if (!positive(tets[ids[i]], q)) return uint32_t(i);
  return kNone;
}

uint32_t firstNonPositiveFrom(const std::vector<Tet>& tets, const QuantizedPositions& q,
                              size_t first) {
  for (size_t t = first; t < tets.size(); ++t)
    if (!positive(tets[t], q)) return uint32_t(t);
  return kNone;
}

namespace {

// The tets' faces in FaceKey's order, which is total, so any sort gives it: here a counting sort
// into buckets of the lowest vertex (as many buckets as faces at most, whatever the vertex
// numbers), then each bucket on its own, which is several times faster than one std::sort of
// millions of faces (the encoder checks its input with this).
std::vector<FaceKey> sortedFaceKeys(const std::vector<Tet>& tets) {
  uint64_t most = 0;
  for (const Tet& t : tets)
    for (uint32_t v : t) most = std::max<uint64_t>(most, v);
  const uint64_t buckets = std::max<uint64_t>(1, std::min<uint64_t>(most + 1, tets.size() * 4));
  auto bucket = [&](uint32_t low) {
    return size_t(buckets == most + 1 ? low : low * buckets / (most + 1));
  };
  std::vector<size_t> start(buckets + 1, 0);
  for (size_t t = 0; t < tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      uint32_t low = ~0u;  // the face's lowest vertex, the key's first
      for (int k = 0; k < 4; ++k)
        if (k != f) low = std::min(low, tets[t][k]);
      ++start[bucket(low) + 1];
    }
  for (size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  std::vector<size_t> fill(start.begin(), start.end() - 1);
  std::vector<FaceKey> faces(tets.size() * 4);
  for (size_t t = 0; t < tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      const FaceKey k = keyOf(tetFace(tets[t], f), uint32_t(t));
      faces[fill[bucket(k.v[0])]++] = k;
    }
  for (size_t b = 0; b < buckets; ++b)
    std::sort(faces.begin() + ptrdiff_t(start[b]), faces.begin() + ptrdiff_t(start[b + 1]));
  return faces;
}

}  // namespace

std::string checkManifoldFaces(const std::vector<Tet>& tets) {
  const std::vector<FaceKey> faces = sortedFaceKeys(tets);
  for (size_t i = 0; i + 1 < faces.size(); ++i) {
    if (!faces[i].sameFace(faces[i + 1])) continue;
    const uint32_t t = faces[i + 1].tetAndParity / 2;
    if (i + 2 < faces.size() && faces[i].sameFace(faces[i + 2]))
      return "tet " + std::to_string(t) + " shares a face with two other tets";
    if ((faces[i].tetAndParity & 1) == (faces[i + 1].tetAndParity & 1))
      return "tets " + std::to_string(faces[i].tetAndParity / 2) + " and " + std::to_string(t) +
             " lie on the same side of a shared face (or are the same tet)";
    ++i;  // a manifold pair: skip its second face
  }
  return "";
}

}  // namespace tetspray
