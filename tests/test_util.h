// Helpers shared by the test suites: temporary folders, the shared real-mesh folder, running
// Debian's tetgen on seeded random input.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "decoder/mesh.h"

namespace tetspray::test {

// A fresh empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// True when the environment sets TETSPRAY_REQUIRE_ALL=1 (scripts/test, and so CI, does): then
// every skip is a failure, so that a run that silently tested less cannot pass.
bool requireAll();
// True when TETSPRAY_ALLOW_NO_SHARED_DATA=1 and ../shared/data is absent: scripts/test sets it on
// a checkout with no shared folder beside it (never in CI), so that the real-mesh tests alone may
// skip there, with their message, while every other skip still fails.
bool sharedDataMayBeAbsent();

// The one way a suite skips a test: GTEST_SKIP with `message`, or, under TETSPRAY_REQUIRE_ALL=1,
// a failure with the same message. Use it as a statement inside a TEST body (it returns).
#define TETSPRAY_SKIP(message)                                                              \
  do {                                                                                      \
    const std::string tetsprayWhy_ = (message);                                             \
    if (::tetspray::test::requireAll() &&                                                   \
        !(tetsprayWhy_ == ::tetspray::test::kNoSharedData &&                                \
          ::tetspray::test::sharedDataMayBeAbsent()))                                       \
      FAIL() << tetsprayWhy_ << " (TETSPRAY_REQUIRE_ALL=1 turns this skip into a failure)"; \
    GTEST_SKIP() << tetsprayWhy_;                                                           \
  } while (0)

// ../shared/data beside the project root, or "" when absent. Tests that need it do:
//   std::string dir = sharedDataDir(); if (dir.empty()) TETSPRAY_SKIP(kNoSharedData);
std::string sharedDataDir();
inline constexpr const char* kNoSharedData =
    "../shared/data is absent: skipping the tests on real meshes";

void writeText(const std::string& path, const std::string& text);
std::string readText(const std::string& path);

// Writes `count` uniform random points in the unit cube (seeded) as `stem`.node, runs
// `tetgen -Q <flags> stem.node` in its folder; the result is stem.1.node / stem.1.ele.
// Returns the stem of the result ("<stem>.1"). Fails the test (ADD_FAILURE) if tetgen fails.
std::string tetgenRandomPoints(const std::string& stem, size_t count, uint64_t seed,
                               const std::string& flags = "");
// Runs `tetgen -Q <flags> <file>` (e.g. a .poly); returns true on success.
bool runTetgen(const std::string& file, const std::string& flags);
// A 2 x 1 x 1 box cut at x = 1 by an inner facet, region attribute 1 on the left and 2 on the
// right, meshed by `tetgen -pq1.3Aa` with tets of at most `maxVolume` (0.002: 2,375 tets, 0.005:
// 1,351, 0.02: 273 with tetgen 1.5.0) in `dir`: returns the path of its .node (`dir`/two.1.node).
// Fails the test (ADD_FAILURE) if tetgen fails.
std::string tetgenTwoRegionBox(const std::string& dir, double maxVolume = 0.002);
// The message of the io::MeshIoError that `f` throws, or "" (and a test failure) if it throws
// nothing.
std::string ioErrorOf(const std::function<void()>& f);
// Runs a shell command, capturing stdout (and stderr if `withStderr`); returns the exit status.
int runCommand(const std::string& command, std::string* output = nullptr, bool withStderr = false);

// One run of the tetspray CLI built with the tests: exit code, stdout alone (JSON must not be mixed
// with progress), and stdout with stderr (for messages). The command runs twice for that; a test
// failure is added if the two exit codes differ. `prefix` goes before the CLI's path (e.g. a
// wrapper such as setpriv).
struct CliRun {
  int code = -1;
  std::string out;  // stdout
  std::string all;  // stdout and stderr
};
CliRun runCli(const std::string& args, const std::string& prefix = "");
// Single-quotes a path for the shell.
std::string shellQuote(const std::string& s);
// Names in `dir` that contain ".tmp-": the atomic writer's temporary files.
std::vector<std::string> tempFilesIn(const std::string& dir);

}  // namespace tetspray::test
