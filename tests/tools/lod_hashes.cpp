// lod_hashes: the native reference for the WebAssembly decoder's tests and benchmark.
//
//   lod_hashes IN.spray [--max-lod K]
//     Decodes IN.spray with tetspray::Decoder, feeding it one chunk at a time so that every level
//     of detail is seen, and prints one JSON object: the final status and error message, and per
//     level the vertex, tet and boundary triangle counts and FNV-1a 64 hashes (16 hex digits) of
//     the bytes of the float32 positions, the tets, the boundary triangles and their tets (uint32,
//     tetspray_decoder_boundary_tets), each field's float32
//     values, each region set's int32 labels and each cell field's float32 values, in memory order
//     (little-endian). tests/js compares these with the WASM decoder's
//     arrays, hashed the same way in JS.
//   lod_hashes --time N IN.spray
//     Decodes the whole stream N times (one append of all bytes into a fresh decoder, then the
//     float32 positions and boundary triangles, which is what the JS wrapper reads) and prints the
//     best and median wall times in milliseconds as JSON (appendBestMs: the best of the append
//     alone). bench/wasm_bench.mjs compares them with the same work done by the WASM module.
//   lod_hashes --time-levels N IN.spray
//     Decodes the stream 2N times, alternating: in one append with the last level's boundary
//     triangles read, and chunk by chunk with every level's boundary triangles read; prints both
//     best wall times in milliseconds and their ratio as JSON (bench/wasm_bench.mjs).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "decoder/stream_bytes.h"

namespace {

uint64_t fnv1a64(const void* data, size_t bytes) {
  const auto* p = static_cast<const uint8_t*>(data);
  uint64_t h = 0xcbf29ce484222325ull;
  for (size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 0x100000001b3ull;
  }
  return h;
}

std::string hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

template <class T>
std::string hashOf(const std::vector<T>& v) {
  return hex64(fnv1a64(v.data(), v.size() * sizeof(T)));
}

std::string jsonString(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

size_t pieceEnd(const std::vector<uint8_t>& s, size_t offset) {
  return tetspray::pieceEnd(s.data(), s.size(), offset);
}

std::string levelJson(tetspray::Decoder& d) {
  const auto& tets = d.tets();
  const auto& tris = d.boundaryTriangles();
  std::string s = "{\"lod\":" + std::to_string(d.levelCount() - 1) +
                  ",\"vertexCount\":" + std::to_string(d.vertexCount()) +
                  ",\"tetCount\":" + std::to_string(d.tetCount()) +
                  ",\"boundaryTriangleCount\":" + std::to_string(tris.size()) +
                  ",\"positions\":\"" + hashOf(d.positionsF32()) + "\"" + ",\"tets\":\"" +
                  hex64(fnv1a64(tets.data(), tets.size() * sizeof(tets[0]))) + "\"" +
                  ",\"boundaryTriangles\":\"" +
                  hex64(fnv1a64(tris.data(), tris.size() * sizeof(tris[0]))) + "\"" +
                  ",\"boundaryTets\":\"" + hashOf(d.boundaryTets()) + "\",\"fields\":[";
  for (size_t i = 0; i < d.header().fields.size(); ++i)
    s += (i ? ",\"" : "\"") + hashOf(d.fieldValues(i)) + "\"";
  s += "],\"regions\":[";
  for (size_t i = 0; i < d.header().regionSets.size(); ++i)
    s += (i ? ",\"" : "\"") + hashOf(d.regionLabels(i)) + "\"";
  s += "],\"cellFields\":[";
  for (size_t i = 0; i < d.header().cellFields.size(); ++i)
    s += (i ? ",\"" : "\"") + hashOf(d.cellFieldValues(i)) + "\"";
  return s + "]}";
}

int hashes(const std::vector<uint8_t>& s, uint32_t maxLod) {
  tetspray::Decoder d(maxLod);
  std::vector<std::string> levels;
  size_t offset = 0;
  while (offset < s.size() && d.status() == tetspray::DecodeStatus::NeedMoreData) {
    const size_t end = pieceEnd(s, offset);
    const uint32_t before = d.levelCount();
    d.append(s.data() + offset, end - offset);
    offset = end;
    if (d.levelCount() > before) levels.push_back(levelJson(d));
  }
  const char* status = d.status() == tetspray::DecodeStatus::Complete ? "complete"
                       : d.status() == tetspray::DecodeStatus::Error  ? "error"
                                                                      : "incomplete";
  std::string out =
      std::string("{\"status\":\"") + status + "\",\"error\":" + jsonString(d.errorMessage()) +
      ",\"errorCode\":" + std::to_string(static_cast<int>(d.error())) +
      ",\"totalLods\":" + std::to_string(d.hasHeader() ? d.header().lods + 1 : 0) + ",\"fields\":[";
  if (d.hasHeader())
    for (size_t i = 0; i < d.header().fields.size(); ++i)
      out += std::string(i ? "," : "") + "{\"name\":" + jsonString(d.header().fields[i].name) +
             ",\"components\":" + std::to_string(d.header().fields[i].components) + "}";
  out += "],\"regionSets\":[";
  if (d.hasHeader())
    for (size_t i = 0; i < d.header().regionSets.size(); ++i)
      out += std::string(i ? "," : "") + jsonString(d.header().regionSets[i]);
  out += "],\"cellFields\":[";
  if (d.hasHeader())
    for (size_t i = 0; i < d.header().cellFields.size(); ++i)
      out += std::string(i ? "," : "") + "{\"name\":" + jsonString(d.header().cellFields[i].name) +
             ",\"components\":" + std::to_string(d.header().cellFields[i].components) + "}";
  out += "],\"levels\":[";
  for (size_t i = 0; i < levels.size(); ++i) out += (i ? "," : "") + levels[i];
  out += "]}\n";
  std::fputs(out.c_str(), stdout);
  return 0;
}

int timing(const std::vector<uint8_t>& s, int runs) {
  std::vector<double> ms, appendMs;
  uint32_t vertices = 0, tets = 0, lods = 0;
  size_t tris = 0;
  volatile float sink = 0;  // keeps the positions' computation observable
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    tetspray::Decoder d;
    d.append(s.data(), s.size());
    appendMs.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (d.status() != tetspray::DecodeStatus::Complete) {
      std::fprintf(stderr, "lod_hashes: the stream does not decode: %s\n",
                   d.errorMessage().c_str());
      return 1;
    }
    sink = sink + d.positionsF32()[0];
    tris = d.boundaryTriangles().size();
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    vertices = d.vertexCount();
    tets = d.tetCount();
    lods = d.levelCount();
  }
  std::sort(ms.begin(), ms.end());
  std::sort(appendMs.begin(), appendMs.end());
  std::printf(
      "{\"runs\":%d,\"bestMs\":%.3f,\"medianMs\":%.3f,\"appendBestMs\":%.3f,\"vertexCount\":%u,"
      "\"tetCount\":%u,\"boundaryTriangleCount\":%zu,\"lodCount\":%u,\"streamBytes\":%zu}\n",
      runs, ms.front(), ms[ms.size() / 2], appendMs.front(), vertices, tets, tris, lods, s.size());
  return 0;
}

// Every level with its boundary, as a viewer sees them (the stream appended chunk by chunk, the
// boundary triangles read at each level), against the last level alone with its boundary (one
// append, one read), alternating within each run.
int timingLevels(const std::vector<uint8_t>& s, int runs) {
  std::vector<double> lastMs, everyMs;
  size_t sink = 0;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    tetspray::Decoder last;
    last.append(s.data(), s.size());
    if (last.status() != tetspray::DecodeStatus::Complete) {
      std::fprintf(stderr, "lod_hashes: the stream does not decode: %s\n",
                   last.errorMessage().c_str());
      return 1;
    }
    sink += last.boundaryTriangles().size();
    const auto t1 = std::chrono::steady_clock::now();
    tetspray::Decoder every;
    for (size_t offset = 0; offset < s.size();) {
      const size_t end = pieceEnd(s, offset);
      const uint32_t before = every.levelCount();
      every.append(s.data() + offset, end - offset);
      offset = end;
      if (every.levelCount() > before) sink += every.boundaryTriangles().size();
    }
    const auto t2 = std::chrono::steady_clock::now();
    lastMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    everyMs.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
  }
  std::sort(lastMs.begin(), lastMs.end());
  std::sort(everyMs.begin(), everyMs.end());
  std::printf(
      "{\"runs\":%d,\"lastLevelBoundaryBestMs\":%.3f,\"everyLevelBoundaryBestMs\":%.3f,"
      "\"ratio\":%.3f,\"boundaryTrianglesRead\":%zu}\n",
      runs, lastMs.front(), everyMs.front(), everyMs.front() / lastMs.front(), sink);
  return 0;
}

int usage() {
  std::fputs(
      "usage: lod_hashes IN.spray [--max-lod K]\n       lod_hashes --time N IN.spray\n"
      "       lod_hashes --time-levels N IN.spray\n",
      stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string path;
  int runs = 0;
  bool levels = false;
  uint32_t maxLod = UINT32_MAX;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--time" || a == "--time-levels") && i + 1 < argc) {
      levels = a == "--time-levels";
      runs = std::atoi(argv[++i]);
      if (runs < 1) return usage();
    } else if (a == "--max-lod" && i + 1 < argc) {
      maxLod = static_cast<uint32_t>(std::strtoul(argv[++i], nullptr, 10));
    } else if (!a.empty() && a[0] != '-' && path.empty()) {
      path = a;
    } else {
      return usage();
    }
  }
  if (path.empty()) return usage();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "lod_hashes: cannot open %s\n", path.c_str());
    return 1;
  }
  const std::vector<uint8_t> s((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
  if (runs) return levels ? timingLevels(s, runs) : timing(s, runs);
  return hashes(s, maxLod);
}
