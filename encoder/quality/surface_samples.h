// Area-weighted random points on a Surface: each triangle is drawn with probability proportional
// to its area, then a point uniformly inside it. The generator is std::mt19937_64, which the C++
// standard defines exactly, and its bits are turned into doubles here (not by a library
// distribution), so a seed gives the same points with every compiler and standard library.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "encoder/quality/surface.h"

namespace tetspray::quality {

struct SurfaceSample {
  glm::dvec3 p;
  uint32_t tri;
};

std::vector<SurfaceSample> randomSamples(const Surface& s, uint64_t count, uint64_t seed);

}  // namespace tetspray::quality
