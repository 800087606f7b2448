#include "encoder/quality/rate_distortion.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "decoder/decoder.h"
#include "encoder/quality/triangle_bvh.h"

namespace tetspray::quality {

namespace {

// The input's side of every comparison, built once.
struct Reference {
  Surface surface;
  std::unique_ptr<TriangleBvh> bvh;
  double diagonal = 0, volume = 0;
};

Reference reference(const TetMesh& input) {
  Reference r;
  r.surface = boundarySurface(input);
  r.diagonal = bboxDiagonal(input);
  r.volume = meshVolume(input);
  if (r.surface.tris.empty()) throw std::runtime_error("the input mesh has no boundary");
  if (!(r.volume > 0) || !(r.diagonal > 0))
    throw std::runtime_error("the input mesh has no volume");
  r.bvh = std::make_unique<TriangleBvh>(r.surface);
  return r;
}

LevelQuality measureLevel(const Reference& ref, const TetMesh& level,
                          const DistanceOptions& options) {
  LevelQuality q;
  q.vertices = level.vertexCount();
  q.tets = level.tetCount();
  const Surface s = boundarySurface(level);
  q.boundaryTriangles = s.tris.size();
  q.volumeDifference = 100 * std::fabs(meshVolume(level) - ref.volume) / ref.volume;
  if (s.tris.empty()) throw std::runtime_error("a level of the stream has no boundary");
  const TriangleBvh bvh(s);
  const SurfaceDistance d = surfaceDistance(s, bvh, ref.surface, *ref.bvh, options);
  const double toPercent = 100 / ref.diagonal;
  q.hausdorff = d.hausdorff() * toPercent;
  q.rms = d.rms() * toPercent;
  q.toInput = d.ab.hausdorff * toPercent;
  q.fromInput = d.ba.hausdorff * toPercent;
  q.hausdorffBound = std::max(d.ab.bound, d.ba.bound) * toPercent;
  q.queries = d.ab.queries + d.ba.queries;
  q.splits = d.ab.splits + d.ba.splits;
  return q;
}

void checkDecoder(const Decoder& d) {
  if (d.status() == DecodeStatus::Error)
    throw std::runtime_error("the stream does not decode: " + d.errorMessage());
}

}  // namespace

RateDistortion rateDistortion(const TetMesh& input, const std::string& stream,
                              const QualityOptions& options) {
  const Reference ref = reference(input);
  RateDistortion rd;
  rd.streamBytes = stream.size();
  rd.diagonal = ref.diagonal;
  rd.inputVolume = ref.volume;
  rd.inputVertices = input.vertexCount();
  rd.inputTets = input.tetCount();
  rd.inputBoundaryTriangles = ref.surface.tris.size();
  Decoder d;
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(stream.data());
  for (size_t fed = 0; fed < stream.size(); ++fed) {
    const uint32_t before = d.levelCount();
    d.append(bytes + fed, 1);
    checkDecoder(d);
    if (d.levelCount() == before) continue;
    LevelQuality q = measureLevel(ref, d.toMesh(), options.distance);
    q.level = d.levelCount() - 1;
    q.bytes = fed + 1;
    q.streamPercent = 100.0 * double(q.bytes) / double(stream.size());
    rd.levels.push_back(q);
    if (options.onLevel) options.onLevel(q, d.header().lods + 1);
  }
  if (d.status() != DecodeStatus::Complete)
    throw std::runtime_error("the stream is cut short (" + std::to_string(d.levelCount()) +
                             " complete levels)");
  return rd;
}

}  // namespace tetspray::quality
