// tetspray info MESHFILE [--json] [--quiet]
#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "decoder/mesh.h"
#include "encoder/cli/cli.h"
#include "encoder/encode.h"
#include "encoder/stream_info.h"

namespace tetspray::cli {

namespace {

const char* kInfoHelp =
    "usage: tetspray info MESHFILE|STREAM.spray [--json] [--quiet]\n"
    "\n"
    "For a .spray stream: input vertices and tets, LODs, base mesh, collapses, the paper's Table "
    "1\n"
    "figures (bits per collapse for start vertex, loop and split-vertex marking; refinement bits\n"
    "per tet of T_lmax - T_0), connectivity bits per tet with the base, bytes by kind\n"
    "(docs/FORMAT.md lists the JSON keys). For a mesh:\n"
    "Reads a tet mesh and prints its vertices, tets, boundary triangles, connected components\n"
    "(tets joined through shared vertices), per-vertex fields, per-tet data (cell fields, and\n"
    "region label sets with their number of distinct labels) and the validation findings.\n"
    "Readers fix negatively oriented tets and drop unreferenced vertices; both are counted.\n"
    "\n"
    "  --json    one JSON object: file, format, vertices, tets, boundary_triangles, components,\n"
    "            fields (names), field_components, cell_fields ({name, kind, components}),\n"
    "            regions ({name, kind, distinct_labels}), flipped_tets, dropped_vertices,\n"
    "            skipped_elements, notes, valid, problems (count per kind), findings\n"
    "  --quiet   no progress on stderr\n";

constexpr Problem kProblems[] = {Problem::IndexOutOfRange,    Problem::RepeatedVertex,
                                 Problem::ZeroVolume,         Problem::NegativeOrientation,
                                 Problem::DuplicateTet,       Problem::NonManifoldFace,
                                 Problem::UnreferencedVertex, Problem::NonFiniteCoordinate,
                                 Problem::FieldSizeMismatch,  Problem::CellDataSizeMismatch};

size_t distinctLabels(const CellLabels& r) {
  std::vector<int32_t> v = r.labels;
  std::sort(v.begin(), v.end());
  return static_cast<size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

void jsonCellData(Json& j, const TetMesh& m) {
  j.beginArray("cell_fields");
  for (const Field& f : m.cellFields)
    j.beginObject()
        .value("name", f.name)
        .value("kind", "cell field")
        .value("components", f.components)
        .endObject();
  j.endArray().beginArray("regions");
  for (const CellLabels& r : m.regions)
    j.beginObject()
        .value("name", r.name)
        .value("kind", "region labels")
        .value("distinct_labels", uint64_t(distinctLabels(r)))
        .endObject();
  j.endArray();
}

void printCellData(const TetMesh& m) {
  std::printf("cell fields:         ");
  if (m.cellFields.empty()) std::printf("none");
  for (size_t i = 0; i < m.cellFields.size(); ++i)
    std::printf("%s%s (%d)", i ? ", " : "", m.cellFields[i].name.c_str(),
                m.cellFields[i].components);
  std::printf("\nregion labels:       ");
  if (m.regions.empty()) std::printf("none");
  for (size_t i = 0; i < m.regions.size(); ++i) {
    const size_t n = distinctLabels(m.regions[i]);
    std::printf("%s%s (%zu distinct label%s)", i ? ", " : "", m.regions[i].name.c_str(), n,
                n == 1 ? "" : "s");
  }
  std::printf("\n");
}

}  // namespace

void printStreamFigures(const StreamFigures& f, const std::string& path, bool json,
                        const EncodeReport* encoded = nullptr);

int runInfo(Args& args) {
  if (args.flag("help")) {
    std::fputs(kInfoHelp, stdout);
    return 0;
  }
  const bool json = args.flag("json");
  const bool quiet = args.flag("quiet");
  const std::string path = args.positionals(1, 1)[0];
  if (path.size() > 6 && path.compare(path.size() - 6, 6, ".spray") == 0) {
    const std::string bytes = io::readFile(path);  // its errors name the file already
    StreamFigures f;
    try {
      f = analyzeStream(bytes);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ": " + e.what());
    }
    printStreamFigures(f, path, json);
    return 0;
  }

  io::ReadResult r = readInput(path, quiet);
  const TetMesh& m = r.mesh;
  const size_t boundary = boundaryTriangles(m).size();
  const size_t components = connectedComponents(m);
  const ValidationReport report = validate(m);

  if (json) {
    Json j;
    j.beginObject()
        .value("file", path)
        .value("format", r.stats.format)
        .value("vertices", uint64_t(m.vertexCount()))
        .value("tets", uint64_t(m.tetCount()))
        .value("boundary_triangles", uint64_t(boundary))
        .value("components", uint64_t(components));
    j.beginArray("fields");
    for (const Field& f : m.fields) j.value(nullptr, f.name);
    j.endArray().beginObject("field_components");
    for (const Field& f : m.fields) j.value(f.name.c_str(), f.components);
    j.endObject();
    jsonCellData(j, m);
    j.value("flipped_tets", r.stats.flippedTets)
        .value("dropped_vertices", r.stats.droppedVertices)
        .value("skipped_elements", r.stats.skippedElements);
    j.beginArray("notes");
    for (const std::string& n : r.stats.notes) j.value(nullptr, n);
    j.endArray().value("valid", report.ok()).beginObject("problems");
    for (Problem p : kProblems) j.value(problemName(p), report.count(p));
    j.endObject().beginArray("findings");
    for (const Finding& f : report.findings) j.value(nullptr, f.message);
    j.endArray().endObject();
    std::printf("%s\n", j.str().c_str());
    return 0;
  }

  std::printf("file:                %s\n", path.c_str());
  std::printf("format:              %s\n", r.stats.format.c_str());
  std::printf("vertices:            %zu\n", m.vertexCount());
  std::printf("tets:                %zu\n", m.tetCount());
  std::printf("boundary triangles:  %zu\n", boundary);
  std::printf("components:          %zu\n", components);
  std::printf("fields:              ");
  if (m.fields.empty()) std::printf("none");
  for (size_t i = 0; i < m.fields.size(); ++i)
    std::printf("%s%s (%d)", i ? ", " : "", m.fields[i].name.c_str(), m.fields[i].components);
  std::printf("\n");
  printCellData(m);
  std::printf(
      "reader:              %llu tets flipped, %llu unreferenced vertices dropped, "
      "%llu other elements skipped\n",
      (unsigned long long)r.stats.flippedTets, (unsigned long long)r.stats.droppedVertices,
      (unsigned long long)r.stats.skippedElements);
  for (const std::string& n : r.stats.notes) std::printf("note:                %s\n", n.c_str());
  if (report.ok()) {
    std::printf("validation:          ok\n");
  } else {
    std::printf("validation:          problems found\n");
    for (Problem p : kProblems)
      if (report.count(p))
        std::printf("  %-24s %llu\n", problemName(p), (unsigned long long)report.count(p));
    for (const Finding& f : report.findings) std::printf("  - %s\n", f.message.c_str());
  }
  return 0;
}

}  // namespace tetspray::cli
