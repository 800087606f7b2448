// What a half-edge collapse costs, which orders the collapses of a batch (paper section 5: "can be
// ordered according to an increasing simplification error of edge collapses as used in [11]").
//
// Paper mode keeps its measure: squared edge length plus ten times the boundary quadric error
// (Garland and Heckbert's plane quadrics of the boundary faces, area-weighted, on the grid's
// integer coordinates), which takes short interior edges first.
//
// Default mode orders by what the user sees (issue 9): the error the collapse brings into the
// boundary surface and into each per-vertex field, as fractions of the bounding box diagonal and
// of each field component's range, whichever is larger; collapses of interior vertices move no
// boundary and cost only their field error; a short-edge term, too small to matter beside any
// visible error, orders the free ones. The surface error of moving v2 onto v1 is bounded by the
// square root of a quadric of unit-weight planes (the boundary faces merged into v2 so far, and
// at feature edges the planes through the edge across each face, which keep feature lines and
// corners until their error is the cheapest left): it is at least the distance from v1 to the
// farthest of those planes. That measures one direction only, how far the new surface at v1 is
// from the old one; the other, how far the old surface is from the new, is taken at v2 itself:
// its distance from the planes of the boundary faces that replace its own (v2's faces with v1 in
// its place), and the two are summed in squares, that one weighted 3/4. A quadric alone misses a
// dent where v1 lies on v2's planes but the new faces cut under v2 (a bump flattened, a curved
// surface cut by a long chord). The field error is bounded by the change at v2 plus what v2
// already carries from the vertices merged into it.
// Region interfaces (issue 12) are surfaces like the boundary: their faces join the quadrics, the
// reverse distance of a vertex on one is taken over its interface faces too, and a collapse that
// removes a fin of the interface (region_interfaces.h) costs at least the distance from v1 of the
// fin's far corners, a bound on how far the lost faces lie from the interface that stays (v1 is
// on it). Jagged interfaces of Delaunay meshes are full of such fins, and their quadrics and
// reverse distances, taken at the nearly coincident faces' planes, cost them nothing.
#pragma once

#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "encoder/collapse_mesh.h"
#include "encoder/feature_edges.h"
#include "encoder/region_interfaces.h"
#include "encoder/simplify.h"

namespace tetspray {

// A plane quadric: Q(p) = p.A p + 2 b.p + c, the weighted sum of squared distances from p to a
// set of planes.
struct Quadric {
  glm::dmat3 a{0.0};
  glm::dvec3 b{0.0};
  double c = 0;
  void addPlane(const glm::dvec3& n, double d, double w) {
    a += w * glm::outerProduct(n, n);
    b += w * d * n;
    c += w * d * d;
  }
  void add(const Quadric& o) {
    a += o.a;
    b += o.b;
    c += o.c;
  }
  double eval(const glm::dvec3& p) const { return glm::dot(p, a * p) + 2 * glm::dot(b, p) + c; }
};

// Unit normals of the boundary faces (zero for a flat face) and their doubled areas, for
// positions `p`.
void faceNormals(const std::vector<Tri>& faces, const std::vector<glm::dvec3>& p,
                 std::vector<glm::dvec3>& normals, std::vector<double>& doubleAreas);

class PaperCost {
 public:
  PaperCost(const CollapseMesh& mesh, const std::vector<std::array<int32_t, 3>>& q,
            const std::vector<glm::dvec3>& normals, const std::vector<double>& doubleAreas);
  double operator()(uint32_t v2, uint32_t v1) const;
  void merge(uint32_t v2, uint32_t v1) { quadric_[v1].add(quadric_[v2]); }
  // Asks the memory early for what a cost onto v1 reads of v1.
  void prefetch(uint32_t v1) const { __builtin_prefetch(&q_[v1]); }

 private:
  const CollapseMesh& mesh_;
  const std::vector<std::array<int32_t, 3>>& q_;
  std::vector<Quadric> quadric_;
};

class VisibleCost {
 public:
  // `pos`: positions in units of the bounding box diagonal; `boundary` and `normals`: the input's
  // boundary faces and their unit normals in those units.
  // `mesh`: the mesh being simplified, whose boundary faces the reverse distance reads, and
  // `interfaces` its region interfaces (`boundary` holds their input faces as well).
  VisibleCost(const QuantizedMesh& m, const CollapseMesh& mesh, const RegionInterfaces& interfaces,
              std::vector<glm::dvec3> pos, const std::vector<Tri>& boundary,
              const std::vector<glm::dvec3>& normals, const FeatureEdges& features);
  double operator()(uint32_t v2, uint32_t v1) const;
  // The visible part alone: surface or field error, whichever is larger.
  double visibleError(uint32_t v2, uint32_t v1) const;
  void merge(uint32_t v2, uint32_t v1);
  // Asks the memory early for what a cost onto v1 reads of v1.
  void prefetch(uint32_t v1) const { __builtin_prefetch(&pos_[v1]); }
  // The positions the costs are measured on (`pos` as given).
  const std::vector<glm::dvec3>& positions() const { return pos_; }

 private:
  double fieldChange(uint32_t v2, uint32_t v1) const;
  double reverseDistance(const std::vector<Tri>& faces, uint32_t v2, uint32_t v1) const;
  double interfaceErrors(uint32_t v2, uint32_t v1, double& reverse) const;

  const QuantizedMesh& m_;
  const CollapseMesh& mesh_;
  const RegionInterfaces& interfaces_;
  mutable std::vector<Tri> faces_;                     // scratch
  mutable std::vector<std::array<uint32_t, 2>> fins_;  // scratch
  std::vector<glm::dvec3> pos_;
  std::vector<Quadric> quadric_;
  std::vector<double> fieldError_;  // what each vertex carries from the vertices merged into it
};

}  // namespace tetspray
