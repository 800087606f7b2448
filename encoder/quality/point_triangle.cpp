#include "encoder/quality/point_triangle.h"

#include <initializer_list>

namespace tetspray::quality {

namespace {

glm::dvec3 onSegment(const glm::dvec3& p, const glm::dvec3& s, const glm::dvec3& e) {
  const glm::dvec3 se = e - s;
  const double l2 = glm::dot(se, se);
  const double t = l2 > 0 ? glm::clamp(glm::dot(p - s, se) / l2, 0.0, 1.0) : 0.0;
  return s + se * t;
}

// A triangle with (nearly) collinear corners: the nearest point of its three edges.
glm::dvec3 onDegenerate(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                        const glm::dvec3& c) {
  glm::dvec3 best = onSegment(p, a, b);
  for (const glm::dvec3& q : {onSegment(p, b, c), onSegment(p, c, a)})
    if (glm::dot(p - q, p - q) < glm::dot(p - best, p - best)) best = q;
  return best;
}

}  // namespace

glm::dvec3 closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                  const glm::dvec3& c) {
  const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
  const glm::dvec3 n = glm::cross(ab, ac);
  // Collinear within rounding: the barycentric tests below would divide by (nearly) zero.
  if (glm::dot(n, n) <= 1e-24 * glm::dot(ab, ab) * glm::dot(ac, ac))
    return onDegenerate(p, a, b, c);
  const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;  // vertex region a
  const glm::dvec3 bp = p - b;
  const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;  // vertex region b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));  // edge ab
  const glm::dvec3 cp = p - c;
  const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;  // vertex region c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));  // edge bc
  const double sum = va + vb + vc;
  return a + ab * (vb / sum) + ac * (vc / sum);  // inside the face
}

}  // namespace tetspray::quality
