// The boundary the decoder keeps through the splits (RefineMesh::boundaryFaces) against the one
// computed from scratch (tetspray::boundaryTriangles), at every level: the same triangles in the
// same order, whatever level the first request comes at, whichever levels are read, in both
// stream modes and walk orders, on the shared meshes, on the hostile streams of tests/hostile/
// and on streams with bits flipped (a chunk rolled back must not leave stale flags behind). Also
// the positions and field values, which the decoder extends from level to level instead of
// redoing: equal to a fresh decoder's at every level.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/mesh.h"
#include "decoder/tetspray.h"
#include "encoder/encode.h"
#include "encoder/io/mesh_io.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::test;

namespace {

TetMesh randomMesh(size_t points, uint64_t seed) {
  TempDir dir;
  const std::string stem = tetgenRandomPoints(dir.file("pts"), points, seed);
  TetMesh m = readMeshOrFail(stem + ".node");
  Field s{"temperature", 1, {}};
  for (const Vec3& p : m.positions) s.values.push_back(float(p[0] - p[1] * p[2]));
  m.fields = {s};
  return m;
}

std::string encoded(const TetMesh& m, bool paper, WalkOrder order = WalkOrder::GeometryFirst) {
  EncodeOptions o;
  o.paper = paper;
  o.walkOrder = order;
  return encodeMesh(m, o);
}

// The from-scratch boundary of the decoder's current level.
std::vector<Tri> fromScratch(const Decoder& d) {
  return boundaryTriangles(d.tets(), d.vertexCount());
}

// The tet of each boundary face from scratch, independently of the decoder's flags: all faces
// sorted by their vertex sets, those that occur once kept, in tet and face order.
std::vector<uint32_t> boundaryTetsFromScratch(const Decoder& d) {
  std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>>
      faces;  // sorted vertices, 4 * tet + face
  const std::vector<Tet>& tets = d.tets();
  for (uint32_t t = 0; t < tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      Tri tri = tetFace(tets[t], f);
      std::sort(tri.begin(), tri.end());
      faces.push_back({tri, 4 * t + uint32_t(f)});
    }
  std::sort(faces.begin(), faces.end());
  std::vector<uint32_t> once;
  for (size_t i = 0; i < faces.size(); ++i) {
    const bool samePrev = i > 0 && faces[i - 1].first == faces[i].first;
    const bool sameNext = i + 1 < faces.size() && faces[i + 1].first == faces[i].first;
    if (!samePrev && !sameNext) once.push_back(faces[i].second);
  }
  std::sort(once.begin(), once.end());
  for (uint32_t& f : once) f /= 4;
  return once;
}

// The decoder's boundary and the tet of each triangle against the from-scratch ones. The tets are
// asked for first at odd calls, so that they are also computed with no triangles cached.
void expectBoundary(Decoder& d, const std::string& what) {
  static int calls = 0;
  const std::vector<uint32_t> tets = ++calls % 2 ? d.boundaryTets() : std::vector<uint32_t>();
  EXPECT_EQ(d.boundaryTriangles(), fromScratch(d)) << what;
  const std::vector<uint32_t> expected = boundaryTetsFromScratch(d);
  EXPECT_EQ(d.boundaryTets(), expected) << what;
  if (calls % 2) {
    EXPECT_EQ(tets, expected) << what << " (asked for before the triangles)";
  }
  ASSERT_EQ(d.boundaryTets().size(), d.boundaryTriangles().size()) << what;
  // Each triangle is a face of its tet.
  for (size_t i = 0; i < d.boundaryTets().size(); ++i) {
    const Tet& t = d.tets()[d.boundaryTets()[i]];
    const Tri& tri = d.boundaryTriangles()[i];
    int faces = 0;
    for (int f = 0; f < 4; ++f) faces += tetFace(t, f) == tri;
    ASSERT_EQ(faces, 1) << what << ", triangle " << i;
  }
}

// The end of the header or chunk that starts at `offset`, from the framing (the end of the data
// where the framing is nonsense: hostile streams are cut wherever their lengths say).
size_t pieceEnd(const std::string& s, size_t offset) {
  uint64_t end = s.size();
  if (offset == 0 && s.size() >= 12)
    end = getU32(s, 8);
  else if (offset > 0 && offset + 5 <= s.size())
    end = offset + 5 + uint64_t(getU32(s, offset));
  return end <= offset || end > s.size() ? s.size() : size_t(end);
}

// Decodes `s` chunk by chunk; from level `firstRead` on, reads the boundary at every level for
// which read(level) is true and compares it with the from-scratch one. Returns the levels read.
template <class Read>
int checkLevels(const std::string& s, uint32_t firstRead, Read read, const std::string& what) {
  Decoder d;
  int compared = 0;
  for (size_t off = 0; off < s.size() && d.status() == DecodeStatus::NeedMoreData;) {
    const size_t end = pieceEnd(s, off);
    const uint32_t before = d.levelCount();
    d.append(bytesOf(s) + off, end - off);
    off = end;
    if (d.levelCount() == before || d.levelCount() - 1 < firstRead || !read(d.levelCount() - 1))
      continue;
    expectBoundary(d, what + ", level " + std::to_string(d.levelCount() - 1));
    ++compared;
  }
  // Whatever became of the stream (complete, or an error with a chunk rolled back), the level it
  // ends at has the boundary of its tets.
  if (d.levelCount() > 0) {
    expectBoundary(d, what + ", at the end");
    ++compared;
  }
  return compared;
}

void checkEveryLevel(const std::string& s, const std::string& what) {
  checkLevels(
      s, 0, [](uint32_t) { return true; }, what);
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

const TetMesh& mesh() {
  static const TetMesh m = randomMesh(kSanitized ? 400 : 1500, 5);
  return m;
}

TEST(DecoderBoundary, EveryLevelMatchesFromScratchInEachMode) {
  const std::string def = encoded(mesh(), false);
  ASSERT_GE(parseFraming(def).chunks.size(), 5u);
  checkEveryLevel(def, "default mode");
  checkEveryLevel(encoded(mesh(), true), "paper mode");
  checkEveryLevel(encoded(mesh(), false, WalkOrder::WalkFirst), "walk-first");
}

// The flags are made from scratch at the first request, whenever it comes, and then kept through
// levels nobody reads.
TEST(DecoderBoundary, FirstRequestAtAnyLevelAndLevelsSkipped) {
  const std::string s = encoded(mesh(), false);
  const uint32_t levels = levelsWithin(parseFraming(s), s.size());
  for (uint32_t first : {0u, 1u, levels / 2, levels - 1}) {
    SCOPED_TRACE("first request at level " + std::to_string(first));
    EXPECT_GE(checkLevels(
                  s, first, [](uint32_t) { return true; }, "every level"),
              1);
    checkLevels(
        s, first, [](uint32_t k) { return k % 3 == 0; }, "every third level");
  }
  checkLevels(
      s, 0, [&](uint32_t k) { return k == 0 || k + 1 == levels; }, "first and last only");
}

TEST(DecoderBoundary, SharedMeshes) {
  const std::string dir = sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(kNoSharedData);
  std::vector<std::string> files = {"mfem_beam-tet.mesh", "sfepy_octahedron.node",
                                    "vtkdata_CylinderLinear.vtk", "sfepy_elbow.mesh"};
  if (!kSanitized) {
    files.push_back("ipc_monkey8K.msh");
    files.push_back("vtkdata_kiefer_dataset.vtu");
  }
  for (const std::string& f : files) {
    const TetMesh m = readMeshOrFail(dir + "/" + f);
    checkEveryLevel(encoded(m, false), f + ", default mode");
    checkEveryLevel(encoded(m, true), f + ", paper mode");
  }
}

TEST(DecoderBoundary, HostileStreams) {
  const std::string dir = std::string(TETSPRAY_SOURCE_DIR) + "/tests/hostile";
  std::ifstream list(dir + "/expected.txt");
  std::string line;
  int streams = 0;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    const std::string name = line.substr(0, line.find(' '));
    checkEveryLevel(readBytes(dir + "/" + name + ".spray"), name);
    ++streams;
  }
  EXPECT_GE(streams, 10);
}

// Bits flipped in the LOD chunks: most such streams fail in a chunk, which is rolled back after
// some of its splits changed the flags (the decoder then drops them and starts from scratch if
// asked again); others decode to other meshes. Either way every level handed out has the boundary
// of its tets.
TEST(DecoderBoundary, FlippedBits) {
  const std::string s = encoded(randomMesh(300, 9), false);
  const Framing f = parseFraming(s);
  ASSERT_GE(f.chunks.size(), 3u);
  const size_t from = f.chunks[1].payloadOffset();  // the first LOD chunk
  std::mt19937 rng(11);
  const int trials = kSanitized ? 60 : 300;
  for (int i = 0; i < trials; ++i) {
    std::string t = s;
    const size_t bit = from * 8 + rng() % ((s.size() - from) * 8);
    t[bit / 8] = char(t[bit / 8] ^ (1 << (bit % 8)));
    checkEveryLevel(t, "bit " + std::to_string(bit) + " flipped");
    // Read at the base level and at the end only: the end then reads the flags, not a boundary
    // cached at the last good level.
    checkLevels(
        t, 0, [](uint32_t k) { return k == 0; }, "bit " + std::to_string(bit) + ", ends");
  }
}

// Positions and field values are extended level by level: equal to those of a decoder that
// stops at that level and is read once.
TEST(DecoderBoundary, IncrementalPositionsAndFieldsMatchAFreshDecoder) {
  const std::string s = encoded(mesh(), false);
  const Framing f = parseFraming(s);
  Decoder d;
  d.append(bytesOf(s), f.headerBytes);
  for (const ChunkInfo& c : f.chunks) {
    const uint32_t before = d.levelCount();
    d.append(bytesOf(s) + c.offset, c.end() - c.offset);
    if (d.levelCount() == before) continue;
    const uint32_t level = d.levelCount() - 1;
    // Read only some levels, so that some extensions cover more than one level.
    if (level % 2 == 1 && level + 1 < levelsWithin(f, s.size())) continue;
    Decoder fresh(level);
    fresh.append(bytesOf(s), s.size());
    ASSERT_EQ(fresh.levelCount(), level + 1);
    EXPECT_EQ(d.positions(), fresh.positions()) << "level " << level;
    EXPECT_EQ(d.positionsF32(), fresh.positionsF32()) << "level " << level;
    EXPECT_EQ(d.fieldValues(0), fresh.fieldValues(0)) << "level " << level;
    EXPECT_EQ(d.boundaryTriangles(), fresh.boundaryTriangles()) << "level " << level;
  }
}

// The C API's boundary tets: the decoder's, one per triangle, at every level of a stream fed in
// pieces that end at its levels.
TEST(DecoderBoundary, CApiBoundaryTetsAtEveryLevel) {
  const std::string s = encoded(mesh(), false);
  const Framing f = parseFraming(s);
  tetspray_decoder* c = tetspray_decoder_create(UINT32_MAX);
  ASSERT_NE(c, nullptr);
  uint32_t count = 7;
  EXPECT_EQ(tetspray_decoder_boundary_tets(c, &count), nullptr);  // no level yet
  EXPECT_EQ(count, 0u);
  Decoder d;
  tetspray_decoder_append(c, bytesOf(s), f.headerBytes);
  d.append(bytesOf(s), f.headerBytes);
  int levels = 0;
  for (const ChunkInfo& k : f.chunks) {
    tetspray_decoder_append(c, bytesOf(s) + k.offset, k.end() - k.offset);
    d.append(bytesOf(s) + k.offset, k.end() - k.offset);
    if (tetspray_decoder_lod_count(c) == 0) continue;
    uint32_t nt = 0, nb = 0;
    const uint32_t* tets = tetspray_decoder_boundary_tets(c, &nt);
    tetspray_decoder_boundary_triangles(c, &nb);
    ASSERT_EQ(nt, nb);
    ASSERT_NE(tets, nullptr);
    EXPECT_EQ(std::vector<uint32_t>(tets, tets + nt), boundaryTetsFromScratch(d));
    EXPECT_EQ(tetspray_decoder_boundary_tets(c, nullptr), tets);  // cached for the level
    ++levels;
  }
  EXPECT_GE(levels, 5);
  tetspray_decoder_destroy(c);
}

}  // namespace
