// Feature edges and corners of a surface: see feature_edges.h.
#include "encoder/feature_edges.h"

#include <algorithm>
#include <cmath>

namespace tetspray {

namespace {

void eraseFrom(std::vector<uint32_t>& list, uint32_t x) {
  auto it = std::find(list.begin(), list.end(), x);
  if (it != list.end()) {
    *it = list.back();
    list.pop_back();
  }
}

double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}  // namespace

FeatureEdges::FeatureEdges(uint32_t vertexSlots, const std::vector<Tri>& surface,
                           const std::vector<std::array<double, 3>>& normals,
                           double featureAngleDeg)
    : feat_(vertexSlots) {
  // Edge -> surface faces, for dihedral angles.
  std::vector<std::pair<Edge, uint32_t>> edgeFaces;
  for (uint32_t i = 0; i < surface.size(); ++i) {
    const Tri& f = surface[i];
    for (int e = 0; e < 3; ++e) {
      uint32_t a = f[e], b = f[(e + 1) % 3];
      edgeFaces.push_back({{std::min(a, b), std::max(a, b)}, i});
    }
  }
  std::sort(edgeFaces.begin(), edgeFaces.end());
  const double cosLimit = std::cos(featureAngleDeg * M_PI / 180.0);
  for (size_t i = 0; i < edgeFaces.size();) {
    size_t j = i + 1;
    while (j < edgeFaces.size() && edgeFaces[j].first == edgeFaces[i].first) ++j;
    // A non-manifold edge is kept as a feature: of the boundary, or where an interface meets the
    // boundary or another interface.
    bool feature = j - i != 2;
    if (j - i == 2)
      feature = dot(normals[edgeFaces[i].second], normals[edgeFaces[i + 1].second]) < cosLimit;
    if (feature) {
      const Edge& e = edgeFaces[i].first;
      feat_[e[0]].push_back(e[1]);
      feat_[e[1]].push_back(e[0]);
      edges_.push_back(e);
      ++edgeCount_;
    }
    i = j;
  }
  for (uint32_t v = 0; v < vertexSlots; ++v)
    if (isCorner(v)) ++cornerCount_;
}

bool FeatureEdges::isFeatureEdge(uint32_t v, uint32_t w) const {
  return std::find(feat_[v].begin(), feat_[v].end(), w) != feat_[v].end();
}

bool FeatureEdges::mergesTwoEdges(uint32_t v2, uint32_t v1) const {
  if (feat_[v2].size() != 2) return false;
  for (uint32_t w : feat_[v2])
    if (w != v1 && isFeatureEdge(v1, w)) return true;
  return false;
}

void FeatureEdges::merge(uint32_t v2, uint32_t v1) {
  for (uint32_t w : feat_[v2]) {
    eraseFrom(feat_[w], v2);
    if (w != v1 && !isFeatureEdge(w, v1)) {
      feat_[w].push_back(v1);
      feat_[v1].push_back(w);
    }
  }
  feat_[v2].clear();
}

}  // namespace tetspray
