#include "encoder/stream_info.h"

#include <stdexcept>

#include "decoder/decoder.h"
#include "decoder/stream_bytes.h"
#include "decoder/symbol_coder.h"

namespace tetspray {

namespace {

double bits(uint64_t cost) {
  return double(cost) / double(uint64_t(1) << kCostShift);
}

void symbolBits(const format::Header& h, const DecodeStats& s, StreamFigures& f) {
  f.geometryBitsPerVertex = f.vertices ? double(f.geometryBytes) * 8 / f.vertices : 0;
  if (h.flags & format::kFlagPaperCodes) {
    // Exact bits; the open bit and the start, the steps and the stops are not told apart.
    f.walkOrder = "paper";
    f.markBits = double(s.markBits);
    f.startBits = double(s.startBits);
    f.stepBits = double(s.loopBits);
    f.baseConnectivityBits = double(s.baseTetBits);
    f.baseGeometryBits = double(s.baseVertices) * 3 * h.coordBits;
    f.refinementGeometryBits = double(f.vertices - s.baseVertices) * 3 * h.coordBits;
    for (const auto& fi : h.fields)
      f.fieldBits.push_back(double(f.vertices) * fi.components * fi.bits);
    return;
  }
  f.walkOrder = (h.flags & format::kFlagGeometryFirst) ? "geometry-first" : "walk-first";
  const LodCosts& l = s.lodCosts;
  f.markBits = bits(l.marks);
  f.openBits = bits(l.open);
  f.startBits = bits(l.start);
  f.stepBits = bits(l.step);
  f.stopBits = bits(l.stop);
  f.baseConnectivityBits = bits(s.baseCosts.connectivity);
  f.baseGeometryBits = bits(s.baseCosts.geometry);
  f.refinementGeometryBits = bits(l.geometry);
  for (size_t i = 0; i < h.fields.size(); ++i)
    f.fieldBits.push_back(bits(s.baseCosts.fields[i]) + bits(l.fields[i]));
  f.regionSets = h.regionSets;
  for (const auto& c : h.cellFields) f.cellFields.push_back(c.name);
  for (uint64_t c : s.cellCosts.regions) f.regionBits.push_back(bits(c));
  for (uint64_t c : s.cellCosts.fields) f.cellFieldBits.push_back(bits(c));
}

}  // namespace

StreamFigures analyzeStream(const std::string& bytes) {
  Decoder d;
  StreamFigures f;
  // Feed the header, then one chunk at a time, so the counts of every level are recorded.
  const uint8_t* p = reinterpret_cast<const uint8_t*>(bytes.data());
  size_t off = 0;
  while (off < bytes.size() && d.status() == DecodeStatus::NeedMoreData) {
    const size_t next = pieceEnd(p, bytes.size(), off);
    const uint32_t before = d.levelCount();
    d.append(p + off, next - off);
    off = next;
    if (d.levelCount() != before) {
      f.lodVertices.push_back(d.vertexCount());
      f.lodTets.push_back(d.tetCount());
    }
  }
  if (d.status() == DecodeStatus::Error) throw std::runtime_error(d.errorMessage());
  if (d.status() != DecodeStatus::Complete)
    throw std::runtime_error("stream cut short: need more data");
  const format::Header& h = d.header();
  const DecodeStats& s = d.stats();
  f.mode = (h.flags & format::kFlagPaperCodes) ? "paper" : "default";
  f.vertices = h.vertices;
  f.tets = h.tets;
  f.lods = h.lods;
  f.coordBits = h.coordBits;
  f.collapses = s.splits;
  f.baseVertices = s.baseVertices;
  f.baseTets = s.baseTets;
  if (s.splits) {
    f.startBitsPerCollapse = double(s.startBits) / s.splits;
    f.loopBitsPerCollapse = double(s.loopBits) / s.splits;
    f.splitBitsPerCollapse = double(s.markBits) / s.splits;
  }
  f.refinementBits = s.markBits + s.startBits + s.loopBits;
  if (f.tets > f.baseTets)
    f.refinementBitsPerTet = double(f.refinementBits) / (f.tets - f.baseTets);
  f.baseBits = s.baseTetBits;
  f.connectivityBitsPerTet = double(f.baseBits + f.refinementBits) / f.tets;
  f.connectivityBytes = s.connectivityBytes;
  f.geometryBytes = s.geometryBytes;
  f.fieldBytes = s.fieldBytes;
  f.permutationBytes = s.permutationBytes;
  f.cellBytes = s.cellBytes;
  f.framingBytes = s.framingBytes;
  f.totalBytes = bytes.size();
  for (const auto& fi : h.fields) f.fields.push_back(fi.name);
  f.permutation = h.flags & format::kFlagPermutation;
  symbolBits(h, s, f);
  return f;
}

}  // namespace tetspray
