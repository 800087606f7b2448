// decode_time: decoding speed of a .spray stream, for the benchmark's v1 -> v2 comparison.
//
//   decode_time N IN.spray
//     Decodes IN.spray N times, each time into a fresh tetspray::Decoder, and prints one JSON
//     object: the best wall time of the whole stream in one append ("full_best_s"), and the best
//     time of the refinement alone ("refinement_best_s": the header and the base chunk appended
//     first, untimed, then the rest of the stream in one timed append), with the final and base
//     tet counts.
//
// It uses only the Decoder API that versions 1 and 2 share (append, levelCount, tetCount,
// header().lods) and reads the chunk framing itself (the header length at byte 8, then
// [u32 payload length][u8 type][payload] chunks, from stream version 6 [varint payload
// length][payload], the base chunk first), so bench/build-v1
// compiles this same file against the decoder of the last version-1 commit, and both versions are
// timed by the same code with the same compiler and flags.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "decoder/decoder.h"

namespace {

using Clock = std::chrono::steady_clock;

uint32_t u32At(const std::vector<uint8_t>& s, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | s[at + i];
  return v;
}

// The base chunk's end: after its prefix (versions 1 to 5: 5 bytes; version 6: a varint) and
// payload; 0 if the stream is too short to say.
size_t baseChunkEnd(const std::vector<uint8_t>& s, size_t header) {
  if ((s[4] | s[5] << 8) < 6)
    return header + 5 <= s.size() ? header + 5 + size_t(u32At(s, header)) : 0;
  uint64_t length = 0;
  for (size_t i = 0; i < 5 && header + i < s.size(); ++i) {
    length |= uint64_t(s[header + i] & 0x7F) << (7 * i);
    if (s[header + i] < 0x80) return header + i + 1 + size_t(length);
  }
  return 0;
}

int fail(const std::string& message) {
  std::fprintf(stderr, "decode_time: %s\n", message.c_str());
  return 1;
}

// Turns the symbol-cost meter off, as the C API decodes. bench/build-v1 compiles this file against
// version 1's decoder too, which has no meter: the overload for it does nothing.
template <class D>
auto meterOff(D& d, int) -> decltype(d.countSymbolCosts(false), void()) {
  d.countSymbolCosts(false);
}
template <class D>
void meterOff(D&, long) {}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || std::atoi(argv[1]) < 1) {
    std::fputs("usage: decode_time N IN.spray\n", stderr);
    return 2;
  }
  const int runs = std::atoi(argv[1]);
  std::ifstream in(argv[2], std::ios::binary);
  if (!in) return fail(std::string("cannot open ") + argv[2]);
  const std::vector<uint8_t> s((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
  if (s.size() < 17) return fail("the stream is too short");
  const size_t header = u32At(s, 8);
  const size_t baseEnd = baseChunkEnd(s, header);
  if (baseEnd == 0) return fail("the stream has no base chunk");
  if (baseEnd > s.size()) return fail("the base chunk is cut short");

  double fullBest = 1e300, refineBest = 1e300;
  uint64_t finalTets = 0, baseTets = 0, checksum = 0;
  for (int r = 0; r < runs; ++r) {
    {
      const auto t = Clock::now();
      tetspray::Decoder d;
      meterOff(d, 0);
      const tetspray::DecodeStatus st = d.append(s.data(), s.size());
      const double sec = std::chrono::duration<double>(Clock::now() - t).count();
      if (st != tetspray::DecodeStatus::Complete)
        return fail("the stream does not decode: " + d.errorMessage());
      fullBest = std::min(fullBest, sec);
      finalTets = d.tetCount();
      checksum += d.tets().back()[0];
    }
    {
      tetspray::Decoder d;
      meterOff(d, 0);
      if (d.append(s.data(), baseEnd) == tetspray::DecodeStatus::Error || d.levelCount() != 1)
        return fail("the header and base chunk do not decode to the base level");
      baseTets = d.tetCount();
      const auto t = Clock::now();
      const tetspray::DecodeStatus st = d.append(s.data() + baseEnd, s.size() - baseEnd);
      const double sec = std::chrono::duration<double>(Clock::now() - t).count();
      if (st != tetspray::DecodeStatus::Complete || d.tetCount() != finalTets ||
          d.levelCount() != d.header().lods + 1)
        return fail("the refinement does not decode to the final level: " + d.errorMessage());
      refineBest = std::min(refineBest, sec);
      checksum += d.tets().back()[1];
    }
  }
  std::printf(
      "{\"runs\": %d, \"stream_bytes\": %zu, \"final_tets\": %llu, \"base_tets\": %llu, "
      "\"full_best_s\": %.6f, \"refinement_best_s\": %.6f, \"checksum\": %llu}\n",
      runs, s.size(), (unsigned long long)finalTets, (unsigned long long)baseTets, fullBest,
      refineBest, (unsigned long long)checksum);
  return 0;
}
