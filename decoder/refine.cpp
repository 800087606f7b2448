// Link construction, the skirt walk code and the vertex split (paper section 4.1).
#include "decoder/refine.h"

#include <algorithm>

#include "decoder/sort.h"

namespace tetspray {

bool RefineMesh::rebuildIncidence(uint32_t vertices) {
  vertexTets.assign(vertices, {});
  for (size_t t = 0; t < tets.size(); ++t) {
    const Tet& tet = tets[t];
    for (int i = 0; i < 4; ++i) {
      if (tet[i] >= vertices) return false;
      for (int j = 0; j < i; ++j)
        if (tet[i] == tet[j]) return false;
    }
    for (uint32_t v : tet) vertexTets[v].push_back(static_cast<uint32_t>(t));
  }
  return true;
}

namespace {

// The common case, a link of at most Link::kMatrixMax vertices: a d x d table of directed edges
// gives every lookup in one step, and its bit rows are the neighbours (Link::nbrRow).
bool buildSmallLink(Link& link) {
  const uint32_t d = link.size();
  link.matrix.assign(size_t(d) * d, 0);
  uint64_t out[Link::kMatrixMax], in[Link::kMatrixMax];  // directed edges as bit rows
  std::fill_n(out, d, 0);
  std::fill_n(in, d, 0);
  for (uint32_t i = 0; i < link.tris.size(); ++i) {
    const auto& t = link.tris[i];
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      uint16_t& slot = link.matrix[size_t(a) * d + b];
      // A directed edge twice means two triangles on the same side of an edge: not a manifold.
      if (slot) return false;
      slot = uint16_t(i + 1);
      out[a] |= uint64_t(1) << b;
      in[b] |= uint64_t(1) << a;
    }
  }
  link.onBorder.assign(d, 0);
  link.open = false;
  for (uint32_t a = 0; a < d; ++a) {
    // An edge seen in one direction only lies on the border.
    if (out[a] != in[a]) link.onBorder[a] = 1, link.open = true;
    link.nbrRow[a] = out[a] | in[a];
  }
  return true;
}

}  // namespace

bool buildLink(const RefineMesh& mesh, uint32_t v, Link& link) {
  link.matrix.clear();
  const std::vector<uint32_t>& star = mesh.vertexTets[v];
  link.verts.clear();
  link.tris.clear();
  link.triTet.clear();
  const size_t n = star.size();
#if defined(__GNUC__)
  // The star's tets lie anywhere in the tet array: ask for all of them at once, so that their
  // cache misses overlap instead of following one another.
  for (uint32_t t : star) __builtin_prefetch(&mesh.tets[t]);
#endif
  for (size_t i = 0; i < n; ++i) {
    const uint32_t t = star[i];
    const Tet& tet = mesh.tets[t];
    int k = 0;
    while (k < 4 && tet[k] != v) ++k;
    if (k == 4) return false;
    Tri f = tetFace(tet, k);  // outward from the tet, so away from v
    link.tris.push_back({f[0], f[1], f[2]});
    link.triTet.push_back(t);
  }
  // Distinct vertices through a table indexed by global vertex (first come, first numbered),
  // then sorted: the canonical local order. Only the link's vertices are touched, and the
  // tets' neighbours are near in memory as they are in space often enough that this beats an
  // open-addressing table that has to be cleared for every link.
  const uint32_t nv = mesh.vertexCount();
  if (link.seenIn.size() < nv) {
    link.seenIn.resize(nv, 0);
    link.localOf.resize(nv);
  }
  if (++link.build == 0) {  // wrapped: every entry may look current
    std::fill(link.seenIn.begin(), link.seenIn.end(), 0);
    link.build = 1;
  }
  const uint32_t build = link.build;
  for (auto& f : link.tris)
    for (uint32_t g : f) {
      if (g >= nv) return false;
      if (link.seenIn[g] != build) {
        link.seenIn[g] = build;
        link.verts.push_back(g);
      }
    }
  const uint32_t d = link.size();
#if defined(__wasm__)
  // WebAssembly (without SIMD) runs the count below as d^2 scalar steps: 5 % slower there.
  constexpr uint32_t kRankSortMax = 0;
#else
  constexpr uint32_t kRankSortMax = 32;
#endif
  if (d <= kRankSortMax) {
    // Nearly every link: the vertices are distinct, so each one's place is the count of those
    // below it. No branch to mispredict, and the inner loop vectorizes, where an insertion sort
    // of a link's ~20 vertices mispredicted about once per vertex (4 % of native decoding time).
    // Either way the order is the same.
    uint32_t sorted[kRankSortMax > 0 ? kRankSortMax : 1];
    const uint32_t* g = link.verts.data();
    for (uint32_t i = 0; i < d; ++i) {
      uint32_t below = 0;
      for (uint32_t j = 0; j < d; ++j) below += g[j] < g[i];
      sorted[below] = g[i];
    }
    std::copy(sorted, sorted + d, link.verts.begin());
  } else {
    sortAscending(link.verts.begin(), link.verts.end());
  }
  for (uint32_t i = 0; i < d; ++i) link.localOf[link.verts[i]] = i;
  for (auto& tri : link.tris)
    for (uint32_t& x : tri) x = link.localOf[x];

  if (d <= Link::kMatrixMax && link.tris.size() < 0xFFFF) return buildSmallLink(link);

  // Directed edges grouped by their first vertex and ascending in their second: two stable
  // counting sorts (by second vertex, then by first), linear in the link's size.
  const uint32_t edgeCount = uint32_t(link.tris.size() * 3);
  std::vector<std::array<uint32_t, 3>>& bySecond = link.edgeScratch;  // (from, to, triangle)
  bySecond.resize(edgeCount);
  std::vector<uint32_t>& fill = link.nbrStart;  // borrowed as a cursor, rebuilt below
  fill.assign(d + 1, 0);
  for (const auto& t : link.tris)
    for (uint32_t x : t) ++fill[x + 1];  // each vertex of a triangle ends one of its edges
  for (uint32_t i = 0; i < d; ++i) fill[i + 1] += fill[i];
  for (uint32_t i = 0; i < link.tris.size(); ++i)
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = link.tris[i][e], b = link.tris[i][(e + 1) % 3];
      bySecond[fill[b]++] = {a, b, i};
    }
  link.outStart.assign(d + 1, 0);
  for (const auto& t : link.tris)
    for (uint32_t x : t) ++link.outStart[x + 1];
  for (uint32_t i = 0; i < d; ++i) link.outStart[i + 1] += link.outStart[i];
  link.outTo.resize(edgeCount);
  link.outTri.resize(edgeCount);
  fill.assign(link.outStart.begin(), link.outStart.end() - 1);
  for (const auto& e : bySecond) {
    link.outTo[fill[e[0]]] = e[1];
    link.outTri[fill[e[0]]++] = e[2];
  }
  // A directed edge twice means two triangles on the same side of an edge: not a manifold.
  for (uint32_t a = 0; a < d; ++a)
    for (uint32_t k = link.outStart[a] + 1; k < link.outStart[a + 1]; ++k)
      if (link.outTo[k] == link.outTo[k - 1]) return false;

  // Undirected neighbours, ascending; an edge seen in one direction only lies on the border.
  link.onBorder.assign(d, 0);
  link.open = false;
  link.nbrs.clear();
  link.nbrStart.assign(d + 1, 0);
  // Border edges b -> a, seen from a, as (b << 32) | a: sorted as integers, they are grouped by b
  // and ascending in a.
  std::vector<uint64_t>& inEdges = link.borderIn;
  inEdges.clear();
  for (uint32_t a = 0; a < d; ++a)
    for (uint32_t k = link.outStart[a]; k < link.outStart[a + 1]; ++k) {
      const uint32_t b = link.outTo[k];
      if (link.triangleWith(b, a) == kNone) {
        link.onBorder[a] = link.onBorder[b] = 1;
        link.open = true;
        inEdges.push_back(uint64_t(b) << 32 | a);
      }
    }
  sortAscending(inEdges.begin(), inEdges.end());
  size_t in = 0;
  for (uint32_t a = 0; a < d; ++a) {
    const size_t first = link.nbrs.size();
    for (uint32_t k = link.outStart[a]; k < link.outStart[a + 1]; ++k)
      link.nbrs.push_back(link.outTo[k]);
    for (; in < inEdges.size() && uint32_t(inEdges[in] >> 32) == a; ++in)
      link.nbrs.push_back(uint32_t(inEdges[in]));
    sortAscending(link.nbrs.begin() + first, link.nbrs.end());
    link.nbrStart[a + 1] = uint32_t(link.nbrs.size());
  }
  return true;
}

void startChoices(const Link& link, bool open, const WalkCoding& coding,
                  std::vector<uint32_t>& out) {
  out.clear();
  for (uint32_t i = 0; i < link.size(); ++i)
    if (!(open && coding.openStartOnBorder) || link.onBorder[i]) out.push_back(i);
}

void walkChoices(const Link& link, const Walk& walk, const WalkCoding& coding,
                 std::vector<uint32_t>& out) {
  out.clear();
  const uint32_t cur = walk.verts.back();
  const uint32_t prev = walk.verts.size() >= 2 ? walk.verts[walk.verts.size() - 2] : kNone;
  auto offer = [&](uint32_t n) {
    if (n == prev) return;
    if (coding.pruneVisited) {
      // A simple walk never revisits a vertex; a closed one may return to its start once it has
      // at least two edges.
      const bool visited = walk.contains(n);
      if (visited && !(!walk.open && n == walk.verts[0] && walk.verts.size() >= 3)) return;
    }
    out.push_back(n);
  };
  if (!link.matrix.empty()) {  // a small link: its neighbour rows, ascending
    for (uint64_t m = link.nbrRow[cur]; m; m &= m - 1) offer(lowestSetBit(m));
    return;
  }
  for (uint32_t i = link.nbrStart[cur]; i < link.nbrStart[cur + 1]; ++i) offer(link.nbrs[i]);
}

namespace {
uint32_t readChoice(BitReader& in, uint32_t n, bool truncated) {
  if (truncated) return readTruncated(in, n);
  return in.bits(bitsFor(n));
}
}  // namespace

bool readWalk(BitReader& in, const Link& link, const WalkCoding& coding, Walk& walk,
              WalkBits* bits) {
  const uint64_t p0 = in.position();
  walk.reset(link.size(), link.open ? in.bit() != 0 : false);
  std::vector<uint32_t>& choices = link.choices;
  startChoices(link, walk.open, coding, choices);
  if (choices.empty()) return false;
  const uint32_t s = readChoice(in, static_cast<uint32_t>(choices.size()), coding.truncated);
  if (!in.ok() || s >= choices.size()) return false;
  walk.push(choices[s]);
  const uint64_t p1 = in.position();
  // A simple walk has at most d vertices, so this loop ends even on a hostile stream.
  for (;;) {
    walkChoices(link, walk, coding, choices);
    if (choices.empty()) return false;
    const uint32_t c = readChoice(in, static_cast<uint32_t>(choices.size()), coding.truncated);
    if (!in.ok() || c >= choices.size()) return false;
    const uint32_t next = choices[c];
    if (!walk.open && next == walk.verts[0]) {
      if (walk.verts.size() < 3) return false;
      break;  // the cycle closed
    }
    if (walk.contains(next)) return false;
    walk.push(next);
    if (walk.open && link.onBorder[next]) {
      const uint32_t stop = in.bit();
      if (!in.ok()) return false;
      if (stop) break;
    }
    if (walk.verts.size() > link.size()) return false;
  }
  if (walk.open && !link.onBorder[walk.verts[0]]) return false;
  if (bits) {
    bits->start += p1 - p0;
    bits->loop += in.position() - p1;
  }
  return true;
}

namespace {

// The index in `tet` of the corner of link triangle t that is not on the link edge a - b: the
// face opposite it is the one through v (or the vertex that took v's place) and that edge.
int cornerOffEdge(const RefineMesh& mesh, const Link& link, uint32_t t, uint32_t a, uint32_t b) {
  const auto& tri = link.tris[t];
  const uint32_t c = tri[0] != a && tri[0] != b   ? tri[0]
                     : tri[1] != a && tri[1] != b ? tri[1]
                                                  : tri[2];
  const Tet& tet = mesh.tets[link.triTet[t]];
  const uint32_t g = link.verts[c];
  int k = 0;
  while (k < 3 && tet[k] != g) ++k;
  return k;
}

// Updates mesh.boundaryFaces after the split of v along `walk` that made the tets from firstNew
// on (one per walk edge, in walk order). Only faces through a walk edge or through both v and the
// new vertex change: across a link edge off the walk, both triangles lie on the same side of the
// walk (the flood crossed that edge), so their tets still share the face through it, and faces
// opposite v keep their vertices. Across walk edge x -> y, the triangle on the left (x -> y) went
// to the new vertex and the one on the right (y -> x) stayed with v; each now shares its face
// through x and y with the new tet (created, y, x, v) of that edge, which leaves that face a
// boundary face only where the link had no triangle on that side. The new tets share their faces
// through created and v with the new tets of the neighbouring walk edges, except at the ends of an
// open walk.
void updateBoundaryFaces(RefineMesh& mesh, const Link& link, const Walk& walk, size_t edgesInWalk,
                         size_t firstNew) {
  const size_t n = walk.verts.size();
  for (size_t i = 0; i < edgesInWalk; ++i) {
    const uint32_t x = walk.verts[i], y = walk.verts[i + 1 < n ? i + 1 : 0];
    const uint32_t left = link.triangleWith(x, y), right = link.triangleWith(y, x);
    for (uint32_t t : {left, right})
      if (t != kNone)
        mesh.boundaryFaces[link.triTet[t]] &= uint8_t(~(1u << cornerOffEdge(mesh, link, t, x, y)));
    // Faces of (created, y, x, v): 0 = (y, x, v), 1 = (created, x, v), 2 = (created, y, v),
    // 3 = (created, y, x) (tetFace).
    uint8_t flags = 0;
    if (right == kNone) flags |= 1;
    if (walk.open && i == 0) flags |= 2;
    if (walk.open && i + 1 == edgesInWalk) flags |= 4;
    if (left == kNone) flags |= 8;
    mesh.boundaryFaces[firstNew + i] = flags;
  }
}

}  // namespace

bool applySplit(RefineMesh& mesh, uint32_t v, const Link& link, const Walk& walk,
                std::vector<std::pair<uint32_t, Tet>>* undo) {
  const size_t n = walk.verts.size();
  const size_t edgesInWalk = walk.open ? n - 1 : n;
  if (edgesInWalk < 1) return false;
  // Position of each local vertex on the walk, to test walk edges in constant time.
  std::vector<uint32_t>& at = link.walkPos;
  at.assign(link.size(), kNone);
  for (size_t i = 0; i < n; ++i) at[walk.verts[i]] = uint32_t(i);
  // The walk's vertex after walk.verts[i] (i < edgesInWalk), without a division.
  auto after = [&](size_t i) { return walk.verts[i + 1 < n ? i + 1 : 0]; };
  const uint32_t last = uint32_t(n - 1);
  auto isWalkEdge = [&](uint32_t a, uint32_t b) {
    const uint32_t i = at[a], j = at[b];
    if (i == kNone || j == kNone) return false;
    if (j == i + 1 || i == j + 1) return true;
    return !walk.open && ((i == last && j == 0) || (j == last && i == 0));
  };
  for (size_t i = 0; i < edgesInWalk; ++i)
    if (!link.adjacent(walk.verts[i], after(i))) return false;
#if defined(__GNUC__)
  // The walk's vertices get the new tets at the end; their incidence lists lie anywhere in
  // memory, so ask for them now and let the flood fill below hide the wait.
  for (uint32_t w : walk.verts) __builtin_prefetch(&mesh.vertexTets[link.verts[w]]);
#endif

  // Flood the new vertex's side from the triangles left of the walk, never crossing it.
  std::vector<uint16_t>& side = link.side;
  side.assign(link.tris.size(), 0);
  std::vector<uint32_t>& stack = link.stack;
  stack.clear();
  size_t taken = 0;  // triangles on the new vertex's side
  for (size_t i = 0; i < edgesInWalk; ++i) {
    uint32_t t = link.triangleWith(walk.verts[i], after(i));
    if (t != kNone && !side[t]) {
      side[t] = 1;
      ++taken;
      stack.push_back(t);
    }
  }
  while (!stack.empty()) {
    uint32_t t = stack.back();
    stack.pop_back();
    const auto& tri = link.tris[t];
    for (int e = 0; e < 3; ++e) {
      uint32_t a = tri[e], b = tri[(e + 1) % 3];
      if (isWalkEdge(a, b)) continue;
      uint32_t o = link.triangleWith(b, a);
      if (o != kNone && !side[o]) {
        side[o] = 1;
        ++taken;
        stack.push_back(o);
      }
    }
  }
#if defined(__GNUC__)
  for (uint32_t w : walk.verts) {
    const std::vector<uint32_t>& list = mesh.vertexTets[link.verts[w]];
    __builtin_prefetch(list.data() + list.size(), 1);
  }
#endif
  // The walk must separate: no triangle right of it may have been reached.
  for (size_t i = 0; i < edgesInWalk; ++i) {
    uint32_t t = link.triangleWith(after(i), walk.verts[i]);
    if (t != kNone && side[t]) return false;
  }

  const uint32_t created = mesh.vertexCount();
  mesh.vertexTets.emplace_back();
  std::vector<uint32_t>& vStar = mesh.vertexTets[v];
  std::vector<uint32_t>& nStar = mesh.vertexTets[created];
  nStar.reserve(taken + edgesInWalk);  // its size, at once
  // v's star was link.triTet (buildLink keeps its order): the triangles' sides split it in two.
  vStar.clear();
  for (size_t t = 0; t < link.tris.size(); ++t) {
    if (!side[t]) {
      vStar.push_back(link.triTet[t]);
      continue;
    }
    Tet& tet = mesh.tets[link.triTet[t]];
    if (undo) undo->push_back({link.triTet[t], tet});
    for (uint32_t& x : tet)
      if (x == v) x = created;
    nStar.push_back(link.triTet[t]);
  }
  const size_t firstNew = mesh.tets.size();
  for (size_t i = 0; i < edgesInWalk; ++i) {
    const uint32_t x = link.verts[walk.verts[i]], y = link.verts[after(i)];
    const uint32_t id = static_cast<uint32_t>(mesh.tets.size());
    mesh.tets.push_back({created, y, x, v});
    mesh.vertexTets[created].push_back(id);
    mesh.vertexTets[v].push_back(id);
    mesh.vertexTets[x].push_back(id);
    mesh.vertexTets[y].push_back(id);
  }
  if (mesh.trackBoundary) {
    mesh.boundaryFaces.resize(mesh.tets.size());
    updateBoundaryFaces(mesh, link, walk, edgesInWalk, firstNew);
  }
  return true;
}

}  // namespace tetspray
