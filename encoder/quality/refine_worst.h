// Refinement of a sampled one-sided distance where it may be largest: branch and bound over
// patches of the sampled surface. Every triangle starts as a patch; a patch knows the distances of
// its corners and centroid and which triangles of the other surface are nearest to them, which
// bounds the distance of every point of the patch (see boundOf in refine_worst.cpp). The patch
// with the largest bound is split in four at its edge midpoints and the new points measured, until
// no patch's bound exceeds the largest distance found by more than the tolerance (the maximum
// can no longer grow: it is then the true one-sided Hausdorff distance within the tolerance), or
// the query budget is spent. Sampling alone only ever finds a lower bound; this finds the maxima
// inside triangles and on their edges that vertex, centroid and random samples miss.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "encoder/quality/surface.h"
#include "encoder/quality/triangle_bvh.h"

namespace tetspray::quality {

struct RefineOptions {
  // Stop when no patch can hold a distance above max * (1 + tolerance) + absoluteTolerance * the
  // extent of the sampled surface's bounding box.
  double tolerance = 1e-3;
  double absoluteTolerance = 1e-7;
  // Refinement queries: at most `budget` per query made before it plus `perTriangle` per triangle.
  double budget = 1.0;
  uint64_t perTriangle = 100;
};

// What has been measured on `from`: the distance of every vertex that a triangle uses (others
// ignored) and of every centroid, with the triangle of `to` nearest to each.
struct SampledDistances {
  std::vector<double> vertex, centroid;
  std::vector<uint32_t> vertexNearest, centroidNearest;
  double max = 0;
  glm::dvec3 where{0.0};
  double bound = 0;  // after refineWorst(): no point of `from` is farther from `to` than this
  uint64_t queries = 0;
  uint64_t splits = 0;  // patches split by refineWorst()
};

struct Measured {
  double distance;
  uint32_t tri;  // the triangle of `to` nearest to the point
};
// The distance from p to `to`, counted in d and kept in d.max / d.where if it is the largest.
Measured measureDistance(const TriangleBvh& to, const glm::dvec3& p, SampledDistances& d);

void refineWorst(const Surface& from, const TriangleBvh& to, const RefineOptions& options,
                 SampledDistances& d);

}  // namespace tetspray::quality
