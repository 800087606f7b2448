// Figures of a .spray stream, measured by decoding it: the paper's Table 1 columns and the byte
// budget by kind. Used by `tetspray info` and the benchmarks.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tetspray {

struct StreamFigures {
  std::string mode;  // "paper" or "default"
  uint32_t vertices = 0, tets = 0, lods = 0, baseVertices = 0, baseTets = 0, coordBits = 0;
  uint64_t collapses = 0;
  double startBitsPerCollapse = 0, loopBitsPerCollapse = 0, splitBitsPerCollapse = 0;
  uint64_t refinementBits = 0;
  double refinementBitsPerTet = 0;    // refinement bits / (T_lmax - T_0), as in the paper
  uint64_t baseBits = 0;              // base mesh connectivity
  double connectivityBitsPerTet = 0;  // (base + refinement) / T_lmax
  uint64_t connectivityBytes = 0, geometryBytes = 0, fieldBytes = 0, permutationBytes = 0,
           framingBytes = 0, totalBytes = 0;
  std::vector<std::string> fields;
  bool permutation = false;
  std::vector<uint32_t> lodVertices, lodTets;  // per level, 0..lods
  // Bits per kind of symbol: exact in paper mode, the models' information content in default
  // mode (docs/FORMAT.md §11).
  std::string walkOrder;  // "geometry-first", "walk-first" or "paper"
  double markBits = 0, openBits = 0, startBits = 0, stepBits = 0, stopBits = 0;
  double baseConnectivityBits = 0, baseGeometryBits = 0, refinementGeometryBits = 0;
  std::vector<double> fieldBits;     // per field, base and refinement
  double geometryBitsPerVertex = 0;  // geometry bytes * 8 / vertices
  // Per-tet data (docs/FORMAT.md §13): the cell sections' bytes, and the bits of each region set
  // (its label table included) and of each cell field, all levels.
  uint64_t cellBytes = 0;
  std::vector<std::string> regionSets, cellFields;
  std::vector<double> regionBits, cellFieldBits;
};

// Throws std::runtime_error with the decoder's message on a malformed stream.
StreamFigures analyzeStream(const std::string& bytes);

}  // namespace tetspray
