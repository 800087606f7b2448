// The figures issue 9 sets targets for, read off a rate-distortion curve: the share of the
// stream's bytes at the first level, the share until the boundary is within 1 % and 0.5 % of the
// diagonal, and the levels whose Hausdorff distance rises above the level before beyond the
// sampling noise.
#pragma once

#include <cstdint>
#include <vector>

#include "encoder/quality/rate_distortion.h"

namespace tetspray::quality {

// A rise smaller than this fraction of the previous level's Hausdorff distance, or than
// kRiseNoiseAbsolute % of the diagonal, is taken as sampling noise (bench/README.md says how it
// was measured).
constexpr double kRiseNoiseRelative = 0.02;
constexpr double kRiseNoiseAbsolute = 1e-4;

struct Threshold {
  double hausdorffPercent = 0;  // of the diagonal
  bool reached = false;
  uint32_t level = 0;        // the first level within it
  double streamPercent = 0;  // its bytes, % of the stream
};

struct RdSummary {
  double firstLevelPercent = 0;
  Threshold within1, within05;
  std::vector<uint32_t> rises;  // levels whose Hausdorff rises beyond the noise
};

RdSummary summarize(const RateDistortion& rd);

}  // namespace tetspray::quality
