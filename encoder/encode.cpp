// Writes .spray streams: the pipeline of encoder/stages/stages.h. The encoder replays every vertex
// split exactly as the decoder will (decoder/lod_stage.h), so the link orderings, the vertex
// numbering and the models it codes with are the decoder's own; simplification (simplify.cpp)
// runs on the input's numbering.
#include "encoder/encode.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <unordered_map>

#include "decoder/format.h"
#include "encoder/bit_writer.h"
#include "encoder/quantize.h"
#include "encoder/region_interfaces.h"
#include "encoder/simplify.h"
#include "encoder/stages/stages.h"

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

// Stage 2: positions onto the grid; the decoder's coordinates are these.
void quantize(const TetMesh& mesh, const EncodeOptions& opt, stages::EncodeState& s,
              EncodeReport& rep) {
  const Quantization quant = quantizePositions(mesh, opt.coordBits);
  for (int k = 0; k < 3; ++k) {
    s.header.bboxMin[k] = quant.lo[k];
    s.header.bboxMax[k] = quant.hi[k];
  }
  s.qm.q = quant.q;
  s.qm.tets = mesh.tets;
  s.qm.tetClass =
      regionClasses(mesh.regions, mesh.tetCount());  // interfaces kept like the boundary
  rep.degenerateAfterQuantization = quant.flatAfterRounding;
  rep.verticesMovedByQuantization = quant.verticesMoved;
}

// Stage 4.
void simplifyMesh(const EncodeOptions& opt, Clock::time_point t0, stages::EncodeState& s) {
  SimplifyOptions so;
  so.paper = opt.paper;
  so.baseVertices = opt.baseVertices;
  if (opt.progress)
    so.progress = [&](uint32_t batch, uint32_t v, uint64_t t) {
      opt.progress(batch, v, t, since(t0));
    };
  describeShapeAndFields(s.qm, s.header.bboxMin, s.header.bboxMax, opt.coordBits, s.qf,
                         s.fieldComponents, s.fieldMax);
  s.simplified = simplify(s.qm, so);
}

// One walk order's LOD chunks, or why they could not be written.
struct OrderWritten {
  stages::LodsWritten lods;
  std::vector<uint32_t> numbering;
  std::exception_ptr error;
};

void writeOrder(bool geometryFirst, const stages::EncodeState& s, OrderWritten& out) {
  try {
    out.lods = stages::writeLods(false, geometryFirst, s, out.numbering);
  } catch (...) {
    out.error = std::current_exception();
  }
}

// Stage 7 in default mode: geometry-first or walk-first walks (docs/FORMAT.md §6), as asked, or
// both, keeping the smaller stream. Both are written at once, geometry-first on a second thread:
// each replays the levels from the same state, which neither changes, and the choice is made
// after both are done, as one after the other made it (the smaller; geometry-first on a tie, and
// its error first), so the stream does not depend on which thread ends first.
stages::LodsWritten writeLodsInOrder(const EncodeOptions& opt, stages::EncodeState& s,
                                     std::vector<uint32_t>& toInput, EncodeReport& rep) {
  if (opt.paper) return stages::writeLods(true, false, s, toInput);
  OrderWritten geometry, walk;
  if (opt.walkOrder == WalkOrder::Auto) {
    std::thread second;
    try {
      second = std::thread(writeOrder, true, std::cref(s), std::ref(geometry));
    } catch (const std::system_error&) {
      writeOrder(true, s, geometry);  // no thread to be had: one after the other
    }
    writeOrder(false, s, walk);
    if (second.joinable()) second.join();
  } else {
    const bool geometryFirst = opt.walkOrder == WalkOrder::GeometryFirst;
    writeOrder(geometryFirst, s, geometryFirst ? geometry : walk);
  }
  stages::LodsWritten best;
  bool haveBest = false;
  for (WalkOrder order : {WalkOrder::GeometryFirst, WalkOrder::WalkFirst}) {
    if (opt.walkOrder != WalkOrder::Auto && opt.walkOrder != order) continue;
    OrderWritten& w = order == WalkOrder::GeometryFirst ? geometry : walk;
    if (w.error) std::rethrow_exception(w.error);
    (order == WalkOrder::GeometryFirst ? rep.geometryFirstLodBytes : rep.walkFirstLodBytes) =
        w.lods.chunks.size();
    if (!haveBest || w.lods.chunks.size() < best.chunks.size()) {
      best = std::move(w.lods);
      toInput = std::move(w.numbering);
      rep.geometryFirst = order == WalkOrder::GeometryFirst;
      haveBest = true;
    }
  }
  return best;
}

}  // namespace

std::string encodeMesh(const TetMesh& mesh, const EncodeOptions& opt, EncodeReport* report) {
  const auto t0 = Clock::now();
  stages::checkInput(mesh, opt);
  stages::EncodeState s;
  EncodeReport rep;
  s.header.coordBits = uint8_t(opt.coordBits);
  quantize(mesh, opt, s, rep);
  stages::quantizeFields(mesh, opt.fieldBits, s);
  stages::quantizeCells(mesh, opt, s);
  simplifyMesh(opt, t0, s);
  rep.simplifySeconds = since(t0);
  const auto t1 = Clock::now();
  stages::numberVertices(!opt.paper, s);
  stages::writeBase(opt.paper, s);
  std::vector<uint32_t> toInput;
  // The walk order is chosen on the LOD chunks without their cell sections.
  stages::LodsWritten lods = writeLodsInOrder(opt, s, toInput, rep);
  if (s.cells) stages::writeCells(s, lods, toInput);
  s.header.flags = uint16_t(
      (opt.paper ? format::kFlagPaperCodes : 0) | (opt.keepOrder ? format::kFlagPermutation : 0) |
      (rep.geometryFirst ? format::kFlagGeometryFirst : 0) | (s.cells ? format::kFlagCellData : 0));
  s.header.vertices = uint32_t(mesh.vertexCount());
  s.header.tets = uint32_t(mesh.tets.size());
  s.header.lods = uint32_t(s.simplified.batches.size());
  std::string out = stages::writeStream(s, lods.chunks, toInput, opt.keepOrder);

  rep.lods = s.header.lods;
  rep.baseVertices = uint32_t(s.toInput.size());
  rep.baseTets = uint32_t(s.base.tets.size());
  rep.collapses = lods.splits;
  rep.featureEdges = s.simplified.featureEdges;
  rep.corners = s.simplified.corners;
  rep.writeSeconds = since(t1);
  if (report) *report = rep;
  return out;
}

}  // namespace tetspray
