// The geometry of `tetspray quality` (encoder/quality/): the closest point of a triangle against
// an independent computation, the Hausdorff distance of surfaces whose distance is known exactly
// (a cube and a scaled cube; a cube and a cube with dented faces, whose farthest point is inside
// a triangle's edge, which no vertex or centroid sample finds), and every level of an encoded
// mesh against an all-pairs brute force over dense samples of both surfaces: its boundary, and
// the interface between two regions (issue 12), on a tetgen box of two regions and on a Delaunay
// mesh labelled by a sphere. On the box, every level's interface is also within the boundary's
// error and the last level's at the quantization floor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "encoder/encode.h"
#include "encoder/quality/point_triangle.h"
#include "encoder/quality/rate_distortion.h"
#include "encoder/quality/rd_summary.h"
#include "encoder/quality/rd_table.h"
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

// ---- Region interfaces ----

// The faces between two tets of different labels, found without the tool's code: every face by
// its sorted corners in a map, kept when exactly two tets of different labels share it.
Surface bruteInterface(const TetMesh& m, const std::vector<int32_t>& labels) {
  std::map<std::array<uint32_t, 3>, std::vector<size_t>> faces;
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (int skip = 0; skip < 4; ++skip) {
      std::array<uint32_t, 3> f{};
      for (int k = 0, n = 0; k < 4; ++k)
        if (k != skip) f[n++] = m.tets[t][k];
      std::sort(f.begin(), f.end());
      faces[f].push_back(t);
    }
  Surface s;
  for (const Vec3& p : m.positions) s.points.push_back({p[0], p[1], p[2]});
  for (const auto& [f, tets] : faces)
    if (tets.size() == 2 && labels[tets[0]] != labels[tets[1]])
      s.tris.push_back({f[0], f[1], f[2]});
  return s;
}

// A Delaunay mesh of random points in the unit cube, its tets labelled 1 inside a sphere (by
// their centroids) and 2 outside: a jagged, closed interface.
TetMesh sphereLabelled(const test::TempDir& dir, size_t points = 200, uint64_t seed = 23) {
  TetMesh m =
      test::readMeshOrFail(test::tetgenRandomPoints(dir.file("pts"), points, seed) + ".node");
  CellLabels side{"sphere", {}};
  for (const Tet& t : m.tets) {
    double r2 = 0;
    for (int k = 0; k < 3; ++k) {
      double c = 0;
      for (uint32_t v : t) c += m.positions[v][k] / 4;
      r2 += (c - 0.5) * (c - 0.5);
    }
    side.labels.push_back(r2 < 0.35 * 0.35 ? 1 : 2);
  }
  m.regions = {side};
  return m;
}

// The tool's interface distance at every level against the brute force over dense grids.
void expectInterfacesMatchBruteForce(const TetMesh& input, const std::string& stream,
                                     const RateDistortion& rd) {
  const Surface in = bruteInterface(input, input.regions.at(0).labels);
  ASSERT_GT(in.tris.size(), 20u);
  ASSERT_EQ(rd.regionSets.size(), 1u);
  EXPECT_EQ(rd.inputInterfaceTriangles[0], in.tris.size());
  const int n = test::kSanitized ? 4 : 8;
  for (const LevelQuality& q : rd.levels) {
    SCOPED_TRACE("level " + std::to_string(q.level));
    Decoder d(q.level);
    d.append(test::bytesOf(stream), stream.size());
    const TetMesh mesh = d.toMesh();
    const Surface level = bruteInterface(mesh, mesh.regions.at(0).labels);
    ASSERT_EQ(q.interfaces.size(), 1u);
    const InterfaceQuality& i = q.interfaces[0];
    EXPECT_EQ(i.triangles, level.tris.size());
    ASSERT_TRUE(i.measured);
    const double brute = std::max(bruteOneSided(level, in, n), bruteOneSided(in, level, n));
    const double spacing = std::max(gridSpacing(level, n), gridSpacing(in, n));
    const double tool = i.distance.hausdorff * rd.diagonal / 100;
    EXPECT_GE(tool, brute / 1.001 - 1e-12);
    EXPECT_LE(tool, brute + spacing);
    EXPECT_GE(i.distance.bound * rd.diagonal / 100, brute - 1e-12);
    EXPECT_LE(i.distance.rms, i.distance.hausdorff);
  }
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
  int stoppedEarly = 0;
  for (int i = 0; i < 5000; ++i) {
    const dvec3 p(u(), u(), u());
    double best = INFINITY;
    for (size_t t = 0; t < s.tris.size(); ++t)
      best = std::min(best, bruteDistance(p, s.corner(t, 0), s.corner(t, 1), s.corner(t, 2)));
    const Nearest n = bvh.nearest(p);
    EXPECT_NEAR(std::sqrt(n.distance2), best, 1e-12);
    EXPECT_NEAR(glm::length(n.point - p), best, 1e-12);
    // With a bound below the answer the query is exact; with one above, any triangle within it
    // will do (level_distance.cpp's maxima), and it is one.
    const Nearest below = bvh.nearest(p, 0.9 * n.distance2);
    EXPECT_EQ(below.distance2, n.distance2);
    EXPECT_EQ(below.tri, n.tri);
    const double enough2 = 4 * n.distance2 + 0.01;
    const Nearest above = bvh.nearest(p, enough2);
    EXPECT_LE(above.distance2, enough2);
    EXPECT_NEAR(above.distance2, glm::dot(above.point - p, above.point - p), 1e-12);
    stoppedEarly += above.distance2 > n.distance2;
  }
  EXPECT_GT(stoppedEarly, 0) << "the bound never ended a query";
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
    // The point it names lies on its own surface, that far from the other.
    const TriangleBvh inBvh(in), levelBvh(level);
    const TriangleBvh& own = q.worstOnLevel ? levelBvh : inBvh;
    const TriangleBvh& other = q.worstOnLevel ? inBvh : levelBvh;
    EXPECT_LE(std::sqrt(own.nearest(q.worstPoint).distance2), 1e-9 * rd.diagonal);
    EXPECT_NEAR(std::sqrt(other.nearest(q.worstPoint).distance2), tool, 1e-9 * rd.diagonal);
  }
}

TEST(SurfaceDistance, TwoRegionBoxInterfaceWithinTheBoundarysError) {
  test::TempDir dir;
  const TetMesh input = test::readMeshOrFail(test::tetgenTwoRegionBox(dir.path(), 0.005));
  ASSERT_EQ(input.regions.size(), 1u);
  const std::string stream = encodeMesh(input, EncodeOptions{});
  QualityOptions o;
  o.distance.randomSamples = 2000;
  const RateDistortion rd = rateDistortion(input, stream, o);
  ASSERT_GE(rd.levels.size(), 3u);
  expectInterfacesMatchBruteForce(input, stream, rd);
  // The floor the tool reports is a bound of every vertex's move onto the grid.
  const double error = test::quantizationError(input, 16);
  EXPECT_GE(rd.quantizationFloor * rd.diagonal / 100, error);
  for (const LevelQuality& q : rd.levels) {
    SCOPED_TRACE("level " + std::to_string(q.level) + ": interface " +
                 std::to_string(q.interfaces[0].distance.hausdorff) + " %, boundary " +
                 std::to_string(q.hausdorff) + " % (bound " + std::to_string(q.hausdorffBound) +
                 " %), floor " + std::to_string(rd.quantizationFloor) + " %");
    EXPECT_TRUE(q.interfacesWithinBoundary);
    // The rule itself, so that the test does not follow a change of boundaryAllowance().
    const double tolerance = o.distance.refine.tolerance;
    EXPECT_LE(q.interfaces[0].distance.hausdorff,
              std::min(q.hausdorffBound, q.hausdorff * (1 + tolerance)) + 2 * rd.quantizationFloor);
  }
  // The last level has the input's tets on the grid: its interface is no farther than the
  // largest vertex move, and not exact (x = 1 falls between two grid planes).
  const InterfaceQuality& last = rd.levels.back().interfaces[0];
  EXPECT_LE(last.distance.hausdorff * rd.diagonal / 100, error * (1 + 1e-5));
  EXPECT_GT(last.distance.hausdorff, 0);
}

// The two-region box with its inner facet bent into a ridge: x = 1 at z = 0 and z = 1, x = 1.3
// at z = 0.5 (issue 12). The ridge and the curves where the interface meets the box are creases
// of the interface, feature edges like the box's own; before they were, coarse levels cut the
// ridge (4.5 % of the diagonal) while the boundary was exact. At this tet volume (0.002, the
// README's), measured batches that put the measured interface error into the costs of boundary
// vertices on the interface let them move it 5.1 % where the boundary was 4.2 % (11 levels of 65;
// encoder/simplify.cpp, withinBudget()).
const char* const kRidge = R"(14 3 0 0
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
13 1.3 0 0.5
14 1.3 1 0.5
12 0
1
4 1 4 10 7
1
4 3 6 12 9
1
4 1 2 5 4
1
4 2 3 6 5
1
4 7 8 11 10
1
4 8 9 12 11
1
5 1 2 13 8 7
1
5 2 3 9 8 13
1
5 4 5 14 11 10
1
5 5 6 12 11 14
1
4 2 5 14 13
1
4 13 14 11 8
0
2
1 0.5 0.5 0.5 1 0.002
2 1.7 0.5 0.5 2 0.002
)";

// The default stream of `input` and its rate-distortion figures (2,000 random samples a surface).
RateDistortion encodedAndMeasured(const TetMesh& input) {
  QualityOptions o;
  o.distance.randomSamples = 2000;
  return rateDistortion(input, encodeMesh(input, EncodeOptions{}), o);
}

std::string interfaceTrace(const LevelQuality& q) {
  return "level " + std::to_string(q.level) + ": interface " +
         std::to_string(q.interfaces[0].distance.hausdorff) + " %, boundary " +
         std::to_string(q.hausdorff) + " % (allowed " + std::to_string(q.interfaceAllowance) +
         " %)";
}

TEST(SurfaceDistance, RidgeInterfaceWithinTheBoundarysError) {
  test::TempDir dir;
  const std::string poly = dir.file("roof.poly");
  test::writeText(poly, kRidge);
  ASSERT_TRUE(test::runTetgen(poly, "pq1.3Aa"));
  const TetMesh input = test::readMeshOrFail(dir.file("roof.1.node"));
  ASSERT_EQ(input.regions.size(), 1u);
  const RateDistortion rd = encodedAndMeasured(input);
  ASSERT_GE(rd.levels.size(), 3u);
  for (const LevelQuality& q : rd.levels) {
    SCOPED_TRACE(interfaceTrace(q));
    EXPECT_TRUE(q.interfacesWithinBoundary);
  }
}

TEST(SurfaceDistance, SphereInterfaceMatchesBruteForce) {
  test::TempDir dir;
  const TetMesh input = sphereLabelled(dir);
  const std::string stream = encodeMesh(input, EncodeOptions{});
  QualityOptions o;
  o.distance.randomSamples = 2000;
  const RateDistortion rd = rateDistortion(input, stream, o);
  ASSERT_GE(rd.levels.size(), 3u);
  expectInterfacesMatchBruteForce(input, stream, rd);
  // A coarse level moves this interface by far more than the grid does, so the comparison above
  // is not only of the quantization error.
  EXPECT_GT(rd.levels.front().interfaces[0].distance.hausdorff, 100 * rd.quantizationFloor);
}

// A jagged interface of thousands of points (issue 12). Its coarse levels are where the collapse
// costs go wrong: estimates of quadrics summed over many planes, and fins and spikes that the
// planes do not see. The simplifier measures both surfaces from 1,024 vertices on
// (encoder/simplify.cpp). Without that, this mesh's interface lay up to 1.87 times as far from
// the input's as the boundary's error allows (level 59 of 96: 0.754 % against 0.406 %); with it,
// 1.08 at the coarsest level (25.7 % against 23.8 %) and 1.001 at 9 more of 184, until rejected
// interface collapses stopped blocking the others (withoutRejected()): at most 0.943 (level 7 of
// 182).
TEST(SurfaceDistance, JaggedInterfaceOfThousandsOfPointsNearTheBoundarysError) {
  test::TempDir dir;
  const TetMesh input = sphereLabelled(dir, 3000, 7);
  const RateDistortion rd = encodedAndMeasured(input);
  ASSERT_GE(rd.levels.size(), 20u);
  for (const LevelQuality& q : rd.levels) {
    SCOPED_TRACE(interfaceTrace(q));
    ASSERT_TRUE(q.interfaces[0].measured);
    EXPECT_LE(q.interfaces[0].distance.hausdorff, 1.25 * q.interfaceAllowance);
  }
}

TEST(SurfaceDistance, NoRegionSetsNoInterfaces) {
  test::TempDir dir;
  const TetMesh input =
      test::readMeshOrFail(test::tetgenRandomPoints(dir.file("pts"), 60, 3) + ".node");
  ASSERT_TRUE(input.regions.empty());
  const std::string stream = encodeMesh(input, EncodeOptions{});
  QualityOptions o;
  o.distance.randomSamples = 500;
  const RateDistortion rd = rateDistortion(input, stream, o);
  EXPECT_TRUE(rd.regionSets.empty());
  for (const LevelQuality& q : rd.levels) {
    EXPECT_TRUE(q.interfaces.empty());
    EXPECT_TRUE(q.interfacesWithinBoundary);
  }
  EXPECT_FALSE(summarize(rd).interfaces.any);
}

TEST(SurfaceDistance, WithinTheBoundarysErrorRule) {
  // The boundary's figure within the refinement's tolerance, or its bound if that is closer.
  EXPECT_DOUBLE_EQ(boundaryAllowance(1.0, 5.0, 1e-3, 0), 1.001);
  EXPECT_DOUBLE_EQ(boundaryAllowance(1.0, 1.0005, 1e-3, 0), 1.0005);
  // An exact boundary with a loose bound allows the two floors only.
  EXPECT_DOUBLE_EQ(boundaryAllowance(0, 0.3, 1e-3, 0.1), 0.2);
  InterfaceQuality i;
  i.distance.hausdorff = 1.0;
  EXPECT_TRUE(withinBoundaryError(i, 1.0));
  EXPECT_FALSE(withinBoundaryError(i, 0.99));
  i.measured = false;  // a lost interface, whatever its (NaN) figures
  i.distance.hausdorff = std::nan("");
  EXPECT_FALSE(withinBoundaryError(i, 100));
}

TEST(SurfaceDistance, ThresholdsFirstWithinAndStayingWithin) {
  // Hausdorff per level: 3, 0.8 (a coarse level that is within 1 %), 2, 0.9, 0.4, 0.
  RateDistortion rd;
  const double h[] = {3, 0.8, 2, 0.9, 0.4, 0};
  for (uint32_t i = 0; i < 6; ++i) {
    LevelQuality q;
    q.level = i;
    q.streamPercent = 10.0 * (i + 1);
    q.hausdorff = h[i];
    rd.levels.push_back(q);
  }
  rd.quantizationFloor = 0.001;
  const RdSummary s = summarize(rd);
  // Each level's distance held until the next level's bytes (the last's until 100 %, at the
  // floor), 100 % before the first.
  const double mean = 0.1 * 2 + 0.1 * std::log10(3.0 * 0.8 * 2 * 0.9 * 0.4) + 0.4 * -3;
  EXPECT_NEAR(s.meanLogHausdorff, mean, 1e-12);
  EXPECT_TRUE(s.within1.reached);
  EXPECT_EQ(s.within1.level, 1u);
  EXPECT_DOUBLE_EQ(s.within1.streamPercent, 20);
  EXPECT_TRUE(s.within1.stays);
  EXPECT_EQ(s.within1.stayLevel, 3u);
  EXPECT_DOUBLE_EQ(s.within1.stayStreamPercent, 40);
  EXPECT_EQ(s.within05.level, 4u);
  EXPECT_EQ(s.within05.stayLevel, 4u);
  // A last level outside the distance: reached at a first level, but it does not stay.
  rd.levels.back().hausdorff = 0.95;
  const RdSummary t = summarize(rd);
  EXPECT_TRUE(t.within05.reached);
  EXPECT_FALSE(t.within05.stays);
  EXPECT_TRUE(t.within1.stays);
}

TEST(SurfaceDistance, RisesAndTheLargestAgainstTheBoundBefore) {
  // Hausdorff (upper bound) per level: 4 (4.1), 2 (2.02), 2.01 (2.03: within the bound before),
  // 1 (1.0), 1.5 (1.5: 50 % above), 1.1 (1.1), 1.2 (1.2: 9.1 % above), 0.
  RateDistortion rd;
  const double h[] = {4, 2, 2.01, 1, 1.5, 1.1, 1.2, 0},
               bound[] = {4.1, 2.02, 2.03, 1, 1.5, 1.1, 1.2, 0};
  for (uint32_t i = 0; i < 8; ++i) {
    LevelQuality q;
    q.level = i;
    q.streamPercent = 12.5 * (i + 1);
    q.hausdorff = h[i];
    q.hausdorffBound = bound[i];
    rd.levels.push_back(q);
  }
  const RdSummary s = summarize(rd);
  EXPECT_EQ(s.rises, (std::vector<uint32_t>{4, 6}));
  EXPECT_EQ(s.largestRiseLevel, 4u);
  EXPECT_NEAR(s.largestRisePercent, 50, 1e-9);
  const std::string text = rdSummaryText(s);
  EXPECT_NE(text.find("rises beyond sampling noise at levels 4, 6"), std::string::npos) << text;
  EXPECT_NE(text.find("largest rise: level 4, 50 % above"), std::string::npos) << text;
  // Without a rise, neither a level nor a size.
  for (uint32_t i = 4; i < 7; ++i) rd.levels[i].hausdorff = rd.levels[i].hausdorffBound = 1;
  const RdSummary t = summarize(rd);
  EXPECT_TRUE(t.rises.empty());
  EXPECT_EQ(t.largestRiseLevel, 0u);
  EXPECT_EQ(t.largestRisePercent, 0);
  EXPECT_EQ(rdSummaryText(t).find("largest rise"), std::string::npos);
  // The same distance an ulp above the bound before is no rise; a millionth above it is one.
  rd.levels[5].hausdorff = std::nextafter(1.0, 2.0);
  EXPECT_TRUE(summarize(rd).rises.empty());
  rd.levels[5].hausdorff = 1 + 1e-6;
  EXPECT_EQ(summarize(rd).rises, (std::vector<uint32_t>{5}));
}
