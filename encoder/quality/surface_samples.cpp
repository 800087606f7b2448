#include "encoder/quality/surface_samples.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace tetspray::quality {

namespace {

// Cumulative triangle areas; the last entry is the total area.
std::vector<double> cumulativeAreas(const Surface& s) {
  std::vector<double> cum(s.tris.size());
  double sum = 0;
  for (size_t t = 0; t < s.tris.size(); ++t) cum[t] = sum += s.area(t);
  return cum;
}

// A uniform point of triangle t from two uniform numbers in [0, 1).
glm::dvec3 pointIn(const Surface& s, size_t t, double r1, double r2) {
  const double q = std::sqrt(r1);
  return (1 - q) * s.corner(t, 0) + q * (1 - r2) * s.corner(t, 1) + q * r2 * s.corner(t, 2);
}

}  // namespace

std::vector<SurfaceSample> randomSamples(const Surface& s, uint64_t count, uint64_t seed) {
  std::vector<SurfaceSample> out;
  const std::vector<double> cum = cumulativeAreas(s);
  if (cum.empty() || !(cum.back() > 0)) return out;
  std::mt19937_64 rng(seed);
  auto unit = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  out.reserve(count);
  for (uint64_t i = 0; i < count; ++i) {
    const double a = unit() * cum.back();
    const size_t t =
        std::min<size_t>(std::upper_bound(cum.begin(), cum.end(), a) - cum.begin(), cum.size() - 1);
    const double r1 = unit(), r2 = unit();
    out.push_back({pointIn(s, t, r1, r2), uint32_t(t)});
  }
  return out;
}

}  // namespace tetspray::quality
