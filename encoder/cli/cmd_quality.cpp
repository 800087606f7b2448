// tetspray quality IN_MESH STREAM.spray [--json] [--quiet] [--plot OUT.png] [--samples N]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "encoder/cli/cli.h"
#include "encoder/quality/rate_distortion.h"
#include "encoder/quality/rd_plot.h"
#include "encoder/quality/rd_summary.h"
#include "encoder/quality/rd_table.h"

namespace tetspray::cli {

namespace {

const char* kQualityHelp =
    "usage: tetspray quality IN_MESH STREAM.spray [--json] [--quiet] [--plot OUT.png]\n"
    "                        [--samples N] [--seed N]\n"
    "\n"
    "The rate-distortion curve of a stream against the mesh it was made from. For each level:\n"
    "the bytes needed to decode it (the shortest prefix of the stream that does) and their share\n"
    "of the stream, vertices, tets, the symmetric Hausdorff distance and the RMS distance between\n"
    "the level's boundary surface and the input's, in % of the input's bounding-box diagonal,\n"
    "and the relative volume difference |V_level - V_input| / V_input in %. Then the share of the\n"
    "bytes at the first level, until the Hausdorff distance is within 1 % and 0.5 % of the\n"
    "diagonal (at a first level, and from which level on every level is), the levels where it\n"
    "rises beyond the sampling noise (above the level before's upper bound), and the largest\n"
    "such rise in % of that bound. --json also names the point where each level's Hausdorff\n"
    "distance was found, on the level's boundary or on the input's (hausdorff_point, _on).\n"
    "\n"
    "With region label sets in the stream (materials, subdomains, physical groups), each set's\n"
    "interface surface too: the faces between two tets whose labels in that set differ, against\n"
    "the input's for the same set, by the same Hausdorff distance (a column per set, % of the\n"
    "diagonal; \"none\" at a level that has no interface while the input has one). A level's\n"
    "interfaces are within the boundary's error (iface_ok) when each set's Hausdorff distance is\n"
    "at most the boundary's at that level, within the refinement's tolerance (0.1 %, or less\n"
    "than that if its upper bound is closer), + twice the quantization floor (half a grid step\n"
    "along each axis: the grid moves each surface by at most that); a lost interface is not.\n"
    "Then the levels where they are not, and the worst interface against that allowance.\n"
    "\n"
    "Distances are exact point-triangle distances (through a bounding volume hierarchy) from\n"
    "samples of each surface to the other: every vertex, every triangle's centroid, N random\n"
    "points spread by area, then points on the triangles with the largest distances, added until\n"
    "the maximum stops growing. RMS is over the random points; of the two directions, the larger.\n"
    "Levels are compared in the input's coordinates (decoded positions are on the stream's grid).\n"
    "\n"
    "  --plot OUT.png  draw Hausdorff and RMS against % of the bytes (log scale) with gnuplot\n"
    "                  (Debian package gnuplot-nox)\n"
    "  --samples N     random points per surface and direction (default 100000)\n"
    "  --seed N        seed of the random points (default 1)\n"
    "  --json          one JSON object on stdout (one line per level in its \"levels\" array)\n"
    "  --quiet         no progress on stderr\n";

uint64_t parseNumber(const std::string& opt, const std::string& v, uint64_t hi) {
  char* end = nullptr;
  const unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end || v[0] == '-' || x > hi)
    throw UsageError{"--" + opt + " expects a whole number up to " + std::to_string(hi) +
                     ", got '" + v + "'"};
  return x;
}

double nanUnless(bool reached, double v) {
  return reached ? v : std::nan("");
}

// interfaces: [{set, triangles, hausdorff_percent, rms_percent, ...}] (null distances for a
// set without a distance).
void interfacesJson(Json& j, const quality::LevelQuality& q) {
  j.beginArray("interfaces");
  for (const quality::InterfaceQuality& i : q.interfaces)
    j.beginObject()
        .value("set", i.set)
        .value("triangles", i.triangles)
        .value("hausdorff_percent", i.distance.hausdorff)
        .value("rms_percent", i.distance.rms)
        .value("hausdorff_to_input_percent", i.distance.toInput)
        .value("hausdorff_from_input_percent", i.distance.fromInput)
        .value("hausdorff_bound_percent", i.distance.bound)
        .value("within_boundary", i.withinBoundary)
        .endObject();
  j.endArray()
      .value("interfaces_within_boundary", q.interfacesWithinBoundary)
      .value("interface_allowance_percent", q.interfaceAllowance);
}

void levelJson(Json& j, const quality::LevelQuality& q) {
  j.newline()
      .beginObject()
      .value("level", uint64_t(q.level))
      .value("bytes", q.bytes)
      .value("stream_percent", q.streamPercent)
      .value("vertices", q.vertices)
      .value("tets", q.tets)
      .value("boundary_triangles", q.boundaryTriangles)
      .value("hausdorff_percent", q.hausdorff)
      .value("rms_percent", q.rms)
      .value("hausdorff_to_input_percent", q.toInput)
      .value("hausdorff_from_input_percent", q.fromInput)
      .value("hausdorff_bound_percent", q.hausdorffBound)
      .value("hausdorff_on", q.worstOnLevel ? "level" : "input")
      .beginArray("hausdorff_point")
      .value(nullptr, q.worstPoint.x)
      .value(nullptr, q.worstPoint.y)
      .value(nullptr, q.worstPoint.z)
      .endArray()
      .value("volume_difference_percent", q.volumeDifference)
      .value("distance_queries", q.queries);
  interfacesJson(j, q);
  j.endObject();
}

void levelListJson(Json& j, const char* key, const std::vector<uint32_t>& levels) {
  j.beginArray(key);
  for (uint32_t level : levels) j.value(nullptr, uint64_t(level));
  j.endArray();
}

// The region sets, their input interfaces and the issue-12 summary.
void interfaceSummaryJson(Json& j, const quality::RateDistortion& rd,
                          const quality::InterfaceSummary& s) {
  j.value("quantization_floor_percent", rd.quantizationFloor).beginArray("region_sets");
  for (size_t i = 0; i < rd.regionSets.size(); ++i)
    j.beginObject()
        .value("set", rd.regionSets[i])
        .value("input_interface_triangles", rd.inputInterfaceTriangles[i])
        .endObject();
  j.endArray();
  levelListJson(j, "interfaces_outside_boundary", s.outside);
  levelListJson(j, "interfaces_missing", s.missing);
  // null without an interface to measure
  const bool measured = s.inputHasInterfaces;
  j.value("interface_worst_ratio", nanUnless(measured, s.worstRatio))
      .value("interface_worst_level", nanUnless(measured, double(s.worstLevel)))
      .value("interface_worst_set", s.worstSet);
}

void thresholdJson(Json& j, const char* levelKey, const char* percentKey, const char* stayLevelKey,
                   const char* stayPercentKey, const quality::Threshold& t) {
  j.value(levelKey, nanUnless(t.reached, double(t.level)))
      .value(percentKey, nanUnless(t.reached, t.streamPercent))
      .value(stayLevelKey, nanUnless(t.stays, double(t.stayLevel)))
      .value(stayPercentKey, nanUnless(t.stays, t.stayStreamPercent));
}

void printJson(const std::string& input, const std::string& stream, uint64_t samples,
               const quality::RateDistortion& rd, const quality::RdSummary& s) {
  Json j;
  j.beginObject()
      .value("input", input)
      .value("stream", stream)
      .value("stream_bytes", rd.streamBytes)
      .value("input_vertices", rd.inputVertices)
      .value("input_tets", rd.inputTets)
      .value("input_boundary_triangles", rd.inputBoundaryTriangles)
      .value("diagonal", rd.diagonal)
      .value("input_volume", rd.inputVolume)
      .value("samples", samples)
      .value("first_level_percent", s.firstLevelPercent);
  thresholdJson(j, "level_within_1_percent", "bytes_percent_within_1_percent",
                "level_stays_within_1_percent", "bytes_percent_stays_within_1_percent", s.within1);
  thresholdJson(j, "level_within_0_5_percent", "bytes_percent_within_0_5_percent",
                "level_stays_within_0_5_percent", "bytes_percent_stays_within_0_5_percent",
                s.within05);
  j.value("hausdorff_worst_gap", s.worstGap);
  j.value("mean_log10_hausdorff", s.meanLogHausdorff);
  levelListJson(j, "hausdorff_rises", s.rises);
  j.value("largest_rise_percent", s.largestRisePercent);
  j.value("largest_rise_level", uint64_t(s.largestRiseLevel));
  interfaceSummaryJson(j, rd, s.interfaces);
  j.beginArray("levels");
  for (const quality::LevelQuality& q : rd.levels) levelJson(j, q);
  j.newline().endArray().endObject();
  std::printf("%s\n", j.str().c_str());
}

void progressLine(const quality::LevelQuality& q, uint32_t levels,
                  std::chrono::steady_clock::time_point start) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr,
               "tetspray: level %u of %u: %.2f %% of the bytes, Hausdorff %.4f %%, RMS %.4f %% "
               "(%.1f s)\n",
               q.level, levels - 1, q.streamPercent, q.hausdorff, q.rms, s);
}

void warnIfOtherMesh(const quality::RateDistortion& rd) {
  if (rd.levels.empty()) return;
  const quality::LevelQuality& last = rd.levels.back();
  if (last.vertices != rd.inputVertices || last.tets != rd.inputTets)
    std::fprintf(stderr,
                 "tetspray: warning: the stream's last level has %llu vertices and %llu tets, the "
                 "input %llu and %llu: is it the stream of this mesh?\n",
                 (unsigned long long)last.vertices, (unsigned long long)last.tets,
                 (unsigned long long)rd.inputVertices, (unsigned long long)rd.inputTets);
}

std::string baseName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

int runQuality(Args& args) {
  if (args.flag("help")) {
    std::fputs(kQualityHelp, stdout);
    return 0;
  }
  quality::QualityOptions opt;
  std::string v, plot;
  if (args.option("samples", v)) opt.distance.randomSamples = parseNumber("samples", v, 1000000000);
  if (args.option("seed", v)) opt.distance.seed = parseNumber("seed", v, UINT64_MAX - 1);
  const bool hasPlot = args.option("plot", plot);
  const bool json = args.flag("json");
  const bool quiet = args.flag("quiet");
  const std::vector<std::string> files = args.positionals(2, 2);
  if (hasPlot && quality::findGnuplot().empty())
    throw std::runtime_error(
        "--plot needs gnuplot, which is not on PATH (Debian package "
        "gnuplot-nox; scripts/setup installs it)");

  io::ReadResult r = readInput(files[0], quiet);
  const std::string stream = io::readFile(files[1]);
  const auto start = std::chrono::steady_clock::now();
  if (!quiet)
    opt.onLevel = [start](const quality::LevelQuality& q, uint32_t levels) {
      progressLine(q, levels, start);
    };
  quality::RateDistortion rd;
  try {
    rd = quality::rateDistortion(r.mesh, stream, opt);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(files[1] + ": " + e.what());
  }
  if (!quiet) warnIfOtherMesh(rd);
  const quality::RdSummary s = quality::summarize(rd);
  if (hasPlot) {
    quality::writeRdPlot(rd, baseName(files[1]) + " against " + baseName(files[0]), plot);
    if (!quiet) std::fprintf(stderr, "tetspray: wrote %s\n", plot.c_str());
  }
  if (json) {
    printJson(files[0], files[1], opt.distance.randomSamples, rd, s);
  } else {
    std::printf("%s vs %s: %llu bytes, %zu levels, diagonal %g\n", files[1].c_str(),
                files[0].c_str(), (unsigned long long)rd.streamBytes, rd.levels.size(),
                rd.diagonal);
    std::fputs(quality::rdTable(rd).c_str(), stdout);
    std::fputs(quality::rdSummaryText(s).c_str(), stdout);
  }
  return 0;
}

}  // namespace tetspray::cli
