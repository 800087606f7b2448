// The mesh commands of the tetspray CLI (`info MESH`, `convert`), its usage errors (exit 2), and
// the failure branches of the atomic file writer (encoder/io/mesh_io.cpp writeFileAtomic): an
// unwritable folder, a failed write, a failed rename. In each failure an output that existed
// before must stay byte-identical and no temporary file may remain.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "decoder/mesh.h"
#include "encoder/io/mesh_io.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::test;

namespace {

const std::string kEarlier = "output of an earlier run\n";

std::string q(const std::string& s) {
  return shellQuote(s);
}

Json jsonOf(const CliRun& r, const std::string& what) {
  try {
    return parseJson(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not JSON (" << e.what() << "): " << r.out;
    return {};
  }
}

double num(const Json& j, const char* key) {
  return j.has(key) ? j[key].num : -1;
}

// One positive tet written with two corners swapped, and a fifth vertex no tet uses.
std::string flippedTetMesh(const TempDir& dir) {
  writeText(dir.file("flip.node"), "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 5 5 5\n");
  writeText(dir.file("flip.ele"), "1 4 0\n0 0 2 1 3\n");
  return dir.file("flip.node");
}

// A seeded tetgen mesh with a scalar and a vector field, two region sets (halves by x: labels 3
// and 5; every tet its own label) and a scalar cell field, written as .vtu.
std::string meshWithFields(const TempDir& dir, TetMesh* mesh) {
  TetMesh m = readMeshOrFail(tetgenRandomPoints(dir.file("pts"), 200, 31) + ".node");
  Field s{"heat", 1, {}}, v{"wind", 3, {}};
  for (const Vec3& p : m.positions) {
    s.values.push_back(float(p[0] * p[1]));
    for (int k = 0; k < 3; ++k) v.values.push_back(float(p[k] - k));
  }
  m.fields = {s, v};
  CellLabels half{"half", {}}, own{"own", {}};
  Field x{"x of corner 0", 1, {}};
  for (size_t t = 0; t < m.tetCount(); ++t) {
    const double cx = m.positions[m.tets[t][0]][0];
    half.labels.push_back(cx < 0.5 ? 3 : 5);
    own.labels.push_back(int32_t(t));
    x.values.push_back(float(cx));
  }
  m.regions = {half, own};
  m.cellFields = {x};
  const std::string path = dir.file("fields.vtu");
  io::writeMesh(path, m);
  if (mesh) *mesh = m;
  return path;
}

TEST(CliMesh, InfoJsonOfAMesh) {
  TempDir dir;
  TetMesh m;
  const std::string path = meshWithFields(dir, &m);
  const CliRun r = runCli("info " + q(path) + " --json");
  ASSERT_EQ(r.code, 0) << r.all;
  const Json j = jsonOf(r, "info MESH --json");
  EXPECT_EQ(j["file"].str, path);
  EXPECT_NE(j["format"].str.find("vtu"), std::string::npos) << j["format"].str;
  EXPECT_EQ(num(j, "vertices"), double(m.vertexCount()));
  EXPECT_EQ(num(j, "tets"), double(m.tetCount()));
  EXPECT_EQ(num(j, "boundary_triangles"), double(boundaryTriangles(m).size()));
  EXPECT_EQ(num(j, "components"), 1.0);
  ASSERT_EQ(j["fields"].items.size(), 2u);
  EXPECT_EQ(j["fields"].items[0].str, "heat");
  EXPECT_EQ(j["fields"].items[1].str, "wind");
  EXPECT_EQ(j["field_components"]["heat"].num, 1.0);
  EXPECT_EQ(j["field_components"]["wind"].num, 3.0);
  ASSERT_EQ(j["cell_fields"].items.size(), 1u);
  EXPECT_EQ(j["cell_fields"].items[0]["name"].str, "x of corner 0");
  EXPECT_EQ(j["cell_fields"].items[0]["kind"].str, "cell field");
  EXPECT_EQ(j["cell_fields"].items[0]["components"].num, 1.0);
  ASSERT_EQ(j["regions"].items.size(), 2u);
  EXPECT_EQ(j["regions"].items[0]["name"].str, "half");
  EXPECT_EQ(j["regions"].items[0]["kind"].str, "region labels");
  EXPECT_EQ(j["regions"].items[0]["distinct_labels"].num, 2.0);
  EXPECT_EQ(j["regions"].items[1]["distinct_labels"].num, double(m.tetCount()));
  EXPECT_EQ(j["problems"][problemName(Problem::CellDataSizeMismatch)].num, 0.0);
  EXPECT_EQ(num(j, "flipped_tets"), 0.0);
  EXPECT_EQ(num(j, "dropped_vertices"), 0.0);
  EXPECT_EQ(num(j, "skipped_elements"), 0.0);
  EXPECT_EQ(j["valid"].kind, Json::Bool);
  EXPECT_TRUE(j["valid"].b);
  EXPECT_TRUE(j["findings"].items.empty());

  // The text form lists them too.
  const CliRun t = runCli("info " + q(path));
  ASSERT_EQ(t.code, 0) << t.all;
  EXPECT_NE(t.out.find("\ncell fields:         x of corner 0 (1)\n"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("\nregion labels:       half (2 distinct labels), own (" +
                       std::to_string(m.tetCount()) + " distinct labels)\n"),
            std::string::npos)
      << t.out;
  const CliRun none = runCli("info " + q(flippedTetMesh(dir)));
  EXPECT_NE(none.out.find("\ncell fields:         none\nregion labels:       none\n"),
            std::string::npos)
      << none.out;
}

TEST(CliMesh, InfoReportsRepairsAndProblems) {
  TempDir dir;
  CliRun r = runCli("info " + q(flippedTetMesh(dir)) + " --json");
  ASSERT_EQ(r.code, 0) << r.all;
  Json j = jsonOf(r, "info flip.node --json");
  EXPECT_EQ(num(j, "flipped_tets"), 1.0);
  EXPECT_EQ(num(j, "dropped_vertices"), 1.0);
  EXPECT_EQ(num(j, "vertices"), 4.0);
  EXPECT_EQ(num(j, "tets"), 1.0);
  EXPECT_EQ(num(j, "boundary_triangles"), 4.0);
  EXPECT_TRUE(j["valid"].b);

  // Two tets on the same four vertices: read, but not valid.
  writeText(dir.file("dup.node"), "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 1 1 1\n");
  writeText(dir.file("dup.ele"), "3 4 0\n0 0 1 2 3\n1 1 2 3 4\n2 0 1 2 3\n");
  r = runCli("info " + q(dir.file("dup.node")) + " --json");
  ASSERT_EQ(r.code, 0) << r.all;
  j = jsonOf(r, "info dup.node --json");
  EXPECT_FALSE(j["valid"].b);
  EXPECT_EQ(j["problems"][problemName(Problem::DuplicateTet)].num, 1.0) << r.out;
  ASSERT_FALSE(j["findings"].items.empty());

  // The text form says the same.
  r = runCli("info " + q(dir.file("dup.node")));
  ASSERT_EQ(r.code, 0) << r.all;
  EXPECT_NE(r.out.find("problems found"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(problemName(Problem::DuplicateTet)), std::string::npos) << r.out;
  r = runCli("info " + q(flippedTetMesh(dir)));
  ASSERT_EQ(r.code, 0) << r.all;
  EXPECT_NE(r.out.find("1 tets flipped, 1 unreferenced vertices dropped"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("validation:          ok"), std::string::npos) << r.out;
}

TEST(CliMesh, ConvertVtuToTetGenAndBack) {
  TempDir dir;
  TetMesh m;
  const std::string in = meshWithFields(dir, &m);
  const std::string node = dir.file("out.node");
  CliRun r = runCli("convert " + q(in) + " " + q(node) + " --json");
  ASSERT_EQ(r.code, 0) << r.all;
  const Json j = jsonOf(r, "convert --json");
  EXPECT_EQ(j["input"].str, in);
  EXPECT_EQ(j["output"].str, node);
  EXPECT_EQ(num(j, "vertices"), double(m.vertexCount()));
  EXPECT_EQ(num(j, "tets"), double(m.tetCount()));
  ASSERT_EQ(j["fields"].items.size(), 2u);
  ASSERT_EQ(j["cell_fields"].items.size(), 1u);
  EXPECT_EQ(j["cell_fields"].items[0].str, "x of corner 0");
  ASSERT_EQ(j["regions"].items.size(), 2u);
  EXPECT_EQ(j["regions"].items[1].str, "own");
  EXPECT_EQ(num(j, "flipped_tets"), 0.0);
  EXPECT_EQ(num(j, "dropped_vertices"), 0.0);
  EXPECT_EQ(num(j, "skipped_elements"), 0.0);
  EXPECT_TRUE(std::filesystem::exists(dir.file("out.ele")));

  const std::string back = dir.file("back.vtu");
  r = runCli("convert " + q(node) + " " + q(back));
  ASSERT_EQ(r.code, 0) << r.all;
  EXPECT_NE(r.all.find("tetspray: wrote " + back), std::string::npos) << r.all;
  EXPECT_TRUE(
      runCli("convert " + q(node) + " " + q(dir.file("quiet.vtu")) + " --quiet").all.empty());
  const TetMesh b = readMeshOrFail(back);
  EXPECT_EQ(b.tets, m.tets);
  ASSERT_EQ(b.vertexCount(), m.vertexCount());
  size_t far = 0;
  for (size_t v = 0; v < m.vertexCount(); ++v)
    for (int k = 0; k < 3; ++k) far += std::fabs(b.positions[v][k] - m.positions[v][k]) > 1e-12;
  EXPECT_EQ(far, 0u) << "positions changed through .node/.ele";
  ASSERT_EQ(b.fields.size(), 2u);
  for (size_t f = 0; f < 2; ++f) {
    EXPECT_EQ(b.fields[f].name, m.fields[f].name);
    EXPECT_EQ(b.fields[f].components, m.fields[f].components);
    EXPECT_EQ(b.fields[f].values, m.fields[f].values) << m.fields[f].name;
  }
  // TetGen holds the first region set only (its .ele attribute), under its name.
  EXPECT_EQ(b.regions, std::vector<CellLabels>{m.regions[0]});
  EXPECT_TRUE(b.cellFields.empty());
}

TEST(CliMesh, ConvertFixesOrientation) {
  TempDir dir;
  const CliRun r =
      runCli("convert " + q(flippedTetMesh(dir)) + " " + q(dir.file("fixed.vtu")) + " --json");
  ASSERT_EQ(r.code, 0) << r.all;
  const Json j = jsonOf(r, "convert flip.node --json");
  EXPECT_EQ(num(j, "flipped_tets"), 1.0);
  EXPECT_EQ(num(j, "dropped_vertices"), 1.0);
  const TetMesh m = readMeshOrFail(dir.file("fixed.vtu"));
  EXPECT_TRUE(validate(m).ok()) << firstFinding(validate(m));
  EXPECT_EQ(m.tetCount(), 1u);
}

// main.cpp: no command, an unknown command, and the UsageError of every command exit with 2 and
// a message on stderr that points to --help; `--help` prints the usage on stdout and exits 0.
TEST(CliMesh, UsageErrorsExitTwo) {
  TempDir dir;
  CliRun r = runCli("");
  EXPECT_EQ(r.code, 2) << r.all;
  EXPECT_TRUE(r.out.empty()) << "the usage goes to stderr when no command is given: " << r.out;
  EXPECT_EQ(r.all.rfind("usage: tetspray <command>", 0), 0u) << r.all;

  r = runCli("frobnicate x y");
  EXPECT_EQ(r.code, 2) << r.all;
  EXPECT_NE(r.all.find("unknown command 'frobnicate'"), std::string::npos) << r.all;
  EXPECT_NE(r.all.find("usage: tetspray <command>"), std::string::npos) << r.all;

  for (const char* help : {"--help", "-h", "help"}) {
    r = runCli(help);
    EXPECT_EQ(r.code, 0) << help;
    EXPECT_EQ(r.out.rfind("usage: tetspray <command>", 0), 0u) << help << ": " << r.out;
  }

  const std::string in = q(flippedTetMesh(dir));
  const std::string out = q(dir.file("o.vtu"));
  writeText(dir.file("o.vtu"), kEarlier);
  struct Case {
    std::string args;
    std::string message;
  } cases[] = {
      {"convert " + in, "missing argument"},
      {"convert " + in + " " + out + " " + out, "too many arguments"},
      {"convert " + in + " " + out + " --frobnicate", "unknown option --frobnicate"},
      {"info", "missing argument"},
      {"info " + in + " " + in, "too many arguments"},
      {"info " + in + " --verbose", "unknown option --verbose"},
  };
  for (const Case& c : cases) {
    r = runCli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.all;
    EXPECT_NE(r.all.find(c.message), std::string::npos) << c.args << ": " << r.all;
    const std::string command = c.args.substr(0, c.args.find(' '));
    EXPECT_NE(r.all.find("see 'tetspray " + command + " --help'"), std::string::npos)
        << c.args << ": " << r.all;
  }
  EXPECT_EQ(readText(dir.file("o.vtu")), kEarlier) << "a usage error changed the output";
  for (const char* cmd : {"convert", "info"}) {
    r = runCli(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_EQ(r.out.rfind(std::string("usage: tetspray ") + cmd, 0), 0u) << r.out;
  }
}

// ---- The atomic writer's failure branches ------------------------------------------------------

// A folder the CLI cannot create files in. Root ignores permissions, so there the CLI runs with
// CAP_DAC_OVERRIDE and CAP_DAC_READ_SEARCH dropped from its bounding set (setpriv), which makes
// the folder's mode apply to it.
TEST(AtomicWrite, UnwritableFolderKeepsTheEarlierOutput) {
  TempDir dir;
  const std::string in = flippedTetMesh(dir);
  const std::string ro = dir.file("ro");
  std::filesystem::create_directory(ro);
  const std::string earlier = ro + "/out.vtu";
  writeText(earlier, kEarlier);
  std::filesystem::permissions(
      ro, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec |
              std::filesystem::perms::group_read | std::filesystem::perms::group_exec |
              std::filesystem::perms::others_read | std::filesystem::perms::others_exec);
  std::string prefix;
  if (::geteuid() == 0) {
    if (runCommand("setpriv --bounding-set=-dac_override,-dac_read_search -- true") != 0) {
      std::filesystem::permissions(ro, std::filesystem::perms::owner_all);
      TETSPRAY_SKIP("running as root without setpriv able to drop CAP_DAC_OVERRIDE");
    }
    prefix = "setpriv --bounding-set=-dac_override,-dac_read_search -- ";
  }
  const CliRun r = runCli("convert " + q(in) + " " + q(earlier) + " --quiet", prefix);
  std::filesystem::permissions(ro, std::filesystem::perms::owner_all);
  EXPECT_EQ(r.code, 1) << r.all;
  EXPECT_NE(r.all.find(earlier + ": cannot open"), std::string::npos) << r.all;
  EXPECT_EQ(readText(earlier), kEarlier);
  EXPECT_TRUE(tempFilesIn(ro).empty());
}

// A write that fails part way (the file size limit stands in for a full disk).
TEST(AtomicWrite, FailedWriteKeepsTheEarlierOutput) {
  TempDir dir;
  const std::string path = dir.file("out.vtu");
  writeText(path, kEarlier);
  rlimit old{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  rlimit small = old;
  small.rlim_cur = 4096;
  void (*oldHandler)(int) = ::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    io::writeFileAtomic(path, std::string(1 << 20, 'x'));
  } catch (const io::MeshIoError& err) {
    message = err.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  ::signal(SIGXFSZ, oldHandler);
  EXPECT_NE(message.find(path + ": write error"), std::string::npos) << message;
  EXPECT_EQ(readText(path), kEarlier);
  EXPECT_TRUE(tempFilesIn(dir.path()).empty());
}

// The rename into place fails when the output's name is taken by a folder.
TEST(AtomicWrite, FailedRenameLeavesNoTemporaryFile) {
  TempDir dir;
  const std::string path = dir.file("out.vtu");
  std::filesystem::create_directory(path);
  writeText(path + "/inside", kEarlier);
  const std::string message = ioErrorOf([&] { io::writeFileAtomic(path, "new contents"); });
  EXPECT_NE(message.find(path + ": cannot rename"), std::string::npos) << message;
  EXPECT_TRUE(std::filesystem::is_directory(path));
  EXPECT_EQ(readText(path + "/inside"), kEarlier);
  EXPECT_TRUE(tempFilesIn(dir.path()).empty());
}

}  // namespace
