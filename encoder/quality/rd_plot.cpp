#include "encoder/quality/rd_plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "encoder/io/mesh_io.h"

extern char** environ;

namespace tetspray::quality {

namespace {

// Log axes cannot show 0: exact levels are drawn at this floor (% of the diagonal).
constexpr double kPlotFloor = 1e-6;

class TempFolder {
 public:
  TempFolder() {
    std::string t = (std::filesystem::temp_directory_path() / "tetspray-plot-XXXXXX").string();
    if (!::mkdtemp(t.data())) throw std::runtime_error("cannot create a temporary folder");
    path_ = t;
  }
  ~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const char* name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

std::string dataFile(const RateDistortion& rd) {
  std::string out = "# stream_percent hausdorff_percent rms_percent level\n";
  char line[128];
  for (const LevelQuality& q : rd.levels) {
    std::snprintf(line, sizeof line, "%.6f %.9g %.9g %u\n", q.streamPercent,
                  std::max(q.hausdorff, kPlotFloor), std::max(q.rms, kPlotFloor), q.level);
    out += line;
  }
  return out;
}

// gnuplot's string syntax: single quotes, '' for a quote.
std::string gpString(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string script(const std::string& title, const std::string& data, const std::string& png) {
  return "set terminal pngcairo size 960,600 font 'sans,11'\n"
         "set output " +
         gpString(png) +
         "\n"
         "set title " +
         gpString(title) +
         " noenhanced\n"
         "set xlabel '% of the stream''s bytes (cumulative, to decode the level)'\n"
         "set ylabel 'boundary distance, % of the bbox diagonal'\n"
         "set logscale y\n"
         "set format y '%g'\n"
         "set xrange [0:100]\n"
         "set grid xtics ytics mytics\n"
         "set key top right\n"
         "set arrow from 0,1 to 100,1 nohead dashtype 2 linecolor 'gray40'\n"
         "set arrow from 0,0.5 to 100,0.5 nohead dashtype 3 linecolor 'gray40'\n"
         "plot " +
         gpString(data) +
         " using 1:2 with linespoints pointtype 7 pointsize 0.6 "
         "title 'Hausdorff (symmetric)', \\\n"
         "     '' using 1:3 with linespoints pointtype 5 pointsize 0.5 title 'RMS'\n";
}

// Runs gnuplot on `scriptPath` with its stdout and stderr in `logPath`; returns its exit status.
int runGnuplot(const std::string& gnuplot, const std::string& scriptPath,
               const std::string& logPath) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  char* argv[] = {const_cast<char*>(gnuplot.c_str()), const_cast<char*>(scriptPath.c_str()),
                  nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, gnuplot.c_str(), &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string findGnuplot() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return "";
}

void writeRdPlot(const RateDistortion& rd, const std::string& title, const std::string& pngPath) {
  const std::string gnuplot = findGnuplot();
  if (gnuplot.empty())
    throw std::runtime_error(
        "--plot needs gnuplot, which is not on PATH (Debian package "
        "gnuplot-nox; scripts/setup installs it)");
  TempFolder tmp;
  io::writeFileAtomic(tmp.file("rd.dat"), dataFile(rd));
  io::writeFileAtomic(tmp.file("rd.gp"), script(title, tmp.file("rd.dat"), tmp.file("rd.png")));
  const int rc = runGnuplot(gnuplot, tmp.file("rd.gp"), tmp.file("gnuplot.log"));
  std::string log;
  try {
    log = io::readFile(tmp.file("gnuplot.log"));
  } catch (const std::exception&) {
  }
  if (rc != 0 || !std::filesystem::exists(tmp.file("rd.png")))
    throw std::runtime_error("gnuplot failed (exit " + std::to_string(rc) + "): " + log);
  // Beside the target, then renamed: the temporary folder may be on another file system.
  io::writeFileAtomic(pngPath, io::readFile(tmp.file("rd.png")));
}

}  // namespace tetspray::quality
