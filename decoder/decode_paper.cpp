// Paper mode (header flag 1, `--mode paper`): the base mesh and the LOD chunks with the paper's
// fixed-length codes and plain positions, as in stream version 1 (docs/FORMAT.md §4, §6.4, §7),
// so that the paper's Table 1 can be reproduced.
#include <algorithm>

#include "decoder/decoder.h"
#include "decoder/level_check.h"
#include "decoder/stream_bytes.h"

namespace tetspray {

bool Decoder::decodeBasePaper(const uint8_t* p, uint32_t size) {
  if (size < format::kBaseFixedBytes) return fail(DecodeError::BadChunk, "base chunk too short");
  const uint32_t nv = le32(p), nt = le32(p + 4);
  const uint32_t connBytes = le32(p + 8), geomBytes = le32(p + 12), fieldBytes = le32(p + 16);
  if (nv < 4 || nt < 1 || nv > header_.vertices || nt > header_.tets)
    return fail(DecodeError::BadChunk, "base mesh counts out of range");
  const unsigned ib = bitsFor(nv);
  uint64_t fieldBitsPerVertex = 0;
  for (const auto& f : header_.fields) fieldBitsPerVertex += uint64_t(f.components) * f.bits;
  if (connBytes != bytesForBits(uint64_t(nt) * 4 * ib) ||
      geomBytes != bytesForBits(uint64_t(nv) * 3 * header_.coordBits) ||
      fieldBytes != bytesForBits(uint64_t(nv) * fieldBitsPerVertex) ||
      uint64_t(connBytes) + geomBytes + fieldBytes + format::kBaseFixedBytes != size)
    return fail(DecodeError::BadChunk, "base chunk section sizes do not match its counts");

  const uint8_t* conn = p + format::kBaseFixedBytes;
  BitReader in(conn, connBytes);
  mesh_.tets.resize(nt);
  for (auto& t : mesh_.tets)
    for (auto& x : t) x = in.bits(ib);
  if (!mesh_.rebuildIncidence(nv)) {
    mesh_.tets.clear();
    mesh_.vertexTets.clear();
    return fail(DecodeError::BadBaseMesh, "a base tet names a vertex out of range or twice");
  }
  BitReader g(conn + connBytes, geomBytes);
  qpos_.resize(nv);
  for (auto& q : qpos_)
    for (auto& c : q) c = g.bits(header_.coordBits);
  for (const auto& q : qpos_)
    for (int k = 0; k < 3; ++k)
      if (q[k] > gridMax(k)) {
        mesh_.tets.clear();
        mesh_.vertexTets.clear();
        qpos_.clear();
        return fail(DecodeError::BadBaseMesh, "a base vertex lies outside the bounding box");
      }
  if (!checkBase()) return false;
  BitReader fr(conn + connBytes + geomBytes, fieldBytes);
  for (size_t i = 0; i < header_.fields.size(); ++i) {
    const unsigned comps = header_.fields[i].components;
    qfields_[i].resize(size_t(nv) * comps);
  }
  for (uint32_t v = 0; v < nv; ++v)
    for (size_t i = 0; i < header_.fields.size(); ++i)
      for (unsigned c = 0; c < header_.fields[i].components; ++c)
        qfields_[i][size_t(v) * header_.fields[i].components + c] =
            uint16_t(fr.bits(header_.fields[i].bits));
  stats_.baseTetBits = uint64_t(nt) * 4 * ib;
  stats_.baseVertices = nv;
  stats_.baseTets = nt;
  stats_.connectivityBytes += connBytes;
  stats_.geometryBytes += geomBytes;
  stats_.fieldBytes += fieldBytes;
  stats_.framingBytes += format::kBaseFixedBytes;
  levels_ = 1;
  invalidateCaches();
  return true;
}

bool Decoder::decodeLodPaper(const uint8_t* p, uint32_t size) {
  if (size < format::kLodFixedBytes) return fail(DecodeError::BadChunk, "LOD chunk too short");
  const uint32_t splits = le32(p), vAfter = le32(p + 4), tAfter = le32(p + 8);
  const uint32_t connBytes = le32(p + 12), geomBytes = le32(p + 16), fieldBytes = le32(p + 20);
  const uint32_t v0 = mesh_.vertexCount();
  const size_t t0 = mesh_.tets.size();
  if (splits < 1 || splits > v0 || uint64_t(vAfter) != uint64_t(v0) + splits ||
      vAfter > header_.vertices || tAfter > header_.tets || tAfter <= t0)
    return fail(DecodeError::BadChunk, "LOD chunk counts out of range");
  if (tAfter - t0 > format::kMaxNewTetsPerChunkByte * size)
    return fail(DecodeError::LimitExceeded, "a LOD chunk of " + std::to_string(size) +
                                                " bytes cannot add " + std::to_string(tAfter - t0) +
                                                " tets");
  if (uint64_t(connBytes) + geomBytes + fieldBytes + format::kLodFixedBytes != size)
    return fail(DecodeError::BadChunk, "LOD chunk section sizes do not add up");
  if (uint64_t(connBytes) * 8 < v0)
    return fail(DecodeError::BadChunk, "LOD chunk too short for its marking bits");
  uint64_t fieldBitsPerVertex = 0;
  for (const auto& f : header_.fields) fieldBitsPerVertex += uint64_t(f.components) * f.bits;
  if (fieldBytes != bytesForBits(uint64_t(splits) * fieldBitsPerVertex))
    return fail(DecodeError::BadChunk, "LOD field section size does not match its split count");
  if (geomBytes != bytesForBits(uint64_t(splits) * 3 * header_.coordBits))
    return fail(DecodeError::BadChunk, "LOD geometry section size does not match its split count");

  reserveBoundaryFaces(tAfter);
  const WalkCoding coding;  // fixed-length codes, the paper's candidate sets
  BitReader in(p + format::kLodFixedBytes, connBytes);
  std::vector<uint32_t> splitVertices;
  splitVertices.reserve(splits);
  undo_.clear();
  WalkBits wb;
  // Algorithm 3: visit the vertices of this level in order (new ones join at the next level),
  // read a marking bit for each, and split the marked ones at once.
  for (uint32_t v = 0; v < v0; ++v) {
    if (!in.bit()) continue;
    if (splitVertices.size() == splits || mesh_.vertexCount() >= vAfter) {
      rollback(v0, t0);
      return fail(DecodeError::BadSplit, "more marked vertices than the chunk's split count");
    }
    if (!buildLink(mesh_, v, link_) || link_.size() < 3 ||
        !readWalk(in, link_, coding, walk_, &wb)) {
      rollback(v0, t0);
      return fail(DecodeError::BadSplit, "malformed skirt code for vertex " + std::to_string(v));
    }
    const size_t edgesInWalk = walk_.open ? walk_.verts.size() - 1 : walk_.verts.size();
    if (mesh_.tets.size() + edgesInWalk > tAfter) {
      rollback(v0, t0);
      return fail(DecodeError::BadSplit, "splits make more tets than the chunk declares");
    }
    if (!applySplit(mesh_, v, link_, walk_, &undo_)) {
      rollback(v0, t0);
      return fail(DecodeError::BadSplit,
                  "the skirt of vertex " + std::to_string(v) + " does not cut its link in two");
    }
    splitVertices.push_back(v);
  }
  if (!in.ok() || splitVertices.size() != splits || mesh_.tets.size() != tAfter) {
    rollback(v0, t0);
    return fail(DecodeError::BadSplit, in.ok()
                                           ? "split or tet count differs from the chunk's counts"
                                           : "connectivity section cut short");
  }

  // Geometry: the new vertices' positions, plain.
  BitReader g(p + format::kLodFixedBytes + connBytes, geomBytes);
  qpos_.resize(vAfter);
  for (uint32_t i = 0; i < splits; ++i)
    for (int k = 0; k < 3; ++k) qpos_[v0 + i][k] = g.bits(header_.coordBits);
  for (uint32_t i = 0; i < splits; ++i)
    for (int k = 0; k < 3; ++k)
      if (qpos_[v0 + i][k] > gridMax(k)) {
        rollback(v0, t0);
        return fail(DecodeError::BadChunk, "a new vertex lies outside the bounding box");
      }
  if (!checkSplits(t0)) {
    rollback(v0, t0);
    return false;
  }
  BitReader fr(p + format::kLodFixedBytes + connBytes + geomBytes, fieldBytes);
  for (size_t i = 0; i < header_.fields.size(); ++i)
    qfields_[i].resize(size_t(vAfter) * header_.fields[i].components);
  for (uint32_t s = 0; s < splits; ++s)
    for (size_t i = 0; i < header_.fields.size(); ++i)
      for (unsigned c = 0; c < header_.fields[i].components; ++c)
        qfields_[i][size_t(v0 + s) * header_.fields[i].components + c] =
            uint16_t(fr.bits(header_.fields[i].bits));

  undo_.clear();
  stats_.markBits += v0;
  stats_.startBits += wb.start;
  stats_.loopBits += wb.loop;
  stats_.splits += splits;
  stats_.connectivityBytes += connBytes;
  stats_.geometryBytes += geomBytes;
  stats_.fieldBytes += fieldBytes;
  stats_.framingBytes += format::kLodFixedBytes;
  ++levels_;
  invalidateCaches();
  return true;
}

}  // namespace tetspray
