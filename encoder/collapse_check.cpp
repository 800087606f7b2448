// The validity tests of a half-edge collapse: see collapse_check.h.
#include "encoder/collapse_check.h"

#include <algorithm>
#include <numeric>

#include "encoder/simplify.h"

namespace tetspray {

namespace {

constexpr uint32_t kOmega = 0xFFFFFFFEu;  // the virtual vertex that closes the boundary

template <typename T>
void sortUnique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

// Whether every element common to the sorted a and b is in the sorted `allowed`.
template <typename T>
bool intersectionWithin(const std::vector<T>& a, const std::vector<T>& b,
                        const std::vector<T>& allowed) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      if (!std::binary_search(allowed.begin(), allowed.end(), a[i])) return false;
      ++i;
      ++j;
    }
  }
  return true;
}

}  // namespace

CollapseCheck::CollapseCheck(const CollapseMesh& mesh, const std::vector<std::array<int32_t, 3>>& q)
    : mesh_(mesh), q_(q), manifoldState_(mesh.vertexSlots(), 0), localOf_(mesh.vertexSlots()) {}

bool CollapseCheck::staysPositive(uint32_t v2, uint32_t v1) const {
  if (starOf_ != v2 || starAt_ != mesh_.collapses()) gatherStar(v2);
  for (const StarTet& s : starTets_) {
    if (hasTetVertex(s.tet, v1)) continue;
    std::array<std::array<int32_t, 3>, 4> p = s.p;
    p[s.slot] = q_[v1];
    if (orientExact(p[0], p[1], p[2], p[3]) <= 0) return false;
  }
  return true;
}

// The simplifier tries v2 onto its neighbours cheapest first, and most tries fail on a tet that
// would turn over: gathering v2's tets and their positions once spares each try the reads
// scattered over the mesh.
void CollapseCheck::gatherStar(uint32_t v2) const {
  starOf_ = v2;
  starAt_ = mesh_.collapses();
  starTets_.clear();
  for (uint32_t t : mesh_.star(v2)) {
    StarTet s;
    s.tet = mesh_.tet(t);
    for (int k = 0; k < 4; ++k) {
      s.p[k] = q_[s.tet[k]];
      if (s.tet[k] == v2) s.slot = k;
    }
    starTets_.push_back(s);
  }
}

bool CollapseCheck::manifold(uint32_t v) {
  if (manifoldState_[v] == 0) manifoldState_[v] = manifoldLink(v) ? 1 : 2;
  return manifoldState_[v] == 1;
}

// The link of a vertex must be a sphere (interior) or a disc (boundary) for its split to be
// codable as a walk: consistently oriented (every directed edge in one triangle at most, as the
// decoder's buildLink() demands), every link vertex surrounded by a single fan (Euler's formula
// alone lets through two discs sharing a vertex, or two spheres sharing two), connected, Euler
// characteristic 2 or 1. A valid input can still have vertices that fail this (pinched
// vertices, overlapping tets); they are simply never collapsed.
bool CollapseCheck::manifoldLink(uint32_t v) const {
  const size_t triangles = mesh_.star(v).size();
  const uint32_t n = numberLink(v);
  groupArcs(n);
  // Each link vertex a in turn: its arcs b -> c, one per triangle (a, b, c), are its fan. An arc
  // whose reverse edge b -> a is missing (a border edge) starts an open fan; the walk from there
  // (or from anywhere, for a closed fan) must take in every arc.
  std::vector<uint32_t>& owner = fanOwner_;  // arcAt_[b] is the arc a -> b while owner[b] == a
  owner.assign(n, kNone);
  arcHit_.assign(arcs_.size(), 0);
  size_t borderEdges = 0;
  for (uint32_t a = 0; a < n; ++a) {
    const uint32_t lo = arcStart_[a], hi = arcStart_[a + 1];
    for (uint32_t k = lo; k < hi; ++k) {
      const uint32_t b = arcs_[k][0];
      if (owner[b] == a) return false;  // two triangles on one side of a -> b
      owner[b] = a;
      arcAt_[b] = k;
    }
    // b -> a exists exactly when some triangle (a, x, b) does, that is an arc of a ending at b.
    for (uint32_t k = lo; k < hi; ++k) {
      const uint32_t c = arcs_[k][1];
      if (owner[c] == a) arcHit_[arcAt_[c]] = 1;
    }
    uint32_t start = lo, starts = 0;
    for (uint32_t k = lo; k < hi; ++k)
      if (!arcHit_[k]) start = k, ++starts;
    if (starts > 1) return false;
    borderEdges += starts;
    uint32_t steps = 1;
    for (uint32_t k = start; steps <= hi - lo; ++steps) {
      const uint32_t c = arcs_[k][1];
      if (c == arcs_[start][0]) break;  // the fan closed
      if (owner[c] != a) break;         // the open fan ended
      k = arcAt_[c];
    }
    if (steps != hi - lo) return false;
  }
  // Every directed edge is in one triangle; an undirected one in two, or in one on the border.
  const size_t edges = (arcs_.size() + borderEdges) / 2;
  const long chi = long(n) - long(edges) + long(triangles);
  if (chi != (borderEdges ? 1 : 2)) return false;
  return linkConnected(n);
}

// Numbers the vertices of v's link 0 .. n-1 (returned: n) and lists its triangles in those
// numbers, oriented outward from their tets (the orientation the decoder's buildLink() uses).
uint32_t CollapseCheck::numberLink(uint32_t v) const {
  if (++localStamp_ == 0) {
    std::fill(localOf_.begin(), localOf_.end(), std::pair<uint32_t, uint32_t>{0, 0});
    localStamp_ = 1;
  }
  uint32_t n = 0;
  auto local = [&](uint32_t x) {
    std::pair<uint32_t, uint32_t>& l = localOf_[x];
    if (l.first != localStamp_) l = {localStamp_, n++};
    return l.second;
  };
  linkTris_.clear();
  for (uint32_t t : mesh_.star(v)) {
    const Tet& tet = mesh_.tet(t);
    int k = 0;
    while (tet[k] != v) ++k;
    const Tri f = tetFace(tet, k);
    linkTris_.push_back({local(f[0]), local(f[1]), local(f[2])});
  }
  return n;
}

// The link's directed edges a -> b, each as the arc (b, c) of its triangle (a, b, c), grouped by
// a: those of a are arcs_[arcStart_[a] .. arcStart_[a + 1]).
void CollapseCheck::groupArcs(uint32_t n) const {
  arcStart_.assign(n + 1, 0);
  for (const Tri& f : linkTris_)
    for (uint32_t a : f) ++arcStart_[a + 1];
  for (uint32_t a = 0; a < n; ++a) arcStart_[a + 1] += arcStart_[a];
  arcFill_.assign(arcStart_.begin(), arcStart_.end() - 1);
  arcs_.resize(linkTris_.size() * 3);
  arcAt_.resize(n);
  for (const Tri& f : linkTris_)
    for (int e = 0; e < 3; ++e) arcs_[arcFill_[f[e]]++] = {f[(e + 1) % 3], f[(e + 2) % 3]};
}

// Whether the link's n vertices are connected by its edges: union-find.
bool CollapseCheck::linkConnected(uint32_t n) const {
  std::vector<uint32_t>& parent = fanOwner_;
  parent.resize(n);
  std::iota(parent.begin(), parent.end(), 0u);
  auto root = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  size_t comps = n;
  for (const Tri& f : linkTris_)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = root(f[e]), b = root(f[(e + 1) % 3]);
      if (a != b) {
        parent[a] = b;
        --comps;
      }
    }
  return comps == 1;
}

// Vertices and edges of the link of v as sorted keys, the boundary closed by kOmega.
void CollapseCheck::linkOf(uint32_t v, std::vector<uint32_t>& verts,
                           std::vector<uint64_t>& edges) const {
  verts.clear();
  edges.clear();
  for (uint32_t t : mesh_.star(v)) {
    Tri o{};
    int k = 0;
    for (uint32_t x : mesh_.tet(t))
      if (x != v) o[k++] = x;
    edges.push_back(packPair(o[0], o[1]));
    edges.push_back(packPair(o[0], o[2]));
    edges.push_back(packPair(o[1], o[2]));
    verts.insert(verts.end(), o.begin(), o.end());
  }
  for (const Tri& f : mesh_.boundaryFaces(v)) {
    for (uint32_t x : f)
      if (x != v) edges.push_back(packPair(x, kOmega));
    verts.push_back(kOmega);
  }
  sortUnique(verts);
  sortUnique(edges);
}

// The triangle part of the link condition. A triangle abc in both links means tets (v1, a, b, c)
// and (v2, a, b, c), which the collapse would turn into one tet twice; a triangle (omega, a, b)
// in both means boundary faces (v1, a, b) and (v2, a, b), which it would glue into one face
// (a lone tet, or two boundary faces folded onto each other).
bool CollapseCheck::sharedLinkTriangle(uint32_t v1, uint32_t v2) const {
  for (const Tri& f : mesh_.boundaryFaces(v2)) {
    if (f[0] == v1 || f[1] == v1 || f[2] == v1) continue;
    for (const Tri& g : mesh_.boundaryFaces(v1)) {
      int common = 0;
      for (uint32_t x : f)
        if (x != v2 && (g[0] == x || g[1] == x || g[2] == x)) ++common;
      if (common == 2) return true;
    }
  }
  std::vector<std::pair<uint64_t, uint32_t>>& keys = keys_;
  keys.clear();
  auto key = [&](const Tet& tet, uint32_t v) {
    Tri o{};
    int k = 0;
    for (uint32_t x : tet)
      if (x != v) o[k++] = x;
    std::sort(o.begin(), o.end());
    return std::pair<uint64_t, uint32_t>{(uint64_t(o[0]) << 32) | o[1], o[2]};
  };
  for (uint32_t t : mesh_.star(v2)) keys.push_back(key(mesh_.tet(t), v2));
  std::sort(keys.begin(), keys.end());
  for (uint32_t t : mesh_.star(v1))
    if (std::binary_search(keys.begin(), keys.end(), key(mesh_.tet(t), v1))) return true;
  return false;
}

bool CollapseCheck::linkCondition(uint32_t v1, uint32_t v2, bool triangles) {
  linkOf(v1, lv1_, le1_);
  linkOf(v2, lv2_, le2_);
  // The link of the edge: the vertices and edges it may share with both vertex links.
  std::vector<uint32_t>& ev = lev_;
  std::vector<uint64_t>& ee = lee_;
  ev.clear();
  ee.clear();
  for (uint32_t t : mesh_.star(v1)) {
    if (!hasTetVertex(mesh_.tet(t), v2)) continue;
    uint32_t a = kNone, b = kNone;
    for (uint32_t x : mesh_.tet(t))
      if (x != v1 && x != v2) (a == kNone ? a : b) = x;
    ee.push_back(packPair(a, b));
    ev.push_back(a);
    ev.push_back(b);
  }
  if (ee.empty()) return false;  // not an edge
  for (const Tri& f : mesh_.boundaryFaces(v1)) {
    if (f[0] != v2 && f[1] != v2 && f[2] != v2) continue;
    for (uint32_t x : f)
      if (x != v1 && x != v2) {
        ee.push_back(packPair(x, kOmega));
        ev.push_back(x);
      }
    ev.push_back(kOmega);
  }
  sortUnique(ev);
  sortUnique(ee);
  if (!intersectionWithin(lv1_, lv2_, ev)) return false;
  if (!intersectionWithin(le1_, le2_, ee)) return false;
  return !(triangles && sharedLinkTriangle(v1, v2));
}

}  // namespace tetspray
