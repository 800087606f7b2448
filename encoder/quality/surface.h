// A triangle surface in double precision: the boundary of a tet mesh, as the rate-distortion
// tool compares it (encoder/quality/). Positions are copied, so that a level of a decoder and the
// input can be held side by side.
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <vector>

#include "decoder/mesh.h"

namespace tetspray::quality {

struct Surface {
  std::vector<glm::dvec3> points;
  std::vector<Tri> tris;

  glm::dvec3 corner(size_t t, int k) const { return points[tris[t][k]]; }
  double area(size_t t) const;
  glm::dvec3 centroid(size_t t) const;
};

// The boundary triangles of `mesh` (tetspray::boundaryTriangles) over all of its positions.
Surface boundarySurface(const TetMesh& mesh);

// The interface surface of one region label set: the faces shared by two tets whose labels
// differ (each once, encoder/region_interfaces.h), over all of the mesh's positions. Empty when
// every tet has the same label. labels: one per tet of `mesh`.
Surface interfaceSurface(const TetMesh& mesh, const std::vector<int32_t>& labels);

// The triangles as their corners' coordinates, each rotated to start at its smallest corner (in
// lexicographic order; orientation kept), sorted: equal for two surfaces exactly when they hold
// the same oriented triangles, whatever the vertex numbering and triangle order.
std::vector<std::array<double, 9>> canonicalTriangles(const Surface& s);

// Length of the diagonal of the axis-aligned bounding box of the mesh's positions.
double bboxDiagonal(const TetMesh& mesh);

// Sum of the tets' signed volumes.
double meshVolume(const TetMesh& mesh);

}  // namespace tetspray::quality
