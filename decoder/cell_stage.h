// The cell section of stream versions 2 to 6 (docs/FORMAT.md §13), written once for both
// directions like decoder/lod_stage.h: the per-tet data of the tets a chunk adds (the base tets, or
// a step's new tets), coded after the chunk's splits on the mesh of the level it completes.
//
// Why per new tet only: a tet keeps its index, and its identity, from the split that creates it
// to the last level (a later split only relabels one of its vertices, decoder/refine.h), so each
// tet of every level is one tet of the final mesh and carries that tet's data from the start. A
// tet's data is coded once, when it appears, and predicted from its *known* face neighbours: the
// tets across its faces with a lower index (the older tets and the ones of this chunk coded
// before it).
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/model_cells.h"
#include "decoder/refine.h"

namespace tetspray {

struct CellModels {
  std::vector<LabelModel> regions;  // per region set
  std::vector<ValueModel> fields;   // per cell field component, header order
};

struct CellCosts {
  std::vector<uint64_t> regions, fields;  // 2^-16 bits, per region set / per cell field
};

// The per-tet state both sides grow chunk by chunk.
struct CellTarget {
  const std::vector<std::vector<int32_t>>* tables = nullptr;  // per region set, ascending
  std::vector<std::vector<int32_t>>* labels = nullptr;        // per region set: one per tet
  std::vector<std::vector<uint16_t>>* values = nullptr;       // per cell field: comps per tet
  std::vector<uint8_t> components;                            // per cell field
  std::vector<uint32_t> fieldMax;                             // per cell field: 2^bits - 1
};

// The tets across the faces of tet t with an index below t, in face order (face f is opposite
// corner f). A valid level has at most one other tet on a face, so the result does not depend on
// the order of the incidence lists.
inline unsigned knownFaceNeighbours(const RefineMesh& mesh, uint32_t t, uint32_t out[4]) {
  const Tet& tet = mesh.tets[t];
  unsigned n = 0;
  for (int f = 0; f < 4; ++f) {
    const uint32_t a = tet[(f + 1) & 3], b = tet[(f + 2) & 3], c = tet[(f + 3) & 3];
    for (uint32_t u : mesh.vertexTets[a]) {
      if (u >= t) continue;
      const Tet& o = mesh.tets[u];
      bool hasB = false, hasC = false;
      for (uint32_t x : o) hasB |= x == b, hasC |= x == c;
      if (hasB && hasC) {
        out[n++] = u;
        break;
      }
    }
  }
  return n;
}

// The label tables of every region set, at the start of the BASE chunk's cell section.
template <class C>
bool codeLabelTables(C& c, CellModels& m, CellCosts& costs,
                     std::vector<std::vector<int32_t>>& tables, uint32_t maxCount) {
  for (size_t r = 0; r < tables.size(); ++r) {
    c.cost.sink = &costs.regions[r];
    if (!codeLabelTable(c, m.regions[r], tables[r], maxCount)) return false;
  }
  return true;
}

// Codes the data of tets [from, to) in index order; per tet each region set, then each cell field
// component. Source answers label(set, tet) and value(field, tet, component) when encoding, 0 when
// decoding, and neighbours(tet, out[4]) with the tet's known face neighbours (the decoder asks
// knownFaceNeighbours on its mesh; the encoder recorded them on its replay of the same mesh).
// Appends to t.labels / t.values. False on an invalid code or a section read past its end.
template <class C, class Source>
bool codeCells(C& c, CellModels& m, CellCosts& costs, CellTarget& t, uint32_t from, uint32_t to,
               Source& src) {
  std::vector<std::vector<int32_t>>& labels = *t.labels;
  std::vector<std::vector<uint16_t>>& values = *t.values;
  for (uint32_t tet = from; tet < to; ++tet) {
    uint32_t nb[4];
    const unsigned n = src.neighbours(tet, nb);
    for (size_t r = 0; r < labels.size(); ++r) {
      c.cost.sink = &costs.regions[r];
      std::vector<int32_t>& l = labels[r];
      int32_t known[4];
      for (unsigned i = 0; i < n; ++i) known[i] = l[nb[i]];
      int32_t label = 0;
      if (!codeLabel(c, m.regions[r], (*t.tables)[r], known, n, tet > 0, tet ? l[tet - 1] : 0,
                     src.label(r, tet), label) ||
          !c.ok())
        return false;
      l.push_back(label);
    }
    size_t model = 0;
    for (size_t f = 0; f < values.size(); ++f) {
      c.cost.sink = &costs.fields[f];
      std::vector<uint16_t>& v = values[f];
      const unsigned comps = t.components[f];
      for (unsigned k = 0; k < comps; ++k, ++model) {
        auto get = [&](uint32_t x) { return int64_t(v[size_t(x) * comps + k]); };
        const int64_t fallback = tet ? get(tet - 1) : int64_t(t.fieldMax[f] / 2);
        const Prediction p = predictMean(nb, n, get, fallback);
        const int64_t value = codeValue(c, m.fields[model], p, src.value(f, tet, k));
        if (!c.ok() || value < 0 || value > t.fieldMax[f]) return false;
        v.push_back(uint16_t(value));
      }
    }
  }
  return true;
}

}  // namespace tetspray
