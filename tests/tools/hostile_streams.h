// Hand-made .spray streams that attack the decoder (tests/hostile/README.md lists them): streams
// no encoder writes, built directly from the format (docs/FORMAT.md) with the codec's own walk
// code, so that each one reaches the check it is aimed at.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tetspray::hostile {

struct NamedStream {
  std::string name;  // file stem, e.g. "base_identical_tets"
  std::string bytes;
};

// A bipyramid of `ring` vertices around an axis, then `splits` LODs that each split the top apex
// with an open walk along the whole ring (ring - 1 new tets a split): a valid stream whose walks
// are as long as the link. A decoder that searches the walk at every step takes O(ring^2) a split.
std::string bipyramidStream(uint32_t ring, uint32_t splits);

// Every hostile stream of tests/hostile/, in a fixed order.
std::vector<NamedStream> allHostileStreams();

}  // namespace tetspray::hostile
