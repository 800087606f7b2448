// Incremental decoding of .spray streams (docs/FORMAT.md; paper section 5, Algorithm 3).
#include "decoder/decoder.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "decoder/level_check.h"
#include "decoder/stream_bytes.h"

namespace tetspray {

const char* decodeErrorName(DecodeError e) {
  switch (e) {
    case DecodeError::None:
      return "none";
    case DecodeError::BadMagic:
      return "bad magic";
    case DecodeError::UnsupportedVersion:
      return "unsupported version";
    case DecodeError::BadHeader:
      return "bad header";
    case DecodeError::BadChunk:
      return "bad chunk";
    case DecodeError::BadBaseMesh:
      return "bad base mesh";
    case DecodeError::BadSplit:
      return "bad vertex split";
    case DecodeError::LimitExceeded:
      return "limit exceeded";
    case DecodeError::TrailingData:
      return "trailing data";
  }
  return "unknown";
}

DecodeStatus Decoder::failed(DecodeError e, const std::string& message) {
  fail(e, message);
  return status_;
}

bool Decoder::fail(DecodeError e, const std::string& message) {
  error_ = e;
  message_ = "stream byte " + std::to_string(consumed_) + ": " + message;
  status_ = DecodeStatus::Error;
  return false;
}

DecodeStatus Decoder::append(const uint8_t* data, size_t size) {
  if (status_ == DecodeStatus::Error) return status_;
  if (done_) {
    // A decoder told to stop early ignores the rest; otherwise nothing may follow the end.
    if (size > 0 && stopAfter_ == UINT32_MAX)
      fail(DecodeError::TrailingData, "data after the end of the stream");
    return status_;
  }
  // Compact before growing, so the buffer holds at most one partial chunk plus this piece.
  if (bufferStart_ > 0 && bufferStart_ * 2 >= buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(bufferStart_));
    bufferStart_ = 0;
  }
  if (size) buffer_.insert(buffer_.end(), data, data + size);

  for (;;) {
    if (!haveHeader_) {
      if (!parseHeader()) return status_;
      continue;
    }
    const uint8_t* p = buffer_.data() + bufferStart_;
    const size_t avail = buffer_.size() - bufferStart_;
    // The declared length leaves no room for another chunk, yet the stream is not finished. This
    // is judged before any byte of that chunk is looked at, so that the error does not depend on
    // how the bytes arrive.
    if (header_.streamBytes - consumed_ < format::minChunkPrefixBytes(header_.version))
      return failed(DecodeError::BadChunk, "the stream's declared " +
                                               std::to_string(header_.streamBytes) +
                                               " bytes end before its last level");
    uint32_t len = 0;
    uint8_t type = 0;
    size_t prefix = 0;
    if (readChunkPrefix(p, avail, len, type, prefix) <= 0) return status_;  // refused, or too few
    // In 64 bits: consumed_ < streamBytes <= 2^64 - 1 and the rest is below 2^33, so no sum here
    // can wrap; the test against avail subtracts instead, since size_t may have 32 bits (WASM).
    if (uint64_t(prefix) + len > header_.streamBytes - consumed_)
      return failed(DecodeError::BadChunk, "chunk of " + std::to_string(len) +
                                               " bytes runs past the declared stream length " +
                                               std::to_string(header_.streamBytes));
    if (avail - prefix < len) return status_;  // need more data
    if (!decodeChunk(type, p + prefix, len)) return status_;
    stats_.framingBytes += prefix;
    bufferStart_ += prefix + len;
    consumed_ += prefix + len;

    const bool lastLevel = levels_ == header_.lods + 1u;
    const bool wantPermutation = (header_.flags & format::kFlagPermutation) && permutation_.empty();
    if (levels_ > stopAfter_ && !lastLevel) {
      done_ = true;
      status_ = DecodeStatus::Complete;
      return status_;
    }
    if (lastLevel &&
        (mesh_.vertexCount() != header_.vertices || mesh_.tets.size() != header_.tets)) {
      done_ = true;
      return failed(DecodeError::BadChunk,
                    "the last level has " + std::to_string(mesh_.vertexCount()) + " vertices and " +
                        std::to_string(mesh_.tets.size()) + " tets, but the header declares " +
                        std::to_string(header_.vertices) + " and " + std::to_string(header_.tets));
    }
    if (lastLevel && !wantPermutation) {
      done_ = true;
      if (consumed_ != header_.streamBytes)
        return failed(DecodeError::BadChunk, "the stream ends before its declared length " +
                                                 std::to_string(header_.streamBytes));
      if (buffer_.size() > bufferStart_ && stopAfter_ == UINT32_MAX)
        return failed(DecodeError::TrailingData, "data after the end of the stream");
      std::vector<uint8_t>().swap(buffer_);  // nothing more to read: give the bytes back
      bufferStart_ = 0;
      status_ = DecodeStatus::Complete;
      return status_;
    }
  }
}

// Version 5's counts (docs/FORMAT.md §3): varints from byte 14 (stream length, vertices, tets,
// LODs), then the coordinate bits, the field count and the f32 bounding box. `off` ends after
// them, where the field descriptions begin.
bool Decoder::parseCompactCounts(const uint8_t* p, uint32_t headerBytes, format::Header& h,
                                 uint8_t& fieldCount, size_t& off) {
  off = format::kCompactHeaderVarintsAt;
  if (!readVarint64(p, headerBytes, off, h.streamBytes) ||
      !readVarint(p, headerBytes, off, h.vertices) || !readVarint(p, headerBytes, off, h.tets) ||
      !readVarint(p, headerBytes, off, h.lods))
    return fail(DecodeError::BadHeader, "header counts cut short or malformed");
  if (off + 26 > headerBytes) return fail(DecodeError::BadHeader, "header cut short");
  h.coordBits = p[off];
  fieldCount = p[off + 1];
  for (int k = 0; k < 3; ++k) {
    h.bboxMin[k] = double(leFloat(p + off + 2 + 4 * k));
    h.bboxMax[k] = double(leFloat(p + off + 14 + 4 * k));
  }
  off += 26;
  if (headerBytes > h.streamBytes)
    return fail(DecodeError::BadHeader, "header length " + std::to_string(headerBytes) +
                                            " exceeds the declared stream length");
  return true;
}

bool Decoder::parseHeader() {
  const uint8_t* p = buffer_.data() + bufferStart_;
  const size_t avail = buffer_.size() - bufferStart_;
  // The magic and version are judged as soon as they arrive.
  for (size_t i = 0; i < 4 && i < avail; ++i)
    if (p[i] != format::kMagic[i])
      return fail(DecodeError::BadMagic, "not a tetspray stream (bad magic)");
  if (avail < 8) return false;
  const uint16_t version = le16(p + 4);
  if (version < format::kOldestVersion || version > format::kVersion)
    return fail(
        DecodeError::UnsupportedVersion,
        "stream format version " + std::to_string(version) +
            " is not supported by this decoder (it reads versions " +
            std::to_string(format::kOldestVersion) + " to " + std::to_string(format::kVersion) +
            (version < format::kOldestVersion ? "; encode the mesh again with this tetspray)"
                                              : ")"));
  if (avail < 12) return false;
  const uint32_t headerBytes = le32(p + 8);
  if (headerBytes < format::fixedHeaderBytes(version) || headerBytes > 65536)
    return fail(DecodeError::BadHeader,
                "header length " + std::to_string(headerBytes) + " out of range");
  // The stream length is judged as soon as it arrives (version 5: a varint from byte 14).
  uint64_t streamBytes = 0;
  size_t at = format::kCompactHeaderVarintsAt;
  const bool lengthKnown = version >= 5  ? readVarint64(p, avail, at, streamBytes)
                           : avail >= 20 ? (streamBytes = le64(p + 12), true)
                                         : false;
  if (lengthKnown && headerBytes > streamBytes)
    return fail(DecodeError::BadHeader, "header length " + std::to_string(headerBytes) +
                                            " exceeds the declared stream length");
  if (avail < headerBytes) return false;

  format::Header h;
  h.version = version;
  h.flags = le16(p + 6);
  h.headerBytes = headerBytes;
  size_t off = format::fixedHeaderBytes(version);
  uint8_t fieldCount = 0;
  if (version >= 5) {
    if (!parseCompactCounts(p, headerBytes, h, fieldCount, off)) return false;
  } else {
    h.streamBytes = le64(p + 12);
    h.vertices = le32(p + 20);
    h.tets = le32(p + 24);
    h.lods = le32(p + 28);
    h.coordBits = p[32];
    fieldCount = p[33];
    for (int k = 0; k < 3; ++k) {
      if (version >= 3) {
        h.bboxMin[k] = double(leFloat(p + 36 + 4 * k));
        h.bboxMax[k] = double(leFloat(p + 48 + 4 * k));
      } else {
        h.bboxMin[k] = leDouble(p + 36 + 8 * k);
        h.bboxMax[k] = leDouble(p + 60 + 8 * k);
      }
    }
  }
  if (h.flags & ~(format::kFlagPaperCodes | format::kFlagPermutation | format::kFlagGeometryFirst |
                  format::kFlagCellData))
    return fail(DecodeError::BadHeader, "unknown header flags");
  if ((h.flags & format::kFlagPaperCodes) && (h.flags & format::kFlagGeometryFirst))
    return fail(DecodeError::BadHeader, "paper codes have no geometry-first walks");
  if ((h.flags & format::kFlagPaperCodes) && (h.flags & format::kFlagCellData))
    return fail(DecodeError::BadHeader, "paper codes carry no per-tet data");
  if (h.streamBytes < headerBytes)
    return fail(DecodeError::BadHeader, "stream length shorter than its header");
  if (h.coordBits < format::kMinCoordBits || h.coordBits > format::kMaxCoordBits)
    return fail(DecodeError::BadHeader,
                "coordinate bits " + std::to_string(h.coordBits) + " out of range 8..24");
  if (h.vertices > format::kMaxCount || h.tets > format::kMaxCount)
    return fail(DecodeError::LimitExceeded, std::to_string(h.vertices) + " vertices and " +
                                                std::to_string(h.tets) +
                                                " tets: counts must stay below 2^31");
  // tets > kMaxTetsPerByte * streamBytes, written so that the product cannot wrap.
  if ((uint64_t(h.tets) + format::kMaxTetsPerByte - 1) / format::kMaxTetsPerByte > h.streamBytes)
    return fail(DecodeError::LimitExceeded, std::to_string(h.tets) +
                                                " tets cannot fit in a stream of " +
                                                std::to_string(h.streamBytes) + " bytes");
  if (h.vertices > 4ull * h.tets || h.vertices < 4 || h.tets < 1)
    return fail(DecodeError::BadHeader, "inconsistent vertex and tet counts");
  if (h.lods > h.vertices) return fail(DecodeError::BadHeader, "more LODs than vertices");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(h.bboxMin[k]) || !std::isfinite(h.bboxMax[k]) ||
        !(h.bboxMin[k] <= h.bboxMax[k]) || !std::isfinite(h.bboxMax[k] - h.bboxMin[k]))
      return fail(DecodeError::BadHeader, "bad bounding box");

  for (unsigned i = 0; i < fieldCount; ++i) {
    if (off + 1 > headerBytes) return fail(DecodeError::BadHeader, "field descriptions cut short");
    const size_t nameLen = p[off++];
    if (nameLen == 0 || off + nameLen + 2 > headerBytes)
      return fail(DecodeError::BadHeader, "field name cut short");
    format::FieldInfo f;
    f.name.assign(reinterpret_cast<const char*>(p + off), nameLen);
    off += nameLen;
    f.components = p[off++];
    f.bits = p[off++];
    if ((f.components != 1 && f.components != 3) || f.bits < 1 || f.bits > format::kMaxFieldBits)
      return fail(DecodeError::BadHeader,
                  "field " + std::to_string(i) + " has an unsupported layout");
    if (off + 8u * f.components > headerBytes)
      return fail(DecodeError::BadHeader, "field range cut short");
    for (unsigned c = 0; c < f.components; ++c) {
      f.min.push_back(leFloat(p + off));
      f.max.push_back(leFloat(p + off + 4));
      off += 8;
      if (!std::isfinite(f.min.back()) || !std::isfinite(f.max.back()) ||
          !(f.min.back() <= f.max.back()))
        return fail(DecodeError::BadHeader, "bad field range");
    }
    h.fields.push_back(std::move(f));
  }
  if ((h.flags & format::kFlagCellData) && !parseCellDescriptions(p, off, headerBytes, h))
    return false;
  if (off != headerBytes)
    return fail(DecodeError::BadHeader, "header length does not match its contents");
  const size_t checkAt = format::headerCheckAt(version);
  if (le16(p + checkAt) != format::headerCheck(p, headerBytes, checkAt))
    return fail(DecodeError::BadHeader, version >= 5 ? "the header check (bytes 12..13) does not "
                                                       "match: the header is damaged"
                                                     : "the header check (bytes 34..35) does not "
                                                       "match: the header is damaged");

  // Everything that allocates comes before haveHeader_ is set, so that running out of memory here
  // leaves no half-made header behind.
  qfields_.assign(h.fields.size(), {});
  fieldCache_.assign(h.fields.size(), {});
  header_ = std::move(h);
  prepareModels();
  prepareCells();
  haveHeader_ = true;
  bufferStart_ += headerBytes;
  consumed_ += headerBytes;
  stats_.framingBytes += headerBytes;
  return true;
}

// Versions 2 to 5: [u32 payload length][u8 type]. Version 6: the payload length as a minimal
// varint of at most 5 bytes (below 2^32), and the type the chunk's place: the base first, then the
// LODs, then the permutation (§4). A varint is judged byte by byte as it arrives, and one that
// would run past the declared stream length is refused at that length, so that the outcome does
// not depend on how the bytes arrive. The caller has checked that at least the shortest prefix
// fits in the declared length.
int Decoder::readChunkPrefix(const uint8_t* p, size_t avail, uint32_t& len, uint8_t& type,
                             size_t& prefix) {
  if (header_.version < 6) {
    if (avail < format::kChunkPrefixBytes) return 0;
    len = le32(p);
    type = p[4];
    prefix = format::kChunkPrefixBytes;
    return 1;
  }
  const uint64_t left = header_.streamBytes - consumed_;
  uint64_t v = 0;
  size_t i = 0;
  for (; i < format::kMaxVarintBytes && i < left; ++i) {
    if (i >= avail) return 0;
    const uint8_t b = p[i];
    v |= uint64_t(b & 0x7F) << (7 * i);
    if (b & 0x80) continue;
    if ((b == 0 && i > 0) || v > 0xFFFFFFFFu) break;
    len = uint32_t(v);
    prefix = i + 1;
    type = levels_ == 0              ? format::kChunkBase
           : levels_ <= header_.lods ? format::kChunkLod
                                     : format::kChunkPermutation;
    return 1;
  }
  failed(DecodeError::BadChunk, i == left ? "a chunk's length runs past the declared stream length"
                                          : "a chunk's length is not a minimal varint below 2^32");
  return -1;
}

bool Decoder::decodeChunk(uint8_t type, const uint8_t* p, uint32_t size) {
  chunkVertices_ = mesh_.vertexCount();
  chunkTets_ = mesh_.tets.size();
  undo_.clear();
  inChunk_ = true;  // until the chunk is decoded or refused, for recoverFromAllocationFailure()
  const bool ok = decodeChunkBody(type, p, size);
  inChunk_ = false;
  return ok;
}

bool Decoder::decodeChunkBody(uint8_t type, const uint8_t* p, uint32_t size) {
  if (type == format::kChunkBase) {
    if (levels_ != 0) return fail(DecodeError::BadChunk, "a second base mesh chunk");
    return (header_.flags & format::kFlagPaperCodes) ? decodeBasePaper(p, size)
                                                     : decodeBaseV2(p, size);
  }
  if (type == format::kChunkLod) {
    if (levels_ == 0) return fail(DecodeError::BadChunk, "a LOD chunk before the base mesh");
    if (levels_ > header_.lods)
      return fail(DecodeError::BadChunk, "more LOD chunks than the header declares");
    return (header_.flags & format::kFlagPaperCodes) ? decodeLodPaper(p, size)
                                                     : decodeLodV2(p, size);
  }
  if (type == format::kChunkPermutation) {
    if (levels_ != header_.lods + 1u || !(header_.flags & format::kFlagPermutation) ||
        !permutation_.empty())
      return fail(DecodeError::BadChunk, "unexpected permutation chunk");
    return decodePermutation(p, size);
  }
  return fail(DecodeError::BadChunk, "unknown chunk type " + std::to_string(type));
}

// The base mesh is checked whole: every later level is valid if it is (level_check.h).
bool Decoder::checkBase() {
  std::string problem;
  const uint32_t bad = firstNonPositiveFrom(mesh_.tets, qpos_, 0);
  if (bad != kNone)
    problem = "base tet " + std::to_string(bad) + " is flat or inverted";
  else
    problem = checkManifoldFaces(mesh_.tets);
  if (problem.empty()) return true;
  mesh_.tets.clear();
  mesh_.vertexTets.clear();
  qpos_.clear();
  for (auto& f : qfields_) f.clear();
  return fail(DecodeError::BadBaseMesh, "invalid base mesh: " + problem);
}

// The tets a LOD chunk made or relabelled must be positively oriented once the new vertices have
// their positions; the rest of the mesh did not change.
bool Decoder::checkSplits(size_t tetsBefore) {
  uint32_t bad = firstNonPositiveFrom(mesh_.tets, qpos_, tetsBefore);
  if (bad == kNone) {
    const uint32_t i = firstNonPositive(mesh_.tets, qpos_, undo_, 0);
    if (i == kNone) return true;
    bad = undo_[i].first;
  }
  return fail(DecodeError::BadSplit,
              "the splits leave tet " + std::to_string(bad) + " flat or inverted");
}

// An allocation failed inside append() (std::bad_alloc, caught by the C API): back to the last
// complete level without allocating. Shrinking a vector never allocates, and the relabelled tets
// go back into the incidence lists they left, whose capacity still holds them.
void Decoder::recoverFromAllocationFailure() {
  invalidateCaches();
  stopTrackingBoundary();  // the flags may be half through a split
  if (!inChunk_) return;   // it failed before or after a chunk: the level is whole
  inChunk_ = false;
  truncateCells(chunkTets_);
  if (levels_ == 0) {
    mesh_.tets.clear();
    mesh_.vertexTets.clear();
    qpos_.clear();
    for (auto& f : qfields_) f.clear();
    return;
  }
  const uint32_t v0 = chunkVertices_;
  const size_t t0 = chunkTets_;
  // The lists of the vertices the chunk's new tets touch lose those tets.
  auto dropNewTets = [&](uint32_t x) {
    if (x >= v0 || x >= mesh_.vertexTets.size()) return;
    std::vector<uint32_t>& list = mesh_.vertexTets[x];
    list.erase(std::remove_if(list.begin(), list.end(), [&](uint32_t t) { return t >= t0; }),
               list.end());
  };
  for (size_t t = t0; t < mesh_.tets.size(); ++t)
    for (uint32_t x : mesh_.tets[t]) dropNewTets(x);
  for (auto it = undo_.rbegin(); it != undo_.rend(); ++it) mesh_.tets[it->first] = it->second;
  if (mesh_.tets.size() > t0) mesh_.tets.resize(t0);
  if (mesh_.vertexTets.size() > v0) mesh_.vertexTets.resize(v0);
  if (qpos_.size() > v0) qpos_.resize(v0);
  for (size_t i = 0; i < qfields_.size(); ++i)
    if (qfields_[i].size() > size_t(v0) * header_.fields[i].components)
      qfields_[i].resize(size_t(v0) * header_.fields[i].components);
  // A relabelled tet goes back into the list of the vertex it had left.
  for (const auto& u : undo_)
    for (uint32_t x : u.second) {
      std::vector<uint32_t>& list = mesh_.vertexTets[x];
      if (std::find(list.begin(), list.end(), u.first) == list.end() &&
          list.size() < list.capacity())
        list.push_back(u.first);
    }
  undo_.clear();
}

void Decoder::rollback(uint32_t vertices, size_t tets) {
  // The splits made before the failure changed the boundary flags too; the next request for the
  // boundary starts again from scratch (after an error, the level stays the last one).
  stopTrackingBoundary();
  for (auto it = undo_.rbegin(); it != undo_.rend(); ++it) mesh_.tets[it->first] = it->second;
  mesh_.tets.resize(tets);
  qpos_.resize(vertices);
  for (size_t i = 0; i < qfields_.size(); ++i)
    qfields_[i].resize(size_t(vertices) * header_.fields[i].components);
  mesh_.rebuildIncidence(vertices);
  truncateCells(tets);
  undo_.clear();
}

bool Decoder::decodePermutation(const uint8_t* p, uint32_t size) {
  const uint32_t nv = mesh_.vertexCount();
  const unsigned b = bitsFor(nv);
  if (size != bytesForBits(uint64_t(nv) * b))
    return fail(DecodeError::BadChunk, "permutation chunk size mismatch");
  BitReader in(p, size);
  std::vector<uint32_t> perm(nv);
  std::vector<uint8_t> seen(nv, 0);
  for (auto& x : perm) {
    x = in.bits(b);
    if (x >= nv || seen[x])
      return fail(DecodeError::BadChunk, "the permutation is not a permutation");
    seen[x] = 1;
  }
  permutation_ = std::move(perm);
  stats_.permutationBytes += size;
  return true;
}

// The largest grid coordinate on axis k: 0 where the bounding box is flat, since every position
// there dequantizes to the same value and a grid coordinate off 0 would make the grid's tets
// differ from the positions handed out.
uint32_t Decoder::gridMax(int k) const {
  if (!(header_.bboxMax[k] > header_.bboxMin[k])) return 0;
  return uint32_t((uint64_t(1) << header_.coordBits) - 1);
}

// Vertices keep their positions and values from level to level, so the dequantized caches stay
// valid for the vertices they hold and only the boundary is redone. (Vertices go only when a
// failed chunk is rolled back, which ends the decoding; the accessors then cut their caches.)
void Decoder::invalidateCaches() {
  boundaryValid_ = false;
  boundaryTetsValid_ = false;
}

void Decoder::stopTrackingBoundary() {
  mesh_.trackBoundary = false;
  std::vector<uint8_t>().swap(mesh_.boundaryFaces);  // frees without allocating
}

// Room for a LOD chunk's tets in the boundary flags before its splits, so that a split never
// allocates for them. The capacity doubles, up to the header's final count, so that the flags are
// copied a few times in all rather than once per level; tetsAfter was checked against the
// chunk's size, so a hostile stream cannot make this allocate more than it could anyway.
void Decoder::reserveBoundaryFaces(size_t tetsAfter) {
  std::vector<uint8_t>& flags = mesh_.boundaryFaces;
  if (!mesh_.trackBoundary || tetsAfter <= flags.capacity()) return;
  const size_t doubled = std::min<size_t>(2 * flags.capacity(), header_.tets);
  flags.reserve(std::max(tetsAfter, doubled));
}

const std::vector<double>& Decoder::positions() {
  if (positions_.size() > qpos_.size() * 3) positions_.resize(qpos_.size() * 3);
  const size_t done = positions_.size() / 3;
  if (done < qpos_.size()) {
    positions_.resize(qpos_.size() * 3);
    for (size_t v = done; v < qpos_.size(); ++v)
      for (int k = 0; k < 3; ++k)
        positions_[v * 3 + k] = format::dequantize(qpos_[v][k], header_.bboxMin[k],
                                                   header_.bboxMax[k], header_.coordBits);
  }
  return positions_;
}

const std::vector<float>& Decoder::positionsF32() {
  const std::vector<double>& d = positions();
  if (positionsF32_.size() > d.size()) positionsF32_.resize(d.size());
  if (positionsF32_.size() < d.size()) {
    const size_t done = positionsF32_.size();
    positionsF32_.resize(d.size());
    for (size_t j = done; j < d.size(); ++j) positionsF32_[j] = float(d[j]);
  }
  return positionsF32_;
}

const std::vector<Tri>& Decoder::boundaryTriangles() {
  if (!boundaryValid_) {
    if (levels_ > 0 && !mesh_.trackBoundary) {
      // The first request: from scratch (a sort of all faces), then kept through the splits.
      mesh_.boundaryFaces = boundaryFaceFlags(mesh_.tets, mesh_.vertexCount());
      mesh_.trackBoundary = true;
    }
    if (mesh_.trackBoundary)
      boundaryTrianglesFromFlags(mesh_.tets, mesh_.boundaryFaces, boundary_);
    else
      boundary_.clear();  // no level yet
    boundaryValid_ = true;
    // No split is to come once the stream is complete or has failed: the flags would only hold
    // a byte a tet for nothing.
    if (status_ != DecodeStatus::NeedMoreData) stopTrackingBoundary();
  }
  return boundary_;
}

const std::vector<uint32_t>& Decoder::boundaryTets() {
  if (!boundaryTetsValid_) {
    boundaryTetsOf(mesh_.tets, boundaryTriangles(), boundaryTets_);
    boundaryTetsValid_ = true;
  }
  return boundaryTets_;
}

const std::vector<float>& Decoder::fieldValues(size_t i) {
  static const std::vector<float> empty;
  if (i >= qfields_.size() || i >= fieldCache_.size()) return empty;
  format::extendDequantized(fieldCache_[i], qfields_[i], header_.fields[i]);
  return fieldCache_[i];
}

TetMesh Decoder::toMesh() {
  TetMesh m;
  const std::vector<double>& p = positions();
  m.positions.resize(qpos_.size());
  for (size_t v = 0; v < qpos_.size(); ++v) m.positions[v] = {p[3 * v], p[3 * v + 1], p[3 * v + 2]};
  m.tets = mesh_.tets;
  for (size_t i = 0; i < header_.fields.size(); ++i)
    m.fields.push_back({header_.fields[i].name, header_.fields[i].components, fieldValues(i)});
  for (size_t i = 0; i < header_.regionSets.size(); ++i)
    m.regions.push_back({header_.regionSets[i], regionLabels_[i]});
  for (size_t i = 0; i < header_.cellFields.size(); ++i)
    m.cellFields.push_back(
        {header_.cellFields[i].name, header_.cellFields[i].components, cellFieldValues(i)});
  return m;
}

}  // namespace tetspray
