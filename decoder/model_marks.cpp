// Boundary degrees for version 5's marking contexts (decoder/model_marks.h): the number of
// boundary triangles through each vertex, kept through the splits by both coder sides.
#include "decoder/model_marks.h"

namespace tetspray {

void initBorderDegrees(const RefineMesh& mesh, MarkHistory& h) {
  h.borderReady = true;
  h.borderDegree.assign(mesh.vertexCount(), 0);
  const std::vector<uint8_t> flags = boundaryFaceFlags(mesh.tets, mesh.vertexCount());
  for (size_t t = 0; t < mesh.tets.size(); ++t)
    for (int f = 0; f < 4; ++f)
      if (flags[t] & (1u << f))
        for (uint32_t x : tetFace(mesh.tets[t], f)) ++h.borderDegree[x];
}

// Which boundary triangles change at a split (as in updateBoundaryFaces, decoder/refine.cpp):
//  - those opposite v keep their vertices;
//  - each boundary triangle through v is (v, a, b) for a border edge a -> b of v's link (an edge
//    of one link triangle only). Off the walk it goes with its link triangle: to the new vertex
//    if the new vertex took that triangle. On the walk it goes the other way: where the walk
//    runs a -> b, the triangle (on its left) went to the new vertex, but the new tet of that walk
//    edge now covers that face and leaves its own face (v, a, b) on the boundary; where the walk
//    runs b -> a, the triangle stayed with v and the new tet's face (new, a, b) is the boundary;
//  - an open walk's new tets add the boundary triangles (new, s, v) and (new, e, v) at its ends
//    s and e.
// So v gives the new vertex the border edges that moved, both gain 2 at an open walk, and s and
// e gain 1 each; every other vertex keeps its count. A split inside the mesh changes nothing.
void updateBorderDegrees(const Link& link, const Walk& walk, uint32_t v, uint32_t created,
                         MarkHistory& h) {
  std::vector<uint32_t>& degree = h.borderDegree;
  degree.resize(size_t(created) + 1, 0);
  degree[created] = 0;
  if (!link.open) return;
  const std::vector<uint32_t>& at = link.walkPos;
  const size_t n = walk.verts.size();
  // Whether a -> b is the walk edge from position i to position i + 1 (or the closing edge).
  auto walkRuns = [&](uint32_t a, uint32_t b) {
    const uint32_t i = at[a], j = at[b];
    if (i == kNone || j == kNone) return false;
    return i + 1 < n ? j == i + 1 : !walk.open && j == 0;
  };
  unsigned moved = 0;
  for (size_t t = 0; t < link.tris.size(); ++t) {
    const auto& tri = link.tris[t];
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = tri[e], b = tri[(e + 1) % 3];
      if (link.triangleWith(b, a) != kNone) continue;  // not a border edge
      const bool toNew = walkRuns(a, b) ? false : walkRuns(b, a) ? true : link.side[t] != 0;
      moved += toNew;
    }
  }
  // (The counts are exact for the levels a valid stream makes; a hostile stream's may drift, alike
  // on both sides, and only choose contexts. None can wrap: a split adds at most 2 to a count.)
  const uint32_t ends = walk.open ? 2 : 0;
  degree[v] = (degree[v] > moved ? degree[v] - moved : 0) + ends;
  degree[created] = moved + ends;
  if (walk.open) {
    ++degree[link.verts[walk.verts[0]]];
    ++degree[link.verts[walk.verts[n - 1]]];
  }
}

}  // namespace tetspray
