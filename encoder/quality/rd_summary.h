// The figures issue 9 sets targets for, read off a rate-distortion curve: the share of the
// stream's bytes at the first level, the share until the boundary is within 1 % and 0.5 % of the
// diagonal, and the levels whose Hausdorff distance rises above the level before beyond the
// sampling noise: a level whose distance found exceeds the previous level's upper bound (the
// refinement bounds the true distance, within 0.1 % where it converged; refine_worst.h).
#pragma once

#include <cstdint>
#include <vector>

#include "encoder/quality/rate_distortion.h"

namespace tetspray::quality {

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
  double worstGap = 0;  // the largest (bound - found) / found over the levels: the sampling noise
};

RdSummary summarize(const RateDistortion& rd);

}  // namespace tetspray::quality
