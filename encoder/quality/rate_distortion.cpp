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

// Counts and volume of a level.
LevelQuality levelCounts(const Reference& ref, const TetMesh& level, const Surface& boundary) {
  LevelQuality q;
  q.vertices = level.vertexCount();
  q.tets = level.tetCount();
  q.boundaryTriangles = boundary.tris.size();
  q.volumeDifference = 100 * std::fabs(meshVolume(level) - ref.volume) / ref.volume;
  return q;
}

// The distances between the level's boundary and the input's.
void measureDistances(const Reference& ref, const Surface& s, const DistanceOptions& options,
                      LevelQuality& q) {
  if (s.tris.empty()) throw std::runtime_error("a level of the stream has no boundary");
  const PercentDistance d = percentDistance(s, ref.surface, *ref.bvh, options, ref.diagonal);
  q.hausdorff = d.hausdorff;
  q.rms = d.rms;
  q.toInput = d.toInput;
  q.fromInput = d.fromInput;
  q.hausdorffBound = d.bound;
  q.worstPoint = d.worstPoint;
  q.worstOnLevel = d.worstOnLevel;
  q.queries = d.queries;
  q.splits = d.splits;
}

// Levels whose splits are all inside keep the previous level's boundary: its distances are reused.
class Measurer {
 public:
  Measurer(const Reference& ref, const DistanceOptions& options) : ref_(ref), options_(options) {}

  LevelQuality measure(const TetMesh& level) {
    const Surface s = boundarySurface(level);
    LevelQuality q = levelCounts(ref_, level, s);
    std::vector<std::array<double, 9>> key = canonicalTriangles(s);
    if (havePrevious_ && key == previousKey_) {
      copyDistances(previous_, q);
    } else {
      measureDistances(ref_, s, options_, q);
      previousKey_ = std::move(key);
    }
    previous_ = q;
    havePrevious_ = true;
    return q;
  }

 private:
  static void copyDistances(const LevelQuality& from, LevelQuality& to) {
    to.hausdorff = from.hausdorff;
    to.rms = from.rms;
    to.toInput = from.toInput;
    to.fromInput = from.fromInput;
    to.hausdorffBound = from.hausdorffBound;
    to.worstPoint = from.worstPoint;
    to.worstOnLevel = from.worstOnLevel;
    to.queries = to.splits = 0;
  }

  const Reference& ref_;
  const DistanceOptions& options_;
  bool havePrevious_ = false;
  std::vector<std::array<double, 9>> previousKey_;
  LevelQuality previous_;
};

void checkDecoder(const Decoder& d) {
  if (d.status() == DecodeStatus::Error)
    throw std::runtime_error("the stream does not decode: " + d.errorMessage());
}

// Decodes the whole stream first (it is fast), so that a bad one fails before any measuring.
// Returns its header.
format::Header checkWholeStream(const std::string& stream) {
  Decoder d;
  d.append(reinterpret_cast<const uint8_t*>(stream.data()), stream.size());
  checkDecoder(d);
  if (d.status() != DecodeStatus::Complete)
    throw std::runtime_error("the stream is cut short (" + std::to_string(d.levelCount()) +
                             " complete levels)");
  return d.header();
}

// The interfaces of a level, each judged against the level's boundary (withinBoundaryError()).
void addInterfaces(InterfaceMeasurer& measurer, const TetMesh& level, double floorPercent,
                   const DistanceOptions& options, LevelQuality& q) {
  q.interfaces = measurer.measure(level);
  q.interfaceAllowance =
      boundaryAllowance(q.hausdorff, q.hausdorffBound, options.refine.tolerance, floorPercent);
  q.interfacesWithinBoundary = true;
  for (InterfaceQuality& i : q.interfaces) {
    i.withinBoundary = withinBoundaryError(i, q.interfaceAllowance);
    q.interfacesWithinBoundary = q.interfacesWithinBoundary && i.withinBoundary;
  }
}

}  // namespace

RateDistortion rateDistortion(const TetMesh& input, const std::string& stream,
                              const QualityOptions& options) {
  const format::Header header = checkWholeStream(stream);
  const Reference ref = reference(input);
  const std::vector<InterfaceReference> interfaceRefs =
      interfaceReferences(input, header.regionSets);
  RateDistortion rd;
  rd.streamBytes = stream.size();
  rd.diagonal = ref.diagonal;
  rd.inputVolume = ref.volume;
  rd.inputVertices = input.vertexCount();
  rd.inputTets = input.tetCount();
  rd.inputBoundaryTriangles = ref.surface.tris.size();
  rd.quantizationFloor = 100 * quantizationFloor(header) / ref.diagonal;
  for (const InterfaceReference& r : interfaceRefs) {
    rd.regionSets.push_back(r.set);
    rd.inputInterfaceTriangles.push_back(r.surface.tris.size());
  }
  Measurer measurer(ref, options.distance);
  InterfaceMeasurer interfaces(interfaceRefs, options.distance, ref.diagonal);
  Decoder d;
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(stream.data());
  for (size_t fed = 0; fed < stream.size(); ++fed) {
    const uint32_t before = d.levelCount();
    d.append(bytes + fed, 1);
    checkDecoder(d);
    if (d.levelCount() == before) continue;
    const TetMesh level = d.toMesh();
    LevelQuality q = measurer.measure(level);
    addInterfaces(interfaces, level, rd.quantizationFloor, options.distance, q);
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
