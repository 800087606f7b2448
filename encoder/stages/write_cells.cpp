// Stage 7b: the per-tet data (docs/FORMAT.md §13). Each decoded tet is one tet of the final level,
// and so one input tet, from the level that creates it on (decoder/cell_stage.h); which one is
// known only once the LOD writer's replay has reached the last level. So the cell sections are
// coded afterwards, chunk by chunk in stream order through the decoder's own model, each tet
// predicted from the known neighbours the replay recorded on the level that made it, and added to
// the chunks as their fourth section.
#include <algorithm>
#include <stdexcept>

#include "decoder/cell_stage.h"
#include "decoder/model_base.h"
#include "encoder/encoding_coder.h"
#include "encoder/stages/stages.h"

namespace tetspray::stages {

namespace {

Tet sorted(Tet t) {
  std::sort(t.begin(), t.end());
  return t;
}

// For each final tet (decoder numbering), the input tet on the same four vertices (the input has
// no duplicate tets: check_input.cpp).
std::vector<uint32_t> tetOrigins(const EncodeState& s, const std::vector<Tet>& finalTets,
                                 const std::vector<uint32_t>& toInput) {
  std::vector<std::pair<Tet, uint32_t>> input(s.qm.tets.size());
  for (uint32_t i = 0; i < s.qm.tets.size(); ++i) input[i] = {sorted(s.qm.tets[i]), i};
  std::sort(input.begin(), input.end());
  std::vector<uint32_t> origin(finalTets.size());
  for (size_t t = 0; t < finalTets.size(); ++t) {
    const Tet& d = finalTets[t];
    const Tet key = sorted({toInput[d[0]], toInput[d[1]], toInput[d[2]], toInput[d[3]]});
    auto it = std::lower_bound(input.begin(), input.end(), std::make_pair(key, uint32_t(0)));
    if (it == input.end() || it->first != key)
      throw std::logic_error("tetspray encoder: a decoded tet is not an input tet");
    origin[t] = it->second;
  }
  return origin;
}

// What the shared cell model asks the encoder.
struct CellSource {
  const EncodeState& s;
  const LodsWritten& lods;
  const std::vector<uint32_t>& origin;

  unsigned neighbours(uint32_t t, uint32_t out[4]) const {
    if (t < s.base.tets.size()) return knownFaceNeighbours(s.base, t, out);
    std::copy(lods.neighbours[t].begin(), lods.neighbours[t].end(), out);
    return lods.neighbourCount[t];
  }
  int32_t label(size_t r, uint32_t t) const { return s.regions[r][origin[t]]; }
  int64_t value(size_t f, uint32_t t, unsigned k) const {
    return s.qcells[f][size_t(origin[t]) * s.cellComponents[f] + k];
  }
};

}  // namespace

void writeCells(EncodeState& s, LodsWritten& lods, const std::vector<uint32_t>& toInput) {
  const std::vector<uint32_t> origin = tetOrigins(s, lods.finalTets, toInput);
  CellModels models;
  models.regions.assign(s.regions.size(), LabelModel());
  size_t components = 0;
  for (uint8_t c : s.cellComponents) components += c;
  models.fields.assign(components, ValueModel());
  CellCosts costs;
  costs.regions.assign(s.regions.size(), 0);
  costs.fields.assign(s.qcells.size(), 0);
  std::vector<std::vector<int32_t>> labels(s.regions.size());
  std::vector<std::vector<uint16_t>> values(s.qcells.size());
  CellTarget target;
  target.tables = &s.regionTables;
  target.labels = &labels;
  target.values = &values;
  target.components = s.cellComponents;
  target.fieldMax = s.cellMax;
  CellSource src{s, lods, origin};
  // The tets [from, to) into coder c (the base's: after the label tables).
  auto code = [&](EncodingCoder& c, uint32_t from, uint32_t to, bool base) {
    std::vector<std::vector<int32_t>> tables = s.regionTables;
    if ((base && !codeLabelTables(c, models, costs, tables, uint32_t(s.qm.tets.size()))) ||
        !codeCells(c, models, costs, target, from, to, src))
      throw std::logic_error("tetspray encoder: the shared cell model refused the per-tet data");
  };
  // Version 6: the base's cell symbols follow its other symbols in its one section, and the LOD
  // chunks' cell sections continue one coder (encoder/encoding_coder.h). Before: a cell section
  // of its own in every chunk.
  const bool carry = format::carriedCoders(s.header.version);
  const uint32_t baseTets = uint32_t(s.base.tets.size());
  EncodingCoder base;
  if (carry) {  // the base's symbols again, on copies of the state they leave
    std::vector<Tet> tets = s.base.tets;
    canonicalBaseTets(tets);
    std::vector<GridPoint> q;
    std::vector<std::vector<uint16_t>> fields;
    codeBaseSymbols(s, base, tets, q, fields);
  }
  code(base, 0, baseTets, true);
  if (carry)
    setBaseSection(s, base.finish());
  else
    s.baseParts.sections.push_back(base.finish());
  CarriedSections carried;
  uint32_t from = baseTets;
  for (size_t k = 0; k < lods.parts.size(); ++k) {
    if (carry) {
      code(carried.coder(), from, lods.tetsAfter[k], false);
      carried.cut();
    } else {
      EncodingCoder own;
      code(own, from, lods.tetsAfter[k], false);
      lods.parts[k].sections.push_back(own.finish());
    }
    from = lods.tetsAfter[k];
  }
  if (carry) {
    std::vector<std::vector<uint8_t>> sections = carried.finish();
    for (size_t k = 0; k < lods.parts.size(); ++k)
      lods.parts[k].sections.push_back(std::move(sections[k]));
  }
  s.baseChunk.clear();
  putChunk(s.baseChunk, format::kChunkBase, partsPayload(s.baseParts));
  lods.chunks.clear();
  for (const ChunkParts& parts : lods.parts)
    putChunk(lods.chunks, format::kChunkLod, partsPayload(parts));
}

}  // namespace tetspray::stages
