// Hostile input to the encoder side (issue 11): meshes that validate() accepts but whose vertex
// links are not spheres or discs (pinched vertices and edges, tets re-pointed at far vertices)
// must encode and decode back to the input; reader errors on files full of control and high bytes
// must be printable, short, and name the file.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "codec_test_util.h"
#include "decoder/decoder.h"
#include "decoder/level_check.h"
#include "encoder/encode.h"
#include "encoder/io/mesh_io.h"
#include "test_util.h"

namespace tetspray::test {
namespace {

// Encodes `m` with --keep-order, decodes it whole, and checks the last level is the input: the
// same tets (up to orientation-preserving rotations) in the input's numbering.
void expectRoundTrip(const TetMesh& m, bool paper, uint32_t baseVertices, const std::string& what) {
  SCOPED_TRACE(what + (paper ? " (paper mode)" : " (default mode)"));
  EncodeOptions opt;
  opt.paper = paper;
  opt.keepOrder = true;
  opt.baseVertices = baseVertices;
  std::string stream;
  EncodeReport rep;
  try {
    stream = encodeMesh(m, opt, &rep);
  } catch (const std::exception& e) {
    FAIL() << "encodeMesh threw: " << e.what();
  }
  EXPECT_GT(rep.lods, 0u) << "nothing was simplified, so nothing was tested";
  Decoder d;
  ASSERT_EQ(appendAll(d, stream), DecodeStatus::Complete) << d.errorMessage();
  ASSERT_EQ(d.vertexCount(), m.vertexCount());
  ASSERT_EQ(d.permutation().size(), m.vertexCount());
  EXPECT_EQ(canonicalTets(mapTets(d.tets(), d.permutation())), canonicalTets(m.tets));
}

// Vertices whose tets do not form one face-connected star (the pinched ones), for checking that
// a synthetic mesh really has what the test says it has.
size_t pinchedVertices(const TetMesh& m) {
  std::vector<std::vector<uint32_t>> star(m.vertexCount());
  for (uint32_t t = 0; t < m.tets.size(); ++t)
    for (uint32_t v : m.tets[t]) star[v].push_back(t);
  size_t pinched = 0;
  for (uint32_t v = 0; v < star.size(); ++v) {
    const std::vector<uint32_t>& s = star[v];
    std::vector<uint32_t> parent(s.size());
    for (uint32_t i = 0; i < s.size(); ++i) parent[i] = i;
    auto find = [&](uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    size_t comps = s.size();
    for (uint32_t i = 0; i < s.size(); ++i)
      for (uint32_t j = i + 1; j < s.size(); ++j) {
        int shared = 0;
        for (uint32_t a : m.tets[s[i]])
          for (uint32_t b : m.tets[s[j]]) shared += a == b;
        if (shared == 3 && find(i) != find(j)) parent[find(i)] = find(j), --comps;
      }
    pinched += comps > 1;
  }
  return pinched;
}

// A Delaunay tetrahedralization of the unit cube's corners and `count` seeded points inside,
// moved by `offset`.
TetMesh cubeMesh(const TempDir& dir, const std::string& stem, size_t count, uint64_t seed,
                 const Vec3& offset) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  std::string node = std::to_string(count + 8) + " 3 0 0\n";
  for (int c = 0; c < 8; ++c)
    node += std::to_string(c) + " " + std::to_string(c & 1) + " " + std::to_string((c >> 1) & 1) +
            " " + std::to_string(c >> 2) + "\n";
  char line[128];
  for (size_t i = 0; i < count; ++i) {
    std::snprintf(line, sizeof line, "%zu %.17g %.17g %.17g\n", i + 8, u(rng), u(rng), u(rng));
    node += line;
  }
  writeText(dir.file(stem + ".node"), node);
  EXPECT_TRUE(runTetgen(dir.file(stem + ".node"), ""));
  TetMesh m = readMeshOrFail(dir.file(stem + ".1.node"));
  for (Vec3& p : m.positions)
    for (int k = 0; k < 3; ++k) p[k] += offset[k];
  return m;
}

// The union of two meshes, vertices at the same position merged.
TetMesh glued(const TetMesh& a, const TetMesh& b) {
  TetMesh m = a;
  std::vector<uint32_t> map(b.vertexCount());
  for (uint32_t i = 0; i < b.vertexCount(); ++i) {
    map[i] = uint32_t(m.positions.size());
    for (uint32_t j = 0; j < a.vertexCount(); ++j)
      if (a.positions[j] == b.positions[i]) map[i] = j;
    if (map[i] == m.positions.size()) m.positions.push_back(b.positions[i]);
  }
  for (const Tet& t : b.tets) m.tets.push_back({map[t[0]], map[t[1]], map[t[2]], map[t[3]]});
  return m;
}

TEST(HostileMeshes, CubesSharingOnlyAVertexOrAnEdge) {
  TempDir dir;
  const TetMesh a = cubeMesh(dir, "a", 150, 1, {0, 0, 0});
  const TetMesh atVertex = glued(a, cubeMesh(dir, "b", 150, 2, {1, 1, 1}));
  const TetMesh atEdge = glued(a, cubeMesh(dir, "c", 150, 3, {1, 1, 0}));
  ASSERT_EQ(atVertex.vertexCount(), 2 * a.vertexCount() - 1);
  ASSERT_EQ(atEdge.vertexCount(), 2 * a.vertexCount() - 2);
  for (const TetMesh* m : {&atVertex, &atEdge}) {
    ASSERT_TRUE(validate(*m).ok()) << firstFinding(validate(*m));
    ASSERT_GE(pinchedVertices(*m), 1u);
    for (bool paper : {false, true}) {
      expectRoundTrip(*m, paper, 0, m == &atVertex ? "vertex pinch" : "edge pinch");
      expectRoundTrip(*m, paper, 4, m == &atVertex ? "vertex pinch, 4 base" : "edge pinch, 4 base");
    }
  }
}

// Tets re-pointed at random vertices, then oriented as a reader does: the meshes `tetspray info`
// calls valid (no shared face in three tets, no repeated tet) that used to stop the encoder with
// "non-manifold link" after simplifying, since their links may be pinched or fold over.
TEST(HostileMeshes, RepointedTetsEncodeAndRoundTrip) {
  TempDir dir;
  const TetMesh base = readMeshOrFail(tetgenRandomPoints(dir.file("ball"), 400, 5) + ".node");
  std::mt19937 rng(11);
  int tested = 0, pinched = 0, overlapping = 0;
  for (int trial = 0; trial < 40 && tested < 16; ++trial) {
    io::ReadResult r;
    r.mesh = base;
    const int changes = 1 + int(rng() % 3);
    for (int c = 0; c < changes; ++c)
      r.mesh.tets[rng() % r.mesh.tets.size()][rng() % 4] = uint32_t(rng() % base.vertexCount());
    try {
      io::finishMesh("mutated", r);
    } catch (const io::MeshIoError&) {
      continue;  // a tet naming a vertex twice: the reader refuses it
    }
    if (!validate(r.mesh).ok()) continue;
    ++tested;
    // Re-pointed tets may overlap (two on the same side of a face, which validate() does not
    // count): no decoded level may hold those (decoder/level_check.h), so the encoder refuses
    // exactly these meshes; the rest, pinched ones among them, encode and round-trip.
    if (!checkManifoldFaces(r.mesh.tets).empty()) {
      ++overlapping;
      EXPECT_THROW(encodeMesh(r.mesh, EncodeOptions()), std::runtime_error) << "trial " << trial;
      continue;
    }
    pinched += pinchedVertices(r.mesh) > 0;
    for (bool paper : {false, true})
      expectRoundTrip(r.mesh, paper, 0, "trial " + std::to_string(trial));
  }
  EXPECT_GE(tested, 10);
  EXPECT_GE(tested - overlapping, 6) << "too few meshes encoded to test anything";
  EXPECT_GE(pinched, 1);  // the hard case is among them
}

// ---- Reader messages ----------------------------------------------------------------------------

// True when every byte of `s` is printable ASCII.
bool printableAscii(const std::string& s) {
  for (unsigned char c : s)
    if (c < 0x20 || c >= 0x7f) return false;
  return true;
}

// Control bytes, an escape sequence, bytes that are not UTF-8, and a long tail.
const std::string kNasty =
    std::string("\x01\x1b]0;title\x07\x1b[2J\xff\xfe\x80\x9b") + std::string(3000, 'Z');

struct BadFile {
  const char* name;
  std::string text;
};

std::vector<BadFile> badFiles() {
  return {
      {"bad.node", "4 3 0 0\n0 0 0 0\n1 " + kNasty + " 0 0\n2 0 1 0\n3 0 0 1\n"},
      {"header.mesh", kNasty + "\n"},
      {"section.mesh", "MeshVersionFormatted 2\nDimension 3\n" + kNasty + " 3\n"},
      {"vertex.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n" + kNasty + " 0 0 1\n"},
      {"repeated.mesh",
       [] {
         std::string s = "MeshVersionFormatted 2\nDimension 3\n";
         for (int i = 0; i < 300; ++i) s += "Tetrahedra\n0\n";
         return s;
       }()},
      {"mfem.mesh", "MFEM mesh v1." + kNasty + "\n"},
      {"section.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$" + kNasty + "\n"},
      {"format.msh", "$MeshFormat\n" + kNasty + " 0 8\n$EndMeshFormat\n"},
      {"dataset.vtk", "# vtk DataFile Version 3.0\ntitle\nASCII\nDATASET " + kNasty + "\n"},
      {"points.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 " +
                         kNasty + "\n0 0 0\n"},
      {"type.vtu", "<VTKFile type=\"" + kNasty + "\" version=\"1.0\">\n</VTKFile>\n"},
      {"tag.vtu", "<VTKFile type=\"UnstructuredGrid\">\n<" + kNasty + ">\n"},
      {"compressor.vtu",
       "<VTKFile type=\"UnstructuredGrid\" compressor=\"" + kNasty +
           "\"><UnstructuredGrid><Piece NumberOfPoints=\"1\" NumberOfCells=\"0\"><Points>"
           "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"binary\">AAAA"
           "</DataArray></Points></Piece></UnstructuredGrid></VTKFile>\n"},
      {"array.vtu",
       "<VTKFile type=\"UnstructuredGrid\"><UnstructuredGrid><Piece NumberOfPoints=\"1\" "
       "NumberOfCells=\"0\"><Points><DataArray type=\"" +
           kNasty + "\" format=\"ascii\">0 0 0</DataArray></Points></Piece></UnstructuredGrid>" +
           "</VTKFile>\n"},
  };
}

// Two positive tets on the same side of a face overlap: validate() counts no problem (the face
// has two tets), but no decoded level may show them (decoder/level_check.h), so the encoder
// refuses the mesh, naming the tets, instead of writing a stream its decoder rejects.
TEST(HostileMeshes, OverlappingTetsAreRefusedNamingThem) {
  TetMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2, 0.2, 0.5}};
  m.tets = {{0, 1, 2, 3}, {0, 1, 2, 4}};
  ASSERT_TRUE(validate(m).ok());
  try {
    encodeMesh(m, EncodeOptions());
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tets 0 and 1 lie on the same side of a shared face"),
              std::string::npos)
        << e.what();
  }
}

TEST(HostileReaders, MessagesAreShortAndPrintable) {
  TempDir dir;
  for (const BadFile& f : badFiles()) {
    SCOPED_TRACE(f.name);
    const std::string path = dir.file(f.name);
    writeText(path, f.text);
    if (std::string(f.name) == "bad.node") writeText(dir.file("bad.ele"), "1 4 0\n0 0 1 2 3\n");
    const std::string message = ioErrorOf([&] { io::readMesh(path); });
    EXPECT_TRUE(printableAscii(message)) << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << "does not start with the file's name: " << message;
    EXPECT_LT(message.size(), path.size() + 300) << message;
    EXPECT_EQ(message.find("ZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZZ"),
              std::string::npos)
        << "quotes too much: " << message;
  }
}

TEST(HostileReaders, QuotedBytesAreEscaped) {
  TempDir dir;
  const std::string path = dir.file("escaped.vtk");
  writeText(path, std::string("# vtk DataFile Version 3.0\nt\nASCII\nDATASET ab\x01\xff\n"));
  const std::string message = ioErrorOf([&] { io::readMesh(path); });
  EXPECT_NE(message.find("'ab\\x01\\xff'"), std::string::npos) << message;
}

}  // namespace
}  // namespace tetspray::test
