#include "encoder/level_distance.h"

#include <algorithm>
#include <cmath>

namespace tetspray {

namespace {

// Input points measured against a level: every face's first corner and centroid up to this many,
// else those of every k-th face (the shared meshes up to the elbow's 1,678 faces are read whole).
constexpr size_t kInputSamples = 4096;

}  // namespace

InputSurfaceDistance::InputSurfaceDistance(const std::vector<glm::dvec3>& positions,
                                           std::vector<Tri> inputFaces)
    : pos_(positions), inputFaces_(std::move(inputFaces)) {}

InputSurfaceDistance::~InputSurfaceDistance() = default;

void InputSurfaceDistance::buildInput() const {
  if (inputBvh_) return;
  input_ = std::make_unique<quality::Surface>();
  input_->points = pos_;
  input_->tris = inputFaces_;
  inputBvh_ = std::make_unique<quality::TriangleBvh>(*input_);
}

double InputSurfaceDistance::farthestFrom(const std::vector<Tri>& faces) const {
  if (inputFaces_.empty() || faces.empty()) return 0;
  buildInput();
  double worst2 = 0;
  for (const Tri& f : faces) {
    const glm::dvec3 a = pos_[f[0]], b = pos_[f[1]], c = pos_[f[2]];
    for (const glm::dvec3& p : {(a + b + c) / 3.0, (a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0})
      worst2 = std::max(worst2, inputBvh_->nearest(p, worst2).distance2);
  }
  return std::sqrt(worst2);
}

LevelDistance InputSurfaceDistance::measure(const std::vector<Tri>& levelFaces) const {
  LevelDistance out;
  if (inputFaces_.empty() || levelFaces.empty()) return out;
  buildInput();
  quality::Surface level;
  level.points = pos_;
  level.tris = levelFaces;
  const quality::TriangleBvh levelBvh(level);
  // Each query may stop as soon as its point is known to be no farther than the largest distance
  // so far (TriangleBvh::nearest): the maximum and its face come out as with exact queries.
  double worst2 = 0;
  size_t worstTri = 0;
  for (size_t t = 0; t < level.tris.size(); ++t) {
    const glm::dvec3 a = pos_[level.tris[t][0]], b = pos_[level.tris[t][1]],
                     c = pos_[level.tris[t][2]];
    for (const glm::dvec3& p : {(a + b + c) / 3.0, (a + b) / 2.0, (b + c) / 2.0, (c + a) / 2.0}) {
      const double d2 = inputBvh_->nearest(p, worst2).distance2;
      if (d2 > worst2) worst2 = d2, worstTri = t;
    }
  }
  // The input's side, at most kInputSamples points: a large input's boundary would otherwise be
  // read whole at every measured batch (kiefer's 25,696 faces made its encoding 3 times slower).
  const size_t stride = (2 * inputFaces_.size() + kInputSamples - 1) / kInputSamples;
  for (size_t i = 0; i < inputFaces_.size(); i += stride)
    for (const glm::dvec3& p : {pos_[inputFaces_[i][0]], input_->centroid(i)}) {
      const quality::Nearest n = levelBvh.nearest(p, worst2);
      if (n.distance2 > worst2) worst2 = n.distance2, worstTri = n.tri;
    }
  out.distance = std::sqrt(worst2);
  out.worstFace = level.tris[worstTri];
  return out;
}

void currentBoundary(const CollapseMesh& mesh, std::vector<Tri>& out) {
  out.clear();
  for (uint32_t v = 0; v < mesh.vertexSlots(); ++v) {
    if (!mesh.alive(v) || !mesh.onBoundary(v)) continue;
    for (const Tri& f : mesh.boundaryFaces(v))
      if (v == std::min({f[0], f[1], f[2]})) out.push_back(f);  // each face once
  }
}

LevelDistance InputBoundaryDistance::measure() const {
  currentBoundary(mesh_, faces_);
  return surface_.measure(faces_);
}

LevelDistance InputBoundaryDistance::measureAfter(
    const std::vector<std::pair<uint32_t, uint32_t>>& batch) const {
  currentBoundary(mesh_, faces_);
  onto_.resize(mesh_.vertexSlots(), kNone);
  for (const auto& [v2, v1] : batch) onto_[v2] = v1;
  // The stars of a batch's collapses are disjoint: a face holds the vertices of one at most.
  size_t kept = 0;
  for (Tri f : faces_) {
    for (uint32_t& x : f)
      if (onto_[x] != kNone) x = onto_[x];
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;  // it goes with its edge
    faces_[kept++] = f;
  }
  faces_.resize(kept);
  for (const auto& c : batch) onto_[c.first] = kNone;
  return surface_.measure(faces_);
}

}  // namespace tetspray
