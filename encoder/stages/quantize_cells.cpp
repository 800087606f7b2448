// Stage 3b: the per-tet data for the cell sections (docs/FORMAT.md §13): each region set's table of
// distinct labels, and the cell fields quantized as vertex fields are (same --field-bits). Paper
// mode keeps version 1's layouts, which have no place for per-tet data: it leaves them out.
#include <algorithm>

#include "encoder/stages/stages.h"

namespace tetspray::stages {

void quantizeCells(const TetMesh& mesh, const EncodeOptions& opt, EncodeState& s) {
  s.cells = !opt.paper && (!mesh.regions.empty() || !mesh.cellFields.empty());
  if (!s.cells) return;
  for (const CellLabels& r : mesh.regions) {
    s.header.regionSets.push_back(r.name);
    s.regions.push_back(r.labels);
    std::vector<int32_t> table = r.labels;
    std::sort(table.begin(), table.end());
    table.erase(std::unique(table.begin(), table.end()), table.end());
    s.regionTables.push_back(std::move(table));
  }
  s.qcells.assign(mesh.cellFields.size(), {});
  for (size_t i = 0; i < mesh.cellFields.size(); ++i) {
    format::FieldInfo info;
    quantizeField(mesh.cellFields[i], opt.fieldBits, info, s.qcells[i]);
    s.cellComponents.push_back(info.components);
    s.cellMax.push_back(uint32_t((1u << opt.fieldBits) - 1));
    s.header.cellFields.push_back(std::move(info));
  }
}

}  // namespace tetspray::stages
