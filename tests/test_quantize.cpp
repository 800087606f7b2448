// encoder/quantize.h: positions to the grid with every tet kept positive, checked against plain
// rounding (tests/codec_test_util.h) and an exact orientation test of its own.
#include <gtest/gtest.h>

#include "decoder/orient.h"
#include "encoder/quantize.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

namespace tetspray {
namespace {

void expectContract(const TetMesh& m, unsigned bits, const std::string& what) {
  SCOPED_TRACE(what);
  const Quantization qz = quantizePositions(m, bits);
  const auto rounded = test::roundToGrid(m, bits, qz.lo, qz.hi);
  ASSERT_EQ(qz.q.size(), m.vertexCount());
  uint64_t flatRounded = 0, positive = 0;
  for (const Tet& t : m.tets) {
    auto r = [&](int i) { return rounded[t[i]]; };
    flatRounded += orient3dExact(r(0), r(1), r(2), r(3)) <= 0;
    positive += orient3dExact(qz.q[t[0]], qz.q[t[1]], qz.q[t[2]], qz.q[t[3]]) > 0;
  }
  EXPECT_EQ(qz.flatAfterRounding, flatRounded);
  EXPECT_EQ(positive, m.tetCount()) << "a tet is flat or inverted on the grid";
  uint64_t moved = 0;
  for (size_t v = 0; v < m.vertexCount(); ++v) {
    int64_t most = 0;
    for (int k = 0; k < 3; ++k)
      most = std::max<int64_t>(most, std::abs(int64_t(qz.q[v][k]) - rounded[v][k]));
    EXPECT_LE(most, kMaxQuantizationMove) << "vertex " << v;
    moved += most > 0;
  }
  EXPECT_EQ(qz.verticesMoved, moved);
  // Only vertices of slivers move: with nothing flat after rounding, nothing moves.
  if (flatRounded == 0) {
    EXPECT_EQ(moved, 0u);
  } else {
    EXPECT_GT(moved, 0u);
  }
}

TEST(Quantize, KeepsEveryTetPositiveAndMovesOnlySliverVertices) {
  test::TempDir dir;
  const TetMesh m =
      test::readMeshOrFail(test::tetgenRandomPoints(dir.file("pts"), 1000, 11) + ".node");
  // At 8 bits slivers on the box must move outwards (the margin); 16 has nothing to move here.
  for (unsigned bits : {8u, 10u, 12u, 16u}) expectContract(m, bits, std::to_string(bits) + " bits");
  EXPECT_EQ(quantizePositions(m, 8).margin, kMaxQuantizationMove);
  EXPECT_EQ(quantizePositions(m, 16).margin, 0);
}

TEST(Quantize, RefusesATetItCannotFixNamingIt) {
  // Flat in z: the grid has a single z level, so no move can give the tet a volume.
  TetMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0}};
  m.tets = {{0, 1, 2, 3}};
  try {
    quantizePositions(m, 16);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tet 0 (vertices 0 1 2 3)"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("--bits"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tetspray
