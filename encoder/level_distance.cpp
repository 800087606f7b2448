#include "encoder/level_distance.h"

#include <algorithm>
#include <cmath>

namespace tetspray {

namespace {

// Input points measured against a level: every face's first corner and centroid up to this many,
// else those of every k-th face (the shared meshes up to the elbow's 1,678 faces are read whole).
constexpr size_t kInputSamples = 4096;

}  // namespace

InputBoundaryDistance::InputBoundaryDistance(const CollapseMesh& mesh,
                                             const std::vector<glm::dvec3>& positions)
    : mesh_(mesh), pos_(positions) {}

InputBoundaryDistance::~InputBoundaryDistance() = default;

LevelDistance InputBoundaryDistance::measure() const {
  LevelDistance out;
  const std::vector<Tri>& inputFaces = mesh_.inputBoundary();
  if (inputFaces.empty()) return out;
  if (!inputBvh_) {
    input_ = std::make_unique<quality::Surface>();
    input_->points = pos_;
    input_->tris = inputFaces;
    inputBvh_ = std::make_unique<quality::TriangleBvh>(*input_);
  }
  quality::Surface level;
  level.points = pos_;
  for (uint32_t v = 0; v < mesh_.vertexSlots(); ++v) {
    if (!mesh_.alive(v) || !mesh_.onBoundary(v)) continue;
    for (const Tri& f : mesh_.boundaryFaces(v))
      if (v == std::min({f[0], f[1], f[2]})) level.tris.push_back(f);  // each face once
  }
  if (level.tris.empty()) return out;
  const quality::TriangleBvh levelBvh(level);
  double worst2 = 0;
  size_t worstTri = 0;
  for (size_t t = 0; t < level.tris.size(); ++t) {
    const glm::dvec3 a = pos_[level.tris[t][0]], b = pos_[level.tris[t][1]],
                     c = pos_[level.tris[t][2]];
    for (const glm::dvec3& p : {(a + b + c) / 3.0, (a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0}) {
      const double d2 = inputBvh_->nearest(p).distance2;
      if (d2 > worst2) worst2 = d2, worstTri = t;
    }
  }
  // The input's side, at most kInputSamples points: a large input's boundary would otherwise be
  // read whole at every measured batch (kiefer's 25,696 faces made its encoding 3 times slower).
  const size_t stride = (2 * inputFaces.size() + kInputSamples - 1) / kInputSamples;
  for (size_t i = 0; i < inputFaces.size(); i += stride)
    for (const glm::dvec3& p : {pos_[inputFaces[i][0]], input_->centroid(i)}) {
      const quality::Nearest n = levelBvh.nearest(p);
      if (n.distance2 > worst2) worst2 = n.distance2, worstTri = n.tri;
    }
  out.distance = std::sqrt(worst2);
  out.worstFace = level.tris[worstTri];
  return out;
}

}  // namespace tetspray
