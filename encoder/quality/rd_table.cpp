#include "encoder/quality/rd_table.h"

#include <cstdio>

namespace tetspray::quality {

namespace {

std::string thresholdLine(const Threshold& t) {
  char line[160];
  if (t.reached)
    std::snprintf(line, sizeof line,
                  "Hausdorff <= %g %% of the diagonal: from level %u, at %.2f %% "
                  "of the bytes\n",
                  t.hausdorffPercent, t.level, t.streamPercent);
  else
    std::snprintf(line, sizeof line, "Hausdorff <= %g %% of the diagonal: at no level\n",
                  t.hausdorffPercent);
  return line;
}

}  // namespace

std::string rdTable(const RateDistortion& rd) {
  std::string out =
      "level      bytes  %stream  vertices      tets  hausdorff%      rms%  volume_diff%\n";
  char line[160];
  for (const LevelQuality& q : rd.levels) {
    std::snprintf(line, sizeof line, "%5u %10llu %8.2f %9llu %9llu %11.5f %9.5f %13.5f\n", q.level,
                  (unsigned long long)q.bytes, q.streamPercent, (unsigned long long)q.vertices,
                  (unsigned long long)q.tets, q.hausdorff, q.rms, q.volumeDifference);
    out += line;
  }
  return out;
}

std::string rdSummaryText(const RdSummary& s) {
  char line[160];
  std::snprintf(line, sizeof line, "first level: at %.2f %% of the bytes\n", s.firstLevelPercent);
  std::string out = line;
  out += thresholdLine(s.within1);
  out += thresholdLine(s.within05);
  std::snprintf(line, sizeof line,
                "Hausdorff upper bounds: at every level at most %.2g %% above the value shown\n",
                100 * s.worstGap);
  out += line;
  if (s.rises.empty()) {
    out += "Hausdorff rises beyond sampling noise: at no level\n";
  } else {
    out += "Hausdorff rises beyond sampling noise at level";
    out += s.rises.size() > 1 ? "s" : "";
    for (size_t i = 0; i < s.rises.size(); ++i)
      out += (i ? ", " : " ") + std::to_string(s.rises[i]);
    out += "\n";
  }
  return out;
}

}  // namespace tetspray::quality
