// tetspray rate-distortion benchmark: every mesh of the shared data folder encoded with the
// default options, then `tetspray quality`'s measurement of each level (encoder/quality/): the
// per-level table, a PNG of the curve per mesh, issue 9's target figures, and for meshes with
// region label sets issue 12's (the interfaces against the boundary). It reports; it never
// fails on a missed target (only on a real error: no data folder, a mesh that does not encode).
//
//   bench_quality [--data DIR] [--plots DIR] [--samples N] [--json] [--quiet] [--help]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "encoder/encode.h"
#include "encoder/io/mesh_io.h"
#include "encoder/quality/rate_distortion.h"
#include "encoder/quality/rd_plot.h"
#include "encoder/quality/rd_summary.h"
#include "encoder/quality/rd_table.h"

namespace {

namespace fs = std::filesystem;
namespace q = tetspray::quality;

// Issue 9's targets, stated for every shared mesh of at least 1,000 tets.
constexpr uint64_t kTargetMinTets = 1000;
constexpr double kFirstLevelTarget = 5;  // % of the bytes, at most
constexpr double kWithin1Target = 15;    // % of the bytes until Hausdorff <= 1 % of the diagonal
constexpr double kWithin05Target = 30;   // ... <= 0.5 %

struct Options {
  std::string data = TETSPRAY_SOURCE_DIR "/../shared/data";
  std::string plots;
  uint64_t samples = q::DistanceOptions{}.randomSamples;
  bool json = false, quiet = false;
};
Options gOpt;

void note(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void note(const char* fmt, ...) {
  if (gOpt.quiet) return;
  std::fputs("bench: ", stderr);
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stderr, fmt, ap);
  va_end(ap);
  std::fputc('\n', stderr);
}

// The meshes of the folder, by name; a TetGen mesh once (its .node).
std::vector<fs::path> meshFiles(const std::string& dir) {
  if (!fs::is_directory(dir)) throw std::runtime_error(dir + " is not a folder");
  std::vector<fs::path> out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext == ".msh" || ext == ".mesh" || ext == ".vtk" || ext == ".vtu" || ext == ".node")
      out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

struct MeshResult {
  std::string name;
  uint64_t tets = 0;
  q::RateDistortion rd;
  q::RdSummary summary;
  double seconds = 0;
  std::string plot;  // the PNG written, or ""
};

bool hasTargets(const MeshResult& m) {
  return m.tets >= kTargetMinTets;
}
bool firstPass(const MeshResult& m) {
  return m.summary.firstLevelPercent <= kFirstLevelTarget;
}
// By the level from which on every level is within the distance: a first level within it that
// the next levels leave again does not count.
bool thresholdPass(const q::Threshold& t, double target) {
  return t.stays && t.stayStreamPercent <= target;
}

MeshResult measure(const fs::path& file) {
  MeshResult m;
  m.name = file.filename().string();
  note("%s: reading", m.name.c_str());
  const tetspray::TetMesh mesh = tetspray::io::readMesh(file.string()).mesh;
  m.tets = mesh.tetCount();
  const std::string stream = tetspray::encodeMesh(mesh, tetspray::EncodeOptions{});
  note("%s: %zu tets, %zu stream bytes; measuring every level", m.name.c_str(), mesh.tetCount(),
       stream.size());
  q::QualityOptions o;
  o.distance.randomSamples = gOpt.samples;
  const auto start = std::chrono::steady_clock::now();
  m.rd = q::rateDistortion(mesh, stream, o);
  m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  m.summary = q::summarize(m.rd);
  if (!gOpt.plots.empty()) {
    fs::create_directories(gOpt.plots);
    m.plot = (fs::path(gOpt.plots) / (file.stem().string() + ".png")).string();
    q::writeRdPlot(m.rd, m.name + ", default encoder", m.plot);
    note("%s: wrote %s", m.name.c_str(), m.plot.c_str());
  }
  return m;
}

// "first/stays": the bytes at the first level within the distance and from the level on which
// every level is.
std::string percentOrNever(const q::Threshold& t) {
  char buf[32];
  if (!t.reached) return "never";
  if (!t.stays) {
    std::snprintf(buf, sizeof buf, "%.1f/never", t.streamPercent);
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%.1f/%.1f", t.streamPercent, t.stayStreamPercent);
  return buf;
}

const char* verdict(const MeshResult& m, bool pass) {
  return !hasTargets(m) ? "-" : pass ? "PASS" : "MISS";
}

void printSummaryTable(const std::vector<MeshResult>& all) {
  std::printf(
      "\nissue 9 targets (meshes of >= %llu tets): first level <= %g %% of the bytes, Hausdorff\n"
      "<= 1 %% of the diagonal by <= %g %%, <= 0.5 %% by <= %g %%, no level's Hausdorff above the\n"
      "previous level's upper bound (the sampling noise). The distances' columns: %% of the bytes\n"
      "at the first level within, and from which on every level is (the verdict's). rises: how\n"
      "many, and the largest, in %% above the level before's upper bound. mean log H:\n"
      "the mean of log10(Hausdorff %%) over the bytes received (the whole curve; lower is "
      "better)\n\n",
      (unsigned long long)kTargetMinTets, kFirstLevelTarget, kWithin1Target, kWithin05Target);
  std::printf("%-28s %8s %6s %14s %16s %16s %18s %11s\n", "mesh", "tets", "levels", "first level %",
              "to 1 % (%)", "to 0.5 % (%)", "rises", "mean log H");
  for (const MeshResult& m : all) {
    char first[32], to1[48], to05[48], rises[32];
    std::snprintf(first, sizeof first, "%.1f %s", m.summary.firstLevelPercent,
                  verdict(m, firstPass(m)));
    std::snprintf(to1, sizeof to1, "%s %s", percentOrNever(m.summary.within1).c_str(),
                  verdict(m, thresholdPass(m.summary.within1, kWithin1Target)));
    std::snprintf(to05, sizeof to05, "%s %s", percentOrNever(m.summary.within05).c_str(),
                  verdict(m, thresholdPass(m.summary.within05, kWithin05Target)));
    if (m.summary.rises.empty())
      std::snprintf(rises, sizeof rises, "0 %s", verdict(m, true));
    else
      std::snprintf(rises, sizeof rises, "%zu, +%.2g %% %s", m.summary.rises.size(),
                    m.summary.largestRisePercent, verdict(m, false));
    std::printf("%-28s %8llu %6zu %14s %16s %16s %18s %11.3f\n", m.name.c_str(),
                (unsigned long long)m.tets, m.rd.levels.size(), first, to1, to05, rises,
                m.summary.meanLogHausdorff);
  }
}

// Issue 12: per mesh with region sets, the worst interface against the boundary over the levels.
void printInterfaceTable(const std::vector<MeshResult>& all) {
  std::printf(
      "\nissue 12: region interfaces within the boundary's error at every level (interface\n"
      "Hausdorff <= the boundary's, within the refinement's tolerance, + 2 x the quantization\n"
      "floor); ratio: the worst interface Hausdorff / that allowance over the levels and sets\n\n");
  std::printf("%-28s %6s %5s %10s %22s %9s %8s  %s\n", "mesh", "levels", "sets", "floor %",
              "iface % at worst (lvl)", "ratio", "lost", "levels outside");
  for (const MeshResult& m : all) {
    const q::InterfaceSummary& s = m.summary.interfaces;
    if (!s.any) continue;
    if (!s.inputHasInterfaces && s.outside.empty()) {
      std::printf("%-28s %6zu %5zu %10.5f   no interface: one label in every set\n", m.name.c_str(),
                  m.rd.levels.size(), m.rd.regionSets.size(), m.rd.quantizationFloor);
      continue;
    }
    char worst[48];
    std::snprintf(worst, sizeof worst, "%.5f (%u)", s.worstHausdorff, s.worstLevel);
    std::string outside = s.outside.empty() ? "none" : "";
    for (size_t i = 0; i < s.outside.size(); ++i)
      outside += (i ? ", " : "") + std::to_string(s.outside[i]);
    std::printf("%-28s %6zu %5zu %10.5f %22s %9.3g %8zu  %s\n", m.name.c_str(), m.rd.levels.size(),
                m.rd.regionSets.size(), m.rd.quantizationFloor, worst, s.worstRatio,
                s.missing.size(), outside.c_str());
  }
}

void printText(const std::vector<MeshResult>& all) {
  std::printf(
      "tetspray rate-distortion benchmark (default encoder, %llu random samples per "
      "surface and direction)\n",
      (unsigned long long)gOpt.samples);
  for (const MeshResult& m : all) {
    std::printf("\n%s: %llu tets, %llu bytes, diagonal %g (%.1f s)\n", m.name.c_str(),
                (unsigned long long)m.tets, (unsigned long long)m.rd.streamBytes, m.rd.diagonal,
                m.seconds);
    std::fputs(q::rdTable(m.rd).c_str(), stdout);
    std::fputs(q::rdSummaryText(m.summary).c_str(), stdout);
    if (!m.plot.empty()) std::printf("plot: %s\n", m.plot.c_str());
  }
  printSummaryTable(all);
  printInterfaceTable(all);
}

// ---- JSON ----

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
  return out + "\"";
}
std::string thresholdJson(const q::Threshold& t) {
  return t.reached ? num(t.streamPercent) : "null";
}
std::string stayJson(const q::Threshold& t) {
  return t.stays ? num(t.stayStreamPercent) : "null";
}

std::string levelList(const std::vector<uint32_t>& levels) {
  std::string j = "[";
  for (size_t i = 0; i < levels.size(); ++i) j += (i ? ", " : "") + std::to_string(levels[i]);
  return j + "]";
}

std::string interfacesJson(const q::LevelQuality& l) {
  std::string j = ", \"interfaces\": [";
  for (size_t i = 0; i < l.interfaces.size(); ++i) {
    const q::InterfaceQuality& f = l.interfaces[i];
    j += std::string(i ? ", " : "") + "{\"set\": " + quoted(f.set) +
         ", \"hausdorff_percent\": " + (f.measured ? num(f.distance.hausdorff) : "null") +
         ", \"rms_percent\": " + (f.measured ? num(f.distance.rms) : "null") +
         ", \"within_boundary\": " + (f.withinBoundary ? "true" : "false") + "}";
  }
  return j + "]";
}

std::string interfaceSummaryJson(const MeshResult& m) {
  const q::InterfaceSummary& s = m.summary.interfaces;
  return ", \"quantization_floor_percent\": " + num(m.rd.quantizationFloor) +
         ", \"interfaces_outside_boundary\": " + levelList(s.outside) +
         ", \"interfaces_missing\": " + levelList(s.missing) +
         ", \"interface_worst_ratio\": " + (s.inputHasInterfaces ? num(s.worstRatio) : "null") +
         ", \"interface_worst_level\": " +
         (s.inputHasInterfaces ? std::to_string(s.worstLevel) : "null");
}

std::string meshJson(const MeshResult& m) {
  std::string j = "{\"mesh\": " + quoted(m.name) + ", \"tets\": " + std::to_string(m.tets) +
                  ", \"stream_bytes\": " + std::to_string(m.rd.streamBytes) +
                  ", \"first_level_percent\": " + num(m.summary.firstLevelPercent) +
                  ", \"bytes_percent_within_1_percent\": " + thresholdJson(m.summary.within1) +
                  ", \"bytes_percent_within_0_5_percent\": " + thresholdJson(m.summary.within05) +
                  ", \"bytes_percent_stays_within_1_percent\": " + stayJson(m.summary.within1) +
                  ", \"bytes_percent_stays_within_0_5_percent\": " + stayJson(m.summary.within05) +
                  ", \"hausdorff_rises\": " + std::to_string(m.summary.rises.size()) +
                  ", \"largest_rise_percent\": " + num(m.summary.largestRisePercent) +
                  ", \"mean_log10_hausdorff\": " + num(m.summary.meanLogHausdorff) +
                  ", \"targets_apply\": " + (hasTargets(m) ? "true" : "false") +
                  interfaceSummaryJson(m) +
                  ", \"plot\": " + (m.plot.empty() ? "null" : quoted(m.plot)) + ", \"levels\": [";
  for (size_t i = 0; i < m.rd.levels.size(); ++i) {
    const q::LevelQuality& l = m.rd.levels[i];
    j += std::string(i ? ", " : "") + "{\"level\": " + std::to_string(l.level) +
         ", \"bytes\": " + std::to_string(l.bytes) +
         ", \"stream_percent\": " + num(l.streamPercent) +
         ", \"vertices\": " + std::to_string(l.vertices) + ", \"tets\": " + std::to_string(l.tets) +
         ", \"hausdorff_percent\": " + num(l.hausdorff) + ", \"rms_percent\": " + num(l.rms) +
         ", \"volume_difference_percent\": " + num(l.volumeDifference) + interfacesJson(l) + "}";
  }
  return j + "]}";
}

void printJson(const std::vector<MeshResult>& all) {
  std::string j = "{\"samples\": " + std::to_string(gOpt.samples) + ", \"meshes\": [";
  for (size_t i = 0; i < all.size(); ++i) j += (i ? ",\n" : "\n") + meshJson(all[i]);
  std::printf("%s\n]}\n", j.c_str());
}

const char* kHelp =
    "usage: bench_quality [--data DIR] [--plots DIR] [--samples N] [--json] [--quiet] [--help]\n"
    "\n"
    "Encodes every mesh of DIR (default: ../shared/data beside the source tree; .msh, .mesh,\n"
    ".vtk, .vtu, TetGen .node) with the default options and measures every level as `tetspray\n"
    "quality` does: cumulative bytes, % of the stream, vertices, tets, symmetric Hausdorff and\n"
    "RMS distance of the boundary (% of the bbox diagonal) and the volume difference. Then issue\n"
    "9's figures per mesh: % of the bytes at the first level, until Hausdorff <= 1 % and <= 0.5 %\n"
    "(at a first level, and from which level on every level is: the verdict's)\n"
    "of the diagonal, and the levels whose Hausdorff rises above the previous level's upper\n"
    "bound. Verdicts (PASS/MISS) for meshes of at least 1,000 tets; misses are not errors.\n"
    "For meshes with region label sets, issue 12's figures too: each set's interface measured\n"
    "like the boundary at every level, the worst interface against the boundary and the levels\n"
    "where an interface is not within the boundary's error.\n"
    "\n"
    "  --plots DIR  write DIR/<mesh>.png per mesh (gnuplot; bench/run uses build/bench/plots)\n"
    "  --samples N  random samples per surface and direction (default 100000)\n"
    "  --json       one JSON object on stdout instead of the tables\n"
    "  --quiet      no progress lines on stderr\n";

void parseArgs(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--json") {
      gOpt.json = true;
    } else if (a == "--quiet") {
      gOpt.quiet = true;
    } else if (a == "--data") {
      gOpt.data = value();
    } else if (a == "--plots") {
      gOpt.plots = value();
    } else if (a == "--samples") {
      gOpt.samples = std::strtoull(value().c_str(), nullptr, 10);
    } else if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "'");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    parseArgs(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bench_quality: %s\n\n%s", e.what(), kHelp);
    return 2;
  }
  try {
    std::vector<MeshResult> all;
    for (const fs::path& f : meshFiles(gOpt.data)) all.push_back(measure(f));
    if (gOpt.json)
      printJson(all);
    else
      printText(all);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_quality: %s\n", e.what());
    return 1;
  }
  return 0;
}
