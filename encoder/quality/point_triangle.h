// The exact closest point of a triangle to a point (Ericson, Real-Time Collision Detection,
// 5.1.5: the Voronoi regions of the vertices, edges and face, in barycentric terms). Degenerate
// triangles (zero area) are handled: the answer is then the closest point of their edges.
#pragma once

#include <glm/glm.hpp>

namespace tetspray::quality {

glm::dvec3 closestPointOnTriangle(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                  const glm::dvec3& c);

// Squared distance from p to the triangle abc.
inline double pointTriangleDistance2(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                                     const glm::dvec3& c) {
  const glm::dvec3 d = p - closestPointOnTriangle(p, a, b, c);
  return glm::dot(d, d);
}

}  // namespace tetspray::quality
