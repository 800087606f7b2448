// A default-mode payload of stream versions 2 to 6 taken apart, and what decoding it needs: the
// parts of decoder/decode_v2.cpp (the LOD chunks, the inner loop) and decoder/decode_v2_base.cpp
// (the payload layouts and the base chunk, once per stream) share.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "decoder/model_walk.h"
#include "decoder/refine.h"
#include "decoder/symbol_coder.h"

namespace tetspray {

// A default-mode BASE or LOD payload taken apart: its counts, its sections, its cell section.
struct Payload {
  uint32_t counts[3] = {0, 0, 0};
  // Version 2: connectivity, geometry, fields. Version 3: section 0 holds all three.
  const uint8_t* section[3] = {nullptr, nullptr, nullptr};
  uint32_t sectionBytes[3] = {0, 0, 0};
  const uint8_t* cells = nullptr;
  uint32_t cellBytes = 0;
  size_t fixed = 0;     // bytes of counts and section lengths
  bool shared = false;  // version 3: one coder for connectivity, geometry and fields
};

// The decoding side's source of truth knows nothing: every value comes from the stream.
struct StreamSource {
  uint32_t marked(uint32_t) { return 0; }
  const Walk* walk(uint32_t, const Link&) { return nullptr; }
  GridPoint position(uint32_t) { return {0, 0, 0}; }
  int64_t field(uint32_t, size_t, unsigned) { return 0; }
  void split(uint32_t, uint32_t) {}
};

// The coders of a payload's connectivity, geometry and fields: one for each (version 2), or one
// that all three share (version 3).
struct SectionCoders {
  DecodingCoder own[3];
  DecodingCoder &conn, &geom, &fld;
  // A loop, not three initializers: each coder's construction is inlined once (the module's size).
  SectionCoders(const Payload& pl, bool metered)
      : conn(own[0]), geom(pl.shared ? own[0] : own[1]), fld(pl.shared ? own[0] : own[2]) {
    for (int k = 0; k < 3; ++k) own[k] = DecodingCoder(pl.section[k], pl.sectionBytes[k], metered);
  }
};

// The sum of per-field costs.
inline uint64_t costSum(const std::vector<uint64_t>& v) {
  uint64_t s = 0;
  for (uint64_t x : v) s += x;
  return s;
}

}  // namespace tetspray
