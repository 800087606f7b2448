// tetspray codec benchmark: the paper's "random" row of Table 1 beside ours, the speed and
// memory figures of the default mode against their targets, and issue 8's compression figures
// (every shared mesh and the random meshes, beside VTU+zlib, xz, zstd and version 1) with its
// targets. It reports; it never fails on a missed target (only on a real error: tetgen, xz or
// zstd missing, a stream that does not decode).
//
//   bench_codec [--json] [--quick] [--quiet] [--v1 DIR] [--data DIR] [--help]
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
#include "decoder/stream_bytes.h"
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
// Simplifier v2, item 5: decoding every level with its boundary, at most this many times the
// last level alone with its boundary.
constexpr double kLevelsRatioTarget = 1.5;

// ---- Issue 8 (stream version 2): compression against v1 and other formats, and its targets ----

// The version-1 figures of the v1 -> v2 ratios when no v1 build is given (--v1 DIR; bench/run
// builds one with bench/build-v1 and then measures v1 in the same run instead).
// v1, measured 2026-12-15 with commit 0809ad5 (the last version-1 build): `tetspray encode IN
// OUT.spray --json`, default mode, 16-bit coordinates, fields as read: total bytes and
// connectivity bits per tet (base included).
struct V1Figures {
  const char* file;
  uint64_t totalBytes;
  double connectivityBitsPerTet;
};
constexpr V1Figures kV1Recorded[] = {
    {"sfepy_elbow.mesh", 17547, 6.31},
    {"ipc_monkey8K.msh", 123395, 8.79},
    {"vtkdata_CylinderLinear.vtk", 10289, 16.86},
    {"vtkdata_kiefer_dataset.vtu", 145534, 8.39},
    {"sfepy_octahedron.ele", 3622, 6.62},
};
// v1, measured 2026-12-15 with commit 0809ad5: decoding speed in final tets per second of the
// random 10k-point mesh and of the random 76k-point one (about 510,000 tets), each with its field.
constexpr double kV1DecodeRate10k = 2.5e6, kV1DecodeRateLarge = 2.2e6;
constexpr const char* kV1RecordedLabel = "v1, measured 2026-12-15 with commit 0809ad5";
constexpr const char* kV1Commit = "0809ad5";

// The targets of issue 8 (and its aims, printed beside them).
constexpr double kConnMedianTarget = 3.0, kConnMaxTarget = 6.0, kConnAim = 2.0;
constexpr double kRandomRefineTarget = 2.0, kRandomRefineAim = 1.2;
constexpr double kGeom16MedianTarget = 33, kGeom16MaxTarget = 37, kGeom16Aim = 31;
constexpr double kGeom12MedianTarget = 21;
constexpr double kSmoothFieldTarget = 10;
constexpr double kStreamMedianTarget = 45, kStreamMaxTarget = 52, kStreamAim = 40;
constexpr double kVtuRatioTarget = 6, kVtuRatioAim = 8;
constexpr double kDecodeVsV1Target = 0.7;
constexpr double kV2MemoryTarget = 90;
// Geometry, whole-stream and VTU targets are over the shared meshes of at least this many vertices.
constexpr uint32_t kMinTargetVertices = 1000;
// The smooth 16-bit scalar fields of the shared meshes (the field target): CylinderLinear's.
const char* const kSmoothFields[] = {"vel_norm"};
// bench/decode_time: runs per call, and alternating v2/v1 rounds of calls (best of all kept).
constexpr int kDecodeTimeRuns = 3, kDecodeTimeRunsLarge = 2, kDecodeTimeRounds = 3;

struct Options {
  bool json = false, quick = false, quiet = false;
  std::string v1Dir;    // a v1 build (tetspray, decode_time): v1 measured in the same run
  std::string dataDir;  // the shared meshes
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
  tetspray::EncodeReport report;  // the encoder's (the LOD bytes in each walk order)
};

Encoded encodeWith(const tetspray::TetMesh& mesh, const tetspray::EncodeOptions& o) {
  note("encoding %zu tets in %s mode, %u-bit coordinates, %zu field(s)", mesh.tetCount(),
       o.paper ? "paper" : "default", o.coordBits, mesh.fields.size());
  Encoded e;
  const auto t = Clock::now();
  e.stream = tetspray::encodeMesh(mesh, o, &e.report);
  e.seconds = since(t);
  e.figures = tetspray::analyzeStream(e.stream);
  note("encoded in %.2f s: %zu bytes, %u LODs", e.seconds, e.stream.size(), e.figures.lods);
  return e;
}

Encoded encode(const tetspray::TetMesh& mesh, bool paper, uint32_t baseVertices) {
  tetspray::EncodeOptions o;
  o.paper = paper;
  o.baseVertices = baseVertices;
  return encodeWith(mesh, o);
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
  // Cheap levels (Simplifier v2, item 5), timed in the same runs, best of kDecodeRuns each: every
  // level with its boundary triangles (appended level by level) against the last level alone
  // with its boundary (appended in one piece); and the same with all a viewer reads (readLevel).
  double boundaryEveryBest = 0, boundaryLastBest = 0, readEveryBest = 0, readLastBest = 0;
  double boundaryRatio() const {
    return boundaryLastBest > 0 ? boundaryEveryBest / boundaryLastBest : 0;
  }
  double readRatio() const { return readLastBest > 0 ? readEveryBest / readLastBest : 0; }
  // The targets are stated for 500,000 tets: a verdict only for a mesh at least that large.
  bool atTargetSize() const { return finalTets >= kLargeMinTets; }
  // The v2 stream (for bench/decode_time) and its field's bits per vertex.
  std::string stream;
  double fieldBitsPerVertex = 0;
  // v1 -> v2 decoding speed (issue 8), both timed by bench/decode_time, best of decodeTimeRuns:
  // "refinement": the LOD chunks alone, appended in one piece once the base level is decoded.
  int decodeTimeRuns = 0;
  double v2FullSeconds = 0, v2RefineSeconds = 0, v2RefineRate = 0;
  bool v1Measured = false;
  uint64_t v1StreamBytes = 0;
  double v1FullSeconds = 0, v1RefineSeconds = 0, v1RefineRate = 0;
  double v1RecordedRate = 0;  // the recorded v1 figure of this mesh's size
  // v2 refinement speed over v1's (measured, else the recorded figure).
  double v1Rate() const { return v1Measured ? v1RefineRate : v1RecordedRate; }
  double speedVsV1() const { return v1Rate() > 0 ? v2RefineRate / v1Rate() : 0; }
};

// The ends of the header and of each chunk of a well-formed stream (tetspray::pieceEnd): where a
// viewer's appends stop to read a level. The decodes that use them check that each append brought
// exactly one level, so that a stream split elsewhere cannot pass for one read level by level.
std::vector<size_t> chunkEnds(const std::string& s) {
  const uint8_t* b = reinterpret_cast<const uint8_t*>(s.data());
  std::vector<size_t> ends;
  for (size_t at = 0; at < s.size();) ends.push_back(at = tetspray::pieceEnd(b, s.size(), at));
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
    d.countSymbolCosts(false);  // as the C API decodes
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
    d.countSymbolCosts(false);  // as the C API decodes
    size_t at = 0;
    uint32_t read = 0;
    tetspray::DecodeStatus s = tetspray::DecodeStatus::NeedMoreData;
    for (size_t end : ends) {
      const uint32_t before = d.levelCount();
      s = d.append(bytes + at, end - at);
      at = end;
      if (s == tetspray::DecodeStatus::Error) break;
      if (d.levelCount() != before) checksum += readLevel(d), ++read;
    }
    const double seconds = since(t);
    const uint64_t peak = gPeakBytes.load() - baseline;
    if (s != tetspray::DecodeStatus::Complete || d.tetCount() != p.finalTets ||
        read != d.levelCount())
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

// Cheap levels (Perf::boundaryRatio): the four decodes alternate within each run, so that load
// from other processes weighs on all of them alike.
void measureLevelCosts(const std::string& stream, Perf& p) {
  const uint8_t* bytes = reinterpret_cast<const uint8_t*>(stream.data());
  const std::vector<size_t> ends = chunkEnds(stream);
  uint64_t checksum = 0;
  auto every = [&](auto read) {
    const auto t = Clock::now();
    tetspray::Decoder d;
    d.countSymbolCosts(false);  // as the C API decodes
    size_t at = 0;
    uint32_t levels = 0;
    for (size_t end : ends) {
      const uint32_t before = d.levelCount();
      if (d.append(bytes + at, end - at) == tetspray::DecodeStatus::Error)
        throw std::runtime_error("the stream of " + p.name + " does not decode level by level");
      at = end;
      if (d.levelCount() != before) checksum += read(d), ++levels;
    }
    const double seconds = since(t);
    // Each append must have brought exactly one level: else the pieces were not the chunks.
    if (levels != d.levelCount() || levels != d.header().lods + 1u)
      throw std::runtime_error("the stream of " + p.name + " was not read level by level");
    return seconds;
  };
  auto last = [&](auto read) {
    const auto t = Clock::now();
    tetspray::Decoder d;
    d.countSymbolCosts(false);  // as the C API decodes
    if (d.append(bytes, stream.size()) != tetspray::DecodeStatus::Complete)
      throw std::runtime_error("the stream of " + p.name + " does not decode");
    checksum += read(d);
    return since(t);
  };
  auto boundary = [](tetspray::Decoder& d) { return uint64_t(d.boundaryTriangles().size()); };
  std::vector<double> be, bl, re, rl;
  for (int run = 0; run < kDecodeRuns; ++run) {
    bl.push_back(last(boundary));
    be.push_back(every(boundary));
    rl.push_back(last(readLevel));
    re.push_back(every(readLevel));
    note("levels run %d: boundary every level %.3f s, last alone %.3f s; all read %.3f s, %.3f s",
         run + 1, be.back(), bl.back(), re.back(), rl.back());
  }
  if (checksum == 0) throw std::runtime_error("the level decodes read nothing");
  auto best = [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); };
  p.boundaryEveryBest = best(be);
  p.boundaryLastBest = best(bl);
  p.readEveryBest = best(re);
  p.readLastBest = best(rl);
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
  p.stream = e.stream;
  for (double bits : e.figures.fieldBits)
    p.fieldBitsPerVertex += e.figures.vertices ? bits / e.figures.vertices : 0;
  p.encodeSeconds = e.seconds;
  p.encodeRate = e.seconds > 0 ? double(p.inputTets) / e.seconds : 0;
  measureDecode(e.stream, p);
  measureViewerDecode(e.stream, p);
  measureLevelCosts(e.stream, p);
  return p;
}

// ---- External programs --------------------------------------------------------------------------

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `cmd` through the shell and returns its standard output; throws, naming `what`, when it
// cannot be started or does not exit with 0.
std::string runCapture(const std::string& cmd, const std::string& what) {
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) throw std::runtime_error("cannot run " + what);
  std::string out;
  char buf[1 << 16];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const int rc = pclose(f);
  if (rc == -1 || !WIFEXITED(rc) || WEXITSTATUS(rc) != 0)
    throw std::runtime_error(what + " failed (" + cmd + ")");
  return out;
}

// The number after "key": in a flat JSON text (the outputs of tetspray --json and decode_time).
double jsonNumber(const std::string& text, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const size_t at = text.find(k);
  if (at == std::string::npos) throw std::runtime_error("no \"" + key + "\" in " + text);
  return std::strtod(text.c_str() + at + k.size(), nullptr);
}

void writeFile(const std::string& path, const std::string& data) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || std::fwrite(data.data(), 1, data.size(), f) != data.size() || std::fclose(f) != 0)
    throw std::runtime_error("cannot write " + path);
}

std::string v1Tool(const char* name) {
  return gOpt.v1Dir + "/" + name;
}

// v1's `tetspray encode IN OUT --json` (default mode, 16-bit): its JSON figures.
std::string v1Encode(const std::string& in, const std::string& out) {
  note("v1 (%s): tetspray encode %s", kV1Commit, in.c_str());
  return runCapture(shellQuote(v1Tool("tetspray")) + " encode " + shellQuote(in) + " " +
                        shellQuote(out) + " --json --quiet",
                    "the v1 encoder");
}

// ---- Compression against v1 and other formats (issue 8) ----------------------------------------

// A plain 16-bit binary mesh, little-endian: u32 V, u32 T, V x 3 u16 coordinates (each axis
// quantized over the bounding box to 65535 steps), T x 4 u32 vertex indices.
std::string plainBinary16(const tetspray::TetMesh& mesh) {
  std::string out;
  out.reserve(8 + mesh.vertexCount() * 6 + mesh.tetCount() * 16);
  auto put = [&](uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out += char((v >> (8 * i)) & 0xff);
  };
  put(mesh.vertexCount(), 4);
  put(mesh.tetCount(), 4);
  tetspray::Vec3 lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = mesh.positions.empty() ? 0 : mesh.positions[0][a];
    hi[a] = lo[a];
  }
  for (const tetspray::Vec3& p : mesh.positions)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], p[a]), hi[a] = std::max(hi[a], p[a]);
  for (const tetspray::Vec3& p : mesh.positions)
    for (int a = 0; a < 3; ++a) {
      const double extent = hi[a] - lo[a];
      const double q = extent > 0 ? std::round((p[a] - lo[a]) / extent * 65535.0) : 0.0;
      put(uint64_t(std::clamp(q, 0.0, 65535.0)), 2);
    }
  for (const tetspray::Tet& t : mesh.tets)
    for (uint32_t v : t) put(v, 4);
  return out;
}

// One mesh's compression figures: v2 in default mode with the fields as read (16-bit), without
// fields at 16 and 12 bits, the other formats' sizes of the mesh without fields, and v1's.
struct CompressionRow {
  std::string name;   // the file name, or the random mesh's name
  std::string label;  // the column's heading
  bool shared = false;
  uint32_t vertices = 0;
  uint64_t tets = 0;
  std::vector<std::string> fields;
  Encoded asRead, plain16, plain12;  // streams dropped once measured (no per-tet data)
  Encoded cells;                     // with the per-tet data too (when the mesh has any)
  bool hasCells = false;
  std::string plain12Error;  // why the encoder refused 12 bits (then no plain12)
  uint64_t vtuBytes = 0, binaryBytes = 0, xzBytes = 0, zstdBytes = 0;
  // The per-axis grid's extra resolution on a flat mesh: sum over the axes of log2(longest
  // extent / the axis's extent), the bits a vertex's coordinates hold beyond those of a grid with
  // the longest axis's step on every axis. An estimate of what the grid adds to the geometry
  // (a new vertex's coordinate costs about log2 of its edge length in grid steps), not a bound:
  // measured on 22 December 2026 by encoding on such a grid, the elbow saved 3.5 of its 3.1, the
  // Cylinder 2.2 of 4.6, the 48-tet beam none of 6 (its few coordinates across are predicted
  // exactly on either grid).
  double gridAnisotropyBits = 0;
  std::string v1Source;  // "measured", "recorded", or empty: no v1 figures
  uint64_t v1TotalBytes = 0;
  double v1ConnBitsPerTet = 0;

  bool atTargetVertices() const { return vertices >= kMinTargetVertices; }
  double streamBitsPerVertex() const {
    return vertices ? 8.0 * double(plain16.figures.totalBytes) / vertices : 0;
  }
  double sprayOver(uint64_t other) const {
    return other ? double(plain16.figures.totalBytes) / double(other) : 0;
  }
  // fieldBits / vertices of the field called `name`; negative when the mesh has none.
  double fieldBitsPerVertex(const std::string& name) const {
    const tetspray::StreamFigures& f = asRead.figures;
    for (size_t i = 0; i < f.fields.size() && i < f.fieldBits.size(); ++i)
      if (f.fields[i] == name) return vertices ? f.fieldBits[i] / vertices : 0;
    return -1;
  }
  // Bits per tet of the region set or cell field called `name`; negative when the mesh has none.
  double cellBitsPerTet(const std::string& name, bool region) const {
    const tetspray::StreamFigures& f = cells.figures;
    const auto& names = region ? f.regionSets : f.cellFields;
    const auto& bits = region ? f.regionBits : f.cellFieldBits;
    for (size_t i = 0; i < names.size() && i < bits.size(); ++i)
      if (hasCells && names[i] == name) return tets ? bits[i] / double(tets) : 0;
    return -1;
  }
};

// CompressionRow::gridAnisotropyBits of `mesh` (0 when an axis is flat: a volume mesh has none).
double anisotropyBitsOf(const tetspray::TetMesh& mesh) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (const tetspray::Vec3& p : mesh.positions)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double longest = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  double bits = 0;
  for (int k = 0; k < 3; ++k) {
    if (!(hi[k] > lo[k])) return 0;
    bits += std::log2(longest / (hi[k] - lo[k]));
  }
  return bits;
}

// The column heading of a shared mesh: its file name without the source prefix and extension.
std::string shortLabel(const std::string& file) {
  std::string s = file.substr(0, file.rfind('.'));
  const size_t us = s.find('_');
  if (us != std::string::npos && us + 1 < s.size()) s = s.substr(us + 1);
  return s.size() > 14 ? s.substr(0, 14) : s;
}

// `v1Input`: the file v1's encoder reads for this mesh; `def16`: the mesh's default 16-bit
// stream when already encoded.
CompressionRow compressionRow(const TempDir& dir, const std::string& name, const std::string& label,
                              bool shared, const tetspray::TetMesh& mesh,
                              const std::string& v1Input, const Encoded* def16) {
  CompressionRow r;
  r.name = name;
  r.label = label;
  r.shared = shared;
  r.vertices = uint32_t(mesh.vertexCount());
  r.gridAnisotropyBits = anisotropyBitsOf(mesh);
  r.tets = mesh.tetCount();
  for (const tetspray::Field& f : mesh.fields) r.fields.push_back(f.name);
  note("== %s: %u vertices, %llu tets, %zu field(s)", name.c_str(), r.vertices,
       (unsigned long long)r.tets, r.fields.size());
  tetspray::EncodeOptions o;
  // The figures of before per-tet data (and v1's) are of the mesh without it; the per-tet data's
  // own figures come from a stream with it.
  tetspray::TetMesh noCells = mesh;
  noCells.regions.clear();
  noCells.cellFields.clear();
  r.hasCells = !mesh.regions.empty() || !mesh.cellFields.empty();
  if (r.hasCells) {
    r.cells = encodeWith(mesh, o);
    r.cells.stream.clear();
  }
  r.asRead = def16 ? *def16 : encodeWith(noCells, o);
  r.asRead.stream.clear();
  tetspray::TetMesh stripped;
  const tetspray::TetMesh* plain = &noCells;
  if (!mesh.fields.empty()) {
    stripped.positions = mesh.positions;
    stripped.tets = mesh.tets;
    plain = &stripped;
    r.plain16 = encodeWith(*plain, o);
    r.plain16.stream.clear();
  } else {
    r.plain16 = r.asRead;
  }
  o.coordBits = 12;
  // A mesh may hold tets too flat for a 12-bit grid: the encoder refuses it, and says so.
  try {
    r.plain12 = encodeWith(*plain, o);
    r.plain12.stream.clear();
  } catch (const std::runtime_error& e) {
    r.plain12Error = e.what();
    std::fprintf(stderr, "bench: %s at 12 bits: not encoded: %s\n", name.c_str(), e.what());
  }

  r.vtuBytes = tetspray::io::writeVtu(*plain).size();
  const std::string bin = dir.file("plain16.bin");
  {
    const std::string data = plainBinary16(*plain);
    r.binaryBytes = data.size();
    writeFile(bin, data);
  }
  note("xz -9e and zstd -19 of the %llu-byte 16-bit binary mesh",
       (unsigned long long)r.binaryBytes);
  r.xzBytes = runCapture("xz -9e -T1 -c " + shellQuote(bin),
                         "xz (is xz-utils installed? scripts/setup installs it)")
                  .size();
  r.zstdBytes = runCapture("zstd -19 -q -c " + shellQuote(bin),
                           "zstd (is zstd installed? scripts/setup installs it)")
                    .size();
  std::remove(bin.c_str());

  if (!gOpt.v1Dir.empty()) {
    const std::string out = dir.file("v1.spray");
    const std::string json = v1Encode(v1Input, out);
    std::remove(out.c_str());
    r.v1Source = "measured";
    r.v1TotalBytes = uint64_t(jsonNumber(json, "total_bytes"));
    r.v1ConnBitsPerTet = jsonNumber(json, "connectivity_bits_per_tet");
  } else {
    for (const V1Figures& v : kV1Recorded)
      if (shared && name == v.file) {
        r.v1Source = "recorded";
        r.v1TotalBytes = v.totalBytes;
        r.v1ConnBitsPerTet = v.connectivityBitsPerTet;
      }
  }
  return r;
}

// Every mesh file in `dir` (a TetGen pair once, by its .ele), sorted by vertex count.
std::vector<CompressionRow> sharedRows(const TempDir& tmp, const std::string& dir) {
  std::vector<CompressionRow> rows;
  std::error_code ec;
  if (dir.empty() || !std::filesystem::is_directory(dir, ec)) {
    std::fprintf(stderr,
                 "bench: warning: no shared meshes (%s is not a folder): the targets over the "
                 "shared meshes are not measured\n",
                 dir.empty() ? "(none given)" : dir.c_str());
    return rows;
  }
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::filesystem::path path = entry.path();
    try {
      tetspray::io::formatFromPath(path.string());
    } catch (const std::exception&) {
      continue;  // not a mesh (SOURCES.md)
    }
    if (path.extension() == ".node") {
      std::filesystem::path ele = path;
      ele.replace_extension(".ele");
      if (std::filesystem::exists(ele)) continue;
    }
    files.push_back(path.string());
  }
  std::sort(files.begin(), files.end());
  for (const std::string& file : files) {
    const std::string name = std::filesystem::path(file).filename().string();
    note("reading %s", file.c_str());
    const tetspray::TetMesh mesh = tetspray::io::readMesh(file).mesh;
    rows.push_back(compressionRow(tmp, name, shortLabel(name), true, mesh, file, nullptr));
  }
  std::stable_sort(rows.begin(), rows.end(), [](const CompressionRow& a, const CompressionRow& b) {
    return a.vertices < b.vertices;
  });
  return rows;
}

// v1 -> v2 decoding speed of a perf mesh: v2's stream and v1's (encoded by the v1 build from
// the same mesh, with its field), each timed by its own build of bench/decode_time. The machine
// may be shared: the two are timed in alternating rounds and the best of all rounds is kept.
void compareDecode(const TempDir& dir, const std::string& stem, const tetspray::TetMesh& mesh,
                   Perf& p) {
  p.decodeTimeRuns = p.atTargetSize() ? kDecodeTimeRunsLarge : kDecodeTimeRuns;
  p.v1RecordedRate = p.finalTets >= kLargeMinTets ? kV1DecodeRateLarge : kV1DecodeRate10k;
  const std::string runs = std::to_string(p.decodeTimeRuns);
  const std::string v2 = dir.file(stem + ".v2.spray"), v1 = dir.file(stem + ".v1.spray");
  writeFile(v2, p.stream);
  const bool withV1 = !gOpt.v1Dir.empty();
  if (withV1) {
    const std::string vtu = dir.file(stem + "-field.vtu");
    tetspray::io::writeMesh(vtu, mesh);
    v1Encode(vtu, v1);
    std::remove(vtu.c_str());
    std::error_code ec;
    p.v1StreamBytes = std::filesystem::file_size(v1, ec);
  }
  p.v2FullSeconds = p.v2RefineSeconds = p.v1FullSeconds = p.v1RefineSeconds = 1e300;
  for (int round = 0; round < kDecodeTimeRounds; ++round) {
    note("decode_time %s, round %d: v2 stream of %s", runs.c_str(), round + 1, p.name.c_str());
    const std::string t2 = runCapture(
        shellQuote(TETSPRAY_DECODE_TIME) + " " + runs + " " + shellQuote(v2), "decode_time (v2)");
    p.v2FullSeconds = std::min(p.v2FullSeconds, jsonNumber(t2, "full_best_s"));
    p.v2RefineSeconds = std::min(p.v2RefineSeconds, jsonNumber(t2, "refinement_best_s"));
    if (!withV1) continue;
    note("decode_time %s, round %d: v1 stream of %s", runs.c_str(), round + 1, p.name.c_str());
    const std::string t1 = runCapture(
        shellQuote(v1Tool("decode_time")) + " " + runs + " " + shellQuote(v1), "decode_time (v1)");
    if (uint64_t(jsonNumber(t1, "final_tets")) != p.finalTets)
      throw std::runtime_error("the v1 stream of " + p.name + " has another tet count");
    p.v1FullSeconds = std::min(p.v1FullSeconds, jsonNumber(t1, "full_best_s"));
    p.v1RefineSeconds = std::min(p.v1RefineSeconds, jsonNumber(t1, "refinement_best_s"));
  }
  p.v2RefineRate = p.v2RefineSeconds > 0 ? double(p.finalTets) / p.v2RefineSeconds : 0;
  p.v1Measured = withV1;
  if (withV1)
    p.v1RefineRate = p.v1RefineSeconds > 0 ? double(p.finalTets) / p.v1RefineSeconds : 0;
  else
    p.v1FullSeconds = p.v1RefineSeconds = 0;
  std::remove(v2.c_str());
  std::remove(v1.c_str());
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
  line("every level + boundary, seconds", "",
       [](const Perf& p) { return fixed(p.boundaryEveryBest, 4); });
  line("last level + boundary, seconds", "",
       [](const Perf& p) { return fixed(p.boundaryLastBest, 4); });
  line("every level / last, with boundary", "<= " + fixed(kLevelsRatioTarget, 1),
       [](const Perf& p) {
         return fixed(p.boundaryRatio(), 2) + " " +
                verdict(p, p.boundaryRatio() <= kLevelsRatioTarget);
       });
  line("every level / last, all read", "", [](const Perf& p) { return fixed(p.readRatio(), 2); });
  std::printf(
      "\n  (the decoder's peak heap counts every byte it allocates, its copy of the stream "
      "included;\n  \"viewer\": the stream appended level by level, each level's float positions, "
      "tets,\n  boundary triangles and fields read out, as the viewer does; \"every level / "
      "last\": that\n  against one append of the whole stream and the last level read once, "
      "timed in the same runs,\n  with the boundary triangles alone or with all the viewer "
      "reads)\n");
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

// ---- Issue 8: targets and the compression table -------------------------------------------------

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct TargetLine {
  std::string what;     // the figure and the meshes it is over
  std::string value;    // as printed
  std::string target;   // e.g. "<= 3.0, aim <= 2.0"
  std::string verdict;  // "PASS", "MISS" or "not measured"
  double number = 0;    // the value as a number (0 when not measured)
};

struct Figure {
  std::string mesh;
  double value;
};

// Adds the lines "median <= medianTarget" and, when maxTarget > 0, "none above maxTarget"
// (or, with atLeast, "median >= medianTarget").
void addMedianTargets(std::vector<TargetLine>& out, const std::string& what,
                      const std::string& over, const std::vector<Figure>& figs, double medianTarget,
                      double maxTarget, const std::string& aim, int decimals,
                      bool atLeast = false) {
  std::vector<double> values;
  for (const Figure& f : figs) values.push_back(f.value);
  const std::string cmp = atLeast ? ">= " : "<= ";
  TargetLine m{what + ", median over " + std::to_string(figs.size()) + " " + over, "-",
               cmp + fixed(medianTarget, decimals) + aim, "not measured"};
  if (!figs.empty()) {
    m.number = median(values);
    m.value = fixed(m.number, decimals);
    m.verdict = verdict(atLeast ? m.number >= medianTarget : m.number <= medianTarget);
  }
  out.push_back(m);
  if (maxTarget <= 0) return;
  TargetLine x{what + ", largest over " + over, "-", "<= " + fixed(maxTarget, decimals),
               "not measured"};
  if (!figs.empty()) {
    const Figure& worst =
        *std::max_element(figs.begin(), figs.end(),
                          [](const Figure& a, const Figure& b) { return a.value < b.value; });
    x.number = worst.value;
    x.value = fixed(worst.value, decimals) + " (" + worst.mesh + ")";
    x.verdict = verdict(worst.value <= maxTarget);
  }
  out.push_back(x);
}

std::vector<TargetLine> issue8Targets(const std::vector<CompressionRow>& rows,
                                      const tetspray::StreamFigures& random10k,
                                      const std::vector<Perf>& perf) {
  std::vector<TargetLine> out;
  std::vector<Figure> conn, geom16, geom12, stream, vtu;
  for (const CompressionRow& r : rows) {
    if (!r.shared) continue;
    conn.push_back({r.label, r.asRead.figures.connectivityBitsPerTet});
    if (!r.atTargetVertices()) continue;
    geom16.push_back({r.label, r.asRead.figures.geometryBitsPerVertex});
    if (r.plain12Error.empty())
      geom12.push_back({r.label, r.plain12.figures.geometryBitsPerVertex});
    stream.push_back({r.label, r.streamBitsPerVertex()});
    vtu.push_back({r.label, r.plain16.figures.totalBytes
                                ? double(r.vtuBytes) / double(r.plain16.figures.totalBytes)
                                : 0});
  }
  const std::string big = "shared meshes of >= " + grouped(kMinTargetVertices) + " vertices";
  addMedianTargets(out, "connectivity bits/tet incl. base", "shared meshes", conn,
                   kConnMedianTarget, kConnMaxTarget, ", aim <= " + fixed(kConnAim, 1), 2);
  out.push_back({"Delaunay 10k refinement bits/tet", fixed(random10k.refinementBitsPerTet, 2),
                 "<= " + fixed(kRandomRefineTarget, 1) + ", aim <= " + fixed(kRandomRefineAim, 1),
                 verdict(random10k.refinementBitsPerTet <= kRandomRefineTarget),
                 random10k.refinementBitsPerTet});
  addMedianTargets(out, "geometry bits/vertex, 16-bit", big, geom16, kGeom16MedianTarget,
                   kGeom16MaxTarget, ", aim <= " + fixed(kGeom16Aim, 0), 1);
  addMedianTargets(out, "geometry bits/vertex, 12-bit", big, geom12, kGeom12MedianTarget, 0, "", 1);
  bool smooth = false;
  for (const CompressionRow& r : rows)
    for (const char* name : kSmoothFields) {
      const double bpv = r.fieldBitsPerVertex(name);
      if (bpv < 0) continue;
      smooth = true;
      out.push_back({std::string("smooth 16-bit field ") + name + " (" + r.label + ") bits/vertex",
                     fixed(bpv, 2), "<= " + fixed(kSmoothFieldTarget, 0),
                     verdict(bpv <= kSmoothFieldTarget), bpv});
    }
  if (!smooth)
    out.push_back({"smooth 16-bit field bits/vertex (no shared mesh has one)", "-",
                   "<= " + fixed(kSmoothFieldTarget, 0), "not measured"});
  addMedianTargets(out, "whole stream bits/vertex (16-bit, no fields)", big, stream,
                   kStreamMedianTarget, kStreamMaxTarget, ", aim <= " + fixed(kStreamAim, 0), 1);
  addMedianTargets(out, "VTU+zlib / spray (no fields)", big, vtu, kVtuRatioTarget, 0,
                   ", aim >= " + fixed(kVtuRatioAim, 0), 2, true);
  for (const Perf& p : perf) {
    const std::string against =
        p.v1Measured ? "v1 in this run"
                     : std::string("recorded v1 ") + fixed(p.v1Rate() / 1e6, 1) + " M/s";
    out.push_back(
        {"decode speed, refinement only, v2/v1 (" + p.name + ", against " + against + ")",
         fixed(p.speedVsV1(), 2) + " (" + fixed(p.v2RefineRate / 1e6, 2) + " M tets/s)",
         ">= " + fixed(kDecodeVsV1Target, 2),
         p.v2RefineRate > 0 ? verdict(p.speedVsV1() >= kDecodeVsV1Target) : "not measured",
         p.speedVsV1()});
  }
  bool memory = false;
  for (const Perf& p : perf)
    if (p.atTargetSize()) {
      memory = true;
      out.push_back({"decoder peak heap bytes/final tet (" + p.name + ")", fixed(p.peakPerTet, 1),
                     "<= " + fixed(kV2MemoryTarget, 0), verdict(p.peakPerTet <= kV2MemoryTarget),
                     p.peakPerTet});
    }
  if (!memory)
    out.push_back({"decoder peak heap bytes/final tet (no mesh of " + grouped(kLargeMinTets) +
                       " tets" + (gOpt.quick ? ", --quick)" : ")"),
                   "-", "<= " + fixed(kV2MemoryTarget, 0), "not measured"});
  return out;
}

std::string ratioText(double r) {
  return r > 0 ? fixed(r, 3) + " (1/" + fixed(1 / r, 1) + ")" : "-";
}

// The per-tet data's lines: bits per tet of each region set and cell field (by name, over the
// meshes), and the cell sections' bytes; "-" for a mesh without it.
template <class Line>
void printCellLines(const std::vector<CompressionRow>& rows, Line& line) {
  using R = const CompressionRow&;
  for (bool region : {true, false}) {
    std::vector<std::string> names;
    for (const CompressionRow& r : rows)
      for (const std::string& n : region ? r.cells.figures.regionSets : r.cells.figures.cellFields)
        if (r.hasCells && std::find(names.begin(), names.end(), n) == names.end())
          names.push_back(n);
    for (const std::string& n : names) {
      const std::string label =
          (region ? "regions " : "cell field ") + n.substr(0, 24) + " bits/tet";
      line(label.c_str(), [&](R r) {
        const double b = r.cellBitsPerTet(n, region);
        return b < 0 ? std::string("-") : fixed(b, 3);
      });
    }
  }
  line("cell section bytes (per-tet data)",
       [](R r) { return r.hasCells ? grouped(r.cells.figures.cellBytes) : std::string("-"); });
}

void printCompression(const std::vector<CompressionRow>& rows) {
  std::printf(
      "Compression, default mode (issue 8): the shared meshes (%s) and the random meshes;\n"
      "bits per tet are per final tet, bits per vertex per final vertex; fields at 16 field bits.\n"
      "Whole stream, VTU+zlib, xz and zstd: the mesh without its fields, 16-bit. v1: %s.\n\n",
      gOpt.dataDir.c_str(),
      (gOpt.v1Dir.empty()
           ? std::string("the recorded figures (") + kV1RecordedLabel + ")"
           : std::string("measured in this run with commit ") + kV1Commit + " (" + gOpt.v1Dir + ")")
          .c_str());
  std::printf("  %-40s", "");
  for (const CompressionRow& r : rows) std::printf(" %14s", r.label.c_str());
  std::printf("\n");
  auto line = [&](const char* label, auto cell) {
    std::printf("  %-40s", label);
    for (const CompressionRow& r : rows) std::printf(" %14s", cell(r).c_str());
    std::printf("\n");
  };
  using R = const CompressionRow&;
  auto perTet = [](R r, double bits) { return fixed(r.tets ? bits / double(r.tets) : 0, 3); };
  auto perVertex = [](R r, double bits) { return fixed(r.vertices ? bits / r.vertices : 0, 2); };
  line("vertices", [](R r) { return grouped(r.vertices); });
  line("tets", [](R r) { return grouped(r.tets); });
  line("base vertices", [](R r) { return grouped(r.asRead.figures.baseVertices); });
  line("base tets", [](R r) { return grouped(r.asRead.figures.baseTets); });
  line("LODs", [](R r) { return grouped(r.asRead.figures.lods); });
  line("connectivity bits/tet, incl. base",
       [](R r) { return fixed(r.asRead.figures.connectivityBitsPerTet, 3); });
  line("refinement bits/tet (of T - T0)",
       [](R r) { return fixed(r.asRead.figures.refinementBitsPerTet, 3); });
  line("  marks bits/tet", [&](R r) { return perTet(r, r.asRead.figures.markBits); });
  line("  open bits/tet", [&](R r) { return perTet(r, r.asRead.figures.openBits); });
  line("  start bits/tet", [&](R r) { return perTet(r, r.asRead.figures.startBits); });
  line("  step bits/tet", [&](R r) { return perTet(r, r.asRead.figures.stepBits); });
  line("  stop bits/tet", [&](R r) { return perTet(r, r.asRead.figures.stopBits); });
  line("  base connectivity bits/tet",
       [&](R r) { return perTet(r, r.asRead.figures.baseConnectivityBits); });
  line("walk order kept", [](R r) { return r.asRead.figures.walkOrder; });
  line("LOD bytes, geometry first",
       [](R r) { return grouped(r.asRead.report.geometryFirstLodBytes); });
  line("LOD bytes, walk first", [](R r) { return grouped(r.asRead.report.walkFirstLodBytes); });
  line("geometry bits/vertex, 16-bit",
       [](R r) { return fixed(r.asRead.figures.geometryBitsPerVertex, 2); });
  line("  per-axis grid's extra resolution, bits",
       [](R r) { return fixed(r.gridAnisotropyBits, 2); });
  line("  base geometry bits/vertex",
       [&](R r) { return perVertex(r, r.asRead.figures.baseGeometryBits); });
  line("  refinement geometry bits/vertex",
       [&](R r) { return perVertex(r, r.asRead.figures.refinementGeometryBits); });
  line("geometry bits/vertex, 12-bit", [](R r) {
    return r.plain12Error.empty() ? fixed(r.plain12.figures.geometryBitsPerVertex, 2)
                                  : std::string("refused");
  });
  std::vector<std::string> fieldNames;
  for (const CompressionRow& r : rows)
    for (const std::string& n : r.asRead.figures.fields)
      if (std::find(fieldNames.begin(), fieldNames.end(), n) == fieldNames.end())
        fieldNames.push_back(n);
  for (const std::string& n : fieldNames) {
    const std::string label = "field " + n + " bits/vertex";
    line(label.c_str(), [&](R r) {
      const double b = r.fieldBitsPerVertex(n);
      return b < 0 ? std::string("-") : fixed(b, 2);
    });
  }
  printCellLines(rows, line);
  line("total bytes, fields as read", [](R r) { return grouped(r.asRead.figures.totalBytes); });
  line("whole stream bytes, no fields", [](R r) { return grouped(r.plain16.figures.totalBytes); });
  line("whole stream bits/vertex, no fields",
       [](R r) { return fixed(r.streamBitsPerVertex(), 2); });
  line("VTU+zlib bytes (encoder/io/write_vtu)", [](R r) { return grouped(r.vtuBytes); });
  line("16-bit binary mesh bytes", [](R r) { return grouped(r.binaryBytes); });
  line("  xz -9e bytes", [](R r) { return grouped(r.xzBytes); });
  line("  zstd -19 bytes", [](R r) { return grouped(r.zstdBytes); });
  line("spray / VTU+zlib", [](R r) { return ratioText(r.sprayOver(r.vtuBytes)); });
  line("spray / xz -9e", [](R r) { return ratioText(r.sprayOver(r.xzBytes)); });
  line("spray / zstd -19", [](R r) { return ratioText(r.sprayOver(r.zstdBytes)); });
  line("v1 total bytes, fields as read",
       [](R r) { return r.v1Source.empty() ? std::string("-") : grouped(r.v1TotalBytes); });
  line("v1 connectivity bits/tet, incl. base",
       [](R r) { return r.v1Source.empty() ? std::string("-") : fixed(r.v1ConnBitsPerTet, 2); });
  line("total bytes v1 / v2", [](R r) {
    return r.v1Source.empty() || !r.asRead.figures.totalBytes
               ? std::string("-")
               : fixed(double(r.v1TotalBytes) / double(r.asRead.figures.totalBytes), 2);
  });
  line("connectivity v1 / v2", [](R r) {
    return r.v1Source.empty() || r.asRead.figures.connectivityBitsPerTet <= 0
               ? std::string("-")
               : fixed(r.v1ConnBitsPerTet / r.asRead.figures.connectivityBitsPerTet, 2);
  });
  std::printf("\n");
}

void printDecodeVsV1(const std::vector<Perf>& perf) {
  std::printf(
      "Decoding speed v1 -> v2, refinement only (bench/decode_time: the LOD chunks appended in "
      "one\n"
      "piece once the base level is decoded; best of %d rounds of %d runs, %d on the large mesh,\n"
      "v2 and v1 alternating; the meshes with their field)\n\n",
      kDecodeTimeRounds, kDecodeTimeRuns, kDecodeTimeRunsLarge);
  std::printf("  %-40s", "");
  for (const Perf& p : perf) std::printf(" %20s", p.name.c_str());
  std::printf("\n");
  auto line = [&](const char* label, auto cell) {
    std::printf("  %-40s", label);
    for (const Perf& p : perf) std::printf(" %20s", cell(p).c_str());
    std::printf("\n");
  };
  line("final tets", [](const Perf& p) { return grouped(p.finalTets); });
  line("field bits/vertex (temperature)",
       [](const Perf& p) { return fixed(p.fieldBitsPerVertex, 2); });
  line("v2 stream bytes", [](const Perf& p) { return grouped(p.streamBytes); });
  line("v2 full decode seconds", [](const Perf& p) { return fixed(p.v2FullSeconds, 4); });
  line("v2 refinement seconds", [](const Perf& p) { return fixed(p.v2RefineSeconds, 4); });
  line("v2 refinement, final tets/s",
       [](const Perf& p) { return grouped(uint64_t(p.v2RefineRate)); });
  line("v1 stream bytes",
       [](const Perf& p) { return p.v1Measured ? grouped(p.v1StreamBytes) : std::string("-"); });
  line("v1 full decode seconds",
       [](const Perf& p) { return p.v1Measured ? fixed(p.v1FullSeconds, 4) : std::string("-"); });
  line("v1 refinement seconds",
       [](const Perf& p) { return p.v1Measured ? fixed(p.v1RefineSeconds, 4) : std::string("-"); });
  line("v1 final tets/s", [](const Perf& p) {
    return grouped(uint64_t(p.v1Rate())) + (p.v1Measured ? "" : " (rec.)");
  });
  line("v1 recorded final tets/s (full decode)",
       [](const Perf& p) { return grouped(uint64_t(p.v1RecordedRate)); });
  line("v2 / v1", [](const Perf& p) { return fixed(p.speedVsV1(), 2); });
  if (gOpt.v1Dir.empty())
    std::printf("\n  (rec.: %s, full decode; no v1 build was given: --v1 DIR)\n", kV1RecordedLabel);
  else
    std::printf("\n  (recorded: %s, full decode, for scale; v2 / v1 is against v1 in this run)\n",
                kV1RecordedLabel);
  std::printf("\n");
}

void printTargets(const std::vector<TargetLine>& targets) {
  std::printf("Targets of issue 8 (a miss is reported, not an error)\n\n");
  for (const TargetLine& t : targets)
    std::printf("  %-12s %s: %s (target %s)\n", t.verdict.c_str(), t.what.c_str(), t.value.c_str(),
                t.target.c_str());
  std::printf("\n");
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

// Every figure of a stream (the keys of `tetspray encode --json`), and the encode time.
void figuresJson(Json& j, const char* key, const Encoded& e) {
  const tetspray::StreamFigures& f = e.figures;
  j.open(key, '{')
      .str("mode", f.mode)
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
      .num("field_bytes", f.fieldBytes)
      .num("permutation_bytes", f.permutationBytes)
      .num("framing_bytes", f.framingBytes)
      .num("total_bytes", f.totalBytes)
      .boolean("permutation", f.permutation)
      .str("walk_order", f.walkOrder)
      .num("mark_bits", f.markBits)
      .num("open_bits", f.openBits)
      .num("start_bits", f.startBits)
      .num("step_bits", f.stepBits)
      .num("stop_bits", f.stopBits)
      .num("base_connectivity_bits", f.baseConnectivityBits)
      .num("base_geometry_bits", f.baseGeometryBits)
      .num("refinement_geometry_bits", f.refinementGeometryBits)
      .num("geometry_bits_per_vertex", f.geometryBitsPerVertex)
      .num("geometry_first_lod_bytes", e.report.geometryFirstLodBytes)
      .num("walk_first_lod_bytes", e.report.walkFirstLodBytes);
  j.open("field_bits", '{');
  for (size_t i = 0; i < f.fields.size() && i < f.fieldBits.size(); ++i)
    j.num(f.fields[i].c_str(), f.fieldBits[i]);
  j.close('}');
  j.num("cell_bytes", f.cellBytes).open("region_bits", '{');
  for (size_t i = 0; i < f.regionSets.size() && i < f.regionBits.size(); ++i)
    j.num(f.regionSets[i].c_str(), f.regionBits[i]);
  j.close('}').open("cell_field_bits", '{');
  for (size_t i = 0; i < f.cellFields.size() && i < f.cellFieldBits.size(); ++i)
    j.num(f.cellFields[i].c_str(), f.cellFieldBits[i]);
  j.close('}');
  j.open("lod_vertices", '[');
  for (uint32_t v : f.lodVertices) j.num(nullptr, uint64_t(v));
  j.close(']');
  j.open("lod_tets", '[');
  for (uint32_t v : f.lodTets) j.num(nullptr, uint64_t(v));
  j.close(']').num("encode_seconds", e.seconds).close('}');
}

void compressionJson(Json& j, const std::vector<CompressionRow>& rows) {
  j.open("compression", '{')
      .str("data_dir", gOpt.dataDir)
      .str("v1", gOpt.v1Dir.empty() ? std::string(kV1RecordedLabel)
                                    : std::string("measured with commit ") + kV1Commit)
      .str("v1_dir", gOpt.v1Dir);
  j.open("meshes", '[');
  for (const CompressionRow& r : rows) {
    const tetspray::StreamFigures& a = r.asRead.figures;
    auto perTet = [&](double bits) { return r.tets ? bits / double(r.tets) : 0.0; };
    auto perVertex = [&](double bits) { return r.vertices ? bits / r.vertices : 0.0; };
    j.open(nullptr, '{')
        .str("mesh", r.name)
        .str("label", r.label)
        .boolean("shared", r.shared)
        .num("vertices", uint64_t(r.vertices))
        .num("tets", r.tets)
        .boolean("at_target_vertices", r.atTargetVertices());
    j.open("fields", '[');
    for (const std::string& n : r.fields) j.str(nullptr, n);
    j.close(']')
        .num("connectivity_bits_per_tet", a.connectivityBitsPerTet)
        .num("refinement_bits_per_tet", a.refinementBitsPerTet)
        .num("mark_bits_per_tet", perTet(a.markBits))
        .num("open_bits_per_tet", perTet(a.openBits))
        .num("start_bits_per_tet", perTet(a.startBits))
        .num("step_bits_per_tet", perTet(a.stepBits))
        .num("stop_bits_per_tet", perTet(a.stopBits))
        .num("base_connectivity_bits_per_tet", perTet(a.baseConnectivityBits))
        .num("geometry_bits_per_vertex_16", a.geometryBitsPerVertex)
        .num("grid_anisotropy_bits_per_vertex", r.gridAnisotropyBits)
        .num("base_geometry_bits_per_vertex", perVertex(a.baseGeometryBits))
        .num("refinement_geometry_bits_per_vertex", perVertex(a.refinementGeometryBits))
        .num("base_geometry_bits_per_base_vertex",
             a.baseVertices ? a.baseGeometryBits / a.baseVertices : 0.0)
        .num("refinement_geometry_bits_per_refined_vertex",
             a.vertices > a.baseVertices ? a.refinementGeometryBits / (a.vertices - a.baseVertices)
                                         : 0.0)
        .num("geometry_bits_per_vertex_12",
             r.plain12Error.empty() ? r.plain12.figures.geometryBitsPerVertex : std::nan(""))
        .str("geometry_12bit_error", r.plain12Error)
        .str("walk_order", a.walkOrder)
        .num("geometry_first_lod_bytes", r.asRead.report.geometryFirstLodBytes)
        .num("walk_first_lod_bytes", r.asRead.report.walkFirstLodBytes);
    j.open("field_bits_per_vertex", '{');
    for (const std::string& n : a.fields) j.num(n.c_str(), r.fieldBitsPerVertex(n));
    j.close('}')
        .num("total_bytes", a.totalBytes)
        .num("stream_bytes_no_fields", r.plain16.figures.totalBytes)
        .num("stream_bits_per_vertex_no_fields", r.streamBitsPerVertex())
        .num("vtu_zlib_bytes", r.vtuBytes)
        .num("binary16_bytes", r.binaryBytes)
        .num("xz_9e_bytes", r.xzBytes)
        .num("zstd_19_bytes", r.zstdBytes)
        .num("spray_over_vtu_zlib", r.sprayOver(r.vtuBytes))
        .num("spray_over_xz", r.sprayOver(r.xzBytes))
        .num("spray_over_zstd", r.sprayOver(r.zstdBytes))
        .str("v1_source", r.v1Source);
    if (r.v1Source.empty()) {
      j.num("v1_total_bytes", std::nan(""))
          .num("v1_connectivity_bits_per_tet", std::nan(""))
          .num("v1_over_v2_total_bytes", std::nan(""))
          .num("v1_over_v2_connectivity", std::nan(""));
    } else {
      j.num("v1_total_bytes", r.v1TotalBytes)
          .num("v1_connectivity_bits_per_tet", r.v1ConnBitsPerTet)
          .num("v1_over_v2_total_bytes",
               a.totalBytes ? double(r.v1TotalBytes) / double(a.totalBytes) : 0.0)
          .num("v1_over_v2_connectivity",
               a.connectivityBitsPerTet > 0 ? r.v1ConnBitsPerTet / a.connectivityBitsPerTet : 0.0);
    }
    j.open("region_bits_per_tet", '{');
    for (const std::string& n : r.cells.figures.regionSets)
      j.num(n.c_str(), r.cellBitsPerTet(n, true));
    j.close('}').open("cell_field_bits_per_tet", '{');
    for (const std::string& n : r.cells.figures.cellFields)
      j.num(n.c_str(), r.cellBitsPerTet(n, false));
    j.close('}');
    if (r.hasCells) figuresJson(j, "v2_16bit_with_per_tet_data", r.cells);
    figuresJson(j, "v2_16bit_fields_as_read", r.asRead);
    figuresJson(j, "v2_16bit_no_fields", r.plain16);
    if (r.plain12Error.empty()) figuresJson(j, "v2_12bit_no_fields", r.plain12);
    j.close('}');
  }
  j.close(']').close('}');
}

void targetsJson(Json& j, const std::vector<TargetLine>& targets) {
  j.open("issue8_targets", '[');
  for (const TargetLine& t : targets)
    j.open(nullptr, '{')
        .str("what", t.what)
        .str("value_text", t.value)
        .num("value", t.verdict == "not measured" ? std::nan("") : t.number)
        .str("target", t.target)
        .str("verdict", t.verdict)
        .close('}');
  j.close(']');
}

void printJson(const Encoded& paper, const Encoded& def, const std::vector<Perf>& perf,
               const std::vector<CompressionRow>& rows, const std::vector<TargetLine>& targets) {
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
  figuresJson(j, "paper", paper);
  figuresJson(j, "default", def);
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
        .num("every_level_boundary_best_seconds", p.boundaryEveryBest)
        .num("last_level_boundary_best_seconds", p.boundaryLastBest)
        .num("every_level_boundary_ratio", p.boundaryRatio())
        .num("every_level_boundary_ratio_target", kLevelsRatioTarget)
        .str("every_level_boundary_verdict",
             verdictAtSize(p, p.boundaryRatio() <= kLevelsRatioTarget))
        .num("every_level_read_best_seconds", p.readEveryBest)
        .num("last_level_read_best_seconds", p.readLastBest)
        .num("every_level_read_ratio", p.readRatio())
        .num("field_bits_per_vertex", p.fieldBitsPerVertex)
        .num("decode_time_runs", uint64_t(p.decodeTimeRuns))
        .num("decode_time_rounds", uint64_t(kDecodeTimeRounds))
        .num("v2_full_decode_best_seconds", p.v2FullSeconds)
        .num("v2_refinement_decode_best_seconds", p.v2RefineSeconds)
        .num("v2_refinement_tets_per_second", p.v2RefineRate)
        .boolean("v1_measured", p.v1Measured)
        .num("v1_stream_bytes", p.v1StreamBytes)
        .num("v1_full_decode_best_seconds", p.v1Measured ? p.v1FullSeconds : std::nan(""))
        .num("v1_refinement_decode_best_seconds", p.v1Measured ? p.v1RefineSeconds : std::nan(""))
        .num("v1_refinement_tets_per_second", p.v1Measured ? p.v1RefineRate : std::nan(""))
        .num("v1_recorded_tets_per_second", p.v1RecordedRate)
        .num("v2_over_v1_decode_speed", p.speedVsV1())
        .num("v2_over_v1_target", kDecodeVsV1Target)
        .close('}');
  }
  j.close(']');
  compressionJson(j, rows);
  targetsJson(j, targets);
  j.close('}');
  std::printf("%s\n", j.text().c_str());
}

const char* kHelp =
    "usage: bench_codec [--json] [--quick] [--quiet] [--v1 DIR] [--data DIR] [--help]\n"
    "\n"
    "The paper's Table 1 row \"random\" (Delaunay of 10,000 uniform random points by tetgen -Q)\n"
    "beside tetspray's paper mode (928 base vertices) and default mode, the 15% check of the\n"
    "paper-mode bits per tet against the paper's 5.775, and in default mode the encode speed\n"
    "(input tets/s, target >= 100,000), full decode speed (final tets/s, best of 3, target\n"
    ">= 2,000,000) and decoder peak heap (bytes per final tet, target <= 120) on that mesh and on\n"
    "a Delaunay of 76,000 random points (about 510,000 tets); the same decode figures level by\n"
    "level with what a viewer reads of each level (float positions, tets, boundary, fields;\n"
    "both meshes carry a scalar field there); and the cost of every level: decoding all levels\n"
    "with their boundary triangles against the last level alone with its boundary, as a ratio\n"
    "of the same run (target <= 1.5), and the same with all a viewer reads.\n"
    "Verdicts (PASS/MISS) only for a mesh of at least 500,000 tets, the size the targets name;\n"
    "smaller meshes report their figures with no verdict. Misses are reported, not fatal.\n"
    "\n"
    "Then issue 8's figures: for every mesh in the shared data folder and both random meshes,\n"
    "connectivity (with the bits of each symbol kind), refinement, geometry at 16 and 12 bits\n"
    "(and the extra resolution a flat mesh's per-axis grid gives its coordinates, the sum of\n"
    "log2(longest extent / extent) over the axes), each field, both walk orders' LOD bytes, the\n"
    "whole stream without fields beside VTU+zlib (encoder/io/write_vtu), xz -9e and zstd -19 of\n"
    "a plain 16-bit binary mesh, and v1 -> v2 ratios of size and of refinement decoding speed\n"
    "(bench/decode_time); then issue 8's targets as PASS/MISS lines.\n"
    "Needs tetgen, xz and zstd on PATH (scripts/setup installs them).\n"
    "\n"
    "  --json      one JSON object with all figures on stdout instead of the tables\n"
    "  --quick     skip the 500,000-tet mesh (so no speed or memory target gets a verdict)\n"
    "  --quiet     no progress lines on stderr\n"
    "  --v1 DIR    a version-1 build (DIR/tetspray and DIR/decode_time, as bench/build-v1\n"
    "              makes): v1 is measured in the same run; without it (or with $TETSPRAY_V1_DIR\n"
    "              empty) the v1 figures recorded in the benchmark are used\n"
    "  --data DIR  the shared meshes (default $TETSPRAY_SHARED_DATA, else ../shared/data beside\n"
    "              the source tree)\n"
    "  --help      this text\n";

}  // namespace

int main(int argc, char** argv) {
  if (const char* v1 = std::getenv("TETSPRAY_V1_DIR")) gOpt.v1Dir = v1;
  if (const char* data = std::getenv("TETSPRAY_SHARED_DATA"))
    gOpt.dataDir = data;
  else
    gOpt.dataDir =
        std::filesystem::path(TETSPRAY_SOURCE_DIR).parent_path().string() + "/shared/data";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json") {
      gOpt.json = true;
    } else if (a == "--quick") {
      gOpt.quick = true;
    } else if (a == "--quiet") {
      gOpt.quiet = true;
    } else if ((a == "--v1" || a == "--data") && i + 1 < argc) {
      (a == "--v1" ? gOpt.v1Dir : gOpt.dataDir) = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "bench_codec: unknown argument '%s'\n\n%s", a.c_str(), kHelp);
      return 2;
    }
  }
  try {
    if (!gOpt.v1Dir.empty())
      for (const char* tool : {"tetspray", "decode_time"})
        if (access(v1Tool(tool).c_str(), X_OK) != 0)
          throw std::runtime_error("no v1 " + std::string(tool) + " in " + gOpt.v1Dir +
                                   " (bench/build-v1 builds one)");
    TempDir dir;
    std::vector<Perf> perf;
    Encoded paper, def;
    std::vector<CompressionRow> rows = sharedRows(dir, gOpt.dataDir);
    {
      const tetspray::TetMesh mesh = randomDelaunay(dir, "random", kRandomPoints, kRandomSeed);
      paper = encode(mesh, true, kPaper.vertices0);
      def = encode(mesh, false, 0);
      rows.push_back(compressionRow(dir, "random 10k points", "random 10k", false, mesh,
                                    dir.file("random.1.node"), &def));
      const tetspray::TetMesh field = withField(mesh);
      perf.push_back(measure("random 10k points", kRandomPoints, field, nullptr));
      compareDecode(dir, "random", field, perf.back());
      perf.back().stream.clear();
    }
    if (!gOpt.quick) {
      const tetspray::TetMesh mesh = randomDelaunay(dir, "large", kLargePoints, kLargeSeed);
      // Not a note (--quiet hides those): the table and the JSON say it through atTargetSize().
      if (mesh.tetCount() < kLargeMinTets)
        std::fprintf(stderr, "bench: warning: the large mesh has only %zu tets\n", mesh.tetCount());
      rows.push_back(compressionRow(dir, "random 76k points", "random 76k", false, mesh,
                                    dir.file("large.1.node"), nullptr));
      const tetspray::TetMesh field = withField(mesh);
      perf.push_back(measure("random 76k points", kLargePoints, field, nullptr));
      compareDecode(dir, "large", field, perf.back());
      perf.back().stream.clear();
    }
    const std::vector<TargetLine> targets = issue8Targets(rows, def.figures, perf);
    if (gOpt.json) {
      printJson(paper, def, perf, rows, targets);
    } else {
      std::printf("tetspray codec benchmark\n\n");
      printTable1(paper.figures, def.figures);
      printPerf(perf);
      std::printf("\n");
      printCompression(rows);
      printDecodeVsV1(perf);
      printTargets(targets);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_codec: %s\n", e.what());
    return 1;
  }
  return 0;
}
