// The committed hostile streams of tests/hostile/ (README.md there says what each attacks): each
// gives its expected status, error and level count, whole, chunk by chunk and in random pieces;
// every level the decoder hands out on the way is a valid mesh; and a decoder built with a 32-bit
// size_t (scripts/test builds tests/tools/lod_hashes with -m32) gives the same output as the
// native one, level by level.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "decoder/decoder.h"
#include "decoder/mesh.h"
#include "tests/test_util.h"
#include "tests/tools/hostile_streams.h"

namespace tetspray {
namespace {

struct Expected {
  std::string name, status;
  int error = 0;
  uint32_t levels = 0;
};

std::string hostileDir() {
  return std::string(TETSPRAY_SOURCE_DIR) + "/tests/hostile";
}

std::vector<Expected> expectations() {
  std::ifstream in(hostileDir() + "/expected.txt");
  std::vector<Expected> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Expected e;
    s >> e.name >> e.status >> e.error >> e.levels;
    out.push_back(e);
  }
  return out;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const char* statusName(DecodeStatus s) {
  return s == DecodeStatus::Complete ? "complete"
         : s == DecodeStatus::Error  ? "error"
                                     : "incomplete";
}

// Independent of the decoder's own checks: mesh.h's validate() on the quantized grid.
void expectValidLevel(Decoder& d, const std::string& where) {
  TetMesh m;
  for (const auto& q : d.quantizedPositions())
    m.positions.push_back({double(q[0]), double(q[1]), double(q[2])});
  m.tets = d.tets();
  const ValidationReport r = validate(m, 3);
  for (Problem p : {Problem::IndexOutOfRange, Problem::RepeatedVertex, Problem::ZeroVolume,
                    Problem::NegativeOrientation, Problem::DuplicateTet, Problem::NonManifoldFace})
    EXPECT_EQ(r.count(p), 0u) << where << ", level " << d.levelCount() - 1 << ": "
                              << problemName(p);
}

// Feeds the stream in pieces cut by `nextPiece`, checking every new level as it appears.
void decodeInPieces(Decoder& d, const std::string& s,
                    const std::function<size_t(size_t)>& nextPiece, const std::string& where) {
  size_t off = 0;
  while (off < s.size() && d.status() == DecodeStatus::NeedMoreData) {
    const size_t n = std::min(nextPiece(off), s.size() - off);
    const uint32_t before = d.levelCount();
    d.append(reinterpret_cast<const uint8_t*>(s.data()) + off, n);
    off += n;
    if (d.levelCount() != before) expectValidLevel(d, where);
  }
}

TEST(HostileStreams, EachGivesItsExpectedStatusAndOnlyValidLevels) {
  const std::vector<Expected> all = expectations();
  ASSERT_GE(all.size(), 10u) << "tests/hostile/expected.txt is missing or short";
  for (const Expected& e : all) {
    SCOPED_TRACE(e.name);
    const std::string s = readBytes(hostileDir() + "/" + e.name + ".spray");
    ASSERT_FALSE(s.empty());
    Decoder whole;
    whole.append(reinterpret_cast<const uint8_t*>(s.data()), s.size());
    EXPECT_EQ(statusName(whole.status()), e.status);
    EXPECT_EQ(int(whole.error()), e.error) << whole.errorMessage();
    EXPECT_EQ(whole.levelCount(), e.levels);
    if (whole.status() == DecodeStatus::Error) {
      EXPECT_NE(whole.errorMessage().find("stream byte "), std::string::npos);
    }
    if (whole.levelCount()) expectValidLevel(whole, "whole");

    std::mt19937 rng(7);
    for (const size_t maxPiece : {size_t(1), size_t(7), size_t(4096)}) {
      if (maxPiece == 1 && s.size() > 20000) continue;  // byte by byte only for the small ones
      Decoder d;
      decodeInPieces(
          d, s, [&](size_t) { return size_t(1 + rng() % maxPiece); },
          "pieces of up to " + std::to_string(maxPiece));
      EXPECT_EQ(statusName(d.status()), e.status);
      EXPECT_EQ(int(d.error()), e.error);
      EXPECT_EQ(d.levelCount(), e.levels);
      EXPECT_EQ(d.tets(), whole.tets());
      EXPECT_EQ(d.quantizedPositions(), whole.quantizedPositions());
    }
  }
}

// The committed files are the generator's output: the README's account of each is true.
TEST(HostileStreams, CommittedFilesAreTheGeneratorsStreams) {
  for (const hostile::NamedStream& s : hostile::allHostileStreams())
    EXPECT_EQ(readBytes(hostileDir() + "/" + s.name + ".spray"), s.bytes) << s.name;
}

// `runner` runs the tool when the kernel cannot (qemu-i386 for a 32-bit build), or is "".
std::string lodHashes(const std::string& runner, const std::string& tool, const std::string& file) {
  std::string out;
  EXPECT_EQ(test::runCommand(runner + " '" + tool + "' '" + file + "'", &out), 0) << tool;
  return out;
}

TEST(HostileStreams, A32BitDecoderGivesTheSameLevels) {
  const char* tool32 = std::getenv("TETSPRAY_LOD_HASHES32");
  if (!tool32 || !*tool32)
    TETSPRAY_SKIP(
        "TETSPRAY_LOD_HASHES32 (lod_hashes built with -m32) is not set; scripts/test sets it");
  const char* runner = std::getenv("TETSPRAY_RUN32");
  const std::string elf = readBytes(tool32);
  ASSERT_GE(elf.size(), 5u) << tool32;
  EXPECT_EQ(elf.substr(0, 4),
            "\x7f"
            "ELF");
  EXPECT_EQ(int(elf[4]), 1) << tool32 << " is not a 32-bit executable (ELF class 1)";
  for (const Expected& e : expectations()) {
    const std::string file = hostileDir() + "/" + e.name + ".spray";
    const std::string native = lodHashes("", TETSPRAY_LOD_HASHES, file);
    EXPECT_NE(native.find("\"status\":\"" + e.status + "\""), std::string::npos) << e.name;
    EXPECT_EQ(lodHashes(runner ? runner : "", tool32, file), native) << e.name;
  }
}

}  // namespace
}  // namespace tetspray
