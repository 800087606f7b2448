#include "encoder/quality/rd_summary.h"

namespace tetspray::quality {

namespace {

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
  return t;
}

bool risesBeyondNoise(double previous, double current) {
  return current - previous > kRiseNoiseRelative * previous &&
         current - previous > kRiseNoiseAbsolute;
}

}  // namespace

RdSummary summarize(const RateDistortion& rd) {
  RdSummary s;
  if (rd.levels.empty()) return s;
  s.firstLevelPercent = rd.levels.front().streamPercent;
  s.within1 = firstWithin(rd, 1.0);
  s.within05 = firstWithin(rd, 0.5);
  for (size_t i = 1; i < rd.levels.size(); ++i)
    if (risesBeyondNoise(rd.levels[i - 1].hausdorff, rd.levels[i].hausdorff))
      s.rises.push_back(rd.levels[i].level);
  return s;
}

}  // namespace tetspray::quality
