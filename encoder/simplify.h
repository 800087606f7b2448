// Simplification by batches of half-edge collapses (paper section 5, Algorithms 1 and 2): the
// input T_lmax becomes T_lmax-1, ..., T_0; each batch is one level of detail.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

#include "decoder/mesh.h"

namespace tetspray {

// A per-vertex field as the stream stores it: integers 0 .. max over each component's range
// (docs/FORMAT.md section 7), `components` per vertex, vertex-major.
struct QuantizedField {
  int components = 1;
  uint32_t max = 65535;
  std::vector<uint16_t> values;
};

// The mesh the simplifier works on: quantized integer positions (the decoder's, so geometric
// validity is decided on exactly the coordinates it will have) and the input's numbering.
struct QuantizedMesh {
  std::vector<std::array<int32_t, 3>> q;
  std::vector<Tet> tets;
  // Default mode measures the error a collapse brings into what the user sees. `step` is the
  // length of one grid step on each axis, in the input's units, so that the error is measured on
  // the input's shape rather than on the grid's cube (which stretches a long part's short axes);
  // `fields` are the fields as stored, so that their error orders the collapses too. Both are
  // optional: without them the grid is taken as cubic and only the boundary surface counts.
  std::array<double, 3> step{1, 1, 1};
  std::vector<QuantizedField> fields;
  // Optional: a region class per tet (regionClasses(), encoder/region_interfaces.h), whose
  // interfaces the simplifier keeps like the boundary; empty when the mesh has one region.
  std::vector<uint32_t> tetClass;
};

// Fills m.step and m.fields (see QuantizedMesh) from the grid's corners lo, hi at `coordBits`
// per coordinate and the fields as stored: fields[i] holds field i's values, components[i] per
// vertex, each 0 .. fieldMax[i]. The encoder calls it before simplify() so that default mode
// measures errors on the input's shape and in its fields.
void describeShapeAndFields(QuantizedMesh& m, const double lo[3], const double hi[3],
                            unsigned coordBits, const std::vector<std::vector<uint16_t>>& fields,
                            const std::vector<uint8_t>& components,
                            const std::vector<uint32_t>& fieldMax);

// One half-edge collapse: `removed` merges into `keep`, which keeps its position. What the
// inverse split needs, in input vertex numbers:
struct Collapse {
  uint32_t keep = 0, removed = 0;
  std::vector<Tri> removedSide;  // sorted vertex triples: faces opposite `removed` in its tets
                                 // that survive the collapse (relabelled to `keep`), sorted
  std::vector<Edge> cut;         // the link of the edge: (a, b) for each tet (keep, removed, a, b)
};

struct SimplifyOptions {
  bool paper = false;           // the paper's requirements 2 and 3 only; no batch-size cut-off
  uint32_t baseVertices = 0;    // stop at or below this many vertices (0: defaultBaseVertices())
  double featureAngleDeg = 30;  // boundary edges sharper than this are features
  std::function<void(uint32_t batch, uint32_t vertices, uint64_t tets)> progress;
};

// Why simplification ended.
enum class SimplifyStop {
  ReachedBase,      // at or below the base size asked for
  NoValidCollapse,  // above it: no collapse that keeps every level valid and codable remains
};

struct SimplifyResult {
  std::vector<std::vector<Collapse>> batches;  // batches[0] is the first, T_lmax -> T_lmax-1
  std::vector<Tet> baseTets;                   // T_0, input numbering
  std::vector<uint32_t> baseVertices;          // ascending
  uint64_t featureEdges = 0, corners = 0;
  SimplifyStop stop = SimplifyStop::ReachedBase;
};

// The base mesh size simplification stops at when none is asked for: in paper mode
// max(32, V / 16), as the paper's experiments; in default mode max(4, V / 256) (see simplify.cpp
// for why).
uint32_t defaultBaseVertices(uint32_t vertices, bool paper);

SimplifyResult simplify(const QuantizedMesh& mesh, const SimplifyOptions& options);

// Exact orientation on integer coordinates (|coordinates| < 2^25): the sign of six times the
// signed volume, as in signedVolume6().
int orientExact(const std::array<int32_t, 3>& a, const std::array<int32_t, 3>& b,
                const std::array<int32_t, 3>& c, const std::array<int32_t, 3>& d);

}  // namespace tetspray
