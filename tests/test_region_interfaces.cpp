// The simplifier keeps region interfaces like the boundary (encoder/region_interfaces.h): on a
// tetgen mesh of two regions (a box split by an inner facet, each half with its own region
// attribute), every level keeps both regions, and every vertex on a level's interface is a vertex
// of the input's interface (half-edge collapses keep positions, so the interface never leaves the
// inner facet). The same mesh simplified without its regions breaks that, so the test can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "encoder/io/mesh_io.h"
#include "encoder/quantize.h"
#include "encoder/region_interfaces.h"
#include "encoder/simplify.h"
#include "tests/test_util.h"

namespace tetspray {
namespace {

using test::TempDir;

TetMesh twoRegionBox(const TempDir& dir) {
  return io::readMesh(test::tetgenTwoRegionBox(dir.path())).mesh;
}

// The vertices of the faces between tets of different classes.
std::set<uint32_t> interfaceVertices(const std::vector<Tet>& tets,
                                     const std::vector<uint32_t>& cls) {
  std::set<uint32_t> out;
  for (const Tri& f : interfaceFaces(tets, cls)) out.insert(f.begin(), f.end());
  return out;
}

struct Level {
  std::vector<Tet> tets;
  std::vector<uint32_t> cls;
};

// Replays the collapses on the input, batch by batch: each level's tets with their classes.
std::vector<Level> levels(const QuantizedMesh& m, const std::vector<uint32_t>& cls,
                          const SimplifyResult& r) {
  std::vector<Level> out;
  Level now{m.tets, cls};
  for (const std::vector<Collapse>& batch : r.batches) {
    for (const Collapse& c : batch) {
      Level next;
      for (size_t t = 0; t < now.tets.size(); ++t) {
        Tet k = now.tets[t];
        const bool hasKeep = std::count(k.begin(), k.end(), c.keep) > 0;
        const bool hasRemoved = std::count(k.begin(), k.end(), c.removed) > 0;
        if (hasKeep && hasRemoved) continue;
        std::replace(k.begin(), k.end(), c.removed, c.keep);
        next.tets.push_back(k);
        next.cls.push_back(now.cls[t]);
      }
      now = std::move(next);
    }
    out.push_back(now);
  }
  return out;
}

QuantizedMesh quantized(const TetMesh& mesh) {
  const Quantization quant = quantizePositions(mesh, 16);
  QuantizedMesh m;
  m.q = quant.q;
  m.tets = mesh.tets;
  describeShapeAndFields(m, quant.lo, quant.hi, 16, {}, {}, {});
  return m;
}

// How many levels lost a region, and how many moved their interface off the input's.
struct Findings {
  size_t lostRegion = 0, movedInterface = 0;
};

Findings check(const QuantizedMesh& m, const std::vector<uint32_t>& cls, const SimplifyResult& r) {
  const std::set<uint32_t> input = interfaceVertices(m.tets, cls);
  Findings f;
  for (const Level& level : levels(m, cls, r)) {
    if (std::set<uint32_t>(level.cls.begin(), level.cls.end()).size() < 2) ++f.lostRegion;
    const std::set<uint32_t> now = interfaceVertices(level.tets, level.cls);
    if (!std::includes(input.begin(), input.end(), now.begin(), now.end())) ++f.movedInterface;
  }
  return f;
}

TEST(RegionInterfaces, ClassesCombineEveryRegionSet) {
  const std::vector<CellLabels> sets = {{"a", {1, 1, 2, 2}}, {"b", {7, 8, 7, 7}}};
  EXPECT_EQ(regionClasses(sets, 4), (std::vector<uint32_t>{0, 1, 2, 2}));
  EXPECT_TRUE(regionClasses({{"a", {3, 3, 3}}}, 3).empty()) << "one region: no interfaces";
  EXPECT_TRUE(regionClasses({}, 3).empty());
}

TEST(RegionInterfaces, InterfaceFacesAreThoseBetweenClasses) {
  // Two tets sharing face (1, 2, 3).
  const std::vector<Tet> tets = {{0, 1, 2, 3}, {4, 1, 3, 2}};
  EXPECT_EQ(interfaceFaces(tets, {0, 0}).size(), 0u);
  const std::vector<Tri> f = interfaceFaces(tets, {0, 1});
  ASSERT_EQ(f.size(), 1u);
  Tri s = f[0];
  std::sort(s.begin(), s.end());
  EXPECT_EQ(s, (Tri{1, 2, 3}));
}

// What the collapse costs read (encoder/collapse_cost.h): a tet (0, 1, 2, 3) of class 0 between
// two tets of class 1, across its faces (1, 2, 3) and (0, 2, 3), is a fin of the interface that
// the collapse of 1 onto 0 removes; with the tet across (0, 2, 3) of class 0 it is not.
TEST(RegionInterfaces, FinsAndFacesThroughAVertex) {
  QuantizedMesh m;
  m.q = {{0, 0, 0}, {0, 0, 10}, {10, 0, 5}, {0, 10, 5}, {10, 10, 20}, {10, 10, -10}};
  m.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}, {0, 2, 3, 5}};
  const CollapseMesh mesh(m);
  std::vector<Tri> faces;
  std::vector<std::array<uint32_t, 2>> fins;
  {
    const RegionInterfaces interfaces(mesh, {0, 1, 1});
    EXPECT_TRUE(interfaces.onInterface(1));
    EXPECT_FALSE(interfaces.onInterface(4));
    interfaces.facesThrough(1, faces);
    ASSERT_EQ(faces.size(), 1u);
    std::sort(faces[0].begin(), faces[0].end());
    EXPECT_EQ(faces[0], (Tri{1, 2, 3}));
    interfaces.facesThrough(4, faces);
    EXPECT_TRUE(faces.empty());
    interfaces.finsRemoved(1, 0, fins);
    ASSERT_EQ(fins.size(), 1u);
    std::sort(fins[0].begin(), fins[0].end());
    EXPECT_EQ(fins[0], (std::array<uint32_t, 2>{2, 3}));
  }
  {
    const RegionInterfaces interfaces(mesh, {0, 1, 0});
    interfaces.finsRemoved(1, 0, fins);
    EXPECT_TRUE(fins.empty()) << "the face (0, 2, 3) stays inside class 0: the interface moves";
    interfaces.facesThrough(0, faces);
    EXPECT_TRUE(faces.empty()) << "vertex 0's tets are all of class 0";
  }
}

TEST(RegionInterfaces, EveryLevelKeepsBothRegionsAndTheirInterface) {
  TempDir dir;
  const TetMesh mesh = twoRegionBox(dir);
  ASSERT_EQ(mesh.regions.size(), 1u);
  ASSERT_GT(mesh.tetCount(), 1000u);
  const std::vector<uint32_t> cls = regionClasses(mesh.regions, mesh.tetCount());
  ASSERT_EQ(cls.size(), mesh.tetCount());
  const size_t facetVertices = interfaceVertices(mesh.tets, cls).size();
  ASSERT_GT(facetVertices, 20u);

  for (bool paper : {false, true}) {
    SCOPED_TRACE(paper ? "paper mode" : "default mode");
    QuantizedMesh m = quantized(mesh);
    m.tetClass = cls;
    SimplifyOptions o;
    o.paper = paper;
    const SimplifyResult kept = simplify(m, o);
    ASSERT_GE(kept.batches.size(), 3u);
    const Findings f = check(m, cls, kept);
    EXPECT_EQ(f.lostRegion, 0u);
    EXPECT_EQ(f.movedInterface, 0u);

    // Without its regions the simplifier moves the interface (it does not know of it).
    m.tetClass.clear();
    const Findings blind = check(m, cls, simplify(m, o));
    EXPECT_GT(blind.movedInterface, 0u) << "the check cannot fail on this mesh";
  }
}

}  // namespace
}  // namespace tetspray
