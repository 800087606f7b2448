// Stage 6: the BASE chunk (docs/FORMAT.md §4.1), plain in paper mode, through the shared model
// (decoder/base_stage.h) in default mode. Either way it leaves the decoder's base mesh in the
// state for the LOD writer to replay from.
#include <stdexcept>

#include "decoder/base_stage.h"
#include "encoder/bit_writer.h"
#include "encoder/encoding_coder.h"
#include "encoder/stages/stages.h"

namespace tetspray::stages {

namespace {

// The true values, in the decoder's numbering, for the shared model to code.
struct BaseSource {
  const EncodeState& s;
  GridPoint position(uint32_t i) const {
    const auto& p = s.qm.q[s.toInput[i]];
    return {uint32_t(p[0]), uint32_t(p[1]), uint32_t(p[2])};
  }
  int64_t field(uint32_t i, size_t f, unsigned k) const {
    return s.qf[f][size_t(s.toInput[i]) * s.fieldComponents[f] + k];
  }
};

std::vector<Tet> baseTetsInDecoderNumbers(const EncodeState& s) {
  std::vector<Tet> tets;
  tets.reserve(s.simplified.baseTets.size());
  for (const Tet& t : s.simplified.baseTets)
    tets.push_back({s.toDecoder[t[0]], s.toDecoder[t[1]], s.toDecoder[t[2]], s.toDecoder[t[3]]});
  return tets;
}

std::string paperBase(EncodeState& s) {
  const uint32_t bv = uint32_t(s.toInput.size());
  const BaseSource src{s};
  BitWriter conn, geom, fld;
  const unsigned ib = bitsFor(bv);
  for (const Tet& t : s.base.tets)
    for (uint32_t x : t) conn.bits(x, ib);
  s.baseQ.resize(bv);
  for (uint32_t v = 0; v < bv; ++v) {
    s.baseQ[v] = src.position(v);
    for (int k = 0; k < 3; ++k) geom.bits(s.baseQ[v][k], s.header.coordBits);
  }
  s.baseFields.assign(s.qf.size(), {});
  for (uint32_t v = 0; v < bv; ++v)
    for (size_t f = 0; f < s.qf.size(); ++f)
      for (unsigned k = 0; k < s.fieldComponents[f]; ++k) {
        const uint16_t x = uint16_t(src.field(v, f, k));
        fld.bits(x, s.header.fields[f].bits);
        s.baseFields[f].push_back(x);
      }
  return sectionsPayload({bv, uint32_t(s.base.tets.size())},
                         {&conn.bytes(), &geom.bytes(), &fld.bytes()});
}

std::string modelledBase(EncodeState& s) {
  canonicalBaseTets(s.base.tets);
  EncodingCoder coder;  // connectivity, geometry and fields in one section (§4.1)
  codeBaseSymbols(s, coder, s.base.tets, s.baseQ, s.baseFields);
  s.baseParts = {{uint32_t(s.toInput.size()), uint32_t(s.base.tets.size())}, {{}}, true};
  setBaseSection(s, coder.finish());
  return partsPayload(s.baseParts);
}

}  // namespace

void codeBaseSymbols(const EncodeState& s, EncodingCoder& coder, std::vector<Tet>& tets,
                     std::vector<GridPoint>& q, std::vector<std::vector<uint16_t>>& fields) {
  const uint32_t bv = uint32_t(s.toInput.size());
  BaseModels models;
  models.extremes = s.header.version >= 4;
  size_t components = 0;
  for (uint8_t c : s.fieldComponents) components += c;
  models.fields.assign(components, ValueModel());
  BaseCosts costs;
  costs.fields.assign(s.qf.size(), 0);
  BaseSource src{s};
  uint32_t grid[3];
  for (int k = 0; k < 3; ++k)
    grid[k] = s.header.bboxMax[k] > s.header.bboxMin[k] ? (1u << s.header.coordBits) - 1 : 0;
  const BaseFailure f =
      codeBase(coder, coder, coder, models, costs, bv, uint32_t(tets.size()), tets, q, fields,
               s.fieldComponents, s.fieldMax, grid, src);
  if (f != BaseFailure::None) throw std::logic_error("tetspray encoder: the base mesh is invalid");
}

// A base of very regular tets may code in less than a byte per kMaxNewTetsPerChunkByte tets, the
// decoder's bound: the section is padded with zero bytes, which the decoder never reads.
void setBaseSection(EncodeState& s, std::vector<uint8_t> bytes) {
  const uint32_t bv = s.baseParts.counts[0], tets = s.baseParts.counts[1];
  const size_t payload =
      (tets + format::kMaxNewTetsPerChunkByte - 1) / format::kMaxNewTetsPerChunkByte;
  const size_t other = varintBytes(bv) + varintBytes(tets);
  if (payload > other + bytes.size()) bytes.resize(payload - other, 0);
  s.baseParts.sections.assign(1, std::move(bytes));
}

void writeBase(bool paper, EncodeState& s) {
  s.base.tets = baseTetsInDecoderNumbers(s);
  const std::string payload = paper ? paperBase(s) : modelledBase(s);
  if (!s.base.rebuildIncidence(uint32_t(s.toInput.size())))
    throw std::logic_error("tetspray encoder: bad base mesh");
  s.baseChunk.clear();
  putChunk(s.baseChunk, format::kChunkBase, payload);
}

}  // namespace tetspray::stages
