// Refinement of a sampled one-sided distance where it is largest. Each triangle of the sampled
// surface starts as a patch scored by the largest distance sampled on it; every round splits the
// worst patches in four at their edge midpoints and measures the new corners and centroids, until
// several rounds in a row raise the maximum by less than a small fraction of it. Sampling only
// ever finds a lower bound of the true maximum; this drives it up where it is being attained,
// including inside triangles and on their edges, where vertex and centroid samples miss it.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "encoder/quality/surface.h"
#include "encoder/quality/triangle_bvh.h"

namespace tetspray::quality {

struct RefineOptions {
  double tolerance = 1e-3;  // a round "raises" the max if it adds more than this fraction of it
  int stableRounds = 3;     // stop after this many rounds in a row that do not
  int maxRounds = 200;
};

// What has been measured so far on `from`: the distance of every vertex that a triangle uses
// (others ignored), of every centroid, and each triangle's worst sample (any kind).
struct SampledDistances {
  std::vector<double> vertex, centroid, worstOnTriangle;
  double max = 0;
  glm::dvec3 where{0.0};
  uint64_t queries = 0;
  int rounds = 0;
};

// The distance from p to `to`, counted in d and kept in d.max / d.where if it is the largest.
double measureDistance(const TriangleBvh& to, const glm::dvec3& p, SampledDistances& d);

void refineWorst(const Surface& from, const TriangleBvh& to, const RefineOptions& options,
                 SampledDistances& d);

}  // namespace tetspray::quality
