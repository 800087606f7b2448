// The mesh model: validation findings, repairs, and the topology helpers the codec uses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "decoder/mesh.h"

using namespace tetspray;

namespace {

// A unit cube cut into 6 positively oriented tets around the diagonal 0-6 (Kuhn triangulation).
TetMesh cube() {
  TetMesh m;
  for (int i = 0; i < 8; ++i)
    m.positions.push_back({double(i & 1), double((i >> 1) & 1), double(i >> 2)});
  // Vertices: bit 0 = x, bit 1 = y, bit 2 = z. Each tet is a monotone path 0 -> 7.
  const int paths[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7},
                           {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  for (auto& p : paths) {
    Tet t{uint32_t(p[0]), uint32_t(p[1]), uint32_t(p[2]), uint32_t(p[3])};
    if (signedVolume6(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], m.positions[t[3]]) <
        0)
      std::swap(t[2], t[3]);
    m.tets.push_back(t);
  }
  Field f{"x", 1, {}};
  for (auto& p : m.positions) f.values.push_back(float(p[0]));
  m.fields.push_back(f);
  return m;
}

}  // namespace

TEST(Mesh, CubeIsValid) {
  TetMesh m = cube();
  ValidationReport r = validate(m);
  EXPECT_TRUE(r.ok()) << (r.findings.empty() ? "" : r.findings[0].message);
  double vol = 0;
  for (auto& t : m.tets)
    vol +=
        signedVolume6(m.positions[t[0]], m.positions[t[1]], m.positions[t[2]], m.positions[t[3]]) /
        6;
  EXPECT_DOUBLE_EQ(vol, 1.0);
}

TEST(Mesh, OrientationSigns) {
  Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  EXPECT_EQ(orientation(a, b, c, d), 1);
  EXPECT_EQ(orientation(a, c, b, d), -1);
  EXPECT_EQ(orientation(a, b, c, Vec3{0.3, 0.3, 0}), 0);
  // Nearly coplanar but decidable.
  EXPECT_EQ(orientation(a, b, c, Vec3{0.3, 0.3, 1e-200}), 1);
}

TEST(Mesh, ReportsEachProblemWithWhere) {
  TetMesh m = cube();
  m.tets.push_back({0, 1, 3, 9});                 // out of range
  m.tets.push_back({0, 1, 1, 7});                 // repeated
  m.positions.push_back({0.5, 0.5, 0});           // vertex 8, on the bottom face
  m.tets.push_back({0, 1, 8, 2});                 // zero volume (coplanar at z = 0)
  m.tets.push_back(m.tets[0]);                    // duplicate
  std::swap(m.tets.back()[0], m.tets.back()[1]);  // ... and negatively oriented
  m.positions.push_back({NAN, 0, 0});  // vertex 9: non-finite, unreferenced except by the bad tet
  m.positions.push_back({5, 5, 5});    // vertex 10: unreferenced
  m.fields[0].values.push_back(0);     // 9 values for 11 vertices
  ValidationReport r = validate(m);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.count(Problem::IndexOutOfRange), 0u);  // 9 is in range now (11 vertices)
  EXPECT_EQ(r.count(Problem::RepeatedVertex), 1u);
  EXPECT_EQ(r.count(Problem::ZeroVolume), 1u);
  EXPECT_EQ(r.count(Problem::NegativeOrientation), 1u);
  EXPECT_EQ(r.count(Problem::DuplicateTet), 1u);
  EXPECT_EQ(r.count(Problem::NonFiniteCoordinate), 1u);
  EXPECT_EQ(r.count(Problem::UnreferencedVertex), 1u);  // vertex 10
  EXPECT_EQ(r.count(Problem::FieldSizeMismatch), 1u);
  // The duplicate makes each of its faces shared by 3 tets where the face is interior, 2 on the
  // boundary: non-manifold faces are reported.
  EXPECT_GT(r.count(Problem::NonManifoldFace), 0u);
  bool sawRepeated = false;
  for (auto& f : r.findings)
    if (f.problem == Problem::RepeatedVertex) {
      EXPECT_EQ(f.where, 7u);
      EXPECT_EQ(f.message, "tet 7: vertex 1 repeated");
      sawRepeated = true;
    }
  EXPECT_TRUE(sawRepeated);
}

TEST(Mesh, CellDataSizesAreChecked) {
  TetMesh m = cube();
  m.regions = {{"material", std::vector<int32_t>(6, 1)}};
  m.cellFields = {Field{"stress", 3, std::vector<float>(18, 0.5f)}};
  EXPECT_TRUE(validate(m).ok());
  m.regions.push_back({"short", {1, 2}});
  m.cellFields.push_back(Field{"odd", 1, std::vector<float>(7, 0)});
  ValidationReport r = validate(m);
  EXPECT_EQ(r.count(Problem::CellDataSizeMismatch), 2u);
  ASSERT_EQ(r.findings.size(), 2u);
  EXPECT_EQ(r.findings[0].message, "cell field 'odd': 7 values for 6 tets of 1 components");
  EXPECT_EQ(r.findings[0].where, 1u);
  EXPECT_EQ(r.findings[1].message, "region set 'short': 2 labels for 6 tets");
  EXPECT_EQ(r.findings[1].where, 1u);
  EXPECT_STREQ(problemName(Problem::CellDataSizeMismatch), "cell data size mismatch");
  // The earlier kinds keep their places (the counts are indexed by them).
  EXPECT_EQ(static_cast<int>(Problem::FieldSizeMismatch), 8);
  EXPECT_EQ(static_cast<int>(Problem::CellDataSizeMismatch), 9);
}

TEST(Mesh, EqualityIncludesPerTetData) {
  TetMesh a = cube(), b = cube();
  a.regions = {{"material", std::vector<int32_t>(6, 1)}};
  EXPECT_FALSE(a == b);
  b.regions = a.regions;
  EXPECT_TRUE(a == b);
  b.regions[0].labels[5] = 2;
  EXPECT_FALSE(a == b);
  b = a;
  b.cellFields = {Field{"q", 1, std::vector<float>(6, 0)}};
  EXPECT_FALSE(a == b);
  EXPECT_EQ(b.findCellField("q"), 0);
  EXPECT_EQ(b.findRegions("material"), 0);
  EXPECT_EQ(b.findRegions("q"), -1);
}

// The repairs keep tets in place, so per-tet data stay with their tets.
TEST(Mesh, RepairsKeepPerTetDataAligned) {
  TetMesh m = cube();
  m.regions = {{"id", {0, 1, 2, 3, 4, 5}}};
  std::swap(m.tets[3][0], m.tets[3][1]);
  m.positions.push_back({9, 9, 9});
  m.fields[0].values.push_back(9);
  const std::vector<Tet> before = m.tets;
  EXPECT_EQ(fixOrientation(m), 1u);
  EXPECT_EQ(dropUnreferencedVertices(m), 1u);
  ASSERT_EQ(m.tets.size(), before.size());
  for (size_t t = 0; t < before.size(); ++t) {
    Tet a = m.tets[t], b = before[t];
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "tet " << t << " moved";
  }
  EXPECT_EQ(m.regions[0].labels, (std::vector<int32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(validate(m).ok());
}

TEST(Mesh, ReportsIndexOutOfRange) {
  TetMesh m = cube();
  m.tets.push_back({0, 1, 3, 42});
  ValidationReport r = validate(m);
  ASSERT_EQ(r.count(Problem::IndexOutOfRange), 1u);
  EXPECT_EQ(r.findings[0].message, "tet 6: vertex 42 out of range (8 vertices)");
}

TEST(Mesh, NonManifoldFace) {
  TetMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 1, 1}};
  m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}};
  fixOrientation(m);
  ValidationReport r = validate(m);
  EXPECT_EQ(r.count(Problem::NonManifoldFace), 1u);
  uint64_t nm = 0;
  faceAdjacency(m, &nm);
  EXPECT_EQ(nm, 1u);
}

TEST(Mesh, CapsFindingsButCountsAll) {
  TetMesh m = cube();
  for (int i = 0; i < 50; ++i) {
    m.positions.push_back({9, 9, double(i)});
    m.fields[0].values.push_back(9);
  }
  ValidationReport r = validate(m, 5);
  EXPECT_EQ(r.count(Problem::UnreferencedVertex), 50u);
  EXPECT_EQ(r.findings.size(), 5u);
}

TEST(Mesh, FixOrientation) {
  TetMesh m = cube();
  std::swap(m.tets[2][0], m.tets[2][1]);
  std::swap(m.tets[4][2], m.tets[4][3]);
  EXPECT_EQ(fixOrientation(m), 2u);
  EXPECT_TRUE(validate(m).ok());
  EXPECT_EQ(fixOrientation(m), 0u);
}

TEST(Mesh, DropUnreferencedKeepsFieldsConsistent) {
  TetMesh m = cube();
  // Insert two unreferenced vertices at the front and middle by renumbering.
  TetMesh n;
  n.positions.push_back({7, 7, 7});
  for (int i = 0; i < 4; ++i) n.positions.push_back(m.positions[i]);
  n.positions.push_back({8, 8, 8});
  for (int i = 4; i < 8; ++i) n.positions.push_back(m.positions[i]);
  auto shift = [](uint32_t v) { return v < 4 ? v + 1 : v + 2; };
  for (auto t : m.tets) n.tets.push_back({shift(t[0]), shift(t[1]), shift(t[2]), shift(t[3])});
  Field f{"x", 1, {}};
  for (auto& p : n.positions) f.values.push_back(float(p[0]));
  Field g{"v", 3, {}};
  for (auto& p : n.positions)
    g.values.insert(g.values.end(), {float(p[0]), float(p[1]), float(p[2])});
  n.fields = {f, g};
  std::vector<uint32_t> map;
  EXPECT_EQ(dropUnreferencedVertices(n, &map), 2u);
  EXPECT_EQ(map[0], kNone);
  EXPECT_EQ(map[5], kNone);
  EXPECT_EQ(map[6], 4u);
  EXPECT_EQ(n.positions, m.positions);
  EXPECT_EQ(n.tets, m.tets);
  EXPECT_EQ(n.fields[0].values, m.fields[0].values);
  for (size_t v = 0; v < 8; ++v)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(n.fields[1].values[v * 3 + k], float(m.positions[v][k]));
  EXPECT_TRUE(validate(n).ok());
}

TEST(Mesh, BoundaryTrianglesOfCubeAreOutwardAndClosed) {
  TetMesh m = cube();
  std::vector<Tri> b = boundaryTriangles(m);
  ASSERT_EQ(b.size(), 12u);
  // Each outward normal points away from the cube centre, and every boundary edge is used twice,
  // once in each direction.
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (auto& t : b) {
    const Vec3 &p = m.positions[t[0]], &q = m.positions[t[1]], &r = m.positions[t[2]];
    Vec3 centre{0.5, 0.5, 0.5};
    EXPECT_LT(signedVolume6(p, q, r, centre), 0) << "inward triangle";
    for (int i = 0; i < 3; ++i) directed[{t[i], t[(i + 1) % 3]}]++;
  }
  for (auto& [e, n] : directed) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(directed.count({e.second, e.first}), 1u);
  }
}

TEST(Mesh, EdgesIncidenceAdjacency) {
  TetMesh m = cube();
  std::vector<Edge> e = edges(m);
  // 12 cube edges + 6 face diagonals + 1 space diagonal.
  EXPECT_EQ(e.size(), 19u);
  EXPECT_TRUE(std::is_sorted(e.begin(), e.end()));
  for (auto& x : e) EXPECT_LT(x[0], x[1]);
  // Euler for a ball: V - E + F - T = 1.
  std::set<Tri> faces;
  for (auto& t : m.tets)
    for (int f = 0; f < 4; ++f) {
      Tri k = tetFace(t, f);
      std::sort(k.begin(), k.end());
      faces.insert(k);
    }
  EXPECT_EQ(8 - 19 + int(faces.size()) - 6, 1);

  Incidence inc = vertexTets(m);
  ASSERT_EQ(inc.offsets.size(), 9u);
  EXPECT_EQ(inc.offsets[1] - inc.offsets[0], 6u);  // vertex 0 is in every tet
  EXPECT_EQ(inc.offsets[8] - inc.offsets[7], 6u);
  EXPECT_EQ(inc.offsets[2] - inc.offsets[1], 2u);  // vertex 1 in two tets
  EXPECT_EQ(inc.offsets.back(), 24u);

  uint64_t nm = 99;
  auto adj = faceAdjacency(m, &nm);
  EXPECT_EQ(nm, 0u);
  int interior = 0, boundary = 0;
  for (size_t t = 0; t < adj.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      if (adj[t][f] == kNone) {
        ++boundary;
        continue;
      }
      ++interior;
      // Symmetric, and the shared face has the same vertices.
      const auto& o = adj[adj[t][f]];
      EXPECT_NE(std::find(o.begin(), o.end(), t), o.end());
      Tri a = tetFace(m.tets[t], f);
      std::sort(a.begin(), a.end());
      // Face f leaves out corner f, and the tet across it does not have that corner either.
      const uint32_t opposite = m.tets[t][f];
      const Tet& across = m.tets[adj[t][f]];
      EXPECT_EQ(std::count(a.begin(), a.end(), opposite), 0) << "tet " << t << " face " << f;
      EXPECT_EQ(std::find(across.begin(), across.end(), opposite), across.end())
          << "tet " << t << " face " << f;
      int shared = 0;
      for (uint32_t v : m.tets[adj[t][f]]) shared += std::count(a.begin(), a.end(), v);
      EXPECT_EQ(shared, 3);
    }
  EXPECT_EQ(boundary, 12);
  EXPECT_EQ(interior, 12);  // 6 interior faces, seen from both sides
}

TEST(Mesh, ConnectedComponents) {
  TetMesh m = cube();
  EXPECT_EQ(connectedComponents(m), 1u);
  size_t base = m.positions.size();
  for (int i = 0; i < 4; ++i)
    m.positions.push_back({10.0 + (i == 1), double(i == 2), double(i == 3)});
  m.tets.push_back({uint32_t(base), uint32_t(base + 1), uint32_t(base + 2), uint32_t(base + 3)});
  // A third piece touching the second only at a vertex still joins it.
  for (int i = 0; i < 3; ++i)
    m.positions.push_back({20.0 + (i == 0), double(i == 1), double(i == 2)});
  m.tets.push_back(
      {uint32_t(base + 3), uint32_t(base + 4), uint32_t(base + 5), uint32_t(base + 6)});
  std::vector<uint32_t> comp;
  EXPECT_EQ(connectedComponents(m, &comp), 2u);
  EXPECT_EQ(comp[0], 0u);
  EXPECT_EQ(comp[6], 1u);
  EXPECT_EQ(comp[7], 1u);
}
