// tetspray codec benchmark: the paper's "random" row of Table 1 beside ours, and the speed and
// memory figures of the default mode against their targets. It reports; it never fails on a
// missed target (only on a real error: tetgen missing, a stream that does not decode).
//
//   bench_codec [--json] [--quick] [--quiet] [--help]
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "decoder/decoder.h"
#include "encoder/encode.h"
#include "encoder/io/mesh_io.h"
#include "encoder/stream_info.h"

// ---- Heap accounting ----------------------------------------------------------------------------
// A counting global operator new/delete: the exact bytes requested and live, and their peak. The
// decoder's peak is the peak above the live bytes when decoding starts, so it is the decoder's own
// heap (its copy of the stream included) and nothing else. Every block carries a 16-byte header
// with its size and the pointer malloc returned, so sized, unsized and aligned deletes all agree.

namespace {

std::atomic<uint64_t> gLiveBytes{0}, gPeakBytes{0};

struct BlockHeader {
  size_t size;
  void* raw;
};
static_assert(sizeof(BlockHeader) == 16, "the header keeps the default 16-byte alignment");

void* countedAlloc(size_t size, size_t align) {
  if (align < alignof(std::max_align_t)) align = alignof(std::max_align_t);
  void* raw = std::malloc(size + sizeof(BlockHeader) + (align > 16 ? align : 0));
  if (!raw) return nullptr;
  uintptr_t user = reinterpret_cast<uintptr_t>(raw) + sizeof(BlockHeader);
  user = (user + align - 1) & ~uintptr_t(align - 1);
  BlockHeader* h = reinterpret_cast<BlockHeader*>(user) - 1;
  h->size = size;
  h->raw = raw;
  const uint64_t live = gLiveBytes.fetch_add(size, std::memory_order_relaxed) + size;
  uint64_t peak = gPeakBytes.load(std::memory_order_relaxed);
  while (live > peak && !gPeakBytes.compare_exchange_weak(peak, live, std::memory_order_relaxed)) {
  }
  return reinterpret_cast<void*>(user);
}

void countedFree(void* p) noexcept {
  if (!p) return;
  BlockHeader* h = static_cast<BlockHeader*>(p) - 1;
  gLiveBytes.fetch_sub(h->size, std::memory_order_relaxed);
  std::free(h->raw);
}

void* throwingAlloc(size_t size, size_t align) {
  void* p = countedAlloc(size, align);
  if (!p) throw std::bad_alloc();
  return p;
}

}  // namespace

void* operator new(size_t n) {
  return throwingAlloc(n, 0);
}
void* operator new[](size_t n) {
  return throwingAlloc(n, 0);
}
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  return countedAlloc(n, 0);
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  return countedAlloc(n, 0);
}
void* operator new(size_t n, std::align_val_t a) {
  return throwingAlloc(n, size_t(a));
}
void* operator new[](size_t n, std::align_val_t a) {
  return throwingAlloc(n, size_t(a));
}
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAlloc(n, size_t(a));
}
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return countedAlloc(n, size_t(a));
}
void operator delete(void* p) noexcept {
  countedFree(p);
}
void operator delete[](void* p) noexcept {
  countedFree(p);
}
void operator delete(void* p, size_t) noexcept {
  countedFree(p);
}
void operator delete[](void* p, size_t) noexcept {
  countedFree(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  countedFree(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  countedFree(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  countedFree(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  countedFree(p);
}
void operator delete(void* p, size_t, std::align_val_t) noexcept {
  countedFree(p);
}
void operator delete[](void* p, size_t, std::align_val_t) noexcept {
  countedFree(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  countedFree(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  countedFree(p);
}

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// ---- Settings -----------------------------------------------------------------------------------

// The paper's Table 1, row "random" (Delaunay tetrahedralization of a random point set).
struct PaperRow {
  uint32_t lods = 54, verticesMax = 10000, vertices0 = 928, tetsMax = 66487, tets0 = 9799;
  uint64_t collapses = 9072;
  double startBits = 4.19, loopBits = 15.69, splitBits = 16.2;
  uint64_t totalBits = 327386;
  double bitsPerTet = 5.775;
};
constexpr PaperRow kPaper{};
constexpr double kPaperTolerance = 0.15;

constexpr uint32_t kRandomPoints = 10000, kRandomSeed = 1;
// Delaunay of 76,000 uniform points gives about 510,000 tets: the cheapest tetgen run that is
// sure to reach the 500,000 tets the speed targets are stated for.
constexpr uint32_t kLargePoints = 76000, kLargeSeed = 2;
constexpr uint64_t kLargeMinTets = 500000;
constexpr int kDecodeRuns = 3;

constexpr double kEncodeTarget = 100000;   // input tets per second, at least
constexpr double kDecodeTarget = 2000000;  // final tets per second, at least
constexpr double kMemoryTarget = 120;      // decoder peak heap bytes per final tet, at most

struct Options {
  bool json = false, quick = false, quiet = false;
};
Options gOpt;

void note(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
void note(const char* fmt, ...) {
  if (gOpt.quiet) return;
  std::fputs("bench: ", stderr);
  va_list ap;
  va_start(ap, fmt);
  std::vfprintf(stderr, fmt, ap);
  va_end(ap);
  std::fputc('\n', stderr);
}

// ---- Meshes -------------------------------------------------------------------------------------

// A fresh folder for tetgen's files, removed at exit.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "tetspray-bench-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary folder");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string file(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// `count` uniform points in the unit cube as STEM.node, Delaunay-tetrahedralized by `tetgen -Q`
// into STEM.1.node/.ele, read back. The doubles come straight from the 64-bit engine's bits, so
// the points are the same with every standard library.
tetspray::TetMesh randomDelaunay(const TempDir& dir, const std::string& stem, uint32_t count,
                                 uint64_t seed) {
  note("writing %u random points (seed %llu) to %s.node", count, (unsigned long long)seed,
       stem.c_str());
  std::mt19937_64 rng(seed);
  auto unit = [&] { return double(rng() >> 11) * 0x1.0p-53; };
  std::string text = std::to_string(count) + " 3 0 0\n";
  char line[128];
  for (uint32_t i = 0; i < count; ++i) {
    const double x = unit(), y = unit(), z = unit();
    std::snprintf(line, sizeof line, "%u %.17g %.17g %.17g\n", i, x, y, z);
    text += line;
  }
  {
    FILE* f = std::fopen(dir.file(stem + ".node").c_str(), "wb");
    if (!f || std::fwrite(text.data(), 1, text.size(), f) != text.size() || std::fclose(f) != 0)
      throw std::runtime_error("cannot write " + dir.file(stem + ".node"));
  }
  note("tetgen -Q %s.node", stem.c_str());
  const auto t = Clock::now();
  const std::string cmd =
      "cd '" + dir.path() + "' && tetgen -Q " + stem + ".node > " + stem + ".tetgen.log 2>&1";
  const int rc = std::system(cmd.c_str());
  if (rc == -1 || !WIFEXITED(rc) || WEXITSTATUS(rc) != 0)
    throw std::runtime_error("tetgen failed on " + stem + ".node (is tetgen installed? " +
                             "scripts/setup installs it)");
  note("tetgen took %.2f s; reading %s.1.node/.ele", since(t), stem.c_str());
  return tetspray::io::readMesh(dir.file(stem + ".1.node")).mesh;
}

// The speed and memory meshes carry a scalar field, as the viewer's streams do, so that the
// viewer decode has fields to read.
tetspray::TetMesh withField(tetspray::TetMesh mesh) {
  tetspray::Field f{"temperature", 1, {}};
  f.values.reserve(mesh.vertexCount());
  for (const tetspray::Vec3& p : mesh.positions) f.values.push_back(float(p[0] + p[1] * p[2]));
  mesh.fields.push_back(std::move(f));
  return mesh;
}

// ---- Measurements -------------------------------------------------------------------------------

struct Encoded {
  std::string stream;
  double seconds = 0;
  tetspray::StreamFigures figures;
};

Encoded encode(const tetspray::TetMesh& mesh, bool paper, uint32_t baseVertices) {
  tetspray::EncodeOptions o;
  o.paper = paper;
  o.baseVertices = baseVertices;
  note("encoding %zu tets in %s mode", mesh.tetCount(), paper ? "paper" : "default");
  Encoded e;
  const auto t = Clock::now();
  e.stream = tetspray::encodeMesh(mesh, o);
  e.seconds = since(t);
  e.figures = tetspray::analyzeStream(e.stream);
  note("encoded in %.2f s: %zu bytes, %u LODs", e.seconds, e.stream.size(), e.figures.lods);
  return e;
}

struct Perf {
  std::string name;
  uint32_t points = 0;
  uint64_t inputTets = 0, finalTets = 0, streamBytes = 0;
  double encodeSeconds = 0, encodeRate = 0;
  std::vector<double> decodeSeconds;
  double decodeBest = 0, decodeRate = 0;
  uint64_t peakBytes = 0;
  double peakPerTet = 0;
  // The same, decoding as a viewer does: the stream appended level by level, and at each level
  // the float positions, the tets, the boundary triangles and every field read out.
  std::vector<double> viewerSeconds;
  double viewerBest = 0, viewerRate = 0;
  uint64_t viewerPeakBytes = 0;
  double viewerPeakPerTet = 0;
  // The targets are stated for 500,000 tets: a verdict only for a mesh at least that large.
  bool atTargetSize() const { return finalTets >= kLargeMinTets; }
};

// The ends of the header and of each chunk ([u32 payload length][u8 type][payload]) of a
// well-formed stream: where a viewer's appends stop to read a level (docs/FORMAT.md).
std::vector<size_t> chunkEnds(const std::string& s) {
  auto u32 = [&](size_t at) {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | uint8_t(s[at + i]);
    return v;
  };
  std::vector<size_t> ends;
  size_t at = u32(8);
  ends.push_back(at);
  while (at + 5 <= s.size()) {
    at += 5 + size_t(u32(at));
    ends.push_back(std::min(at, s.size()));
  }
  return ends;
}

// What a viewer reads of each level; returns a checksum so that nothing is optimized away.
uint64_t readLevel(tetspray::Decoder& d) {
  uint64_t sum = d.positionsF32().size() + d.tets().size() + d.boundaryTriangles().size();
  for (size_t f = 0; f < d.header().fields.size(); ++f) sum += d.fieldValues(f).size();
  return sum;
}

// Full decode of all LODs, the stream appended in one piece; best of kDecodeRuns. The peak heap
// of every run is recorded; they are the same run to run, the largest is kept.
void measureDecode(const std::string& stream, Perf& p) {
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(stream.data());
  for (int run = 0; run < kDecodeRuns; ++run) {
    const uint64_t baseline = gLiveBytes.load();
    gPeakBytes.store(baseline);
    const auto t = Clock::now();
    tetspray::Decoder d;
    const tetspray::DecodeStatus s = d.append(bytes, stream.size());
    const double seconds = since(t);
    const uint64_t peak = gPeakBytes.load() - baseline;
    if (s != tetspray::DecodeStatus::Complete)
      throw std::runtime_error(
          "the stream of " + p.name + " does not decode: " +
          (s == tetspray::DecodeStatus::Error ? d.errorMessage() : std::string("need more data")));
    if (d.tetCount() != p.inputTets || d.levelCount() != d.header().lods + 1)
      throw std::runtime_error("the decoded " + p.name + " does not end at the input mesh");
    p.finalTets = d.tetCount();
    p.decodeSeconds.push_back(seconds);
    p.peakBytes = std::max(p.peakBytes, peak);
    note("decode run %d: %.3f s, peak heap %llu bytes", run + 1, seconds, (unsigned long long)peak);
  }
  p.decodeBest = *std::min_element(p.decodeSeconds.begin(), p.decodeSeconds.end());
  p.decodeRate = p.decodeBest > 0 ? double(p.finalTets) / p.decodeBest : 0;
  p.peakPerTet = p.finalTets ? double(p.peakBytes) / double(p.finalTets) : 0;
}

// Full decode as a viewer does it (Perf::viewerSeconds); best of kDecodeRuns, largest peak kept.
void measureViewerDecode(const std::string& stream, Perf& p) {
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(stream.data());
  const std::vector<size_t> ends = chunkEnds(stream);
  uint64_t checksum = 0;
  for (int run = 0; run < kDecodeRuns; ++run) {
    const uint64_t baseline = gLiveBytes.load();
    gPeakBytes.store(baseline);
    const auto t = Clock::now();
    tetspray::Decoder d;
    size_t at = 0;
    tetspray::DecodeStatus s = tetspray::DecodeStatus::NeedMoreData;
    for (size_t end : ends) {
      const uint32_t before = d.levelCount();
      s = d.append(bytes + at, end - at);
      at = end;
      if (s == tetspray::DecodeStatus::Error) break;
      if (d.levelCount() != before) checksum += readLevel(d);
    }
    const double seconds = since(t);
    const uint64_t peak = gPeakBytes.load() - baseline;
    if (s != tetspray::DecodeStatus::Complete || d.tetCount() != p.finalTets)
      throw std::runtime_error("the stream of " + p.name + " does not decode level by level");
    p.viewerSeconds.push_back(seconds);
    p.viewerPeakBytes = std::max(p.viewerPeakBytes, peak);
    note("viewer decode run %d: %.3f s, peak heap %llu bytes", run + 1, seconds,
         (unsigned long long)peak);
  }
  if (checksum == 0) throw std::runtime_error("the viewer decode read nothing");
  p.viewerBest = *std::min_element(p.viewerSeconds.begin(), p.viewerSeconds.end());
  p.viewerRate = p.viewerBest > 0 ? double(p.finalTets) / p.viewerBest : 0;
  p.viewerPeakPerTet = p.finalTets ? double(p.viewerPeakBytes) / double(p.finalTets) : 0;
}

Perf measure(const std::string& name, uint32_t points, const tetspray::TetMesh& mesh,
             const Encoded* alreadyEncoded) {
  Perf p;
  p.name = name;
  p.points = points;
  p.inputTets = mesh.tetCount();
  Encoded fresh;
  if (!alreadyEncoded) fresh = encode(mesh, false, 0);
  const Encoded& e = alreadyEncoded ? *alreadyEncoded : fresh;
  p.streamBytes = e.stream.size();
  p.encodeSeconds = e.seconds;
  p.encodeRate = e.seconds > 0 ? double(p.inputTets) / e.seconds : 0;
  measureDecode(e.stream, p);
  measureViewerDecode(e.stream, p);
  return p;
}

bool encodePass(const Perf& p) {
  return p.encodeRate >= kEncodeTarget;
}
bool decodePass(const Perf& p) {
  return p.decodeRate >= kDecodeTarget;
}
bool memoryPass(const Perf& p) {
  return p.peakPerTet <= kMemoryTarget;
}
bool viewerDecodePass(const Perf& p) {
  return p.viewerRate >= kDecodeTarget;
}
bool viewerMemoryPass(const Perf& p) {
  return p.viewerPeakPerTet <= kMemoryTarget;
}
// "pass", "miss", or "not measured" for a mesh below the size the targets are stated for.
const char* verdictAtSize(const Perf& p, bool pass) {
  return !p.atTargetSize() ? "not measured" : pass ? "pass" : "miss";
}
double paperDeviation(const tetspray::StreamFigures& f) {
  return (f.refinementBitsPerTet - kPaper.bitsPerTet) / kPaper.bitsPerTet;
}
bool paperPass(const tetspray::StreamFigures& f) {
  return std::fabs(paperDeviation(f)) <= kPaperTolerance;
}

// ---- Text output --------------------------------------------------------------------------------

std::string grouped(uint64_t v) {
  std::string s = std::to_string(v), out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (i && (s.size() - i) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}
std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}
std::string arrow(uint64_t a, uint64_t b) {
  return grouped(a) + " -> " + grouped(b);
}
const char* verdict(bool pass) {
  return pass ? "PASS" : "MISS";
}
// A target's verdict in the table: PASS or MISS only at the size the target names.
std::string verdict(const Perf& p, bool pass) {
  return p.atTargetSize() ? verdict(pass) : "(n/a)";
}

void row(const char* label, const std::string& a, const std::string& b, const std::string& c) {
  std::printf("  %-36s %18s %18s %18s\n", label, a.c_str(), b.c_str(), c.c_str());
}

void printTable1(const tetspray::StreamFigures& p, const tetspray::StreamFigures& d) {
  std::printf("Table 1, \"random\": Delaunay of %s uniform random points (seed %u, tetgen -Q)\n\n",
              grouped(kRandomPoints).c_str(), kRandomSeed);
  row("", "paper Table 1", "paper mode", "default mode");
  row("LODs", grouped(kPaper.lods), grouped(p.lods), grouped(d.lods));
  row("vertices T_lmax -> T_0", arrow(kPaper.verticesMax, kPaper.vertices0),
      arrow(p.vertices, p.baseVertices), arrow(d.vertices, d.baseVertices));
  row("tets T_lmax -> T_0", arrow(kPaper.tetsMax, kPaper.tets0), arrow(p.tets, p.baseTets),
      arrow(d.tets, d.baseTets));
  row("collapses", grouped(kPaper.collapses), grouped(p.collapses), grouped(d.collapses));
  row("start bits per collapse", fixed(kPaper.startBits, 2), fixed(p.startBitsPerCollapse, 2),
      fixed(d.startBitsPerCollapse, 2));
  row("loop bits per collapse", fixed(kPaper.loopBits, 2), fixed(p.loopBitsPerCollapse, 2),
      fixed(d.loopBitsPerCollapse, 2));
  row("split-vertex bits per collapse", fixed(kPaper.splitBits, 2),
      fixed(p.splitBitsPerCollapse, 2), fixed(d.splitBitsPerCollapse, 2));
  row("refinement bits", grouped(kPaper.totalBits), grouped(p.refinementBits),
      grouped(d.refinementBits));
  row("bits per tet (of T_lmax - T_0)", fixed(kPaper.bitsPerTet, 3),
      fixed(p.refinementBitsPerTet, 3), fixed(d.refinementBitsPerTet, 3));
  row("base mesh bits", "-", grouped(p.baseBits), grouped(d.baseBits));
  row("connectivity bits per tet, with base", "-", fixed(p.connectivityBitsPerTet, 3),
      fixed(d.connectivityBitsPerTet, 3));
  row("coordinate bits", "-", grouped(p.coordBits), grouped(d.coordBits));
  row("connectivity bytes", "-", grouped(p.connectivityBytes), grouped(d.connectivityBytes));
  row("geometry bytes", "-", grouped(p.geometryBytes), grouped(d.geometryBytes));
  row("total bytes", "-", grouped(p.totalBytes), grouped(d.totalBytes));
  std::printf("\n");
  std::printf(
      "15%% check: paper-mode bits per tet %.3f vs the paper's %.3f (%+.1f%%, within "
      "+-%.0f%%): %s\n\n",
      p.refinementBitsPerTet, kPaper.bitsPerTet, 100 * paperDeviation(p), 100 * kPaperTolerance,
      verdict(paperPass(p)));
}

void printPerf(const std::vector<Perf>& perf) {
  std::printf(
      "Speed and memory, default mode (encode: 1 run; decode: all LODs, stream appended "
      "in one piece, best of %d)\n\n",
      kDecodeRuns);
  std::printf("  %-34s %14s", "", "target");
  for (const Perf& p : perf) std::printf(" %24s", p.name.c_str());
  std::printf("\n");
  auto line = [&](const char* label, const std::string& target, auto cell) {
    std::printf("  %-34s %14s", label, target.c_str());
    for (const Perf& p : perf) std::printf(" %24s", cell(p).c_str());
    std::printf("\n");
  };
  line("input tets", "", [](const Perf& p) { return grouped(p.inputTets); });
  line("stream bytes", "", [](const Perf& p) { return grouped(p.streamBytes); });
  line("encode seconds", "", [](const Perf& p) { return fixed(p.encodeSeconds, 3); });
  line("encode, input tets per second", ">= " + grouped(uint64_t(kEncodeTarget)),
       [](const Perf& p) {
         return grouped(uint64_t(p.encodeRate)) + " " + verdict(p, encodePass(p));
       });
  line("decode seconds (best)", "", [](const Perf& p) { return fixed(p.decodeBest, 4); });
  line("decode, final tets per second", ">= " + grouped(uint64_t(kDecodeTarget)),
       [](const Perf& p) {
         return grouped(uint64_t(p.decodeRate)) + " " + verdict(p, decodePass(p));
       });
  line("decoder peak heap bytes", "", [](const Perf& p) { return grouped(p.peakBytes); });
  line("decoder peak bytes per final tet", "<= " + fixed(kMemoryTarget, 0),
       [](const Perf& p) { return fixed(p.peakPerTet, 1) + " " + verdict(p, memoryPass(p)); });
  line("viewer decode seconds (best)", "", [](const Perf& p) { return fixed(p.viewerBest, 4); });
  line("viewer decode, final tets/s", ">= " + grouped(uint64_t(kDecodeTarget)), [](const Perf& p) {
    return grouped(uint64_t(p.viewerRate)) + " " + verdict(p, viewerDecodePass(p));
  });
  line("viewer peak bytes per final tet", "<= " + fixed(kMemoryTarget, 0), [](const Perf& p) {
    return fixed(p.viewerPeakPerTet, 1) + " " + verdict(p, viewerMemoryPass(p));
  });
  std::printf(
      "\n  (the decoder's peak heap counts every byte it allocates, its copy of the stream "
      "included;\n  \"viewer\": the stream appended level by level, each level's float positions, "
      "tets,\n  boundary triangles and fields read out, as the viewer does)\n");
  bool measured = false;
  for (const Perf& p : perf) measured = measured || p.atTargetSize();
  for (const Perf& p : perf)
    if (!p.atTargetSize())
      std::printf("  %s: %s tets, below the %s the targets are stated for: no verdict\n",
                  p.name.c_str(), grouped(p.finalTets).c_str(), grouped(kLargeMinTets).c_str());
  if (!measured)
    std::printf("  the targets were NOT measured: no mesh of %s tets was decoded%s\n",
                grouped(kLargeMinTets).c_str(), gOpt.quick ? " (--quick)" : "");
}

// ---- JSON output --------------------------------------------------------------------------------

class Json {
 public:
  Json& open(const char* key, char bracket) {
    sep(key);
    out_ += bracket;
    first_ = true;
    return *this;
  }
  Json& close(char bracket) {
    out_ += bracket;
    first_ = false;
    return *this;
  }
  Json& num(const char* key, double v) {
    sep(key);
    char b[64];
    if (std::isfinite(v))
      std::snprintf(b, sizeof b, "%.10g", v);
    else
      std::snprintf(b, sizeof b, "null");
    out_ += b;
    return *this;
  }
  Json& num(const char* key, uint64_t v) {
    sep(key);
    out_ += std::to_string(v);
    return *this;
  }
  Json& boolean(const char* key, bool v) {
    sep(key);
    out_ += v ? "true" : "false";
    return *this;
  }
  Json& str(const char* key, const std::string& v) {
    sep(key);
    out_ += '"';
    for (char c : v) {
      if (c == '"' || c == '\\') out_ += '\\';
      out_ += c;
    }
    out_ += '"';
    return *this;
  }
  const std::string& text() const { return out_; }

 private:
  void sep(const char* key) {
    if (!first_) out_ += ", ";
    first_ = false;
    if (key) out_ += std::string("\"") + key + "\": ";
  }
  std::string out_;
  bool first_ = true;
};

void figuresJson(Json& j, const char* key, const tetspray::StreamFigures& f, double seconds) {
  j.open(key, '{')
      .num("lods", uint64_t(f.lods))
      .num("vertices", uint64_t(f.vertices))
      .num("tets", uint64_t(f.tets))
      .num("base_vertices", uint64_t(f.baseVertices))
      .num("base_tets", uint64_t(f.baseTets))
      .num("collapses", f.collapses)
      .num("start_bits_per_collapse", f.startBitsPerCollapse)
      .num("loop_bits_per_collapse", f.loopBitsPerCollapse)
      .num("split_bits_per_collapse", f.splitBitsPerCollapse)
      .num("refinement_bits", f.refinementBits)
      .num("refinement_bits_per_tet", f.refinementBitsPerTet)
      .num("base_bits", f.baseBits)
      .num("connectivity_bits_per_tet", f.connectivityBitsPerTet)
      .num("coordinate_bits", uint64_t(f.coordBits))
      .num("connectivity_bytes", f.connectivityBytes)
      .num("geometry_bytes", f.geometryBytes)
      .num("total_bytes", f.totalBytes)
      .num("encode_seconds", seconds)
      .close('}');
}

void printJson(const Encoded& paper, const Encoded& def, const std::vector<Perf>& perf) {
  Json j;
  j.open(nullptr, '{').boolean("quick", gOpt.quick);
  j.open("random", '{')
      .num("points", uint64_t(kRandomPoints))
      .num("seed", uint64_t(kRandomSeed))
      .str("tetgen_flags", "-Q")
      .num("paper_mode_base_vertices", uint64_t(kPaper.vertices0));
  j.open("paper_table1", '{')
      .num("lods", uint64_t(kPaper.lods))
      .num("vertices", uint64_t(kPaper.verticesMax))
      .num("base_vertices", uint64_t(kPaper.vertices0))
      .num("tets", uint64_t(kPaper.tetsMax))
      .num("base_tets", uint64_t(kPaper.tets0))
      .num("collapses", kPaper.collapses)
      .num("start_bits_per_collapse", kPaper.startBits)
      .num("loop_bits_per_collapse", kPaper.loopBits)
      .num("split_bits_per_collapse", kPaper.splitBits)
      .num("refinement_bits", kPaper.totalBits)
      .num("refinement_bits_per_tet", kPaper.bitsPerTet)
      .close('}');
  figuresJson(j, "paper", paper.figures, paper.seconds);
  figuresJson(j, "default", def.figures, def.seconds);
  j.close('}');
  j.open("paper_check", '{')
      .num("bits_per_tet", paper.figures.refinementBitsPerTet)
      .num("paper_bits_per_tet", kPaper.bitsPerTet)
      .num("relative_difference", paperDeviation(paper.figures))
      .num("tolerance", kPaperTolerance)
      .boolean("pass", paperPass(paper.figures))
      .close('}');
  j.open("performance", '[');
  for (const Perf& p : perf) {
    j.open(nullptr, '{')
        .str("mesh", p.name)
        .num("points", uint64_t(p.points))
        .str("mode", "default")
        .num("input_tets", p.inputTets)
        .num("final_tets", p.finalTets)
        .num("stream_bytes", p.streamBytes)
        .num("encode_seconds", p.encodeSeconds)
        .num("encode_tets_per_second", p.encodeRate)
        .boolean("at_target_size", p.atTargetSize())
        .num("target_size_tets", kLargeMinTets)
        .num("encode_target", kEncodeTarget)
        .str("encode_verdict", verdictAtSize(p, encodePass(p)));
    j.open("decode_seconds", '[');
    for (double s : p.decodeSeconds) j.num(nullptr, s);
    j.close(']')
        .num("decode_best_seconds", p.decodeBest)
        .num("decode_tets_per_second", p.decodeRate)
        .num("decode_target", kDecodeTarget)
        .str("decode_verdict", verdictAtSize(p, decodePass(p)))
        .num("decoder_peak_bytes", p.peakBytes)
        .num("decoder_peak_bytes_per_tet", p.peakPerTet)
        .num("memory_target", kMemoryTarget)
        .str("memory_verdict", verdictAtSize(p, memoryPass(p)));
    j.open("viewer_decode_seconds", '[');
    for (double s : p.viewerSeconds) j.num(nullptr, s);
    j.close(']')
        .num("viewer_decode_best_seconds", p.viewerBest)
        .num("viewer_decode_tets_per_second", p.viewerRate)
        .str("viewer_decode_verdict", verdictAtSize(p, viewerDecodePass(p)))
        .num("viewer_peak_bytes", p.viewerPeakBytes)
        .num("viewer_peak_bytes_per_tet", p.viewerPeakPerTet)
        .str("viewer_memory_verdict", verdictAtSize(p, viewerMemoryPass(p)))
        .close('}');
  }
  j.close(']').close('}');
  std::printf("%s\n", j.text().c_str());
}

const char* kHelp =
    "usage: bench_codec [--json] [--quick] [--quiet] [--help]\n"
    "\n"
    "The paper's Table 1 row \"random\" (Delaunay of 10,000 uniform random points by tetgen -Q)\n"
    "beside tetspray's paper mode (928 base vertices) and default mode, the 15% check of the\n"
    "paper-mode bits per tet against the paper's 5.775, and in default mode the encode speed\n"
    "(input tets/s, target >= 100,000), full decode speed (final tets/s, best of 3, target\n"
    ">= 2,000,000) and decoder peak heap (bytes per final tet, target <= 120) on that mesh and on\n"
    "a Delaunay of 76,000 random points (about 510,000 tets); the same decode figures level by\n"
    "level with what a viewer reads of each level (float positions, tets, boundary, fields;\n"
    "both meshes carry a scalar field there).\n"
    "Verdicts (PASS/MISS) only for a mesh of at least 500,000 tets, the size the targets name;\n"
    "smaller meshes report their figures with no verdict. Misses are reported, not fatal.\n"
    "Needs tetgen on PATH.\n"
    "\n"
    "  --json    one JSON object with all figures on stdout instead of the table\n"
    "  --quick   skip the 500,000-tet mesh (so no target gets a verdict)\n"
    "  --quiet   no progress lines on stderr\n"
    "  --help    this text\n";

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") {
      gOpt.json = true;
    } else if (a == "--quick") {
      gOpt.quick = true;
    } else if (a == "--quiet") {
      gOpt.quiet = true;
    } else if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "bench_codec: unknown argument '%s'\n\n%s", a.c_str(), kHelp);
      return 2;
    }
  }
  try {
    TempDir dir;
    std::vector<Perf> perf;
    Encoded paper, def;
    {
      const tetspray::TetMesh mesh = randomDelaunay(dir, "random", kRandomPoints, kRandomSeed);
      paper = encode(mesh, true, kPaper.vertices0);
      def = encode(mesh, false, 0);
      perf.push_back(measure("random 10k points", kRandomPoints, withField(mesh), nullptr));
    }
    if (!gOpt.quick) {
      const tetspray::TetMesh mesh = randomDelaunay(dir, "large", kLargePoints, kLargeSeed);
      // Not a note (--quiet hides those): the table and the JSON say it through atTargetSize().
      if (mesh.tetCount() < kLargeMinTets)
        std::fprintf(stderr, "bench: warning: the large mesh has only %zu tets\n", mesh.tetCount());
      perf.push_back(measure("random 76k points", kLargePoints, withField(mesh), nullptr));
    }
    if (gOpt.json) {
      printJson(paper, def, perf);
    } else {
      std::printf("tetspray codec benchmark\n\n");
      printTable1(paper.figures, def.figures);
      printPerf(perf);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_codec: %s\n", e.what());
    return 1;
  }
  return 0;
}
