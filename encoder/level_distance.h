// How far a level of the simplification is from the input, measured rather than estimated (issue
// 9): the sampled Hausdorff distance between a surface of the level — its boundary, or its region
// interfaces (issue 12) — and the same surface of the input, and the level face where it was
// found. Default mode's batches at the coarse end use it (encoder/simplify.cpp): the collapse
// costs (collapse_cost.h) are estimates, pessimistic where a quadric has summed many planes and
// blind where a new face bridges a concave part, and a coarse level has few enough faces for the
// measurement to be cheap.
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
  Tri worstFace{kNone, kNone, kNone};  // the level's face nearest the worst point
};

// One surface of the input (its hierarchy built on first use) against that surface of a level.
class InputSurfaceDistance {
 public:
  // `positions`: every vertex slot's position, as the collapse costs use them (a half-edge
  // collapse moves no vertex, so the input's faces and every level's index the same positions).
  InputSurfaceDistance(const std::vector<glm::dvec3>& positions, std::vector<Tri> inputFaces);
  ~InputSurfaceDistance();

  // `levelFaces` against the input's faces, both ways: from the centroid and edge midpoints of
  // every level face (its corners are input vertices) to the input's faces, and from input points
  // (a corner and the centroid of every face, or of every k-th face of a large surface: at most
  // 4,096 points) to the level's faces. A lower bound of the Hausdorff distance, close where the
  // faces are few and large. Zero, with no worst face, when either side has no face.
  LevelDistance measure(const std::vector<Tri>& levelFaces) const;
  // The largest distance from the input's faces of the centroid and edge midpoints of `faces`
  // (0 when either side has none): how far those faces bridge away from the input.
  double farthestFrom(const std::vector<Tri>& faces) const;

 private:
  void buildInput() const;
  const std::vector<glm::dvec3>& pos_;
  std::vector<Tri> inputFaces_;
  mutable std::unique_ptr<quality::Surface> input_;
  mutable std::unique_ptr<quality::TriangleBvh> inputBvh_;
};

// The mesh's current boundary faces, each once.
void currentBoundary(const CollapseMesh& mesh, std::vector<Tri>& out);

// The mesh's current boundary against the input's (mesh.inputBoundary()).
class InputBoundaryDistance {
 public:
  InputBoundaryDistance(const CollapseMesh& mesh, const std::vector<glm::dvec3>& positions)
      : mesh_(mesh), surface_(positions, mesh.inputBoundary()) {}
  LevelDistance measure() const;
  // The boundary that the collapses v2 -> v1 of `batch` (a batch's: disjoint stars, none of them
  // performed yet) would leave, against the input's.
  LevelDistance measureAfter(const std::vector<std::pair<uint32_t, uint32_t>>& batch) const;

 private:
  const CollapseMesh& mesh_;
  InputSurfaceDistance surface_;
  mutable std::vector<Tri> faces_;
  mutable std::vector<uint32_t> onto_;  // measureAfter(): each v2's v1, kNone elsewhere
};

}  // namespace tetspray
