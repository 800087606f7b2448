// tetspray: the command-line tool. One file per command (cmd_*.cpp); this file dispatches.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "encoder/cli/cli.h"

namespace {

const char* kUsage =
    "usage: tetspray <command> [options]\n"
    "\n"
    "commands:\n"
    "  info MESHFILE      vertices, tets, boundary, components, fields and validation findings\n"
    "  convert IN OUT     convert between mesh formats\n"
    "  encode IN OUT.spray  write a progressive stream (implant sprays)\n"
    "  decode IN.spray OUT  write one level of detail of a stream as a mesh\n"
    "  info IN.spray      the figures of a stream (--json)\n"
    "  quality IN STREAM.spray  rate-distortion: each level's bytes and boundary distance\n"
    "\n"
    "Readable: TetGen .node/.ele, medit .mesh, MFEM .mesh, Gmsh .msh (2.2, 4.1; ASCII and "
    "binary),\n"
    "VTK legacy .vtk (2.0-5.1; ASCII and BINARY), VTK XML .vtu (ascii, base64, appended; zlib).\n"
    "Writable: .vtu, TetGen .node/.ele.\n"
    "Run 'tetspray <command> --help' for a command's options.\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  std::string command = argv[1];
  tetspray::cli::Args args(argc, argv, 2);
  try {
    if (command == "info") return tetspray::cli::runInfo(args);
    if (command == "convert") return tetspray::cli::runConvert(args);
    if (command == "encode") return tetspray::cli::runEncode(args);
    if (command == "decode") return tetspray::cli::runDecode(args);
    if (command == "quality") return tetspray::cli::runQuality(args);
    std::fprintf(stderr, "tetspray: unknown command '%s'\n\n%s", command.c_str(), kUsage);
    return 2;
  } catch (const tetspray::cli::UsageError& e) {
    std::fprintf(stderr, "tetspray %s: %s (see 'tetspray %s --help')\n", command.c_str(),
                 e.message.c_str(), command.c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tetspray: error: %s\n", e.what());
    return 1;
  }
}
