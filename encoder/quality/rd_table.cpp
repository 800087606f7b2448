#include "encoder/quality/rd_table.h"

#include <algorithm>
#include <cstdio>

namespace tetspray::quality {

namespace {

std::string thresholdLine(const Threshold& t) {
  char line[160];
  if (t.reached && t.stays && t.stayLevel != t.level)
    std::snprintf(line, sizeof line,
                  "Hausdorff <= %g %% of the diagonal: first at level %u, at %.2f %% of the "
                  "bytes; at every level from level %u, at %.2f %%\n",
                  t.hausdorffPercent, t.level, t.streamPercent, t.stayLevel, t.stayStreamPercent);
  else if (t.reached && t.stays)
    std::snprintf(line, sizeof line,
                  "Hausdorff <= %g %% of the diagonal: from level %u, at %.2f %% "
                  "of the bytes\n",
                  t.hausdorffPercent, t.level, t.streamPercent);
  else if (t.reached)
    std::snprintf(line, sizeof line,
                  "Hausdorff <= %g %% of the diagonal: first at level %u, at %.2f %% of the "
                  "bytes, but not at the last level\n",
                  t.hausdorffPercent, t.level, t.streamPercent);
  else
    std::snprintf(line, sizeof line, "Hausdorff <= %g %% of the diagonal: at no level\n",
                  t.hausdorffPercent);
  return line;
}

// "level 3" or "levels 2, 5".
std::string levelsText(const std::vector<uint32_t>& levels) {
  std::string out = levels.size() > 1 ? "levels" : "level";
  for (size_t i = 0; i < levels.size(); ++i) out += (i ? ", " : " ") + std::to_string(levels[i]);
  return out;
}

// The interface columns: one per region set, headed by its name and "%" after a space, at least
// 11 wide.
int columnWidth(const std::string& set) {
  return std::max(11, int(set.size()) + 2);
}

std::string interfaceHeader(const RateDistortion& rd) {
  if (rd.regionSets.empty()) return "";
  std::string out;
  for (const std::string& set : rd.regionSets) {
    const std::string name = set + "%";
    out += std::string(size_t(columnWidth(set)) - name.size(), ' ') + name;
  }
  return out + "  iface_ok";
}

// An interface's Hausdorff distance; "none" when the level has no interface for the set (while
// the input has one), "n/a" when only the input has none.
std::string interfaceCell(const InterfaceQuality& i) {
  char cell[64];
  if (i.measured)
    std::snprintf(cell, sizeof cell, "%*.5f", columnWidth(i.set), i.distance.hausdorff);
  else
    std::snprintf(cell, sizeof cell, "%*s", columnWidth(i.set), i.triangles ? "n/a" : "none");
  return cell;
}

std::string interfaceCells(const LevelQuality& q) {
  if (q.interfaces.empty()) return "";
  std::string out;
  for (const InterfaceQuality& i : q.interfaces) out += interfaceCell(i);
  return out + (q.interfacesWithinBoundary ? "       yes" : "        NO");
}

std::string interfaceSummaryText(const InterfaceSummary& s) {
  if (!s.any) return "";
  if (!s.inputHasInterfaces && s.outside.empty())
    return "interfaces: none in the input (one label in every region set) nor at any level\n";
  char line[256];
  std::snprintf(line, sizeof line,
                "interfaces within the boundary's error (Hausdorff <= the boundary's, within the "
                "refinement's tolerance, + 2 x the quantization floor %.2g %%): ",
                s.floor);
  std::string out = line;
  out += s.outside.empty() ? "at every level\n" : "not at " + levelsText(s.outside) + "\n";
  if (!s.missing.empty())
    out +=
        "interfaces lost (none at a level, the input has one) at " + levelsText(s.missing) + "\n";
  if (s.worstSet.empty()) return out;  // no level has an interface to measure
  std::snprintf(
      line, sizeof line,
      "worst interface Hausdorff / the boundary's error so allowed: %.3g (level %u, %s: %.5f %%)\n",
      s.worstRatio, s.worstLevel, s.worstSet.c_str(), s.worstHausdorff);
  return out + line;
}

}  // namespace

std::string rdTable(const RateDistortion& rd) {
  std::string out =
      "level      bytes  %stream  vertices      tets  hausdorff%      rms%  volume_diff%" +
      interfaceHeader(rd) + "\n";
  char line[160];
  for (const LevelQuality& q : rd.levels) {
    std::snprintf(line, sizeof line, "%5u %10llu %8.2f %9llu %9llu %11.5f %9.5f %13.5f", q.level,
                  (unsigned long long)q.bytes, q.streamPercent, (unsigned long long)q.vertices,
                  (unsigned long long)q.tets, q.hausdorff, q.rms, q.volumeDifference);
    out += line + interfaceCells(q) + "\n";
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
    out += "Hausdorff rises beyond sampling noise at " + levelsText(s.rises) + "\n";
    std::snprintf(line, sizeof line,
                  "largest rise: level %u, %.3g %% above the level before's upper bound\n",
                  s.largestRiseLevel, s.largestRisePercent);
    out += line;
  }
  return out + interfaceSummaryText(s.interfaces);
}

}  // namespace tetspray::quality
