// The checks that make every level the decoder hands out a valid mesh (decoder/tetspray.h states
// the guarantee). The base mesh is checked whole; after that each vertex split keeps the faces
// manifold by construction (refine.h), so only the tets a LOD chunk made or relabelled need their
// orientation checked.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "decoder/mesh.h"

namespace tetspray {

using QuantizedPositions = std::vector<std::array<uint32_t, 3>>;

// The first of the tets relabelled[i].first, i >= first, that is not positively oriented on the
// quantized positions (exact integer test, decoder/orient.h), as an index into relabelled; kNone
// if all are. relabelled is a chunk's undo list (the tets its splits relabelled, each with what it
// was before). Indices must be valid.
uint32_t firstNonPositive(const std::vector<Tet>& tets, const QuantizedPositions& q,
                          const std::vector<std::pair<uint32_t, Tet>>& relabelled, size_t first);
// The same over tets[first, tets.size()).
uint32_t firstNonPositiveFrom(const std::vector<Tet>& tets, const QuantizedPositions& q,
                              size_t first);

// Checks that no triangle is a face of more than two tets and that two tets sharing a face lie on
// its two sides (which also rules out duplicate tets). Returns "" or what is wrong, naming a tet.
// Tets that repeat a vertex are not looked at (callers rule them out first: a positive tet
// cannot). O(T log T) time, 16 bytes per face of scratch (decoder/faces.h).
std::string checkManifoldFaces(const std::vector<Tet>& tets);

}  // namespace tetspray
