#include "encoder/quality/surface.h"

#include <algorithm>
#include <cmath>

namespace tetspray::quality {

namespace {
glm::dvec3 vec(const Vec3& p) {
  return {p[0], p[1], p[2]};
}
}  // namespace

double Surface::area(size_t t) const {
  const glm::dvec3 a = corner(t, 0);
  return 0.5 * glm::length(glm::cross(corner(t, 1) - a, corner(t, 2) - a));
}

glm::dvec3 Surface::centroid(size_t t) const {
  return (corner(t, 0) + corner(t, 1) + corner(t, 2)) / 3.0;
}

Surface boundarySurface(const TetMesh& mesh) {
  Surface s;
  s.points.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) s.points.push_back(vec(p));
  s.tris = boundaryTriangles(mesh);
  return s;
}

double bboxDiagonal(const TetMesh& mesh) {
  if (mesh.positions.empty()) return 0;
  glm::dvec3 lo = vec(mesh.positions[0]), hi = lo;
  for (const Vec3& p : mesh.positions) {
    lo = glm::min(lo, vec(p));
    hi = glm::max(hi, vec(p));
  }
  return glm::length(hi - lo);
}

double meshVolume(const TetMesh& mesh) {
  double v6 = 0;
  for (const Tet& t : mesh.tets)
    v6 += signedVolume6(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]],
                        mesh.positions[t[3]]);
  return v6 / 6;
}

}  // namespace tetspray::quality
