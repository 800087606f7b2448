#include "encoder/quality/surface.h"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "encoder/region_interfaces.h"

namespace tetspray::quality {

namespace {
glm::dvec3 vec(const Vec3& p) {
  return {p[0], p[1], p[2]};
}

// All of the mesh's positions, no triangles yet.
Surface positionsOf(const TetMesh& mesh) {
  Surface s;
  s.points.reserve(mesh.positions.size());
  for (const Vec3& p : mesh.positions) s.points.push_back(vec(p));
  return s;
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
  Surface s = positionsOf(mesh);
  s.tris = boundaryTriangles(mesh);
  return s;
}

Surface interfaceSurface(const TetMesh& mesh, const std::vector<int32_t>& labels) {
  Surface s = positionsOf(mesh);
  // interfaceFaces() compares classes; distinct int32 labels are distinct uint32 classes.
  const std::vector<uint32_t> cls(labels.begin(), labels.end());
  s.tris = interfaceFaces(mesh.tets, cls);
  return s;
}

std::vector<std::array<double, 9>> canonicalTriangles(const Surface& s) {
  std::vector<std::array<double, 9>> out(s.tris.size());
  for (size_t t = 0; t < s.tris.size(); ++t) {
    const Tri& tri = s.tris[t];
    auto less = [&](uint32_t a, uint32_t b) {
      const glm::dvec3 &p = s.points[a], &q = s.points[b];
      return std::tie(p.x, p.y, p.z) < std::tie(q.x, q.y, q.z);
    };
    const int first =
        less(tri[1], tri[0]) ? (less(tri[2], tri[1]) ? 2 : 1) : (less(tri[2], tri[0]) ? 2 : 0);
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) out[t][3 * k + c] = s.points[tri[(first + k) % 3]][c];
  }
  std::sort(out.begin(), out.end());
  return out;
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
