// Per-tet data helpers shared by the readers (see cell_data.h).
#include "encoder/io/cell_data.h"

#include <limits>

#include "encoder/io/quote.h"

namespace tetspray::io {

bool fitsLabels(const std::vector<int64_t>& values, size_t* bad) {
  for (size_t i = 0; i < values.size(); ++i)
    if (values[i] < std::numeric_limits<int32_t>::min() ||
        values[i] > std::numeric_limits<int32_t>::max()) {
      if (bad) *bad = i;
      return false;
    }
  return true;
}

void addRegions(ReadResult& result, std::string name, std::vector<int32_t> labels) {
  if (result.mesh.findRegions(name) >= 0) {
    result.stats.notes.push_back("region labels " + quoted(name) +
                                 " appear more than once; only the first is kept");
    return;
  }
  result.mesh.regions.push_back({std::move(name), std::move(labels)});
}

void addCellField(ReadResult& result, std::string name, int components, std::vector<float> values) {
  if (result.mesh.findCellField(name) >= 0) {
    result.stats.notes.push_back("cell field " + quoted(name) +
                                 " appears more than once; only the first is kept");
    return;
  }
  Field f;
  f.name = std::move(name);
  f.components = components;
  f.values = std::move(values);
  result.mesh.cellFields.push_back(std::move(f));
}

void addRegionsChecked(ReadResult& result, const std::string& name,
                       const std::vector<int64_t>& labels, const std::string& what) {
  size_t bad = 0;
  if (!fitsLabels(labels, &bad)) {
    result.stats.notes.push_back(what + " skipped: value " + std::to_string(labels[bad]) +
                                 " does not fit a 32-bit region label");
    return;
  }
  addRegions(result, name, std::vector<int32_t>(labels.begin(), labels.end()));
}

void addRegionsFromCells(ReadResult& result, const std::string& name,
                         const std::vector<int64_t>& perCell, const std::vector<uint8_t>& isTet,
                         const std::string& what) {
  addRegionsChecked(result, name, keepTetRows(perCell, isTet, 1), what);
}

}  // namespace tetspray::io
