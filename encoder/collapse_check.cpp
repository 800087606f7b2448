// The validity tests of a half-edge collapse: see collapse_check.h.
#include "encoder/collapse_check.h"

#include <algorithm>
#include <numeric>

#include "encoder/simplify.h"

namespace tetspray {

void LocalNumbers::clear() {
  if (++stamp_ == 0) {
    std::fill(of_.begin(), of_.end(), std::pair<uint32_t, uint32_t>{0, 0});
    stamp_ = 1;
  }
  size_ = 0;
}

CollapseCheck::CollapseCheck(const CollapseMesh& mesh, const std::vector<std::array<int32_t, 3>>& q)
    : mesh_(mesh),
      q_(q),
      manifoldState_(mesh.vertexSlots(), 0),
      v1Numbers_(mesh.vertexSlots()),
      linkNumbers_(mesh.vertexSlots()) {}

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
  LocalNumbers& local = linkNumbers_;
  local.clear();
  linkTris_.clear();
  for (uint32_t t : mesh_.star(v)) {
    const Tet& tet = mesh_.tet(t);
    int k = 0;
    while (tet[k] != v) ++k;
    const Tri f = tetFace(tet, k);
    const uint32_t a = local.add(f[0]), b = local.add(f[1]), c = local.add(f[2]);
    linkTris_.push_back({a, b, c});
  }
  return local.size();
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

// Reads v1's link into v1Numbers_ (its neighbours), v1Edges_ (the edges of the faces opposite
// v1), v1Flags_ and the edge link (edgeLinkEdges_, edgeLinkOmega_), the boundary closed by
// the virtual vertex omega, joined to every boundary face. False if v1 and v2 share no tet.
bool CollapseCheck::describeV1Link(uint32_t v1, uint32_t v2) {
  LocalNumbers& nb = v1Numbers_;
  nb.clear();
  for (uint32_t x : mesh_.neighbours(v1)) nb.add(x);
  const uint32_t n = nb.size();
  v1Edges_.reset(n);
  edgeLinkEdges_.reset(n);
  v1Flags_.assign(n, 0);
  bool isEdge = false;
  for (uint32_t t : mesh_.star(v1)) {
    const Tet& tet = mesh_.tet(t);
    uint32_t o[3], k = 0;
    for (uint32_t x : tet)
      if (x != v1) o[k++] = x;
    const uint32_t a = nb.find(o[0]), b = nb.find(o[1]), c = nb.find(o[2]);
    v1Edges_.set(a, b);
    v1Edges_.set(a, c);
    v1Edges_.set(b, c);
    if (!hasTetVertex(tet, v2)) continue;
    // The tet has v2: its other two vertices and their edge are in the edge's link.
    isEdge = true;
    uint32_t ab[2], j = 0;
    for (int e = 0; e < 3; ++e)
      if (o[e] != v2) ab[j++] = nb.find(o[e]);
    edgeLinkEdges_.set(ab[0], ab[1]);
    v1Flags_[ab[0]] |= kEdgeLinkVertex;
    v1Flags_[ab[1]] |= kEdgeLinkVertex;
  }
  // Boundary faces are faces of v1's tets, so their vertices are v1's neighbours.
  edgeLinkOmega_ = false;
  for (const Tri& f : mesh_.boundaryFaces(v1)) {
    const bool withV2 = f[0] == v2 || f[1] == v2 || f[2] == v2;
    edgeLinkOmega_ = edgeLinkOmega_ || withV2;
    for (uint32_t x : f) {
      if (x == v1) continue;
      v1Flags_[nb.find(x)] |= kOmegaEdge;
      if (withV2 && x != v2) v1Flags_[nb.find(x)] |= kEdgeLinkVertex | kEdgeLinkOmega;
    }
  }
  return isEdge;
}

// The triangle part of the link condition. A triangle abc in both links means tets (v1, a, b, c)
// and (v2, a, b, c), which the collapse would turn into one tet twice; a triangle (omega, a, b)
// in both means boundary faces (v1, a, b) and (v2, a, b), which it would glue into one face
// (a lone tet, or two boundary faces folded onto each other). Reads describeV1Link()'s tables.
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
  // Only a tet of v2's star without v1 can have a face opposite v2 that is one opposite v1 (a
  // face with v1, or with v2, is in one link only). Its three edges must be in v1's link first.
  for (uint32_t t : mesh_.star(v2)) {
    const Tet& tet = mesh_.tet(t);
    if (hasTetVertex(tet, v1)) continue;
    uint32_t o[3], k = 0;
    for (uint32_t x : tet)
      if (x != v2) o[k++] = x;
    const uint32_t a = v1Numbers_.find(o[0]), b = v1Numbers_.find(o[1]), c = v1Numbers_.find(o[2]);
    if (a == kNone || b == kNone || c == kNone || !v1Edges_.has(a, b) || !v1Edges_.has(a, c) ||
        !v1Edges_.has(b, c))
      continue;
    for (uint32_t u : mesh_.star(v1)) {
      const Tet& other = mesh_.tet(u);
      if (hasTetVertex(other, o[0]) && hasTetVertex(other, o[1]) && hasTetVertex(other, o[2]))
        return true;
    }
  }
  return false;
}

// Requirements 2 and 3: every vertex and every edge of both links is in the edge's link (the
// links closed by omega at the boundary), read against v1's link (describeV1Link()).
bool CollapseCheck::linkCondition(uint32_t v1, uint32_t v2, bool triangles) {
  if (!describeV1Link(v1, v2)) return false;  // not an edge
  const LocalNumbers& nb = v1Numbers_;
  // Vertices: v2's neighbours that are v1's too (neither vertex is in its own link).
  for (uint32_t x : mesh_.neighbours(v2)) {
    const uint32_t i = nb.find(x);
    if (i != kNone && !(v1Flags_[i] & kEdgeLinkVertex)) return false;
  }
  const std::vector<Tri>& bf2 = mesh_.boundaryFaces(v2);
  if (!mesh_.boundaryFaces(v1).empty() && !bf2.empty() && !edgeLinkOmega_) return false;
  // Edges of v2's link: those of the faces opposite v2, and to omega. A tet with v1 adds none
  // that v1's link has besides (a, b), which the edge's link has.
  for (uint32_t t : mesh_.star(v2)) {
    const Tet& tet = mesh_.tet(t);
    if (hasTetVertex(tet, v1)) continue;
    uint32_t o[3], k = 0;
    for (uint32_t x : tet)
      if (x != v2) o[k++] = nb.find(x);
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = o[e], b = o[(e + 1) % 3];
      if (a != kNone && b != kNone && v1Edges_.has(a, b) && !edgeLinkEdges_.has(a, b)) return false;
    }
  }
  for (const Tri& f : bf2)
    for (uint32_t x : f) {
      const uint32_t i = x == v2 ? kNone : nb.find(x);
      if (i != kNone && (v1Flags_[i] & kOmegaEdge) && !(v1Flags_[i] & kEdgeLinkOmega)) return false;
    }
  return !(triangles && sharedLinkTriangle(v1, v2));
}

}  // namespace tetspray
