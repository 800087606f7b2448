// Version 4's split predictions (decoder/model_split.h): the star interpolation reproduces a
// linear field at any point of a vertex's star (and, extrapolating, just outside it), on 16- and
// 24-bit grids, and picks the tet the point lies in; the boundary-frame position code round-trips
// through the range coder for open and closed walks at boundary and interior vertices.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "decoder/model_split.h"
#include "decoder/symbol_coder.h"
#include "encoder/encoding_coder.h"

namespace tetspray {
namespace {

// Vertex 0 at c, with the six vertices c ± h e_k around it and the eight tets of the octahedron
// between them (positively oriented); `half` keeps only the four tets with z >= c_z, so that
// vertex 0 is on the boundary (its link has a border).
struct Star {
  RefineMesh mesh;
  std::vector<GridPoint> q;
  Link link;
  Star(uint32_t c, uint32_t h, bool half) {
    q = {{c, c, c},     {c + h, c, c}, {c - h, c, c}, {c, c + h, c},
         {c, c - h, c}, {c, c, c + h}, {c, c, c - h}};
    const uint32_t xs[2] = {1, 2}, ys[2] = {3, 4}, zs[2] = {5, 6};
    for (uint32_t x : xs)
      for (uint32_t y : ys)
        for (uint32_t z : zs) {
          if (half && z == 6) continue;
          Tet t{0, x, y, z};
          // Positive orientation: an odd number of negative axes flips the corner order.
          if ((x == 2) ^ (y == 4) ^ (z == 6)) std::swap(t[1], t[2]);
          mesh.tets.push_back(t);
        }
    EXPECT_TRUE(mesh.rebuildIncidence(7));
    EXPECT_TRUE(buildLink(mesh, 0, link));
    link.side.assign(link.tris.size(), 0);
  }
};

// A linear field with values in [0, 2^16) on a grid of `bits`, exact on multiples of 2^(bits - 12).
int64_t linearField(const GridPoint& p, unsigned bits = 16) {
  const unsigned s = bits - 12;
  return 1000 + 3 * int64_t(p[0] >> s) + 2 * int64_t(p[1] >> s) - int64_t(p[2] >> s);
}

TEST(StarInterpolation, ReproducesALinearFieldInsideTheStar) {
  for (unsigned bits : {16u, 24u}) {
    const uint32_t c = 1u << (bits - 1), h = 1u << (bits - 3);
    Star s(c, h, false);
    std::vector<uint16_t> f;
    for (const GridPoint& p : s.q) f.push_back(uint16_t(linearField(p, bits)));
    std::mt19937 rng(3);
    const unsigned step = bits - 12;
    for (int i = 0; i < 500; ++i) {
      // A point of the octahedron |dx| + |dy| + |dz| <= h, on multiples of 2^step (where the
      // field is exactly linear).
      int64_t d[3];
      do {
        for (int64_t& x : d)
          x = (int64_t(rng() % (2 * (h >> step) + 1)) - (h >> step)) * (int64_t(1) << step);
      } while (std::abs(d[0]) + std::abs(d[1]) + std::abs(d[2]) > int64_t(h));
      const GridPoint p{uint32_t(c + d[0]), uint32_t(c + d[1]), uint32_t(c + d[2])};
      StarWeights w;
      ASSERT_TRUE(starWeights(s.link, s.q, 0, p, bits, w));
      EXPECT_GT(w.sum, 0);
      for (int k = 0; k < 4; ++k) EXPECT_GE(w.weight[k], 0) << "the tet that holds p";
      const int64_t got = interpolate(&w, -1, f, 1, 0, 65535);
      EXPECT_EQ(got, linearField(p, bits)) << bits << " bits, point " << i;
    }
  }
}

TEST(StarInterpolation, ExtrapolatesOutsideAndClamps) {
  const uint32_t c = 1u << 15, h = 1u << 12;
  Star s(c, h, true);  // the half star: points below z = c are outside it
  std::vector<uint16_t> f;
  for (const GridPoint& p : s.q) f.push_back(uint16_t(linearField(p)));
  const GridPoint below{c + 256, c, c - 512};
  StarWeights w;
  ASSERT_TRUE(starWeights(s.link, s.q, 0, below, 16, w));
  EXPECT_LT(std::min(std::min(w.weight[0], w.weight[1]), std::min(w.weight[2], w.weight[3])), 0);
  EXPECT_EQ(interpolate(&w, -1, f, 1, 0, 65535), linearField(below));
  // Far values are clamped to [0, max]; without weights the mean is the prediction.
  EXPECT_EQ(interpolate(&w, -1, f, 1, 0, 1000), 1000);
  EXPECT_EQ(interpolate(nullptr, 123, f, 1, 0, 65535), 123);
}

// Encodes positions with codeSplitPosition (version 4 frame; `fine`: version 5's magnitude
// classes) and decodes them again with fresh models.
void roundTrip(const Star& s, bool open, bool fine, const std::vector<GridPoint>& truths) {
  const uint32_t gridMax[3] = {65535, 65535, 65535};
  ValueModel m;
  SplitPositionModel sm;
  EncodingCoder enc;
  for (const GridPoint& t : truths) {
    GridPoint out;
    ASSERT_TRUE(codeSplitPosition(enc, m, sm, s.q, 0, s.link, true, fine, open, t, gridMax, out));
    EXPECT_EQ(out, t);
  }
  const std::vector<uint8_t> bytes = enc.finish();
  ValueModel dm;
  SplitPositionModel dsm;
  DecodingCoder dec(bytes.data(), bytes.size());
  for (const GridPoint& t : truths) {
    GridPoint out;
    ASSERT_TRUE(codeSplitPosition(dec, dm, dsm, s.q, 0, s.link, true, fine, open, GridPoint{},
                                  gridMax, out));
    EXPECT_EQ(out, t);
  }
  EXPECT_TRUE(dec.ok());
}

TEST(BoundaryFrame, PositionsRoundTrip) {
  const uint32_t c = 1u << 15, h = 1u << 12;
  std::mt19937 rng(11);
  std::vector<GridPoint> truths;
  for (int i = 0; i < 300; ++i)
    truths.push_back({uint32_t(c + rng() % 4096 - 2048), uint32_t(c + rng() % 4096 - 2048),
                      uint32_t(c + rng() % 300)});
  const Star inside(c, h, false), boundary(c, h, true);
  EXPECT_FALSE(inside.link.open);
  EXPECT_TRUE(boundary.link.open);
  for (bool fine : {false, true}) {
    roundTrip(inside, false, fine, truths);
    roundTrip(boundary, true, fine, truths);
    roundTrip(boundary, false, fine, truths);
  }
}

// A new vertex in the boundary's plane costs less than one off it: the plane predicts the
// normal's axis (z here) once the running scores favour it.
TEST(BoundaryFrame, ThePlanePredictsTheNormalAxis) {
  const uint32_t c = 1u << 15, h = 1u << 12;
  const Star s(c, h, true);
  std::mt19937 rng(5);
  auto bits = [&](int64_t zSpread) {
    const uint32_t gridMax[3] = {65535, 65535, 65535};
    ValueModel m;
    SplitPositionModel sm;
    EncodingCoder enc;
    for (int i = 0; i < 400; ++i) {
      const GridPoint t{uint32_t(c + rng() % 4096 - 2048), uint32_t(c + rng() % 4096 - 2048),
                        uint32_t(int64_t(c) + int64_t(rng() % (2 * zSpread + 1)) - zSpread)};
      GridPoint out;
      EXPECT_TRUE(
          codeSplitPosition(enc, m, sm, s.q, 0, s.link, true, false, true, t, gridMax, out));
    }
    return enc.finish().size();
  };
  EXPECT_LT(bits(2) + 400, bits(1000));
}

}  // namespace
}  // namespace tetspray
