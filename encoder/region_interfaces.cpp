// Region interfaces in the simplifier: see region_interfaces.h.
#include "encoder/region_interfaces.h"

#include <algorithm>
#include <map>

namespace tetspray {

std::vector<uint32_t> regionClasses(const std::vector<CellLabels>& regions, size_t tetCount) {
  if (regions.empty()) return {};
  std::map<std::vector<int32_t>, uint32_t> ids;
  std::vector<uint32_t> cls(tetCount);
  std::vector<int32_t> key(regions.size());
  for (size_t t = 0; t < tetCount; ++t) {
    for (size_t r = 0; r < regions.size(); ++r) key[r] = regions[r].labels.at(t);
    cls[t] = ids.emplace(key, uint32_t(ids.size())).first->second;
  }
  if (ids.size() < 2) return {};
  return cls;
}

std::vector<Tri> interfaceFaces(const std::vector<Tet>& tets,
                                const std::vector<uint32_t>& tetClass) {
  std::vector<Tri> out;
  if (tetClass.empty()) return out;
  std::vector<std::pair<std::array<uint32_t, 3>, uint32_t>> keyed;
  keyed.reserve(tets.size() * 4);
  for (uint32_t t = 0; t < tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      Tri s = tetFace(tets[t], f);
      std::sort(s.begin(), s.end());
      keyed.push_back({s, t * 4 + uint32_t(f)});
    }
  std::sort(keyed.begin(), keyed.end());
  for (size_t i = 0; i + 1 < keyed.size(); ++i) {
    if (keyed[i].first != keyed[i + 1].first) continue;
    const uint32_t a = keyed[i].second / 4, b = keyed[i + 1].second / 4;
    if (tetClass[a] != tetClass[b]) {
      const uint32_t from = tetClass[a] < tetClass[b] ? keyed[i].second : keyed[i + 1].second;
      out.push_back(tetFace(tets[from / 4], int(from % 4)));
    }
    ++i;
  }
  return out;
}

RegionInterfaces::RegionInterfaces(const CollapseMesh& mesh, std::vector<uint32_t> tetClass)
    : mesh_(mesh), tetClass_(std::move(tetClass)) {
  for (uint32_t c : tetClass_) {
    if (c >= alive_.size()) alive_.resize(c + 1, 0);
    ++alive_[c];
  }
}

bool RegionInterfaces::allows(uint32_t v2, uint32_t v1) const {
  if (tetClass_.empty()) return true;
  const std::vector<uint32_t>& star = mesh_.star(v2);
  if (star.empty()) return true;
  const uint32_t first = tetClass_[star[0]];
  if (std::all_of(star.begin(), star.end(), [&](uint32_t t) { return tetClass_[t] == first; })) {
    // Inside one region; the tets around the edge are all of it, so only its count matters.
    uint32_t ring = 0;
    for (uint32_t t : star) ring += hasTetVertex(mesh_.tet(t), v1);
    return ring < alive_[first];
  }
  counts_.clear();
  for (uint32_t t : star) {
    const uint32_t c = tetClass_[t];
    auto it =
        std::find_if(counts_.begin(), counts_.end(), [c](const Count& n) { return n.cls == c; });
    if (it == counts_.end()) it = counts_.insert(counts_.end(), Count{c, 0, 0});
    ++it->star;
    it->ring += hasTetVertex(mesh_.tet(t), v1);
  }
  // Along the interface: the edge has tets of every class v2 touches; and no class loses its last.
  return std::all_of(counts_.begin(), counts_.end(),
                     [&](const Count& n) { return n.ring > 0 && n.ring < alive_[n.cls]; });
}

uint32_t RegionInterfaces::across(uint32_t v, uint32_t t, uint32_t a, uint32_t b) const {
  for (uint32_t u : mesh_.star(v)) {
    if (u == t) continue;
    const Tet& q = mesh_.tet(u);
    if (hasTetVertex(q, a) && hasTetVertex(q, b)) return u;
  }
  return kNone;
}

bool RegionInterfaces::onInterface(uint32_t v) const {
  if (tetClass_.empty()) return false;
  const std::vector<uint32_t>& star = mesh_.star(v);
  return std::any_of(star.begin(), star.end(),
                     [&](uint32_t t) { return tetClass_[t] != tetClass_[star[0]]; });
}

void RegionInterfaces::facesThrough(uint32_t v, std::vector<Tri>& out) const {
  out.clear();
  if (!onInterface(v)) return;
  for (uint32_t t : mesh_.star(v)) {
    const Tet& tet = mesh_.tet(t);
    uint32_t o[3], k = 0;
    for (uint32_t x : tet)
      if (x != v) o[k++] = x;
    // The faces (v, o[i], o[j]); each shared pair is seen from both tets: keep it from the
    // tet of the lower index.
    for (int i = 0; i < 3; ++i) {
      const uint32_t a = o[i], b = o[(i + 1) % 3];
      const uint32_t u = across(v, t, a, b);
      if (u != kNone && u > t && tetClass_[u] != tetClass_[t]) out.push_back({v, a, b});
    }
  }
}

void RegionInterfaces::currentFaces(std::vector<Tri>& out) const {
  out.clear();
  if (tetClass_.empty()) return;
  std::vector<Tri> through;
  for (uint32_t v = 0; v < mesh_.vertexSlots(); ++v) {
    if (!mesh_.alive(v)) continue;
    facesThrough(v, through);
    for (const Tri& f : through)
      if (v < f[1] && v < f[2]) out.push_back(f);  // from its lowest corner: each face once
  }
}

void RegionInterfaces::finsRemoved(uint32_t v2, uint32_t v1,
                                   std::vector<std::array<uint32_t, 2>>& out) const {
  out.clear();
  if (!onInterface(v2)) return;
  for (uint32_t t : mesh_.star(v2)) {
    const Tet& tet = mesh_.tet(t);
    if (!hasTetVertex(tet, v1)) continue;
    uint32_t o[2], k = 0;
    for (uint32_t x : tet)
      if (x != v1 && x != v2) o[k++] = x;
    const uint32_t x = across(v2, t, o[0], o[1]), y = across(v1, t, o[0], o[1]);
    if (x == kNone || y == kNone) continue;
    const uint32_t c = tetClass_[t];
    if (tetClass_[x] == tetClass_[y] && tetClass_[x] != c) out.push_back({o[0], o[1]});
  }
}

void RegionInterfaces::collapsing(uint32_t v2, uint32_t v1) {
  if (tetClass_.empty()) return;
  for (uint32_t t : mesh_.star(v2))
    if (hasTetVertex(mesh_.tet(t), v1)) --alive_[tetClass_[t]];
}

}  // namespace tetspray
