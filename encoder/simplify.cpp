// Batches of half-edge collapses (paper sections 4.2 and 5): the batch builders of both modes.
//
// A batch is built greedily in increasing order of a cost (collapse_cost.h) among the collapses
// that keep the level valid (collapse_check.h), subject to requirement 1 of section 4.2: the
// stars of the two endpoints of different edges in one batch share no tet, so the splits of one
// LOD never touch each other and can be applied in any order. Both modes keep the boundary's
// topology: a boundary vertex is only removed along a boundary edge onto another boundary vertex
// (it never moves inside).
//
// Paper mode is the implementation the paper's Table 1 figures are pinned on: corners (vertices
// with one or three or more sharp feature edges) are never removed, a vertex on a feature line
// only along that line; the batch takes every collapse it can; simplification stops at
// max(32, V / 16) vertices.
//
// Default mode orders by what the user sees and simplifies deep (issue 9). Corners and feature
// lines are priced, not forbidden, and the triangle part of the link condition is checked too.
// A batch does not take every valid collapse: only those up to a cost cap, so that the visible
// error grows level by level instead of arriving all in the finest batch (where it would stay
// for the whole stream). The cap is the cost at kBatchShare of the collapses the batch could
// take, cheapest first (so that a batch still marks enough vertices to pay for its marking bits,
// section 4.2), and never lower than a collapse already made (those are free: the level already
// shows that much error). Simplification only stops at the base size or where no valid collapse
// remains; there is no cut-off for small batches.
#include "encoder/simplify.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "decoder/orient.h"
#include "encoder/collapse_check.h"
#include "encoder/collapse_cost.h"
#include "encoder/collapse_mesh.h"
#include "encoder/feature_edges.h"
#include "encoder/level_distance.h"
#include "encoder/quality/point_triangle.h"
#include "encoder/region_interfaces.h"

namespace tetspray {

int orientExact(const std::array<int32_t, 3>& a, const std::array<int32_t, 3>& b,
                const std::array<int32_t, 3>& c, const std::array<int32_t, 3>& d) {
  return orient3dExact(a, b, c, d);  // the decoder's own test (decoder/orient.h)
}

namespace {

// Default mode's base when none is asked for: a 256th of the input's vertices, and at least 4.
// Chosen when a level cost about 30 bytes of framing (stream version 2: a chunk header and six u32
// counts), when folding the coarsest levels into the base shrank the small shared meshes' streams
// by 1-6 %. Version 6 frames a level in 3-5 bytes (varints, one range coder carried across the
// chunks), and the choice still holds on the shared meshes (tetspray encode --base-vertices,
// total_bytes, 22 December 2026): V / 512 and V / 1,024 change no stream by more than 0.2 %
// (the octahedron, the Cylinder and the beam not at all: their base is the minimum of 4 either
// way); V / 128 and V / 64 make the elbow, the octahedron and the Cylinder 0.2 - 0.5 % smaller
// and the monkey and kiefer 0.1 - 0.6 % larger, with a later first level; the V / 256 base
// arrives within 0.6 - 4.9 % of the bytes on the shared meshes of 1,000 tets or more.
constexpr uint32_t kBaseShare = 256, kMinBaseVertices = 4;

// Default mode: the share of a batch's possible collapses, cheapest first, that it takes at
// least, at the input's size; it grows to 1 as the mesh shrinks (batchShare()). Measured on the
// shared meshes (bytes until the boundary is within 1 % and 0.5 % of the diagonal, and the
// total): 0.5 against 0.35, 0.6, 0.7, 0.75 and 1, each with and without the growth. The growth no
// longer pays for framing (a version-6 level costs 3-5 bytes of it), but it keeps the coarse
// levels free of rises: measured again on 22 December 2026 (bench_quality --samples 20000),
// without it the monkey got 2 rises (up to 8 %) and kiefer 1, the octahedron reached 1 % at
// 31.9 % of the bytes (20.5) and the Cylinder at 75.3 % (67.7); with half of it the octahedron
// reached 1 % at 12.9 % but the monkey and kiefer had a rise each (kiefer's 8 %). A share of
// 0.25 in the measured batches alone took the octahedron to 11.7 % without rises, but its stream
// grew by 13 %, the elbow's by 3.5 % (over issue 8's 52 bits a vertex) and the Cylinder's 1 %
// came at 72.9 %; a single collapse a batch made the elbow's stream 17 % larger.
constexpr double kBatchShare = 0.5;

// Default mode: at this many vertices or fewer, each batch starts from the level's measured
// distance to the input (encoder/level_distance.h) instead of the estimates alone (visibleBatch()).
// There a level's faces are few, and large enough for the estimates to go wrong; the measurement
// reads up to 4,096 points of the input boundary once a batch (kiefer's encoding: 0.70 s without
// it, 0.98 s with it; 2.1 s when it read all 25,696 faces).
// Rises went at every threshold measured: 256 to all levels on the elbow, the octahedron and the
// Cylinder, 512 and 1,024 on every shared mesh. The spared faces make more, smaller batches: the
// elbow's stream grew by 9 bytes at 512, 34 at 1,024 (over issue 8's 52 bits a vertex) and 32 at
// 1,536 and more, where its 0.5 % also came at 31 % of the bytes instead of 27 %.
constexpr uint32_t kMeasuredAtMost = 512;
// Default mode, a measured batch of a mesh without region interfaces: the most it may move the
// level away from the input, as a factor of the level's measured distance (trimToGrowth()), above
// kTrimAbove vertices. The estimates that order a batch run up to 4 times too pessimistic at the
// coarse end, so the share (kBatchShare) rather than the order decided how far a batch went: the
// elbow's batch at 235 vertices took its level from 0.94 % of the diagonal to 1.22 %, which put
// its 1 % at 15.4 % of the bytes. Measured with bench_quality on the shared meshes (22 December
// 2026): the elbow's 1 % at 13.8 % of the bytes and no other verdict changed, for 4 more bytes on
// the elbow and 0.02 - 0.03 % more on the monkey and kiefer; the Cylinder (a miss either way)
// reaches 1 % at 73.1 % of the bytes (67.7) and 0.5 % at 84.0 % (87.6), with 1.5 % more bytes.
// Trimming at every size instead, with factors of 1.1, 1.15, 1.2 and 1.25, gave the elbow's 1 %
// at 12.1, 12.7, 14.0 and 15.6 % and the octahedron's at 13.4 % (20.5), but a rise each time (on
// the elbow, the Cylinder or the monkey), and its extra coarse levels cost the elbow up to 152
// bytes: 37 at 1.2, which is over issue 8's 52 bits a vertex.
constexpr double kTrimGrowth = 1.2;
constexpr uint32_t kTrimAbove = 48;

// A mesh with region interfaces measures them too (issue 12), from 1,024 vertices on. On
// Delaunay meshes of random points labelled by a sphere (a jagged interface) the levels whose
// interface lay farther from the input's than the boundary did went from 26 of 94 to 7 of 165
// (3,000 points), 56 of 103 to none (3,000 other points, another sphere) and 26 of 115 to none
// (6,000 points), for 1.4 - 2.0 % more bytes; measured from 512 vertices on, those meshes'
// interfaces had gone astray before the first measured batch (at 484 vertices, 4.1 % off where
// the boundary was 1.3 %); from 4,096 on (every level of the 3,000-point meshes) 42 of 187
// levels were out. (Measured before withoutRejected(), which took the first to none.)
constexpr uint32_t kInterfacesMeasuredAtMost = 1024;

glm::dvec3 toVec(const std::array<int32_t, 3>& q) {
  return {double(q[0]), double(q[1]), double(q[2])};
}

std::vector<std::array<double, 3>> toArrays(const std::vector<glm::dvec3>& v) {
  std::vector<std::array<double, 3>> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = {v[i].x, v[i].y, v[i].z};
  return out;
}

// Positions in the input's shape (grid steps times their lengths), in units of the bounding box
// diagonal of the live vertices.
// `cell`: the diagonal of a grid cell in those units.
std::vector<glm::dvec3> shapePositions(const QuantizedMesh& m, const CollapseMesh& mesh,
                                       double& cell) {
  const glm::dvec3 step(m.step[0], m.step[1], m.step[2]);
  glm::dvec3 lo(INFINITY), hi(-INFINITY);
  for (uint32_t v = 0; v < m.q.size(); ++v) {
    if (!mesh.alive(v)) continue;
    lo = glm::min(lo, toVec(m.q[v]) * step);
    hi = glm::max(hi, toVec(m.q[v]) * step);
  }
  const double diag = glm::length(hi - lo);
  const double scale = diag > 0 ? 1 / diag : 1;
  cell = glm::length(step) * scale;
  std::vector<glm::dvec3> out(m.q.size());
  for (uint32_t v = 0; v < m.q.size(); ++v) out[v] = toVec(m.q[v]) * step * scale;
  return out;
}

// A chosen collapse: v2 merges into v1, bringing in `error` that the user sees; `cost` orders.
struct Choice {
  double error, cost;
  uint32_t v2, v1;
  bool operator<(const Choice& o) const {
    return error < o.error || (error == o.error && cost < o.cost);
  }
};

class Simplifier {
 public:
  Simplifier(const QuantizedMesh& m, const SimplifyOptions& o)
      : opt_(o), mesh_(m), check_(mesh_, m.q), interfaces_(mesh_, m.tetClass) {
    const uint32_t nv = mesh_.vertexSlots();
    best_.assign(nv, INFINITY);
    inputVertices_ = std::max<uint32_t>(2, mesh_.aliveVertices());
    dirty_.assign(nv, 1);
    std::vector<glm::dvec3> normals;
    std::vector<double> doubleAreas;
    if (opt_.paper) {
      // On the grid's coordinates, as the paper-mode figures were measured.
      std::vector<glm::dvec3> grid(nv);
      for (uint32_t v = 0; v < nv; ++v) grid[v] = toVec(m.q[v]);
      faceNormals(mesh_.inputBoundary(), grid, normals, doubleAreas);
      features_ = std::make_unique<FeatureEdges>(nv, mesh_.inputBoundary(), toArrays(normals),
                                                 opt_.featureAngleDeg);
      paperCost_ = std::make_unique<PaperCost>(mesh_, m.q, normals, doubleAreas);
    } else {
      double cell = 0;
      std::vector<glm::dvec3> shape = shapePositions(m, mesh_, cell);
      unseen_ = cell / 2;
      // The error quadrics and the feature edges see the region interfaces as they see the
      // boundary (issue 12): without the interface's creases, junctions of three regions and the
      // curves where it meets the boundary among the feature edges, their feature planes were
      // missing and coarse levels cut an interface's ridge while the boundary stayed exact. The
      // surface is the boundary and the interfaces (each oriented from its lower class, so that
      // the dihedral angles across an interface are those of its normals); an edge of three or
      // more of its faces is a junction, a feature edge as a non-manifold boundary edge is. With
      // one region the surface is the boundary: nothing changes.
      std::vector<Tri> seen = mesh_.inputBoundary();
      const std::vector<Tri> inner = interfaceFaces(m.tets, m.tetClass);
      seen.insert(seen.end(), inner.begin(), inner.end());
      faceNormals(seen, shape, normals, doubleAreas);
      features_ = std::make_unique<FeatureEdges>(nv, seen, toArrays(normals), opt_.featureAngleDeg);
      visibleCost_ = std::make_unique<VisibleCost>(m, mesh_, interfaces_, std::move(shape), seen,
                                                   normals, *features_);
      levelDistance_ = std::make_unique<InputBoundaryDistance>(mesh_, visibleCost_->positions());
      if (interfaces_.any())
        interfaceDistance_ =
            std::make_unique<InputSurfaceDistance>(visibleCost_->positions(), inner);
    }
  }

  SimplifyResult run() {
    SimplifyResult r;
    const uint32_t target = opt_.baseVertices
                                ? opt_.baseVertices
                                : defaultBaseVertices(mesh_.aliveVertices(), opt_.paper);
    r.featureEdges = features_->edgeCount();
    r.corners = features_->cornerCount();
    while (mesh_.aliveVertices() > target) {
      std::vector<Collapse> batch = opt_.paper ? paperBatch(target) : visibleBatch(target);
      if (batch.empty()) {
        r.stop = SimplifyStop::NoValidCollapse;
        break;
      }
      r.batches.push_back(std::move(batch));
      if (opt_.progress)
        opt_.progress(uint32_t(r.batches.size()), mesh_.aliveVertices(), mesh_.aliveTets());
    }
    mesh_.survivors(r.baseTets, r.baseVertices);
    return r;
  }

 private:
  double cost(uint32_t v2, uint32_t v1) const {
    return opt_.paper ? (*paperCost_)(v2, v1) : (*visibleCost_)(v2, v1);
  }

  // The costs of v2's collapses read each neighbour's position, scattered over memory: asked
  // for all at once, they arrive together.
  void prefetchCosts(const std::vector<uint32_t>& neighbours) const {
    for (uint32_t v1 : neighbours)
      opt_.paper ? paperCost_->prefetch(v1) : visibleCost_->prefetch(v1);
  }

  // The boundary rules that need no link: which neighbours v1 may v2 collapse onto at all.
  bool allowedDirection(uint32_t v2, uint32_t v1) const {
    if (!interfaces_.allows(v2, v1)) return false;  // along its region interface only
    if (opt_.paper && features_->isCorner(v2)) return false;
    if (!mesh_.onBoundary(v2)) return true;
    if (!mesh_.onBoundary(v1)) return false;  // a boundary vertex never moves inside
    if (opt_.paper && features_->onLine(v2) && !features_->isFeatureEdge(v2, v1))
      return false;  // along its feature line only
    for (const Tri& f : mesh_.boundaryFaces(v2))
      if (f[0] == v1 || f[1] == v1 || f[2] == v1) return true;  // along a boundary edge
    return false;
  }

  bool valid(uint32_t v2, uint32_t v1) {
    // Paper mode: collapsing along a feature line must not merge two feature edges of a
    // triangle. Default mode adds the triangle part of the link condition.
    if (opt_.paper) return !features_->mergesTwoEdges(v2, v1) && check_.valid(v2, v1, false);
    return check_.valid(v2, v1, true);
  }

  // Each vertex by its cheapest allowed collapse. The cost only changes where a collapse changed
  // a star, so it is recomputed for those vertices alone (the order is a heuristic; every
  // collapse is checked afresh when it is tried). It is kept in order_, so that each batch
  // reuses the last one's memory.
  const std::vector<std::pair<double, uint32_t>>& visitOrder() {
    std::vector<std::pair<double, uint32_t>>& order = order_;
    order.clear();
    const uint32_t n = mesh_.vertexSlots();
    for (uint32_t v2 = 0; v2 < n; ++v2) {
      // Where the neighbours need working out again, their stars are read.
      if (v2 + 16 < n && dirty_[v2 + 16]) mesh_.prefetchStar(v2 + 16, 0);
      if (v2 + 8 < n && dirty_[v2 + 8] && !mesh_.neighboursKnown(v2 + 8))
        mesh_.prefetchStar(v2 + 8, 1);
      if (v2 + 4 < n && dirty_[v2 + 4] && mesh_.neighboursKnown(v2 + 4))
        prefetchCosts(mesh_.neighbours(v2 + 4));
      if (!mesh_.alive(v2) || (opt_.paper && features_->isCorner(v2))) continue;
      if (dirty_[v2]) {
        double best = INFINITY;
        prefetchCosts(mesh_.neighbours(v2));
        for (uint32_t v1 : mesh_.neighbours(v2))
          if (allowedDirection(v2, v1)) best = std::min(best, cost(v2, v1));
        best_[v2] = best;
        dirty_[v2] = 0;
      }
      if (best_[v2] < INFINITY) order.push_back({best_[v2], v2});
    }
    std::sort(order.begin(), order.end());
    return order;
  }

  // The batch loops try the vertices in a known order: their stars are asked for ahead (those
  // blocked by then are skipped, and may be fetched for nothing).
  void prefetchAhead(const std::vector<std::pair<double, uint32_t>>& order, size_t i,
                     const std::vector<uint8_t>& blocked) const {
    if (i + 8 < order.size() && !blocked[order[i + 8].second])
      mesh_.prefetchStar(order[i + 8].second, 0);
    if (i + 4 < order.size() && !blocked[order[i + 4].second]) {
      const uint32_t v = order[i + 4].second;
      mesh_.prefetchStar(v, 1);
      if (mesh_.neighboursKnown(v)) prefetchCosts(mesh_.neighbours(v));
    }
  }

  // v2's cheapest valid collapse onto a neighbour that is not blocked; kNone if none.
  // Where the cheapest valid one is blocked, v2 takes the next (at a crease: across a face).
  // Measured, not kept (bench_quality, 22 December 2026): letting v2 wait for a later batch
  // instead, where that next one brings in more than the cap, took the elbow to 1 % at 12.9 % of
  // the bytes (16.0) and the octahedron to 21.9 % (29.7), but gave the monkey and kiefer rises at
  // coarse levels (+19 % and +41 % above the level before) where they had none; waiting whenever
  // the next one costs more also made 4 of 5 streams larger.
  uint32_t cheapestValid(uint32_t v2, const std::vector<uint8_t>& blocked, double* costOut) {
    tries_.clear();
    prefetchCosts(mesh_.neighbours(v2));
    for (uint32_t v1 : mesh_.neighbours(v2))
      if (!blocked[v1] && allowedDirection(v2, v1)) tries_.push_back({cost(v2, v1), v1});
    std::sort(tries_.begin(), tries_.end());
    for (const auto& [c, v1] : tries_)
      if (valid(v2, v1)) {
        *costOut = c;
        return v1;
      }
    return kNone;
  }

  // Requirement 1: no later edge of this batch may touch a tet of these two stars.
  void block(uint32_t v2, uint32_t v1, std::vector<uint8_t>& blocked) {
    for (uint32_t x : mesh_.neighbours(v2)) blocked[x] = 1;
    for (uint32_t x : mesh_.neighbours(v1)) blocked[x] = 1;
  }

  Collapse perform(uint32_t v2, uint32_t v1) {
    for (uint32_t x : mesh_.neighbours(v2)) check_.forget(x), dirty_[x] = 1;
    for (uint32_t x : mesh_.neighbours(v1)) dirty_[x] = 1;
    check_.forget(v1);
    interfaces_.collapsing(v2, v1);
    Collapse c = mesh_.collapse(v2, v1);
    if (opt_.paper)
      paperCost_->merge(v2, v1);
    else
      visibleCost_->merge(v2, v1);
    features_->merge(v2, v1);
    return c;
  }

  // Paper mode: every valid collapse requirement 1 lets in, cheapest first.
  std::vector<Collapse> paperBatch(uint32_t target) {
    std::vector<uint8_t> blocked(mesh_.vertexSlots(), 0);
    std::vector<Collapse> batch;
    const std::vector<std::pair<double, uint32_t>>& order = visitOrder();
    for (size_t i = 0; i < order.size(); ++i) {
      if (mesh_.aliveVertices() <= target) break;
      prefetchAhead(order, i, blocked);
      const uint32_t v2 = order[i].second;
      if (blocked[v2]) continue;
      double c;
      const uint32_t v1 = cheapestValid(v2, blocked, &c);
      if (v1 == kNone) continue;
      block(v2, v1, blocked);
      batch.push_back(perform(v2, v1));
    }
    return batch;
  }

  // Default mode: the collapses requirement 1 lets in, chosen cheapest first without performing
  // them (their stars are disjoint, so none changes what another's check saw), then performed
  // cheapest first up to the cost cap.
  //
  // At kMeasuredAtMost vertices or fewer the batch measures its level first (levelDistance_). Two
  // uses:
  //  - the cap: the level's distance, not the largest estimate so far (capped());
  //  - the worst spot: the face where the level is farthest from the input is spared this batch
  //    (no collapse of one of its corners), unless nothing else can go. A collapse there could
  //    bring the level closer to the input, and that is a rise in the stream, which is read the
  //    other way: the finer level would be the worse one.
  // Measured with bench_quality on the shared meshes: the octahedron's rise (4.7 %, an input
  // crease) and every other went; the bytes until 1 % went from 29.7 to 20.5 % on the
  // octahedron, 16.0 to 15.4 % on the elbow and 73.8 to 67.7 % on the Cylinder, the monkey and
  // kiefer as before; no stream grew by more than 0.1 % but the 48-tet beam's (1.4 %), the
  // octahedron's and the Cylinder's shrank by 0.5 and 1.1 %. With the cap alone (nothing spared)
  // the Cylinder gained a rise of 8.7 %; measuring every level cost the monkey 6 times its
  // encoding time and gave the elbow 0.5 % only at 31 % of the bytes.
  //
  // A mesh with region interfaces (issue 12) measures both surfaces, from kInterfacesMeasuredAtMost
  // vertices on (measureLevel()). Its cap stays the estimated one: with a measured cap the
  // two-region box's interface lay 28.9 % off where its boundary was 23.6 %, and the ridge box's
  // 19.8 % where its boundary was 17.6 %.
  std::vector<Collapse> visibleBatch(uint32_t target) {
    measured_ =
        mesh_.aliveVertices() <= (interfaceDistance_ ? kInterfacesMeasuredAtMost : kMeasuredAtMost);
    std::vector<uint8_t> spared;
    if (measured_) measureLevel(spared);
    std::vector<Choice> chosen = chooseCollapses(spared);
    if (chosen.empty() && measured_) chosen = chooseCollapses({});  // the worst spot must go
    std::sort(chosen.begin(), chosen.end());
    const std::vector<Choice>* taken = &withinBudget(chosen);
    if (fellBack_ && measured_) taken = &withoutRejected(chosen, spared);
    size_t take = std::min<size_t>(taken->size(), mesh_.aliveVertices() - target);
    if (measured_ && !interfaceDistance_ && mesh_.aliveVertices() > kTrimAbove && take > 1) {
      trimmed_.assign(taken->begin(), taken->begin() + take);
      trimToGrowth(trimmed_);
      taken = &trimmed_;
      take = trimmed_.size();
    }
    std::vector<Collapse> batch;
    for (size_t i = 0; i < take; ++i) batch.push_back(perform((*taken)[i].v2, (*taken)[i].v1));
    return batch;
  }

  // Drops collapses from a measured batch (sorted cheapest first) until the level it leaves is no
  // more than kTrimGrowth times as far from the input as this one (and the quantization's half
  // cell more), measured as the level itself is (InputBoundaryDistance::measureAfter()): each
  // round drops the collapses at the face where the new level would be farthest, or, where that
  // face is none of theirs, the dearest. The cheapest collapse always stays, so that the batch
  // makes progress.
  void trimToGrowth(std::vector<Choice>& chosen) {
    const double bound = std::max(levelError_ * kTrimGrowth, levelError_ + unseen_);
    const Choice cheapest = chosen.front();
    for (int round = 0; round < 16 && chosen.size() > 1; ++round) {
      pairs_.clear();
      for (const Choice& c : chosen) pairs_.push_back({c.v2, c.v1});
      const LevelDistance after = levelDistance_->measureAfter(pairs_);
      if (after.distance <= bound) return;
      const size_t before = chosen.size();
      auto atWorst = [&](const Choice& c) {
        for (uint32_t x : after.worstFace)
          if (x == c.v1 || x == c.v2) return true;
        return false;
      };
      chosen.erase(std::remove_if(chosen.begin(), chosen.end(), atWorst), chosen.end());
      if (chosen.empty()) chosen.push_back(cheapest);
      if (chosen.size() == before) chosen.pop_back();
    }
  }

  // A measured batch whose interface collapses all went over the interface's budget, with nothing
  // else to take, would take a share of them anyway (withinBudget()). Those candidates had blocked
  // their neighbours (requirement 1), so the batch is chosen again with their vertices spared:
  // boundary collapses they blocked may go instead. Only if none does are they taken. Measured
  // (tetspray quality, levels whose interface lay farther off than the boundary): 51 of 134 -> 13
  // of 135 on a 1,000-point sphere-labelled Delaunay mesh, 7 of 165 -> none on a 3,000-point one,
  // none either way on the boxes and the 6,000-point one; 17 of 74 -> 35 of 76 on a 300-point one.
  const std::vector<Choice>& withoutRejected(const std::vector<Choice>& chosen,
                                             std::vector<uint8_t> spared) {
    if (spared.empty()) spared.assign(mesh_.vertexSlots(), 0);
    for (const Choice& c : inner_) spared[c.v2] = 1;
    std::vector<Choice> again = chooseCollapses(spared);
    std::sort(again.begin(), again.end());
    if (!again.empty()) {
      const std::vector<Choice>& taken = withinBudget(again);
      if (!fellBack_) return taken;
    }
    return withinBudget(chosen);  // nothing else: as before
  }

  // A measured batch's level: the boundary's distance (levelError_, and the cap without
  // interfaces) and the interfaces' (interfaceError_), with the corners of each worst face marked
  // in `spared`.
  void measureLevel(std::vector<uint8_t>& spared) {
    const LevelDistance d = levelDistance_->measure();
    levelError_ = d.distance;
    if (!interfaceDistance_) cap_ = levelError_;
    spared.assign(mesh_.vertexSlots(), 0);
    for (uint32_t x : d.worstFace)
      if (x != kNone) spared[x] = 1;
    if (!interfaceDistance_) return;
    interfaces_.currentFaces(faces_);
    const LevelDistance i = interfaceDistance_->measure(faces_);
    interfaceError_ = i.distance;
    for (uint32_t x : i.worstFace)
      if (x != kNone) spared[x] = 1;
  }

  // The batch's candidates: each vertex in the visit order with its cheapest valid collapse, as
  // requirement 1 lets them in, except collapses touching a vertex marked in `spared`.
  std::vector<Choice> chooseCollapses(const std::vector<uint8_t>& spared) {
    std::vector<uint8_t> blocked(mesh_.vertexSlots(), 0);
    std::vector<Choice> chosen;
    const std::vector<std::pair<double, uint32_t>>& order = visitOrder();
    for (size_t i = 0; i < order.size(); ++i) {
      prefetchAhead(order, i, blocked);
      const uint32_t v2 = order[i].second;
      if (blocked[v2]) continue;
      double c;
      const uint32_t v1 = cheapestValid(v2, blocked, &c);
      if (v1 == kNone || (!spared.empty() && (spared[v2] || spared[v1]))) continue;
      block(v2, v1, blocked);
      chosen.push_back({visibleCost_->visibleError(v2, v1), c, v2, v1});
    }
    return chosen;
  }

  // The sorted choices a batch takes (issue 12: a region interface may not be moved by more than
  // the boundary's error budget). Collapses of vertices on the boundary or inside one region set
  // the cap (capped()); those of a vertex on an interface, and not on the boundary, are taken
  // where they cost no more than that cap (a measured batch: than the boundary's measured
  // distance, interfaceBudget()), or than half a grid cell (less than the quantization moves every
  // vertex by). Two reasons. A jagged interface is full of features whose removal
  // costs more than the boundary's collapses at the same level, and in the same share they raised
  // the cap, which made every boundary collapse up to them free. And while the boundary's
  // collapses are exact, the interface's flat parts would otherwise wait and then go all at once.
  // Where nothing else is left, the interface's collapses are taken by the share alone, so that
  // simplification never stops while valid collapses remain.
  const std::vector<Choice>& withinBudget(const std::vector<Choice>& chosen) {
    fellBack_ = false;
    if (!interfaces_.any()) {
      surface_.assign(chosen.begin(), chosen.end());
      surface_.resize(capped(surface_));
      return surface_;
    }
    surface_.clear();
    inner_.clear();
    for (const Choice& c : chosen)
      (!mesh_.onBoundary(c.v2) && interfaces_.onInterface(c.v2) ? inner_ : surface_).push_back(c);
    // A measured batch measures what the collapses of interface vertices off the boundary do to
    // the interface, where the estimate alone would let them in (the measurement only adds to the
    // estimate; measuring every candidate made a 500,000-tet mesh of four regions take 1.7 times
    // as long to encode). A boundary vertex on an interface keeps its estimate: with the measured
    // interface error in it, and so in the order and the cap, 11 of the 65 levels of the ridge box
    // of tet volume 0.002 had their interface farther off than their boundary (none without).
    if (inner_.empty()) {
      surface_.resize(capped(surface_));
      return surface_;
    }
    size_t n = surface_.empty() ? 0 : capped(surface_);
    surface_.resize(n);
    const double budget = std::max(interfaceBudget(), unseen_);
    for (Choice& c : inner_) {
      if (measured_ && c.error <= budget) c.error = measuredError(c);
      if (c.error <= budget) surface_.push_back(c);
    }
    if (surface_.empty()) {
      fellBack_ = true;
      std::sort(inner_.begin(), inner_.end());
      n = std::max<size_t>(1, size_t(std::ceil(batchShare() * inner_.size())));
      surface_.assign(inner_.begin(), inner_.begin() + n);
    }
    std::sort(surface_.begin(), surface_.end());
    return surface_;
  }

  double measuredError(const Choice& c) {
    return std::max(c.error, measuredInterfaceError(c.v2, c.v1));
  }

  // What the collapse of v2 onto v1 does to the interface, measured: v2's distance from the faces
  // that replace its own, and how far those reach from the input's interface. The estimates miss
  // both on a jagged interface (its collapses went past the measured budget, to 6.4 % where the
  // boundary was 5.0 %). A measured batch has few enough vertices for this to be cheap.
  double measuredInterfaceError(uint32_t v2, uint32_t v1) {
    interfaces_.facesThrough(v2, faces_);
    bridge_.clear();
    for (Tri f : faces_) {
      if (f[0] == v1 || f[1] == v1 || f[2] == v1) continue;  // its tets go with the edge
      for (uint32_t& x : f)
        if (x == v2) x = v1;
      bridge_.push_back(f);
    }
    if (bridge_.empty()) return 0;
    const std::vector<glm::dvec3>& p = visibleCost_->positions();
    double near2 = INFINITY;
    for (const Tri& f : bridge_)
      near2 = std::min(near2, quality::pointTriangleDistance2(p[v2], p[f[0]], p[f[1]], p[f[2]]));
    return std::max(std::sqrt(near2), interfaceDistance_->farthestFrom(bridge_));
  }

  // How far an interface vertex's collapse may move its interface. Without a measurement: the cap
  // the other collapses set. A measured batch knows both surfaces' distances: the interface may
  // come as far as the boundary is, and waits while it is already farther.
  double interfaceBudget() const {
    if (!measured_) return cap_;
    return interfaceError_ < levelError_ ? levelError_ : 0;
  }

  // kBatchShare at the input's size, growing linearly in log(vertices) to 1 at a single vertex.
  double batchShare() const {
    const double t = std::log(double(mesh_.aliveVertices())) / std::log(double(inputVertices_));
    return kBatchShare + (1 - kBatchShare) * std::max(0.0, 1 - t);
  }

  // How many of the sorted choices the cap lets in, raising the cap where kBatchShare of them
  // bring in more visible error than it. The cap starts from the level's measured distance where
  // the batch measured it (visibleBatch()), else from the largest so far: without a measurement it
  // only grows, and one pessimistic estimate (a quadric summed over many planes reads 123 % on the
  // octahedron's 12-vertex level, which is 11 % off) made every later collapse up to it free.
  size_t capped(const std::vector<Choice>& chosen) {
    if (chosen.empty()) return 0;
    const size_t share = std::max<size_t>(1, size_t(std::ceil(batchShare() * chosen.size())));
    const bool fromMeasure = measured_ && !interfaceDistance_;
    cap_ = std::max(fromMeasure ? levelError_ : cap_, chosen[share - 1].error);
    size_t take = share;
    while (take < chosen.size() && chosen[take].error <= cap_) ++take;
    return take;
  }

  SimplifyOptions opt_;
  CollapseMesh mesh_;
  CollapseCheck check_;
  RegionInterfaces interfaces_;
  std::unique_ptr<FeatureEdges> features_;
  std::unique_ptr<PaperCost> paperCost_;
  std::unique_ptr<VisibleCost> visibleCost_;
  std::unique_ptr<InputBoundaryDistance> levelDistance_;     // default mode
  std::unique_ptr<InputSurfaceDistance> interfaceDistance_;  // default mode, with interfaces
  std::vector<double> best_;    // cheapest allowed collapse of each vertex
  std::vector<uint8_t> dirty_;  // best_ needs recomputing
  uint32_t inputVertices_ = 2;  // at least 2, so that log(inputVertices_) > 0
  double cap_ = 0;              // default mode: the most visible error a collapse brought in
  // Default mode at kMeasuredAtMost vertices or fewer: this batch measured its level, which is
  // levelError_ (diagonals) from the input.
  bool measured_ = false;
  double levelError_ = 0;
  double interfaceError_ = 0;  // the same of the region interfaces, when there are some
  bool fellBack_ = false;      // withinBudget() took interface collapses over their budget
  // Scratch space, reused to keep allocation out of the inner loops.
  std::vector<std::pair<double, uint32_t>> tries_, order_;
  std::vector<Tri> faces_, bridge_;
  std::vector<Choice> surface_, inner_, trimmed_;
  std::vector<std::pair<uint32_t, uint32_t>> pairs_;
  double unseen_ = 0;  // half a grid cell's diagonal: what the quantization moves a vertex by
};

}  // namespace

uint32_t defaultBaseVertices(uint32_t vertices, bool paper) {
  return paper ? std::max<uint32_t>(32, vertices / 16)
               : std::max<uint32_t>(kMinBaseVertices, vertices / kBaseShare);
}

void describeShapeAndFields(QuantizedMesh& m, const double lo[3], const double hi[3],
                            unsigned coordBits, const std::vector<std::vector<uint16_t>>& fields,
                            const std::vector<uint8_t>& components,
                            const std::vector<uint32_t>& fieldMax) {
  const double steps = double((uint64_t(1) << coordBits) - 1);
  for (int k = 0; k < 3; ++k) m.step[k] = (hi[k] - lo[k]) / steps;
  m.fields.clear();
  for (size_t i = 0; i < fields.size(); ++i)
    m.fields.push_back({components.at(i), fieldMax.at(i), fields[i]});
}

SimplifyResult simplify(const QuantizedMesh& mesh, const SimplifyOptions& options) {
  Simplifier s(mesh, options);
  return s.run();
}

}  // namespace tetspray
