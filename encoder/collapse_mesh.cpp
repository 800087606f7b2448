// Half-edge collapses on the simplifier's mesh (paper section 3): see collapse_mesh.h.
#include "encoder/collapse_mesh.h"

#include <algorithm>

namespace tetspray {

namespace {

template <typename T>
void sortUnique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

void eraseFrom(std::vector<uint32_t>& list, uint32_t x) {
  auto it = std::find(list.begin(), list.end(), x);
  if (it != list.end()) {
    *it = list.back();
    list.pop_back();
  }
}

// The lowest vertex of face f of a tet (the face without t[f]).
uint32_t lowestOfFace(const Tet& t, int f) {
  uint32_t low = kNone;
  for (int k = 0; k < 4; ++k)
    if (k != f) low = std::min(low, t[k]);
  return low;
}

// A face's vertices, ascending.
Tri sortedFace(const Tet& t, int f) {
  Tri k = tetFace(t, f);
  std::sort(k.begin(), k.end());
  return k;
}

}  // namespace

CollapseMesh::CollapseMesh(const QuantizedMesh& m) : tets_(m.tets) {
  const size_t nv = m.q.size();
  tetAlive_.assign(tets_.size(), 1);
  star_.assign(nv, {});
  // Each star allocated once at its size, in vertex order: the simplifier's passes over the
  // vertices then read their stars from one stretch of memory instead of wherever a growing
  // vector last landed.
  std::vector<uint32_t> degree(nv, 0);
  for (const Tet& tet : tets_)
    for (uint32_t v : tet) ++degree[v];
  for (size_t v = 0; v < nv; ++v) star_[v].reserve(degree[v]);
  for (uint32_t t = 0; t < tets_.size(); ++t)
    for (uint32_t v : tets_[t]) star_[v].push_back(t);
  vAlive_.assign(nv, 0);
  for (size_t v = 0; v < nv; ++v) vAlive_[v] = !star_[v].empty();
  aliveVertices_ = uint32_t(std::count(vAlive_.begin(), vAlive_.end(), 1));
  aliveTets_ = tets_.size();
  boundary_.assign(nv, 0);
  bf_.assign(nv, {});
  stamp_.assign(nv, 0);
  nb_.assign(nv, {});
  nbKnown_.assign(nv, 0);
  findBoundary();
}

// The faces that only one tet has, in the order of their sorted vertices: those whose lowest
// vertex is v come from v's star, and are sorted there on their own (the order of one sort of
// all the faces, without the sort or the list of all faces).
void CollapseMesh::findBoundary() {
  std::vector<std::pair<uint64_t, uint32_t>>
      faces;  // (second << 32 | third vertex, tet * 4 + face)
  const uint32_t n = uint32_t(star_.size());
  for (uint32_t v = 0; v < n; ++v) {
    if (v + 16 < n) prefetchStar(v + 16, 0);
    if (v + 8 < n) prefetchStar(v + 8, 1);
    faces.clear();
    for (uint32_t t : star_[v])
      for (int f = 0; f < 4; ++f) {
        if (lowestOfFace(tets_[t], f) != v) continue;
        const Tri k = sortedFace(tets_[t], f);
        faces.push_back({(uint64_t(k[1]) << 32) | k[2], t * 4 + uint32_t(f)});
      }
    std::sort(faces.begin(), faces.end());
    for (size_t i = 0; i < faces.size();) {
      size_t j = i + 1;
      while (j < faces.size() && faces[j].first == faces[i].first) ++j;
      if (j - i == 1)
        inputBoundary_.push_back(tetFace(tets_[faces[i].second / 4], int(faces[i].second % 4)));
      i = j;
    }
  }
  for (const Tri& f : inputBoundary_)
    for (uint32_t v : f) {
      boundary_[v] = 1;
      bf_[v].push_back(f);
    }
}

// Boundary faces containing v (outward orientation), from v's star: the faces through v that
// only one of v's tets has. Keys pack the two other vertices, since v is common to all.
void CollapseMesh::computeBoundaryFaces(uint32_t v, std::vector<Tri>& out) const {
  std::vector<std::pair<uint64_t, uint32_t>>& faces = faceScratch_;  // (key, tet * 4 + face)
  faces.clear();
  for (uint32_t t : star_[v]) {
    const Tet& tet = tets_[t];
    for (int f = 0; f < 4; ++f) {
      if (tet[f] == v) continue;
      uint32_t a = kNone, b = kNone;
      for (int k = 0; k < 4; ++k)
        if (k != f && tet[k] != v) (a == kNone ? a : b) = tet[k];
      faces.push_back({packPair(a, b), t * 4 + uint32_t(f)});
    }
  }
  std::sort(faces.begin(), faces.end(),
            [](const std::pair<uint64_t, uint32_t>& x, const std::pair<uint64_t, uint32_t>& y) {
              return x.first < y.first;
            });
  out.clear();
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].first == faces[i].first) ++j;
    if (j - i == 1) out.push_back(tetFace(tets_[faces[i].second / 4], int(faces[i].second % 4)));
    i = j;
  }
}

const std::vector<uint32_t>& CollapseMesh::neighbours(uint32_t v) const {
  std::vector<uint32_t>& out = nb_[v];
  if (nbKnown_[v]) return out;
  nbKnown_[v] = 1;
  out.clear();
  if (++stampNow_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    stampNow_ = 1;
  }
  stamp_[v] = stampNow_;
  const std::vector<uint32_t>& star = star_[v];
  for (size_t i = 0; i < star.size(); ++i) {
    if (i + 4 < star.size()) __builtin_prefetch(&tets_[star[i + 4]]);
    for (uint32_t x : tets_[star[i]])
      if (stamp_[x] != stampNow_) {
        stamp_[x] = stampNow_;
        out.push_back(x);
      }
  }
  return out;
}

void CollapseMesh::prefetchStar(uint32_t v, int stage) const {
  const std::vector<uint32_t>& star = star_[v];
  if (stage == 0) {
    for (size_t i = 0; i < star.size(); i += 16) __builtin_prefetch(star.data() + i);
    if (nbKnown_[v]) __builtin_prefetch(nb_[v].data());
  } else {
    for (uint32_t t : star) __builtin_prefetch(&tets_[t]);
  }
}

Collapse CollapseMesh::collapse(uint32_t v2, uint32_t v1) {
  ++collapses_;
  Collapse c;
  c.keep = v1;
  c.removed = v2;
  // Every vertex whose star changes is in a tet of v2's star.
  for (uint32_t t : star_[v2])
    for (uint32_t x : tets_[t]) nbKnown_[x] = 0;
  for (uint32_t t : star_[v2]) {
    Tet& tet = tets_[t];
    if (hasTetVertex(tet, v1)) {
      uint32_t a = kNone, b = kNone;
      for (uint32_t x : tet)
        if (x != v1 && x != v2) (a == kNone ? a : b) = x;
      c.cut.push_back({std::min(a, b), std::max(a, b)});
      for (uint32_t x : tet)
        if (x != v2) eraseFrom(star_[x], t);
      tetAlive_[t] = 0;
      --aliveTets_;
    } else {
      Tri o{};
      int k = 0;
      for (uint32_t& x : tet) {
        if (x == v2)
          x = v1;
        else
          o[k++] = x;
      }
      std::sort(o.begin(), o.end());
      c.removedSide.push_back(o);
      star_[v1].push_back(t);
    }
  }
  std::sort(c.cut.begin(), c.cut.end());
  std::sort(c.removedSide.begin(), c.removedSide.end());
  star_[v2].clear();
  vAlive_[v2] = 0;
  --aliveVertices_;
  // Boundary faces change only where faces were relabelled (those through v2, seen by their
  // other vertices) or where removed tets were (v1 and the cut vertices); and when v2 is
  // interior, no vertex becomes a boundary vertex, so interior ones need no look.
  const bool v2OnBoundary = boundary_[v2];
  std::vector<uint32_t> around{v1};
  for (const Edge& e : c.cut) around.insert(around.end(), e.begin(), e.end());
  for (const Tri& f : bf_[v2]) around.insert(around.end(), f.begin(), f.end());
  bf_[v2].clear();
  sortUnique(around);
  for (uint32_t v : around) {
    if (v == v2 || (!v2OnBoundary && !boundary_[v])) continue;
    computeBoundaryFaces(v, bf_[v]);
    boundary_[v] = !bf_[v].empty();
  }
  return c;
}

void CollapseMesh::survivors(std::vector<Tet>& tets, std::vector<uint32_t>& vertices) const {
  for (uint32_t t = 0; t < tets_.size(); ++t)
    if (tetAlive_[t]) tets.push_back(tets_[t]);
  for (uint32_t v = 0; v < vAlive_.size(); ++v)
    if (vAlive_[v]) vertices.push_back(v);
}

}  // namespace tetspray
