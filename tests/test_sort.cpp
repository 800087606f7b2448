// decoder/sort.h against the standard library: sortAscending gives std::sort's order and
// nthElement std::nth_element's element, on random, repetitive, ordered and adversarial inputs,
// through every path (insertion sort, partitions, the heapsort fallback).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "decoder/faces.h"
#include "decoder/sort.h"

namespace tetspray {
namespace {

// Inputs of n elements drawn from [0, range): random, sorted, reversed, organ pipe, all equal.
std::vector<std::vector<uint64_t>> inputs(size_t n, uint64_t range, std::mt19937_64& rng) {
  std::vector<uint64_t> r(n);
  for (auto& x : r) x = rng() % range;
  std::vector<uint64_t> up = r, down = r, pipe(n), same(n, 7);
  std::sort(up.begin(), up.end());
  std::sort(down.rbegin(), down.rend());
  for (size_t i = 0; i < n; ++i) pipe[i] = std::min(i, n - 1 - i);
  return {r, up, down, pipe, same};
}

TEST(Sort, SortsAsStdSortDoes) {
  std::mt19937_64 rng(5);
  for (size_t n : {0, 1, 2, 3, 5, 23, 24, 25, 26, 31, 64, 100, 1000, 5000})
    for (uint64_t range : {uint64_t(2), uint64_t(50), ~uint64_t(0)})
      for (std::vector<uint64_t> v : inputs(n, range, rng)) {
        std::vector<uint64_t> expected = v;
        std::sort(expected.begin(), expected.end());
        sortAscending(v.begin(), v.end());
        EXPECT_EQ(v, expected) << n << " elements below " << range;
      }
}

TEST(Sort, HeapsortFallbackSorts) {
  std::mt19937_64 rng(6);
  for (size_t n : {25, 26, 100, 777})
    for (std::vector<uint64_t> v : inputs(n, 40, rng)) {
      std::vector<uint64_t> expected = v;
      std::sort(expected.begin(), expected.end());
      sort_detail::introSort(v.data(), v.size(), 0, sort_detail::Ascending());  // heapsort at once
      EXPECT_EQ(v, expected) << n;
    }
}

TEST(Sort, SortsFacesAndSmallArrays) {
  std::mt19937_64 rng(7);
  std::vector<FaceRef> faces(300);
  for (auto& f : faces) f = {rng() % 5, uint32_t(rng() % 3), uint32_t(rng() % 1000)};
  std::vector<FaceRef> expected = faces;
  std::sort(expected.begin(), expected.end());
  sortAscending(faces.begin(), faces.end());
  for (size_t i = 0; i < faces.size(); ++i)
    EXPECT_TRUE(!(faces[i] < expected[i]) && !(expected[i] < faces[i])) << i;
  std::array<uint32_t, 4> t{9, 3, 7, 3};
  sortAscending(t.begin(), t.end());
  EXPECT_EQ(t, (std::array<uint32_t, 4>{3, 3, 7, 9}));
}

TEST(Sort, SelectsAsNthElementDoes) {
  std::mt19937_64 rng(8);
  // By key, then by index: a total order, as the walk's candidates have.
  std::vector<uint64_t> keys(6000);
  for (auto& k : keys) k = rng() % 40;
  auto less = [&](uint32_t a, uint32_t b) {
    return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
  };
  for (size_t n : {1, 2, 7, 24, 25, 60, 500, 6000}) {
    std::vector<uint32_t> ids(n);
    for (uint32_t i = 0; i < n; ++i) ids[i] = i;
    std::shuffle(ids.begin(), ids.end(), rng);
    std::vector<uint32_t> sorted = ids;
    std::sort(sorted.begin(), sorted.end(), less);
    for (size_t k = 0; k < 40; ++k) {
      const size_t r = k == 0 ? 0 : k == 1 ? n - 1 : rng() % n;
      std::vector<uint32_t> work = ids;
      EXPECT_EQ(nthElement(work.begin(), work.end(), r, less), sorted[r]) << n << " " << r;
    }
  }
}

}  // namespace
}  // namespace tetspray
