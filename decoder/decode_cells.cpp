// Per-tet data of stream versions 2 to 6 (docs/FORMAT.md §13, header flag kFlagCellData): the
// header's cell descriptions, the cell sections of the BASE and LOD chunks (decoder/cell_stage.h),
// and the arrays handed out per level.
#include <cmath>

#include "decoder/decoder.h"
#include "decoder/stream_bytes.h"
#include "decoder/symbol_coder.h"

namespace tetspray {

namespace {

// The StreamSource of the cell stage: every value comes from the stream.
struct CellStreamSource {
  const RefineMesh& mesh;
  unsigned neighbours(uint32_t t, uint32_t out[4]) { return knownFaceNeighbours(mesh, t, out); }
  int32_t label(size_t, uint32_t) { return 0; }
  int64_t value(size_t, uint32_t, unsigned) { return 0; }
};

// A name of 1 .. 255 bytes, after its u8 length. False if the header ends first.
bool readName(const uint8_t* p, size_t& off, uint32_t headerBytes, std::string& name) {
  if (off + 1 > headerBytes) return false;
  const size_t len = p[off++];
  if (len == 0 || len > headerBytes - off) return false;
  name.assign(reinterpret_cast<const char*>(p + off), len);
  off += len;
  return true;
}

// A cell field description, laid out as a vertex field's (§3). Returns an error or "".
std::string readCellField(const uint8_t* p, size_t& off, uint32_t headerBytes,
                          format::FieldInfo& f) {
  if (!readName(p, off, headerBytes, f.name) || off + 2 > headerBytes)
    return "cell field description cut short";
  f.components = p[off++];
  f.bits = p[off++];
  if ((f.components != 1 && f.components != 3) || f.bits < 1 || f.bits > format::kMaxFieldBits)
    return "a cell field has an unsupported layout";
  if (8u * f.components > headerBytes - off) return "cell field range cut short";
  for (unsigned c = 0; c < f.components; ++c) {
    f.min.push_back(leFloat(p + off));
    f.max.push_back(leFloat(p + off + 4));
    off += 8;
    if (!std::isfinite(f.min.back()) || !std::isfinite(f.max.back()) ||
        !(f.min.back() <= f.max.back()))
      return "bad cell field range";
  }
  return "";
}

}  // namespace

bool Decoder::parseCellDescriptions(const uint8_t* p, size_t& off, uint32_t headerBytes,
                                    format::Header& h) {
  if (off + 2 > headerBytes) return fail(DecodeError::BadHeader, "cell descriptions cut short");
  const unsigned regions = p[off++], fields = p[off++];
  if (regions > format::kMaxRegionSets || fields > format::kMaxCellFields || regions + fields == 0)
    return fail(DecodeError::BadHeader, std::to_string(regions) + " region sets and " +
                                            std::to_string(fields) +
                                            " cell fields: 1 to 8 of each, and not none");
  for (unsigned i = 0; i < regions; ++i) {
    std::string name;
    if (!readName(p, off, headerBytes, name))
      return fail(DecodeError::BadHeader, "region set name cut short");
    h.regionSets.push_back(std::move(name));
  }
  for (unsigned i = 0; i < fields; ++i) {
    format::FieldInfo f;
    const std::string problem = readCellField(p, off, headerBytes, f);
    if (!problem.empty()) return fail(DecodeError::BadHeader, problem);
    h.cellFields.push_back(std::move(f));
  }
  return true;
}

// The models, counters and arrays of the per-tet data, sized once the header is known.
void Decoder::prepareCells() {
  const size_t regions = header_.regionSets.size(), fields = header_.cellFields.size();
  size_t components = 0;
  cellComponents_.clear();
  cellMax_.clear();
  for (const format::FieldInfo& f : header_.cellFields) {
    components += f.components;
    cellComponents_.push_back(f.components);
    cellMax_.push_back(uint32_t((1u << f.bits) - 1));
  }
  cellModels_.regions.assign(regions, LabelModel());
  cellModels_.fields.assign(components, ValueModel());
  stats_.cellCosts.regions.assign(regions, 0);
  stats_.cellCosts.fields.assign(fields, 0);
  regionTables_.assign(regions, {});
  regionLabels_.assign(regions, {});
  qcells_.assign(fields, {});
  cellCache_.assign(fields, {});
}

// The cell section of a chunk: in the BASE chunk the label tables, then the data of the tets
// from `from` to the end of the level. The tets are known valid (checked before this is called).
// Version 6: the LOD chunks' cell sections continue one coder (§12.8), and the base's cell
// symbols follow its other symbols in coder `merged` (s and bytes unused).
bool Decoder::decodeCells(const uint8_t* s, uint32_t bytes, uint32_t from, bool base,
                          DecodingCoder* merged) {
  const bool carried = !base && format::carriedCoders(header_.version);
  DecodingCoder own(s, bytes, symbolCosts_);
  if (carried) cellCoder_.hand(own, s, bytes);
  DecodingCoder& c = merged ? *merged : own;
  if (base && !codeLabelTables(c, cellModels_, stats_.cellCosts, regionTables_, header_.tets))
    return fail(DecodeError::BadChunk, "a region set's label table is invalid or cut short");
  CellTarget t;
  t.tables = &regionTables_;
  t.labels = &regionLabels_;
  t.values = &qcells_;
  t.components = cellComponents_;
  t.fieldMax = cellMax_;
  CellStreamSource src{mesh_};
  const uint32_t to = uint32_t(mesh_.tets.size());
  if (!codeCells(c, cellModels_, stats_.cellCosts, t, from, to, src) || !c.ok())
    return fail(DecodeError::BadChunk,
                "the cell section is cut short or codes a label or value out of range");
  if (carried) cellCoder_.keep(c);
  if (!merged) stats_.cellBytes += bytes;
  return true;
}

void Decoder::truncateCells(size_t tets) {
  for (auto& l : regionLabels_)
    if (l.size() > tets) l.resize(tets);
  for (size_t f = 0; f < qcells_.size(); ++f) {
    const uint64_t keep = uint64_t(tets) * cellComponents_[f];  // 64 bits: size_t may have 32
    if (qcells_[f].size() > keep) qcells_[f].resize(size_t(keep));
  }
}

const std::vector<int32_t>& Decoder::regionLabels(size_t i) const {
  static const std::vector<int32_t> empty;
  return i < regionLabels_.size() ? regionLabels_[i] : empty;
}

const std::vector<float>& Decoder::cellFieldValues(size_t i) {
  static const std::vector<float> empty;
  if (i >= qcells_.size() || i >= cellCache_.size()) return empty;
  // Tets keep their values from level to level: only the new tets' are dequantized.
  format::extendDequantized(cellCache_[i], qcells_[i], header_.cellFields[i]);
  return cellCache_[i];
}

}  // namespace tetspray
