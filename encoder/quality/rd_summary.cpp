#include "encoder/quality/rd_summary.h"

#include <algorithm>
#include <cmath>

namespace tetspray::quality {

namespace {

// A level's Hausdorff distance rises when it lies above the previous level's upper bound by more
// than the rounding of the distance computation: two levels whose largest distance is that of the
// same input vertex to the same face compute it through different hierarchies, and came out an
// ulp apart (the Cylinder's levels 4 and 25 counted as rises of 1e-14 %). 1e-9 of the bound is far
// above double rounding and far below the refinement's own tolerance (1e-3).
constexpr double kRoundingTolerance = 1e-9;

Threshold firstWithin(const RateDistortion& rd, double percent) {
  Threshold t;
  t.hausdorffPercent = percent;
  for (const LevelQuality& q : rd.levels)
    if (q.hausdorff <= percent) {
      t.reached = true;
      t.level = q.level;
      t.streamPercent = q.streamPercent;
      break;
    }
  for (size_t i = rd.levels.size(); i-- > 0 && rd.levels[i].hausdorff <= percent;) {
    t.stays = true;
    t.stayLevel = rd.levels[i].level;
    t.stayStreamPercent = rd.levels[i].streamPercent;
  }
  return t;
}

void noteWorst(const LevelQuality& q, const InterfaceQuality& i, InterfaceSummary& s) {
  const double scale = q.interfaceAllowance;
  const double ratio = scale > 0 ? i.distance.hausdorff / scale : 0;
  if (ratio <= s.worstRatio) return;
  s.worstRatio = ratio;
  s.worstLevel = q.level;
  s.worstSet = i.set;
  s.worstHausdorff = i.distance.hausdorff;
}

InterfaceSummary summarizeInterfaces(const RateDistortion& rd) {
  InterfaceSummary s;
  s.any = !rd.regionSets.empty();
  s.floor = rd.quantizationFloor;
  for (uint64_t n : rd.inputInterfaceTriangles)
    s.inputHasInterfaces = s.inputHasInterfaces || n > 0;
  for (const LevelQuality& q : rd.levels) {
    if (!q.interfacesWithinBoundary) s.outside.push_back(q.level);
    bool missing = false;
    for (const InterfaceQuality& i : q.interfaces) {
      if (i.measured)
        noteWorst(q, i, s);
      else
        missing = true;
    }
    if (missing) s.missing.push_back(q.level);
  }
  return s;
}

}  // namespace

RdSummary summarize(const RateDistortion& rd) {
  RdSummary s;
  if (rd.levels.empty()) return s;
  s.firstLevelPercent = rd.levels.front().streamPercent;
  s.within1 = firstWithin(rd, 1.0);
  s.within05 = firstWithin(rd, 0.5);
  for (size_t i = 0; i < rd.levels.size(); ++i) {
    const LevelQuality& q = rd.levels[i];
    if (q.hausdorff > 0)
      s.worstGap = std::max(s.worstGap, (q.hausdorffBound - q.hausdorff) / q.hausdorff);
    if (i > 0 && q.hausdorff > rd.levels[i - 1].hausdorffBound * (1 + kRoundingTolerance)) {
      s.rises.push_back(q.level);
      const double bound = rd.levels[i - 1].hausdorffBound;
      const double rise = bound > 0 ? 100 * (q.hausdorff - bound) / bound : INFINITY;
      if (s.rises.size() == 1 || rise > s.largestRisePercent) {
        s.largestRisePercent = rise;
        s.largestRiseLevel = q.level;
      }
    }
    const double until = i + 1 < rd.levels.size() ? rd.levels[i + 1].streamPercent : 100.0;
    const double h = std::max({q.hausdorff, rd.quantizationFloor, 1e-12});
    s.meanLogHausdorff += std::max(0.0, until - q.streamPercent) / 100 * std::log10(h);
  }
  s.meanLogHausdorff += s.firstLevelPercent / 100 * 2;  // log10(100 %)
  s.interfaces = summarizeInterfaces(rd);
  return s;
}

}  // namespace tetspray::quality
