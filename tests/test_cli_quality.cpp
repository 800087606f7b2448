// `tetspray quality` end to end: a tetgen mesh encoded by `tetspray encode`, one line per level in
// the table and in the --json output, the byte counts against the stream's chunks, the final
// level within the quantization error, --plot (a PNG, or a clear error without gnuplot), --help
// and bad options.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "decoder/format.h"
#include "encoder/quality/surface.h"
#include "encoder/quantize.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::test;

namespace {

std::string q(const std::string& s) {
  return shellQuote(s);
}

struct Encoded {
  std::string mesh, spray;
};

// A Delaunay mesh of 150 random points, encoded with the default options once for all tests.
class CliQuality : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    e_.mesh = tetgenRandomPoints(dir_->file("pts"), 150, 17) + ".node";
    e_.spray = dir_->file("m.spray");
    const CliRun r = runCli("encode " + q(e_.mesh) + " " + q(e_.spray) + " --quiet");
    ASSERT_EQ(r.code, 0) << r.all;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static TempDir* dir_;
  static Encoded e_;
};
TempDir* CliQuality::dir_ = nullptr;
Encoded CliQuality::e_;

Json parsed(const CliRun& r) {
  try {
    return parseJson(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON (" << e.what() << "): " << r.out;
    return {};
  }
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST_F(CliQuality, JsonLevels) {
  const Encoded& e = e_;
  const TetMesh input = readMeshOrFail(e.mesh);
  const std::string stream = readText(e.spray);
  const CliRun r = runCli("quality " + q(e.mesh) + " " + q(e.spray) + " --json --samples 5000");
  ASSERT_EQ(r.code, 0) << r.all;
  const Json j = parsed(r);
  ASSERT_TRUE(j.has("levels")) << r.out;
  const std::vector<Json>& levels = j["levels"].items;
  const Framing f = parseFraming(stream);
  // One chunk per level (the base, then the LOD chunks): each level needs the bytes up to the end
  // of its chunk.
  ASSERT_EQ(levels.size(), f.chunks.size());
  EXPECT_EQ(uint64_t(j["stream_bytes"].num), stream.size());
  EXPECT_EQ(uint64_t(j["input_vertices"].num), input.vertexCount());
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const auto& p : input.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  for (size_t i = 0; i < levels.size(); ++i) {
    const Json& l = levels[i];
    SCOPED_TRACE("level " + std::to_string(i));
    EXPECT_EQ(uint64_t(l["level"].num), i);
    EXPECT_EQ(uint64_t(l["bytes"].num), f.chunks[i].end());
    EXPECT_NEAR(l["stream_percent"].num, 100.0 * double(f.chunks[i].end()) / stream.size(), 1e-4);
    EXPECT_GE(l["hausdorff_percent"].num, l["rms_percent"].num);
    EXPECT_GE(l["hausdorff_bound_percent"].num, l["hausdorff_percent"].num);
    EXPECT_NEAR(
        l["hausdorff_percent"].num,
        std::max(l["hausdorff_to_input_percent"].num, l["hausdorff_from_input_percent"].num), 1e-9);
    EXPECT_GE(l["volume_difference_percent"].num, 0);
    // Where the distance was found: on the surface whose one-sided distance it is, inside the
    // input's box (every level's boundary is made of input vertices on the grid).
    const bool onLevel =
        l["hausdorff_to_input_percent"].num >= l["hausdorff_from_input_percent"].num;
    EXPECT_EQ(l["hausdorff_on"].str, onLevel ? "level" : "input");
    ASSERT_EQ(l["hausdorff_point"].items.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      const double x = l["hausdorff_point"].items[k].num, slack = 1e-3 * (hi[k] - lo[k]) + 1e-12;
      EXPECT_GE(x, lo[k] - slack);
      EXPECT_LE(x, hi[k] + slack);
    }
    if (i > 0) {
      EXPECT_GT(l["vertices"].num, levels[i - 1]["vertices"].num);
    }
  }
  // The largest rise is one of the rises, above 0; without a rise it is 0.
  const std::vector<Json>& rises = j["hausdorff_rises"].items;
  if (rises.empty()) {
    EXPECT_EQ(j["largest_rise_percent"].num, 0);
  } else {
    EXPECT_GT(j["largest_rise_percent"].num, 0);
    bool listed = false;
    for (const Json& x : rises) listed = listed || x.num == j["largest_rise_level"].num;
    EXPECT_TRUE(listed);
  }
  const Json& last = levels.back();
  EXPECT_EQ(uint64_t(last["vertices"].num), input.vertexCount());
  EXPECT_EQ(uint64_t(last["tets"].num), input.tetCount());
  EXPECT_NEAR(last["stream_percent"].num, 100, 1e-9);
  // The last level has the input's boundary on the grid: no farther than the largest vertex move.
  const double diagonal = quality::bboxDiagonal(input);
  EXPECT_NEAR(j["diagonal"].num, diagonal, 1e-5 * diagonal);
  const double error = quantizationError(input, 16);
  EXPECT_LE(last["hausdorff_percent"].num * diagonal / 100, error * (1 + 1e-5));
  EXPECT_GT(last["hausdorff_percent"].num, 0);
  EXPECT_LT(last["volume_difference_percent"].num, 0.01);
  EXPECT_NEAR(j["first_level_percent"].num, levels[0]["stream_percent"].num, 1e-9);
  // The JSON has one line per level.
  size_t levelLines = 0;
  for (const std::string& line : lines(r.out)) levelLines += line.rfind("{\"level\": ", 0) == 0;
  EXPECT_EQ(levelLines, levels.size()) << r.out;
}

TEST_F(CliQuality, TableOneLinePerLevel) {
  const Encoded& e = e_;
  const size_t chunks = parseFraming(readText(e.spray)).chunks.size();
  const CliRun r = runCli("quality " + q(e.mesh) + " " + q(e.spray) + " --samples 2000");
  ASSERT_EQ(r.code, 0) << r.all;
  size_t rows = 0;
  for (const std::string& line : lines(r.out)) {
    std::istringstream in(line);
    unsigned level = 0;
    if (in >> level) {
      EXPECT_EQ(level, rows) << line;
      ++rows;
    }
  }
  EXPECT_EQ(rows, chunks) << r.out;
  EXPECT_NE(r.out.find("first level: at"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Hausdorff <= 1 %"), std::string::npos) << r.out;
  EXPECT_NE(r.all.find("tetspray: level 0 of"), std::string::npos) << "no progress: " << r.all;
  const CliRun quiet =
      runCli("quality " + q(e.mesh) + " " + q(e.spray) + " --samples 2000 --quiet");
  EXPECT_EQ(quiet.all, quiet.out) << "--quiet still wrote to stderr";
}

TEST_F(CliQuality, Plot) {
  const Encoded& e = e_;
  TempDir dir;
  const std::string png = dir.file("rd.png");
  const std::string args =
      "quality " + q(e.mesh) + " " + q(e.spray) + " --samples 2000 --plot " + q(png) + " --quiet";
  // Without gnuplot on PATH: a clear error, and no file.
  const CliRun none = runCli(args, "PATH=" + q(dir.file("empty")) + " ");
  EXPECT_EQ(none.code, 1) << none.all;
  EXPECT_NE(none.all.find("gnuplot-nox"), std::string::npos) << none.all;
  EXPECT_FALSE(std::filesystem::exists(png));
  if (runCommand("command -v gnuplot > /dev/null") != 0)
    TETSPRAY_SKIP("gnuplot is not installed (scripts/setup installs gnuplot-nox)");
  const CliRun r = runCli(args);
  ASSERT_EQ(r.code, 0) << r.all;
  const std::string bytes = readText(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_TRUE(tempFilesIn(dir.path()).empty());
}

TEST_F(CliQuality, HelpAndBadUsage) {
  const CliRun help = runCli("quality --help");
  EXPECT_EQ(help.code, 0);
  for (const char* opt :
       {"--plot", "--samples", "--json", "--quiet", "Hausdorff", "interface surface", "iface_ok"})
    EXPECT_NE(help.out.find(opt), std::string::npos) << opt;
  EXPECT_NE(runCli("--help").out.find("quality"), std::string::npos);
  TempDir dir;
  const Encoded& e = e_;
  EXPECT_EQ(runCli("quality " + q(e.mesh)).code, 2);
  EXPECT_EQ(runCli("quality " + q(e.mesh) + " " + q(e.spray) + " --samples x").code, 2);
  EXPECT_EQ(runCli("quality " + q(e.mesh) + " " + q(e.spray) + " --samples -1").code, 2);
  // A stream cut short and a missing file are errors that name the file.
  const std::string stream = readText(e.spray);
  writeText(dir.file("cut.spray"), stream.substr(0, stream.size() / 2));
  const CliRun cut = runCli("quality " + q(e.mesh) + " " + q(dir.file("cut.spray")) + " --quiet");
  EXPECT_EQ(cut.code, 1);
  EXPECT_NE(cut.all.find("cut.spray"), std::string::npos) << cut.all;
  EXPECT_EQ(runCli("quality " + q(e.mesh) + " " + q(dir.file("none.spray"))).code, 1);
}

namespace {

// The tetgen box of two regions, and the same mesh with every tet in region 1 (no interface).
struct TwoRegions {
  std::string node, oneRegionNode;
};

TwoRegions twoRegionFiles(const TempDir& dir) {
  TwoRegions f;
  f.node = tetgenTwoRegionBox(dir.path(), 0.02);  // small: the CLI runs twice per call
  const std::string stem = f.node.substr(0, f.node.size() - 5);
  f.oneRegionNode = dir.file("one.1.node");
  writeText(f.oneRegionNode, readText(f.node));
  // .ele lines are "index a b c d attribute" under a "tets 4 1" header: the attribute set to 1.
  std::string ele;
  std::vector<std::string> in = lines(readText(stem + ".ele"));
  for (size_t i = 0; i < in.size(); ++i) {
    std::istringstream fields(in[i]);
    std::vector<std::string> w;
    for (std::string x; fields >> x;) w.push_back(x);
    if (i > 0 && w.size() == 6 && w[0][0] != '#') w[5] = "1";
    for (size_t k = 0; k < w.size(); ++k) ele += (k ? " " : "") + w[k];
    ele += "\n";
  }
  writeText(dir.file("one.1.ele"), ele);
  return f;
}

}  // namespace

TEST(CliQualityInterfaces, TwoRegionBoxJsonAndTable) {
  TempDir dir;
  const TwoRegions f = twoRegionFiles(dir);
  const std::string spray = dir.file("two.spray");
  ASSERT_EQ(runCli("encode " + q(f.node) + " " + q(spray) + " --quiet").code, 0);
  const CliRun r = runCli("quality " + q(f.node) + " " + q(spray) + " --json --samples 2000");
  ASSERT_EQ(r.code, 0) << r.all;
  const Json j = parsed(r);
  ASSERT_EQ(j["region_sets"].items.size(), 1u) << r.out;
  EXPECT_EQ(j["region_sets"].items[0]["set"].str, "tetgen:region");
  EXPECT_GT(j["region_sets"].items[0]["input_interface_triangles"].num, 10);
  EXPECT_GT(j["quantization_floor_percent"].num, 0);
  EXPECT_TRUE(j["interfaces_outside_boundary"].items.empty()) << r.out;
  EXPECT_TRUE(j["interfaces_missing"].items.empty()) << r.out;
  for (const Json& l : j["levels"].items) {
    SCOPED_TRACE("level " + std::to_string(int(l["level"].num)));
    ASSERT_EQ(l["interfaces"].items.size(), 1u);
    const Json& i = l["interfaces"].items[0];
    EXPECT_EQ(i["set"].str, "tetgen:region");
    EXPECT_GT(i["triangles"].num, 0);
    EXPECT_EQ(i["hausdorff_percent"].kind, Json::Number);
    EXPECT_GE(i["hausdorff_percent"].num, i["rms_percent"].num);
    EXPECT_GE(i["hausdorff_bound_percent"].num, i["hausdorff_percent"].num);
    EXPECT_TRUE(i["within_boundary"].b);
    EXPECT_TRUE(l["interfaces_within_boundary"].b);
    EXPECT_TRUE(l.has("hausdorff_percent"));  // the boundary's keys keep their meaning
  }
  const CliRun t = runCli("quality " + q(f.node) + " " + q(spray) + " --samples 2000 --quiet");
  ASSERT_EQ(t.code, 0) << t.all;
  EXPECT_NE(t.out.find("tetgen:region%  iface_ok"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("interfaces within the boundary's error (Hausdorff <= the boundary's, "
                       "within the refinement's tolerance, + 2 x the quantization floor"),
            std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("): at every level"), std::string::npos) << t.out;
}

TEST(CliQualityInterfaces, LostInterfaceIsNoneAndOutside) {
  // A stream of the one-region mesh measured against the two-region input: no level has the
  // input's interface.
  TempDir dir;
  const TwoRegions f = twoRegionFiles(dir);
  const std::string spray = dir.file("one.spray");
  ASSERT_EQ(runCli("encode " + q(f.oneRegionNode) + " " + q(spray) + " --quiet").code, 0);
  const CliRun r = runCli("quality " + q(f.node) + " " + q(spray) + " --json --samples 500");
  ASSERT_EQ(r.code, 0) << r.all;
  const Json j = parsed(r);
  const std::vector<Json>& levels = j["levels"].items;
  ASSERT_FALSE(levels.empty());
  EXPECT_EQ(j["interfaces_missing"].items.size(), levels.size()) << r.out;
  EXPECT_EQ(j["interfaces_outside_boundary"].items.size(), levels.size()) << r.out;
  for (const Json& l : levels) {
    const Json& i = l["interfaces"].items.at(0);
    EXPECT_EQ(i["triangles"].num, 0);
    EXPECT_EQ(i["hausdorff_percent"].kind, Json::Null);
    EXPECT_EQ(i["rms_percent"].kind, Json::Null);
    EXPECT_FALSE(i["within_boundary"].b);
    EXPECT_FALSE(l["interfaces_within_boundary"].b);
  }
  const CliRun t = runCli("quality " + q(f.node) + " " + q(spray) + " --samples 500 --quiet");
  ASSERT_EQ(t.code, 0) << t.all;
  size_t none = 0;
  for (const std::string& line : lines(t.out)) {
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string x; in >> x;) w.push_back(x);
    none += w.size() == 10 && w[8] == "none" && w[9] == "NO";
  }
  EXPECT_EQ(none, levels.size()) << t.out;
  EXPECT_NE(t.out.find("interfaces lost (none at a level, the input has one) at levels 0, 1"),
            std::string::npos)
      << t.out;
  // An input without the stream's region set is an error that names the set.
  const std::string plain = tetgenRandomPoints(dir.file("pts"), 40, 3) + ".node";
  const CliRun other = runCli("quality " + q(plain) + " " + q(spray) + " --quiet");
  EXPECT_EQ(other.code, 1);
  EXPECT_NE(other.all.find("'tetgen:region'"), std::string::npos) << other.all;
}
