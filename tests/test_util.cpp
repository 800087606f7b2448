#include "tests/test_util.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "encoder/io/mesh_io.h"

namespace tetspray::test {

TempDir::TempDir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "tetspray-test-XXXXXX").string();
  if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

bool requireAll() {
  const char* v = std::getenv("TETSPRAY_REQUIRE_ALL");
  return v && std::string(v) == "1";
}

bool sharedDataMayBeAbsent() {
  const char* v = std::getenv("TETSPRAY_ALLOW_NO_SHARED_DATA");
  return v && std::string(v) == "1" && sharedDataDir().empty();
}

std::string sharedDataDir() {
  std::filesystem::path p = std::filesystem::path(TETSPRAY_SOURCE_DIR) / ".." / "shared" / "data";
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) return std::filesystem::canonical(p).string();
  return "";
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ioErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::MeshIoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a MeshIoError";
  return "";
}

int runCommand(const std::string& command, std::string* output, bool withStderr) {
  std::string cmd = command + (withStderr ? " 2>&1" : "");
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0)
    if (output) output->append(buf, n);
  int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool runTetgen(const std::string& file, const std::string& flags) {
  std::filesystem::path f(file);
  std::string cmd = "cd '" + f.parent_path().string() + "' && tetgen -Q" + flags + " '" +
                    f.filename().string() + "' > /dev/null 2>&1";
  return runCommand(cmd) == 0;
}

std::string tetgenRandomPoints(const std::string& stem, size_t count, uint64_t seed,
                               const std::string& flags) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream ss;
  ss.precision(17);
  ss << count << " 3 0 0\n";
  for (size_t i = 0; i < count; ++i)
    ss << i << ' ' << u(rng) << ' ' << u(rng) << ' ' << u(rng) << '\n';
  writeText(stem + ".node", ss.str());
  if (!runTetgen(stem + ".node", flags)) ADD_FAILURE() << "tetgen failed on " << stem << ".node";
  return stem + ".1";
}

// A 2 x 1 x 1 box cut at x = 1 by an inner facet; region 1 on the left, 2 on the right, each with
// its largest tet volume (%g).
const char* const kTwoRegions = R"(12 3 0 0
1 0 0 0
2 1 0 0
3 2 0 0
4 0 1 0
5 1 1 0
6 2 1 0
7 0 0 1
8 1 0 1
9 2 0 1
10 0 1 1
11 1 1 1
12 2 1 1
11 0
1
4 1 4 10 7
1
4 3 6 12 9
1
4 2 5 11 8
1
4 1 2 5 4
1
4 2 3 6 5
1
4 7 8 11 10
1
4 8 9 12 11
1
4 1 2 8 7
1
4 2 3 9 8
1
4 4 5 11 10
1
4 5 6 12 11
0
2
1 0.5 0.5 0.5 1 %g
2 1.5 0.5 0.5 2 %g
)";

std::string tetgenTwoRegionBox(const std::string& dir, double maxVolume) {
  const std::string poly = (std::filesystem::path(dir) / "two.poly").string();
  std::vector<char> text(std::strlen(kTwoRegions) + 64);
  std::snprintf(text.data(), text.size(), kTwoRegions, maxVolume, maxVolume);
  writeText(poly, text.data());
  if (!runTetgen(poly, "pq1.3Aa")) ADD_FAILURE() << "tetgen failed on " << poly;
  return (std::filesystem::path(dir) / "two.1.node").string();
}

CliRun runCli(const std::string& args, const std::string& prefix) {
  CliRun r;
  const std::string cmd = prefix + std::string(TETSPRAY_CLI) + " " + args;
  r.code = runCommand(cmd + " 2>/dev/null", &r.out);
  const int again = runCommand(cmd, &r.all, true);
  EXPECT_EQ(again, r.code) << "tetspray " << args << ": exit code differs between runs";
  return r;
}

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<std::string> tempFilesIn(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp-") != std::string::npos) out.push_back(name);
  }
  return out;
}

}  // namespace tetspray::test
