// libFuzzer target: small mesh -> encode -> decode -> the same mesh.
//
// The input describes the mesh: a grid of up to 4 x 4 x 4 cubes, each present or not (so the
// mesh can be several pieces, or cubes touching only at an edge or a corner: pinched vertices),
// each cube cut into six tets, vertices moved by small offsets (which may turn tets over; the
// reader's repair flips them back, giving overlapping tets, as broken input files do), an
// optional scalar field, optional region labels (flag bit 5), and the encoder's options. A mesh
// that validate() accepts must encode (unless it has overlapping tets or slivers no grid keeps
// positive, which the encoder must refuse), and the stream must decode completely to the input's
// tets on the encoder's grid, each with its labels.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/level_check.h"
#include "encoder/encode.h"
#include "encoder/io/mesh_io.h"
#include "encoder/quantize.h"
#include "fuzz/fuzz_check.h"

namespace {

using namespace tetspray;

// Reads the input front to back; zeros once it runs out.
class Bytes {
 public:
  Bytes(const uint8_t* d, size_t n) : d_(d), n_(n) {}
  uint8_t next() { return at_ < n_ ? d_[at_++] : 0; }
  bool bit() {
    if (bits_ == 0) {
      cur_ = next();
      bits_ = 8;
    }
    --bits_;
    return (cur_ >> bits_) & 1;
  }

 private:
  const uint8_t* d_;
  size_t n_, at_ = 0;
  uint8_t cur_ = 0;
  int bits_ = 0;
};

template <typename T>
std::array<T, 4> canonicalOriented(std::array<T, 4> t) {
  const size_t m = size_t(std::min_element(t.begin(), t.end()) - t.begin());
  if (m == 1) t = {t[1], t[0], t[3], t[2]};
  if (m == 2) t = {t[2], t[3], t[0], t[1]};
  if (m == 3) t = {t[3], t[2], t[1], t[0]};
  while (t[2] < t[1] || t[3] < t[1]) t = {t[0], t[2], t[3], t[1]};
  return t;
}

using Q = std::array<uint32_t, 3>;

// The encoder's grid positions (encoder/quantize.h: the nearest grid point, but for vertices of
// slivers moved to keep every tet positive; tests/test_quantize.cpp checks that contract).
std::vector<Q> quantize(const Quantization& qz) {
  std::vector<Q> q(qz.q.size());
  for (size_t v = 0; v < q.size(); ++v)
    for (int k = 0; k < 3; ++k) q[v][k] = uint32_t(qz.q[v][k]);
  return q;
}

// The tets as sorted, canonically rotated quadruples of quantized positions.
std::vector<std::array<Q, 4>> positionTets(const std::vector<Tet>& tets, const std::vector<Q>& q) {
  std::vector<std::array<Q, 4>> out;
  out.reserve(tets.size());
  for (const Tet& t : tets)
    out.push_back(canonicalOriented(std::array<Q, 4>{q[t[0]], q[t[1]], q[t[2]], q[t[3]]}));
  std::sort(out.begin(), out.end());
  return out;
}

TetMesh gridMesh(Bytes& in, uint32_t n[3], bool withField) {
  const uint32_t vx = n[0] + 1, vy = n[1] + 1, vz = n[2] + 1;
  auto vid = [&](uint32_t i, uint32_t j, uint32_t k) { return (k * vy + j) * vx + i; };
  TetMesh m;
  m.positions.resize(size_t(vx) * vy * vz);
  static const int kPerms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1},
                                   {1, 0, 2}, {0, 2, 1}, {2, 1, 0}};
  for (uint32_t k = 0; k < n[2]; ++k)
    for (uint32_t j = 0; j < n[1]; ++j)
      for (uint32_t i = 0; i < n[0]; ++i) {
        if (!in.bit()) continue;
        for (int p = 0; p < 6; ++p) {
          uint32_t c[3] = {i, j, k};
          Tet t;
          t[0] = vid(c[0], c[1], c[2]);
          for (int s = 0; s < 3; ++s) {
            ++c[kPerms[p][s]];
            t[s + 1] = vid(c[0], c[1], c[2]);
          }
          if (p >= 3) std::swap(t[2], t[3]);  // odd permutations: keep the orientation positive
          m.tets.push_back(t);
        }
      }
  for (uint32_t k = 0; k < vz; ++k)
    for (uint32_t j = 0; j < vy; ++j)
      for (uint32_t i = 0; i < vx; ++i) {
        const double c[3] = {double(i), double(j), double(k)};
        Vec3& p = m.positions[vid(i, j, k)];
        for (int a = 0; a < 3; ++a) p[a] = c[a] + (int8_t(in.next()) / 128.0) * 0.45;
      }
  if (withField) {
    Field f;
    f.name = "f";
    f.components = 1;
    for (size_t v = 0; v < m.positions.size(); ++v) f.values.push_back(float(in.next()) - 100.0f);
    m.fields.push_back(std::move(f));
  }
  return m;
}

// Per-tet data from the input (flag bit 5): a region label per cube (a few large regions, as
// materials are) and, per tet, a label from the input (noise), as two region sets.
void addRegions(Bytes& in, TetMesh& m) {
  CellLabels cubes{"cube", {}}, noise{"noise", {}};
  int32_t label = 0;
  for (size_t t = 0; t < m.tets.size(); ++t) {
    if (t % 6 == 0) label = int32_t(in.next() % 3) - 1;
    cubes.labels.push_back(label);
    noise.labels.push_back(int32_t(uint32_t(in.next()) << 24) ^ int32_t(t % 5));
  }
  m.regions = {std::move(cubes), std::move(noise)};
}

// The tets with their labels, as sorted (position quadruple, labels) pairs, so that they can be
// compared whatever the tet order.
std::vector<std::pair<std::array<Q, 4>, std::vector<int32_t>>> labelledTets(
    const std::vector<Tet>& tets, const std::vector<Q>& q, const std::vector<CellLabels>& regions) {
  std::vector<std::pair<std::array<Q, 4>, std::vector<int32_t>>> out;
  for (size_t i = 0; i < tets.size(); ++i) {
    const Tet& t = tets[i];
    std::vector<int32_t> labels;
    for (const CellLabels& r : regions) labels.push_back(r.labels[i]);
    out.push_back(
        {canonicalOriented(std::array<Q, 4>{q[t[0]], q[t[1]], q[t[2]], q[t[3]]}), labels});
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Bytes in(data, size);
  uint32_t n[3];
  for (uint32_t& x : n) x = 1 + in.next() % 4;
  const uint8_t flags = in.next();
  EncodeOptions opt;
  opt.paper = flags & 1;
  opt.keepOrder = flags & 2;
  const bool withField = flags & 4;
  const uint32_t baseChoice = (flags >> 3) & 3;
  opt.baseVertices = baseChoice == 0 ? 0 : baseChoice == 1 ? 4 : 4 + in.next() % 60;
  opt.coordBits = 8 + in.next() % 17;

  io::ReadResult r;
  r.mesh = gridMesh(in, n, withField);
  if (r.mesh.tets.empty()) return 0;
  if (flags & 32) addRegions(in, r.mesh);
  try {
    io::finishMesh("fuzz-input", r);  // drops the vertices of absent cubes, flips inverted tets
  } catch (const io::MeshIoError&) {
    return 0;
  }
  const TetMesh& m = r.mesh;
  if (!validate(m).ok()) return 0;  // e.g. a flat tet; the encoder refuses those by design

  // The encoder refuses, by design, what no decoded level could show: two tets on the same side
  // of a face (moved vertices fold the grid), and slivers that no grid point within two steps
  // keeps positive. Everything else must encode.
  const bool overlapping = !checkManifoldFaces(m.tets).empty();
  Quantization qz;
  bool gridless = false;
  try {
    qz = quantizePositions(m, opt.coordBits);
  } catch (const std::runtime_error&) {
    gridless = true;
  }
  EncodeReport rep;
  std::string stream;
  try {
    stream = encodeMesh(m, opt, &rep);
  } catch (const std::exception& e) {
    FUZZ_CHECK(overlapping || gridless, "encodeMesh threw on a valid mesh: %s", e.what());
    return 0;
  }
  FUZZ_CHECK(!overlapping && !gridless, "encodeMesh accepted a mesh it must refuse");
  Decoder d;
  const DecodeStatus st = d.append(reinterpret_cast<const uint8_t*>(stream.data()), stream.size());
  FUZZ_CHECK(st == DecodeStatus::Complete, "the encoder's stream does not decode: %s",
             d.errorMessage().c_str());
  FUZZ_CHECK(d.vertexCount() == m.vertexCount() && d.tetCount() == m.tetCount(),
             "decoded %zu vertices / %zu tets, encoded %zu / %zu", size_t(d.vertexCount()),
             size_t(d.tetCount()), m.vertexCount(), m.tetCount());
  const std::vector<Q> qin = quantize(qz);
  std::vector<Q> qout;
  for (const auto& p : d.quantizedPositions()) qout.push_back({p[0], p[1], p[2]});
  if (opt.keepOrder) {
    const std::vector<uint32_t>& perm = d.permutation();
    FUZZ_CHECK(perm.size() == m.vertexCount(), "permutation of %zu", perm.size());
    for (size_t i = 0; i < perm.size(); ++i)
      FUZZ_CHECK(perm[i] < qin.size() && qout[i] == qin[perm[i]], "vertex %zu moved", i);
  }
  FUZZ_CHECK(positionTets(d.tets(), qout) == positionTets(m.tets, qin),
             "the decoded tets are not the input's");
  // Per-tet data goes with its tet (default mode; paper mode leaves it out).
  const TetMesh out = d.toMesh();
  FUZZ_CHECK(out.regions.size() == (opt.paper ? 0 : m.regions.size()), "%zu region sets decoded",
             out.regions.size());
  if (!opt.paper && !m.regions.empty())
    FUZZ_CHECK(labelledTets(out.tets, qout, out.regions) == labelledTets(m.tets, qin, m.regions),
               "the decoded labels are not the input's");
  return 0;
}
