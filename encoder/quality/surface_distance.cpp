#include "encoder/quality/surface_distance.h"

#include <algorithm>
#include <cmath>

#include "encoder/quality/surface_samples.h"

namespace tetspray::quality {

namespace {

// Vertices and centroids, with the triangles nearest to them.
void sampleVerticesAndCentroids(const Surface& from, const TriangleBvh& to, SampledDistances& d) {
  d.vertex.assign(from.points.size(), -1);
  d.vertexNearest.assign(from.points.size(), 0);
  d.centroid.resize(from.tris.size());
  d.centroidNearest.resize(from.tris.size());
  for (size_t t = 0; t < from.tris.size(); ++t) {
    const Measured c = measureDistance(to, from.centroid(t), d);
    d.centroid[t] = c.distance;
    d.centroidNearest[t] = c.tri;
    for (uint32_t v : from.tris[t]) {
      if (d.vertex[v] >= 0) continue;
      const Measured m = measureDistance(to, from.points[v], d);
      d.vertex[v] = m.distance;
      d.vertexNearest[v] = m.tri;
    }
  }
}

// The area-weighted random samples; returns their mean squared distance (-1 without samples).
double sampleRandom(const Surface& from, const TriangleBvh& to, const DistanceOptions& o,
                    SampledDistances& d) {
  double sum2 = 0;
  const std::vector<SurfaceSample> samples = randomSamples(from, o.randomSamples, o.seed);
  for (const SurfaceSample& s : samples) {
    const double dist = measureDistance(to, s.p, d).distance;
    sum2 += dist * dist;
  }
  return samples.empty() ? -1 : sum2 / double(samples.size());
}

// Without random samples: the centroids, weighted by their triangles' areas.
double centroidMeanSquare(const Surface& from, const SampledDistances& d) {
  double sum2 = 0, area = 0;
  for (size_t t = 0; t < from.tris.size(); ++t) {
    const double a = from.area(t);
    sum2 += a * d.centroid[t] * d.centroid[t];
    area += a;
  }
  return area > 0 ? sum2 / area : 0;
}

}  // namespace

OneSidedDistance oneSidedDistance(const Surface& from, const TriangleBvh& to,
                                  const DistanceOptions& options) {
  OneSidedDistance out;
  if (from.tris.empty()) return out;
  SampledDistances d;
  sampleVerticesAndCentroids(from, to, d);
  double meanSquare = sampleRandom(from, to, options, d);
  if (meanSquare < 0) meanSquare = centroidMeanSquare(from, d);
  refineWorst(from, to, options.refine, d);
  out.hausdorff = d.max;
  out.rms = std::sqrt(meanSquare);
  out.where = d.where;
  out.bound = d.bound;
  out.queries = d.queries;
  out.splits = d.splits;
  return out;
}

SurfaceDistance surfaceDistance(const Surface& a, const TriangleBvh& aBvh, const Surface& b,
                                const TriangleBvh& bBvh, const DistanceOptions& options) {
  SurfaceDistance s;
  s.ab = oneSidedDistance(a, bBvh, options);
  DistanceOptions other = options;
  other.seed = options.seed + 1;  // a different stream of points on the other surface
  s.ba = oneSidedDistance(b, aBvh, other);
  return s;
}

PercentDistance percentDistance(const Surface& level, const Surface& input,
                                const TriangleBvh& inputBvh, const DistanceOptions& options,
                                double diagonal) {
  const TriangleBvh bvh(level);
  const SurfaceDistance d = surfaceDistance(level, bvh, input, inputBvh, options);
  const double toPercent = 100 / diagonal;
  PercentDistance p;
  p.hausdorff = d.hausdorff() * toPercent;
  p.rms = d.rms() * toPercent;
  p.toInput = d.ab.hausdorff * toPercent;
  p.fromInput = d.ba.hausdorff * toPercent;
  p.bound = std::max(d.ab.bound, d.ba.bound) * toPercent;
  p.queries = d.ab.queries + d.ba.queries;
  p.splits = d.ab.splits + d.ba.splits;
  p.worstOnLevel = d.ab.hausdorff >= d.ba.hausdorff;
  p.worstPoint = p.worstOnLevel ? d.ab.where : d.ba.where;
  return p;
}

}  // namespace tetspray::quality
