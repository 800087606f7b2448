// The geometry of `tetspray quality` (encoder/quality/): the closest point of a triangle against
// an independent computation, the Hausdorff distance of surfaces whose distance is known exactly
// (a cube and a scaled cube; a cube and a cube with dented faces, whose farthest point is inside
// a triangle's edge, which no vertex or centroid sample finds), and every level of an encoded
// mesh against an all-pairs brute force over dense samples of both surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "encoder/encode.h"
#include "encoder/quality/point_triangle.h"
#include "encoder/quality/rate_distortion.h"
#include "encoder/quality/surface.h"
#include "encoder/quality/surface_distance.h"
#include "encoder/quality/triangle_bvh.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::quality;
using glm::dvec3;

namespace {

// ---- An independent point-triangle distance: the plane projection if it falls inside (signed
// areas), else the nearest of the three segments. No Voronoi-region logic shared with the tool.
double segmentDistance(const dvec3& p, const dvec3& a, const dvec3& b) {
  const dvec3 ab = b - a;
  double t = glm::dot(p - a, ab) / glm::dot(ab, ab);
  t = std::min(1.0, std::max(0.0, t));
  return glm::length(p - (a + t * ab));
}

double bruteDistance(const dvec3& p, const dvec3& a, const dvec3& b, const dvec3& c) {
  const dvec3 n = glm::cross(b - a, c - a);
  const double n2 = glm::dot(n, n);
  if (n2 > 0) {
    const dvec3 q = p - n * (glm::dot(p - a, n) / n2);
    const double u = glm::dot(glm::cross(b - q, c - q), n),
                 v = glm::dot(glm::cross(c - q, a - q), n),
                 w = glm::dot(glm::cross(a - q, b - q), n);
    if (u >= 0 && v >= 0 && w >= 0) return glm::length(p - q);
  }
  return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

// Points of a barycentric grid with `n` steps per edge on every triangle.
std::vector<dvec3> gridSamples(const Surface& s, int n) {
  std::vector<dvec3> out;
  for (size_t t = 0; t < s.tris.size(); ++t)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double u = double(i) / n, v = double(j) / n;
        out.push_back((1 - u - v) * s.corner(t, 0) + u * s.corner(t, 1) + v * s.corner(t, 2));
      }
  return out;
}

// Every grid point against every triangle; the largest of the smallest distances.
double bruteOneSided(const Surface& from, const Surface& to, int n) {
  double worst = 0;
  for (const dvec3& p : gridSamples(from, n)) {
    double best = INFINITY;
    for (size_t t = 0; t < to.tris.size(); ++t)
      best = std::min(best, bruteDistance(p, to.corner(t, 0), to.corner(t, 1), to.corner(t, 2)));
    worst = std::max(worst, best);
  }
  return worst;
}

// No point of a triangle is farther than (longest edge) / n from the grid's points.
double gridSpacing(const Surface& s, int n) {
  double longest = 0;
  for (size_t t = 0; t < s.tris.size(); ++t)
    for (int k = 0; k < 3; ++k)
      longest = std::max(longest, glm::length(s.corner(t, k) - s.corner(t, (k + 1) % 3)));
  return longest / n;
}

// ---- Cubes ----

// The 12 outward triangles of the box [lo, hi]^3.
Surface cube(double lo, double hi) {
  Surface s;
  for (int i = 0; i < 8; ++i)
    s.points.push_back({i & 1 ? hi : lo, i & 2 ? hi : lo, i & 4 ? hi : lo});
  s.tris = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return s;
}

// The unit cube with every face split into four triangles around its centre, pushed inwards by h.
Surface dentedCube(double h) {
  Surface s = cube(0, 1);
  const Surface c = s;
  s.tris.clear();
  for (size_t f = 0; f < c.tris.size(); f += 2) {
    // Faces are pairs of triangles (a, b, c), (., ., .) sharing a diagonal: the face's 4 corners.
    const Tri t0 = c.tris[f], t1 = c.tris[f + 1];
    std::vector<uint32_t> quad(t0.begin(), t0.end());
    for (uint32_t v : t1)
      if (std::find(quad.begin(), quad.end(), v) == quad.end()) quad.push_back(v);
    dvec3 centre(0.0);
    for (uint32_t v : quad) centre += c.points[v] / 4.0;
    const dvec3 n = glm::normalize(
        glm::cross(c.corner(f, 1) - c.corner(f, 0), c.corner(f, 2) - c.corner(f, 0)));
    const uint32_t m = uint32_t(s.points.size());
    s.points.push_back(centre - h * n);
    // The quad's boundary in order: a, b, c of t0 with t1's extra corner between its neighbours.
    const uint32_t extra = quad[3];
    const std::vector<uint32_t> ring = {t0[0], t0[1], extra, t0[2]};
    for (int k = 0; k < 4; ++k) s.tris.push_back({ring[k], ring[(k + 1) % 4], m});
  }
  return s;
}

DistanceOptions options(uint64_t samples) {
  DistanceOptions o;
  o.randomSamples = samples;
  return o;
}

}  // namespace

TEST(SurfaceDistance, ClosestPointAgreesWithProjection) {
  std::mt19937_64 rng(5);
  auto u = [&] { return double(rng() >> 11) * 0x1.0p-53 * 2 - 1; };
  for (int i = 0; i < 20000; ++i) {
    const dvec3 a(u(), u(), u()), b(u(), u(), u()), p(3 * u(), 3 * u(), 3 * u());
    // Every tenth triangle is flat (its third corner on the first edge).
    const dvec3 c = i % 10 ? dvec3(u(), u(), u()) : a + 0.3 * (b - a);
    const double tool = std::sqrt(pointTriangleDistance2(p, a, b, c));
    EXPECT_NEAR(tool, bruteDistance(p, a, b, c), 1e-12) << "case " << i;
  }
}

TEST(SurfaceDistance, BvhNearestIsTheAllPairsNearest) {
  const Surface s = dentedCube(0.3);
  const TriangleBvh bvh(s);
  std::mt19937_64 rng(6);
  auto u = [&] { return double(rng() >> 11) * 0x1.0p-53 * 3 - 1; };
  for (int i = 0; i < 5000; ++i) {
    const dvec3 p(u(), u(), u());
    double best = INFINITY;
    for (size_t t = 0; t < s.tris.size(); ++t)
      best = std::min(best, bruteDistance(p, s.corner(t, 0), s.corner(t, 1), s.corner(t, 2)));
    const Nearest n = bvh.nearest(p);
    EXPECT_NEAR(std::sqrt(n.distance2), best, 1e-12);
    EXPECT_NEAR(glm::length(n.point - p), best, 1e-12);
  }
}

TEST(SurfaceDistance, ScaledCube) {
  // [0,1]^3 against [-0.1, 1.1]^3: every point of the inner cube is 0.1 from the outer one (the
  // nearest face plane), the outer cube's corners sqrt(3) * 0.1 from the inner one.
  const Surface inner = cube(0, 1), outer = cube(-0.1, 1.1);
  const TriangleBvh innerBvh(inner), outerBvh(outer);
  const SurfaceDistance d = surfaceDistance(inner, innerBvh, outer, outerBvh, options(20000));
  EXPECT_NEAR(d.ab.hausdorff, 0.1, 1e-12);
  EXPECT_NEAR(d.ba.hausdorff, std::sqrt(3.0) * 0.1, 1e-12);
  EXPECT_NEAR(d.hausdorff(), std::sqrt(3.0) * 0.1, 1e-12);
  EXPECT_NEAR(d.ab.rms, 0.1, 1e-12);  // constant distance
  EXPECT_GE(d.ba.bound, d.ba.hausdorff);
  EXPECT_LE(d.ba.bound, d.ba.hausdorff * 1.001 + 1e-12);
  // The same by brute force over dense grids.
  EXPECT_NEAR(bruteOneSided(outer, inner, 8), std::sqrt(3.0) * 0.1, 1e-12);
}

TEST(SurfaceDistance, DentedCubeMaximumInsideAnEdge) {
  // From the cube to the dented cube, the farthest points are the face centres, on the diagonal
  // edge of each face's two triangles (neither a vertex nor a centroid): the four dent planes
  // meet there at distance 0.5 sin(theta), tan(theta) = h / 0.5. From the dented cube to the cube
  // the farthest points are the dents' apexes, h from their faces.
  const double h = 0.2;
  const double exact = 0.5 * h / std::sqrt(0.25 + h * h);
  const Surface a = cube(0, 1), b = dentedCube(h);
  const TriangleBvh aBvh(a), bBvh(b);
  for (uint64_t samples : {uint64_t(0), uint64_t(1000)}) {
    const OneSidedDistance ab = oneSidedDistance(a, bBvh, options(samples));
    EXPECT_LE(ab.hausdorff, exact + 1e-12) << samples;
    EXPECT_GE(ab.hausdorff, exact / 1.001) << samples;
    EXPECT_GE(ab.bound, exact - 1e-12) << samples;
    EXPECT_LE(ab.bound, exact * 1.001 + 1e-9) << samples;
    EXPECT_GT(ab.splits, 0u) << "found without refinement?";
  }
  // Vertices and centroids alone fall short: the refinement is what finds it.
  double sampledOnly = 0;
  for (size_t t = 0; t < a.tris.size(); ++t)
    sampledOnly = std::max(sampledOnly, std::sqrt(bBvh.nearest(a.centroid(t)).distance2));
  EXPECT_LT(sampledOnly, exact * 0.9);
  const SurfaceDistance d = surfaceDistance(a, aBvh, b, bBvh, options(1000));
  EXPECT_NEAR(d.ba.hausdorff, h, 1e-12);
  EXPECT_NEAR(d.hausdorff(), h, 1e-12);
  // The brute force agrees within its grid's spacing.
  EXPECT_NEAR(bruteOneSided(a, b, 16), exact, gridSpacing(a, 16));
}

TEST(SurfaceDistance, EveryLevelMatchesBruteForce) {
  test::TempDir dir;
  const std::string stem = test::tetgenRandomPoints(dir.file("pts"), 80, 21);
  const TetMesh input = test::readMeshOrFail(stem + ".node");
  ASSERT_GT(input.tetCount(), 0u);
  const std::string stream = encodeMesh(input, EncodeOptions{});
  QualityOptions o;
  o.distance.randomSamples = 2000;  // the Hausdorff distance comes from the refinement
  const RateDistortion rd = rateDistortion(input, stream, o);
  ASSERT_GE(rd.levels.size(), 3u);
  const Surface in = boundarySurface(input);
  const int n = test::kSanitized ? 8 : 16;
  for (const LevelQuality& q : rd.levels) {
    Decoder d(q.level);
    d.append(test::bytesOf(stream), stream.size());
    ASSERT_EQ(d.levelCount(), q.level + 1);
    const Surface level = boundarySurface(d.toMesh());
    const double brute = std::max(bruteOneSided(level, in, n), bruteOneSided(in, level, n));
    const double spacing = std::max(gridSpacing(level, n), gridSpacing(in, n));
    const double tool = q.hausdorff * rd.diagonal / 100;
    SCOPED_TRACE("level " + std::to_string(q.level));
    EXPECT_GE(tool, brute / 1.001 - 1e-12);  // the tool's max is certified within 0.1 %
    EXPECT_LE(tool, brute + spacing);        // and no sample exceeds the true distance
    EXPECT_GE(q.hausdorffBound * rd.diagonal / 100, brute - 1e-12);
  }
}
