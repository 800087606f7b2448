// Batches of half-edge collapses (paper sections 4.2 and 5).
//
// Each batch is built greedily in increasing order of an error measure (below), subject to
//  - requirement 1 of section 4.2: the stars of the two endpoints of different edges in one batch
//    share no tet, so the splits of one LOD never touch each other and can be applied in any order;
//  - requirements 2 and 3 (common vertices of v1 and v2 span faces with the edge, common edges
//    span tets with it), with the boundary closed by a virtual vertex joined to every boundary
//    face, which makes them the link condition of Dey et al. for vertices and edges; the default
//    mode also checks the triangle part (no triangle in both vertex links);
//  - geometric validity: every tet the collapse changes keeps a strictly positive volume, decided
//    exactly on the quantized integer coordinates the decoder will have;
//  - boundary: a boundary vertex is only removed along a boundary edge onto another boundary
//    vertex (it never moves inside); corners (vertices with one or three or more sharp feature
//    edges) are never removed, and a vertex on a feature line only along that line.
//
// Error measure: squared edge length plus ten times the boundary quadric error (Garland and
// Heckbert's plane quadrics of the boundary faces, accumulated as vertices merge) of moving the
// removed vertex onto the kept one. Short interior edges go first, which keeps tets well shaped
// and leaves the boundary's shape to the quadric; a flat boundary region costs no more than the
// interior.
#include "encoder/simplify.h"

#include <algorithm>
#include <cmath>
#include <glm/glm.hpp>
#include <numeric>

#include "decoder/orient.h"

namespace tetspray {

int orientExact(const std::array<int32_t, 3>& a, const std::array<int32_t, 3>& b,
                const std::array<int32_t, 3>& c, const std::array<int32_t, 3>& d) {
  return orient3dExact(a, b, c, d);  // the decoder's own test (decoder/orient.h)
}

uint32_t defaultBaseVertices(uint32_t vertices) {
  return std::max<uint32_t>(32, vertices / 16);
}

namespace {

constexpr uint32_t kOmega = 0xFFFFFFFEu;  // the virtual vertex that closes the boundary

// A plane quadric (Garland and Heckbert): Q(p) = p.A p + 2 b.p + c, the weighted sum of squared
// distances from p to a set of planes.
struct Quadric {
  glm::dmat3 a{0.0};
  glm::dvec3 b{0.0};
  double c = 0;
  void addPlane(const glm::dvec3& n, double d, double w) {
    a += w * glm::outerProduct(n, n);
    b += w * d * n;
    c += w * d * d;
  }
  void add(const Quadric& o) {
    a += o.a;
    b += o.b;
    c += o.c;
  }
  double eval(const glm::dvec3& p) const { return glm::dot(p, a * p) + 2 * glm::dot(b, p) + c; }
};

glm::dvec3 toVec(const std::array<int32_t, 3>& q) {
  return {double(q[0]), double(q[1]), double(q[2])};
}

template <typename T>
void sortUnique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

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

// An unordered pair of vertex numbers as one sortable key.
uint64_t pack(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t(a) << 32) | b : (uint64_t(b) << 32) | a;
}

bool hasTetVertex(const Tet& t, uint32_t v) {
  return t[0] == v || t[1] == v || t[2] == v || t[3] == v;
}

class Simplifier {
 public:
  Simplifier(const QuantizedMesh& m, const SimplifyOptions& o) : q_(m.q), opt_(o) {
    const size_t nv = m.q.size();
    tets_ = m.tets;
    alive_.assign(tets_.size(), 1);
    vt_.assign(nv, {});
    for (uint32_t t = 0; t < tets_.size(); ++t)
      for (uint32_t v : tets_[t]) vt_[v].push_back(t);
    vAlive_.assign(nv, 0);
    for (size_t v = 0; v < nv; ++v) vAlive_[v] = !vt_[v].empty();
    aliveVertices_ = uint32_t(std::count(vAlive_.begin(), vAlive_.end(), 1));
    aliveTets_ = tets_.size();
    boundary_.assign(nv, 0);
    quadric_.assign(nv, {});
    feat_.assign(nv, {});
    manifoldState_.assign(nv, 0);
    stamp_.assign(nv, 0);
    bf_.assign(nv, {});
    best_.assign(nv, INFINITY);
    dirty_.assign(nv, 1);
    initBoundary();
  }

  SimplifyResult run() {
    SimplifyResult r;
    const uint32_t target =
        opt_.baseVertices ? opt_.baseVertices : defaultBaseVertices(aliveVertices_);
    r.featureEdges = featureEdges_;
    r.corners = corners_;
    while (aliveVertices_ > target) {
      const uint32_t before = aliveVertices_;
      std::vector<Collapse> batch = runBatch(target);
      if (batch.empty()) break;
      r.batches.push_back(std::move(batch));
      if (opt_.progress) opt_.progress(uint32_t(r.batches.size()), aliveVertices_, aliveTets_);
      // A batch with few collapses pays a marking bit for every vertex: stop when they become
      // too expensive (default mode only; paper mode goes on while any collapse is valid).
      if (!opt_.paper && before - aliveVertices_ < before / 64) break;
    }
    for (uint32_t t = 0; t < tets_.size(); ++t)
      if (alive_[t]) r.baseTets.push_back(tets_[t]);
    for (uint32_t v = 0; v < vAlive_.size(); ++v)
      if (vAlive_[v]) r.baseVertices.push_back(v);
    return r;
  }

 private:
  // Boundary faces containing v (outward orientation), from v's star: the faces through v that
  // only one of v's tets has. Keys pack the two other vertices, since v is common to all.
  void computeBoundaryFaces(uint32_t v, std::vector<Tri>& out) const {
    std::vector<std::pair<uint64_t, uint32_t>>& faces = faceScratch_;  // (key, tet * 4 + face)
    faces.clear();
    for (uint32_t t : vt_[v]) {
      const Tet& tet = tets_[t];
      for (int f = 0; f < 4; ++f) {
        if (tet[f] == v) continue;
        uint32_t a = kNone, b = kNone;
        for (int k = 0; k < 4; ++k)
          if (k != f && tet[k] != v) (a == kNone ? a : b) = tet[k];
        faces.push_back({pack(a, b), t * 4 + uint32_t(f)});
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

  // The boundary faces through v, kept up to date by collapse().
  const std::vector<Tri>& boundaryFacesOf(uint32_t v) const { return bf_[v]; }

  void initBoundary() {
    // Boundary faces of the whole mesh, their normals, quadrics and the sharp feature edges.
    std::vector<std::pair<uint64_t, uint64_t>> faces;  // (first two, third << 32 | tet * 4 + face)
    faces.reserve(tets_.size() * 4);
    for (uint32_t t = 0; t < tets_.size(); ++t)
      for (int f = 0; f < 4; ++f) {
        Tri k = tetFace(tets_[t], f);
        std::sort(k.begin(), k.end());
        faces.push_back(
            {(uint64_t(k[0]) << 32) | k[1], (uint64_t(k[2]) << 32) | (t * 4 + uint32_t(f))});
      }
    std::sort(faces.begin(), faces.end());
    std::vector<Tri> bnd;
    auto same = [&](size_t i, size_t j) {
      return faces[i].first == faces[j].first && (faces[i].second >> 32) == (faces[j].second >> 32);
    };
    for (size_t i = 0; i < faces.size();) {
      size_t j = i + 1;
      while (j < faces.size() && same(i, j)) ++j;
      if (j - i == 1) {
        const uint32_t ref = uint32_t(faces[i].second);
        bnd.push_back(tetFace(tets_[ref / 4], int(ref % 4)));
      }
      i = j;
    }
    std::vector<glm::dvec3> normal(bnd.size());
    // Edge -> boundary faces, for dihedral angles.
    std::vector<std::pair<Edge, uint32_t>> edgeFaces;
    for (uint32_t i = 0; i < bnd.size(); ++i) {
      const Tri& f = bnd[i];
      const glm::dvec3 p0 = toVec(q_[f[0]]);
      glm::dvec3 n = glm::cross(toVec(q_[f[1]]) - p0, toVec(q_[f[2]]) - p0);
      const double len = glm::length(n);
      if (len > 0) n /= len;
      normal[i] = n;
      const double d = -glm::dot(n, p0);
      for (uint32_t v : f) {
        boundary_[v] = 1;
        bf_[v].push_back(f);
        quadric_[v].addPlane(n, d, len / 2);
      }
      for (int e = 0; e < 3; ++e) {
        uint32_t a = f[e], b = f[(e + 1) % 3];
        edgeFaces.push_back({{std::min(a, b), std::max(a, b)}, i});
      }
    }
    std::sort(edgeFaces.begin(), edgeFaces.end());
    const double cosLimit = std::cos(opt_.featureAngleDeg * M_PI / 180.0);
    for (size_t i = 0; i < edgeFaces.size();) {
      size_t j = i + 1;
      while (j < edgeFaces.size() && edgeFaces[j].first == edgeFaces[i].first) ++j;
      bool feature = j - i != 2;  // a non-manifold boundary edge is kept as a feature
      if (j - i == 2) {
        feature = glm::dot(normal[edgeFaces[i].second], normal[edgeFaces[i + 1].second]) < cosLimit;
      }
      if (feature) {
        const Edge& e = edgeFaces[i].first;
        feat_[e[0]].push_back(e[1]);
        feat_[e[1]].push_back(e[0]);
        ++featureEdges_;
      }
      i = j;
    }
    for (size_t v = 0; v < feat_.size(); ++v)
      if (isCorner(uint32_t(v))) ++corners_;
  }

  bool isCorner(uint32_t v) const { return !feat_[v].empty() && feat_[v].size() != 2; }

  // The vertices sharing a tet with v, in no particular order (a stamp per vertex instead of a
  // sort: this runs for every vertex in every batch).
  void neighbours(uint32_t v, std::vector<uint32_t>& out) const {
    out.clear();
    if (++stampNow_ == 0) {
      std::fill(stamp_.begin(), stamp_.end(), 0);
      stampNow_ = 1;
    }
    stamp_[v] = stampNow_;
    const std::vector<uint32_t>& star = vt_[v];
    for (size_t i = 0; i < star.size(); ++i) {
      if (i + 4 < star.size()) __builtin_prefetch(&tets_[star[i + 4]]);
      for (uint32_t x : tets_[star[i]])
        if (stamp_[x] != stampNow_) {
          stamp_[x] = stampNow_;
          out.push_back(x);
        }
    }
  }

  double cost(uint32_t v2, uint32_t v1) const {
    const glm::dvec3 p1 = toVec(q_[v1]), d = p1 - toVec(q_[v2]);
    return glm::dot(d, d) + (boundary_[v2] ? 10.0 * std::max(0.0, quadric_[v2].eval(p1)) : 0.0);
  }

  // The boundary rules that need no link: which neighbours v1 may v2 collapse onto at all.
  bool allowedDirection(uint32_t v2, uint32_t v1) const {
    if (isCorner(v2)) return false;
    if (!boundary_[v2]) return true;
    if (!boundary_[v1]) return false;  // a boundary vertex never moves inside
    if (feat_[v2].size() == 2 &&
        std::find(feat_[v2].begin(), feat_[v2].end(), v1) == feat_[v2].end())
      return false;  // along its feature line only
    for (const Tri& f : bf_[v2])
      if (f[0] == v1 || f[1] == v1 || f[2] == v1) return true;  // along a boundary edge
    return false;
  }

  // Appends the vertices and edges of the triangles opposite v in its tets (unsorted).
  void addLinkTriangles(uint32_t v, std::vector<uint32_t>& verts,
                        std::vector<uint64_t>& edges) const {
    for (uint32_t t : vt_[v]) {
      Tri o{};
      int k = 0;
      for (uint32_t x : tets_[t])
        if (x != v) o[k++] = x;
      edges.push_back(pack(o[0], o[1]));
      edges.push_back(pack(o[0], o[2]));
      edges.push_back(pack(o[1], o[2]));
      verts.insert(verts.end(), o.begin(), o.end());
    }
  }

  // Vertices and edges of the link of v as sorted keys, the boundary closed by kOmega.
  void linkOf(uint32_t v, std::vector<uint32_t>& verts, std::vector<uint64_t>& edges) const {
    verts.clear();
    edges.clear();
    addLinkTriangles(v, verts, edges);
    for (const Tri& f : boundaryFacesOf(v)) {
      for (uint32_t x : f)
        if (x != v) edges.push_back(pack(x, kOmega));
      verts.push_back(kOmega);
    }
    sortUnique(verts);
    sortUnique(edges);
  }

  // Default mode: the triangle part of the link condition. A triangle abc in both links means
  // tets (v1, a, b, c) and (v2, a, b, c), which the collapse would turn into one tet twice.
  bool sharedLinkTriangle(uint32_t v1, uint32_t v2) const {
    std::vector<std::pair<uint64_t, uint32_t>>& keys = faceScratch_;
    keys.clear();
    auto key = [&](const Tet& tet, uint32_t v) {
      Tri o{};
      int k = 0;
      for (uint32_t x : tet)
        if (x != v) o[k++] = x;
      std::sort(o.begin(), o.end());
      return std::pair<uint64_t, uint32_t>{(uint64_t(o[0]) << 32) | o[1], o[2]};
    };
    for (uint32_t t : vt_[v2]) keys.push_back(key(tets_[t], v2));
    std::sort(keys.begin(), keys.end());
    for (uint32_t t : vt_[v1])
      if (std::binary_search(keys.begin(), keys.end(), key(tets_[t], v1))) return true;
    return false;
  }

  // The link of a vertex must be a sphere (interior) or a disc (boundary) for its split to be
  // codable as a walk: consistently oriented (every directed edge in one triangle at most, as the
  // decoder's buildLink() demands), every link vertex surrounded by a single fan (Euler's formula
  // alone lets through two discs sharing a vertex, or two spheres sharing two), connected, Euler
  // characteristic 2 or 1. A valid input can still have vertices that fail this (pinched
  // vertices, overlapping tets); they are simply never collapsed.
  bool manifoldVertex(uint32_t v) const {
    // The link's directed edges a -> b, each with the third vertex c of its triangle (a, b, c):
    // sorted, the edges out of a are a's fan, one arc b -> c per triangle at a.
    std::vector<std::pair<uint64_t, uint32_t>>& directed = mvDirected_;
    std::vector<uint32_t>& verts = mvVerts_;
    directed.clear();
    verts.clear();
    const size_t triangles = vt_[v].size();
    for (uint32_t t : vt_[v]) {
      const Tet& tet = tets_[t];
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

  // manifoldVertex() remembered until the vertex's star changes.
  bool manifoldCached(uint32_t v) {
    if (manifoldState_[v] == 0) manifoldState_[v] = manifoldVertex(v) ? 1 : 2;
    return manifoldState_[v] == 1;
  }

  bool validCollapse(uint32_t v2, uint32_t v1) {
    // Feature lines: collapsing along one must not merge two feature edges of a triangle.
    if (feat_[v2].size() == 2)
      for (uint32_t w : feat_[v2])
        if (w != v1 && std::find(feat_[v1].begin(), feat_[v1].end(), w) != feat_[v1].end())
          return false;
    // Geometric validity on the decoder's coordinates (first: it is the cheapest test).
    for (uint32_t t : vt_[v2]) {
      const Tet& tet = tets_[t];
      if (hasTetVertex(tet, v1)) continue;
      std::array<std::array<int32_t, 3>, 4> p;
      for (int k = 0; k < 4; ++k) p[k] = q_[tet[k] == v2 ? v1 : tet[k]];
      if (orientExact(p[0], p[1], p[2], p[3]) <= 0) return false;
    }
    if (!manifoldCached(v1) || !manifoldCached(v2)) return false;

    // Requirements 2 and 3 (and the triangle part of the link condition in default mode).
    linkOf(v1, lv1_, le1_);
    linkOf(v2, lv2_, le2_);
    std::vector<uint32_t>& ev = lev_;
    std::vector<uint64_t>& ee = lee_;
    ev.clear();
    ee.clear();
    for (uint32_t t : vt_[v1]) {
      if (!hasTetVertex(tets_[t], v2)) continue;
      uint32_t a = kNone, b = kNone;
      for (uint32_t x : tets_[t])
        if (x != v1 && x != v2) (a == kNone ? a : b) = x;
      ee.push_back(pack(a, b));
      ev.push_back(a);
      ev.push_back(b);
    }
    if (ee.empty()) return false;  // not an edge
    for (const Tri& f : boundaryFacesOf(v1)) {
      if (f[0] != v2 && f[1] != v2 && f[2] != v2) continue;
      for (uint32_t x : f)
        if (x != v1 && x != v2) {
          ee.push_back(pack(x, kOmega));
          ev.push_back(x);
        }
      ev.push_back(kOmega);
    }
    sortUnique(ev);
    sortUnique(ee);
    if (!intersectionWithin(lv1_, lv2_, ev)) return false;
    if (!intersectionWithin(le1_, le2_, ee)) return false;
    if (!opt_.paper && sharedLinkTriangle(v1, v2)) return false;

    return true;
  }

  void eraseFrom(std::vector<uint32_t>& list, uint32_t x) {
    auto it = std::find(list.begin(), list.end(), x);
    if (it != list.end()) {
      *it = list.back();
      list.pop_back();
    }
  }

  // `touched`: every vertex whose star the collapse changes (v1 and v2's neighbours).
  Collapse collapse(uint32_t v2, uint32_t v1, const std::vector<uint32_t>& touched) {
    for (uint32_t x : touched) manifoldState_[x] = 0;
    manifoldState_[v1] = 0;
    Collapse c;
    c.keep = v1;
    c.removed = v2;
    for (uint32_t t : vt_[v2]) {
      Tet& tet = tets_[t];
      if (hasTetVertex(tet, v1)) {
        uint32_t a = kNone, b = kNone;
        for (uint32_t x : tet)
          if (x != v1 && x != v2) (a == kNone ? a : b) = x;
        c.cut.push_back({std::min(a, b), std::max(a, b)});
        for (uint32_t x : tet)
          if (x != v2) eraseFrom(vt_[x], t);
        alive_[t] = 0;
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
        vt_[v1].push_back(t);
      }
    }
    std::sort(c.cut.begin(), c.cut.end());
    std::sort(c.removedSide.begin(), c.removedSide.end());
    vt_[v2].clear();
    vAlive_[v2] = 0;
    --aliveVertices_;
    quadric_[v1].add(quadric_[v2]);
    for (uint32_t w : feat_[v2]) {
      eraseFrom(feat_[w], v2);
      if (w != v1 && std::find(feat_[w].begin(), feat_[w].end(), v1) == feat_[w].end()) {
        feat_[w].push_back(v1);
        feat_[v1].push_back(w);
      }
    }
    feat_[v2].clear();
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

  std::vector<Collapse> runBatch(uint32_t target) {
    const uint32_t nv = uint32_t(vt_.size());
    std::vector<uint8_t> blocked(nv, 0);
    std::vector<std::pair<double, uint32_t>> order;
    std::vector<uint32_t> nb;
    // Visit order: each vertex by its cheapest allowed collapse. The cost only changes where a
    // collapse changed a star, so it is recomputed for those vertices alone (the order is a
    // heuristic; every collapse is checked afresh below).
    for (uint32_t v2 = 0; v2 < nv; ++v2) {
      if (!vAlive_[v2] || isCorner(v2)) continue;
      if (dirty_[v2]) {
        neighbours(v2, nb);
        double best = INFINITY;
        for (uint32_t v1 : nb)
          if (allowedDirection(v2, v1)) best = std::min(best, cost(v2, v1));
        best_[v2] = best;
        dirty_[v2] = 0;
      }
      if (best_[v2] < INFINITY) order.push_back({best_[v2], v2});
    }
    std::sort(order.begin(), order.end());

    std::vector<Collapse> batch;
    std::vector<std::pair<double, uint32_t>> tries;
    std::vector<uint32_t> n1;
    for (const auto& [c0, v2] : order) {
      if (aliveVertices_ <= target) break;
      if (blocked[v2]) continue;
      neighbours(v2, nb);
      tries.clear();
      for (uint32_t v1 : nb)
        if (!blocked[v1] && allowedDirection(v2, v1)) tries.push_back({cost(v2, v1), v1});
      std::sort(tries.begin(), tries.end());
      for (const auto& [c, v1] : tries) {
        if (!validCollapse(v2, v1)) continue;
        // Requirement 1: no later edge of this batch may touch a tet of these two stars.
        neighbours(v1, n1);
        for (uint32_t x : nb) blocked[x] = dirty_[x] = 1;
        for (uint32_t x : n1) blocked[x] = dirty_[x] = 1;
        blocked[v1] = blocked[v2] = dirty_[v1] = 1;
        batch.push_back(collapse(v2, v1, nb));
        break;
      }
    }
    return batch;
  }

  const std::vector<std::array<int32_t, 3>>& q_;
  SimplifyOptions opt_;
  std::vector<Tet> tets_;
  std::vector<uint8_t> alive_;
  std::vector<std::vector<uint32_t>> vt_;
  std::vector<uint8_t> vAlive_, boundary_;
  std::vector<uint8_t> manifoldState_;  // 0 unknown, 1 manifold link, 2 not
  std::vector<std::vector<Tri>> bf_;    // boundary faces through each vertex, outward
  std::vector<double> best_;            // cheapest allowed collapse of each vertex
  std::vector<uint8_t> dirty_;          // best_ needs recomputing
  mutable std::vector<uint32_t> stamp_;
  mutable uint32_t stampNow_ = 0;
  std::vector<Quadric> quadric_;
  std::vector<std::vector<uint32_t>> feat_;
  uint32_t aliveVertices_ = 0;
  uint64_t aliveTets_ = 0, featureEdges_ = 0, corners_ = 0;
  // Scratch space, reused to keep allocation out of the inner loops.
  std::vector<uint32_t> lv1_, lv2_, lev_;
  std::vector<uint64_t> le1_, le2_, lee_;
  mutable std::vector<std::pair<uint64_t, uint32_t>> faceScratch_;
  mutable std::vector<Tri> bfScratch_;
  mutable std::vector<uint32_t> mvVerts_;
  mutable std::vector<std::pair<uint64_t, uint32_t>> mvDirected_;
};

}  // namespace

SimplifyResult simplify(const QuantizedMesh& mesh, const SimplifyOptions& options) {
  Simplifier s(mesh, options);
  return s.run();
}

}  // namespace tetspray
