// The mesh that the decoder refines, and the vertex split of Implant Sprays (paper section 4.1).
//
// Shared by the decoder and by the encoder, which replays every split exactly as the decoder will
// perform it, so both sides see the same link orderings and the same vertex numbering. Nothing
// here uses floating point: every decision is made on vertex numbers.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "decoder/bit_reader.h"
#include "decoder/mesh.h"

namespace tetspray {

// The index of the lowest set bit of m != 0.
inline unsigned lowestSetBit(uint64_t m) {
#if defined(__GNUC__)
  return unsigned(__builtin_ctzll(m));
#else
  unsigned i = 0;
  while (!(m & 1)) m >>= 1, ++i;
  return i;
#endif
}

// Connectivity under refinement: tets keep their index when a split relabels them; new tets and
// new vertices are appended. vertexTets[v] lists the tets incident to v (unordered).
struct RefineMesh {
  std::vector<Tet> tets;
  std::vector<std::vector<uint32_t>> vertexTets;
  // The boundary, kept through the splits while trackBoundary is set: bit f of boundaryFaces[t]
  // is set when face f of tet t (tetFace) belongs to no other tet. A split changes only faces at
  // its walk, so this costs O(walk) per split, and the boundary of a level is read off in tet
  // order without sorting its faces (Decoder::boundaryTriangles()). Off, and empty, unless a
  // client asks for the boundary; the encoder's replay of the splits never turns it on.
  std::vector<uint8_t> boundaryFaces;
  bool trackBoundary = false;

  uint32_t vertexCount() const { return static_cast<uint32_t>(vertexTets.size()); }
  // Rebuilds vertexTets from tets (for `vertices` vertices). False if a tet names a vertex out
  // of range or twice.
  bool rebuildIncidence(uint32_t vertices);
};

// The orbital surface of a vertex v (paper section 4.1, Figure 3): the faces of v's tets that are
// opposite v, oriented with normals pointing away from v. Its vertices are numbered 0..d-1 in
// increasing global vertex number; that order is the canonical one both coder sides use.
struct Link {
  std::vector<uint32_t> verts;                // global vertex of each local vertex, ascending
  std::vector<std::array<uint32_t, 3>> tris;  // local vertices, oriented away from v
  std::vector<uint32_t> triTet;               // the tet each triangle comes from
  std::vector<uint32_t> nbrStart, nbrs;       // neighbours of local vertex i, ascending:
                                              // nbrs[nbrStart[i] .. nbrStart[i+1])
                                              // (links of more than kMatrixMax vertices)
  std::vector<uint8_t> onBorder;              // local vertex on the border of an open surface
  // Directed edges of the triangles by their first vertex: the edges a -> outTo[k] of triangle
  // outTri[k] for k in [outStart[a], outStart[a+1]), ascending in outTo, so that a lookup costs
  // O(log degree) even at a vertex of a huge link (a hostile stream's fan of thousands).
  std::vector<uint32_t> outStart, outTo, outTri;
  bool open = false;  // the surface has a border: v is on the mesh boundary

  // Links of up to kMatrixMax vertices (nearly all) keep their directed edges in a d x d table
  // instead: matrix[a * d + b] = 1 + the triangle with edge a -> b, 0 for none.
  static constexpr uint32_t kMatrixMax = 64;
  std::vector<uint16_t> matrix;
  // And their neighbours as bit rows: bit b of nbrRow[a] is set when a and b share an edge. A
  // walk reads the rows of the few vertices it visits, so no list is built for the others.
  uint64_t nbrRow[kMatrixMax];

  uint32_t size() const { return static_cast<uint32_t>(verts.size()); }
  // The triangle that has the directed edge from -> to, or kNone.
  uint32_t triangleWith(uint32_t from, uint32_t to) const {
    if (!matrix.empty()) {
      const uint32_t slot = matrix[size_t(from) * size() + to];
      return slot ? slot - 1 : kNone;
    }
    const uint32_t k = lowerBound(outTo, outStart[from], outStart[from + 1], to);
    return k < outStart[from + 1] && outTo[k] == to ? outTri[k] : kNone;
  }
  bool adjacent(uint32_t a, uint32_t b) const {
    if (!matrix.empty()) return (nbrRow[a] >> b) & 1;
    const uint32_t k = lowerBound(nbrs, nbrStart[a], nbrStart[a + 1], b);
    return k < nbrStart[a + 1] && nbrs[k] == b;
  }
  // The first k in [first, last) with v[k] >= x (v ascending there).
  static uint32_t lowerBound(const std::vector<uint32_t>& v, uint32_t first, uint32_t last,
                             uint32_t x) {
    while (first < last) {
      const uint32_t mid = first + (last - first) / 2;
      if (v[mid] < x)
        first = mid + 1;
      else
        last = mid;
    }
    return first;
  }

  // Scratch space reused from split to split (splits are the decoder's inner loop).
  // Global vertex -> local index while building: localOf[g] is valid while seenIn[g] == build,
  // the number of this build (one entry per mesh vertex, so a lookup is one load and no link
  // needs clearing; both are reset when the count wraps).
  std::vector<uint32_t> localOf, seenIn;
  uint32_t build = 0;
  std::vector<uint64_t> borderIn;  // border edges b -> a as (b << 32) | a
  std::vector<std::array<uint32_t, 3>> edgeScratch;
  mutable std::vector<uint32_t> walkPos, stack, choices;
  mutable std::vector<uint64_t> scores;   // candidate ranking (decoder/model_walk.cpp)
  mutable std::vector<uint32_t> turnPos;  // all kNone between uses (decoder/model_walk.cpp)
  // The flags below are 16-bit for the reason BitModel::seen is (decoder/bit_model.h): stores
  // through an 8-bit type in the inner loop made every vector's pointers reload after them.
  mutable std::vector<uint16_t> relabelMemo;  // per triangle, during one geometry-first walk
  mutable std::vector<uint16_t> ringShift;    // per vertex: 1 + the shift its ring score has, or 0
  mutable std::vector<uint32_t> ringReach;    // per vertex: its largest ranking offset
  mutable uint32_t edgeReach = 0;             // the edge's, in the same units
  mutable bool ringUnshifted = false;         // the whole link is ranked without a shift
  mutable std::vector<uint16_t> side;  // after applySplit: 1 for the triangles the new vertex took
};

// Builds the link of v. Returns false when the orbital surface is not a 2-manifold (an edge in
// more than two of its triangles), which a valid stream never produces.
bool buildLink(const RefineMesh& mesh, uint32_t v, Link& link);

// Coding choices for the skirt walk.
struct WalkCoding {
  bool truncated = false;     // truncated binary codes (default mode) or fixed-length (paper mode)
  bool pruneVisited = false;  // steps exclude vertices already on the walk (default mode)
  bool openStartOnBorder = false;  // open walks name their start among border vertices only
};

// A skirt as a walk on the link: local vertices walk[0], walk[1], ...; for a closed walk the last
// edge returns to walk[0]. The new vertex takes the triangles on the left of the walk (those that
// contain a walk edge in its direction), and every triangle reachable from them without crossing
// the walk.
// `onWalk` marks the local vertices on it, so that membership costs O(1): a walk may be as long as
// the link, and a search of the walk at every step made a split O(d^2).
struct Walk {
  std::vector<uint32_t> verts;
  std::vector<uint16_t> onWalk;  // one flag per link vertex (16-bit: see Link::relabelMemo)
  bool open = false;

  // Empties the walk for a link of d vertices.
  void reset(uint32_t d, bool isOpen) {
    verts.clear();
    onWalk.assign(d, 0);
    open = isOpen;
  }
  void push(uint32_t x) {
    verts.push_back(x);
    onWalk[x] = 1;
  }
  bool contains(uint32_t x) const { return onWalk[x] != 0; }
};

// The candidates for the step after the walk's last vertex (ascending local order).
void walkChoices(const Link& link, const Walk& walk, const WalkCoding& coding,
                 std::vector<uint32_t>& out);
// The candidates for the start vertex.
void startChoices(const Link& link, bool open, const WalkCoding& coding,
                  std::vector<uint32_t>& out);

// Statistics of the bits a walk used, for the paper's Table 1.
struct WalkBits {
  uint64_t start = 0;  // start vertex (and the open/closed bit)
  uint64_t loop = 0;   // steps and stop bits
};

// Reads a walk from `in`. False on a malformed code (bad choice, non-simple walk, cut short).
bool readWalk(BitReader& in, const Link& link, const WalkCoding& coding, Walk& walk,
              WalkBits* bits = nullptr);

// Splits v along the walk (`link` is buildLink(mesh, v) of the mesh as it is): the new vertex
// `created` (== mesh.vertexCount() on entry) takes the triangles left of the walk, and one new tet
// (created, y, x, v) is made for each walk edge x -> y. Every tet stays positively oriented when
// v's tets were. False (mesh untouched) if the walk does not cut the link in two. `undo`, if given,
// receives each tet the split relabels as it was before. With mesh.trackBoundary set,
// mesh.boundaryFaces follows the split (an entry for each new tet).
bool applySplit(RefineMesh& mesh, uint32_t v, const Link& link, const Walk& walk,
                std::vector<std::pair<uint32_t, Tet>>* undo = nullptr);

}  // namespace tetspray
