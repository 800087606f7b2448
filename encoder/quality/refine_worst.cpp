#include "encoder/quality/refine_worst.h"

#include <algorithm>
#include <cmath>
#include <queue>

#include "encoder/quality/point_triangle.h"

namespace tetspray::quality {

namespace {

struct Patch {
  glm::dvec3 c[4];   // corners, then the centroid
  double d[4];       // their distances
  uint32_t near[4];  // the triangles of the other surface nearest to them
  double bound;      // no point of the patch is farther than this (boundOf)
};
struct ByBound {
  bool operator()(const Patch& a, const Patch& b) const { return a.bound < b.bound; }
};
using PatchHeap = std::priority_queue<Patch, std::vector<Patch>, ByBound>;

// Two bounds on the distance d(x) of a point x of the patch to the other surface S:
// - d is 1-Lipschitz: d(x) <= d(centroid) + |x - centroid| <= d(centroid) + the farthest corner;
// - for any triangle T of S, d(x) <= dist(x, T), which is convex in x, so at most its largest
//   value at the patch's corners; T ranges over the triangles nearest to the patch's samples.
double boundOf(const Patch& p, const Surface& other) {
  double r2 = 0;
  for (int k = 0; k < 3; ++k) r2 = std::max(r2, glm::dot(p.c[k] - p.c[3], p.c[k] - p.c[3]));
  double bound = p.d[3] + std::sqrt(r2);
  for (int j = 0; j < 4; ++j) {
    if (j > 0 && std::find(p.near, p.near + j, p.near[j]) != p.near + j) continue;
    const uint32_t t = p.near[j];
    double worst2 = 0;
    for (int k = 0; k < 3 && worst2 < bound * bound; ++k)
      worst2 = std::max(worst2, pointTriangleDistance2(p.c[k], other.corner(t, 0),
                                                       other.corner(t, 1), other.corner(t, 2)));
    bound = std::min(bound, std::sqrt(worst2));
  }
  return std::max(bound, *std::max_element(p.d, p.d + 4));
}

class Refiner {
 public:
  Refiner(const TriangleBvh& to, SampledDistances& d, double minEdge)
      : to_(to), d_(d), minEdge2_(minEdge * minEdge) {}

  // Splits `p` in four at its edge midpoints and pushes the children (the middle child has p's
  // centroid); patches too small to matter are dropped, their bound kept.
  void split(const Patch& p, PatchHeap& heap) {
    if (tooSmall(p)) {
      dropped_ = std::max(dropped_, p.bound);
      return;
    }
    ++d_.splits;
    Patch m;  // the midpoints, measured
    for (int k = 0; k < 3; ++k) {
      m.c[k] = (p.c[k] + p.c[(k + 1) % 3]) * 0.5;
      const Measured r = measureDistance(to_, m.c[k], d_);
      m.d[k] = r.distance;
      m.near[k] = r.tri;
    }
    push(heap, p, 0, m, 0, m, 2);
    push(heap, m, 0, p, 1, m, 1);
    push(heap, m, 2, m, 1, p, 2);
    Patch mid = m;
    mid.c[3] = p.c[3];
    mid.d[3] = p.d[3];
    mid.near[3] = p.near[3];
    mid.bound = boundOf(mid, to_.surface());
    heap.push(mid);
  }

  double droppedBound() const { return dropped_; }

 private:
  bool tooSmall(const Patch& p) const {
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 e = p.c[(k + 1) % 3] - p.c[k];
      if (glm::dot(e, e) >= minEdge2_) return false;
    }
    return true;
  }

  // A child patch with corner a of patch pa, corner b of pb, corner c of pc; its centroid measured.
  void push(PatchHeap& heap, const Patch& pa, int a, const Patch& pb, int b, const Patch& pc,
            int c) {
    Patch q{{pa.c[a], pb.c[b], pc.c[c], {}},
            {pa.d[a], pb.d[b], pc.d[c], 0},
            {pa.near[a], pb.near[b], pc.near[c], 0},
            0};
    q.c[3] = (q.c[0] + q.c[1] + q.c[2]) / 3.0;
    const Measured r = measureDistance(to_, q.c[3], d_);
    q.d[3] = r.distance;
    q.near[3] = r.tri;
    q.bound = boundOf(q, to_.surface());
    heap.push(q);
  }

  const TriangleBvh& to_;
  SampledDistances& d_;
  double minEdge2_;
  double dropped_ = 0;
};

PatchHeap initialPatches(const Surface& from, const Surface& other, const SampledDistances& d) {
  std::vector<Patch> patches(from.tris.size());
  for (size_t t = 0; t < from.tris.size(); ++t) {
    Patch& p = patches[t];
    for (int k = 0; k < 3; ++k) {
      const uint32_t v = from.tris[t][k];
      p.c[k] = from.points[v];
      p.d[k] = d.vertex[v];
      p.near[k] = d.vertexNearest[v];
    }
    p.c[3] = from.centroid(t);
    p.d[3] = d.centroid[t];
    p.near[3] = d.centroidNearest[t];
    p.bound = boundOf(p, other);
  }
  return PatchHeap(ByBound(), std::move(patches));
}

// The extent of the surface's bounding box.
double extentOf(const Surface& s) {
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (const Tri& t : s.tris)
    for (uint32_t v : t) {
      lo = glm::min(lo, s.points[v]);
      hi = glm::max(hi, s.points[v]);
    }
  return glm::length(hi - lo);
}

}  // namespace

Measured measureDistance(const TriangleBvh& to, const glm::dvec3& p, SampledDistances& d) {
  ++d.queries;
  const Nearest n = to.nearest(p);
  const double dist = std::sqrt(n.distance2);
  if (dist > d.max) {
    d.max = dist;
    d.where = p;
  }
  return {dist, n.tri};
}

void refineWorst(const Surface& from, const TriangleBvh& to, const RefineOptions& options,
                 SampledDistances& d) {
  if (from.tris.empty()) return;
  PatchHeap heap = initialPatches(from, to.surface(), d);
  const double extent = extentOf(from);
  // Below the absolute tolerance, a fraction of the extent, patches are not split and bounds are
  // as good as the max (this also ends the search between identical surfaces).
  const double absolute = options.absoluteTolerance * extent;
  Refiner r(to, d, absolute);
  const uint64_t budget = d.queries + uint64_t(options.budget * double(d.queries)) +
                          options.perTriangle * from.tris.size();
  while (!heap.empty() && heap.top().bound > d.max * (1 + options.tolerance) + absolute &&
         d.queries < budget) {
    const Patch p = heap.top();
    heap.pop();
    r.split(p, heap);
  }
  d.bound = std::max({d.max, r.droppedBound(), heap.empty() ? 0.0 : heap.top().bound});
}

}  // namespace tetspray::quality
