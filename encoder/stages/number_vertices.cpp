// Stage 5: the decoder's numbering of the base mesh. Default mode numbers the base vertices in
// breadth-first order of the base mesh (from its lowest input vertex, neighbours in input order,
// then the next unvisited vertex for another component), so that a tet's vertices have close
// numbers (cheap deltas, decoder/model_base.h) and most vertices have lower-numbered neighbours
// to predict their position from. Paper mode keeps the input order, as version 1 did, so that the
// paper's figures stay comparable.
#include <algorithm>

#include "encoder/stages/stages.h"

namespace tetspray::stages {

namespace {

std::vector<uint32_t> breadthFirst(const std::vector<uint32_t>& baseVertices,
                                   const std::vector<Tet>& baseTets, uint32_t inputVertices) {
  std::vector<uint32_t> local(inputVertices, kNone);
  for (uint32_t i = 0; i < baseVertices.size(); ++i) local[baseVertices[i]] = i;
  const uint32_t n = uint32_t(baseVertices.size());
  std::vector<std::vector<uint32_t>> nbrs(n);
  for (const Tet& t : baseTets)
    for (uint32_t a : t)
      for (uint32_t b : t)
        if (a != b) nbrs[local[a]].push_back(local[b]);
  for (auto& l : nbrs) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  std::vector<uint32_t> order;
  order.reserve(n);
  std::vector<uint8_t> seen(n, 0);
  for (uint32_t root = 0; root < n; ++root) {
    if (seen[root]) continue;
    seen[root] = 1;
    size_t k = order.size();
    order.push_back(root);
    for (; k < order.size(); ++k)
      for (uint32_t x : nbrs[order[k]])
        if (!seen[x]) seen[x] = 1, order.push_back(x);
  }
  std::vector<uint32_t> out(n);
  for (uint32_t i = 0; i < n; ++i) out[i] = baseVertices[order[i]];
  return out;
}

}  // namespace

void numberVertices(bool breadthFirstOrder, EncodeState& s) {
  const uint32_t nv = uint32_t(s.qm.q.size());
  s.toInput = breadthFirstOrder ? breadthFirst(s.simplified.baseVertices, s.simplified.baseTets, nv)
                                : s.simplified.baseVertices;
  s.toDecoder.assign(nv, kNone);
  for (uint32_t i = 0; i < s.toInput.size(); ++i) s.toDecoder[s.toInput[i]] = i;
}

}  // namespace tetspray::stages
