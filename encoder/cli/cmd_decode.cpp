// tetspray decode IN.spray OUT [--lod K]
#include <cstdio>
#include <stdexcept>

#include "decoder/decoder.h"
#include "encoder/cli/cli.h"

namespace tetspray::cli {

namespace {
const char* kDecodeHelp =
    "usage: tetspray decode IN.spray OUT [--lod K] [--json] [--quiet]\n"
    "\n"
    "Decodes a progressive stream and writes level of detail K (0 = the base mesh; default: the\n"
    "last) as .vtu or TetGen .node/.ele. Streams made with --keep-order decode to the input's\n"
    "vertex numbering at the last level.\n"
    "\n"
    "  --lod K   the level to write\n"
    "  --json    print {input, output, lod, lods, vertices, tets} as JSON\n"
    "  --quiet   no messages on stderr\n";
}  // namespace

int runDecode(Args& args) {
  if (args.flag("help")) {
    std::fputs(kDecodeHelp, stdout);
    return 0;
  }
  std::string v;
  uint32_t lod = UINT32_MAX;
  if (args.option("lod", v)) {
    char* end = nullptr;
    unsigned long x = std::strtoul(v.c_str(), &end, 10);
    if (v.empty() || *end || x > 0xFFFFFFF0ul)
      throw UsageError{"--lod expects a level number, got '" + v + "'"};
    lod = uint32_t(x);
  }
  const bool json = args.flag("json");
  const bool quiet = args.flag("quiet");
  const std::vector<std::string> files = args.positionals(2, 2);

  const std::string bytes = io::readFile(files[0]);
  Decoder d(lod);
  d.append(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (d.status() == DecodeStatus::Error)
    throw std::runtime_error(files[0] + ": " + d.errorMessage());
  if (d.status() != DecodeStatus::Complete)
    throw std::runtime_error(files[0] + ": the stream is cut short (" +
                             std::to_string(d.levelCount()) + " complete levels)");
  const uint32_t lods = d.header().lods;
  if (lod != UINT32_MAX && lod > lods)
    throw std::runtime_error(files[0] + ": --lod " + std::to_string(lod) +
                             " but the stream has levels 0.." + std::to_string(lods));
  TetMesh m = d.toMesh();
  const uint32_t level = d.levelCount() - 1;
  if (level == lods && !d.permutation().empty()) {
    // Back to the input's numbering: decoded vertex i is input vertex permutation[i].
    const std::vector<uint32_t>& perm = d.permutation();
    TetMesh o;
    o.positions.resize(m.positions.size());
    for (size_t i = 0; i < perm.size(); ++i) o.positions[perm[i]] = m.positions[i];
    for (const Tet& t : m.tets) o.tets.push_back({perm[t[0]], perm[t[1]], perm[t[2]], perm[t[3]]});
    for (const Field& f : m.fields) {
      Field g{f.name, f.components, std::vector<float>(f.values.size())};
      for (size_t i = 0; i < perm.size(); ++i)
        for (int c = 0; c < f.components; ++c)
          g.values[size_t(perm[i]) * f.components + c] = f.values[i * f.components + c];
      o.fields.push_back(std::move(g));
    }
    // The tets keep their order, and so their per-tet data.
    o.regions = std::move(m.regions);
    o.cellFields = std::move(m.cellFields);
    m = std::move(o);
  }
  io::writeMesh(files[1], m);
  if (json) {
    Json j;
    j.beginObject()
        .value("input", files[0])
        .value("output", files[1])
        .value("lod", uint64_t(level))
        .value("lods", uint64_t(lods))
        .value("vertices", uint64_t(m.vertexCount()))
        .value("tets", uint64_t(m.tetCount()))
        .endObject();
    std::printf("%s\n", j.str().c_str());
  } else if (!quiet) {
    std::fprintf(stderr, "tetspray: wrote %s: LOD %u of %u, %zu vertices, %zu tets\n",
                 files[1].c_str(), level, lods, m.vertexCount(), m.tetCount());
  }
  return 0;
}

}  // namespace tetspray::cli
