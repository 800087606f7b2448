// The skirt walk code, written (walk_code.h); it mirrors readWalk() in decoder/refine.cpp.
#include "encoder/walk_code.h"

#include <algorithm>
#include <stdexcept>

namespace tetspray {

namespace {

void writeChoice(BitWriter& out, uint32_t index, uint32_t n, bool truncated) {
  if (truncated)
    out.truncated(index, n);
  else
    out.bits(index, bitsFor(n));
}

uint32_t indexIn(const std::vector<uint32_t>& choices, uint32_t x) {
  auto it = std::find(choices.begin(), choices.end(), x);
  if (it == choices.end())
    throw std::logic_error("tetspray encoder: walk step not among the choices");
  return uint32_t(it - choices.begin());
}

}  // namespace

// Mirrors readWalk() in decoder/refine.cpp.
void writeWalk(BitWriter& out, const Link& link, const WalkCoding& coding, const Walk& walk) {
  if (link.open) out.bit(walk.open ? 1 : 0);
  std::vector<uint32_t> choices;
  startChoices(link, walk.open, coding, choices);
  writeChoice(out, indexIn(choices, walk.verts[0]), uint32_t(choices.size()), coding.truncated);
  Walk sofar;
  sofar.reset(link.size(), walk.open);
  sofar.push(walk.verts[0]);
  const size_t n = walk.verts.size();
  for (size_t i = 1; i <= n; ++i) {
    if (i == n && walk.open) break;
    const uint32_t next = i == n ? walk.verts[0] : walk.verts[i];
    walkChoices(link, sofar, coding, choices);
    writeChoice(out, indexIn(choices, next), uint32_t(choices.size()), coding.truncated);
    if (i == n) break;  // the cycle closed
    sofar.push(next);
    if (walk.open && link.onBorder[next]) out.bit(i == n - 1 ? 1 : 0);
  }
}

}  // namespace tetspray
