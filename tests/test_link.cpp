// Links (decoder/refine.h): every vertex's link, built through the table of global vertices, is
// the same whatever that table's build number and history (also across its wrap to 0), and its
// neighbours (bit rows for links of up to Link::kMatrixMax vertices, lists for larger ones) are
// exactly the edges of its triangles, as walkChoices and adjacent() report them.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "decoder/orient.h"
#include "decoder/refine.h"

namespace tetspray {
namespace {

using P = std::array<uint32_t, 3>;

// Adds tet (a, b, c, d), positively oriented on `q`.
void addTet(RefineMesh& m, const std::vector<P>& q, Tet t) {
  if (orient3dExact(q[t[0]], q[t[1]], q[t[2]], q[t[3]]) < 0) std::swap(t[0], t[1]);
  m.tets.push_back(t);
}

// An n x n x n block of cubes, 6 tets each around the cube's main diagonal (Kuhn's
// triangulation): links of 4 to 14 vertices, open on the block's faces.
RefineMesh cubes(uint32_t n, std::vector<P>& q) {
  const uint32_t s = n + 1;
  auto id = [&](uint32_t x, uint32_t y, uint32_t z) { return (z * s + y) * s + x; };
  q.clear();
  for (uint32_t z = 0; z < s; ++z)
    for (uint32_t y = 0; y < s; ++y)
      for (uint32_t x = 0; x < s; ++x) q.push_back({x, y, z});
  RefineMesh m;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (uint32_t z = 0; z < n; ++z)
    for (uint32_t y = 0; y < n; ++y)
      for (uint32_t x = 0; x < n; ++x)
        for (const auto& p : perms) {
          uint32_t c[3] = {x, y, z};
          Tet t;
          t[0] = id(c[0], c[1], c[2]);
          for (int i = 0; i < 3; ++i) {
            ++c[p[i]];
            t[i + 1] = id(c[0], c[1], c[2]);
          }
          addTet(m, q, t);
        }
  EXPECT_TRUE(m.rebuildIncidence(uint32_t(q.size())));
  return m;
}

// Two apexes over a ring of n vertices, one tet (apex, apex, r_i, r_i+1) per ring edge: each
// apex's link has n + 1 vertices, more than Link::kMatrixMax for n = 100.
RefineMesh bipyramid(uint32_t n, std::vector<P>& q) {
  q = {{1000, 1000, 0}, {1000, 1000, 2000}};
  for (uint32_t i = 0; i < n; ++i) {
    // A convex ring on the grid: points of a circle, rounded.
    const double a = 6.283185307179586 * i / n;
    q.push_back({uint32_t(1000 + std::lround(900 * std::cos(a))),
                 uint32_t(1000 + std::lround(900 * std::sin(a))), 1000});
  }
  RefineMesh m;
  for (uint32_t i = 0; i < n; ++i) addTet(m, q, {0, 1, 2 + i, 2 + (i + 1) % n});
  EXPECT_TRUE(m.rebuildIncidence(uint32_t(q.size())));
  return m;
}

// The undirected edges of the link's triangles, in local numbers.
std::set<std::pair<uint32_t, uint32_t>> triangleEdges(const Link& link) {
  std::set<std::pair<uint32_t, uint32_t>> e;
  for (const auto& t : link.tris)
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = t[i], b = t[(i + 1) % 3];
      e.insert({std::min(a, b), std::max(a, b)});
    }
  return e;
}

void expectNeighboursAreTheEdges(const Link& link, uint32_t v) {
  const auto edges = triangleEdges(link);
  const uint32_t d = link.size();
  for (uint32_t a = 0; a < d; ++a) {
    Walk w;
    w.reset(d, false);
    w.push(a);
    std::vector<uint32_t> got;
    walkChoices(link, w, WalkCoding{}, got);
    std::vector<uint32_t> want;
    for (uint32_t b = 0; b < d; ++b) {
      const bool edge = edges.count({std::min(a, b), std::max(a, b)}) > 0;
      if (edge) want.push_back(b);
      EXPECT_EQ(link.adjacent(a, b), edge) << "vertex " << v << ", local " << a << " - " << b;
    }
    EXPECT_EQ(got, want) << "vertex " << v << ", neighbours of local " << a;
  }
}

void expectSameLink(const Link& a, const Link& b, uint32_t v) {
  EXPECT_EQ(a.verts, b.verts) << "vertex " << v;
  EXPECT_EQ(a.tris, b.tris) << "vertex " << v;
  EXPECT_EQ(a.triTet, b.triTet) << "vertex " << v;
  EXPECT_EQ(a.onBorder, b.onBorder) << "vertex " << v;
  EXPECT_EQ(a.open, b.open) << "vertex " << v;
}

void checkAllLinks(const RefineMesh& m, bool expectLarge) {
  Link fresh, wrapping;
  bool sawLarge = false, sawSmall = false;
  for (uint32_t v = 0; v < m.vertexCount(); ++v) {
    Link once;  // a table of its own, never used before
    ASSERT_TRUE(buildLink(m, v, once)) << "vertex " << v;
    ASSERT_TRUE(buildLink(m, v, fresh)) << "vertex " << v;
    // `wrapping` builds the link of v after one of v - 1 and a wrap of its build number to 0:
    // the wrap restarts the numbers at 1, which the previous pass's v - 1 (now its neighbour)
    // left in the table, so that without the table's reset at the wrap the vertices the two
    // links share would look seen already.
    ASSERT_TRUE(buildLink(m, (v + m.vertexCount() - 1) % m.vertexCount(), wrapping));
    wrapping.build = UINT32_MAX;
    ASSERT_TRUE(buildLink(m, v, wrapping)) << "vertex " << v;
    EXPECT_EQ(wrapping.build, 1u);
    expectSameLink(once, fresh, v);
    expectSameLink(once, wrapping, v);
    // Local order: ascending global numbers, each vertex of the star's faces once.
    EXPECT_TRUE(std::is_sorted(once.verts.begin(), once.verts.end()));
    std::set<uint32_t> seen;
    for (uint32_t t : m.vertexTets[v])
      for (uint32_t x : m.tets[t])
        if (x != v) seen.insert(x);
    EXPECT_EQ(std::vector<uint32_t>(seen.begin(), seen.end()), once.verts) << "vertex " << v;
    expectNeighboursAreTheEdges(wrapping, v);
    (once.size() > Link::kMatrixMax ? sawLarge : sawSmall) = true;
  }
  EXPECT_TRUE(sawSmall);
  EXPECT_EQ(sawLarge, expectLarge);
}

TEST(Link, CubesSameWhateverTheBuildNumber) {
  std::vector<P> q;
  const RefineMesh m = cubes(4, q);
  checkAllLinks(m, false);
}

TEST(Link, LargeLinksListTheirNeighbours) {
  std::vector<P> q;
  const RefineMesh m = bipyramid(100, q);
  checkAllLinks(m, true);
}

}  // namespace
}  // namespace tetspray
