// How far a level of the simplification is from the input, measured rather than estimated (issue
// 9): the sampled Hausdorff distance between the level's boundary and the input's, and the level
// face where it was found. Default mode's batches at the coarse end use it (encoder/simplify.cpp):
// the collapse costs (collapse_cost.h) are estimates, pessimistic where a quadric has summed many
// planes and blind where a new face bridges a concave part, and a coarse level has few enough
// faces for the measurement to be cheap.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "encoder/collapse_mesh.h"
#include "encoder/quality/triangle_bvh.h"

namespace tetspray {

struct LevelDistance {
  double distance = 0;                 // in the units of the positions
  Tri worstFace{kNone, kNone, kNone};  // the level's boundary face nearest the worst point
};

class InputBoundaryDistance {
 public:
  // `positions`: every vertex slot's position, as the collapse costs use them; the input's
  // boundary is mesh.inputBoundary() over them (its hierarchy is built on first use).
  InputBoundaryDistance(const CollapseMesh& mesh, const std::vector<glm::dvec3>& positions);
  ~InputBoundaryDistance();

  // The mesh's current boundary against the input's, both ways: from the centroid and edge
  // midpoints of every current face (its corners are input vertices) to the input's boundary, and
  // from input boundary points (a corner and the centroid of every face, or of every k-th face of
  // a large boundary: at most 4,096 points) to the current boundary. A lower bound of the
  // Hausdorff distance, close where the faces are few and large.
  LevelDistance measure() const;

 private:
  const CollapseMesh& mesh_;
  const std::vector<glm::dvec3>& pos_;
  mutable std::unique_ptr<quality::Surface> input_;
  mutable std::unique_ptr<quality::TriangleBvh> inputBvh_;
};

}  // namespace tetspray
