// The simplifier's measured level distance (encoder/level_distance.h): zero while the level is the
// input, and after a collapse that dents the boundary at least the removed vertex's distance from
// the new boundary (every input vertex is one of its samples), found at a face of that boundary;
// and the same of the region interfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "encoder/collapse_mesh.h"
#include "encoder/io/mesh_io.h"
#include "encoder/level_distance.h"
#include "encoder/quality/point_triangle.h"
#include "encoder/quantize.h"
#include "encoder/region_interfaces.h"
#include "encoder/simplify.h"
#include "tests/test_util.h"

namespace tetspray {
namespace {

// A face's corners in ascending order, so that faces compare whatever their orientation.
Tri sorted(Tri f) {
  std::sort(f.begin(), f.end());
  return f;
}

std::vector<Tri> sortedFaces(const std::vector<Tri>& faces) {
  std::vector<Tri> out;
  for (const Tri& f : faces) out.push_back(sorted(f));
  std::sort(out.begin(), out.end());
  return out;
}

TEST(LevelDistance, ZeroOnTheInputAndTheDentAfterACollapse) {
  test::TempDir dir;
  const std::string stem = test::tetgenRandomPoints(dir.file("pts"), 200, 5);
  const TetMesh input = io::readMesh(stem + ".node").mesh;
  const Quantization quant = quantizePositions(input, 16);
  QuantizedMesh m;
  m.q = quant.q;
  m.tets = input.tets;
  CollapseMesh mesh(m);
  std::vector<glm::dvec3> pos(m.q.size());
  for (size_t v = 0; v < pos.size(); ++v) pos[v] = {m.q[v][0], m.q[v][1], m.q[v][2]};
  const InputBoundaryDistance distance(mesh, pos);
  EXPECT_LE(distance.measure().distance, 1e-9 * 65535);

  // A vertex of the convex hull onto one of its boundary neighbours: the hull loses a corner.
  uint32_t v2 = kNone, v1 = kNone;
  for (uint32_t v = 0; v < mesh.vertexSlots() && v2 == kNone; ++v)
    if (mesh.onBoundary(v))
      for (const Tri& f : mesh.boundaryFaces(v)) {
        v2 = v;
        v1 = f[0] != v ? f[0] : f[1];
        break;
      }
  ASSERT_NE(v2, kNone);
  // measureAfter sees the level the collapse will leave before it is made (trimToGrowth() in
  // encoder/simplify.cpp): the same distance and worst face as measuring that level after it.
  const LevelDistance before = distance.measureAfter({{v2, v1}});
  EXPECT_LE(distance.measure().distance, 1e-9 * 65535) << "measureAfter changed the level";
  mesh.collapse(v2, v1);
  const LevelDistance after = distance.measure();
  EXPECT_NEAR(before.distance, after.distance, 1e-9 * after.distance);
  std::vector<Tri> level;
  currentBoundary(mesh, level);
  double dent2 = INFINITY;
  for (const Tri& f : level)
    dent2 =
        std::min(dent2, quality::pointTriangleDistance2(pos[v2], pos[f[0]], pos[f[1]], pos[f[2]]));
  ASSERT_GT(dent2, 0) << "a hull vertex lies off the hull of the others";
  const LevelDistance d = distance.measure();
  EXPECT_GE(d.distance, std::sqrt(dent2) * (1 - 1e-12));
  // No sample is farther than the whole box.
  EXPECT_LE(d.distance, 65535 * std::sqrt(3.0));
  EXPECT_NE(std::find(level.begin(), level.end(), d.worstFace), level.end());
  const std::vector<Tri> faces = sortedFaces(level);
  EXPECT_TRUE(std::binary_search(faces.begin(), faces.end(), sorted(before.worstFace)))
      << "measureAfter's worst face is not a face of the level the collapse left";
}

// The interfaces of a level (issue 12): RegionInterfaces::currentFaces gives, after collapses, the
// faces between tets of different classes among the tets left, each once; the input's interface
// is zero from itself, and a face lifted off it is as far from it as its farthest sample.
TEST(LevelDistance, InterfacesOfALevelAgainstTheInputs) {
  test::TempDir dir;
  const TetMesh input = io::readMesh(test::tetgenTwoRegionBox(dir.path(), 0.01)).mesh;
  const Quantization quant = quantizePositions(input, 16);
  QuantizedMesh m;
  m.q = quant.q;
  m.tets = input.tets;
  const std::vector<uint32_t> cls = regionClasses(input.regions, input.tetCount());
  ASSERT_FALSE(cls.empty());
  CollapseMesh mesh(m);
  const RegionInterfaces interfaces(mesh, cls);
  std::vector<glm::dvec3> pos(m.q.size());
  for (size_t v = 0; v < pos.size(); ++v) pos[v] = {m.q[v][0], m.q[v][1], m.q[v][2]};
  const std::vector<Tri> inputFaces = interfaceFaces(m.tets, cls);
  ASSERT_FALSE(inputFaces.empty());
  const InputSurfaceDistance distance(pos, inputFaces);
  std::vector<Tri> now;
  interfaces.currentFaces(now);
  EXPECT_EQ(sortedFaces(now), sortedFaces(inputFaces));
  EXPECT_LE(distance.measure(now).distance, 1e-9 * 65535);  // rounding of the point distances
  EXPECT_LE(distance.farthestFrom(now), 1e-9 * 65535);

  // Collapse interface vertices along the interface, then compare with the tets left.
  size_t collapsed = 0;
  for (uint32_t v2 = 0; v2 < mesh.vertexSlots() && collapsed < 5; ++v2) {
    if (!mesh.alive(v2) || mesh.onBoundary(v2) || !interfaces.onInterface(v2)) continue;
    for (uint32_t v1 : mesh.neighbours(v2))
      if (mesh.alive(v1) && interfaces.allows(v2, v1)) {
        mesh.collapse(v2, v1);
        ++collapsed;
        break;
      }
  }
  ASSERT_GT(collapsed, 0u);
  std::vector<uint8_t> left(m.tets.size(), 0);
  for (uint32_t v = 0; v < mesh.vertexSlots(); ++v)
    if (mesh.alive(v))
      for (uint32_t t : mesh.star(v)) left[t] = 1;
  std::vector<Tet> tets;
  std::vector<uint32_t> tetCls;
  for (uint32_t t = 0; t < left.size(); ++t)
    if (left[t]) tets.push_back(mesh.tet(t)), tetCls.push_back(cls[t]);
  interfaces.currentFaces(now);
  EXPECT_EQ(sortedFaces(now), sortedFaces(interfaceFaces(tets, tetCls)));
  EXPECT_LT(now.size(), inputFaces.size());
  // The inner facet is flat: faces along it stay on it.
  EXPECT_LE(distance.measure(now).distance, 1e-6);

  // A face with one corner moved off the interface to a vertex of one region.
  uint32_t off = kNone;
  for (uint32_t v = 0; v < mesh.vertexSlots() && off == kNone; ++v)
    if (mesh.alive(v) && !mesh.onBoundary(v) && !interfaces.onInterface(v)) off = v;
  ASSERT_NE(off, kNone);
  Tri lifted = inputFaces[0];
  lifted[0] = off;
  const glm::dvec3 centroid = (pos[lifted[0]] + pos[lifted[1]] + pos[lifted[2]]) / 3.0;
  double nearest2 = INFINITY;
  for (const Tri& f : inputFaces)
    nearest2 = std::min(nearest2,
                        quality::pointTriangleDistance2(centroid, pos[f[0]], pos[f[1]], pos[f[2]]));
  EXPECT_GT(nearest2, 0);
  EXPECT_GE(distance.farthestFrom({lifted}), std::sqrt(nearest2) * (1 - 1e-12));
}

}  // namespace
}  // namespace tetspray
