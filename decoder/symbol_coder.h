// One model, two directions: every symbol model of stream versions 2 to 6 (decoder/model_*.h) is a
// function template over a *symbol coder* C, written once and called by the decoder with the
// DecodingCoder below and by the encoder with its EncodingCoder (encoder/encoding_coder.h).
//
// A symbol coder has two operations, each given the value to code (the encoder's) and returning
// the value coded (the decoder's); the decoder ignores the argument, the encoder returns it:
//   uint32_t bit(BitModel& m, uint32_t b)     one binary decision under the adaptive model m
//   uint32_t direct(uint32_t v, unsigned n)   n equiprobable bits of v, most significant first
// and bool ok() (the decoder: no read past its section). So a model's context selection,
// binarisation and candidate order exist once, and the two sides cannot drift apart.
//
// Both coders also add the information content of every bit they code (-log2 of the model's
// probability for it) to a cost counter chosen by the caller, so `tetspray info` can say how many
// bits each kind of symbol took although all kinds share one arithmetic-coded section. The costs
// are statistics only: no coding decision reads them. The WebAssembly build compiles the meter out
// (TETSPRAY_NO_COST_METER): its C API reports no costs, and the meter's table lookup at every
// decoded bit, with the libm log2 that fills the table, was 2.8 KB of the gzipped .wasm.
#pragma once

#include <cmath>
#include <cstdint>

#include "decoder/bit_model.h"
#include "decoder/range_decoder.h"

namespace tetspray {

// Costs in units of 2^-16 bits.
constexpr unsigned kCostShift = 16;
constexpr unsigned kCostTableBits = 10;  // the table is indexed by p >> (kProbBits - 10)

// -log2(p / 2^15) * 2^16 for the probability p of the coded bit (at the middle of its bucket).
inline uint32_t bitCost(uint32_t p) {
  struct Table {
    uint32_t v[1u << kCostTableBits];
    Table() {
      for (uint32_t i = 0; i < (1u << kCostTableBits); ++i) {
        const double prob = (i + 0.5) / double(1u << kCostTableBits);
        v[i] = uint32_t(-std::log2(prob) * double(1u << kCostShift) + 0.5);
      }
    }
  };
  static const Table table;
  return table.v[p >> (kProbBits - kCostTableBits)];
}

// Where the coded bits' costs go; `sink` may be null (not counted).
#ifdef TETSPRAY_NO_COST_METER
constexpr bool kCountsCosts = false;  // what is computed only from costs can be left out too
struct CostMeter {
  uint64_t* sink = nullptr;
  void add(const BitModel&, uint32_t) {}
  void addDirect(unsigned) {}
};
#else
constexpr bool kCountsCosts = true;
struct CostMeter {
  uint64_t* sink = nullptr;
  void add(const BitModel& m, uint32_t b) {
    if (sink) *sink += bitCost(b ? kProbOne - m.p : m.p);
  }
  void addDirect(unsigned n) {
    if (sink) *sink += uint64_t(n) << kCostShift;
  }
};
#endif

// An empty section is one in which the encoder coded nothing: reading from it is an error, but
// only once something is read (so that a stream without fields has no field bytes at all).
class DecodingCoder {
 public:
  DecodingCoder() = default;
  // metered: add each bit's cost to cost.sink. A decoder that never reports the costs leaves it
  // off: the meter's lookup and sum at every decoded bit are 2 % of a decode's instructions.
  DecodingCoder(const uint8_t* data, size_t size, bool metered = true)
      : rd_(size ? RangeDecoder(data, size) : RangeDecoder()),
        empty_(size == 0),
        metered_(metered) {}

  uint32_t bit(BitModel& m, uint32_t /*ignored*/ = 0) {
    if (empty_) return readEmpty();
    const BitModel before = m;
    const uint32_t b = rd_.bit(m);
    if (metered_) cost.add(before, b);
    return b;
  }
  uint32_t direct(uint32_t /*ignored*/, unsigned n) {
    if (empty_ && n) return readEmpty();
    if (metered_) cost.addDirect(n);
    return rd_.direct(n);
  }
  bool ok() const { return !overrun_ && (empty_ || rd_.ok()); }
  size_t consumed() const { return rd_.consumed(); }
  // Version 6: instead of this section's own coder, a coder that has started (its registers)
  // runs on into [data, data + size), which may be empty (the symbols may need no byte beyond
  // those already in the code register).
  void carryOn(uint32_t range, uint32_t code, const uint8_t* data, size_t size) {
    rd_.resume(range, code, data, size);
    empty_ = false;
  }
  // The range and code registers as they stand, for the next chunk of a coder that runs on.
  void registers(uint32_t& range, uint32_t& code) const { rd_.registers(range, code); }
  bool started() const { return !empty_; }

  CostMeter cost;

 private:
  uint32_t readEmpty() {
    overrun_ = true;
    return 0;
  }

  RangeDecoder rd_;
  bool empty_ = true, overrun_ = false, metered_ = true;
};

}  // namespace tetspray
