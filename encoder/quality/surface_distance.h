// Distances between two triangle surfaces: one-sided and symmetric Hausdorff distance and RMS
// distance, from exact point-triangle distances (a TriangleBvh over the other surface) at
// samples of each surface: every vertex, every triangle's centroid, `randomSamples`
// area-weighted random points (seeded), then more points where the distance may be largest,
// until the maximum can no longer grow by more than a small tolerance (refine_worst.h).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "encoder/quality/refine_worst.h"
#include "encoder/quality/surface.h"
#include "encoder/quality/triangle_bvh.h"

namespace tetspray::quality {

struct DistanceOptions {
  uint64_t randomSamples = 100000;  // per surface and direction
  uint64_t seed = 1;
  RefineOptions refine;
};

struct OneSidedDistance {
  double hausdorff = 0;   // the largest distance found from a point of `from` to `to`
  double rms = 0;         // root mean square over the area-weighted samples
  glm::dvec3 where{0.0};  // the point of `from` where the largest distance was found
  double bound = 0;       // an upper bound of the true one-sided Hausdorff distance
  uint64_t queries = 0;   // distance queries, all kinds of sample
  uint64_t splits = 0;    // patches split by the refinement
};

OneSidedDistance oneSidedDistance(const Surface& from, const TriangleBvh& to,
                                  const DistanceOptions& options);

struct SurfaceDistance {
  OneSidedDistance ab, ba;  // a to b and b to a
  double hausdorff() const { return ab.hausdorff > ba.hausdorff ? ab.hausdorff : ba.hausdorff; }
  // The larger of the two directions' RMS distances (as Metro reports the symmetric figure).
  double rms() const { return ab.rms > ba.rms ? ab.rms : ba.rms; }
};

SurfaceDistance surfaceDistance(const Surface& a, const TriangleBvh& aBvh, const Surface& b,
                                const TriangleBvh& bBvh, const DistanceOptions& options);

// A level's surface against the input's as the rate-distortion tool reports it (the boundary and
// every region interface alike), in % of the input's bounding-box diagonal.
struct PercentDistance {
  double hausdorff = 0, rms = 0;      // symmetric (SurfaceDistance::hausdorff(), rms())
  double toInput = 0, fromInput = 0;  // one-sided Hausdorff: level -> input, input -> level
  double bound = 0;                   // the true Hausdorff distance is at most this
  uint64_t queries = 0, splits = 0;   // both directions
  // Where the Hausdorff distance was found: a point of the level (toInput the larger) or of the
  // input, in their coordinates.
  glm::dvec3 worstPoint{0.0};
  bool worstOnLevel = true;
};

// `level` must have triangles; its BVH is built here.
PercentDistance percentDistance(const Surface& level, const Surface& input,
                                const TriangleBvh& inputBvh, const DistanceOptions& options,
                                double diagonal);

}  // namespace tetspray::quality
