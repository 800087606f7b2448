// Per-tet data as the readers collect it. Files give their cell arrays per cell of the file, tets
// and the other cells alike, and readers keep tets only; these helpers cut an array down to the
// kept tets and add it to the mesh under one naming rule for every format.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "encoder/io/mesh_io.h"

namespace tetspray::io {

// Region labels are int32 in the model; true when every value fits. `bad` (if given) gets the
// index of the first value that does not.
bool fitsLabels(const std::vector<int64_t>& values, size_t* bad = nullptr);

// Values of the cells whose `isTet` entry is set, `components` values per cell, in cell order.
// `values.size()` must be components * isTet.size().
template <typename T>
std::vector<T> keepTetRows(const std::vector<T>& values, const std::vector<uint8_t>& isTet,
                           size_t components) {
  std::vector<T> out;
  for (size_t c = 0; c < isTet.size(); ++c)
    if (isTet[c])
      out.insert(out.end(), values.begin() + c * components, values.begin() + (c + 1) * components);
  return out;
}

// Adds a region set (labels already one per tet) or a cell field, unless one of the same kind
// already has that name: then a note says that only the first is kept, as for point data.
void addRegions(ReadResult& result, std::string name, std::vector<int32_t> labels);
void addCellField(ReadResult& result, std::string name, int components, std::vector<float> values);

// Labels given as int64 (one per tet) as a region set, or a note saying that they do not fit.
void addRegionsChecked(ReadResult& result, const std::string& name,
                       const std::vector<int64_t>& labels, const std::string& what);
// An integer array of the cells as labels (tets only), or a note saying why it is not kept.
// `what` names the array in the note ("CELL_DATA SCALARS 'mat_id'").
void addRegionsFromCells(ReadResult& result, const std::string& name,
                         const std::vector<int64_t>& perCell, const std::vector<uint8_t>& isTet,
                         const std::string& what);

}  // namespace tetspray::io
