// A bounding volume hierarchy over the triangles of a Surface, for exact nearest-point queries:
// axis-aligned boxes, split at the median of the triangles' centroids along the box's longest
// axis, a few triangles per leaf. A query descends the nearer child first and skips every box
// farther than the best distance found so far, so the answer is the exact nearest point.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "encoder/quality/surface.h"

namespace tetspray::quality {

struct Nearest {
  double distance2 = 0;  // squared distance
  uint32_t tri = 0;      // the triangle holding the nearest point
  glm::dvec3 point{0.0};
};

class TriangleBvh {
 public:
  // Keeps a reference to `surface`, which must outlive the hierarchy; it must have a triangle.
  explicit TriangleBvh(const Surface& surface);
  // With `enough2` >= 0 the query stops at the first triangle found within sqrt(enough2) of p,
  // and returns it (not necessarily the nearest): a maximum of nearest distances over many points
  // (a Hausdorff distance) needs the exact answer only for a point farther than the maximum so
  // far, and for that point the query runs to its end as without a bound.
  Nearest nearest(const glm::dvec3& p, double enough2 = -1) const;
  const Surface& surface() const { return surface_; }

 private:
  struct Node {
    glm::dvec3 lo, hi;
    uint32_t first = 0, count = 0;  // leaf: order_[first .. first + count); inner: count == 0
    uint32_t left = 0, right = 0;
  };
  uint32_t build(uint32_t first, uint32_t count, std::vector<glm::dvec3>& centroids);
  void boundsOf(Node& n) const;
  void visitLeaf(const Node& n, const glm::dvec3& p, Nearest& best) const;

  const Surface& surface_;
  std::vector<uint32_t> order_;  // triangle ids, grouped by leaf
  std::vector<Node> nodes_;
};

// Squared distance from p to the box [lo, hi] (0 inside).
double boxDistance2(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi);

}  // namespace tetspray::quality
