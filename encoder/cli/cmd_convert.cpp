// tetspray convert IN OUT [--quiet] [--json]
#include <cstdio>

#include "encoder/cli/cli.h"

namespace tetspray::cli {

namespace {
const char* kConvertHelp =
    "usage: tetspray convert IN OUT [--json] [--quiet]\n"
    "\n"
    "Reads IN in any readable format and writes OUT as .vtu (opens in ParaView) or TetGen\n"
    "(.node + .ele; name either, or the stem). The output appears only once complete.\n"
    "Readers fix negatively oriented tets and drop unreferenced vertices before writing.\n"
    ".vtu keeps per-tet data (cell fields, region labels); TetGen keeps the first region set.\n"
    "\n"
    "  --json    print {input, output, vertices, tets, fields, cell_fields, regions,\n"
    "            flipped_tets, dropped_vertices, skipped_elements} as JSON\n"
    "  --quiet   no progress on stderr\n";
}  // namespace

int runConvert(Args& args) {
  if (args.flag("help")) {
    std::fputs(kConvertHelp, stdout);
    return 0;
  }
  const bool json = args.flag("json");
  const bool quiet = args.flag("quiet");
  const std::vector<std::string> files = args.positionals(2, 2);

  io::ReadResult r = readInput(files[0], quiet);
  io::writeMesh(files[1], r.mesh);
  if (json) {
    Json j;
    j.beginObject()
        .value("input", files[0])
        .value("output", files[1])
        .value("vertices", uint64_t(r.mesh.vertexCount()))
        .value("tets", uint64_t(r.mesh.tetCount()));
    j.beginArray("fields");
    for (const Field& f : r.mesh.fields) j.value(nullptr, f.name);
    j.endArray().beginArray("cell_fields");
    for (const Field& f : r.mesh.cellFields) j.value(nullptr, f.name);
    j.endArray().beginArray("regions");
    for (const CellLabels& l : r.mesh.regions) j.value(nullptr, l.name);
    j.endArray()
        .value("flipped_tets", r.stats.flippedTets)
        .value("dropped_vertices", r.stats.droppedVertices)
        .value("skipped_elements", r.stats.skippedElements)
        .endObject();
    std::printf("%s\n", j.str().c_str());
  } else if (!quiet) {
    std::fprintf(stderr, "tetspray: wrote %s: %zu vertices, %zu tets, %zu fields\n",
                 files[1].c_str(), r.mesh.vertexCount(), r.mesh.tetCount(), r.mesh.fields.size());
  }
  return 0;
}

}  // namespace tetspray::cli
