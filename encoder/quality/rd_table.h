// The rate-distortion curve and its summary as text: one line per level under a header, then the
// issue-9 and issue-12 figures (`tetspray quality` and bench_quality print these).
#pragma once

#include <string>

#include "encoder/quality/rate_distortion.h"
#include "encoder/quality/rd_summary.h"

namespace tetspray::quality {

// A header line, then one line per level, each starting with the level number. With region sets:
// a column per set (its interface's Hausdorff distance, % of the diagonal, "none" at a level
// without an interface), then whether every set is within the boundary's error ("yes" / "NO").
std::string rdTable(const RateDistortion& rd);
// "first level: ...", "Hausdorff <= 1 % ...", "<= 0.5 % ...", "rises: ..." lines; with region
// sets, the interfaces' lines.
std::string rdSummaryText(const RdSummary& s);

}  // namespace tetspray::quality
