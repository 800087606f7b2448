// libFuzzer target: the decoder's flat C API (decoder/tetspray.h) on arbitrary bytes.
//
// The input is the stream. It is decoded whole, and again appended in pieces of random sizes,
// with create(max_lod) varied (sizes and max_lod drawn from a generator seeded by the input, so
// a saved input replays exactly). After every append every accessor is read in full (the
// sanitizers catch a short array) and checked against the others: status and error agree,
// counts never exceed the header's, every tet index is below the vertex count and no tet
// repeats a vertex, boundary triangles and the permutation are in range. The whole and the
// split decode must end in the same status, error, error message and mesh (boundary included:
// the split decode keeps its boundary through the splits from its first look on, the whole one
// computes it from scratch at the end, so this checks the one against the other). Every tet handed
// out must be positively oriented: the decoder promises it on its integer grid, which the C API
// does not show, so the test here is on the decoded positions and only fails where the
// floating-point determinant is negative beyond its rounding error (the affine dequantization keeps
// the sign).
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "decoder/tetspray.h"
#include "fuzz/fuzz_check.h"

namespace {

using tetspray::fuzz::Rng;

// Everything a caller can read from a decoder, copied out.
struct Seen {
  int status = 0, error = 0;
  std::string message;
  uint32_t lods = 0, totalLods = 0, finalVertices = 0, finalTets = 0;
  uint64_t streamBytes = 0;
  uint32_t vertices = 0, tets = 0;
  std::vector<uint32_t> tetIndices, boundary, permutation;
  std::vector<double> positions;
  std::vector<float> positionsF32;
  std::vector<std::vector<float>> fields;
  std::vector<std::string> fieldNames;
  std::vector<std::vector<int32_t>> regions;   // per region set: a label per tet
  std::vector<std::vector<float>> cellFields;  // per cell field: components per tet

  bool sameMesh(const Seen& o) const {
    return lods == o.lods && vertices == o.vertices && tets == o.tets &&
           tetIndices == o.tetIndices && boundary == o.boundary && permutation == o.permutation &&
           fieldNames == o.fieldNames && fields == o.fields && regions == o.regions &&
           cellFields == o.cellFields && positions.size() == o.positions.size() &&
           (positions.empty() || std::memcmp(positions.data(), o.positions.data(),
                                             positions.size() * sizeof(double)) == 0);
  }
};

// True when the tet is certainly inverted: its determinant is below minus a bound on the rounding
// error of computing it (a Shewchuk-style bound, made generous).
bool certainlyInverted(const double* p, const uint32_t* t) {
  const double* a = p + 3 * size_t(t[0]);
  const double* b = p + 3 * size_t(t[1]);
  const double* c = p + 3 * size_t(t[2]);
  const double* d = p + 3 * size_t(t[3]);
  const double bx = b[0] - a[0], by = b[1] - a[1], bz = b[2] - a[2];
  const double cx = c[0] - a[0], cy = c[1] - a[1], cz = c[2] - a[2];
  const double dx = d[0] - a[0], dy = d[1] - a[1], dz = d[2] - a[2];
  const double det = bx * (cy * dz - cz * dy) + by * (cz * dx - cx * dz) + bz * (cx * dy - cy * dx);
  const double permanent = std::fabs(bx) * (std::fabs(cy * dz) + std::fabs(cz * dy)) +
                           std::fabs(by) * (std::fabs(cz * dx) + std::fabs(cx * dz)) +
                           std::fabs(bz) * (std::fabs(cx * dy) + std::fabs(cy * dx));
  return det < -1e-12 * permanent;
}

// The per-tet data (docs/FORMAT.md §13): one label per tet of each region set, components values
// per tet of each cell field, NULL with a count of 0 for an index past the last.
void readCells(tetspray_decoder* d, Seen& s) {
  const uint32_t nr = tetspray_decoder_region_set_count(d);
  const uint32_t nc = tetspray_decoder_cell_field_count(d);
  FUZZ_CHECK(nr <= 8 && nc <= 8, "%u region sets, %u cell fields", nr, nc);
  uint32_t n = 1;
  FUZZ_CHECK(tetspray_decoder_region_labels(d, nr, &n) == nullptr && n == 0, "labels of set %u",
             nr);
  FUZZ_CHECK(tetspray_decoder_region_set_name(d, nr) == nullptr, "a name for set %u", nr);
  n = 1;
  FUZZ_CHECK(tetspray_decoder_cell_field_values(d, nc, &n) == nullptr && n == 0,
             "values of cell field %u", nc);
  FUZZ_CHECK(tetspray_decoder_cell_field_components(d, nc) == 0, "components of cell field %u", nc);
  for (uint32_t r = 0; r < nr; ++r) {
    FUZZ_CHECK(tetspray_decoder_region_set_name(d, r) != nullptr, "set %u has no name", r);
    const int32_t* l = tetspray_decoder_region_labels(d, r, &n);
    FUZZ_CHECK(n == s.tets && (n == 0 || l != nullptr), "%u labels for %u tets", n, s.tets);
    s.regions.emplace_back(l, l + n);
  }
  for (uint32_t f = 0; f < nc; ++f) {
    FUZZ_CHECK(tetspray_decoder_cell_field_name(d, f) != nullptr, "cell field %u has no name", f);
    const uint32_t c = tetspray_decoder_cell_field_components(d, f);
    FUZZ_CHECK(c == 1 || c == 3, "cell field %u has %u components", f, c);
    const float* v = tetspray_decoder_cell_field_values(d, f, &n);
    FUZZ_CHECK(n == c * s.tets && (n == 0 || v != nullptr), "%u cell values for %u tets", n,
               s.tets);
    s.cellFields.emplace_back(v, v + n);
  }
}

// Reads every accessor of `d` after an append that returned `status`, checking each.
Seen look(tetspray_decoder* d, int status) {
  Seen s;
  s.status = status;
  FUZZ_CHECK(status >= 0 && status <= 2, "status %d", status);
  FUZZ_CHECK(tetspray_decoder_status(d) == status, "append said %d, status() %d", status,
             tetspray_decoder_status(d));
  s.error = tetspray_decoder_error(d);
  const char* message = tetspray_decoder_error_message(d);
  FUZZ_CHECK(message != nullptr, "null error message");
  s.message = message;
  FUZZ_CHECK((status == TETSPRAY_ERROR) == (s.error != TETSPRAY_OK), "status %d, error %d", status,
             s.error);
  FUZZ_CHECK(s.error >= 0 && s.error <= TETSPRAY_E_OUT_OF_MEMORY, "error code %d", s.error);
  FUZZ_CHECK(s.message.empty() == (s.error == TETSPRAY_OK), "error %d with message '%s'", s.error,
             message);
  if (s.error != TETSPRAY_OK)
    FUZZ_CHECK(s.message.rfind("stream byte ", 0) == 0, "message '%s' names no offset", message);

  s.totalLods = tetspray_decoder_total_lods(d);
  s.finalVertices = tetspray_decoder_final_vertex_count(d);
  s.finalTets = tetspray_decoder_final_tet_count(d);
  s.streamBytes = tetspray_decoder_stream_bytes(d);
  double bounds[6];
  tetspray_decoder_bounds(d, bounds);
  s.lods = tetspray_decoder_lod_count(d);
  s.vertices = tetspray_decoder_vertex_count(d);
  s.tets = tetspray_decoder_tet_count(d);
  FUZZ_CHECK(s.lods <= s.totalLods || (s.lods == 0 && s.totalLods == 0), "lod %u of %u", s.lods,
             s.totalLods);
  if (s.lods == 0) {
    FUZZ_CHECK(s.vertices == 0 && s.tets == 0, "%u vertices, %u tets before any level", s.vertices,
               s.tets);
  } else {
    FUZZ_CHECK(s.vertices <= s.finalVertices, "%u vertices, final %u", s.vertices, s.finalVertices);
    FUZZ_CHECK(s.tets <= s.finalTets, "%u tets, final %u", s.tets, s.finalTets);
    FUZZ_CHECK(s.tets > 0 && s.vertices >= 4, "level %u: %u vertices, %u tets", s.lods, s.vertices,
               s.tets);
  }

  const size_t nv = s.vertices, nt = s.tets;
  const double* p64 = tetspray_decoder_positions_f64(d);
  const float* p32 = tetspray_decoder_positions_f32(d);
  if (nv > 0) FUZZ_CHECK(p64 && p32, "no positions for %zu vertices", nv);
  if (nv > 0) s.positions.assign(p64, p64 + 3 * nv);
  if (nv > 0) s.positionsF32.assign(p32, p32 + 3 * nv);
  for (size_t i = 0; i < s.positionsF32.size(); ++i)
    FUZZ_CHECK(std::isnan(s.positions[i]) || float(s.positions[i]) == s.positionsF32[i] ||
                   std::isinf(s.positionsF32[i]),
               "f32 position %zu is %g, f64 %g", i, double(s.positionsF32[i]), s.positions[i]);

  const uint32_t* tets = tetspray_decoder_tets(d);
  if (nt > 0) FUZZ_CHECK(tets != nullptr, "no tets for %zu", nt);
  if (nt > 0) s.tetIndices.assign(tets, tets + 4 * nt);
  for (size_t t = 0; t < nt; ++t) {
    const uint32_t* x = &s.tetIndices[4 * t];
    for (int k = 0; k < 4; ++k) {
      FUZZ_CHECK(x[k] < nv, "tet %zu names vertex %u of %zu", t, x[k], nv);
      for (int j = 0; j < k; ++j)
        FUZZ_CHECK(x[j] != x[k], "tet %zu names vertex %u twice (level %u)", t, x[k], s.lods);
    }
    FUZZ_CHECK(!certainlyInverted(s.positions.data(), x), "tet %zu is inverted", t);
  }

  uint32_t nb = 0;
  const uint32_t* boundary = tetspray_decoder_boundary_triangles(d, &nb);
  FUZZ_CHECK(nb <= 4 * nt, "%u boundary triangles for %zu tets", nb, nt);
  if (nb > 0) FUZZ_CHECK(boundary != nullptr, "no boundary array for %u triangles", nb);
  if (nb > 0) s.boundary.assign(boundary, boundary + 3 * size_t(nb));
  for (uint32_t x : s.boundary) FUZZ_CHECK(x < nv, "boundary names vertex %u of %zu", x, nv);

  const uint32_t nf = tetspray_decoder_field_count(d);
  FUZZ_CHECK(nf <= 255, "%u fields", nf);
  FUZZ_CHECK(tetspray_decoder_field_name(d, nf) == nullptr, "a name for field %u of %u", nf, nf);
  FUZZ_CHECK(tetspray_decoder_field_components(d, nf) == 0, "components of field %u of %u", nf, nf);
  FUZZ_CHECK(tetspray_decoder_field_values(d, nf) == nullptr, "values of field %u of %u", nf, nf);
  for (uint32_t f = 0; f < nf; ++f) {
    const char* name = tetspray_decoder_field_name(d, f);
    FUZZ_CHECK(name != nullptr, "field %u has no name", f);
    s.fieldNames.push_back(name);
    const uint32_t c = tetspray_decoder_field_components(d, f);
    FUZZ_CHECK(c == 1 || c == 3, "field %u has %u components", f, c);
    const float* v = tetspray_decoder_field_values(d, f);
    if (nv > 0) FUZZ_CHECK(v != nullptr, "field %u has no values", f);
    s.fields.emplace_back(v, v + (nv > 0 ? size_t(c) * nv : 0));
  }

  readCells(d, s);

  uint32_t np = 0;
  const uint32_t* perm = tetspray_decoder_permutation(d, &np);
  if (perm) {
    FUZZ_CHECK(np == nv, "permutation of %u for %zu vertices", np, nv);
    s.permutation.assign(perm, perm + np);
    std::vector<uint8_t> hit(np, 0);
    for (uint32_t x : s.permutation) {
      FUZZ_CHECK(x < np && !hit[x], "permutation entry %u of %u repeated or out of range", x, np);
      hit[x] = 1;
    }
  } else {
    FUZZ_CHECK(np == 0, "null permutation of %u", np);
  }
  return s;
}

// Appends the input in pieces, checking after each; returns what the end looks like.
Seen decodeInPieces(const uint8_t* data, size_t size, uint32_t maxLod, Rng& rng) {
  tetspray_decoder* d = tetspray_decoder_create(maxLod);
  FUZZ_CHECK(d != nullptr, "create failed");
  Seen last = look(d, tetspray_decoder_append(d, nullptr, 0));
  size_t at = 0;
  while (at < size) {
    // Small pieces, large ones, and now and then an empty append.
    const uint64_t kind = rng.range(0, 9);
    size_t n = kind < 4 ? rng.range(1, 64) : kind < 9 ? rng.range(1, 4096) : 0;
    if (n > size - at) n = size - at;
    const int status = tetspray_decoder_append(d, data + at, n);
    at += n;
    if (status == last.status && tetspray_decoder_lod_count(d) == last.lods) {
      // Nothing new to see: the counts must say so (a full look at every append of a small
      // piece would cost more than the decoding).
      FUZZ_CHECK(tetspray_decoder_status(d) == status && tetspray_decoder_error(d) == last.error &&
                     tetspray_decoder_vertex_count(d) == last.vertices &&
                     tetspray_decoder_tet_count(d) == last.tets,
                 "the decoder changed without a new level or status");
      continue;
    }
    const Seen now = look(d, status);
    FUZZ_CHECK(now.lods >= last.lods, "level count went back from %u to %u", last.lods, now.lods);
    // Bytes after a complete stream (all of it asked for) are trailing data, an error that leaves
    // the levels as they were, as when the whole input arrives at once; nothing else may follow
    // a final status.
    const bool trailing = last.status == TETSPRAY_COMPLETE && maxLod == UINT32_MAX &&
                          now.status == TETSPRAY_ERROR && now.error == TETSPRAY_E_TRAILING_DATA &&
                          now.lods == last.lods;
    FUZZ_CHECK(last.status == TETSPRAY_NEED_MORE_DATA || trailing,
               "an append after status %d changed the decoder", last.status);
    last = now;
  }
  last = look(d, tetspray_decoder_status(d));  // every accessor once more at the end
  tetspray_decoder_destroy(d);
  return last;
}

Seen decodeWhole(const uint8_t* data, size_t size, uint32_t maxLod) {
  tetspray_decoder* d = tetspray_decoder_create(maxLod);
  FUZZ_CHECK(d != nullptr, "create failed");
  const Seen s = look(d, tetspray_decoder_append(d, data, size));
  tetspray_decoder_destroy(d);
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Rng rng(tetspray::fuzz::hashBytes(data, size));
  const uint64_t pick = rng.range(0, 3);
  const uint32_t maxLod = pick < 2 ? UINT32_MAX : uint32_t(rng.range(0, 6));
  const Seen whole = decodeWhole(data, size, maxLod);
  if (whole.status == TETSPRAY_COMPLETE && maxLod == UINT32_MAX) {
    FUZZ_CHECK(whole.lods == whole.totalLods, "complete with %u of %u levels", whole.lods,
               whole.totalLods);
    FUZZ_CHECK(whole.vertices == whole.finalVertices && whole.tets == whole.finalTets,
               "complete with %u vertices / %u tets, header says %u / %u", whole.vertices,
               whole.tets, whole.finalVertices, whole.finalTets);
  }
  if (whole.status == TETSPRAY_COMPLETE && maxLod != UINT32_MAX)
    FUZZ_CHECK(whole.lods == std::min<uint64_t>(uint64_t(maxLod) + 1, whole.totalLods),
               "max_lod %u: complete with %u of %u levels", maxLod, whole.lods, whole.totalLods);
  const Seen split = decodeInPieces(data, size, maxLod, rng);
  FUZZ_CHECK(split.status == whole.status && split.error == whole.error,
             "whole: status %d error %d '%s'; in pieces: status %d error %d '%s'", whole.status,
             whole.error, whole.message.c_str(), split.status, split.error, split.message.c_str());
  FUZZ_CHECK(split.message == whole.message, "whole: '%s'; in pieces: '%s'", whole.message.c_str(),
             split.message.c_str());
  FUZZ_CHECK(split.sameMesh(whole), "whole and split decodes differ at level %u / %u", whole.lods,
             split.lods);
  return 0;
}
