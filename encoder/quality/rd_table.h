// The rate-distortion curve and its summary as text: one line per level under a header, then the
// issue-9 figures (`tetspray quality` and bench_quality print these).
#pragma once

#include <string>

#include "encoder/quality/rate_distortion.h"
#include "encoder/quality/rd_summary.h"

namespace tetspray::quality {

// A header line, then one line per level, each starting with the level number.
std::string rdTable(const RateDistortion& rd);
// "first level: ...", "Hausdorff <= 1 % ...", "<= 0.5 % ...", "rises: ..." lines.
std::string rdSummaryText(const RdSummary& s);

}  // namespace tetspray::quality
