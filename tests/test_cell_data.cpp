// Per-tet data in streams (docs/FORMAT.md §13): region label sets and cell fields survive the
// codec, every level carries the labels of the final tets its tets become, the last level's are
// the input's exactly (cell fields within half a quantization step), regions cost little, and
// hostile cell sections are refused with an error, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/stream_bytes.h"
#include "decoder/tetspray.h"
#include "encoder/encode.h"
#include "encoder/stream_info.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::test;

namespace {

// The box [0, k] x [0, 1] x [0, 1] cut into k unit slabs; slab i is region kLabels[i] (tetgen -A
// writes the region attributes as the .ele attribute the reader takes as `tetgen:region`).
const int kLabels[] = {7, 42, 100000, 3};

TetMesh slabs(const TempDir& dir, int k, const std::string& flags) {
  std::string poly = std::to_string(4 * (k + 1)) + " 3 0 0\n";
  for (int i = 0; i <= k; ++i) {
    const std::string x = std::to_string(i);
    const int n = 4 * i + 1;
    poly += std::to_string(n) + " " + x + " 0 0\n" + std::to_string(n + 1) + " " + x + " 1 0\n" +
            std::to_string(n + 2) + " " + x + " 1 1\n" + std::to_string(n + 3) + " " + x + " 0 1\n";
  }
  poly += std::to_string(k + 1 + 4 * k) + " 0\n";
  auto quad = [&](int a, int b, int c, int d) {
    poly += "1\n4 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + " " +
            std::to_string(d) + "\n";
  };
  for (int i = 0; i <= k; ++i) quad(4 * i + 1, 4 * i + 2, 4 * i + 3, 4 * i + 4);
  for (int i = 0; i < k; ++i) {
    const int a = 4 * i, b = 4 * (i + 1);
    quad(a + 1, b + 1, b + 4, a + 4);  // y = 0
    quad(a + 2, b + 2, b + 3, a + 3);  // y = 1
    quad(a + 1, a + 2, b + 2, b + 1);  // z = 0
    quad(a + 4, a + 3, b + 3, b + 4);  // z = 1
  }
  poly += "0\n" + std::to_string(k) + "\n";
  for (int i = 0; i < k; ++i)
    poly += std::to_string(i + 1) + " " + std::to_string(i) + ".5 0.5 0.5 " +
            std::to_string(kLabels[i]) + "\n";
  writeText(dir.file("slabs.poly"), poly);
  EXPECT_TRUE(runTetgen(dir.file("slabs.poly"), flags)) << "tetgen failed on slabs.poly";
  return readMeshOrFail(dir.file("slabs.1.node"));
}

Vec3 centroid(const TetMesh& m, const Tet& t) {
  Vec3 c{0, 0, 0};
  for (uint32_t v : t)
    for (int k = 0; k < 3; ++k) c[k] += m.positions[v][k] / 4;
  return c;
}

// A scalar and a vector cell field from the tets' centroids.
void addCellFields(TetMesh& m) {
  Field s{"stress", 1, {}}, v{"flux", 3, {}};
  for (const Tet& t : m.tets) {
    const Vec3 c = centroid(m, t);
    s.values.push_back(float(std::sin(2 * c[0]) * 100 + c[1] * c[2]));
    for (int k = 0; k < 3; ++k) v.values.push_back(float(c[(k + 1) % 3] - 0.5 * c[k]));
  }
  m.cellFields = {s, v};
}

Tet sortedTet(Tet t) {
  std::sort(t.begin(), t.end());
  return t;
}

// Checks every level of a --keep-order stream of m: per-tet arrays as long as the level's tets
// and a prefix of the last level's (a tet keeps its data from the level that makes it), and the
// last level's data the input's, tet by tet.
void checkLevels(const TetMesh& m, const std::string& s, unsigned fieldBits) {
  DecodeStatus st;
  std::vector<uint32_t> perm;
  const std::vector<Snapshot> levels = levelSnapshots(s, &st, &perm);
  EXPECT_EQ(st, DecodeStatus::Complete);
  if (levels.empty() || perm.empty()) {
    ADD_FAILURE() << "nothing decoded";
    return;
  }
  const Snapshot& last = levels.back();
  EXPECT_EQ(last.regions.size(), m.regions.size());
  EXPECT_EQ(last.cellFields.size(), m.cellFields.size());
  for (const Snapshot& l : levels) {
    for (size_t r = 0; r < l.regions.size(); ++r) {
      ASSERT_EQ(l.regions[r].size(), l.tets.size()) << "level " << l.levels - 1;
      EXPECT_TRUE(std::equal(l.regions[r].begin(), l.regions[r].end(), last.regions[r].begin()))
          << "level " << l.levels - 1 << " region set " << r;
    }
    for (size_t f = 0; f < l.cellFields.size(); ++f) {
      ASSERT_EQ(l.cellFields[f].size(), l.tets.size() * m.cellFields[f].components);
      EXPECT_TRUE(
          std::equal(l.cellFields[f].begin(), l.cellFields[f].end(), last.cellFields[f].begin()))
          << "level " << l.levels - 1 << " cell field " << f;
    }
  }
  std::map<Tet, uint32_t> input;
  for (uint32_t i = 0; i < m.tets.size(); ++i) input[sortedTet(m.tets[i])] = i;
  for (size_t t = 0; t < last.tets.size(); ++t) {
    const Tet& d = last.tets[t];
    const auto it = input.find(sortedTet({perm[d[0]], perm[d[1]], perm[d[2]], perm[d[3]]}));
    ASSERT_NE(it, input.end()) << "decoded tet " << t << " is no input tet";
    const uint32_t i = it->second;
    for (size_t r = 0; r < m.regions.size(); ++r)
      ASSERT_EQ(last.regions[r][t], m.regions[r].labels[i]) << "tet " << t << " set " << r;
    for (size_t f = 0; f < m.cellFields.size(); ++f) {
      const Field& in = m.cellFields[f];
      const int comps = in.components;
      for (int c = 0; c < comps; ++c) {
        float lo = INFINITY, hi = -INFINITY;
        for (size_t j = c; j < in.values.size(); j += comps)
          lo = std::min(lo, in.values[j]), hi = std::max(hi, in.values[j]);
        const double halfStep = 0.5 * (double(hi) - lo) / ((1u << fieldBits) - 1);
        const double slack = 1e-6 * std::max(std::fabs(lo), std::fabs(hi)) + 1e-12;
        ASSERT_NEAR(last.cellFields[f][t * comps + c], in.values[size_t(i) * comps + c],
                    halfStep + slack)
            << "tet " << t << " cell field " << f;
      }
    }
  }
}

// Encodes with --keep-order and checks every level (checkLevels). Returns the stream.
std::string roundTrip(const TetMesh& m, EncodeOptions opt = {}) {
  opt.keepOrder = true;
  const std::string s = encodeMesh(m, opt);
  checkLevels(m, s, opt.fieldBits);
  return s;
}

// Where a version 3 payload with per-tet data keeps its parts (docs/FORMAT.md §4): the varint
// counts, the varint length of the shared section, the shared section, the cell section (the rest).
struct CellLayout {
  size_t lengthAt = 0, lengthBytes = 0;  // the shared section's length varint
  uint32_t shared = 0;
  size_t cellsAt = 0;
  uint32_t cells = 0;
};

CellLayout cellLayout(const std::string& s, const ChunkInfo& c) {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(s.data());
  size_t pos = c.payloadOffset();
  uint32_t v = 0;
  for (int k = 0; k < 2; ++k)
    if (!readVarint(p, c.end(), pos, v)) throw std::runtime_error("bad varint count");
  CellLayout l;
  l.lengthAt = pos;
  if (!readVarint(p, c.end(), pos, l.shared)) throw std::runtime_error("bad varint length");
  l.lengthBytes = pos - l.lengthAt;
  l.cellsAt = pos + l.shared;
  l.cells = uint32_t(c.end() - l.cellsAt);
  return l;
}

// The stream with bytes [at, at + n) of chunk c replaced by `with`, its lengths made to add up
// again (the chunk's and the header's) and its header check resealed.
std::string splice(const std::string& s, const ChunkInfo& c, size_t at, size_t n,
                   const std::string& with) {
  std::string out = s;
  out.replace(at, n, with);
  putU32At(out, c.offset, uint32_t(c.payload - n + with.size()));
  matchStreamLength(out);
  resealHeader(out);
  return out;
}

std::string varint(uint32_t v) {
  std::string out;
  for (; v >= 0x80; v >>= 7) out.push_back(char(0x80 | (v & 0x7F)));
  out.push_back(char(v));
  return out;
}

}  // namespace

TEST(CellData, TwoRegionsTetgenEveryLevel) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.002");
  ASSERT_EQ(m.regions.size(), 1u);
  ASSERT_GT(m.tetCount(), 1000u);
  std::vector<int32_t> table = m.regions[0].labels;
  std::sort(table.begin(), table.end());
  table.erase(std::unique(table.begin(), table.end()), table.end());
  EXPECT_EQ(table, (std::vector<int32_t>{7, 42}));
  addCellFields(m);
  const std::string s = roundTrip(m);
  Decoder d;
  ASSERT_EQ(appendAll(d, s), DecodeStatus::Complete);
  EXPECT_TRUE(d.header().flags & format::kFlagCellData);
  EXPECT_EQ(d.header().regionSets, std::vector<std::string>{m.regions[0].name});
  const TetMesh out = d.toMesh();
  ASSERT_EQ(out.regions.size(), 1u);
  ASSERT_EQ(out.cellFields.size(), 2u);
  EXPECT_EQ(out.cellFields[1].name, "flux");
  EXPECT_EQ(out.cellFields[1].components, 3);
  EXPECT_TRUE(validate(out).ok());
}

// Issue target: at most 0.2 bits per tet for the labels of a mesh of a few large regions.
TEST(CellData, ThreeMaterialsUnderAFifthOfABitPerTet) {
  TempDir dir;
  const TetMesh m = slabs(dir, 3, "pqAa0.0005");
  ASSERT_GT(m.tetCount(), 5000u);
  const std::string s = roundTrip(m);
  const StreamFigures f = analyzeStream(s);
  ASSERT_EQ(f.regionBits.size(), 1u);
  const double perTet = f.regionBits[0] / f.tets;
  std::printf("[ figures  ] three slabs, %u tets: %.4f region bits per tet, %llu cell bytes\n",
              f.tets, perTet, (unsigned long long)f.cellBytes);
  EXPECT_LE(perTet, 0.2);
  EXPECT_GT(f.cellBytes, 0u);
}

// One label everywhere: the table, and nothing per tet.
TEST(CellData, OneLabelCostsOnlyItsTable) {
  TempDir dir;
  TetMesh m = slabs(dir, 1, "pqAa0.002");
  ASSERT_EQ(m.regions.size(), 1u);
  const std::string s = roundTrip(m);
  const StreamFigures f = analyzeStream(s);
  EXPECT_LT(f.regionBits[0], 48.0);
}

// Labels anywhere in int32, many of them (every tet its own label in one set): the escape of the
// table's steps and the "other" code of a tet.
TEST(CellData, ExtremeAndManyLabels) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.01");
  std::mt19937 rng(5);
  CellLabels extreme{"extreme", {}}, unique{"unique", {}};
  const int32_t values[] = {INT32_MIN, INT32_MAX, 0, -1, INT32_MIN + 1};
  for (size_t t = 0; t < m.tetCount(); ++t) {
    extreme.labels.push_back(values[rng() % 5]);
    unique.labels.push_back(int32_t(t * 3) - 1000);
  }
  m.regions.push_back(extreme);
  m.regions.push_back(unique);
  roundTrip(m);
}

TEST(CellData, FewFieldBitsStayWithinHalfAStep) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.005");
  addCellFields(m);
  EncodeOptions opt;
  opt.fieldBits = 5;
  roundTrip(m, opt);
}

// Streams without per-tet data keep the layout of before (the golden streams check the bytes);
// paper mode has no place for per-tet data and leaves it out.
TEST(CellData, FlagOnlyWithPerTetData) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.01");
  TetMesh bare = m;
  bare.regions.clear();
  Decoder a, b;
  ASSERT_EQ(appendAll(a, encodeMesh(bare, {})), DecodeStatus::Complete);
  EXPECT_FALSE(a.header().flags & format::kFlagCellData);
  EncodeOptions paper;
  paper.paper = true;
  ASSERT_EQ(appendAll(b, encodeMesh(m, paper)), DecodeStatus::Complete);
  EXPECT_FALSE(b.header().flags & format::kFlagCellData);
  EXPECT_TRUE(b.toMesh().regions.empty());
}

TEST(CellData, TooManySetsRefused) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.05");
  for (int i = 0; i < 8; ++i) m.regions.push_back({"r" + std::to_string(i), m.regions[0].labels});
  EXPECT_THROW(encodeMesh(m, {}), std::runtime_error);
}

TEST(CellData, DecodesByteByByte) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.01");
  addCellFields(m);
  const std::string s = encodeMesh(m, {});
  Decoder whole, bytes;
  ASSERT_EQ(appendAll(whole, s), DecodeStatus::Complete);
  DecodeStatus st = DecodeStatus::NeedMoreData;
  for (size_t i = 0; i < s.size(); ++i) st = bytes.append(bytesOf(s) + i, 1);
  EXPECT_EQ(st, DecodeStatus::Complete) << bytes.errorMessage();
  EXPECT_TRUE(snapshot(whole) == snapshot(bytes))
      << firstDifference(snapshot(whole), snapshot(bytes));
}

// Damaged cell sections and counts: an error naming a byte offset, the last good level kept with
// per-tet data of its length, never a crash (the sanitizer build runs this too).
TEST(CellData, HostileCellSections) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.01");
  addCellFields(m);
  const std::string s = encodeMesh(m, {});
  const Framing f = parseFraming(s);
  std::mt19937 rng(9);
  auto check = [&](const std::string& bad) {
    Decoder d;
    const DecodeStatus st = appendAll(d, bad);
    if (st == DecodeStatus::Error) {
      EXPECT_EQ(d.errorMessage().rfind("stream byte ", 0), 0u);
    }
    const Snapshot snap = snapshot(d);
    for (const auto& r : snap.regions) EXPECT_EQ(r.size(), snap.tets.size());
    for (size_t i = 0; i < snap.cellFields.size(); ++i)
      EXPECT_EQ(snap.cellFields[i].size(), snap.tets.size() * m.cellFields[i].components);
    return st;
  };
  // Flipped bytes inside every chunk's cell section.
  for (const ChunkInfo& c : f.chunks) {
    if (c.type == format::kChunkPermutation) continue;
    const CellLayout l = cellLayout(s, c);
    if (l.cells == 0) continue;
    for (int trial = 0; trial < 4; ++trial) {
      std::string bad = s;
      bad[l.cellsAt + rng() % l.cells] ^= char(1 + rng() % 255);
      check(bad);
    }
    // A shared section longer than the payload.
    const std::string longer =
        splice(s, c, l.lengthAt, l.lengthBytes, varint(l.shared + l.cells + 1));
    EXPECT_EQ(check(longer), DecodeStatus::Error);
  }
  // The base's cell section emptied: its label table is cut short.
  const CellLayout base = cellLayout(s, f.chunks[0]);
  ASSERT_GT(base.cells, 0u);
  std::string empty = splice(s, f.chunks[0], base.cellsAt, base.cells, "");
  Decoder d;
  EXPECT_EQ(appendAll(d, empty), DecodeStatus::Error);
  EXPECT_EQ(d.levelCount(), 0u);
  // A header that claims per-tet data of 9 region sets.
  std::string many = s;
  const size_t hdr = getU32(s, 8);
  size_t off = fixedHeaderEnd(s);  // no vertex fields: the cell descriptions start here
  ASSERT_LT(off, hdr);
  many[off] = 9;
  resealHeader(many);
  Decoder h;
  EXPECT_EQ(appendAll(h, many), DecodeStatus::Error);
  EXPECT_EQ(h.error(), DecodeError::BadHeader);
}

TEST(CellData, CApi) {
  TempDir dir;
  TetMesh m = slabs(dir, 2, "pqAa0.01");
  addCellFields(m);
  const std::string s = encodeMesh(m, {});
  tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
  uint32_t count = 99;
  EXPECT_EQ(tetspray_decoder_region_labels(d, 0, &count), nullptr);
  EXPECT_EQ(count, 0u);
  ASSERT_EQ(tetspray_decoder_append(d, bytesOf(s), s.size()), TETSPRAY_COMPLETE);
  ASSERT_EQ(tetspray_decoder_region_set_count(d), 1u);
  EXPECT_STREQ(tetspray_decoder_region_set_name(d, 0), m.regions[0].name.c_str());
  EXPECT_EQ(tetspray_decoder_region_set_name(d, 1), nullptr);
  const int32_t* labels = tetspray_decoder_region_labels(d, 0, &count);
  ASSERT_NE(labels, nullptr);
  EXPECT_EQ(count, tetspray_decoder_tet_count(d));
  EXPECT_EQ(tetspray_decoder_region_labels(d, 1, &count), nullptr);
  EXPECT_EQ(count, 0u);
  ASSERT_EQ(tetspray_decoder_cell_field_count(d), 2u);
  EXPECT_STREQ(tetspray_decoder_cell_field_name(d, 1), "flux");
  EXPECT_EQ(tetspray_decoder_cell_field_components(d, 1), 3u);
  EXPECT_EQ(tetspray_decoder_cell_field_components(d, 2), 0u);
  const float* flux = tetspray_decoder_cell_field_values(d, 1, &count);
  ASSERT_NE(flux, nullptr);
  EXPECT_EQ(count, 3 * tetspray_decoder_tet_count(d));
  EXPECT_EQ(tetspray_decoder_cell_field_values(d, 2, &count), nullptr);
  tetspray_decoder_destroy(d);
  EXPECT_EQ(tetspray_decoder_region_set_count(nullptr), 0u);
  EXPECT_EQ(tetspray_decoder_cell_field_count(nullptr), 0u);
  EXPECT_EQ(tetspray_decoder_region_labels(nullptr, 0, &count), nullptr);
  EXPECT_EQ(tetspray_decoder_cell_field_values(nullptr, 0, &count), nullptr);
  EXPECT_EQ(tetspray_decoder_region_set_name(nullptr, 0), nullptr);
  EXPECT_EQ(tetspray_decoder_cell_field_name(nullptr, 0), nullptr);
}
