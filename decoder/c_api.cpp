// The flat C API of decoder/tetspray.h over tetspray::Decoder. No exception crosses it: the only
// one the decoder can raise is std::bad_alloc, which becomes TETSPRAY_E_OUT_OF_MEMORY.
#include <new>

#include "decoder/decoder.h"
#include "decoder/tetspray.h"

struct tetspray_decoder {
  explicit tetspray_decoder(uint32_t maxLod) : d(maxLod) { d.countSymbolCosts(false); }
  tetspray::Decoder d;
  bool outOfMemory = false;
};

namespace {

// Runs an accessor that may allocate its cache (positions, boundary, field values): running out of
// memory there fails the decoder and gives NULL instead of letting the exception cross the C API.
template <class F>
auto guarded(tetspray_decoder* d, F f) -> decltype(f()) {
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
  try {
    return f();
  } catch (const std::bad_alloc&) {
    d->outOfMemory = true;
    return nullptr;
  }
#else
  (void)d;
  return f();
#endif
}

const char* kOutOfMemory = "out of memory";
const char* kNoDecoder = "no decoder (tetspray_decoder_create returned NULL: out of memory)";
}  // namespace

extern "C" {

tetspray_decoder* tetspray_decoder_create(uint32_t max_lod) {
  return new (std::nothrow) tetspray_decoder(max_lod);
}

void tetspray_decoder_destroy(tetspray_decoder* d) {
  delete d;
}

int tetspray_decoder_append(tetspray_decoder* d, const uint8_t* data, size_t size) {
  if (!d || d->outOfMemory) return TETSPRAY_ERROR;
  if (!data && size) size = 0;
#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
  try {
    d->d.append(data, size);
  } catch (const std::bad_alloc&) {
    d->outOfMemory = true;
    d->d.recoverFromAllocationFailure();  // the last complete level stays readable
    return TETSPRAY_ERROR;
  }
#else
  d->d.append(data, size);
#endif
  return tetspray_decoder_status(d);
}

int tetspray_decoder_status(const tetspray_decoder* d) {
  if (!d || d->outOfMemory) return TETSPRAY_ERROR;
  switch (d->d.status()) {
    case tetspray::DecodeStatus::NeedMoreData:
      return TETSPRAY_NEED_MORE_DATA;
    case tetspray::DecodeStatus::Complete:
      return TETSPRAY_COMPLETE;
    default:
      return TETSPRAY_ERROR;
  }
}

int tetspray_decoder_error(const tetspray_decoder* d) {
  if (!d || d->outOfMemory) return TETSPRAY_E_OUT_OF_MEMORY;
  return static_cast<int>(d->d.error());  // DecodeError values match the TETSPRAY_E_ codes
}

const char* tetspray_decoder_error_message(const tetspray_decoder* d) {
  if (!d) return kNoDecoder;
  return d->outOfMemory ? kOutOfMemory : d->d.errorMessage().c_str();
}

uint32_t tetspray_decoder_total_lods(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.hasHeader() ? d->d.header().lods + 1 : 0;
}
uint32_t tetspray_decoder_final_vertex_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.hasHeader() ? d->d.header().vertices : 0;
}
uint32_t tetspray_decoder_final_tet_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.hasHeader() ? d->d.header().tets : 0;
}
uint64_t tetspray_decoder_stream_bytes(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.hasHeader() ? d->d.header().streamBytes : 0;
}
void tetspray_decoder_bounds(const tetspray_decoder* d, double out[6]) {
  if (!out) return;
  const bool have = d && d->d.hasHeader();
  for (int k = 0; k < 3; ++k) {
    out[k] = have ? d->d.header().bboxMin[k] : 0;
    out[3 + k] = have ? d->d.header().bboxMax[k] : 0;
  }
}

uint32_t tetspray_decoder_lod_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.levelCount();
}
uint32_t tetspray_decoder_vertex_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.vertexCount();
}
uint32_t tetspray_decoder_tet_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.tetCount();
}

const float* tetspray_decoder_positions_f32(tetspray_decoder* d) {
  if (!d || d->d.vertexCount() == 0) return nullptr;
  return guarded(d, [&]() -> const float* { return d->d.positionsF32().data(); });
}
const double* tetspray_decoder_positions_f64(tetspray_decoder* d) {
  if (!d || d->d.vertexCount() == 0) return nullptr;
  return guarded(d, [&]() -> const double* { return d->d.positions().data(); });
}
const uint32_t* tetspray_decoder_tets(const tetspray_decoder* d) {
  if (!d) return nullptr;
  return d->d.tets().empty() ? nullptr : d->d.tets()[0].data();
}
const uint32_t* tetspray_decoder_boundary_triangles(tetspray_decoder* d, uint32_t* count) {
  if (!d) {
    if (count) *count = 0;
    return nullptr;
  }
  if (count) *count = 0;
  return guarded(d, [&]() -> const uint32_t* {
    const auto& b = d->d.boundaryTriangles();
    if (count) *count = static_cast<uint32_t>(b.size());
    return b.empty() ? nullptr : b[0].data();
  });
}

const uint32_t* tetspray_decoder_boundary_tets(tetspray_decoder* d, uint32_t* count) {
  if (count) *count = 0;
  if (!d) return nullptr;
  return guarded(d, [&]() -> const uint32_t* {
    const auto& b = d->d.boundaryTets();
    if (count) *count = static_cast<uint32_t>(b.size());
    return b.empty() ? nullptr : b.data();
  });
}

uint32_t tetspray_decoder_field_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.hasHeader() ? static_cast<uint32_t>(d->d.header().fields.size()) : 0;
}
const char* tetspray_decoder_field_name(const tetspray_decoder* d, uint32_t field) {
  if (field >= tetspray_decoder_field_count(d)) return nullptr;
  return d->d.header().fields[field].name.c_str();
}
uint32_t tetspray_decoder_field_components(const tetspray_decoder* d, uint32_t field) {
  if (field >= tetspray_decoder_field_count(d)) return 0;
  return d->d.header().fields[field].components;
}
const float* tetspray_decoder_field_values(tetspray_decoder* d, uint32_t field) {
  if (field >= tetspray_decoder_field_count(d)) return nullptr;
  return guarded(d, [&]() -> const float* { return d->d.fieldValues(field).data(); });
}

uint32_t tetspray_decoder_region_set_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.hasHeader() ? static_cast<uint32_t>(d->d.header().regionSets.size()) : 0;
}
const char* tetspray_decoder_region_set_name(const tetspray_decoder* d, uint32_t set) {
  if (set >= tetspray_decoder_region_set_count(d)) return nullptr;
  return d->d.header().regionSets[set].c_str();
}
const int32_t* tetspray_decoder_region_labels(const tetspray_decoder* d, uint32_t set,
                                              uint32_t* count) {
  if (count) *count = 0;
  if (set >= tetspray_decoder_region_set_count(d)) return nullptr;
  const auto& l = d->d.regionLabels(set);
  if (count) *count = static_cast<uint32_t>(l.size());
  return l.empty() ? nullptr : l.data();
}
uint32_t tetspray_decoder_cell_field_count(const tetspray_decoder* d) {
  if (!d) return 0;
  return d->d.hasHeader() ? static_cast<uint32_t>(d->d.header().cellFields.size()) : 0;
}
const char* tetspray_decoder_cell_field_name(const tetspray_decoder* d, uint32_t field) {
  if (field >= tetspray_decoder_cell_field_count(d)) return nullptr;
  return d->d.header().cellFields[field].name.c_str();
}
uint32_t tetspray_decoder_cell_field_components(const tetspray_decoder* d, uint32_t field) {
  if (field >= tetspray_decoder_cell_field_count(d)) return 0;
  return d->d.header().cellFields[field].components;
}
const float* tetspray_decoder_cell_field_values(tetspray_decoder* d, uint32_t field,
                                                uint32_t* count) {
  if (count) *count = 0;
  if (field >= tetspray_decoder_cell_field_count(d)) return nullptr;
  return guarded(d, [&]() -> const float* {
    const auto& v = d->d.cellFieldValues(field);
    if (count) *count = static_cast<uint32_t>(v.size());
    return v.empty() ? nullptr : v.data();
  });
}

const uint32_t* tetspray_decoder_permutation(const tetspray_decoder* d, uint32_t* count) {
  if (!d) {
    if (count) *count = 0;
    return nullptr;
  }
  const auto& p = d->d.permutation();
  if (count) *count = static_cast<uint32_t>(p.size());
  return p.empty() ? nullptr : p.data();
}

}  // extern "C"
