// Quantization of positions to the stream's grid, keeping every tet positively oriented.
//
// The decoder refuses a level with a flat or inverted tet on the quantized grid
// (decoder/tetspray.h) and the simplifier keeps every collapse positive there, so the grid
// positions must make the input itself positive. Rounding alone does not: a sliver thinner than a
// grid step can round flat or inverted (a Delaunay mesh of 10,000 random points has a few at 16
// bits). Such tets' vertices are moved to a nearby grid point instead, the nearest to the true
// position that makes all of the vertex's tets positive. Slivers on the bounding box may have to
// move outwards; if moving inside it does not fix every tet, the grid gets a margin of
// kMaxQuantizationMove steps around the box.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "decoder/mesh.h"

namespace tetspray {

struct Quantization {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  // the grid's corners
  int margin = 0;  // steps between the grid's corners and the bounding box (0: they are the same)
  std::vector<std::array<int32_t, 3>> q;  // grid position of each vertex
  uint64_t flatAfterRounding = 0;         // tets that plain rounding made non-positive
  uint64_t verticesMoved = 0;             // vertices placed off their nearest grid point
  uint32_t maxMove = 0;  // the largest move from the nearest grid point, in steps per axis
};

// Grid steps a vertex may move from its nearest grid point, per axis.
constexpr int kMaxQuantizationMove = 2;

// Quantizes mesh.positions to `bits` per coordinate in their bounding box. Throws
// std::runtime_error, naming the tet, if some tet cannot be made positive by moving its vertices
// up to kMaxQuantizationMove steps (a finer grid, more --bits, would be needed).
Quantization quantizePositions(const TetMesh& mesh, unsigned bits);

}  // namespace tetspray
