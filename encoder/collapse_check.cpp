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
    : mesh_(mesh), q_(q), manifoldState_(mesh.vertexSlots(), 0) {}

bool CollapseCheck::staysPositive(uint32_t v2, uint32_t v1) const {
  for (uint32_t t : mesh_.star(v2)) {
    const Tet& tet = mesh_.tet(t);
    if (hasTetVertex(tet, v1)) continue;
    std::array<std::array<int32_t, 3>, 4> p;
    for (int k = 0; k < 4; ++k) p[k] = q_[tet[k] == v2 ? v1 : tet[k]];
    if (orientExact(p[0], p[1], p[2], p[3]) <= 0) return false;
  }
  return true;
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
  // The link's directed edges a -> b, each with the third vertex c of its triangle (a, b, c):
  // sorted, the edges out of a are a's fan, one arc b -> c per triangle at a.
  std::vector<std::pair<uint64_t, uint32_t>>& directed = mvDirected_;
  std::vector<uint32_t>& verts = mvVerts_;
  directed.clear();
  verts.clear();
  const size_t triangles = mesh_.star(v).size();
  for (uint32_t t : mesh_.star(v)) {
    const Tet& tet = mesh_.tet(t);
    int k = 0;
    while (tet[k] != v) ++k;
    const Tri f = tetFace(tet, k);  // outward from the tet, the orientation buildLink() uses
    for (int e = 0; e < 3; ++e)
      directed.push_back({(uint64_t(f[e]) << 32) | f[(e + 1) % 3], f[(e + 2) % 3]});
  }
  std::sort(directed.begin(), directed.end());
  auto find = [&](size_t lo, size_t hi, uint64_t key) {
    auto it = std::lower_bound(directed.begin() + ptrdiff_t(lo), directed.begin() + ptrdiff_t(hi),
                               std::pair<uint64_t, uint32_t>{key, 0});
    return it != directed.begin() + ptrdiff_t(hi) && it->first == key
               ? size_t(it - directed.begin())
               : hi;
  };
  size_t borderEdges = 0;
  for (size_t i = 0; i < directed.size();) {
    const uint32_t a = uint32_t(directed[i].first >> 32);
    size_t j = i;
    while (j < directed.size() && uint32_t(directed[j].first >> 32) == a) ++j;
    verts.push_back(a);
    // a's fan: arcs b -> c for each edge a -> b. An arc starts an open fan where b -> a is
    // missing (a border edge); the walk from there (or from anywhere, for a closed fan) must
    // take in every arc.
    size_t start = i, starts = 0;
    for (size_t k = i; k < j; ++k) {
      if (k > i && directed[k].first == directed[k - 1].first) return false;  // two on one side
      const uint32_t b = uint32_t(directed[k].first);
      if (find(0, directed.size(), (uint64_t(b) << 32) | a) == directed.size())
        start = k, ++starts, ++borderEdges;
    }
    if (starts > 1) return false;
    size_t steps = 1;
    for (size_t k = start; steps <= j - i; ++steps) {
      const uint32_t c = directed[k].second;
      if (c == uint32_t(directed[start].first)) break;  // the fan closed
      k = find(i, j, (uint64_t(a) << 32) | c);
      if (k == j) break;  // the open fan ended
    }
    if (steps != j - i) return false;
    i = j;
  }
  // Every directed edge is in one triangle; an undirected one in two, or in one on the border.
  const size_t edges = (directed.size() + borderEdges) / 2;
  const long chi = long(verts.size()) - long(edges) + long(triangles);
  if (chi != (borderEdges ? 1 : 2)) return false;
  // Connected: union-find over the link's vertices.
  std::vector<uint32_t> parent(verts.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto idx = [&](uint32_t x) {
    return uint32_t(std::lower_bound(verts.begin(), verts.end(), x) - verts.begin());
  };
  auto root = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  size_t comps = verts.size();
  for (const auto& e : directed) {
    uint32_t a = root(idx(uint32_t(e.first >> 32))), b = root(idx(uint32_t(e.first)));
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
