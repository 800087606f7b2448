// The codec commands of the tetspray CLI end to end: encode a tetgen mesh, read its figures with
// `info --json`, decode levels to .vtu and TetGen files and read them back, and the failures: a
// level that does not exist, unreadable meshes and streams, bad option values, --help.
#include <gtest/gtest.h>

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

std::string q(const std::string& s) {
  return shellQuote(s);
}

CliRun cli(const std::string& args) {
  return runCli(args);
}

Json json(const CliRun& r, const std::string& what) {
  try {
    return parseJson(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": not JSON (" << e.what() << "): " << r.out;
    return {};
  }
}

uint64_t u(const Json& j, const char* key) {
  return j.has(key) ? uint64_t(j[key].num) : ~uint64_t(0);
}

// A tetgen Delaunay mesh of 600 random points, as .node/.ele; returns the .node path.
std::string tetgenMesh(const TempDir& dir) {
  return tetgenRandomPoints(dir.file("pts"), 600, 13) + ".node";
}

const char* kInfoKeys[] = {"vertices",
                           "tets",
                           "lods",
                           "base_vertices",
                           "base_tets",
                           "collapses",
                           "start_bits_per_collapse",
                           "loop_bits_per_collapse",
                           "split_bits_per_collapse",
                           "refinement_bits",
                           "refinement_bits_per_tet",
                           "base_bits",
                           "connectivity_bits_per_tet",
                           "geometry_bytes",
                           "field_bytes",
                           "total_bytes"};

// Relative agreement of a printed figure (%.6g) with its definition.
void expectNear6(double printed, double exact, const char* what) {
  EXPECT_NEAR(printed, exact, 1e-5 * std::max(1.0, std::fabs(exact))) << what;
}

}  // namespace

TEST(CliCodec, EncodeAndInfoJson) {
  TempDir dir;
  const std::string in = tetgenMesh(dir);
  const TetMesh input = readMeshOrFail(in);
  const std::string out = dir.file("m.spray");
  const CliRun enc = cli("encode " + q(in) + " " + q(out));
  ASSERT_EQ(enc.code, 0) << enc.all;
  EXPECT_NE(enc.all.find("tetspray: wrote"), std::string::npos) << enc.all;
  ASSERT_TRUE(std::filesystem::exists(out));

  const CliRun info = cli("info " + q(out) + " --json");
  ASSERT_EQ(info.code, 0) << info.all;
  const Json j = json(info, "info --json");
  for (const char* k : kInfoKeys) {
    ASSERT_TRUE(j.has(k)) << "info --json lacks '" << k << "': " << info.out;
    EXPECT_EQ(j[k].kind, Json::Number) << k;
  }
  EXPECT_EQ(u(j, "total_bytes"), std::filesystem::file_size(out));
  EXPECT_EQ(u(j, "vertices"), input.vertexCount());
  EXPECT_EQ(u(j, "tets"), input.tetCount());
  EXPECT_GE(u(j, "lods"), 1u);
  EXPECT_LT(u(j, "base_vertices"), input.vertexCount());
  EXPECT_LT(u(j, "base_tets"), input.tetCount());
  EXPECT_EQ(u(j, "collapses") + u(j, "base_vertices"), input.vertexCount());
  EXPECT_EQ(u(j, "field_bytes"), 0u);
  EXPECT_GT(u(j, "geometry_bytes"), 0u);
  EXPECT_EQ(j["mode"].str, "default");
  const double collapses = double(u(j, "collapses"));
  const double refinement = double(u(j, "refinement_bits"));
  expectNear6(j["refinement_bits_per_tet"].num,
              refinement / double(u(j, "tets") - u(j, "base_tets")),
              "refinement_bits_per_tet = refinement_bits / (tets - base_tets)");
  expectNear6(j["connectivity_bits_per_tet"].num,
              (double(u(j, "base_bits")) + refinement) / double(u(j, "tets")),
              "connectivity_bits_per_tet = (base_bits + refinement_bits) / tets");
  expectNear6((j["start_bits_per_collapse"].num + j["loop_bits_per_collapse"].num +
               j["split_bits_per_collapse"].num) *
                  collapses,
              refinement, "the bits per collapse add up to the refinement bits");
  ASSERT_TRUE(j.has("lod_vertices"));
  ASSERT_EQ(j["lod_vertices"].items.size(), u(j, "lods") + 1);
  EXPECT_EQ(uint64_t(j["lod_vertices"].items.back().num), input.vertexCount());
  EXPECT_EQ(uint64_t(j["lod_vertices"].items.front().num), u(j, "base_vertices"));

  // encode --json prints the same figures (file name aside), and nothing else on stdout.
  const CliRun enc2 = cli("encode " + q(in) + " " + q(dir.file("m2.spray")) + " --json");
  ASSERT_EQ(enc2.code, 0) << enc2.all;
  const Json j2 = json(enc2, "encode --json");
  for (const char* k : kInfoKeys) {
    ASSERT_TRUE(j2.has(k)) << k;
    EXPECT_EQ(j2[k].num, j[k].num) << k;
  }
  EXPECT_EQ(test::readText(out), test::readText(dir.file("m2.spray")))
      << "encoding is not deterministic";

  // The text form names the figures too.
  const CliRun text = cli("info " + q(out));
  ASSERT_EQ(text.code, 0) << text.all;
  EXPECT_NE(text.out.find("refinement bits"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find(std::to_string(input.tetCount())), std::string::npos) << text.out;

  // Paper mode says so.
  const CliRun paper =
      cli("encode " + q(in) + " " + q(dir.file("p.spray")) + " --mode paper --quiet --json");
  ASSERT_EQ(paper.code, 0) << paper.all;
  EXPECT_EQ(json(paper, "encode --mode paper --json")["mode"].str, "paper");
}

// A base that cannot be reached is reported: two lone tets cannot lose a vertex.
TEST(CliCodec, UnreachableBaseNoted) {
  TempDir dir;
  writeText(dir.file("two.node"),
            "8 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 3 0 0\n6 4 0 0\n7 3 1 0\n8 3 0 1\n");
  writeText(dir.file("two.ele"), "2 4 0\n1 1 2 3 4\n2 5 6 7 8\n");
  const CliRun enc = cli("encode " + q(dir.file("two.node")) + " " + q(dir.file("two.spray")) +
                         " --base-vertices 4");
  ASSERT_EQ(enc.code, 0) << enc.all;
  EXPECT_NE(enc.all.find("base of 4 vertices not reached: at 8 vertices no collapse remains"),
            std::string::npos)
      << enc.all;
  const CliRun quiet = cli("encode " + q(dir.file("two.node")) + " " + q(dir.file("q.spray")) +
                           " --base-vertices 4 --quiet");
  ASSERT_EQ(quiet.code, 0) << quiet.all;
  EXPECT_EQ(quiet.all.find("not reached"), std::string::npos) << quiet.all;
}

TEST(CliCodec, DecodeLevels) {
  TempDir dir;
  const std::string in = tetgenMesh(dir);
  const TetMesh input = readMeshOrFail(in);
  const std::string spray = dir.file("m.spray");
  ASSERT_EQ(cli("encode " + q(in) + " " + q(spray) + " --quiet").code, 0);
  const Json j = json(cli("info " + q(spray) + " --json"), "info");
  const uint64_t lods = u(j, "lods");
  ASSERT_GE(lods, 3u);

  struct Case {
    std::string option;
    uint64_t level;
  } cases[] = {{"--lod 0", 0}, {"--lod 2", 2}, {"--lod=" + std::to_string(lods), lods}, {"", lods}};
  for (const Case& c : cases) {
    SCOPED_TRACE("decode " + c.option);
    const std::string out =
        dir.file("lod" + std::to_string(c.level) + (c.option.empty() ? "d" : "") + ".vtu");
    const CliRun dec = cli("decode " + q(spray) + " " + q(out) + " " + c.option + " --json");
    ASSERT_EQ(dec.code, 0) << dec.all;
    const Json dj = json(dec, "decode --json");
    EXPECT_EQ(u(dj, "lod"), c.level);
    EXPECT_EQ(u(dj, "lods"), lods);
    const io::ReadResult r = io::readMesh(out);
    EXPECT_EQ(r.mesh.vertexCount(), uint64_t(j["lod_vertices"].items[c.level].num));
    EXPECT_EQ(r.mesh.tetCount(), uint64_t(j["lod_tets"].items[c.level].num));
    EXPECT_EQ(u(dj, "vertices"), r.mesh.vertexCount());
    EXPECT_EQ(u(dj, "tets"), r.mesh.tetCount());
    EXPECT_EQ(r.stats.flippedTets, 0u) << "decoded tets must be positively oriented";
    EXPECT_EQ(r.stats.droppedVertices, 0u);
    const ValidationReport v = validate(r.mesh);
    EXPECT_TRUE(v.ok()) << firstFinding(v);
  }
  EXPECT_EQ(io::readMesh(dir.file("lod0.vtu")).mesh.vertexCount(), u(j, "base_vertices"));
  EXPECT_EQ(io::readMesh(dir.file("lod0.vtu")).mesh.tetCount(), u(j, "base_tets"));
  const TetMesh last = io::readMesh(dir.file("lod" + std::to_string(lods) + "d.vtu")).mesh;
  EXPECT_EQ(last.vertexCount(), input.vertexCount());
  EXPECT_EQ(last.tetCount(), input.tetCount());

  // A level the stream does not have.
  const CliRun bad = cli("decode " + q(spray) + " " + q(dir.file("x.vtu")) + " --lod 999");
  EXPECT_EQ(bad.code, 1) << bad.all;
  EXPECT_NE(bad.all.find("--lod 999"), std::string::npos) << bad.all;
  EXPECT_NE(bad.all.find("0.." + std::to_string(lods)), std::string::npos) << bad.all;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.vtu")));
}

// With --keep-order the last level comes back in the input's vertex numbering: the same tets,
// oriented the same way, positions within half a quantization step; fields as well.
TEST(CliCodec, KeepOrderRestoresNumbering) {
  TempDir dir;
  TetMesh input = readMeshOrFail(tetgenMesh(dir));
  Field f{"heat", 1, {}}, g{"wind", 3, {}};
  for (const Vec3& p : input.positions) {
    f.values.push_back(float(p[0] - 2 * p[1] * p[2]));
    for (int k = 0; k < 3; ++k) g.values.push_back(float(p[k] * (k + 2)));
  }
  input.fields = {f, g};
  const std::string in = dir.file("in.vtu");
  io::writeMesh(in, input);
  for (const char* mode : {"default", "paper"})
    for (const char* out : {"out.vtu", "out.node"}) {
      SCOPED_TRACE(std::string(mode) + " mode, " + out);
      const std::string spray = dir.file(std::string(mode) + ".spray");
      ASSERT_EQ(
          cli("encode " + q(in) + " " + q(spray) + " --keep-order --quiet --mode " + mode).code, 0);
      const CliRun dec = cli("decode " + q(spray) + " " + q(dir.file(out)) + " --quiet");
      ASSERT_EQ(dec.code, 0) << dec.all;
      const io::ReadResult r = io::readMesh(dir.file(out));
      const TetMesh& m = r.mesh;
      EXPECT_EQ(r.stats.flippedTets, 0u);
      EXPECT_EQ(r.stats.droppedVertices, 0u);
      ASSERT_EQ(m.vertexCount(), input.vertexCount());
      ASSERT_EQ(m.tetCount(), input.tetCount());
      EXPECT_TRUE(canonicalTets(m.tets) == canonicalTets(input.tets))
          << "tets differ up to even permutations";
      const std::array<double, 3> tol = halfStep(input, 16);
      size_t far = 0;
      for (size_t v = 0; v < m.vertexCount(); ++v)
        for (int k = 0; k < 3; ++k)
          far += std::fabs(m.positions[v][k] - input.positions[v][k]) > tol[k];
      EXPECT_EQ(far, 0u) << "positions off by more than half a quantization step";
      ASSERT_EQ(m.fields.size(), 2u);
      for (size_t i = 0; i < 2; ++i) {
        const Field& a = input.fields[i];
        const Field& b = m.fields[i];
        EXPECT_EQ(b.name, a.name);
        ASSERT_EQ(b.components, a.components);
        ASSERT_EQ(b.values.size(), a.values.size());
        // Each component is quantized in its own range: half a 16-bit step of that range, plus
        // float rounding.
        const size_t nc = size_t(a.components);
        for (size_t c = 0; c < nc; ++c) {
          float lo = INFINITY, hi = -INFINITY;
          for (size_t k = c; k < a.values.size(); k += nc)
            lo = std::min(lo, a.values[k]), hi = std::max(hi, a.values[k]);
          const double t =
              (double(hi) - lo) / 65535 / 2 + 4e-7 * std::max(std::fabs(lo), std::fabs(hi));
          size_t bad = 0;
          for (size_t k = c; k < a.values.size(); k += nc)
            bad += std::fabs(double(a.values[k]) - b.values[k]) > t;
          EXPECT_EQ(bad, 0u) << "field " << a.name << " component " << c;
        }
      }
    }
}

TEST(CliCodec, UnreadableInputs) {
  TempDir dir;
  // Outputs from an earlier run: a failed command must leave them as they were, and no temporary
  // file behind.
  const std::string kEarlier = "output of an earlier run\n";
  writeText(dir.file("o.spray"), kEarlier);
  writeText(dir.file("o.vtu"), kEarlier);
  auto expectOutputsUntouched = [&](const std::string& what) {
    EXPECT_EQ(readText(dir.file("o.spray")), kEarlier) << what << ": o.spray was changed";
    EXPECT_EQ(readText(dir.file("o.vtu")), kEarlier) << what << ": o.vtu was changed";
    EXPECT_TRUE(tempFilesIn(dir.path()).empty()) << what << ": a temporary file was left";
  };
  // A .node file whose point rows are cut short.
  const std::string bad = dir.file("broken.node");
  writeText(bad, "4 3 0 0\n0 0 0 0\n1 1 0\n");
  writeText(dir.file("broken.ele"), "1 4 0\n0 0 1 2 3\n");
  CliRun r = cli("encode " + q(bad) + " " + q(dir.file("o.spray")) + " --quiet");
  EXPECT_EQ(r.code, 1) << r.all;
  EXPECT_NE(r.all.find("broken.node"), std::string::npos) << r.all;
  expectOutputsUntouched("broken.node");

  // A file that does not exist.
  r = cli("encode " + q(dir.file("missing.vtu")) + " " + q(dir.file("o.spray")) + " --quiet");
  EXPECT_EQ(r.code, 1) << r.all;
  EXPECT_NE(r.all.find("missing.vtu"), std::string::npos) << r.all;
  expectOutputsUntouched("missing.vtu");

  // A mesh the encoder refuses: two tets on the same four vertices.
  writeText(dir.file("dup.node"), "5 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n4 1 1 1\n");
  writeText(dir.file("dup.ele"), "3 4 0\n0 0 1 2 3\n1 1 2 3 4\n2 0 1 2 3\n");
  r = cli("encode " + q(dir.file("dup.node")) + " " + q(dir.file("o.spray")) + " --quiet");
  EXPECT_EQ(r.code, 1) << r.all;
  EXPECT_NE(r.all.find("duplicate tet"), std::string::npos) << r.all;
  EXPECT_NE(r.all.find("dup.node"), std::string::npos)
      << "the message should name the file: " << r.all;
  expectOutputsUntouched("dup.node");

  // Streams that are not streams, or are damaged.
  const std::string notSpray = dir.file("junk.spray");
  writeText(notSpray, "this is not a tetspray stream");
  for (const std::string& cmd :
       {"decode " + q(notSpray) + " " + q(dir.file("o.vtu")), "info " + q(notSpray) + " --json"}) {
    r = cli(cmd);
    EXPECT_EQ(r.code, 1) << cmd << ": " << r.all;
    EXPECT_NE(r.all.find("junk.spray"), std::string::npos) << cmd << ": " << r.all;
    EXPECT_NE(r.all.find("magic"), std::string::npos) << cmd << ": " << r.all;
    expectOutputsUntouched(cmd);
  }
  const std::string in = tetgenMesh(dir);
  const std::string good = dir.file("good.spray");
  ASSERT_EQ(cli("encode " + q(in) + " " + q(good) + " --quiet").code, 0);
  const std::string bytes = readText(good);
  writeText(dir.file("cut.spray"), bytes.substr(0, bytes.size() / 2));
  r = cli("decode " + q(dir.file("cut.spray")) + " " + q(dir.file("o.vtu")));
  EXPECT_EQ(r.code, 1) << r.all;
  EXPECT_NE(r.all.find("cut short"), std::string::npos) << r.all;
  r = cli("info " + q(dir.file("cut.spray")) + " --json");
  EXPECT_EQ(r.code, 1) << r.all;
  EXPECT_NE(r.all.find("cut.spray"), std::string::npos) << r.all;
  expectOutputsUntouched("cut.spray");
}

TEST(CliCodec, Help) {
  for (const char* cmd : {"encode", "decode", "info"}) {
    const CliRun r = cli(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_EQ(r.out.rfind(std::string("usage: tetspray ") + cmd, 0), 0u) << cmd << ": " << r.out;
  }
  const CliRun e = cli("encode --help");
  for (const char* opt :
       {"--mode", "--bits", "--base-vertices", "--keep-order", "--json", "--quiet"})
    EXPECT_NE(e.out.find(opt), std::string::npos) << "encode --help does not mention " << opt;
  EXPECT_NE(cli("decode --help").out.find("--lod"), std::string::npos);
}

TEST(CliCodec, BadOptionValues) {
  TempDir dir;
  const std::string in = tetgenMesh(dir);
  const std::string out = q(dir.file("o.spray"));
  // A usage error must not touch an existing output.
  const std::string kEarlier = "output of an earlier run\n";
  writeText(dir.file("o.spray"), kEarlier);
  struct Case {
    std::string args;
    std::string message;
  } cases[] = {
      {"encode " + q(in) + " " + out + " --bits 7", "--bits"},
      {"encode " + q(in) + " " + out + " --bits 25", "8..24"},
      {"encode " + q(in) + " " + out + " --bits twelve", "--bits"},
      {"encode " + q(in) + " " + out + " --bits", "--bits needs a value"},
      {"encode " + q(in) + " " + out + " --mode foo", "--mode"},
      {"encode " + q(in) + " " + out + " --mode", "--mode needs a value"},
      {"encode " + q(in) + " " + out + " --base-vertices 2", "--base-vertices"},
      {"encode " + q(in) + " " + out + " --base-vertices -5", "--base-vertices"},
      {"encode " + q(in) + " " + out + " --frobnicate", "unknown option --frobnicate"},
      {"encode " + q(in), "missing argument"},
      {"decode " + out + " " + q(dir.file("x.vtu")) + " --lod x", "--lod"},
      {"decode " + out + " " + q(dir.file("x.vtu")) + " --lod -1", "--lod"},
      {"info " + out + " extra", "too many arguments"},
  };
  for (const Case& c : cases) {
    const CliRun r = cli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.all;
    EXPECT_NE(r.all.find(c.message), std::string::npos) << c.args << ": " << r.all;
    EXPECT_NE(r.all.find("--help"), std::string::npos)
        << c.args << ": the message should point to --help";
  }
  EXPECT_EQ(readText(dir.file("o.spray")), kEarlier) << "a usage error changed the output";
  EXPECT_FALSE(std::filesystem::exists(dir.file("x.vtu")));
  EXPECT_TRUE(tempFilesIn(dir.path()).empty());
  // Values at the ends of the ranges are accepted.
  for (const char* ok :
       {"--bits 8", "--bits 24", "--bits=12", "--base-vertices 4", "--mode=paper"}) {
    const CliRun r = cli("encode " + q(in) + " " + out + " --quiet " + ok);
    EXPECT_EQ(r.code, 0) << ok << ": " << r.all;
  }
}
