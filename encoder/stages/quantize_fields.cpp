// Stage 3: each field component (of a vertex field, or a cell field) quantized to 2^bits - 1 steps
// over its exact range in the input (docs/FORMAT.md §7).
#include <cmath>
#include <stdexcept>

#include "encoder/io/quote.h"
#include "encoder/stages/stages.h"

namespace tetspray::stages {

void quantizeField(const Field& f, unsigned bits, format::FieldInfo& info,
                   std::vector<uint16_t>& q) {
  const double steps = double((1u << bits) - 1);
  info.name = f.name;
  info.components = uint8_t(f.components);
  info.bits = uint8_t(bits);
  info.min.assign(f.components, INFINITY);
  info.max.assign(f.components, -INFINITY);
  for (size_t j = 0; j < f.values.size(); ++j) {
    const int c = int(j % f.components);
    if (!std::isfinite(f.values[j]))
      throw std::runtime_error("field " + io::quoted(f.name) + " has a non-finite value");
    info.min[c] = std::min(info.min[c], f.values[j]);
    info.max[c] = std::max(info.max[c], f.values[j]);
  }
  q.resize(f.values.size());
  for (size_t j = 0; j < f.values.size(); ++j) {
    const int c = int(j % f.components);
    const double range = double(info.max[c]) - info.min[c];
    q[j] =
        range > 0 ? uint16_t(std::lround((double(f.values[j]) - info.min[c]) / range * steps)) : 0;
  }
}

void quantizeFields(const TetMesh& mesh, unsigned bits, EncodeState& s) {
  s.qf.assign(mesh.fields.size(), {});
  for (size_t i = 0; i < mesh.fields.size(); ++i) {
    format::FieldInfo info;
    quantizeField(mesh.fields[i], bits, info, s.qf[i]);
    s.fieldComponents.push_back(info.components);
    s.fieldMax.push_back(uint32_t((1u << bits) - 1));
    s.header.fields.push_back(std::move(info));
  }
}

}  // namespace tetspray::stages
