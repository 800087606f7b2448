// Collapse costs: see collapse_cost.h.
#include "encoder/collapse_cost.h"

#include <algorithm>
#include <cmath>

namespace tetspray {

namespace {

// Default mode: the weight of the edge length (in diagonals) beside the visible error. Small
// enough that it only orders collapses whose visible errors are equal (interior ones, flat
// boundary regions): an edge as long as the diagonal weighs as much as 0.01 % of it.
constexpr double kLengthWeight = 1e-4;

// Default mode: the weight of the reverse distance (see collapse_cost.h) beside the quadric's.
// Measured on the shared meshes with 0.5, 0.75 and 1 (the mean of log10 Hausdorff over the bytes,
// the levels that rise, the bytes until the boundary stays within 1 % and 0.5 %): 3/4 did best
// on the first two, and every weight did better than none on every mesh but the Cylinder.
constexpr double kReverseWeight = 0.75;

glm::dvec3 toVec(const std::array<int32_t, 3>& q) {
  return {double(q[0]), double(q[1]), double(q[2])};
}

}  // namespace

void faceNormals(const std::vector<Tri>& faces, const std::vector<glm::dvec3>& p,
                 std::vector<glm::dvec3>& normals, std::vector<double>& doubleAreas) {
  normals.resize(faces.size());
  doubleAreas.resize(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) {
    const Tri& f = faces[i];
    glm::dvec3 n = glm::cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]]);
    const double len = glm::length(n);
    if (len > 0) n /= len;
    normals[i] = n;
    doubleAreas[i] = len;
  }
}

// ---- Paper mode -------------------------------------------------------------------------------

PaperCost::PaperCost(const CollapseMesh& mesh, const std::vector<std::array<int32_t, 3>>& q,
                     const std::vector<glm::dvec3>& normals, const std::vector<double>& doubleAreas)
    : mesh_(mesh), q_(q), quadric_(mesh.vertexSlots()) {
  const std::vector<Tri>& faces = mesh.inputBoundary();
  for (size_t i = 0; i < faces.size(); ++i) {
    const double d = -glm::dot(normals[i], toVec(q[faces[i][0]]));
    for (uint32_t v : faces[i]) quadric_[v].addPlane(normals[i], d, doubleAreas[i] / 2);
  }
}

double PaperCost::operator()(uint32_t v2, uint32_t v1) const {
  const glm::dvec3 p1 = toVec(q_[v1]), d = p1 - toVec(q_[v2]);
  return glm::dot(d, d) +
         (mesh_.onBoundary(v2) ? 10.0 * std::max(0.0, quadric_[v2].eval(p1)) : 0.0);
}

// ---- Default mode -----------------------------------------------------------------------------

VisibleCost::VisibleCost(const QuantizedMesh& m, const CollapseMesh& mesh,
                         const RegionInterfaces& interfaces, std::vector<glm::dvec3> pos,
                         const std::vector<Tri>& boundary, const std::vector<glm::dvec3>& normals,
                         const FeatureEdges& features)
    : m_(m),
      mesh_(mesh),
      interfaces_(interfaces),
      pos_(std::move(pos)),
      quadric_(pos_.size()),
      fieldError_(pos_.size(), 0.0) {
  for (size_t i = 0; i < boundary.size(); ++i) {
    const Tri& f = boundary[i];
    const glm::dvec3& n = normals[i];
    if (n == glm::dvec3(0.0)) continue;
    const double d = -glm::dot(n, pos_[f[0]]);
    for (uint32_t v : f) quadric_[v].addPlane(n, d, 1);
    // At a feature edge, the plane through the edge across this face holds its vertices on the
    // feature line (Garland and Heckbert's boundary planes).
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = f[e], b = f[(e + 1) % 3];
      if (!features.isFeatureEdge(a, b)) continue;
      glm::dvec3 across = glm::cross(pos_[b] - pos_[a], n);
      const double len = glm::length(across);
      if (len == 0) continue;
      across /= len;
      const double da = -glm::dot(across, pos_[a]);
      quadric_[a].addPlane(across, da, 1);
      quadric_[b].addPlane(across, da, 1);
    }
  }
}

// The largest change of a field component between the two vertices, as a fraction of the
// component's range.
double VisibleCost::fieldChange(uint32_t v2, uint32_t v1) const {
  double change = 0;
  for (const QuantizedField& f : m_.fields) {
    const size_t c = size_t(f.components);
    int most = 0;
    for (size_t k = 0; k < c; ++k)
      most = std::max(most, std::abs(int(f.values[v2 * c + k]) - int(f.values[v1 * c + k])));
    if (f.max > 0) change = std::max(change, most / double(f.max));
  }
  return change;
}

// The largest distance of v2 from the planes of its faces (boundary or interface) with v1 in its
// place (the faces through v1 vanish in the collapse; a face that would be flat has no plane and
// is skipped: the collapse checks refuse it).
double VisibleCost::reverseDistance(const std::vector<Tri>& faces, uint32_t v2, uint32_t v1) const {
  double worst = 0;
  for (const Tri& f : faces) {
    if (f[0] == v1 || f[1] == v1 || f[2] == v1) continue;
    glm::dvec3 c[3];
    for (int i = 0; i < 3; ++i) c[i] = pos_[f[i] == v2 ? v1 : f[i]];
    const glm::dvec3 n = glm::cross(c[1] - c[0], c[2] - c[0]);
    const double len = glm::length(n);
    if (len > 0) worst = std::max(worst, std::abs(glm::dot(n, pos_[v2] - c[0])) / len);
  }
  return worst;
}

// For v2 on a region interface: the reverse distance over its interface faces, weighted as the
// boundary's (into `reverse`, where it is larger), and the bound of the fins the collapse
// removes, as the result.
double VisibleCost::interfaceErrors(uint32_t v2, uint32_t v1, double& reverse) const {
  interfaces_.facesThrough(v2, faces_);
  if (faces_.empty()) return 0;
  reverse = std::max(reverse, kReverseWeight * reverseDistance(faces_, v2, v1));
  interfaces_.finsRemoved(v2, v1, fins_);
  double fin = 0;
  for (const auto& ab : fins_)
    for (uint32_t x : ab) fin = std::max(fin, glm::length(pos_[x] - pos_[v1]));
  return fin;
}

double VisibleCost::visibleError(uint32_t v2, uint32_t v1) const {
  double squared = std::max(0.0, quadric_[v2].eval(pos_[v1]));
  double reverse = mesh_.onBoundary(v2) ? reverseDistance(mesh_.boundaryFaces(v2), v2, v1) : 0;
  reverse *= kReverseWeight;
  const double fin = interfaces_.any() ? interfaceErrors(v2, v1, reverse) : 0;
  squared += reverse * reverse;
  const double surface = std::max(std::sqrt(squared), fin);
  const double field = m_.fields.empty() ? 0.0 : fieldError_[v2] + fieldChange(v2, v1);
  return std::max(surface, field);
}

double VisibleCost::operator()(uint32_t v2, uint32_t v1) const {
  return visibleError(v2, v1) + kLengthWeight * glm::length(pos_[v1] - pos_[v2]);
}

void VisibleCost::merge(uint32_t v2, uint32_t v1) {
  if (!m_.fields.empty())
    fieldError_[v1] = std::max(fieldError_[v1], fieldError_[v2] + fieldChange(v2, v1));
  quadric_[v1].add(quadric_[v2]);
}

}  // namespace tetspray
