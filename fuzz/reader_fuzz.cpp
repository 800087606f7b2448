// libFuzzer target: one mesh reader (encoder/io/) on arbitrary bytes, parsed in memory through
// its per-format entry point and finished as readMesh() does. Built once per format, chosen by
// TETSPRAY_FUZZ_READER (1 TetGen, 2 medit, 3 MFEM, 4 Gmsh, 5 VTK legacy, 6 VTK XML). TetGen's two
// files come as one input: the .node text, a NUL byte, the .ele text.
//
// A reader must either return a mesh that passes the checks below or throw MeshIoError whose
// message names the file, is printable ASCII and is not huge. Any other exception escapes to
// libFuzzer as a crash.
#include <string>
#include <string_view>

#include "encoder/io/mesh_io.h"
#include "fuzz/fuzz_check.h"

#ifndef TETSPRAY_FUZZ_READER
#error "define TETSPRAY_FUZZ_READER (1..6)"
#endif

namespace {

using namespace tetspray;

const char* const kName = "fuzz-input";

void read(const std::string& data, io::ReadResult& r, const io::ProgressFn& progress) {
#if TETSPRAY_FUZZ_READER == 1
  const size_t nul = data.find('\0');
  const std::string node = data.substr(0, nul);
  const std::string ele = nul == std::string::npos ? std::string() : data.substr(nul + 1);
  io::readTetGen(kName, node, kName, ele, r, progress);
#elif TETSPRAY_FUZZ_READER == 2
  io::readMedit(kName, data, r, progress);
#elif TETSPRAY_FUZZ_READER == 3
  io::readMfem(kName, data, r, progress);
#elif TETSPRAY_FUZZ_READER == 4
  io::readGmsh(kName, data, r, progress);
#elif TETSPRAY_FUZZ_READER == 5
  io::readVtkLegacy(kName, data, r, progress);
#elif TETSPRAY_FUZZ_READER == 6
  io::readVtu(kName, data, r, progress);
#else
#error "TETSPRAY_FUZZ_READER must be 1..6"
#endif
}

void checkMessage(const std::string& m) {
  FUZZ_CHECK(m.rfind(kName, 0) == 0, "message does not name the file: %s", m.c_str());
  FUZZ_CHECK(m.size() < 600, "a %zu-byte message", m.size());
  for (unsigned char c : m)
    FUZZ_CHECK(c >= 0x20 && c < 0x7f, "byte 0x%02x in message: %s", c, m.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* bytes, size_t size) {
  const std::string data(reinterpret_cast<const char*>(bytes), size);
  io::ReadResult r;
  double lastProgress = 0;
  const io::ProgressFn progress = [&](double f) {
    FUZZ_CHECK(f >= 0 && f <= 1.0000001, "progress %g", f);
    lastProgress = f;
  };
  try {
    read(data, r, progress);
    io::finishMesh(kName, r);
  } catch (const io::MeshIoError& e) {
    checkMessage(e.what());
    return 0;
  }
  // A mesh came out: it must be one finishMesh() vouches for.
  const TetMesh& m = r.mesh;
  const uint64_t nv = m.vertexCount();
  for (const Tet& t : m.tets)
    for (int k = 0; k < 4; ++k) {
      FUZZ_CHECK(t[k] < nv, "tet names vertex %u of %llu", t[k], (unsigned long long)nv);
      for (int j = 0; j < k; ++j) FUZZ_CHECK(t[j] != t[k], "tet repeats vertex %u", t[k]);
    }
  for (const Field& f : m.fields)
    FUZZ_CHECK(f.components >= 1 && f.values.size() == uint64_t(f.components) * nv,
               "field of %zu values, %d x %llu", f.values.size(), f.components,
               (unsigned long long)nv);
  const uint64_t nt = m.tetCount();
  for (const Field& f : m.cellFields)
    FUZZ_CHECK(f.components >= 1 && f.values.size() == uint64_t(f.components) * nt,
               "cell field of %zu values, %d x %llu", f.values.size(), f.components,
               (unsigned long long)nt);
  for (const CellLabels& l : m.regions)
    FUZZ_CHECK(l.labels.size() == nt, "region set of %zu labels for %llu tets", l.labels.size(),
               (unsigned long long)nt);
  for (const std::string& note : r.stats.notes)
    for (unsigned char c : note) FUZZ_CHECK(c >= 0x20 && c < 0x7f, "byte 0x%02x in a note", c);
  return 0;
}
