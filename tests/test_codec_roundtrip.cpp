// Round trips through encodeMesh and the Decoder, in paper and default mode, with and without
// --keep-order: Delaunay meshes of random points, a quality mesh of a non-convex solid, a mesh
// with scalar and vector fields, and the real meshes of the shared data folder.
//
// At the last level the decoded mesh must be the input: the same oriented tets (up to the even
// permutations of a tet's corners) after mapping vertices through the stored permutation, the
// positions within half a quantization step, the fields within half a 16-bit step. At every
// level the mesh must be valid (validate() finds nothing, on the decoded coordinates; every tet
// positive on the integer grid), grow, match the counts analyzeStream() reports, keep a manifold
// boundary of the input's Euler characteristic and the input's number of pieces.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/mesh.h"
#include "encoder/encode.h"
#include "encoder/io/mesh_io.h"
#include "encoder/simplify.h"
#include "encoder/stream_info.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::test;

namespace {

// ---- Inputs -----------------------------------------------------------------------------------

TetMesh delaunay(const TempDir& dir, size_t points, uint64_t seed) {
  const std::string stem = tetgenRandomPoints(dir.file("pts"), points, seed);
  return readMeshOrFail(stem + ".node");
}

// An L-shaped prism, [0,2]x[0,2]x[0,1] without [1,2]x[1,2]x[0,1]: a non-convex solid with a
// re-entrant edge, meshed by tetgen with a quality bound and a volume limit.
TetMesh lShape(const TempDir& dir) {
  const char* poly =
      "12 3 0 0\n"
      "1 0 0 0\n2 2 0 0\n3 2 1 0\n4 1 1 0\n5 1 2 0\n6 0 2 0\n"
      "7 0 0 1\n8 2 0 1\n9 2 1 1\n10 1 1 1\n11 1 2 1\n12 0 2 1\n"
      "8 0\n"
      "1\n6 1 2 3 4 5 6\n"
      "1\n6 7 8 9 10 11 12\n"
      "1\n4 1 2 8 7\n"
      "1\n4 2 3 9 8\n"
      "1\n4 3 4 10 9\n"
      "1\n4 4 5 11 10\n"
      "1\n4 5 6 12 11\n"
      "1\n4 6 1 7 12\n"
      "0\n"
      "0\n";
  writeText(dir.file("lshape.poly"), poly);
  EXPECT_TRUE(runTetgen(dir.file("lshape.poly"), "pq1.3a0.005")) << "tetgen failed on lshape.poly";
  return readMeshOrFail(dir.file("lshape.1.node"));
}

// Fields computed from the positions: a scalar and a 3-vector.
void addFields(TetMesh& m) {
  Field s{"pressure", 1, {}}, v{"velocity", 3, {}};
  for (const Vec3& p : m.positions) {
    s.values.push_back(float(std::sin(3 * p[0]) + p[1] * p[2]));
    v.values.push_back(float(p[1]));
    v.values.push_back(float(-p[0] * 10));
    v.values.push_back(float(0.5 * p[2] * p[2] - 7));
  }
  m.fields.push_back(s);
  m.fields.push_back(v);
}

// ---- Checks -----------------------------------------------------------------------------------

// V - E + F of a triangle surface (its vertices, edges and triangles).
long eulerCharacteristic(const std::vector<Tri>& tris) {
  std::set<uint32_t> verts;
  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (const Tri& t : tris)
    for (int k = 0; k < 3; ++k) {
      verts.insert(t[k]);
      edges.insert({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
    }
  return long(verts.size()) - long(edges.size()) + long(tris.size());
}

// Tets that are not positively oriented on the decoder's integer grid (the exact test).
size_t nonPositiveOnGrid(Decoder& d) {
  const std::vector<std::array<uint32_t, 3>>& q = d.quantizedPositions();
  auto at = [&](uint32_t v) {
    return std::array<int32_t, 3>{int32_t(q[v][0]), int32_t(q[v][1]), int32_t(q[v][2])};
  };
  size_t bad = 0;
  for (const Tet& t : d.tets()) bad += orientExact(at(t[0]), at(t[1]), at(t[2]), at(t[3])) <= 0;
  return bad;
}

std::string label(const EncodeOptions& o) {
  return std::string(o.paper ? "paper" : "default") + (o.keepOrder ? "+keep-order" : "") + " " +
         std::to_string(o.coordBits) + " bits";
}

// Every level: valid, positive on the grid, growing, with analyzeStream()'s counts, a manifold
// boundary of the input's Euler characteristic where the input has one (simplification keeps the
// boundary's topology), and the input's number of connected components.
void checkEveryLevel(const std::string& stream, const TetMesh& input, const StreamFigures& fig,
                     const std::string& what) {
  SCOPED_TRACE(what);
  const bool manifoldBoundary = nonManifoldBoundaryEdges(boundaryTriangles(input)) == 0;
  const long boundaryChi = eulerCharacteristic(boundaryTriangles(input));
  const size_t components = connectedComponents(input);
  const Framing framing = parseFraming(stream);
  ASSERT_EQ(fig.lodVertices.size(), fig.lods + 1u);
  ASSERT_EQ(fig.lodTets.size(), fig.lods + 1u);

  Decoder d;
  DecodeStatus st = d.append(bytesOf(stream), framing.headerBytes);
  ASSERT_EQ(st, DecodeStatus::NeedMoreData) << d.errorMessage();
  uint32_t prevV = 0, prevT = 0;
  for (const ChunkInfo& c : framing.chunks) {
    const uint32_t before = d.levelCount();
    st = d.append(bytesOf(stream) + c.offset, c.end() - c.offset);
    ASSERT_NE(st, DecodeStatus::Error) << d.errorMessage();
    if (d.levelCount() == before) continue;
    ASSERT_EQ(d.levelCount(), before + 1) << "one chunk decoded more than one level";
    const uint32_t level = before;
    SCOPED_TRACE("level " + std::to_string(level));
    const TetMesh m = d.toMesh();
    // Every tet positive, none repeated, manifold faces: the decoder's promise for every level.
    const ValidationReport r = validate(m, 3);
    ASSERT_TRUE(r.ok()) << firstFinding(r);
    EXPECT_EQ(nonPositiveOnGrid(d), 0u) << "tets flat or inverted on the integer grid";
    EXPECT_GT(d.vertexCount(), prevV);
    EXPECT_GT(d.tetCount(), prevT);
    prevV = d.vertexCount();
    prevT = d.tetCount();
    ASSERT_LT(level, fig.lodVertices.size());
    EXPECT_EQ(d.vertexCount(), fig.lodVertices[level]);
    EXPECT_EQ(d.tetCount(), fig.lodTets[level]);
    const std::vector<Tri>& bt = d.boundaryTriangles();
    EXPECT_EQ(bt, boundaryTriangles(m));
    if (manifoldBoundary) {
      EXPECT_EQ(nonManifoldBoundaryEdges(bt), 0u);
      EXPECT_EQ(eulerCharacteristic(bt), boundaryChi) << "the boundary's topology changed";
    }
    EXPECT_EQ(connectedComponents(m), components);
  }
  EXPECT_EQ(st, DecodeStatus::Complete) << d.errorMessage();
  EXPECT_EQ(d.levelCount(), fig.lods + 1);
}

// The figures agree with the encoder's report and with themselves.
void checkFigures(const std::string& stream, const TetMesh& input, const EncodeOptions& opt,
                  const EncodeReport& rep, const StreamFigures& fig) {
  EXPECT_EQ(fig.mode, opt.paper ? "paper" : "default");
  EXPECT_EQ(fig.vertices, input.vertexCount());
  EXPECT_EQ(fig.tets, input.tetCount());
  EXPECT_EQ(fig.coordBits, opt.coordBits);
  EXPECT_EQ(fig.lods, rep.lods);
  EXPECT_EQ(fig.baseVertices, rep.baseVertices);
  EXPECT_EQ(fig.baseTets, rep.baseTets);
  EXPECT_EQ(fig.collapses, rep.collapses);
  // Each collapse removes one vertex.
  EXPECT_EQ(fig.collapses + fig.baseVertices, input.vertexCount());
  EXPECT_EQ(fig.permutation, opt.keepOrder);
  EXPECT_EQ(fig.totalBytes, stream.size());
  EXPECT_EQ(fig.connectivityBytes + fig.geometryBytes + fig.fieldBytes + fig.cellBytes +
                fig.permutationBytes + fig.framingBytes,
            fig.totalBytes)
      << "the byte budget by kind does not add up to the stream";
  // Per-tet data is coded in default mode only (docs/FORMAT.md §13).
  const bool cells = !opt.paper && (!input.regions.empty() || !input.cellFields.empty());
  EXPECT_EQ(fig.cellBytes > 0, cells);
  EXPECT_EQ(fig.regionSets.size(), cells ? input.regions.size() : 0u);
  EXPECT_EQ(fig.cellFields.size(), cells ? input.cellFields.size() : 0u);
  EXPECT_EQ(fig.permutationBytes > 0, opt.keepOrder);
  EXPECT_EQ(fig.fieldBytes > 0, !input.fields.empty());
  ASSERT_EQ(fig.fields.size(), input.fields.size());
  for (size_t i = 0; i < input.fields.size(); ++i) EXPECT_EQ(fig.fields[i], input.fields[i].name);
}

// The last level against the input. With a permutation (keepOrder) vertex i maps to input vertex
// permutation[i] and everything is compared exactly; without one, the tets are compared as
// oriented quadruples of quantized positions, which is the same test when no two input vertices
// share a quantized position.
void checkFinal(const std::string& stream, const TetMesh& input, const EncodeOptions& opt) {
  SCOPED_TRACE(label(opt));
  Decoder d;
  ASSERT_EQ(appendAll(d, stream), DecodeStatus::Complete) << d.errorMessage();
  EXPECT_EQ(d.error(), DecodeError::None);
  EXPECT_TRUE(d.errorMessage().empty());
  const format::Header& h = d.header();
  ASSERT_EQ(d.vertexCount(), input.vertexCount());
  ASSERT_EQ(d.tetCount(), input.tetCount());
  EXPECT_EQ(h.vertices, input.vertexCount());
  EXPECT_EQ(h.tets, input.tetCount());
  EXPECT_EQ(h.coordBits, opt.coordBits);
  // The grid spans the bounding box, or a margin around it when slivers on the box had to move
  // outwards (encoder/quantize.h).
  double lo[3], hi[3];
  boundingBox(input, lo, hi);
  const Quantization qz = quantizePositions(input, opt.coordBits);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(h.bboxMin[k], qz.lo[k]);
    EXPECT_EQ(h.bboxMax[k], qz.hi[k]);
    // The stream stores the corners as f32 (version 3): floats, outside the box or on it.
    EXPECT_EQ(double(float(h.bboxMin[k])), h.bboxMin[k]);
    EXPECT_EQ(double(float(h.bboxMax[k])), h.bboxMax[k]);
    if (qz.margin == 0) {
      // The box's corners moved outwards to the nearest float: the next float inwards would
      // cut off input positions.
      EXPECT_LE(h.bboxMin[k], lo[k]);
      EXPECT_GE(h.bboxMax[k], hi[k]);
      if (h.bboxMin[k] < lo[k]) {
        EXPECT_GT(double(std::nextafter(float(h.bboxMin[k]), INFINITY)), lo[k]);
      }
      if (h.bboxMax[k] > hi[k]) {
        EXPECT_LT(double(std::nextafter(float(h.bboxMax[k]), -INFINITY)), hi[k]);
      }
    } else {
      EXPECT_LT(h.bboxMin[k], lo[k]);
      EXPECT_GT(h.bboxMax[k], hi[k]);
    }
  }

  const std::vector<std::array<uint32_t, 3>> qin = quantize(input, opt.coordBits);
  const std::vector<std::array<uint32_t, 3>>& qout = d.quantizedPositions();
  const uint32_t qmax = uint32_t((uint64_t(1) << opt.coordBits) - 1);
  for (const auto& p : qout)
    for (uint32_t c : p) ASSERT_LE(c, qmax);

  const std::vector<uint32_t>& perm = d.permutation();
  if (!opt.keepOrder) {
    EXPECT_TRUE(perm.empty());
    std::vector<std::array<uint32_t, 3>> a = qin, b = qout;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << "the quantized positions differ as a multiset";
    using QTet = std::array<std::array<uint32_t, 3>, 4>;
    auto positionTets = [](const std::vector<Tet>& tets,
                           const std::vector<std::array<uint32_t, 3>>& q) {
      std::vector<QTet> out;
      for (const Tet& t : tets)
        out.push_back(canonicalOriented(QTet{q[t[0]], q[t[1]], q[t[2]], q[t[3]]}));
      std::sort(out.begin(), out.end());
      return out;
    };
    EXPECT_TRUE(positionTets(input.tets, qin) == positionTets(d.tets(), qout))
        << "the tets differ as oriented quadruples of positions";
    return;
  }

  ASSERT_EQ(perm.size(), input.vertexCount());
  std::vector<uint8_t> seen(perm.size(), 0);
  for (uint32_t p : perm) {
    ASSERT_LT(p, perm.size());
    ASSERT_FALSE(seen[p]) << "permutation names input vertex " << p << " twice";
    seen[p] = 1;
  }
  const std::vector<Tet> mapped = canonicalTets(mapTets(d.tets(), perm));
  const std::vector<Tet> expected = canonicalTets(input.tets);
  if (mapped != expected) {
    size_t missing = 0;
    std::set<Tet> have(mapped.begin(), mapped.end());
    for (const Tet& t : expected) missing += !have.count(t);
    ADD_FAILURE() << missing << " of " << expected.size()
                  << " input tets are not among the decoded tets with the same orientation";
  }
  // Half a step from the input, or kMaxQuantizationMove steps more for the vertices the encoder
  // moved off their nearest grid point to keep a sliver positive.
  const std::array<double, 3> tol = halfStep(h.bboxMin, h.bboxMax, opt.coordBits);
  const std::vector<std::array<uint32_t, 3>> rounded =
      roundToGrid(input, opt.coordBits, h.bboxMin, h.bboxMax);
  const std::vector<double>& pos = d.positions();
  size_t badPos = 0, badQ = 0;
  for (size_t i = 0; i < perm.size(); ++i) {
    const Vec3& p = input.positions[perm[i]];
    const double slack = qin[perm[i]] == rounded[perm[i]] ? 1 : 1 + 2 * kMaxQuantizationMove;
    for (int k = 0; k < 3; ++k) badPos += std::fabs(pos[3 * i + k] - p[k]) > tol[k] * slack;
    badQ += qout[i] != qin[perm[i]];
  }
  EXPECT_EQ(badPos, 0u) << "positions off by more than half a quantization step";
  EXPECT_EQ(badQ, 0u) << "quantized positions differ from the encoder's grid positions";

  ASSERT_EQ(h.fields.size(), input.fields.size());
  for (size_t f = 0; f < input.fields.size(); ++f) {
    const Field& in = input.fields[f];
    EXPECT_EQ(h.fields[f].name, in.name);
    ASSERT_EQ(h.fields[f].components, in.components);
    const std::vector<float>& out = d.fieldValues(f);
    ASSERT_EQ(out.size(), in.values.size());
    const size_t c = size_t(in.components);
    size_t bad = 0;
    for (size_t k = 0; k < c; ++k) {
      float fmin = INFINITY, fmax = -INFINITY;
      for (size_t v = 0; v < perm.size(); ++v) {
        fmin = std::min(fmin, in.values[v * c + k]);
        fmax = std::max(fmax, in.values[v * c + k]);
      }
      EXPECT_EQ(h.fields[f].min[k], fmin);
      EXPECT_EQ(h.fields[f].max[k], fmax);
      const double range = double(fmax) - fmin;
      const double t =
          range / 65535.0 / 2 + std::max(std::fabs(fmin), std::fabs(fmax)) * 2.4e-7 + 1e-30;
      for (size_t i = 0; i < perm.size(); ++i)
        bad += std::fabs(double(out[i * c + k]) - in.values[size_t(perm[i]) * c + k]) > t;
    }
    EXPECT_EQ(bad, 0u) << "field '" << in.name << "': values off by more than half a 16-bit step";
  }
}

// Encodes `input` with opt (keepOrder on) and checks every level and the last one; then encodes
// it without the permutation and checks that it decodes to the same mesh in the same numbering
// (only the PERMUTATION chunk differs). Returns the figures of the keepOrder stream.
StreamFigures roundTrip(const TetMesh& input, EncodeOptions opt, bool withoutKeepOrder = true) {
  opt.keepOrder = true;
  EncodeReport rep;
  std::string stream;
  try {
    stream = encodeMesh(input, opt, &rep);
  } catch (const std::exception& e) {
    ADD_FAILURE() << label(opt) << ": encodeMesh threw: " << e.what();
    return {};
  }
  StreamFigures fig;
  try {
    fig = analyzeStream(stream);
  } catch (const std::exception& e) {
    ADD_FAILURE() << label(opt) << ": analyzeStream threw: " << e.what();
    return {};
  }
  // Input tets that rounding to the grid makes flat or inverted (a sliver can be thinner than a
  // quantization step): the encoder counts them and moves their vertices to keep them positive.
  std::set<Tet> flat;
  {
    const Quantization qz = quantizePositions(input, opt.coordBits);
    const std::vector<std::array<uint32_t, 3>> q = roundToGrid(input, opt.coordBits, qz.lo, qz.hi);
    auto qi = [&](uint32_t v) {
      return std::array<int32_t, 3>{int32_t(q[v][0]), int32_t(q[v][1]), int32_t(q[v][2])};
    };
    for (Tet t : input.tets)
      if (orientExact(qi(t[0]), qi(t[1]), qi(t[2]), qi(t[3])) <= 0) {
        std::sort(t.begin(), t.end());
        flat.insert(t);
      }
  }
  EXPECT_EQ(rep.degenerateAfterQuantization, flat.size()) << label(opt);
  if (!flat.empty())
    std::cout << label(opt) << ": " << flat.size()
              << " input tets are flat or inverted after quantization\n";
  checkFigures(stream, input, opt, rep, fig);
  checkFinal(stream, input, opt);
  checkEveryLevel(stream, input, fig, label(opt));
  if (!withoutKeepOrder) return fig;

  EncodeOptions plain = opt;
  plain.keepOrder = false;
  std::string stream2;
  try {
    stream2 = encodeMesh(input, plain, &rep);
  } catch (const std::exception& e) {
    ADD_FAILURE() << label(plain) << ": encodeMesh threw: " << e.what();
    return fig;
  }
  checkFinal(stream2, input, plain);
  // Same levels, same numbering: the permutation is the only difference.
  DecodeStatus s1, s2;
  const std::vector<Snapshot> a = levelSnapshots(stream, &s1), b = levelSnapshots(stream2, &s2);
  EXPECT_EQ(s1, DecodeStatus::Complete);
  EXPECT_EQ(s2, DecodeStatus::Complete);
  EXPECT_EQ(a.size(), b.size()) << label(plain)
                                << ": level counts differ with and without keepOrder";
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    EXPECT_TRUE(a[k] == b[k]) << label(plain) << " level " << k << ": "
                              << firstDifference(a[k], b[k]);
  const StreamFigures f2 = analyzeStream(stream2);
  EXPECT_FALSE(f2.permutation);
  EXPECT_EQ(f2.permutationBytes, 0u);
  EXPECT_EQ(fig.totalBytes - fig.permutationBytes - parseFraming(stream).chunks.back().prefix,
            f2.totalBytes);
  return fig;
}

void roundTripBothModes(const TetMesh& input, uint32_t baseVertices = 0) {
  ASSERT_GT(input.tetCount(), 0u);
  ASSERT_TRUE(validate(input).ok()) << "input: " << firstFinding(validate(input));
  for (bool paper : {true, false}) {
    EncodeOptions o;
    o.paper = paper;
    o.baseVertices = baseVertices;
    roundTrip(input, o);
  }
}

}  // namespace

// ---- Synthetic meshes -------------------------------------------------------------------------

TEST(CodecRoundTrip, Delaunay1000) {
  TempDir dir;
  const TetMesh m = delaunay(dir, 1000, 11);
  ASSERT_GT(m.tetCount(), 5000u);
  roundTripBothModes(m);
}

TEST(CodecRoundTrip, QualityMeshWithBoundary) {
  TempDir dir;
  const TetMesh m = lShape(dir);
  ASSERT_GT(m.tetCount(), 600u);  // 3 units of volume at most 0.005 per tet
  EXPECT_EQ(nonManifoldBoundaryEdges(boundaryTriangles(m)), 0u);
  roundTripBothModes(m);
}

TEST(CodecRoundTrip, MeshWithFields) {
  TempDir dir;
  TetMesh m = lShape(dir);
  addFields(m);
  roundTripBothModes(m);
}

// The figures the current coder reaches on the paper's random case below (tetgen, 10,000 points,
// seed 1, base 928 vertices). They are measurements, held within kFigureTolerance so that a
// compression regression of more than 2 % fails. When the coder changes them on purpose (e.g. a
// new coder version), run this test, copy the printed figures here and say why in the commit.
constexpr double kFigureTolerance = 0.02;
constexpr double kPaperRefinementBitsPerTet = 5.15117;
constexpr double kPaperConnectivityBitsPerTet = 8.24486;
constexpr double kDefaultRefinementBitsPerTet = 1.69467;  // stream version 2
constexpr double kDefaultConnectivityBitsPerTet = 2.96071;

void expectWithinTolerance(double measured, double pinned, const char* what) {
  EXPECT_NEAR(measured, pinned, pinned * kFigureTolerance)
      << what << ": measured " << measured << ", pinned " << pinned
      << " (update the pinned figure only for a deliberate coder change)";
}

// The paper's random case (Table 1): 10,000 random points, simplified to 928 vertices. Paper mode
// lands within 15% of the paper's 5.78 refinement bits per tet, default mode (stream version 2:
// context-modelled arithmetic coding, geometry-first walks) far below it; both reach the requested
// base and stay within 2 % of the figures measured above.
TEST(CodecRoundTrip, Delaunay10000Figures) {
  TempDir dir;
  const TetMesh m = delaunay(dir, 10000, 1);
  ASSERT_GT(m.tetCount(), 60000u);
  EncodeOptions o;
  o.baseVertices = 928;
  o.paper = true;
  const StreamFigures paper = roundTrip(m, o, !kSanitized);
  o.paper = false;
  const StreamFigures def = roundTrip(m, o, !kSanitized);
  for (const StreamFigures* f : {&paper, &def})
    std::cout << "10,000 random points, " << f->mode << " mode: " << f->vertices << " vertices, "
              << f->tets << " tets, " << f->lods << " LODs, base " << f->baseVertices
              << " vertices / " << f->baseTets << " tets, " << f->collapses
              << " collapses; bits per collapse: start " << f->startBitsPerCollapse << ", loop "
              << f->loopBitsPerCollapse << ", split-vertex " << f->splitBitsPerCollapse
              << "; refinement bits per tet " << f->refinementBitsPerTet
              << "; connectivity bits per tet " << f->connectivityBitsPerTet << "\n";
  EXPECT_EQ(paper.baseVertices, 928u);
  EXPECT_EQ(def.baseVertices, 928u) << "default mode stopped before the requested base";
  EXPECT_NEAR(paper.refinementBitsPerTet, 5.78, 5.78 * 0.15) << "the paper's figure";
  EXPECT_LT(def.refinementBitsPerTet, paper.refinementBitsPerTet);
  expectWithinTolerance(paper.refinementBitsPerTet, kPaperRefinementBitsPerTet,
                        "paper mode, refinement bits per tet");
  expectWithinTolerance(paper.connectivityBitsPerTet, kPaperConnectivityBitsPerTet,
                        "paper mode, connectivity bits per tet");
  expectWithinTolerance(def.refinementBitsPerTet, kDefaultRefinementBitsPerTet,
                        "default mode, refinement bits per tet");
  expectWithinTolerance(def.connectivityBitsPerTet, kDefaultConnectivityBitsPerTet,
                        "default mode, connectivity bits per tet");
}

// ---- Encode options ---------------------------------------------------------------------------

TEST(CodecOptions, CoordinateBits) {
  TempDir dir;
  const TetMesh m = lShape(dir);
  for (unsigned bits : {8u, 12u, 24u}) {
    EncodeOptions o;
    o.coordBits = bits;
    for (bool paper : {true, false}) {
      o.paper = paper;
      roundTrip(m, o, false);
    }
  }
}

TEST(CodecOptions, CoordinateBitsOutOfRangeThrow) {
  TempDir dir;
  const TetMesh m = lShape(dir);
  for (unsigned bits : {0u, 7u, 25u, 32u}) {
    EncodeOptions o;
    o.coordBits = bits;
    try {
      encodeMesh(m, o);
      ADD_FAILURE() << bits << " bits: expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("8 and 24"), std::string::npos) << e.what();
    }
  }
}

TEST(CodecOptions, BaseVerticesHonoured) {
  TempDir dir;
  const TetMesh m = delaunay(dir, 1000, 5);
  for (bool paper : {true, false})
    for (uint32_t want : {50u, 200u, 400u}) {
      EncodeOptions o;
      o.paper = paper;
      o.baseVertices = want;
      EncodeReport rep;
      const std::string s = encodeMesh(m, o, &rep);
      const StreamFigures f = analyzeStream(s);
      SCOPED_TRACE(std::string(paper ? "paper" : "default") + ", base " + std::to_string(want));
      EXPECT_EQ(f.baseVertices, rep.baseVertices);
      // Each collapse removes one vertex, and neither mode stops while a valid collapse remains.
      EXPECT_EQ(f.baseVertices, want);
      Decoder d;
      EXPECT_EQ(appendAll(d, s), DecodeStatus::Complete) << d.errorMessage();
      EXPECT_EQ(d.vertexCount(), m.vertexCount());
    }
}

// Without --base-vertices default mode goes as far as valid collapses go; where the base asked
// for cannot be reached, simplify() says why. Two lone tets cannot lose a vertex.
TEST(CodecOptions, BaseVerticesUnreachableIsReported) {
  TempDir dir;
  TetMesh m = delaunay(dir, 300, 21);
  {
    QuantizedMesh qm;
    qm.q = quantizePositions(m, 16).q;
    qm.tets = m.tets;
    const SimplifyResult r = simplify(qm, SimplifyOptions{});
    EXPECT_EQ(r.stop, SimplifyStop::ReachedBase);
    EXPECT_LE(r.baseVertices.size(), 32u) << "default mode stopped early";
  }
  TetMesh lone;
  lone.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                    {3, 0, 0}, {4, 0, 0}, {3, 1, 0}, {3, 0, 1}};
  lone.tets = {{0, 1, 2, 3}, {4, 5, 6, 7}};
  ASSERT_TRUE(validate(lone).ok());
  QuantizedMesh qm;
  qm.q = quantizePositions(lone, 16).q;
  qm.tets = lone.tets;
  for (bool paper : {true, false}) {
    SimplifyOptions so;
    so.paper = paper;
    so.baseVertices = 4;
    const SimplifyResult r = simplify(qm, so);
    EXPECT_EQ(r.stop, SimplifyStop::NoValidCollapse);
    EXPECT_EQ(r.baseVertices.size(), 8u);
    EXPECT_TRUE(r.batches.empty());
  }
}

// Default mode orders collapses by the error they bring into each field too: with a field that
// steps from 0 to 1 across the plane x = 0.5, the finest batch merges no vertices across the step
// (each such collapse changes the field by its whole range), while without the field it does.
TEST(CodecOptions, FieldErrorOrdersCollapses) {
  TempDir dir;
  const TetMesh m = delaunay(dir, 2000, 17);
  const Quantization quant = quantizePositions(m, 16);
  QuantizedMesh qm;
  qm.q = quant.q;
  qm.tets = m.tets;
  std::vector<uint16_t> step(m.vertexCount());
  for (size_t v = 0; v < m.vertexCount(); ++v) step[v] = m.positions[v][0] > 0.5 ? 65535 : 0;
  describeShapeAndFields(qm, quant.lo, quant.hi, 16, {step}, {1}, {65535});
  ASSERT_EQ(qm.fields.size(), 1u);
  auto crossings = [&](const SimplifyResult& r) {
    size_t n = 0;
    for (const Collapse& c : r.batches.at(0)) n += step[c.keep] != step[c.removed];
    return n;
  };
  const SimplifyResult aware = simplify(qm, SimplifyOptions{});
  ASSERT_FALSE(aware.batches.empty());
  EXPECT_EQ(crossings(aware), 0u);
  qm.fields.clear();
  const SimplifyResult blind = simplify(qm, SimplifyOptions{});
  ASSERT_FALSE(blind.batches.empty());
  EXPECT_GT(crossings(blind), 0u);
}

// A base at least as large as the mesh leaves nothing to simplify: a stream with the base mesh
// only, which is the input.
TEST(CodecOptions, BaseVerticesAboveInputGivesNoLods) {
  TempDir dir;
  const TetMesh m = delaunay(dir, 200, 3);
  for (bool paper : {true, false}) {
    EncodeOptions o;
    o.paper = paper;
    o.baseVertices = 5000;
    const StreamFigures f = roundTrip(m, o);
    EXPECT_EQ(f.lods, 0u);
    EXPECT_EQ(f.baseVertices, m.vertexCount());
    EXPECT_EQ(f.collapses, 0u);
  }
}

TEST(CodecOptions, BadMeshesRefused) {
  TempDir dir;
  TetMesh m = delaunay(dir, 100, 9);
  TetMesh neg = m;
  std::swap(neg.tets[0][2], neg.tets[0][3]);
  TetMesh dup = m;
  dup.tets.push_back(dup.tets[0]);
  TetMesh empty;
  TetMesh badField = m;
  badField.fields.push_back({"f", 1, std::vector<float>(3, 1.0f)});
  TetMesh nanField = m;
  nanField.fields.push_back({"f", 1, std::vector<float>(m.vertexCount(), 1.0f)});
  nanField.fields.back().values[5] = NAN;
  struct Case {
    const char* name;
    const TetMesh* mesh;
    const char* message;
  } cases[] = {{"negative tet", &neg, "negatively oriented"},
               {"duplicate tet", &dup, "duplicate tet"},
               {"empty", &empty, "no tets"},
               {"field size", &badField, "field size mismatch"},
               {"NaN field", &nanField, "non-finite"}};
  for (const Case& c : cases) {
    try {
      encodeMesh(*c.mesh, EncodeOptions{});
      ADD_FAILURE() << c.name << ": expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << c.name << ": " << e.what();
    }
  }
}

// ---- Real meshes ------------------------------------------------------------------------------

struct RealCase {
  const char* file;
  bool paper;
  bool largest;  // one of the two largest shared meshes (over 20,000 tets)
};

// Every shared mesh in both modes. The two largest take a minute each in paper mode under the
// sanitizers, so the sanitizer build leaves exactly those two cases out, by name, here; their
// default mode still runs there (without the second encode).
std::vector<RealCase> realCases() {
  const RealCase all[] = {{"mfem_beam-tet.mesh", true, false},
                          {"mfem_beam-tet.mesh", false, false},
                          {"sfepy_octahedron.node", true, false},
                          {"sfepy_octahedron.node", false, false},
                          {"vtkdata_CylinderLinear.vtk", true, false},
                          {"vtkdata_CylinderLinear.vtk", false, false},
                          {"sfepy_elbow.mesh", true, false},
                          {"sfepy_elbow.mesh", false, false},
                          {"ipc_monkey8K.msh", true, true},
                          {"ipc_monkey8K.msh", false, true},
                          {"vtkdata_kiefer_dataset.vtu", true, true},
                          {"vtkdata_kiefer_dataset.vtu", false, true}};
  std::vector<RealCase> out;
  for (const RealCase& c : all)
    if (!(kSanitized && c.largest && c.paper)) out.push_back(c);
  return out;
}

class RealMeshRoundTrip : public ::testing::TestWithParam<RealCase> {};

TEST_P(RealMeshRoundTrip, EveryLevel) {
  const std::string dir = sharedDataDir();
  if (dir.empty()) TETSPRAY_SKIP(kNoSharedData);
  const TetMesh m = readMeshOrFail(dir + "/" + GetParam().file);
  ASSERT_GT(m.tetCount(), 0u);
  ASSERT_EQ(connectedComponents(m), 1u);
  const bool large = m.tetCount() > 20000;
  ASSERT_EQ(large, GetParam().largest) << "realCases() names the wrong meshes as the largest";
  EncodeOptions o;
  o.paper = GetParam().paper;
  roundTrip(m, o, !(kSanitized && large));
  // Default mode simplifies deep: the first level arrives within 5 % of the stream (issue 9).
  if (!o.paper && m.tetCount() >= 1000) {
    const std::string s = encodeMesh(m, o);
    const Framing framing = parseFraming(s);
    ASSERT_FALSE(framing.chunks.empty());
    EXPECT_LE(double(framing.chunks[0].end()), 0.05 * double(s.size()))
        << "the base mesh takes more than 5 % of the stream";
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, RealMeshRoundTrip, ::testing::ValuesIn(realCases()),
                         [](const ::testing::TestParamInfo<RealCase>& info) {
                           std::string n = info.param.file;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n + (info.param.paper ? "_paper" : "_default");
                         });

// ---- Edge cases -------------------------------------------------------------------------------

TEST(CodecEdgeCases, SingleTet) {
  TetMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.tets = {{0, 1, 2, 3}};
  m.fields.push_back({"constant", 1, {2.5f, 2.5f, 2.5f, 2.5f}});
  ASSERT_TRUE(validate(m).ok());
  for (bool paper : {true, false}) {
    EncodeOptions o;
    o.paper = paper;
    const StreamFigures f = roundTrip(m, o);
    EXPECT_EQ(f.lods, 0u);
    EXPECT_EQ(f.baseTets, 1u);
  }
}

// Two pieces, one of them a lone tet: every level keeps both.
TEST(CodecEdgeCases, TwoComponents) {
  TempDir dir;
  TetMesh m = delaunay(dir, 300, 21);
  const uint32_t n = uint32_t(m.vertexCount());
  for (const Vec3& p : std::vector<Vec3>{{3, 0, 0}, {4, 0, 0}, {3, 1, 0}, {3, 0, 1}})
    m.positions.push_back(p);
  m.tets.push_back({n, n + 1, n + 2, n + 3});
  ASSERT_TRUE(validate(m).ok()) << firstFinding(validate(m));
  ASSERT_EQ(connectedComponents(m), 2u);
  roundTripBothModes(m);
}

// A field that is the same everywhere has an empty range: it must come back exactly.
TEST(CodecEdgeCases, ConstantAndExtremeFields) {
  TempDir dir;
  TetMesh m = delaunay(dir, 300, 8);
  Field c{"constant", 1, std::vector<float>(m.vertexCount(), -7.25f)};
  Field big{"big", 3, {}};
  for (const Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) big.values.push_back(float((p[k] - 0.5) * 1e30));
  m.fields = {c, big};
  roundTripBothModes(m);
}

// At 8 bits many slivers of a Delaunay mesh round flat: the encoder moves their vertices to keep
// them positive, every level is valid, and everything else must still round-trip.
TEST(CodecEdgeCases, FlatTetsAfterCoarseQuantization) {
  TempDir dir;
  const TetMesh m = delaunay(dir, 1000, 11);
  for (bool paper : {true, false}) {
    EncodeOptions o;
    o.paper = paper;
    o.coordBits = 8;
    roundTrip(m, o, false);
  }
}
