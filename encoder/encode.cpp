// Writes .spray streams. The encoder replays every vertex split exactly as the decoder will
// (decoder/refine.h), so the link orderings and the vertex numbering it codes against are the
// decoder's own; simplification (simplify.cpp) runs on the input's numbering.
#include "encoder/encode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <unordered_map>

#include "decoder/format.h"
#include "decoder/level_check.h"
#include "decoder/refine.h"
#include "encoder/bit_writer.h"
#include "encoder/io/quote.h"
#include "encoder/quantize.h"
#include "encoder/simplify.h"
#include "encoder/walk_code.h"

namespace tetspray {

void putF32(std::string& s, float v) {
  uint32_t u;
  std::memcpy(&u, &v, 4);
  putU32(s, u);
}
void putF64(std::string& s, double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  putU64(s, u);
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

uint32_t zigzag(int32_t v) {
  return (uint32_t(v) << 1) ^ uint32_t(v >> 31);
}

// The walk for a collapse: the link's cut edges, directed so that the removed vertex's side is on
// their left (see Walk in decoder/refine.h), chained from start to end.
Walk walkFor(const Link& link, const Collapse& c, const std::vector<uint32_t>& toInput) {
  const uint32_t d = link.size();
  std::vector<uint32_t> orig(d);
  for (uint32_t i = 0; i < d; ++i) orig[i] = toInput[link.verts[i]];
  std::vector<uint8_t> removedSide(link.tris.size(), 0);
  for (size_t t = 0; t < link.tris.size(); ++t) {
    Tri k{orig[link.tris[t][0]], orig[link.tris[t][1]], orig[link.tris[t][2]]};
    std::sort(k.begin(), k.end());
    removedSide[t] = std::binary_search(c.removedSide.begin(), c.removedSide.end(), k);
  }
  std::vector<uint32_t> next(d, kNone), prev(d, kNone);
  size_t found = 0;
  for (uint32_t a = 0; a < d; ++a)
    for (uint32_t i = link.nbrStart[a]; i < link.nbrStart[a + 1]; ++i) {
      const uint32_t b = link.nbrs[i];
      if (b < a) continue;
      Edge e{std::min(orig[a], orig[b]), std::max(orig[a], orig[b])};
      if (!std::binary_search(c.cut.begin(), c.cut.end(), e)) continue;
      ++found;
      const uint32_t left = link.triangleWith(a, b), right = link.triangleWith(b, a);
      bool forward;
      if (left != kNone && removedSide[left])
        forward = true;
      else if (right != kNone && removedSide[right])
        forward = false;
      else
        forward = left == kNone;  // the removed side is empty: leave the outside on the left
      const uint32_t x = forward ? a : b, y = forward ? b : a;
      if (next[x] != kNone || prev[y] != kNone)
        throw std::logic_error("tetspray encoder: the skirt is not a simple walk");
      next[x] = y;
      prev[y] = x;
    }
  if (found != c.cut.size() || found == 0)
    throw std::logic_error("tetspray encoder: skirt edges missing from the link");
  Walk w;
  w.onWalk.assign(d, 0);
  uint32_t start = kNone;
  for (uint32_t i = 0; i < d && start == kNone; ++i)
    if (next[i] != kNone && prev[i] == kNone) start = i;
  w.open = start != kNone;
  if (!w.open)
    for (uint32_t i = 0; i < d && start == kNone; ++i)
      if (next[i] != kNone) start = i;
  for (uint32_t x = start;;) {
    w.push(x);
    x = next[x];
    if (x == kNone || x == start) break;
    if (w.verts.size() > d) throw std::logic_error("tetspray encoder: skirt walk loops");
  }
  if ((w.open ? w.verts.size() - 1 : w.verts.size()) != found)
    throw std::logic_error("tetspray encoder: the skirt is not one walk");
  return w;
}

// A BASE or LOD payload: its counts, the three section lengths, then the sections.
std::string sectionsPayload(std::initializer_list<uint32_t> counts, const BitWriter& conn,
                            const BitWriter& geom, const BitWriter& fields) {
  std::string payload;
  for (uint32_t c : counts) putU32(payload, c);
  for (const BitWriter* w : {&conn, &geom, &fields}) putU32(payload, uint32_t(w->bytes().size()));
  for (const BitWriter* w : {&conn, &geom, &fields}) putBytes(payload, w->bytes());
  return payload;
}

void putChunk(std::string& out, uint8_t type, const std::string& payload) {
  putU32(out, uint32_t(payload.size()));
  putU8(out, type);
  out += payload;
}

}  // namespace

std::string encodeMesh(const TetMesh& mesh, const EncodeOptions& opt, EncodeReport* report) {
  const auto t0 = Clock::now();
  if (opt.coordBits < format::kMinCoordBits || opt.coordBits > format::kMaxCoordBits)
    throw std::runtime_error("--bits must be between 8 and 24");
  const uint32_t nv = uint32_t(mesh.vertexCount());
  if (mesh.vertexCount() < 4 || mesh.tets.empty())
    throw std::runtime_error("the mesh has no tets to encode");
  if (mesh.vertexCount() >= (1u << 31) || mesh.tets.size() >= (1u << 31))
    throw std::runtime_error("the mesh is too large for stream version 1");
  const ValidationReport vr = validate(mesh, 1);
  for (Problem p : {Problem::IndexOutOfRange, Problem::RepeatedVertex, Problem::NegativeOrientation,
                    Problem::UnreferencedVertex, Problem::NonFiniteCoordinate,
                    Problem::FieldSizeMismatch, Problem::DuplicateTet, Problem::NonManifoldFace})
    if (vr.count(p)) {
      std::string where;
      for (const Finding& f : vr.findings)
        if (f.problem == p) where = f.message;
      throw std::runtime_error(std::string("cannot encode a mesh with a ") + problemName(p) + " (" +
                               where + ")");
    }
  // What the decoder checks of every level (decoder/level_check.h) must hold of the input: two
  // tets on the same side of a face overlap, and no level could show them.
  const std::string faces = checkManifoldFaces(mesh.tets);
  if (!faces.empty()) throw std::runtime_error("cannot encode this mesh: " + faces);
  for (const Field& f : mesh.fields)
    if (f.name.empty() || f.name.size() > 255 || (f.components != 1 && f.components != 3))
      throw std::runtime_error("field " + io::quoted(f.name) +
                               ": only 1- or 3-component fields with 1..255 byte names");
  if (mesh.fields.size() > 255) throw std::runtime_error("at most 255 fields");

  // Quantize positions in the bounding box; the decoder's coordinates are these.
  format::Header h;
  h.flags =
      (opt.paper ? format::kFlagPaperCodes : 0) | (opt.keepOrder ? format::kFlagPermutation : 0);
  h.coordBits = uint8_t(opt.coordBits);
  const Quantization quant = quantizePositions(mesh, opt.coordBits);
  for (int k = 0; k < 3; ++k) {
    h.bboxMin[k] = quant.lo[k];
    h.bboxMax[k] = quant.hi[k];
  }
  QuantizedMesh qm;
  qm.q = quant.q;
  qm.tets = mesh.tets;
  EncodeReport rep;
  rep.degenerateAfterQuantization = quant.flatAfterRounding;
  rep.verticesMovedByQuantization = quant.verticesMoved;

  // Fields: 16 bits per component in the component's range.
  std::vector<std::vector<uint16_t>> qf(mesh.fields.size());
  for (size_t i = 0; i < mesh.fields.size(); ++i) {
    const Field& f = mesh.fields[i];
    format::FieldInfo info;
    info.name = f.name;
    info.components = uint8_t(f.components);
    info.min.assign(f.components, INFINITY);
    info.max.assign(f.components, -INFINITY);
    for (size_t j = 0; j < f.values.size(); ++j) {
      const int c = int(j % f.components);
      if (!std::isfinite(f.values[j]))
        throw std::runtime_error("field " + io::quoted(f.name) + " has a non-finite value");
      info.min[c] = std::min(info.min[c], f.values[j]);
      info.max[c] = std::max(info.max[c], f.values[j]);
    }
    qf[i].resize(f.values.size());
    for (size_t j = 0; j < f.values.size(); ++j) {
      const int c = int(j % f.components);
      const double range = double(info.max[c]) - info.min[c];
      qf[i][j] = range > 0
                     ? uint16_t(std::lround((double(f.values[j]) - info.min[c]) / range * 65535.0))
                     : 0;
    }
    h.fields.push_back(std::move(info));
  }

  // Simplify.
  SimplifyOptions so;
  so.paper = opt.paper;
  so.baseVertices = opt.baseVertices;
  if (opt.progress)
    so.progress = [&](uint32_t batch, uint32_t v, uint64_t t) {
      opt.progress(batch, v, t, since(t0));
    };
  SimplifyResult sr = simplify(qm, so);
  rep.simplifySeconds = since(t0);
  const auto t1 = Clock::now();

  // Decoder numbering: base vertices in input order, then each split's new vertex as created.
  std::vector<uint32_t> toInput = sr.baseVertices;
  std::vector<uint32_t> toDecoder(nv, kNone);
  for (uint32_t i = 0; i < toInput.size(); ++i) toDecoder[toInput[i]] = i;
  RefineMesh rm;
  rm.tets.reserve(mesh.tets.size());
  for (const Tet& t : sr.baseTets)
    rm.tets.push_back({toDecoder[t[0]], toDecoder[t[1]], toDecoder[t[2]], toDecoder[t[3]]});
  if (!rm.rebuildIncidence(uint32_t(toInput.size())))
    throw std::logic_error("tetspray encoder: bad base mesh");

  h.vertices = nv;
  h.tets = uint32_t(mesh.tets.size());
  h.lods = uint32_t(sr.batches.size());

  std::string body;
  {
    const uint32_t bv = uint32_t(toInput.size()), bt = uint32_t(rm.tets.size());
    BitWriter conn, geom, fld;
    const unsigned ib = bitsFor(bv);
    for (const Tet& t : rm.tets)
      for (uint32_t x : t) conn.bits(x, ib);
    for (uint32_t v = 0; v < bv; ++v)
      for (int k = 0; k < 3; ++k) geom.bits(uint32_t(qm.q[toInput[v]][k]), opt.coordBits);
    for (uint32_t v = 0; v < bv; ++v)
      for (size_t i = 0; i < qf.size(); ++i)
        for (int c = 0; c < mesh.fields[i].components; ++c)
          fld.bits(qf[i][size_t(toInput[v]) * mesh.fields[i].components + c], format::kFieldBits);
    putChunk(body, format::kChunkBase, sectionsPayload({bv, bt}, conn, geom, fld));
    rep.baseVertices = bv;
    rep.baseTets = bt;
  }

  // One LOD chunk per batch, coarsest batch first (Algorithm 1 pops the code stack).
  WalkCoding coding;
  coding.truncated = coding.pruneVisited = coding.openStartOnBorder = !opt.paper;
  Link link;
  for (size_t b = sr.batches.size(); b-- > 0;) {
    const std::vector<Collapse>& batch = sr.batches[b];
    std::unordered_map<uint32_t, uint32_t> byKeep;  // decoder vertex -> collapse
    for (uint32_t i = 0; i < batch.size(); ++i) byKeep[toDecoder[batch[i].keep]] = i;
    const uint32_t v0 = rm.vertexCount();
    BitWriter conn;
    std::vector<std::pair<uint32_t, uint32_t>> splits;  // (split vertex, collapse)
    for (uint32_t v = 0; v < v0; ++v) {
      auto it = byKeep.find(v);
      conn.bit(it != byKeep.end());
      if (it == byKeep.end()) continue;
      const Collapse& c = batch[it->second];
      // The simplifier never collapses onto a vertex whose link is not a sphere or disc, so this
      // is an encoder bug; still, say which vertex, in the input's numbering.
      if (!buildLink(rm, v, link))
        throw std::runtime_error("vertex " + std::to_string(toInput[v]) +
                                 " (0-based): its link is not a 2-manifold after simplifying "
                                 "(tetspray encoder bug, please report)");
      const Walk walk = walkFor(link, c, toInput);
      writeWalk(conn, link, coding, walk);
      if (!applySplit(rm, v, link, walk)) throw std::logic_error("tetspray encoder: split failed");
      toDecoder[c.removed] = uint32_t(toInput.size());
      toInput.push_back(c.removed);
      splits.push_back({v, it->second});
    }
    if (splits.size() != batch.size()) throw std::logic_error("tetspray encoder: lost a split");

    BitWriter geom, fld;
    if (opt.paper) {
      for (auto& [v, i] : splits)
        for (int k = 0; k < 3; ++k) geom.bits(uint32_t(qm.q[batch[i].removed][k]), opt.coordBits);
    } else {
      uint32_t maxZ[3] = {0, 0, 0};
      for (auto& [v, i] : splits)
        for (int k = 0; k < 3; ++k)
          maxZ[k] = std::max(maxZ[k], zigzag(qm.q[batch[i].removed][k] - qm.q[toInput[v]][k]));
      unsigned width[3];
      for (int k = 0; k < 3; ++k) {
        width[k] = bitsFor(uint64_t(maxZ[k]) + 1);
        geom.bits(width[k], 5);
      }
      for (auto& [v, i] : splits)
        for (int k = 0; k < 3; ++k)
          geom.bits(zigzag(qm.q[batch[i].removed][k] - qm.q[toInput[v]][k]), width[k]);
    }
    for (auto& [v, i] : splits)
      for (size_t f = 0; f < qf.size(); ++f)
        for (int c = 0; c < mesh.fields[f].components; ++c)
          fld.bits(qf[f][size_t(batch[i].removed) * mesh.fields[f].components + c],
                   format::kFieldBits);
    putChunk(body, format::kChunkLod,
             sectionsPayload({uint32_t(splits.size()), rm.vertexCount(), uint32_t(rm.tets.size())},
                             conn, geom, fld));
    rep.collapses += splits.size();
  }
  if (rm.vertexCount() != nv || rm.tets.size() != mesh.tets.size())
    throw std::logic_error("tetspray encoder: the replay does not end at the input mesh");

  if (opt.keepOrder) {
    BitWriter perm;
    const unsigned b = bitsFor(nv);
    for (uint32_t v = 0; v < nv; ++v) perm.bits(toInput[v], b);
    std::string payload;
    putBytes(payload, perm.bytes());
    putChunk(body, format::kChunkPermutation, payload);
  }

  // Header last, now that the stream length is known.
  std::string fieldsDesc;
  for (const auto& f : h.fields) {
    putU8(fieldsDesc, uint8_t(f.name.size()));
    fieldsDesc += f.name;
    putU8(fieldsDesc, f.components);
    putU8(fieldsDesc, format::kFieldBits);
    for (unsigned c = 0; c < f.components; ++c) {
      putF32(fieldsDesc, f.min[c]);
      putF32(fieldsDesc, f.max[c]);
    }
  }
  const uint32_t headerBytes = uint32_t(format::kFixedHeaderBytes + fieldsDesc.size());
  std::string out;
  out.append(reinterpret_cast<const char*>(format::kMagic), 4);
  putU16(out, format::kVersion);
  putU16(out, h.flags);
  putU32(out, headerBytes);
  putU64(out, uint64_t(headerBytes) + body.size());
  putU32(out, h.vertices);
  putU32(out, h.tets);
  putU32(out, h.lods);
  putU8(out, h.coordBits);
  putU8(out, uint8_t(h.fields.size()));
  putU16(out, 0);
  for (int k = 0; k < 3; ++k) putF64(out, h.bboxMin[k]);
  for (int k = 0; k < 3; ++k) putF64(out, h.bboxMax[k]);
  out += fieldsDesc;
  out += body;

  rep.lods = h.lods;
  rep.featureEdges = sr.featureEdges;
  rep.corners = sr.corners;
  rep.writeSeconds = since(t1);
  if (report) *report = rep;
  return out;
}

}  // namespace tetspray
