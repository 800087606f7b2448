// The golden streams of format versions 2 to 6: tests/golden/vN_small.spray (default mode),
// vN_small_paper.spray (paper mode) and vN_cells.spray (default mode with per-tet data), checked
// in and never regenerated (tests/golden/README.md says how they were made). Every later decoder
// that reads version N must decode them to exactly the figures and hashes of the .json beside
// each, so a change that breaks existing streams fails here, not in the field. The version 1
// golden stream stays too: this decoder must refuse it with a message that says why, and a copy
// claiming version 7 must be refused as well.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/format.h"
#include "decoder/mesh.h"
#include "encoder/stream_info.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

using namespace tetspray;
using namespace tetspray::test;

namespace {

const std::string kGoldenDir = std::string(TETSPRAY_SOURCE_DIR) + "/tests/golden/";

struct Golden {
  std::string stream;
  Json expect;
};

Golden load(const std::string& stem) {
  Golden g;
  g.stream = readText(kGoldenDir + stem + ".spray");
  g.expect = parseJson(readText(kGoldenDir + stem + ".json"));
  return g;
}

class GoldenStream : public ::testing::TestWithParam<const char*> {
 protected:
  Golden load() const { return ::load(GetParam()); }
};

uint64_t jsonU64(const Json& j, const std::string& key) {
  return uint64_t(j[key].num);
}

std::vector<uint64_t> jsonArray(const Json& j, const std::string& key) {
  std::vector<uint64_t> out;
  for (const Json& x : j[key].items) out.push_back(uint64_t(x.num));
  return out;
}

std::vector<std::string> jsonStrings(const Json& j, const std::string& key) {
  std::vector<std::string> out;
  for (const Json& x : j[key].items) out.push_back(x.str);
  return out;
}

// Per-tet data (docs/FORMAT.md §13), for the golden streams that carry it: names, components,
// the distinct labels and the hash of the last level's labels and cell values. A stream without
// it must not claim any.
void expectRecordedCells(Decoder& d, const Json& e) {
  const format::Header& h = d.header();
  if (!e.has("regions")) {
    EXPECT_FALSE(h.flags & format::kFlagCellData);
    EXPECT_TRUE(h.regionSets.empty() && h.cellFields.empty());
    return;
  }
  EXPECT_TRUE(h.flags & format::kFlagCellData);
  EXPECT_EQ(h.regionSets, jsonStrings(e, "regions"));
  const std::vector<std::string> names = jsonStrings(e, "cell_fields");
  const std::vector<uint64_t> comps = jsonArray(e, "cell_field_components");
  ASSERT_EQ(h.cellFields.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(h.cellFields[i].name, names[i]);
    EXPECT_EQ(h.cellFields[i].components, comps[i]);
  }
  std::vector<int32_t> labels = d.regionLabels(0);
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  std::vector<int32_t> recorded;
  for (const Json& x : e["region_labels"].items) recorded.push_back(int32_t(x.num));
  EXPECT_EQ(labels, recorded);
  const Snapshot snap = snapshot(d);
  EXPECT_EQ(hex64(cellHash(snap.regions, snap.cellFields)), e["final_cells_fnv1a64"].str)
      << "the decoded labels or cell values changed";
  EXPECT_EQ(d.stats().cellBytes, jsonU64(e, "cell_bytes"));
}

}  // namespace

// The version a golden stream's name gives (vN_...).
static uint64_t versionOfName(const std::string& stem) {
  return uint64_t(stem.at(1) - '0');
}

TEST_P(GoldenStream, FileIsSmallAndOfItsVersion) {
  const Golden g = load();
  ASSERT_FALSE(g.stream.empty()) << "missing " << kGoldenDir << GetParam() << ".spray";
  EXPECT_LT(g.stream.size(), 8192u);
  EXPECT_EQ(g.stream.size(), jsonU64(g.expect, "total_bytes"));
  EXPECT_EQ(g.stream.substr(0, 4), "TSPR");
  const uint64_t version = versionOfName(GetParam());
  EXPECT_EQ(uint64_t(uint8_t(g.stream[4]) | (uint8_t(g.stream[5]) << 8)), version);
  EXPECT_EQ(jsonU64(g.expect, "format_version"), version);
}

TEST_P(GoldenStream, DecodesToTheRecordedMesh) {
  const Golden g = load();
  ASSERT_FALSE(g.stream.empty());
  const Json& e = g.expect;

  Decoder d;
  ASSERT_EQ(appendAll(d, g.stream), DecodeStatus::Complete) << d.errorMessage();
  const format::Header& h = d.header();
  EXPECT_EQ(h.version, versionOfName(GetParam()));
  EXPECT_EQ((h.flags & format::kFlagPaperCodes) != 0, e["mode"].str == "paper");
  EXPECT_EQ((h.flags & format::kFlagGeometryFirst) != 0, e["walk_order"].str == "geometry-first");
  EXPECT_EQ((h.flags & format::kFlagPermutation) != 0, e["keep_order"].b);
  EXPECT_EQ(h.coordBits, jsonU64(e, "coordinate_bits"));
  EXPECT_EQ(h.vertices, jsonU64(e, "vertices"));
  EXPECT_EQ(h.tets, jsonU64(e, "tets"));
  EXPECT_EQ(h.lods, jsonU64(e, "lods"));
  EXPECT_EQ(d.levelCount(), h.lods + 1);
  EXPECT_EQ(d.vertexCount(), jsonU64(e, "vertices"));
  EXPECT_EQ(d.tetCount(), jsonU64(e, "tets"));

  const std::vector<std::string> names = jsonStrings(e, "fields");
  const std::vector<uint64_t> comps = jsonArray(e, "field_components");
  ASSERT_EQ(h.fields.size(), names.size());
  ASSERT_EQ(comps.size(), names.size());
  Fnv1a64 fields;
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(h.fields[i].name, names[i]);
    EXPECT_EQ(h.fields[i].components, comps[i]);
    for (float v : d.fieldValues(i)) fields.f32(v);
  }
  EXPECT_EQ(hex64(meshHash(d.tets(), d.quantizedPositions())), e["final_mesh_fnv1a64"].str)
      << "the last level's tets or quantized positions changed";
  EXPECT_EQ(hex64(fields.h), e["field_values_fnv1a64"].str) << "the decoded field values changed";

  const std::vector<uint32_t>& perm = d.permutation();
  EXPECT_EQ(perm.size(), e["keep_order"].b ? d.vertexCount() : 0u);
  Fnv1a64 p;
  for (uint32_t x : perm) p.u32(x);
  EXPECT_EQ(hex64(p.h), e["permutation_fnv1a64"].str) << "the permutation changed";

  const TetMesh m = d.toMesh();
  const ValidationReport r = validate(m);
  EXPECT_TRUE(r.ok()) << firstFinding(r);
  EXPECT_EQ(connectedComponents(m), 1u);
  expectRecordedCells(d, e);
}

TEST_P(GoldenStream, EveryLevelAsRecorded) {
  const Golden g = load();
  ASSERT_FALSE(g.stream.empty());
  DecodeStatus st;
  const std::vector<Snapshot> levels = levelSnapshots(g.stream, &st);
  EXPECT_EQ(st, DecodeStatus::Complete);
  const std::vector<uint64_t> nv = jsonArray(g.expect, "lod_vertices"),
                              nt = jsonArray(g.expect, "lod_tets");
  const std::vector<std::string> hashes = jsonStrings(g.expect, "lod_mesh_fnv1a64");
  ASSERT_EQ(levels.size(), jsonU64(g.expect, "lods") + 1);
  ASSERT_EQ(nv.size(), levels.size());
  ASSERT_EQ(nt.size(), levels.size());
  ASSERT_EQ(hashes.size(), levels.size());
  for (size_t k = 0; k < levels.size(); ++k) {
    EXPECT_EQ(levels[k].q.size(), nv[k]) << "level " << k;
    EXPECT_EQ(levels[k].tets.size(), nt[k]) << "level " << k;
    EXPECT_EQ(hex64(meshHash(levels[k].tets, levels[k].q)), hashes[k]) << "level " << k;
  }
  if (g.expect.has("lod_cells_fnv1a64")) {
    const std::vector<std::string> cells = jsonStrings(g.expect, "lod_cells_fnv1a64");
    ASSERT_EQ(cells.size(), levels.size());
    for (size_t k = 0; k < levels.size(); ++k)
      EXPECT_EQ(hex64(cellHash(levels[k].regions, levels[k].cellFields)), cells[k])
          << "per-tet data of level " << k;
  }
  EXPECT_EQ(levels.front().q.size(), jsonU64(g.expect, "base_vertices"));
  EXPECT_EQ(levels.front().tets.size(), jsonU64(g.expect, "base_tets"));
}

TEST_P(GoldenStream, StreamFigures) {
  const Golden g = load();
  ASSERT_FALSE(g.stream.empty());
  const StreamFigures f = analyzeStream(g.stream);
  const Json& e = g.expect;
  EXPECT_EQ(f.mode, e["mode"].str);
  EXPECT_EQ(f.walkOrder, e["walk_order"].str);
  EXPECT_EQ(f.vertices, jsonU64(e, "vertices"));
  EXPECT_EQ(f.tets, jsonU64(e, "tets"));
  EXPECT_EQ(f.lods, jsonU64(e, "lods"));
  EXPECT_EQ(f.baseVertices, jsonU64(e, "base_vertices"));
  EXPECT_EQ(f.baseTets, jsonU64(e, "base_tets"));
  EXPECT_EQ(f.collapses, jsonU64(e, "collapses"));
  EXPECT_EQ(f.refinementBits, jsonU64(e, "refinement_bits"));
  EXPECT_EQ(f.totalBytes, jsonU64(e, "total_bytes"));
  EXPECT_EQ(std::vector<uint64_t>(f.lodVertices.begin(), f.lodVertices.end()),
            jsonArray(e, "lod_vertices"));
  EXPECT_EQ(std::vector<uint64_t>(f.lodTets.begin(), f.lodTets.end()), jsonArray(e, "lod_tets"));
}

// Pieces of any size give the same result as the whole file.
TEST_P(GoldenStream, DecodesByteByByte) {
  const Golden g = load();
  ASSERT_FALSE(g.stream.empty());
  Decoder whole, bytes;
  ASSERT_EQ(appendAll(whole, g.stream), DecodeStatus::Complete);
  DecodeStatus st = DecodeStatus::NeedMoreData;
  for (size_t i = 0; i < g.stream.size(); ++i) st = bytes.append(bytesOf(g.stream) + i, 1);
  EXPECT_EQ(st, DecodeStatus::Complete) << bytes.errorMessage();
  EXPECT_TRUE(snapshot(whole) == snapshot(bytes));
  EXPECT_EQ(whole.permutation(), bytes.permutation());
}

// A stream of the next version, 7 (here: the golden file with its version field changed), is
// refused with a message naming the version, before anything else is read.
TEST_P(GoldenStream, Version7IsRefused) {
  const Golden g = load();
  ASSERT_FALSE(g.stream.empty());
  std::string next = g.stream;
  putU16At(next, 4, 7);
  Decoder d;
  EXPECT_EQ(appendAll(d, next), DecodeStatus::Error);
  EXPECT_EQ(d.error(), DecodeError::UnsupportedVersion);
  EXPECT_NE(d.errorMessage().find("version 7"), std::string::npos) << d.errorMessage();
  EXPECT_NE(d.errorMessage().find("not supported"), std::string::npos) << d.errorMessage();
  EXPECT_EQ(d.levelCount(), 0u);
  EXPECT_FALSE(d.hasHeader());
  EXPECT_THROW(analyzeStream(next), std::runtime_error);
}

INSTANTIATE_TEST_SUITE_P(Streams, GoldenStream,
                         ::testing::Values("v2_small", "v2_small_paper", "v2_cells", "v3_small",
                                           "v3_small_paper", "v3_cells", "v4_small",
                                           "v4_small_paper", "v4_cells", "v5_small",
                                           "v5_small_paper", "v5_cells", "v6_small",
                                           "v6_small_paper", "v6_cells"));

// The version 1 golden stream is refused as soon as its version arrives, with a message that says
// which version this decoder reads and what to do.
TEST(GoldenV1, IsRefusedWithAClearMessage) {
  const Golden g = load("v1_small");
  ASSERT_FALSE(g.stream.empty());
  EXPECT_EQ(uint8_t(g.stream[4]) | (uint8_t(g.stream[5]) << 8), 1);
  Decoder d;
  EXPECT_EQ(d.append(bytesOf(g.stream), 8), DecodeStatus::Error);
  EXPECT_EQ(d.error(), DecodeError::UnsupportedVersion);
  EXPECT_NE(
      d.errorMessage().find("stream format version 1 is not supported by this decoder (it "
                            "reads versions 2 to 6; encode the mesh again with this tetspray)"),
      std::string::npos)
      << d.errorMessage();
  EXPECT_EQ(d.levelCount(), 0u);
  EXPECT_THROW(analyzeStream(g.stream), std::runtime_error);
}
