// `tetspray info` for .spray streams: the figures of encoder/stream_info.h, as text or JSON.
#include <cstdio>

#include "encoder/cli/cli.h"
#include "encoder/encode.h"
#include "encoder/stream_info.h"

namespace tetspray::cli {

namespace {

// The per-tet data's keys (docs/FORMAT.md §11), after the others so that their order is kept.
void perTetJson(Json& j, const StreamFigures& f) {
  j.value("cell_bytes", f.cellBytes);
  j.beginObject("region_bits");
  for (size_t i = 0; i < f.regionSets.size(); ++i)
    j.value(f.regionSets[i].c_str(), f.regionBits[i]);
  j.endObject().beginObject("cell_field_bits");
  for (size_t i = 0; i < f.cellFields.size(); ++i)
    j.value(f.cellFields[i].c_str(), f.cellFieldBits[i]);
  j.endObject().beginArray("regions");
  for (const auto& n : f.regionSets) j.value(nullptr, n);
  j.endArray().beginArray("cell_fields");
  for (const auto& n : f.cellFields) j.value(nullptr, n);
  j.endArray();
}

void perTetText(const StreamFigures& f) {
  for (size_t i = 0; i < f.regionSets.size(); ++i)
    std::printf("region bits:                %s %.0f (%.3f per tet)\n", f.regionSets[i].c_str(),
                f.regionBits[i], f.tets ? f.regionBits[i] / f.tets : 0.0);
  for (size_t i = 0; i < f.cellFields.size(); ++i)
    std::printf("cell field bits:            %s %.0f (%.2f per tet)\n", f.cellFields[i].c_str(),
                f.cellFieldBits[i], f.tets ? f.cellFieldBits[i] / f.tets : 0.0);
  if (!f.regionSets.empty() || !f.cellFields.empty())
    std::printf("cell bytes:                 %llu\n", (unsigned long long)f.cellBytes);
}

}  // namespace

// `encoded`: the encoder's report, for `encode --json` (the LOD bytes in each walk order tried).
void printStreamFigures(const StreamFigures& f, const std::string& path, bool json,
                        const EncodeReport* encoded) {
  if (json) {
    Json j;
    j.beginObject()
        .value("file", path)
        .value("mode", f.mode)
        .value("vertices", uint64_t(f.vertices))
        .value("tets", uint64_t(f.tets))
        .value("lods", uint64_t(f.lods))
        .value("base_vertices", uint64_t(f.baseVertices))
        .value("base_tets", uint64_t(f.baseTets))
        .value("collapses", f.collapses)
        .value("start_bits_per_collapse", f.startBitsPerCollapse)
        .value("loop_bits_per_collapse", f.loopBitsPerCollapse)
        .value("split_bits_per_collapse", f.splitBitsPerCollapse)
        .value("refinement_bits", f.refinementBits)
        .value("refinement_bits_per_tet", f.refinementBitsPerTet)
        .value("base_bits", f.baseBits)
        .value("connectivity_bits_per_tet", f.connectivityBitsPerTet)
        .value("coordinate_bits", uint64_t(f.coordBits))
        .value("connectivity_bytes", f.connectivityBytes)
        .value("geometry_bytes", f.geometryBytes)
        .value("field_bytes", f.fieldBytes)
        .value("permutation_bytes", f.permutationBytes)
        .value("framing_bytes", f.framingBytes)
        .value("total_bytes", f.totalBytes)
        .value("permutation", f.permutation)
        .value("walk_order", f.walkOrder)
        .value("mark_bits", f.markBits)
        .value("open_bits", f.openBits)
        .value("start_bits", f.startBits)
        .value("step_bits", f.stepBits)
        .value("stop_bits", f.stopBits)
        .value("base_connectivity_bits", f.baseConnectivityBits)
        .value("base_geometry_bits", f.baseGeometryBits)
        .value("refinement_geometry_bits", f.refinementGeometryBits)
        .value("geometry_bits_per_vertex", f.geometryBitsPerVertex);
    if (encoded)
      j.value("geometry_first_lod_bytes", encoded->geometryFirstLodBytes)
          .value("walk_first_lod_bytes", encoded->walkFirstLodBytes);
    j.beginObject("field_bits");
    for (size_t i = 0; i < f.fields.size(); ++i) j.value(f.fields[i].c_str(), f.fieldBits[i]);
    j.endObject();
    j.beginArray("fields");
    for (const auto& n : f.fields) j.value(nullptr, n);
    j.endArray().beginArray("lod_vertices");
    for (uint32_t v : f.lodVertices) j.value(nullptr, uint64_t(v));
    j.endArray().beginArray("lod_tets");
    for (uint32_t v : f.lodTets) j.value(nullptr, uint64_t(v));
    j.endArray();
    perTetJson(j, f);
    j.endObject();
    std::printf("%s\n", j.str().c_str());
    return;
  }
  std::printf("file:                       %s (tetspray stream, %s mode)\n", path.c_str(),
              f.mode.c_str());
  std::printf("input:                      %u vertices, %u tets\n", f.vertices, f.tets);
  std::printf("LODs:                       %u refinement steps after the base mesh\n", f.lods);
  std::printf("base mesh:                  %u vertices, %u tets, %llu connectivity bits\n",
              f.baseVertices, f.baseTets, (unsigned long long)f.baseBits);
  std::printf("collapses:                  %llu\n", (unsigned long long)f.collapses);
  std::printf("bits per collapse:          start %.2f, loop %.2f, split-vertex %.2f\n",
              f.startBitsPerCollapse, f.loopBitsPerCollapse, f.splitBitsPerCollapse);
  std::printf("refinement bits:            %llu (%.3f per tet of T_lmax - T_0)\n",
              (unsigned long long)f.refinementBits, f.refinementBitsPerTet);
  std::printf("connectivity bits per tet:  %.3f (base included)\n", f.connectivityBitsPerTet);
  std::printf(
      "bytes:                      connectivity %llu, geometry %llu (%u bits/coordinate), fields "
      "%llu, "
      "permutation %llu, framing %llu, total %llu\n",
      (unsigned long long)f.connectivityBytes, (unsigned long long)f.geometryBytes, f.coordBits,
      (unsigned long long)f.fieldBytes, (unsigned long long)f.permutationBytes,
      (unsigned long long)f.framingBytes, (unsigned long long)f.totalBytes);
  std::printf("walk order:                 %s\n", f.walkOrder.c_str());
  std::printf(
      "bits by symbol:             marks %.0f, open %.0f, starts %.0f, steps %.0f, stops %.0f, "
      "base connectivity %.0f, base geometry %.0f, refinement geometry %.0f\n",
      f.markBits, f.openBits, f.startBits, f.stepBits, f.stopBits, f.baseConnectivityBits,
      f.baseGeometryBits, f.refinementGeometryBits);
  std::printf("geometry bits per vertex:   %.2f\n", f.geometryBitsPerVertex);
  for (size_t i = 0; i < f.fields.size(); ++i)
    std::printf("field bits:                 %s %.0f (%.2f per vertex)\n", f.fields[i].c_str(),
                f.fieldBits[i], f.vertices ? f.fieldBits[i] / f.vertices : 0.0);
  std::printf("fields:                     ");
  if (f.fields.empty()) std::printf("none");
  for (size_t i = 0; i < f.fields.size(); ++i)
    std::printf("%s%s", i ? ", " : "", f.fields[i].c_str());
  std::printf("\n");
  perTetText(f);
}

}  // namespace tetspray::cli
