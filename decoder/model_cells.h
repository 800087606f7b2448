// Per-tet data of stream versions 2 to 6 (docs/FORMAT.md §13): region labels and cell field
// values, coded per tet from the tets around it that both coder sides already know.
//
// Labels. A region set's distinct labels form a sorted table (codeLabelTable, in the BASE chunk);
// a tet's label is coded as a choice among *candidates*: the distinct labels of its known
// face-neighbour tets, most frequent first (a tie goes to the first in face order), or, with no
// known neighbour, the label of the tet coded just before it. Inside a region every neighbour has
// the tet's label, so the choice is nearly always "the first candidate", one skewed bit; the rank
// (decoder/model_integers.h) is coded under a context saying how far the neighbours agree. When
// the label is none of the candidates ("other"), its position among the remaining table entries
// follows (IntModel). One candidate and a table of one label cost nothing at all.
//
// Cell field values are quantized like vertex fields and predicted by the rounded mean of the
// known neighbours' values (decoder/model_values.h), or, with none, by the previous tet's value.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "decoder/model_integers.h"
#include "decoder/model_values.h"

namespace tetspray {

// Contexts of the label rank: one known neighbour; two or more that agree; neighbours that
// disagree; none known (the candidate is the previous tet's label).
constexpr unsigned kLabelContexts = 4;

struct LabelModel {
  RankModel rank[kLabelContexts];
  IntModel other;                  // position among the labels that are not candidates
  IntModel tableCount, tableStep;  // the label table (BASE chunk)
};

// The candidate labels of a tet: `known` neighbour labels (face order) or, with none, `previous`
// (if `havePrevious`). Returns the context.
struct LabelCandidates {
  int32_t label[4];
  unsigned count = 0;
};

inline unsigned labelCandidates(const int32_t* known, unsigned n, bool havePrevious,
                                int32_t previous, LabelCandidates& out) {
  out.count = 0;
  if (n == 0) {
    if (havePrevious) out.label[out.count++] = previous;
    return 3;
  }
  unsigned votes[4] = {0, 0, 0, 0};
  for (unsigned i = 0; i < n; ++i) {
    unsigned j = 0;
    while (j < out.count && out.label[j] != known[i]) ++j;
    if (j == out.count) out.label[out.count++] = known[i];
    ++votes[j];
  }
  // Most votes first; equal votes keep face order (a stable insertion sort of at most 4).
  for (unsigned i = 1; i < out.count; ++i)
    for (unsigned j = i; j > 0 && votes[j] > votes[j - 1]; --j) {
      std::swap(votes[j], votes[j - 1]);
      std::swap(out.label[j], out.label[j - 1]);
    }
  if (out.count > 1) return 2;
  return n == 1 ? 0 : 1;
}

// The table indices of the candidates, ascending (every candidate is in the table: decoded
// labels only ever come from it).
inline unsigned candidateIndices(const std::vector<int32_t>& table, const LabelCandidates& c,
                                 uint32_t* idx) {
  for (unsigned i = 0; i < c.count; ++i)
    idx[i] = uint32_t(std::lower_bound(table.begin(), table.end(), c.label[i]) - table.begin());
  for (unsigned i = 1; i < c.count; ++i)  // insertion sort: at most 4
    for (unsigned j = i; j > 0 && idx[j] < idx[j - 1]; --j) std::swap(idx[j], idx[j - 1]);
  return c.count;
}

// Codes the label `truth` (encoding) or decodes it into `out`. False for an invalid code.
template <class C>
bool codeLabel(C& c, LabelModel& m, const std::vector<int32_t>& table, const int32_t* known,
               unsigned n, bool havePrevious, int32_t previous, int32_t truth, int32_t& out) {
  LabelCandidates cand;
  const unsigned ctx = labelCandidates(known, n, havePrevious, previous, cand);
  const uint32_t others = uint32_t(table.size()) - cand.count;
  const uint32_t options = cand.count + (others > 0 ? 1u : 0u);
  uint32_t truthRank = 0;
  while (truthRank < cand.count && cand.label[truthRank] != truth) ++truthRank;
  const uint32_t r = codeRank(c, m.rank[ctx], options, truthRank);
  if (r >= options) return false;
  if (r < cand.count) {
    out = cand.label[r];
    return true;
  }
  // "Other": the position among the table entries that are not candidates.
  uint32_t idx[4];
  candidateIndices(table, cand, idx);
  uint32_t truthPos = 0;
  if (others > 1) {
    const uint32_t t =
        uint32_t(std::lower_bound(table.begin(), table.end(), truth) - table.begin());
    truthPos = t;
    for (unsigned i = 0; i < cand.count; ++i) truthPos -= idx[i] < t ? 1u : 0u;
  }
  const uint32_t pos = others > 1 ? codeUnsigned(c, m.other, truthPos) : 0;
  if (pos >= others) return false;
  uint32_t at = pos;
  for (unsigned i = 0; i < cand.count; ++i) at += idx[i] <= at ? 1u : 0u;
  out = table[at];
  return true;
}

// The sorted distinct labels of a region set, at most maxCount of them: count - 1, the first label
// as 32 direct bits (its two's complement), then each step to the next minus 1 (an escape at
// kStepEscape continues in 31 direct bits). Decoding fills `table`.
constexpr uint32_t kStepEscape = 0x7FFFFFFFu;

template <class C>
bool codeLabelTable(C& c, LabelModel& m, std::vector<int32_t>& table, uint32_t maxCount) {
  const uint32_t n = codeUnsigned(c, m.tableCount, table.empty() ? 0 : uint32_t(table.size() - 1));
  if (!c.ok() || n >= maxCount) return false;  // n + 1 labels
  table.resize(size_t(n) + 1);
  int64_t prev = int32_t(c.direct(uint32_t(table[0]), 32));
  table[0] = int32_t(prev);
  for (size_t i = 1; i < table.size(); ++i) {
    const uint32_t step = uint32_t(int64_t(table[i]) - int64_t(table[i - 1]) - 1);
    uint32_t s = codeUnsigned(c, m.tableStep, std::min(step, kStepEscape));
    if (s == kStepEscape) s += c.direct(step - kStepEscape, 31);
    const int64_t value = prev + 1 + int64_t(s);
    if (!c.ok() || value > INT32_MAX) return false;
    table[i] = int32_t(value);
    prev = value;
  }
  return c.ok();
}

}  // namespace tetspray
