// Region interfaces in the rate-distortion tool: see interface_quality.h.
#include "encoder/quality/interface_quality.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tetspray::quality {

namespace {

PercentDistance noDistance() {
  const double nan = std::nan("");
  PercentDistance d;
  d.hausdorff = d.rms = d.toInput = d.fromInput = d.bound = nan;
  return d;
}

// The labels of region set `set`, one per tet, or an error naming the set (`what`: the mesh).
const std::vector<int32_t>& labelsOf(const TetMesh& mesh, size_t set, const char* what) {
  if (set >= mesh.regions.size())
    throw std::runtime_error(std::string(what) + " has no region set " + std::to_string(set));
  const CellLabels& r = mesh.regions[set];
  if (r.labels.size() != mesh.tetCount())
    throw std::runtime_error(std::string(what) + ": region set '" + r.name + "' has " +
                             std::to_string(r.labels.size()) + " labels for " +
                             std::to_string(mesh.tetCount()) + " tets");
  return r.labels;
}

}  // namespace

std::vector<InterfaceReference> interfaceReferences(const TetMesh& input,
                                                    const std::vector<std::string>& streamSets) {
  std::vector<InterfaceReference> out;
  for (const std::string& name : streamSets) {
    const int index = input.findRegions(name);
    if (index < 0)
      throw std::runtime_error("the stream has region set '" + name +
                               "', the input mesh does not: is it the stream of this mesh?");
    InterfaceReference r;
    r.set = name;
    r.surface = interfaceSurface(input, labelsOf(input, size_t(index), "the input mesh"));
    out.push_back(std::move(r));
  }
  // A TriangleBvh refers to its surface, so the BVHs are built once no surface moves any more.
  for (InterfaceReference& r : out)
    if (!r.surface.tris.empty()) r.bvh = std::make_unique<TriangleBvh>(r.surface);
  return out;
}

double quantizationFloor(const format::Header& header) {
  const double steps = double((uint64_t(1) << header.coordBits) - 1);
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double halfStep = 0.5 * (header.bboxMax[k] - header.bboxMin[k]) / steps;
    d2 += halfStep * halfStep;
  }
  return std::sqrt(d2);
}

double boundaryAllowance(double boundaryPercent, double boundaryBoundPercent, double tolerance,
                         double floorPercent) {
  return std::min(boundaryBoundPercent, boundaryPercent * (1 + tolerance)) + 2 * floorPercent;
}

bool withinBoundaryError(const InterfaceQuality& q, double allowance) {
  return q.measured && q.distance.hausdorff <= allowance;
}

InterfaceMeasurer::InterfaceMeasurer(const std::vector<InterfaceReference>& refs,
                                     const DistanceOptions& options, double diagonal)
    : refs_(refs), options_(options), diagonal_(diagonal), previousKey_(refs.size()) {}

InterfaceQuality InterfaceMeasurer::measureSet(size_t set, const Surface& s) const {
  const InterfaceReference& ref = refs_[set];
  InterfaceQuality q;
  q.set = ref.set;
  q.triangles = s.tris.size();
  if (s.tris.empty() && ref.surface.tris.empty()) return q;  // the same (empty) surface
  if (s.tris.empty() || ref.surface.tris.empty()) {
    q.measured = false;
    q.distance = noDistance();
    return q;
  }
  q.distance = percentDistance(s, ref.surface, *ref.bvh, options_, diagonal_);
  return q;
}

std::vector<InterfaceQuality> InterfaceMeasurer::measure(const TetMesh& level) {
  const bool havePrevious = previous_.size() == refs_.size();
  std::vector<InterfaceQuality> out;
  for (size_t set = 0; set < refs_.size(); ++set) {
    const Surface s = interfaceSurface(level, labelsOf(level, set, "a level of the stream"));
    std::vector<std::array<double, 9>> key = canonicalTriangles(s);
    if (havePrevious && key == previousKey_[set]) {
      InterfaceQuality q = previous_[set];
      q.distance.queries = q.distance.splits = 0;
      out.push_back(q);
      continue;
    }
    out.push_back(measureSet(set, s));
    previousKey_[set] = std::move(key);
  }
  previous_ = out;
  return out;
}

}  // namespace tetspray::quality
