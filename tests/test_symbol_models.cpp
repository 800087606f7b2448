// The stream-version-2 symbol models, run in both directions (decoder/symbol_coder.h): integers of
// every class, signed and unsigned, and ranks round-trip through EncodingCoder / DecodingCoder;
// the cost meters agree with the bytes written; an empty section reads nothing and a read from it
// is an error; a cut-short section is reported, never read past; the base mesh's canonical delta
// code round-trips and refuses what it cannot hold.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "decoder/model_base.h"
#include "decoder/model_integers.h"
#include "decoder/symbol_coder.h"
#include "encoder/encoding_coder.h"

namespace tetspray {
namespace {

TEST(SymbolModels, IntegersOfEveryClassRoundTrip) {
  std::mt19937 rng(5);
  std::vector<int32_t> values;
  for (unsigned k = 0; k <= 31; ++k)
    for (int i = 0; i < 40; ++i) {
      const uint32_t top = k == 0 ? 0 : (1u << (k - 1));
      const uint32_t v = k == 0 ? 0 : top | (rng() & (top - 1));
      values.push_back(int32_t(v & 0x7FFFFFFF) * ((i & 1) ? -1 : 1));
    }
  EncodingCoder enc;
  IntModel m[2];
  for (size_t i = 0; i < values.size(); ++i) {
    codeSigned(enc, m[0], values[i]);
    codeUnsigned(enc, m[1], uint32_t(values[i] < 0 ? -int64_t(values[i]) : values[i]));
  }
  const std::vector<uint8_t> bytes = enc.finish();
  DecodingCoder dec(bytes.data(), bytes.size());
  IntModel d[2];
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(codeSigned(dec, d[0], 0), values[i]) << i;
    ASSERT_EQ(codeUnsigned(dec, d[1], 0),
              uint32_t(values[i] < 0 ? -int64_t(values[i]) : values[i]));
  }
  EXPECT_TRUE(dec.ok());
  EXPECT_EQ(dec.consumed(), bytes.size());
}

// Laplacian residuals: the adaptive classes and mantissa models should cost close to the
// distribution's entropy, and the cost meter should say what the section holds.
TEST(SymbolModels, SkewedIntegersCostCloseToTheirEntropyAndTheMeterAgrees) {
  std::mt19937 rng(11);
  std::geometric_distribution<int> g(0.05);
  std::vector<int32_t> values(20000);
  for (auto& v : values) v = (rng() & 1) ? g(rng) : -g(rng);
  EncodingCoder enc;
  uint64_t cost = 0;
  enc.cost.sink = &cost;
  IntModel m;
  for (int32_t v : values) codeSigned(enc, m, v);
  const std::vector<uint8_t> bytes = enc.finish();
  const double meter = double(cost) / double(1u << kCostShift);
  EXPECT_NEAR(meter, bytes.size() * 8.0, bytes.size() * 8.0 * 0.01 + 40);
  // The empirical entropy of the values, as a bound no coder beats by much.
  std::map<int32_t, double> freq;
  for (int32_t v : values) freq[v] += 1;
  double h = 0;
  for (const auto& [v, c] : freq) h -= c * std::log2(c / values.size());
  EXPECT_LT(bytes.size() * 8.0, h * 1.08) << "entropy " << h << " bits";
}

TEST(SymbolModels, RanksRoundTripAndNeverExceedTheirList) {
  std::mt19937 rng(3);
  struct R {
    uint32_t n, r;
  };
  std::vector<R> ranks;
  for (int i = 0; i < 5000; ++i) {
    const uint32_t n = 1 + rng() % (i % 7 == 0 ? 3000 : 12);
    ranks.push_back({n, (rng() % 4 == 0) ? uint32_t(rng() % n) : 0});
  }
  EncodingCoder enc;
  RankModel m;
  for (const R& x : ranks) EXPECT_EQ(codeRank(enc, m, x.n, x.r), x.r);
  const std::vector<uint8_t> bytes = enc.finish();
  DecodingCoder dec(bytes.data(), bytes.size());
  RankModel d;
  for (const R& x : ranks) ASSERT_EQ(codeRank(dec, d, x.n, 0), x.r);
  EXPECT_TRUE(dec.ok());
}

TEST(SymbolModels, AnEmptySectionHoldsNothingAndReadingItIsAnError) {
  EncodingCoder enc;
  EXPECT_TRUE(enc.finish().empty()) << "a section in which nothing was coded has no bytes";
  DecodingCoder dec(nullptr, 0);
  EXPECT_TRUE(dec.ok());
  BitModel m;
  dec.bit(m);
  EXPECT_FALSE(dec.ok());
  DecodingCoder direct(nullptr, 0);
  EXPECT_EQ(direct.direct(0, 0), 0u);
  EXPECT_TRUE(direct.ok()) << "zero direct bits read nothing";
  direct.direct(0, 3);
  EXPECT_FALSE(direct.ok());
}

TEST(SymbolModels, ACutShortSectionIsReportedNotReadPast) {
  EncodingCoder enc;
  IntModel m;
  std::mt19937 rng(8);
  for (int i = 0; i < 2000; ++i) codeSigned(enc, m, int32_t(rng() % 100000) - 50000);
  const std::vector<uint8_t> bytes = enc.finish();
  for (size_t cut : {size_t(0), size_t(1), bytes.size() / 2, bytes.size() - 1}) {
    // A copy of exactly `cut` bytes, so that a read past it is a read outside the allocation,
    // which the sanitizers would report.
    const std::vector<uint8_t> part(bytes.begin(), bytes.begin() + cut);
    DecodingCoder dec(part.data(), part.size());
    IntModel d;
    for (int i = 0; i < 2000; ++i) codeSigned(dec, d, 0);
    EXPECT_FALSE(dec.ok()) << "cut at " << cut;
    EXPECT_LE(dec.consumed(), part.size());
  }
}

TEST(SymbolModels, BaseTetsRoundTripCanonically) {
  std::vector<Tet> tets = {{5, 1, 3, 2}, {0, 1, 2, 3}, {7, 6, 5, 4}, {1, 2, 3, 9}, {0, 1, 2, 8}};
  canonicalBaseTets(tets);
  for (size_t i = 1; i < tets.size(); ++i) EXPECT_LT(tets[i - 1], tets[i]);
  EncodingCoder enc;
  BaseModel m;
  std::vector<Tet> coded = tets;
  ASSERT_TRUE(codeBaseTets(enc, m, 10, uint32_t(coded.size()), coded));
  EXPECT_EQ(coded, tets);
  const std::vector<uint8_t> bytes = enc.finish();
  DecodingCoder dec(bytes.data(), bytes.size());
  BaseModel d;
  std::vector<Tet> decoded;
  ASSERT_TRUE(codeBaseTets(dec, d, 10, uint32_t(tets.size()), decoded));
  EXPECT_EQ(decoded, tets);
  // The same code read with fewer vertices names one out of range: refused.
  DecodingCoder small(bytes.data(), bytes.size());
  BaseModel s;
  EXPECT_FALSE(codeBaseTets(small, s, 9, uint32_t(tets.size()), decoded));
}

}  // namespace
}  // namespace tetspray
