// One refinement step of stream versions 2 to 6 (docs/FORMAT.md §4.2, §5 – §7), written once for
// both directions: the decoder runs it with DecodingCoders and a source that knows nothing, the
// encoder (encoder/write_lods.cpp) with EncodingCoders and a source that knows the simplifier's
// answers. Everything either side decides — which vertices are visited, which marking bits are
// free, the links, the candidate orders, the predictions and contexts — happens here, once.
//
// Per vertex v = 0 .. V_i - 1 of the level (paper Algorithm 3):
//   skip v if a split earlier in this step blocked it (decoder/model_marks.h), else its mark;
//   if marked: its link; in geometry-first streams the new vertex's position (predicted by v's;
//   version 4 sends a boundary vertex's open bit first and codes it in v's boundary frame,
//   decoder/model_split.h);
//   the skirt walk (decoder/model_walk.h); the split (decoder/refine.h); in walk-first streams the
//   position (predicted by the new vertex's neighbours); each field component (likewise; version
//   4 interpolates it in v's old star); then
//   v's and the new vertex's neighbours are blocked for the rest of the step.
// Marks and walks go to the connectivity section, positions to the geometry section, field values
// to the field section: three range-coded sections read side by side (version 2), or one coder
// passed as all three (version 3).
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/level_check.h"
#include "decoder/model_marks.h"
#include "decoder/model_split.h"
#include "decoder/model_values.h"
#include "decoder/model_walk.h"
#include "decoder/orient.h"
#include "decoder/refine.h"

namespace tetspray {

// The models of all refinement steps: they keep adapting from step to step.
struct LodModels {
  MarkModel marks;
  WalkModel walk;
  ValueModel geometry;
  SplitPositionModel split;        // version 4, geometry first: the boundary frame's models
  std::vector<ValueModel> fields;  // one per field component, header order
  MarkHistory history;
};

// Cost counters (2^-16 bits, decoder/symbol_coder.h) of each symbol kind.
struct LodCosts {
  uint64_t marks = 0, open = 0, start = 0, step = 0, stop = 0, geometry = 0;
  std::vector<uint64_t> fields;  // per field
};

// The mesh state a step works on.
struct LodTarget {
  RefineMesh* mesh = nullptr;
  std::vector<GridPoint>* q = nullptr;
  std::vector<std::vector<uint16_t>>* fields = nullptr;  // per field: components per vertex
  std::vector<uint8_t> fieldComponents;                  // per field
  std::vector<uint32_t> fieldMax;                        // per field: 2^bits - 1
  uint32_t gridMax[3] = {0, 0, 0};
  unsigned gridBits = 16;  // coordinate bits
  bool geometryFirst = false;
  // Version 4's predictions (decoder/model_split.h): the open bit before a geometry-first
  // position, the boundary frame for it, field values interpolated in v's old star.
  bool starPredictors = false;
  // Version 5's contexts: marking and open bits by the boundary degree, no marking bits after the
  // step's last split (decoder/model_marks.h), geometry-first magnitudes by half-bit spread
  // classes (decoder/model_split.h).
  bool version5 = false;
  uint32_t step = 1;  // 1 for the first LOD chunk
  std::vector<std::pair<uint32_t, Tet>>* undo = nullptr;
  // Decoding: test every tet a split makes or relabels for positive orientation (the encoder's
  // own splits need no test).
  bool checkOrientation = false;
};

enum class LodFailure {
  None,
  TooManyMarks,
  BadLink,
  BadWalk,
  TooManyTets,
  NoSeparation,
  BadValue,
  CutShort,
  CountMismatch,
  NotPositive
};

struct LodOutcome {
  LodFailure failure = LodFailure::None;
  uint32_t vertex = 0;  // the vertex being split when it failed
  uint32_t splits = 0;
};

namespace lod_detail {

// The distinct neighbours of the vertex `created` that the split of v along `walk` just made,
// read off v's link (whose `side` flags, as applySplit left them, mark the triangles the new
// vertex took): v, the walk's vertices (each is on a walk edge, so in a new tet (created, y, x,
// v)) and the corners of those triangles. The same set as the vertices of created's tets, in
// another order (v first, then ascending local number); its uses (predictMean) are sums, which
// the order does not change. Reading the link, already in cache, costs a fraction of a pass over
// the new vertex's tets.
inline void newVertexNeighbours(const Link& link, const Walk& walk, uint32_t v,
                                std::vector<uint32_t>& out, std::vector<uint16_t>& seen) {
  // Flags set without a branch on the side flags (a mispredicted branch per triangle cost more
  // than the rest of the function), then read in local order.
  seen.assign(link.size(), 0);
  for (uint32_t x : walk.verts) seen[x] = 1;
  for (size_t t = 0; t < link.tris.size(); ++t) {
    const uint16_t taken = link.side[t] != 0;
    for (uint32_t x : link.tris[t]) seen[x] |= taken;
  }
  out.clear();
  out.push_back(v);
  for (uint32_t x = 0; x < link.size(); ++x)
    if (seen[x]) out.push_back(link.verts[x]);
}

struct Scratch {
  std::vector<uint32_t> nbrs;
  std::vector<uint16_t> seen;  // per link vertex (16-bit: see Link::relabelMemo)
};

// Whether the tets one split made (from firstNew on) and relabelled (undo entries from undoFirst
// on) are positively oriented, now that the new vertex has its position. Every level is valid
// when every split passes (decoder/level_check.h): no later split of the step touches these tets
// (requirement 1 of the batch), and positions never change. Testing each split at once, while
// its tets are still in cache, costs a fraction of a pass over the chunk's tets at its end.
// Geometry first (`proved`), the walk's ranking has already tested some of these tets
// (decoder/model_walk.h): it only ever offers a step whose new tet is positive, so the new tets
// need no second test, and link.relabelMemo holds the answer for each triangle whose tet it asked
// about with v replaced by the new vertex — the same determinant, up to the order of its rows.
// The undo entries from undoFirst on are the triangles of link.side, in triangle order
// (applySplit).
inline bool splitIsPositive(const RefineMesh& mesh, const std::vector<GridPoint>& q,
                            const Link& link, size_t firstNew, bool proved,
                            const std::vector<std::pair<uint32_t, Tet>>& undo, size_t undoFirst) {
  if (!proved) {
    return firstNonPositiveFrom(mesh.tets, q, firstNew) == kNone &&
           firstNonPositive(mesh.tets, q, undo, undoFirst) == kNone;
  }
  size_t i = undoFirst;
  for (size_t t = 0; t < link.tris.size(); ++t) {
    if (!link.side[t]) continue;
    const Tet& tet = mesh.tets[undo[i++].first];
    if (link.relabelMemo[t] != 1 && orient3dExact(q[tet[0]], q[tet[1]], q[tet[2]], q[tet[3]]) <= 0)
      return false;
  }
  return true;
}

template <class C>
bool codePosition(C& c, ValueModel& m, const std::vector<GridPoint>& q, const uint32_t* nbrs,
                  size_t n, const GridPoint& truth, const uint32_t gridMax[3], GridPoint& out) {
  for (int k = 0; k < 3; ++k) {
    const Prediction p = predictMean(
        nbrs, n, [&](uint32_t x) { return int64_t(q[x][k]); }, 0);
    const int64_t value = codeValue(c, m, p, truth[k]);
    if (value < 0 || value > gridMax[k]) return false;
    out[k] = uint32_t(value);
  }
  return true;
}

// The field values of the new vertex `created`, v's split along `link` (after applySplit).
template <class C, class Source>
bool codeFields(C& c, LodModels& models, LodTarget& t, LodCosts& costs, const uint32_t* nbrs,
                size_t n, uint32_t created, Source& src, const Link& link, uint32_t v) {
  StarWeights w;
  const StarWeights* star =
      t.starPredictors && starWeights(link, *t.q, v, (*t.q)[created], t.gridBits, w) ? &w : nullptr;
  size_t model = 0;
  for (size_t f = 0; f < t.fieldComponents.size(); ++f) {
    c.cost.sink = &costs.fields[f];
    std::vector<uint16_t>& values = (*t.fields)[f];
    const unsigned comps = t.fieldComponents[f];
    for (unsigned k = 0; k < comps; ++k, ++model) {
      Prediction p = predictMean(  // its spread class is the context
          nbrs, n, [&](uint32_t x) { return int64_t(values[size_t(x) * comps + k]); }, 0);
      p.value = interpolate(star, p.value, values, comps, k, t.fieldMax[f]);
      const int64_t value = codeValue(c, models.fields[model], p, src.field(created, f, k));
      if (value < 0 || value > t.fieldMax[f]) return false;
      values.push_back(uint16_t(value));
    }
  }
  return true;
}

}  // namespace lod_detail

// Codes one step that ends with `splits` splits and `tetsAfter` tets. Source (see
// decoder/decode_v2.cpp and encoder/stages/write_lods.cpp) answers, when encoding, marked(v),
// walk(v, link) (a Walk*), position(created) and field(created, f, k), and hears split(v, created);
// when decoding it answers 0 / nullptr and ignores split().
template <class C, class Source>
LodOutcome codeLod(C& conn, C& geom, C& fld, LodModels& models, LodTarget& t, LodCosts& costs,
                   Link& link, Walk& walk, lod_detail::Scratch& s, Source& src, uint32_t splits,
                   uint64_t tetsAfter) {
  using namespace lod_detail;
  RefineMesh& mesh = *t.mesh;
  std::vector<GridPoint>& q = *t.q;
  LodOutcome out;
  const uint32_t v0 = mesh.vertexCount();
  // The boundary degrees are kept in every version (a few instructions a split), so that the
  // loop below has no version test to duplicate it over: versions 2 to 4 mask them out.
  if (!models.history.borderReady) initBorderDegrees(mesh, models.history);
  const unsigned mask5 = t.version5 ? ~0u : 0u;
  const uint32_t lastSplit = t.version5 ? splits : UINT32_MAX;  // version 5 stops there
  models.history.resize(v0);
  const WalkSinks sinks{&costs.open, &costs.start, &costs.step, &costs.stop};
  auto fail = [&](LodFailure f, uint32_t v) {
    out.failure = f;
    out.vertex = v;
    return out;
  };
  for (uint32_t v = 0; v < v0; ++v) {
    MarkHistory& h = models.history;
    if (out.splits == lastSplit) break;  // no vertex left to mark
    if (h.blockedIn[v] == t.step) continue;
    conn.cost.sink = &costs.marks;
    const unsigned age = h.age(v, t.step);
    const unsigned border = MarkModel::borderClass(h.borderDegree[v]) & mask5;
    if (!codeMark(conn, models.marks, age, mesh.vertexTets[v].size(), border, src.marked(v)))
      continue;
    if (out.splits == splits) return fail(LodFailure::TooManyMarks, v);
    if (!buildLink(mesh, v, link) || link.size() < 3) return fail(LodFailure::BadLink, v);
    const uint32_t created = mesh.vertexCount();
    WalkGeometry g;
    int codedOpen = -1;  // the open bit, when sent before the position (version 4) or walk (5)
    const Walk* truth = src.walk(v, link);
    if (link.open && (t.version5 || (t.geometryFirst && t.starPredictors))) {
      conn.cost.sink = &costs.open;
      BitModel& m = models.walk.open[border][MarkModel::starClass(link.tris.size()) & mask5];
      codedOpen = int(conn.bit(m, truth && truth->open ? 1u : 0u));
    }
    if (t.geometryFirst) {
      // Predicted by v alone: the new vertex is one short edge away, in an unknown direction; the
      // link's spread around v sets the context.
      geom.cost.sink = &costs.geometry;
      if (!codeSplitPosition(geom, models.geometry, models.split, q, v, link, t.starPredictors,
                             t.version5, codedOpen > 0, src.position(created), t.gridMax,
                             g.created))
        return fail(LodFailure::BadValue, v);
      g.q = &q;
      g.v = v;
    }
    if (!codeWalk(conn, models.walk, link, t.geometryFirst ? &g : nullptr, walk, truth, sinks,
                  codedOpen) ||
        !conn.ok())
      return fail(LodFailure::BadWalk, v);
    const size_t edges = walk.open ? walk.verts.size() - 1 : walk.verts.size();
    if (mesh.tets.size() + edges > tetsAfter) return fail(LodFailure::TooManyTets, v);
    const size_t firstNew = mesh.tets.size(), undoFirst = t.undo ? t.undo->size() : 0;
    if (!applySplit(mesh, v, link, walk, t.undo)) return fail(LodFailure::NoSeparation, v);
    updateBorderDegrees(link, walk, v, created, h);
    src.split(v, created);
    ++out.splits;
    // The new vertex's neighbours predict its position (walk first) and its field values.
    if (!t.geometryFirst || !t.fieldComponents.empty())
      newVertexNeighbours(link, walk, v, s.nbrs, s.seen);
    if (t.geometryFirst) {
      q.push_back(g.created);
    } else {
      GridPoint p;
      geom.cost.sink = &costs.geometry;
      if (!codePosition(geom, models.geometry, q, s.nbrs.data(), s.nbrs.size(),
                        src.position(created), t.gridMax, p))
        return fail(LodFailure::BadValue, v);
      q.push_back(p);
    }
    if (!codeFields(fld, models, t, costs, s.nbrs.data(), s.nbrs.size(), created, src, link, v))
      return fail(LodFailure::BadValue, v);
    if (!geom.ok() || !fld.ok()) return fail(LodFailure::CutShort, v);
    if (t.checkOrientation && t.undo &&
        !splitIsPositive(mesh, q, link, firstNew, t.geometryFirst, *t.undo, undoFirst))
      return fail(LodFailure::NotPositive, v);
    // Requirement 1 of the batch: nothing that touches this split's stars is split in this step.
    // The neighbours of v and of the new vertex are, together, v's link before the split and
    // the two vertices themselves (each link triangle went to one side, each walk edge to both).
    h.resize(mesh.vertexCount());
    h.createdIn[created] = t.step;
    h.splitIn[v] = t.step;
    h.blockedIn[v] = h.blockedIn[created] = t.step;
    for (uint32_t x : link.verts) h.blockedIn[x] = t.step;
  }
  if (!conn.ok()) return fail(LodFailure::CutShort, v0);
  if (out.splits != splits || mesh.tets.size() != tetsAfter)
    return fail(LodFailure::CountMismatch, v0);
  return out;
}

}  // namespace tetspray
