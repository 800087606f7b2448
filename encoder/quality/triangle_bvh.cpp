#include "encoder/quality/triangle_bvh.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "encoder/quality/point_triangle.h"

namespace tetspray::quality {

namespace {
constexpr uint32_t kLeafTriangles = 4;
}

double boxDistance2(const glm::dvec3& p, const glm::dvec3& lo, const glm::dvec3& hi) {
  const glm::dvec3 d = glm::max(glm::max(lo - p, p - hi), glm::dvec3(0.0));
  return glm::dot(d, d);
}

TriangleBvh::TriangleBvh(const Surface& surface) : surface_(surface) {
  if (surface.tris.empty()) throw std::invalid_argument("TriangleBvh: a surface with no triangle");
  const uint32_t n = uint32_t(surface.tris.size());
  order_.resize(n);
  std::vector<glm::dvec3> centroids(n);
  for (uint32_t t = 0; t < n; ++t) {
    order_[t] = t;
    centroids[t] = surface.centroid(t);
  }
  nodes_.reserve(2 * (n / kLeafTriangles + 1));
  build(0, n, centroids);
}

void TriangleBvh::boundsOf(Node& node) const {
  node.lo = glm::dvec3(std::numeric_limits<double>::infinity());
  node.hi = -node.lo;
  for (uint32_t i = node.first; i < node.first + node.count; ++i)
    for (int k = 0; k < 3; ++k) {
      node.lo = glm::min(node.lo, surface_.corner(order_[i], k));
      node.hi = glm::max(node.hi, surface_.corner(order_[i], k));
    }
}

uint32_t TriangleBvh::build(uint32_t first, uint32_t count, std::vector<glm::dvec3>& centroids) {
  const uint32_t id = uint32_t(nodes_.size());
  nodes_.push_back({});
  Node node;
  node.first = first;
  node.count = count;
  boundsOf(node);
  if (count > kLeafTriangles) {
    const glm::dvec3 extent = node.hi - node.lo;
    const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0
                     : extent.y >= extent.z                       ? 1
                                                                  : 2;
    const uint32_t half = count / 2;
    auto begin = order_.begin() + first;
    std::nth_element(begin, begin + half, begin + count, [&](uint32_t a, uint32_t b) {
      return centroids[a][axis] < centroids[b][axis];
    });
    node.left = build(first, half, centroids);
    node.right = build(first + half, count - half, centroids);
    node.count = 0;
  }
  nodes_[id] = node;
  return id;
}

void TriangleBvh::visitLeaf(const Node& n, const glm::dvec3& p, Nearest& best) const {
  for (uint32_t i = n.first; i < n.first + n.count; ++i) {
    const uint32_t t = order_[i];
    const glm::dvec3 q = closestPointOnTriangle(p, surface_.corner(t, 0), surface_.corner(t, 1),
                                                surface_.corner(t, 2));
    const double d2 = glm::dot(p - q, p - q);
    if (d2 < best.distance2) best = {d2, t, q};
  }
}

Nearest TriangleBvh::nearest(const glm::dvec3& p, double enough2) const {
  Nearest best;
  best.distance2 = std::numeric_limits<double>::infinity();
  // Median splits keep the tree balanced: depth <= log2(triangles) < 32, and each level pushes
  // two entries for the one it pops, so 64 entries always suffice.
  std::pair<double, uint32_t> stack[64];
  int top = 0;
  stack[top++] = {boxDistance2(p, nodes_[0].lo, nodes_[0].hi), 0};
  while (top > 0) {
    const auto [boxD2, id] = stack[--top];
    if (boxD2 >= best.distance2) continue;
    const Node& n = nodes_[id];
    if (n.count) {
      visitLeaf(n, p, best);
      if (best.distance2 <= enough2) return best;
      continue;
    }
    const double dl = boxDistance2(p, nodes_[n.left].lo, nodes_[n.left].hi);
    const double dr = boxDistance2(p, nodes_[n.right].lo, nodes_[n.right].hi);
    // The nearer child is pushed last, so it is visited first.
    const bool leftFirst = dl < dr;
    stack[top++] = leftFirst ? std::make_pair(dr, n.right) : std::make_pair(dl, n.left);
    stack[top++] = leftFirst ? std::make_pair(dl, n.left) : std::make_pair(dr, n.right);
  }
  return best;
}

}  // namespace tetspray::quality
