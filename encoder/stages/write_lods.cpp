// Stage 7: one LOD chunk per batch of collapses, coarsest batch first (the paper's Algorithm 1
// pops the code stack). The encoder replays every split exactly as the decoder will: in default
// mode through the very code the decoder runs (decoder/lod_stage.h), given the simplifier's
// answers; in paper mode with version 1's fixed-length codes and plain positions.
#include <algorithm>
#include <stdexcept>

#include "decoder/cell_stage.h"
#include "decoder/lod_stage.h"
#include "encoder/bit_writer.h"
#include "encoder/encoding_coder.h"
#include "encoder/stages/stages.h"
#include "encoder/walk_code.h"

namespace tetspray::stages {

namespace {

// The replay's state: the decoder's mesh, positions and fields, growing split by split.
struct Replay {
  RefineMesh mesh;
  std::vector<GridPoint> q;
  std::vector<std::vector<uint16_t>> fields;
  std::vector<uint32_t>* toInput = nullptr;
  std::vector<uint32_t> toDecoder;
  // The collapse each decoder vertex undoes in the batch being written, kNone for most: an
  // array rather than a map, since every vertex of the level is asked about.
  std::vector<uint32_t> byKeep;

  void markKeeps(const std::vector<Collapse>& batch) {
    byKeep.assign(mesh.vertexCount(), kNone);
    for (uint32_t i = 0; i < batch.size(); ++i) byKeep[toDecoder[batch[i].keep]] = i;
  }
  uint32_t collapseAt(uint32_t v) const { return v < byKeep.size() ? byKeep[v] : kNone; }
};

GridPoint inputPosition(const EncodeState& s, uint32_t input) {
  const auto& p = s.qm.q[input];
  return {uint32_t(p[0]), uint32_t(p[1]), uint32_t(p[2])};
}

// What the shared LOD model asks the encoder (decoder/lod_stage.h): the simplifier's answers for
// one batch, in the decoder's numbering.
struct BatchSource {
  const EncodeState& s;
  const std::vector<Collapse>& batch;
  Replay& r;
  uint32_t current = kNone;  // the collapse being undone
  Walk truth;

  uint32_t marked(uint32_t v) {
    current = r.collapseAt(v);
    return current != kNone;
  }
  const Walk* walk(uint32_t v, const Link& link) {
    walkFor(link, batch[current], *r.toInput, r.toDecoder, truth);
    (void)v;
    return &truth;
  }
  GridPoint position(uint32_t) const { return inputPosition(s, batch[current].removed); }
  int64_t field(uint32_t, size_t f, unsigned k) const {
    return s.qf[f][size_t(batch[current].removed) * s.fieldComponents[f] + k];
  }
  void split(uint32_t, uint32_t created) {
    r.toDecoder[batch[current].removed] = created;
    r.toInput->push_back(batch[current].removed);
  }
};

// Pads the coded section with zero bytes (the decoder never reads them) to the decoder's
// minimums: a byte per kMarksPerByte vertices visited, and a payload byte per
// kMaxNewTetsPerChunkByte new tets. Real meshes need neither; a step of few splits on a large
// level, or of very long walks, may.
void padToLimits(std::vector<uint8_t>& conn, uint32_t visited, uint64_t newTets,
                 size_t otherPayloadBytes) {
  size_t minimum = (uint64_t(visited) + format::kMarksPerByte - 1) / format::kMarksPerByte;
  const uint64_t payload =
      (newTets + format::kMaxNewTetsPerChunkByte - 1) / format::kMaxNewTetsPerChunkByte;
  if (payload > otherPayloadBytes) minimum = std::max<size_t>(minimum, payload - otherPayloadBytes);
  if (conn.size() < minimum) conn.resize(minimum, 0);
}

// The chunk's section padded to the decoder's minimums (padToLimits).
void padLod(ChunkParts& parts) {
  padToLimits(parts.sections[0], parts.verticesBefore, parts.counts[1],
              varintBytes(parts.counts[0]) + varintBytes(parts.counts[1]));
}

// `carried`: version 6's coder that runs through every LOD chunk (the section is cut from it at
// the end, writeLods); null: the chunk's own, flushed here.
ChunkParts modelledLod(const EncodeState& s, const std::vector<Collapse>& batch, Replay& r,
                       LodModels& models, uint32_t step, bool geometryFirst, LodCosts& costs,
                       Link& link, Walk& walk, lod_detail::Scratch& scratch,
                       CarriedSections* carried) {
  BatchSource src{s, batch, r, kNone, {}};
  r.markKeeps(batch);
  LodTarget t;
  t.mesh = &r.mesh;
  t.q = &r.q;
  t.fields = &r.fields;
  t.fieldComponents = s.fieldComponents;
  t.fieldMax = s.fieldMax;
  for (int k = 0; k < 3; ++k)
    t.gridMax[k] = s.header.bboxMax[k] > s.header.bboxMin[k] ? (1u << s.header.coordBits) - 1 : 0;
  t.gridBits = s.header.coordBits;
  t.geometryFirst = geometryFirst;
  t.starPredictors = s.header.version >= 4;
  t.version5 = s.header.version >= 5;
  t.step = step;
  const uint32_t v0 = r.mesh.vertexCount();
  const size_t tetsBefore = r.mesh.tets.size();
  uint64_t tetsAfter = r.mesh.tets.size();
  for (const Collapse& c : batch) tetsAfter += c.cut.size();
  // One coder for connectivity, geometry and fields, in the order the step codes them (§4.2).
  EncodingCoder own;
  EncodingCoder& coder = carried ? carried->coder() : own;
  const LodOutcome o = codeLod(coder, coder, coder, models, t, costs, link, walk, scratch, src,
                               uint32_t(batch.size()), tetsAfter);
  if (o.failure != LodFailure::None)
    throw std::logic_error("tetspray encoder: the shared LOD model refused a split of vertex " +
                           std::to_string((*r.toInput)[o.vertex]) + " (failure " +
                           std::to_string(int(o.failure)) + "; please report)");
  const uint32_t newTets = uint32_t(r.mesh.tets.size() - tetsBefore);
  ChunkParts parts{{uint32_t(batch.size()), newTets}, {{}}, true};
  if (carried)
    carried->cut();
  else
    parts.sections[0] = coder.finish();
  parts.verticesBefore = v0;
  if (!carried) padLod(parts);
  return parts;
}

// The known face neighbours of the step's new tets on the level it completes, which is where the
// decoder looks for them (decoder/cell_stage.h).
void recordNeighbours(const RefineMesh& mesh, size_t from, LodsWritten& out) {
  out.neighbours.resize(mesh.tets.size());
  out.neighbourCount.resize(mesh.tets.size());
  for (size_t t = from; t < mesh.tets.size(); ++t)
    out.neighbourCount[t] =
        uint8_t(knownFaceNeighbours(mesh, uint32_t(t), out.neighbours[t].data()));
}

ChunkParts paperLod(const EncodeState& s, const std::vector<Collapse>& batch, Replay& r,
                    Link& link) {
  r.markKeeps(batch);
  const WalkCoding coding;  // fixed-length codes, the paper's candidate sets
  const uint32_t v0 = r.mesh.vertexCount();
  BitWriter conn, geom, fld;
  for (uint32_t v = 0; v < v0; ++v) {
    const uint32_t at = r.collapseAt(v);
    conn.bit(at != kNone);
    if (at == kNone) continue;
    const Collapse& c = batch[at];
    if (!buildLink(r.mesh, v, link))
      throw std::runtime_error("vertex " + std::to_string((*r.toInput)[v]) +
                               " (0-based): its link is not a 2-manifold after simplifying "
                               "(tetspray encoder bug, please report)");
    Walk walk;
    walkFor(link, c, *r.toInput, r.toDecoder, walk);
    writeWalk(conn, link, coding, walk);
    if (!applySplit(r.mesh, v, link, walk))
      throw std::logic_error("tetspray encoder: split failed");
    r.toDecoder[c.removed] = uint32_t(r.toInput->size());
    r.toInput->push_back(c.removed);
    const GridPoint p = inputPosition(s, c.removed);
    r.q.push_back(p);
    for (int k = 0; k < 3; ++k) geom.bits(p[k], s.header.coordBits);
  }
  // Fields after all positions, in split order (docs/FORMAT.md §4.2).
  for (uint32_t i = v0; i < r.mesh.vertexCount(); ++i)
    for (size_t f = 0; f < s.qf.size(); ++f)
      for (unsigned k = 0; k < s.fieldComponents[f]; ++k)
        fld.bits(s.qf[f][size_t((*r.toInput)[i]) * s.fieldComponents[f] + k],
                 s.header.fields[f].bits);
  if (r.mesh.vertexCount() - v0 != batch.size())
    throw std::logic_error("tetspray encoder: lost a split");
  return {{uint32_t(batch.size()), r.mesh.vertexCount(), uint32_t(r.mesh.tets.size())},
          {conn.bytes(), geom.bytes(), fld.bytes()}};
}

}  // namespace

LodsWritten writeLods(bool paper, bool geometryFirst, const EncodeState& s,
                      std::vector<uint32_t>& toInput) {
  toInput = s.toInput;
  Replay r;
  r.mesh = s.base;
  r.q = s.baseQ;
  r.fields = s.baseFields;
  r.toInput = &toInput;
  // The replay ends at the input mesh: room for all of it at once, rather than growing into it.
  r.mesh.tets.reserve(s.qm.tets.size());
  r.mesh.vertexTets.reserve(s.qm.q.size());
  r.q.reserve(s.qm.q.size());
  toInput.reserve(s.qm.q.size());
  r.toDecoder = s.toDecoder;
  LodModels models;
  size_t components = 0;
  for (uint8_t c : s.fieldComponents) components += c;
  models.fields.assign(components, ValueModel());
  LodCosts costs;
  costs.fields.assign(s.qf.size(), 0);
  Link link;
  Walk walk;
  lod_detail::Scratch scratch;
  LodsWritten out;
  const bool carry = !paper && format::carriedCoders(s.header.version);
  CarriedSections carried;
  const auto& batches = s.simplified.batches;
  for (size_t b = batches.size(), step = 1; b-- > 0; ++step) {
    const size_t tetsBefore = r.mesh.tets.size();
    ChunkParts parts = paper ? paperLod(s, batches[b], r, link)
                             : modelledLod(s, batches[b], r, models, uint32_t(step), geometryFirst,
                                           costs, link, walk, scratch, carry ? &carried : nullptr);
    out.parts.push_back(std::move(parts));
    out.splits += batches[b].size();
    if (s.cells) recordNeighbours(r.mesh, tetsBefore, out);
    out.tetsAfter.push_back(uint32_t(r.mesh.tets.size()));
  }
  if (r.mesh.vertexCount() != s.qm.q.size() || r.mesh.tets.size() != s.qm.tets.size())
    throw std::logic_error("tetspray encoder: the replay does not end at the input mesh");
  if (carry) {
    std::vector<std::vector<uint8_t>> sections = carried.finish();
    for (size_t k = 0; k < out.parts.size(); ++k) {
      out.parts[k].sections[0] = std::move(sections[k]);
      padLod(out.parts[k]);
    }
  }
  for (const ChunkParts& parts : out.parts) putChunk(out.chunks, format::kChunkLod, partsPayload(parts));
  if (s.cells) out.finalTets = r.mesh.tets;
  return out;
}

}  // namespace tetspray::stages
