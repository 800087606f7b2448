// Stage 8: the header (docs/FORMAT.md §3), written last now that the stream length is known, the
// PERMUTATION chunk, and the chunk framing the other writers share.
#include <stdexcept>

#include "encoder/bit_writer.h"
#include "encoder/stages/stages.h"

namespace tetspray::stages {

// Version 6 (docs/FORMAT.md §4): the payload length as a varint; the type is the chunk's place.
void putChunk(std::string& out, uint8_t type, const std::string& payload) {
  if (format::kVersion >= 6) {
    putVarint(out, uint32_t(payload.size()));
  } else {
    putU32(out, uint32_t(payload.size()));
    putU8(out, type);
  }
  out += payload;
}

// A BASE or LOD payload: its counts, the three section lengths, then the sections.
std::string sectionsPayload(const std::vector<uint32_t>& counts,
                            const std::vector<const std::vector<uint8_t>*>& sections) {
  std::string payload;
  for (uint32_t c : counts) putU32(payload, c);
  for (const auto* w : sections) putU32(payload, uint32_t(w->size()));
  for (const auto* w : sections) putBytes(payload, *w);
  return payload;
}

std::string partsPayload(const ChunkParts& parts) {
  if (parts.compact) {
    std::string payload;
    for (uint32_t c : parts.counts) putVarint(payload, c);
    for (size_t k = 0; k + 1 < parts.sections.size(); ++k)
      putVarint(payload, uint32_t(parts.sections[k].size()));
    for (const auto& x : parts.sections) putBytes(payload, x);
    return payload;
  }
  std::vector<const std::vector<uint8_t>*> sections;
  for (const auto& x : parts.sections) sections.push_back(&x);
  return sectionsPayload(parts.counts, sections);
}

namespace {

void fieldDescription(std::string& out, const format::FieldInfo& f) {
  putU8(out, uint8_t(f.name.size()));
  out += f.name;
  putU8(out, f.components);
  putU8(out, f.bits);
  for (unsigned c = 0; c < f.components; ++c) {
    putF32(out, f.min[c]);
    putF32(out, f.max[c]);
  }
}

// The field descriptions, then with kFlagCellData the cell descriptions (docs/FORMAT.md §13.1).
std::string fieldDescriptions(const format::Header& h) {
  std::string out;
  for (const auto& f : h.fields) fieldDescription(out, f);
  if (!(h.flags & format::kFlagCellData)) return out;
  putU8(out, uint8_t(h.regionSets.size()));
  putU8(out, uint8_t(h.cellFields.size()));
  for (const std::string& name : h.regionSets) {
    putU8(out, uint8_t(name.size()));
    out += name;
  }
  for (const auto& f : h.cellFields) fieldDescription(out, f);
  return out;
}

std::string permutationChunk(const std::vector<uint32_t>& toInput) {
  const uint32_t nv = uint32_t(toInput.size());
  BitWriter perm;
  const unsigned b = bitsFor(nv);
  for (uint32_t v = 0; v < nv; ++v) perm.bits(toInput[v], b);
  std::string payload, out;
  putBytes(payload, perm.bytes());
  putChunk(out, format::kChunkPermutation, payload);
  return out;
}

}  // namespace

std::string writeStream(const EncodeState& s, const std::string& lods,
                        const std::vector<uint32_t>& toInput, bool keepOrder) {
  const format::Header& h = s.header;
  const std::string fields = fieldDescriptions(h);
  const std::string perm = keepOrder ? permutationChunk(toInput) : std::string();
  // Version 5's header (docs/FORMAT.md §3): the stream length, a varint, counts the header, whose
  // length depends on that varint's: two rounds settle it.
  const uint64_t body = uint64_t(s.baseChunk.size()) + lods.size() + perm.size();
  std::string counts;
  putVarint(counts, h.vertices);
  putVarint(counts, h.tets);
  putVarint(counts, h.lods);
  const size_t rest = counts.size() + 2 + 24 + fields.size();
  uint64_t streamBytes = format::kCompactHeaderVarintsAt + 1 + rest + body;
  for (int round = 0; round < 2; ++round)
    streamBytes = format::kCompactHeaderVarintsAt + varint64Bytes(streamBytes) + rest + body;
  const uint32_t headerBytes = uint32_t(streamBytes - body);
  std::string out;
  out.append(reinterpret_cast<const char*>(format::kMagic), 4);
  putU16(out, format::kVersion);
  putU16(out, h.flags);
  putU32(out, headerBytes);
  putU16(out, 0);  // the header check, below
  putVarint64(out, streamBytes);
  out += counts;
  putU8(out, h.coordBits);
  putU8(out, uint8_t(h.fields.size()));
  // f32 (version 3): quantizePositions put the grid's corners on float values.
  for (int k = 0; k < 3; ++k) putF32(out, float(h.bboxMin[k]));
  for (int k = 0; k < 3; ++k) putF32(out, float(h.bboxMax[k]));
  out += fields;
  if (out.size() != headerBytes) throw std::logic_error("tetspray encoder: header length");
  const size_t at = format::headerCheckAt(format::kVersion);
  const uint16_t check =
      format::headerCheck(reinterpret_cast<const uint8_t*>(out.data()), out.size(), at);
  out[at] = char(check & 0xFF);
  out[at + 1] = char(check >> 8);
  out += s.baseChunk;
  out += lods;
  out += perm;
  return out;
}

}  // namespace tetspray::stages
