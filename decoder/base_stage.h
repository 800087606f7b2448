// The base mesh of stream versions 2 to 6 (docs/FORMAT.md §4.1), written once for both directions
// like decoder/lod_stage.h: the connectivity section holds the canonical tets
// (decoder/model_base.h), the geometry section the positions and the field section the field
// values, each vertex predicted from its lower-numbered neighbours. Once the positions are known
// each tet takes its positive orientation.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/model_base.h"
#include "decoder/model_walk.h"  // GridPoint
#include "decoder/orient.h"

namespace tetspray {

struct BaseModels {
  BaseModel connectivity;
  ValueModel geometry;
  std::vector<ValueModel> fields;  // one per field component
  // Version 4 (set by the caller): each base coordinate first says whether it is 0 or gridMax,
  // and which. A small base spans the bounding box, and the simplifier keeps the corners and
  // extreme vertices that define it, so many of its coordinates are one or the other: each then
  // costs about 2 bits instead of ~16 (the neighbours' mean, far away, predicts them badly).
  bool extremes = false;
  BitModel atExtreme, atMax;
};

struct BaseCosts {
  uint64_t connectivity = 0, geometry = 0;
  std::vector<uint64_t> fields;  // per field
};

enum class BaseFailure { None, BadTets, BadValue, FlatTet, CutShort };

// Codes a base mesh of `vertices` vertices and `count` tets. When encoding, `tets` holds the
// canonical tets (canonicalBaseTets) and Source answers position(i) and field(i, f, k); when
// decoding it answers 0. Either way `tets`, `q` and `fields` end as the decoder's base mesh, tets
// positively oriented. fieldComponents / fieldMax per field as in LodTarget.
template <class C, class Source>
BaseFailure codeBase(C& conn, C& geom, C& fld, BaseModels& m, BaseCosts& costs, uint32_t vertices,
                     uint32_t count, std::vector<Tet>& tets, std::vector<GridPoint>& q,
                     std::vector<std::vector<uint16_t>>& fields,
                     const std::vector<uint8_t>& fieldComponents,
                     const std::vector<uint32_t>& fieldMax, const uint32_t gridMax[3],
                     Source& src) {
  conn.cost.sink = &costs.connectivity;
  if (!codeBaseTets(conn, m.connectivity, vertices, count, tets))
    return conn.ok() ? BaseFailure::BadTets : BaseFailure::CutShort;
  LowerNeighbours lower;
  lower.build(tets, vertices);
  q.assign(vertices, GridPoint{0, 0, 0});
  geom.cost.sink = &costs.geometry;
  for (uint32_t i = 0; i < vertices; ++i)
    for (int k = 0; k < 3; ++k) {
      const int64_t truth = src.position(i)[k];
      int64_t value;
      if (m.extremes &&
          geom.bit(m.atExtreme, truth == 0 || truth == int64_t(gridMax[k]) ? 1u : 0u)) {
        value = geom.bit(m.atMax, truth != 0 ? 1u : 0u) ? int64_t(gridMax[k]) : 0;
      } else {
        const int64_t fallback = i ? int64_t(q[i - 1][k]) : int64_t(gridMax[k] / 2);
        const Prediction p = predictMean(
            lower.of(i), lower.count(i), [&](uint32_t x) { return int64_t(q[x][k]); }, fallback);
        value = codeValue(geom, m.geometry, p, truth);
      }
      if (!geom.ok()) return BaseFailure::CutShort;
      if (value < 0 || value > gridMax[k]) return BaseFailure::BadValue;
      q[i][k] = uint32_t(value);
    }
  fields.resize(fieldComponents.size());
  size_t model = 0;
  for (size_t f = 0; f < fieldComponents.size(); ++f) {
    fld.cost.sink = &costs.fields[f];
    const unsigned comps = fieldComponents[f];
    std::vector<uint16_t>& values = fields[f];
    values.assign(size_t(vertices) * comps, 0);
    for (uint32_t i = 0; i < vertices; ++i)
      for (unsigned k = 0; k < comps; ++k) {
        auto get = [&](uint32_t x) { return int64_t(values[size_t(x) * comps + k]); };
        const int64_t fallback = i ? get(i - 1) : int64_t(fieldMax[f] / 2);
        const Prediction p = predictMean(lower.of(i), lower.count(i), get, fallback);
        const int64_t value = codeValue(fld, m.fields[model + k], p, src.field(i, f, k));
        if (!fld.ok()) return BaseFailure::CutShort;
        if (value < 0 || value > fieldMax[f]) return BaseFailure::BadValue;
        values[size_t(i) * comps + k] = uint16_t(value);
      }
    model += comps;
  }
  if (!conn.ok() || !geom.ok() || !fld.ok()) return BaseFailure::CutShort;
  for (Tet& t : tets) {
    const int o = orient3dExact(q[t[0]], q[t[1]], q[t[2]], q[t[3]]);
    if (o == 0) return BaseFailure::FlatTet;
    if (o < 0) std::swap(t[2], t[3]);
  }
  return BaseFailure::None;
}

}  // namespace tetspray
