#include "encoder/quality/refine_worst.h"

#include <algorithm>
#include <cmath>
#include <queue>

namespace tetspray::quality {

namespace {

struct Patch {
  glm::dvec3 c[3];
  double d[3];
  double dc;  // at the centroid
  double score;
};
struct ByScore {
  bool operator()(const Patch& a, const Patch& b) const { return a.score < b.score; }
};
using PatchHeap = std::priority_queue<Patch, std::vector<Patch>, ByScore>;

class Refiner {
 public:
  Refiner(const TriangleBvh& to, SampledDistances& d, double minEdge2)
      : to_(to), d_(d), minEdge2_(minEdge2) {}

  double measure(const glm::dvec3& p) { return measureDistance(to_, p, d_); }

  // Splits `p` in four (the middle child keeps p's centroid) and pushes the children.
  void split(const Patch& p, PatchHeap& heap) {
    const glm::dvec3 m[3] = {(p.c[0] + p.c[1]) * 0.5, (p.c[1] + p.c[2]) * 0.5,
                             (p.c[2] + p.c[0]) * 0.5};
    if (glm::dot(p.c[1] - p.c[0], p.c[1] - p.c[0]) < minEdge2_ &&
        glm::dot(p.c[2] - p.c[1], p.c[2] - p.c[1]) < minEdge2_ &&
        glm::dot(p.c[0] - p.c[2], p.c[0] - p.c[2]) < minEdge2_)
      return;  // too small to tell apart from its corners: dropped
    const double dm[3] = {measure(m[0]), measure(m[1]), measure(m[2])};
    push(heap, p.c[0], m[0], m[2], p.d[0], dm[0], dm[2], -1);
    push(heap, m[0], p.c[1], m[1], dm[0], p.d[1], dm[1], -1);
    push(heap, m[2], m[1], p.c[2], dm[2], dm[1], p.d[2], -1);
    push(heap, m[0], m[1], m[2], dm[0], dm[1], dm[2], p.dc);
  }

  void push(PatchHeap& heap, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
            double da, double db, double dc, double dCentroid) {
    Patch q{{a, b, c}, {da, db, dc}, dCentroid, 0};
    if (q.dc < 0) q.dc = measure((a + b + c) / 3.0);
    q.score = std::max({da, db, dc, q.dc});
    heap.push(q);
  }

 private:
  const TriangleBvh& to_;
  SampledDistances& d_;
  double minEdge2_;
};

PatchHeap initialPatches(const Surface& from, const SampledDistances& d) {
  std::vector<Patch> patches(from.tris.size());
  for (size_t t = 0; t < from.tris.size(); ++t) {
    Patch& p = patches[t];
    for (int k = 0; k < 3; ++k) {
      p.c[k] = from.corner(t, k);
      p.d[k] = d.vertex[from.tris[t][k]];
    }
    p.dc = d.centroid[t];
    p.score = d.worstOnTriangle[t];
  }
  return PatchHeap(ByScore(), std::move(patches));
}

// The scale below which patches are not split: a millionth of the surface's extent.
double minEdge2Of(const Surface& s) {
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const Tri& t : s.tris)
    for (uint32_t v : t) {
      lo = glm::min(lo, s.points[v]);
      hi = glm::max(hi, s.points[v]);
    }
  const double e = 1e-6 * glm::length(hi - lo);
  return e * e;
}

}  // namespace

double measureDistance(const TriangleBvh& to, const glm::dvec3& p, SampledDistances& d) {
  ++d.queries;
  const double dist = std::sqrt(to.nearest(p).distance2);
  if (dist > d.max) {
    d.max = dist;
    d.where = p;
  }
  return dist;
}

void refineWorst(const Surface& from, const TriangleBvh& to, const RefineOptions& options,
                 SampledDistances& d) {
  if (from.tris.empty()) return;
  PatchHeap heap = initialPatches(from, d);
  Refiner r(to, d, minEdge2Of(from));
  const size_t perRound = std::clamp<size_t>(from.tris.size() / 64, 16, 1024);
  int stable = 0;
  while (d.rounds < options.maxRounds && stable < options.stableRounds && !heap.empty()) {
    const double before = d.max;
    for (size_t i = 0; i < perRound && !heap.empty(); ++i) {
      const Patch p = heap.top();
      heap.pop();
      r.split(p, heap);
    }
    ++d.rounds;
    stable = d.max - before > options.tolerance * d.max ? 0 : stable + 1;
  }
}

}  // namespace tetspray::quality
