// The figures issue 9 sets targets for, read off a rate-distortion curve: the share of the
// stream's bytes at the first level, the share until the boundary is within 1 % and 0.5 % of the
// diagonal (at the first level that is, and from the level on which every later one is: a coarse
// level can be exact and the finer ones after it not, until the collapses that dent them are
// undone), and the levels whose Hausdorff distance rises above the level before beyond the
// sampling noise: a level whose distance found exceeds the previous level's upper bound (the
// refinement bounds the true distance, within 0.1 % where it converged; refine_worst.h) by more
// than double rounding (rd_summary.cpp). With
// region sets, issue 12's: the levels whose interfaces are not within the boundary's error
// (withinBoundaryError(), interface_quality.h) and the worst interface against the boundary.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "encoder/quality/rate_distortion.h"

namespace tetspray::quality {

struct Threshold {
  double hausdorffPercent = 0;  // of the diagonal
  bool reached = false;
  uint32_t level = 0;        // the first level within it
  double streamPercent = 0;  // its bytes, % of the stream
  // The first level from which on every level is within it (reached: the last level is), and
  // its bytes.
  bool stays = false;
  uint32_t stayLevel = 0;
  double stayStreamPercent = 0;
};

struct InterfaceSummary {
  bool any = false;  // the stream has region sets
  // Some set has an interface in the input (sets of one label have none: nothing to measure).
  bool inputHasInterfaces = false;
  double floor = 0;  // the quantization floor, % of the diagonal (RateDistortion's)
  // Levels where some set's interface is outside the boundary's error, and among them those
  // where a set has no interface while the input has one (no distance).
  std::vector<uint32_t> outside, missing;
  // The largest interface Hausdorff / the boundary's error as allowed (interfaceAllowance) over
  // the levels and sets that have a distance (above 1: outside), where it is, and that
  // interface's Hausdorff distance in %.
  double worstRatio = 0;
  uint32_t worstLevel = 0;
  std::string worstSet;
  double worstHausdorff = 0;
};

struct RdSummary {
  double firstLevelPercent = 0;
  Threshold within1, within05;
  std::vector<uint32_t> rises;  // levels whose Hausdorff rises beyond the noise
  // The largest of those rises: how far the level's Hausdorff lies above the level before's
  // upper bound, in % of that bound, and its level (0 and 0 without a rise). It tells a rise of a
  // few tenths of a per cent, where a split moved the worst spot a little, from one where a
  // coarser level was much closer to the input.
  double largestRisePercent = 0;
  uint32_t largestRiseLevel = 0;
  double worstGap = 0;  // the largest (bound - found) / found over the levels: the sampling noise
  // The whole curve in one figure, to compare simplifiers by (the thresholds above jump between
  // plateaus at the smallest change): the mean of log10(Hausdorff %) over the share of the bytes
  // received, the Hausdorff distance held from each level's bytes to the next level's, 100 %
  // before the first level, and never below the quantization floor. Lower is better.
  double meanLogHausdorff = 0;
  InterfaceSummary interfaces;
};

RdSummary summarize(const RateDistortion& rd);

}  // namespace tetspray::quality
