// Positions to the grid, every tet kept positive (quantize.h).
#include "encoder/quantize.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "decoder/orient.h"

namespace tetspray {

namespace {

using G = std::array<int32_t, 3>;

struct Grid {
  const TetMesh& mesh;
  const Incidence inc;
  std::vector<G>& q;
  std::vector<std::array<double, 3>> exact;  // true positions in grid units

  bool positive(uint32_t t) const {
    const Tet& x = mesh.tets[t];
    return orient3dExact(q[x[0]], q[x[1]], q[x[2]], q[x[3]]) > 0;
  }
  // Non-positive tets around v, were v at p.
  uint32_t badAround(uint32_t v, const G& p) {
    const G keep = q[v];
    q[v] = p;
    uint32_t bad = 0;
    for (uint32_t i = inc.offsets[v]; i < inc.offsets[v + 1]; ++i) bad += !positive(inc.tetIds[i]);
    q[v] = keep;
    return bad;
  }
  double distance2(uint32_t v, const G& p) const {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += (p[k] - exact[v][k]) * (p[k] - exact[v][k]);
    return s;
  }
};

// Moves v, within kMaxQuantizationMove steps of its nearest grid point, to where tet `target` is
// positive with the fewest non-positive tets left around v, and nearest to v's true position
// among those; never to where more tets around v are bad than now. True if v moved. Accepting a
// move that only trades one bad tet for another lets the next vertex fix that one.
bool improve(Grid& g, uint32_t v, uint32_t target, const G& nearest, int32_t qmax,
             const int reach[3], uint32_t allowWorse) {
  const G start = g.q[v];
  const uint32_t now = g.badAround(v, start);
  G best = start;
  uint32_t bestBad = now + 1;
  double bestD = 0;
  for (int dx = -reach[0]; dx <= reach[0]; ++dx)
    for (int dy = -reach[1]; dy <= reach[1]; ++dy)
      for (int dz = -reach[2]; dz <= reach[2]; ++dz) {
        const G p{nearest[0] + dx, nearest[1] + dy, nearest[2] + dz};
        if (p == start) continue;
        if (std::min({p[0], p[1], p[2]}) < 0 || std::max({p[0], p[1], p[2]}) > qmax) continue;
        g.q[v] = p;
        const bool fixes = g.positive(target);
        g.q[v] = start;
        if (!fixes) continue;
        const uint32_t bad = g.badAround(v, p);
        const double d = g.distance2(v, p);
        if (bad < bestBad || (bad == bestBad && d < bestD)) {
          best = p;
          bestBad = bad;
          bestD = d;
        }
      }
  if (bestBad > now + allowWorse) return false;
  g.q[v] = best;
  return true;
}

// The stream stores the grid's corners as f32 (docs/FORMAT.md §3): each moves outwards to the
// nearest float, so that the grid still holds every input position (a relative move of 2^-24,
// far below a 2^-16 grid step). A flat axis stays flat. checkInput refused coordinates no float
// can hold.
void floatCorners(double& lo, double& hi) {
  if (!(hi > lo)) {
    lo = hi = double(float(lo));
    return;
  }
  float l = float(lo), h = float(hi);
  if (double(l) > lo) l = std::nextafter(l, -INFINITY);
  if (double(h) < hi) h = std::nextafter(h, INFINITY);
  lo = l;
  hi = h;
}

// One try on a grid whose corners lie `margin` steps outside the bounding box (0: on it). False,
// with `failed` set to a bad tet, if some tet stays flat or inverted.
bool attempt(const TetMesh& mesh, unsigned bits, int margin, Quantization& out, uint32_t& failed) {
  out = Quantization();
  for (int k = 0; k < 3; ++k) {
    out.lo[k] = INFINITY;
    out.hi[k] = -INFINITY;
  }
  for (const Vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) {
      out.lo[k] = std::min(out.lo[k], p[k]);
      out.hi[k] = std::max(out.hi[k], p[k]);
    }
  const double steps = double((uint64_t(1) << bits) - 1);
  for (int k = 0; k < 3; ++k) {
    const double pad = (out.hi[k] - out.lo[k]) * margin / (steps - 2 * margin);
    out.lo[k] -= pad;
    out.hi[k] += pad;
  }
  for (int k = 0; k < 3; ++k) floatCorners(out.lo[k], out.hi[k]);
  out.margin = margin;
  Grid g{mesh, vertexTets(mesh), out.q, {}};
  out.q.resize(mesh.vertexCount());
  g.exact.resize(mesh.vertexCount());
  for (size_t v = 0; v < mesh.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k) {
      const double range = out.hi[k] - out.lo[k];
      g.exact[v][k] = range > 0 ? (mesh.positions[v][k] - out.lo[k]) / range * steps : 0;
      out.q[v][k] = int32_t(std::llround(g.exact[v][k]));
    }
  const std::vector<G> nearest = out.q;
  int reach[3];
  for (int k = 0; k < 3; ++k) reach[k] = out.hi[k] > out.lo[k] ? kMaxQuantizationMove : 0;

  std::vector<uint32_t> bad;
  for (uint32_t t = 0; t < mesh.tets.size(); ++t)
    if (!g.positive(t)) bad.push_back(t);
  out.flatAfterRounding = bad.size();
  // Each pass moves the vertices of the tets still bad; a few passes settle neighbouring slivers.
  size_t fewest = bad.size();
  int stuck = 0;
  for (int pass = 0; pass < 64 && !bad.empty(); ++pass) {
    bool moved = false;
    // When greedy passes stop helping, accept moves that fix a tet while breaking one other:
    // the broken one then gets its own turn, which escapes two slivers blocking each other.
    const uint32_t allowWorse = stuck >= 2 ? 1 : 0;
    std::vector<uint32_t> touched;
    for (uint32_t t : bad)
      for (uint32_t v : mesh.tets[t])
        if (!g.positive(t) && improve(g, v, t, nearest[v], int32_t(steps), reach, allowWorse)) {
          moved = true;
          touched.push_back(v);
        }
    // Bad tets now: the old ones still bad, and any a move broke around a moved vertex.
    std::vector<uint32_t> still;
    for (uint32_t t : bad)
      if (!g.positive(t)) still.push_back(t);
    for (uint32_t v : touched)
      for (uint32_t i = g.inc.offsets[v]; i < g.inc.offsets[v + 1]; ++i)
        if (!g.positive(g.inc.tetIds[i])) still.push_back(g.inc.tetIds[i]);
    std::sort(still.begin(), still.end());
    still.erase(std::unique(still.begin(), still.end()), still.end());
    bad.swap(still);
    stuck = bad.size() < fewest ? 0 : stuck + 1;
    fewest = std::min(fewest, bad.size());
    if (!moved) break;
  }
  if (!bad.empty()) {
    failed = bad[0];
    return false;
  }
  for (size_t v = 0; v < out.q.size(); ++v) {
    uint32_t m = 0;
    for (int k = 0; k < 3; ++k)
      m = std::max<uint32_t>(m, uint32_t(std::abs(out.q[v][k] - nearest[v][k])));
    out.verticesMoved += m > 0;
    out.maxMove = std::max(out.maxMove, m);
  }
  return true;
}

}  // namespace

Quantization quantizePositions(const TetMesh& mesh, unsigned bits) {
  Quantization out;
  uint32_t bad = 0;
  // Slivers on the bounding box may need to move outwards: a margin of a few steps lets them.
  if (attempt(mesh, bits, 0, out, bad) || attempt(mesh, bits, kMaxQuantizationMove, out, bad))
    return out;
  const Tet& t = mesh.tets[bad];
  throw std::runtime_error(
      "at " + std::to_string(bits) + " bits per coordinate, tet " + std::to_string(bad) +
      " (vertices " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " +
      std::to_string(t[2]) + " " + std::to_string(t[3]) +
      ") is flat or inverted, and moving its vertices by up to " +
      std::to_string(kMaxQuantizationMove) + " grid steps does not fix it; use more --bits");
}

}  // namespace tetspray
