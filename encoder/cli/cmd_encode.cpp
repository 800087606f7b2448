// tetspray encode IN OUT.spray [--mode paper|default] [--bits N] [--base-vertices N] [--keep-order]
#include <cstdio>
#include <stdexcept>

#include "encoder/cli/cli.h"
#include "encoder/encode.h"
#include "encoder/stream_info.h"

namespace tetspray::cli {

namespace {
const char* kEncodeHelp =
    "usage: tetspray encode IN OUT.spray [--mode paper|default] [--bits N] [--field-bits N]\n"
    "                       [--walk-order auto|geometry|walk] [--base-vertices N]\n"
    "                       [--keep-order] [--json] [--quiet]\n"
    "\n"
    "Simplifies IN (any readable mesh format) by batches of edge collapses and writes a "
    "progressive\n"
    "stream: a base mesh, then one batch of vertex splits per level of detail.\n"
    "\n"
    "  --mode paper       the paper's collapse constraints and fixed-length codes (compare with "
    "its\n"
    "                     Table 1); default: link condition, context-modelled arithmetic coding\n"
    "  --bits N           bits per coordinate, 8..24 (default 16); decoded positions are "
    "quantized\n"
    "  --field-bits N     bits per field component, 1..16 (default 16)\n"
    "  --walk-order O     default mode: send each new vertex's position before its skirt walk\n"
    "                     (geometry), after it (walk), or try both and keep the smaller (auto,\n"
    "                     the default); --json reports both sizes\n"
    "  --base-vertices N  stop simplifying at N vertices, or where no valid collapse remains\n"
    "                     (default: max(4, V/256) in default mode, max(32, V/16) in paper mode)\n"
    "  --keep-order       also store the vertex permutation, so decoding restores the input's\n"
    "                     vertex numbering (costs V * ceil(log2 V) bits)\n"
    "  --json             print the stream's figures (as 'tetspray info --json') on stdout\n"
    "  --quiet            no progress on stderr\n";

uint32_t parseCount(const std::string& opt, const std::string& v, uint32_t lo, uint32_t hi) {
  char* end = nullptr;
  unsigned long long x = std::strtoull(v.c_str(), &end, 10);
  if (v.empty() || *end || x < lo || x > hi)
    throw UsageError{"--" + opt + " expects a whole number in " + std::to_string(lo) + ".." +
                     std::to_string(hi) + ", got '" + v + "'"};
  return uint32_t(x);
}
}  // namespace

void printStreamFigures(const StreamFigures& f, const std::string& path, bool json,
                        const EncodeReport* encoded = nullptr);

int runEncode(Args& args) {
  if (args.flag("help")) {
    std::fputs(kEncodeHelp, stdout);
    return 0;
  }
  EncodeOptions opt;
  std::string v;
  if (args.option("mode", v)) {
    if (v != "paper" && v != "default")
      throw UsageError{"--mode is paper or default, not '" + v + "'"};
    opt.paper = v == "paper";
  }
  if (args.option("bits", v)) opt.coordBits = parseCount("bits", v, 8, 24);
  if (args.option("field-bits", v)) opt.fieldBits = parseCount("field-bits", v, 1, 16);
  if (args.option("walk-order", v)) {
    if (v != "auto" && v != "geometry" && v != "walk")
      throw UsageError{"--walk-order is auto, geometry or walk, not '" + v + "'"};
    opt.walkOrder = v == "auto"       ? WalkOrder::Auto
                    : v == "geometry" ? WalkOrder::GeometryFirst
                                      : WalkOrder::WalkFirst;
  }
  if (args.option("base-vertices", v))
    opt.baseVertices = parseCount("base-vertices", v, 4, 0x7FFFFFFF);
  opt.keepOrder = args.flag("keep-order");
  const bool json = args.flag("json");
  const bool quiet = args.flag("quiet");
  const std::vector<std::string> files = args.positionals(2, 2);

  io::ReadResult r = readInput(files[0], quiet);
  if (!quiet) {
    std::fprintf(stderr, "tetspray: encoding %zu vertices, %zu tets\n", r.mesh.vertexCount(),
                 r.mesh.tetCount());
    opt.progress = [](uint32_t lod, uint32_t vertices, uint64_t tets, double seconds) {
      std::fprintf(stderr, "tetspray: simplified to LOD -%u: %u vertices, %llu tets, %.2f s\n", lod,
                   vertices, (unsigned long long)tets, seconds);
    };
  }
  EncodeReport rep;
  std::string stream;
  try {
    stream = encodeMesh(r.mesh, opt, &rep);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(files[0] + ": " + e.what());
  }
  if (rep.degenerateAfterQuantization && !quiet)
    std::fprintf(stderr,
                 "tetspray: note: %llu tets are flat or inverted when rounded to %u bits per "
                 "coordinate; %llu of their vertices were moved to a neighbouring grid point to "
                 "keep every tet positive (more --bits avoids it)\n",
                 (unsigned long long)rep.degenerateAfterQuantization, opt.coordBits,
                 (unsigned long long)rep.verticesMovedByQuantization);
  // Simplification stops above the base asked for only where no collapse that keeps every level
  // valid and codable remains (encoder/simplify.h, SimplifyStop).
  if (opt.baseVertices && rep.baseVertices > opt.baseVertices && !quiet)
    std::fprintf(stderr,
                 "tetspray: note: base of %u vertices not reached: at %u vertices no collapse "
                 "remains that keeps every level valid (positive tets on the grid, manifold "
                 "links and boundary)\n",
                 opt.baseVertices, rep.baseVertices);
  io::writeFileAtomic(files[1], stream);
  if (!quiet)
    std::fprintf(stderr,
                 "tetspray: wrote %s: %zu bytes, %u LODs, base %u vertices / %u tets (%.2f s)\n",
                 files[1].c_str(), stream.size(), rep.lods, rep.baseVertices, rep.baseTets,
                 rep.simplifySeconds + rep.writeSeconds);
  if (json) printStreamFigures(analyzeStream(stream), files[1], true, &rep);
  return 0;
}

}  // namespace tetspray::cli
