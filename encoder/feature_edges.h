// The sharp edges of a surface (dihedral angle beyond a limit, or non-manifold) and the corners
// where they meet (one, or three or more, feature edges at a vertex), followed through collapses.
// Paper mode's surface is the boundary; default mode's is the boundary and the region interfaces
// (issue 12), so that the interfaces' creases, the junctions of three or more regions and the
// curves where an interface meets the boundary (edges of three or more surface faces) are feature
// edges as the boundary's are. Paper mode forbids collapses that would wear them away; default mode
// prices them (collapse_cost.h) and only keeps them until their error is the cheapest left.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/mesh.h"
#include "encoder/simplify.h"

namespace tetspray {

class FeatureEdges {
 public:
  // `surface`: every face of the surface (each interface oriented consistently, so that its
  // normals tell its dihedral angles); `normals`: their unit normals (zero for flat faces).
  FeatureEdges(uint32_t vertexSlots, const std::vector<Tri>& surface,
               const std::vector<std::array<double, 3>>& normals, double featureAngleDeg);

  uint64_t edgeCount() const { return edgeCount_; }
  uint64_t cornerCount() const { return cornerCount_; }
  const std::vector<Edge>& edges() const { return edges_; }  // as found in the input
  bool isCorner(uint32_t v) const { return !feat_[v].empty() && feat_[v].size() != 2; }
  bool onLine(uint32_t v) const { return feat_[v].size() == 2; }  // inside a feature line
  bool isFeatureEdge(uint32_t v, uint32_t w) const;
  // Collapsing v2 onto v1 along a feature line would merge two feature edges of a triangle.
  bool mergesTwoEdges(uint32_t v2, uint32_t v1) const;
  // v2 collapsed onto v1: v2's feature edges now end at v1.
  void merge(uint32_t v2, uint32_t v1);

 private:
  std::vector<std::vector<uint32_t>> feat_;
  std::vector<Edge> edges_;
  uint64_t edgeCount_ = 0, cornerCount_ = 0;
};

}  // namespace tetspray
