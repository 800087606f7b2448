// The flat C API (decoder/tetspray.h) when memory runs out, and on arguments at the edge of its
// contract: append(d, NULL, n > 0), destroy(NULL). This executable replaces the global operator
// new so that a test can make the N-th allocation fail: every N before a full decode's count must
// give TETSPRAY_ERROR with TETSPRAY_E_OUT_OF_MEMORY, and every later call on that decoder must
// stay safe (the sanitizer build also checks that nothing leaks).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "decoder/tetspray.h"
#include "encoder/encode.h"
#include "tests/codec_test_util.h"
#include "tests/test_util.h"

namespace {

// Allocations left before operator new fails; -1: no limit. Counted allocations since reset.
std::atomic<long long> gBudget{-1};
std::atomic<long long> gAllocations{0};

void* allocate(size_t n) {
  long long left = gBudget.load();
  if (left == 0) return nullptr;
  if (left > 0) gBudget.store(left - 1);
  ++gAllocations;
  return std::malloc(n ? n : 1);
}

// Sets a budget for its lifetime; allocations fail once it is used up.
class AllocationBudget {
 public:
  explicit AllocationBudget(long long n) { gBudget.store(n); }
  ~AllocationBudget() { gBudget.store(-1); }
  AllocationBudget(const AllocationBudget&) = delete;
  AllocationBudget& operator=(const AllocationBudget&) = delete;
};

}  // namespace

void* operator new(size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) {
  if (void* p = allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  return allocate(n);
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  return allocate(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, size_t) noexcept {
  std::free(p);
}

using namespace tetspray;
using namespace tetspray::test;

namespace {

// A seeded tetgen mesh of 300 points with a scalar field, encoded in default mode.
const std::string& testStream() {
  static const std::string s = [] {
    TempDir dir;
    TetMesh m = readMeshOrFail(tetgenRandomPoints(dir.file("pts"), 300, 7) + ".node");
    Field f{"height", 1, {}};
    for (const Vec3& p : m.positions) f.values.push_back(float(p[2]));
    m.fields.push_back(f);
    return encodeMesh(m, EncodeOptions{});
  }();
  return s;
}

// Allocations a whole-stream append makes on a fresh decoder.
long long allocationsOfFullDecode(const std::string& s) {
  tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
  gAllocations.store(0);
  const int st = tetspray_decoder_append(d, bytesOf(s), s.size());
  const long long n = gAllocations.load();
  EXPECT_EQ(st, TETSPRAY_COMPLETE) << tetspray_decoder_error_message(d);
  tetspray_decoder_destroy(d);
  return n;
}

// Every call a consumer might make on a decoder that ran out of memory: the state says so, and
// nothing crashes (the values themselves are whatever was decoded before).
void expectOutOfMemoryState(tetspray_decoder* d, const std::string& s) {
  EXPECT_EQ(tetspray_decoder_status(d), TETSPRAY_ERROR);
  EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_E_OUT_OF_MEMORY);
  EXPECT_STREQ(tetspray_decoder_error_message(d), "out of memory");
  // More bytes change nothing: the decoder stays failed.
  EXPECT_EQ(tetspray_decoder_append(d, bytesOf(s), s.size()), TETSPRAY_ERROR);
  EXPECT_EQ(tetspray_decoder_append(d, nullptr, 0), TETSPRAY_ERROR);
  EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_E_OUT_OF_MEMORY);
  EXPECT_LE(tetspray_decoder_lod_count(d), tetspray_decoder_total_lods(d));
  (void)tetspray_decoder_vertex_count(d);
  (void)tetspray_decoder_tet_count(d);
  (void)tetspray_decoder_tets(d);
  (void)tetspray_decoder_final_vertex_count(d);
  (void)tetspray_decoder_final_tet_count(d);
  (void)tetspray_decoder_stream_bytes(d);
  double box[6];
  tetspray_decoder_bounds(d, box);
  (void)tetspray_decoder_field_count(d);
  (void)tetspray_decoder_field_name(d, 0);
  (void)tetspray_decoder_field_components(d, 0);
  uint32_t count = 99;
  (void)tetspray_decoder_permutation(d, &count);
}

// The mesh a decoder shows, as counts and a hash of its tets and positions ("nothing" when empty).
std::string levelShown(tetspray_decoder* d) {
  const uint32_t nv = tetspray_decoder_vertex_count(d), nt = tetspray_decoder_tet_count(d);
  if (nv == 0 && nt == 0) return "nothing";
  Fnv1a64 h;
  const uint32_t* tets = tetspray_decoder_tets(d);
  for (uint64_t i = 0; tets && i < 4ull * nt; ++i) h.u32(tets[i]);
  const double* p = tetspray_decoder_positions_f64(d);
  for (uint64_t i = 0; p && i < 3ull * nv; ++i) h.f32(float(p[i]));
  return std::to_string(nv) + " vertices, " + std::to_string(nt) + " tets, hash " + hex64(h.h);
}

// levelShown() of level `k` decoded with memory to spare.
std::string referenceLevel(const std::string& s, uint32_t k) {
  tetspray_decoder* d = tetspray_decoder_create(k);
  tetspray_decoder_append(d, bytesOf(s), s.size());
  const std::string shown = levelShown(d);
  tetspray_decoder_destroy(d);
  return shown;
}

TEST(CApiOutOfMemory, EveryFailingAllocationOfAnAppendIsReported) {
  const std::string& s = testStream();
  const long long total = allocationsOfFullDecode(s);
  ASSERT_GT(total, 10);
  // Every allocation of the decode fails once; past a few hundred, a spread sample of them.
  const long long stride = std::max(1ll, total / 400);
  size_t failures = 0;
  for (long long budget = 0; budget < total; budget += budget < 64 ? 1 : stride) {
    SCOPED_TRACE("allocation " + std::to_string(budget) + " of " + std::to_string(total));
    tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
    ASSERT_NE(d, nullptr);
    int st;
    {
      AllocationBudget limit(budget);
      st = tetspray_decoder_append(d, bytesOf(s), s.size());
    }
    EXPECT_EQ(st, TETSPRAY_ERROR);
    failures += st == TETSPRAY_ERROR;
    expectOutOfMemoryState(d, s);
    tetspray_decoder_destroy(d);
  }
  EXPECT_GT(failures, 64u);
}

// tetspray.h: "The decoder keeps showing the last complete LOD after an error", and running out of
// memory is an error: the mesh after it must be level lod_count - 1 exactly, whichever allocation
// failed (or nothing, before the base mesh).
TEST(CApiOutOfMemory, KeepsShowingTheLastCompleteLevel) {
  const std::string& s = testStream();
  const long long total = allocationsOfFullDecode(s);
  const long long stride = std::max(1ll, total / 400);
  std::vector<std::string> broken;
  for (long long budget = 0; budget < total; budget += budget < 64 ? 1 : stride) {
    tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
    ASSERT_NE(d, nullptr);
    {
      AllocationBudget limit(budget);
      tetspray_decoder_append(d, bytesOf(s), s.size());
    }
    const std::string shown = levelShown(d);
    const uint32_t levels = tetspray_decoder_lod_count(d);
    tetspray_decoder_destroy(d);
    const std::string expected = levels ? referenceLevel(s, levels - 1) : "nothing";
    if (shown != expected)
      broken.push_back("allocation " + std::to_string(budget) + ": shows " + shown +
                       ", expected level " + std::to_string(int(levels) - 1) + ": " + expected);
  }
  EXPECT_TRUE(broken.empty()) << broken.size() << " failing allocations leave a mesh that is not "
                              << "the last complete level; the first: " << broken[0];
}

// Memory running out in the middle of a stream given in pieces: the levels before stay readable.
TEST(CApiOutOfMemory, FailureBetweenPiecesKeepsEarlierLevels) {
  const std::string& s = testStream();
  const Framing f = parseFraming(s);
  ASSERT_GE(f.chunks.size(), 4u);
  const ChunkInfo& third = f.chunks[2];
  tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
  ASSERT_NE(d, nullptr);
  ASSERT_EQ(tetspray_decoder_append(d, bytesOf(s), third.offset), TETSPRAY_NEED_MORE_DATA);
  const uint32_t levels = tetspray_decoder_lod_count(d);
  const uint32_t nv = tetspray_decoder_vertex_count(d);
  ASSERT_GE(levels, 1u);
  int st;
  {
    AllocationBudget limit(0);
    st = tetspray_decoder_append(d, bytesOf(s) + third.offset, s.size() - third.offset);
  }
  EXPECT_EQ(st, TETSPRAY_ERROR);
  expectOutOfMemoryState(d, s);
  EXPECT_GE(tetspray_decoder_lod_count(d), levels);
  EXPECT_GE(tetspray_decoder_vertex_count(d), nv);
  tetspray_decoder_destroy(d);
}

TEST(CApiOutOfMemory, CreateReturnsNullOrADecoder) {
  for (long long budget = 0; budget < 8; ++budget) {
    tetspray_decoder* d;
    {
      AllocationBudget limit(budget);
      d = tetspray_decoder_create(UINT32_MAX);
    }
    if (budget == 0) {
      EXPECT_EQ(d, nullptr);
    }
    if (d) {
      EXPECT_EQ(tetspray_decoder_status(d), TETSPRAY_NEED_MORE_DATA);
      const std::string& s = testStream();
      EXPECT_EQ(tetspray_decoder_append(d, bytesOf(s), s.size()), TETSPRAY_COMPLETE);
    }
    tetspray_decoder_destroy(d);
  }
}

// data == NULL with size > 0 is outside the contract; the C API treats it as no bytes.
TEST(CApiEdges, AppendNullWithASizeReadsNothing) {
  const std::string& s = testStream();
  tetspray_decoder* d = tetspray_decoder_create(UINT32_MAX);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(tetspray_decoder_append(d, nullptr, 100), TETSPRAY_NEED_MORE_DATA);
  EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_OK);
  EXPECT_EQ(tetspray_decoder_lod_count(d), 0u);
  EXPECT_EQ(tetspray_decoder_total_lods(d), 0u);
  const size_t half = s.size() / 2;
  EXPECT_EQ(tetspray_decoder_append(d, bytesOf(s), half), TETSPRAY_NEED_MORE_DATA);
  const uint32_t levels = tetspray_decoder_lod_count(d);
  EXPECT_EQ(tetspray_decoder_append(d, nullptr, s.size()), TETSPRAY_NEED_MORE_DATA);
  EXPECT_EQ(tetspray_decoder_lod_count(d), levels);
  // Nothing was consumed: the rest of the real bytes completes the stream.
  EXPECT_EQ(tetspray_decoder_append(d, bytesOf(s) + half, s.size() - half), TETSPRAY_COMPLETE)
      << tetspray_decoder_error_message(d);
  EXPECT_EQ(tetspray_decoder_append(d, nullptr, 7), TETSPRAY_COMPLETE);
  EXPECT_EQ(tetspray_decoder_error(d), TETSPRAY_OK);
  tetspray_decoder_destroy(d);
}

// The only C API function whose header promises NULL-decoder safety.
TEST(CApiEdges, DestroyNull) {
  tetspray_decoder_destroy(nullptr);
  SUCCEED();
}

}  // namespace
