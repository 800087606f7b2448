// The simplifier's measured level distance (encoder/level_distance.h): zero while the level is the
// input, and after a collapse that dents the boundary at least the removed vertex's distance from
// the new boundary (every input vertex is one of its samples), found at a face of that boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "encoder/collapse_mesh.h"
#include "encoder/io/mesh_io.h"
#include "encoder/level_distance.h"
#include "encoder/quality/point_triangle.h"
#include "encoder/quantize.h"
#include "encoder/simplify.h"
#include "tests/test_util.h"

namespace tetspray {
namespace {

// The live boundary faces of the mesh, each once.
std::vector<Tri> liveBoundary(const CollapseMesh& mesh) {
  std::vector<Tri> out;
  for (uint32_t v = 0; v < mesh.vertexSlots(); ++v) {
    if (!mesh.alive(v) || !mesh.onBoundary(v)) continue;
    for (const Tri& f : mesh.boundaryFaces(v))
      if (v == std::min({f[0], f[1], f[2]})) out.push_back(f);
  }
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
  mesh.collapse(v2, v1);
  const std::vector<Tri> level = liveBoundary(mesh);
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
}

}  // namespace
}  // namespace tetspray
