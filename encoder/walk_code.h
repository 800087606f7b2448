// Writing a skirt walk: the encoder's half of readWalk() in decoder/refine.cpp, which owns the
// candidate sets (startChoices, walkChoices) both halves code against.
#pragma once

#include "decoder/refine.h"
#include "encoder/bit_writer.h"

namespace tetspray {

// Writes `walk` on `link` as readWalk() reads it. Throws std::logic_error if a step is not among
// the decoder's candidates (a walk the decoder could not read).
void writeWalk(BitWriter& out, const Link& link, const WalkCoding& coding, const Walk& walk);

}  // namespace tetspray
