// The mesh model's validation and repairs (see mesh.h).
#include "decoder/mesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "decoder/faces.h"
#include "decoder/sort.h"

namespace tetspray {

int TetMesh::findField(const std::string& name) const {
  for (size_t i = 0; i < fields.size(); ++i)
    if (fields[i].name == name) return static_cast<int>(i);
  return -1;
}

int TetMesh::findCellField(const std::string& name) const {
  for (size_t i = 0; i < cellFields.size(); ++i)
    if (cellFields[i].name == name) return static_cast<int>(i);
  return -1;
}

int TetMesh::findRegions(const std::string& name) const {
  for (size_t i = 0; i < regions.size(); ++i)
    if (regions[i].name == name) return static_cast<int>(i);
  return -1;
}

double signedVolume6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double bx = b[0] - a[0], by = b[1] - a[1], bz = b[2] - a[2];
  const double cx = c[0] - a[0], cy = c[1] - a[1], cz = c[2] - a[2];
  const double dx = d[0] - a[0], dy = d[1] - a[1], dz = d[2] - a[2];
  return bx * (cy * dz - cz * dy) + by * (cz * dx - cx * dz) + bz * (cx * dy - cy * dx);
}

int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Shewchuk's static filter for orient3d: the rounding error of the determinant is at most
  // (7 + 56 eps) eps times its permanent. Inside the bound we retry in long double and call the
  // tet degenerate if that cannot decide either.
  const double bx = b[0] - a[0], by = b[1] - a[1], bz = b[2] - a[2];
  const double cx = c[0] - a[0], cy = c[1] - a[1], cz = c[2] - a[2];
  const double dx = d[0] - a[0], dy = d[1] - a[1], dz = d[2] - a[2];
  const double det = bx * (cy * dz - cz * dy) + by * (cz * dx - cx * dz) + bz * (cx * dy - cy * dx);
  const double perm = std::fabs(bx) * (std::fabs(cy * dz) + std::fabs(cz * dy)) +
                      std::fabs(by) * (std::fabs(cz * dx) + std::fabs(cx * dz)) +
                      std::fabs(bz) * (std::fabs(cx * dy) + std::fabs(cy * dx));
  constexpr double eps = std::numeric_limits<double>::epsilon() / 2;
  const double bound = (7.0 + 56.0 * eps) * eps * perm;
  if (det > bound) return 1;
  if (det < -bound) return -1;
  using L = long double;
  const L lbx = L(b[0]) - a[0], lby = L(b[1]) - a[1], lbz = L(b[2]) - a[2];
  const L lcx = L(c[0]) - a[0], lcy = L(c[1]) - a[1], lcz = L(c[2]) - a[2];
  const L ldx = L(d[0]) - a[0], ldy = L(d[1]) - a[1], ldz = L(d[2]) - a[2];
  const L ldet =
      lbx * (lcy * ldz - lcz * ldy) + lby * (lcz * ldx - lcx * ldz) + lbz * (lcx * ldy - lcy * ldx);
  constexpr L leps = std::numeric_limits<L>::epsilon() / 2;
  const L lbound = (7.0L + 56.0L * leps) * leps * static_cast<L>(perm) * 1.01L;
  if (ldet > lbound) return 1;
  if (ldet < -lbound) return -1;
  return 0;
}

const char* problemName(Problem p) {
  switch (p) {
    case Problem::IndexOutOfRange:
      return "index out of range";
    case Problem::RepeatedVertex:
      return "vertex repeated in a tet";
    case Problem::ZeroVolume:
      return "zero-volume tet";
    case Problem::NegativeOrientation:
      return "negatively oriented tet";
    case Problem::DuplicateTet:
      return "duplicate tet";
    case Problem::NonManifoldFace:
      return "non-manifold face";
    case Problem::UnreferencedVertex:
      return "unreferenced vertex";
    case Problem::NonFiniteCoordinate:
      return "non-finite coordinate";
    case Problem::FieldSizeMismatch:
      return "field size mismatch";
    case Problem::CellDataSizeMismatch:
      return "cell data size mismatch";
  }
  return "unknown problem";
}

bool ValidationReport::ok() const {
  for (uint64_t c : counts)
    if (c) return false;
  return true;
}

namespace {

// A tet is usable by the geometric and topological checks when its indices are in range and
// distinct.
bool wellFormed(const Tet& t, size_t nv) {
  for (int i = 0; i < 4; ++i) {
    if (t[i] >= nv) return false;
    for (int j = 0; j < i; ++j)
      if (t[i] == t[j]) return false;
  }
  return true;
}

std::string tetName(uint64_t t) {
  return "tet " + std::to_string(t);
}

}  // namespace

namespace {

FaceRef faceRef(const Tet& tet, size_t t, int f) {
  Tri k = tetFace(tet, f);
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  if (k[1] > k[2]) std::swap(k[1], k[2]);
  if (k[0] > k[1]) std::swap(k[0], k[1]);
  return {(uint64_t(k[0]) << 32) | k[1], k[2], static_cast<uint32_t>(t * 4 + f)};
}

}  // namespace

// A counting sort of the faces into buckets by their lowest vertex, then a sort of each bucket (a
// few dozen faces, decoder/sort.h): several times faster than one sort of millions of faces, and,
// FaceRef's order being total, the same result. One bucket per vertex, or fewer (neighbouring
// vertex numbers share one) where the numbers outrun the faces, so the buckets never need more
// room than the faces.
std::vector<FaceRef> sortedFaces(const std::vector<Tet>& tets, size_t nv) {
  uint64_t top = 0;  // 1 + the highest vertex of a well-formed tet
  size_t count = 0;
  for (const Tet& t : tets)
    if (wellFormed(t, nv)) {
      count += 4;
      for (uint32_t v : t) top = std::max<uint64_t>(top, uint64_t(v) + 1);
    }
  std::vector<FaceRef> faces(count);
  if (count == 0) return faces;
  const uint64_t buckets = std::min<uint64_t>({top, count, uint64_t(1) << 31});
  auto bucketOf = [&](const FaceRef& r) {  // monotone in the lowest vertex; < 2^63 before /
    const uint64_t low = r.hi >> 32;
    return size_t(buckets == top ? low : low * buckets / top);
  };
  // end[b + 1] first counts bucket b's faces; after the sums end[b] is where bucket b starts,
  // and after the filling, where it ends.
  std::vector<size_t> end(size_t(buckets) + 1, 0);
  for (size_t t = 0; t < tets.size(); ++t)
    if (wellFormed(tets[t], nv))
      for (int f = 0; f < 4; ++f) ++end[bucketOf(faceRef(tets[t], t, f)) + 1];
  for (size_t b = 0; b < buckets; ++b) end[b + 1] += end[b];
  for (size_t t = 0; t < tets.size(); ++t)
    if (wellFormed(tets[t], nv))
      for (int f = 0; f < 4; ++f) {
        const FaceRef r = faceRef(tets[t], t, f);
        faces[end[bucketOf(r)]++] = r;
      }
  for (size_t b = 0; b < buckets; ++b)
    sortAscending(faces.begin() + ptrdiff_t(b ? end[b - 1] : 0), faces.begin() + ptrdiff_t(end[b]));
  return faces;
}

ValidationReport validate(const TetMesh& mesh, size_t maxFindings) {
  ValidationReport r;
  auto add = [&](Problem p, uint64_t where, std::string msg) {
    if (r.counts[static_cast<size_t>(p)]++ < maxFindings)
      r.findings.push_back({p, where, std::move(msg)});
  };
  const size_t nv = mesh.vertexCount();

  for (size_t v = 0; v < nv; ++v) {
    const Vec3& p = mesh.positions[v];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      add(Problem::NonFiniteCoordinate, v,
          "vertex " + std::to_string(v) + ": non-finite coordinate");
  }
  for (size_t i = 0; i < mesh.fields.size(); ++i) {
    const Field& f = mesh.fields[i];
    if (f.components < 1 || f.values.size() != static_cast<uint64_t>(f.components) * nv)
      add(Problem::FieldSizeMismatch, i,
          "field '" + f.name + "': " + std::to_string(f.values.size()) + " values for " +
              std::to_string(nv) + " vertices of " + std::to_string(f.components) + " components");
  }
  const size_t nt = mesh.tetCount();
  for (size_t i = 0; i < mesh.cellFields.size(); ++i) {
    const Field& f = mesh.cellFields[i];
    if (f.components < 1 || f.values.size() != static_cast<uint64_t>(f.components) * nt)
      add(Problem::CellDataSizeMismatch, i,
          "cell field '" + f.name + "': " + std::to_string(f.values.size()) + " values for " +
              std::to_string(nt) + " tets of " + std::to_string(f.components) + " components");
  }
  for (size_t i = 0; i < mesh.regions.size(); ++i) {
    const CellLabels& r = mesh.regions[i];
    if (r.labels.size() != nt)
      add(Problem::CellDataSizeMismatch, i,
          "region set '" + r.name + "': " + std::to_string(r.labels.size()) + " labels for " +
              std::to_string(nt) + " tets");
  }

  std::vector<char> referenced(nv, 0);
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const Tet& tet = mesh.tets[t];
    bool ok = true;
    for (int i = 0; i < 4; ++i) {
      if (tet[i] >= nv) {
        add(Problem::IndexOutOfRange, t,
            tetName(t) + ": vertex " + std::to_string(tet[i]) + " out of range (" +
                std::to_string(nv) + " vertices)");
        ok = false;
      } else {
        referenced[tet[i]] = 1;
      }
    }
    for (int i = 0; i < 4 && ok; ++i)
      for (int j = 0; j < i && ok; ++j)
        if (tet[i] == tet[j]) {
          add(Problem::RepeatedVertex, t,
              tetName(t) + ": vertex " + std::to_string(tet[i]) + " repeated");
          ok = false;
        }
    if (!ok) continue;
    bool finite = true;
    for (uint32_t v : tet)
      for (double x : mesh.positions[v]) finite = finite && std::isfinite(x);
    if (!finite) continue;  // reported as a non-finite coordinate, no orientation to speak of
    const Vec3 &a = mesh.positions[tet[0]], &b = mesh.positions[tet[1]],
               &c = mesh.positions[tet[2]], &d = mesh.positions[tet[3]];
    int o = orientation(a, b, c, d);
    if (o == 0)
      add(Problem::ZeroVolume, t, tetName(t) + ": zero volume");
    else if (o < 0)
      add(Problem::NegativeOrientation, t, tetName(t) + ": negatively oriented");
  }
  for (size_t v = 0; v < nv; ++v)
    if (!referenced[v])
      add(Problem::UnreferencedVertex, v, "vertex " + std::to_string(v) + ": in no tet");

  // Duplicate tets: sort the tets' sorted vertex quadruples.
  std::vector<std::pair<Tet, uint32_t>> keys;
  keys.reserve(mesh.tets.size());
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    if (!wellFormed(mesh.tets[t], nv)) continue;
    Tet k = mesh.tets[t];
    std::sort(k.begin(), k.end());
    keys.push_back({k, static_cast<uint32_t>(t)});
  }
  std::sort(keys.begin(), keys.end());
  for (size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first)
      add(Problem::DuplicateTet, keys[i].second,
          tetName(keys[i].second) + ": same vertices as " + tetName(keys[i - 1].second));

  std::vector<FaceRef> faces = sortedFaces(mesh.tets, mesh.vertexCount());
  forEachFaceRun(faces, [&](size_t b, size_t e) {
    if (e - b > 2) {
      const Tri k = faces[b].key();
      add(Problem::NonManifoldFace, faces[b].tet(),
          "triangle (" + std::to_string(k[0]) + ", " + std::to_string(k[1]) + ", " +
              std::to_string(k[2]) + ") shared by " + std::to_string(e - b) + " tets");
    }
  });
  return r;
}

size_t fixOrientation(TetMesh& mesh) {
  size_t flipped = 0;
  const size_t nv = mesh.vertexCount();
  for (Tet& t : mesh.tets) {
    if (!wellFormed(t, nv)) continue;
    if (orientation(mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]],
                    mesh.positions[t[3]]) < 0) {
      std::swap(t[2], t[3]);
      ++flipped;
    }
  }
  return flipped;
}

size_t dropUnreferencedVertices(TetMesh& mesh, std::vector<uint32_t>* oldToNew) {
  const size_t nv = mesh.vertexCount();
  std::vector<uint32_t> map(nv, kNone);
  for (const Tet& t : mesh.tets)
    for (uint32_t v : t)
      if (v < nv) map[v] = 0;
  uint32_t next = 0;
  for (size_t v = 0; v < nv; ++v)
    if (map[v] == 0) map[v] = next++;
  const size_t dropped = nv - next;
  if (dropped) {
    for (size_t v = 0; v < nv; ++v)
      if (map[v] != kNone) mesh.positions[map[v]] = mesh.positions[v];
    mesh.positions.resize(next);
    for (Tet& t : mesh.tets)
      for (uint32_t& v : t)
        if (v < nv) v = map[v];
    for (Field& f : mesh.fields) {
      const size_t c = static_cast<size_t>(f.components);
      if (f.values.size() != c * nv) continue;  // inconsistent already; validate() reports it
      for (size_t v = 0; v < nv; ++v)
        if (map[v] != kNone)
          for (size_t k = 0; k < c; ++k) f.values[map[v] * c + k] = f.values[v * c + k];
      f.values.resize(c * next);
    }
  }
  if (oldToNew) *oldToNew = std::move(map);
  return dropped;
}

std::vector<Tri> boundaryTriangles(const TetMesh& mesh) {
  return boundaryTriangles(mesh.tets, mesh.vertexCount());
}

std::vector<Tri> boundaryTriangles(const std::vector<Tet>& tets, size_t vertexCount) {
  std::vector<Tri> out;
  boundaryTrianglesFromFlags(tets, boundaryFaceFlags(tets, vertexCount), out);
  return out;
}

std::vector<uint8_t> boundaryFaceFlags(const std::vector<Tet>& tets, size_t vertexCount) {
  std::vector<FaceRef> faces = sortedFaces(tets, vertexCount);
  std::vector<uint8_t> flags(tets.size(), 0);
  forEachFaceRun(faces, [&](size_t b, size_t e) {
    if (e - b == 1) flags[faces[b].tet()] |= uint8_t(1u << faces[b].face());
  });
  return flags;
}

void boundaryTrianglesFromFlags(const std::vector<Tet>& tets, const std::vector<uint8_t>& flags,
                                std::vector<Tri>& out) {
  const size_t n = std::min(tets.size(), flags.size());
  // Most tets of a large mesh have no boundary face: skip their flags eight at a time. The
  // triangles are counted first so that `out` is allocated once, at its exact size.
  auto forEachFlagged = [&](auto fn) {
    size_t t = 0;
    for (; t + 8 <= n; t += 8) {
      uint64_t word;
      std::memcpy(&word, flags.data() + t, 8);
      if (word)
        for (size_t k = t; k < t + 8; ++k)
          if (flags[k]) fn(k, flags[k]);
    }
    for (; t < n; ++t)
      if (flags[t]) fn(t, flags[t]);
  };
  size_t count = 0;
  forEachFlagged(
      [&](size_t, uint8_t f) { count += (f & 1) + (f >> 1 & 1) + (f >> 2 & 1) + (f >> 3 & 1); });
  out.clear();
  out.reserve(count);
  forEachFlagged([&](size_t t, uint8_t f) {
    for (int k = 0; k < 4; ++k)
      if (f >> k & 1) out.push_back(tetFace(tets[t], k));
  });
}

void boundaryTetsOf(const std::vector<Tet>& tets, const std::vector<Tri>& tris,
                    std::vector<uint32_t>& out) {
  out.resize(tris.size());
  // A boundary face belongs to one tet only, so the first tet from here on that has the triangle
  // as one of its faces (exactly, as tetFace() orients it) is the one it came from.
  size_t t = 0;
  int face = 0;
  for (size_t i = 0; i < tris.size(); ++i) {
    while (t < tets.size() && tetFace(tets[t], face) != tris[i]) {
      if (++face == 4) {
        face = 0;
        ++t;
      }
    }
    if (t == tets.size()) {
      out.resize(i);  // shrinks: never allocates
      return;
    }
    out[i] = static_cast<uint32_t>(t);
  }
}

Incidence vertexTets(const TetMesh& mesh) {
  const size_t nv = mesh.vertexCount();
  Incidence inc;
  inc.offsets.assign(nv + 1, 0);
  for (const Tet& t : mesh.tets)
    for (uint32_t v : t)
      if (v < nv) ++inc.offsets[v + 1];
  for (size_t v = 0; v < nv; ++v) inc.offsets[v + 1] += inc.offsets[v];
  inc.tetIds.resize(inc.offsets[nv]);
  std::vector<uint32_t> fill(inc.offsets.begin(), inc.offsets.end() - 1);
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (uint32_t v : mesh.tets[t])
      if (v < nv) inc.tetIds[fill[v]++] = static_cast<uint32_t>(t);
  return inc;
}

std::vector<Edge> edges(const TetMesh& mesh) {
  std::vector<Edge> e;
  e.reserve(mesh.tets.size() * 6);
  const size_t nv = mesh.vertexCount();
  for (const Tet& t : mesh.tets) {
    if (!wellFormed(t, nv)) continue;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) e.push_back({std::min(t[i], t[j]), std::max(t[i], t[j])});
  }
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

std::vector<std::array<uint32_t, 4>> faceAdjacency(const TetMesh& mesh,
                                                   uint64_t* nonManifoldFaces) {
  std::vector<std::array<uint32_t, 4>> adj(mesh.tets.size(), {kNone, kNone, kNone, kNone});
  uint64_t nonManifold = 0;
  std::vector<FaceRef> faces = sortedFaces(mesh.tets, mesh.vertexCount());
  forEachFaceRun(faces, [&](size_t b, size_t e) {
    if (e - b == 2) {
      adj[faces[b].tet()][faces[b].face()] = faces[b + 1].tet();
      adj[faces[b + 1].tet()][faces[b + 1].face()] = faces[b].tet();
    } else if (e - b > 2) {
      ++nonManifold;
    }
  });
  if (nonManifoldFaces) *nonManifoldFaces = nonManifold;
  return adj;
}

size_t connectedComponents(const TetMesh& mesh, std::vector<uint32_t>* componentOfTet) {
  const size_t nv = mesh.vertexCount();
  std::vector<uint32_t> parent(nv);
  for (size_t v = 0; v < nv; ++v) parent[v] = static_cast<uint32_t>(v);
  auto find = [&](uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Tet& t : mesh.tets) {
    if (t[0] >= nv) continue;
    for (int i = 1; i < 4; ++i) {
      if (t[i] >= nv) continue;
      uint32_t a = find(t[0]), b = find(t[i]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<uint32_t> id(nv, kNone);
  uint32_t count = 0;
  if (componentOfTet) componentOfTet->assign(mesh.tets.size(), kNone);
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    if (mesh.tets[t][0] >= nv) continue;
    uint32_t r = find(mesh.tets[t][0]);
    if (id[r] == kNone) id[r] = count++;
    if (componentOfTet) (*componentOfTet)[t] = id[r];
  }
  return count;
}

}  // namespace tetspray
