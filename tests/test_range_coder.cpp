// The adaptive binary range coder (decoder/range_decoder.h, encoder/range_encoder.h,
// decoder/bit_model.h): round trips of random bits at every probability, close to the entropy,
// with direct bits mixed in; a section is used up exactly; a truncated or overrun section is an
// error, never a read outside it; version 6's coder that runs on from section to section
// (encoder/encoding_coder.h's CarriedSections) cuts each section where the decoder stops reading.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "decoder/range_decoder.h"
#include "decoder/symbol_coder.h"
#include "encoder/encoding_coder.h"
#include "encoder/range_encoder.h"

namespace tetspray {
namespace {

// Bits drawn with P(0) = p0 / 4096, coded with one adaptive model; returns the section.
std::vector<uint8_t> encodeBits(const std::vector<uint8_t>& bits) {
  RangeEncoder enc;
  BitModel m;
  for (uint8_t b : bits) enc.bit(m, b);
  return enc.finish();
}

std::vector<uint8_t> randomBits(size_t n, uint32_t p0, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> bits(n);
  for (auto& b : bits) b = (rng() & 4095) >= p0 ? 1 : 0;
  return bits;
}

double entropyBits(const std::vector<uint8_t>& bits) {
  double ones = 0;
  for (uint8_t b : bits) ones += b;
  const double p = ones / bits.size();
  if (p == 0 || p == 1) return 0;
  return -double(bits.size()) * (p * std::log2(p) + (1 - p) * std::log2(1 - p));
}

TEST(RangeCoder, RoundTripsAtEveryProbability) {
  for (uint32_t p0 = 0; p0 <= 4096; p0 += 64) {
    const std::vector<uint8_t> bits = randomBits(20000, p0, p0 + 1);
    const std::vector<uint8_t> section = encodeBits(bits);
    RangeDecoder dec(section.data(), section.size());
    BitModel m;
    for (size_t i = 0; i < bits.size(); ++i)
      ASSERT_EQ(dec.bit(m), bits[i]) << "p0 " << p0 << " bit " << i;
    EXPECT_TRUE(dec.ok());
    EXPECT_EQ(dec.consumed(), section.size()) << "p0 " << p0;
  }
}

// An adaptive model over a stationary source costs within 4 % of the entropy (plus
// the flush), and a very skewed one well under a tenth of a bit a symbol.
TEST(RangeCoder, CostsCloseToTheEntropy) {
  for (uint32_t p0 : {2048u, 3072u, 3900u, 4050u}) {
    const std::vector<uint8_t> bits = randomBits(200000, p0, 99);
    const double h = entropyBits(bits);
    const double cost = 8.0 * encodeBits(bits).size();
    EXPECT_LE(cost, h * 1.04 + 64) << "p0 " << p0 << ": " << cost << " bits for entropy " << h;
    EXPECT_GE(cost, h - 64) << "p0 " << p0;
  }
  const std::vector<uint8_t> zeros(100000, 0);
  EXPECT_LE(encodeBits(zeros).size(), 100000 * 0.01 / 8 + 8);
}

TEST(RangeCoder, DirectBitsAndModelledBitsInterleave) {
  std::mt19937 rng(5);
  std::vector<uint32_t> values, widths;
  std::vector<uint8_t> flags;
  RangeEncoder enc;
  BitModel models[3];
  for (int i = 0; i < 30000; ++i) {
    const unsigned w = rng() % 33;
    const uint32_t v = w == 32 ? uint32_t(rng()) : uint32_t(rng()) & ((1u << w) - 1);
    const uint8_t f = (rng() % 10) < 8;
    enc.direct(v, w);
    enc.bit(models[i % 3], f);
    values.push_back(v);
    widths.push_back(w);
    flags.push_back(f);
  }
  const std::vector<uint8_t> section = enc.finish();
  RangeDecoder dec(section.data(), section.size());
  BitModel dmodels[3];
  for (size_t i = 0; i < values.size(); ++i) {
    ASSERT_EQ(dec.direct(widths[i]), values[i]) << i;
    ASSERT_EQ(dec.bit(dmodels[i % 3]), flags[i]) << i;
  }
  EXPECT_TRUE(dec.ok());
  EXPECT_EQ(dec.consumed(), section.size());
}

// Cut short, the decoder runs out of bytes: an error, with zeros read instead of memory.
TEST(RangeCoder, ATruncatedSectionIsAnError) {
  const std::vector<uint8_t> bits = randomBits(5000, 1500, 3);
  const std::vector<uint8_t> section = encodeBits(bits);
  for (size_t cut : {size_t(0), size_t(1), size_t(3), section.size() / 2, section.size() - 1}) {
    // A copy of exactly `cut` bytes, so that a read beyond it is caught by AddressSanitizer.
    const std::vector<uint8_t> part(section.begin(), section.begin() + std::ptrdiff_t(cut));
    RangeDecoder dec(part.data(), part.size());
    BitModel m;
    for (size_t i = 0; i < bits.size(); ++i) dec.bit(m);
    EXPECT_FALSE(dec.ok()) << "cut at " << cut;
    EXPECT_EQ(dec.consumed(), cut);
  }
}

// Decoding past the symbols that were coded reads past the end: an error, not garbage.
TEST(RangeCoder, ReadingPastTheEndIsAnError) {
  const std::vector<uint8_t> bits = randomBits(3000, 2048, 4);
  const std::vector<uint8_t> section = encodeBits(bits);
  RangeDecoder dec(section.data(), section.size());
  BitModel m;
  for (size_t i = 0; i < bits.size(); ++i) dec.bit(m);
  ASSERT_TRUE(dec.ok());
  for (int i = 0; i < 64 && dec.ok(); ++i) dec.direct(8);
  EXPECT_FALSE(dec.ok());
  EXPECT_EQ(dec.consumed(), section.size());
}

// Segments of random bits (some empty, the first ones too) coded by one coder through
// CarriedSections, then decoded section by section, as the decoder does a version 6 stream: a
// coder starts at the first section that has bytes and runs on; each segment decodes from its own
// section alone, which it uses up exactly, and one byte less is an error.
TEST(RangeCoder, CarriedSectionsAreReadExactly) {
  std::mt19937 rng(11);
  for (int round = 0; round < 20; ++round) {
    std::vector<std::vector<uint8_t>> segments(1 + rng() % 40);
    for (size_t k = 0; k < segments.size(); ++k) {
      const bool empty = k < size_t(round % 3) || rng() % 5 == 0;
      segments[k] = randomBits(empty ? 0 : rng() % 300, uint32_t(rng() % 4097), uint32_t(rng()));
    }
    CarriedSections carried;
    BitModel em;
    for (const auto& seg : segments) {
      for (uint8_t b : seg) carried.coder().bit(em, b);
      carried.cut();
    }
    const std::vector<std::vector<uint8_t>> sections = carried.finish();
    ASSERT_EQ(sections.size(), segments.size());
    uint32_t range = 0, code = 0;
    bool started = false;
    BitModel dm;
    for (size_t k = 0; k < segments.size(); ++k) {
      const std::vector<uint8_t>& sec = sections[k];
      SCOPED_TRACE("round " + std::to_string(round) + ", section " + std::to_string(k));
      auto coderFor = [&](const uint8_t* data, size_t size) {
        DecodingCoder c(data, size, false);
        if (started) c.carryOn(range, code, data, size);
        return c;
      };
      if (!sec.empty()) {  // one byte short: an error (a copy, so ASan sees any read beyond)
        const std::vector<uint8_t> shorter(sec.begin(), sec.end() - 1);
        DecodingCoder c = coderFor(shorter.data(), shorter.size());
        BitModel m = dm;
        for (size_t i = 0; i < segments[k].size(); ++i) c.bit(m);
        EXPECT_FALSE(c.ok()) << "a section one byte short decoded";
      }
      DecodingCoder c = coderFor(sec.data(), sec.size());
      for (size_t i = 0; i < segments[k].size(); ++i) ASSERT_EQ(c.bit(dm), segments[k][i]);
      EXPECT_TRUE(c.ok());
      EXPECT_EQ(c.consumed(), sec.size());
      EXPECT_EQ(sec.empty() && !started, segments[k].empty() && !c.started());
      if (c.started()) {
        c.registers(range, code);
        started = true;
      }
    }
  }
}

TEST(RangeCoder, AnEmptyMessageIsFourBytes) {
  RangeEncoder enc;
  EXPECT_EQ(enc.finish().size(), 4u);
}

}  // namespace
}  // namespace tetspray
