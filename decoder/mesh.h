// tetspray mesh model: positions, positively oriented tetrahedra, named per-vertex fields, and
// per-tet data (integer region labels and float cell fields).
//
// This header is part of the dependency-free decoder core (standard library only, no exceptions),
// so the same code compiles natively and to WebAssembly. Readers in encoder/ build a TetMesh;
// validate() reports what is wrong with one, and the repair functions fix what can be fixed.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tetspray {

using Vec3 = std::array<double, 3>;
using Tet = std::array<uint32_t, 4>;
using Tri = std::array<uint32_t, 3>;
using Edge = std::array<uint32_t, 2>;

// A field: `components` floats (1 = scalar, 3 = vector) per vertex (TetMesh::fields) or per tet
// (TetMesh::cellFields), vertex- or tet-major.
struct Field {
  std::string name;
  int components = 1;
  std::vector<float> values;  // size() == components * vertex count (or tet count)

  bool operator==(const Field& o) const {
    return name == o.name && components == o.components && values == o.values;
  }
};

// A set of integer labels, one per tet: material ids, subdomains, physical groups. Kept apart
// from float cell fields because labels are categories (compared, never interpolated) and
// int32 ids above 2^24 would not survive a float.
struct CellLabels {
  std::string name;
  std::vector<int32_t> labels;  // size() == tet count

  bool operator==(const CellLabels& o) const { return name == o.name && labels == o.labels; }
};

struct TetMesh {
  std::vector<Vec3> positions;
  std::vector<Tet> tets;  // positively oriented: orient3d(a, b, c, d) > 0, see signedVolume6()
  std::vector<Field> fields;
  // Per-tet data, one entry (or `components` values) per tet, in tet order.
  std::vector<Field> cellFields;
  std::vector<CellLabels> regions;

  size_t vertexCount() const { return positions.size(); }
  size_t tetCount() const { return tets.size(); }
  // Index of the field / cell field / region set named `name`, or -1.
  int findField(const std::string& name) const;
  int findCellField(const std::string& name) const;
  int findRegions(const std::string& name) const;
  bool operator==(const TetMesh& o) const {
    return positions == o.positions && tets == o.tets && fields == o.fields &&
           cellFields == o.cellFields && regions == o.regions;
  }
};

// Six times the signed volume of (a, b, c, d): positive when d lies on the side of plane abc that
// its normal (b - a) x (c - a) points towards, i.e. the right-handed orientation VTK, Gmsh and
// TetGen use for linear tetrahedra.
double signedVolume6(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// Sign of the orientation with a floating-point error bound: +1, -1, or 0 when the volume cannot
// be told from zero (degenerate tet). Used for validation, never for connectivity decisions.
int orientation(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// ---- Validation --------------------------------------------------------------------------------

enum class Problem {
  IndexOutOfRange,      // a tet names a vertex >= vertexCount()
  RepeatedVertex,       // a tet names the same vertex twice
  ZeroVolume,           // four coplanar vertices
  NegativeOrientation,  // orientation() < 0
  DuplicateTet,         // two tets on the same four vertices (in any order)
  NonManifoldFace,      // a triangle shared by more than two tets
  UnreferencedVertex,   // a vertex in no tet
  NonFiniteCoordinate,  // NaN or infinite coordinate
  FieldSizeMismatch,    // a field whose value count is not components * vertexCount()
  // A cell field or region set whose value count is not (components *) tetCount(); `where` is
  // its index in cellFields or regions.
  CellDataSizeMismatch,
};
const char* problemName(Problem p);

struct Finding {
  Problem problem;
  uint64_t where;       // the tet index, or the vertex index for vertex problems, or field index
  std::string message;  // e.g. "tet 12: vertex 7 repeated"
};

struct ValidationReport {
  std::vector<Finding> findings;      // at most `maxFindings` per problem kind are kept verbatim
  std::array<uint64_t, 10> counts{};  // total count per Problem
  uint64_t count(Problem p) const { return counts[static_cast<size_t>(p)]; }
  bool ok() const;  // no findings at all
};

// Checks everything in Problem. Never fails or throws; tets with out-of-range or repeated indices
// are skipped by the geometric and topological checks.
ValidationReport validate(const TetMesh& mesh, size_t maxFindings = 20);

// ---- Repairs (readers apply them and count them) ----------------------------------------------

// Neither repair reorders or drops tets, so per-tet data needs no update.
// Swaps two indices of every negatively oriented tet; returns how many were swapped.
size_t fixOrientation(TetMesh& mesh);
// Drops vertices that no tet references, renumbering tets and fields consistently (order kept).
// Returns how many were dropped. If `oldToNew` is given it receives the map (UINT32_MAX = dropped).
size_t dropUnreferencedVertices(TetMesh& mesh, std::vector<uint32_t>* oldToNew = nullptr);

// ---- Topology helpers for the codec -----------------------------------------------------------

constexpr uint32_t kNone = 0xFFFFFFFFu;

// Face f of tet t is the triangle opposite corner f, ordered so that its normal points out of t
// (for a positively oriented tet, see signedVolume6). Inline: every link of the decoder's inner
// loop is made of these faces.
inline Tri tetFace(const Tet& t, int f) {
  switch (f) {
    case 0:
      return {t[1], t[2], t[3]};
    case 1:
      return {t[0], t[3], t[2]};
    case 2:
      return {t[0], t[1], t[3]};
    default:
      return {t[0], t[2], t[1]};
  }
}

// Boundary triangles (faces of exactly one tet), oriented outward, in tet order (and in face order
// within a tet).
std::vector<Tri> boundaryTriangles(const TetMesh& mesh);
std::vector<Tri> boundaryTriangles(const std::vector<Tet>& tets, size_t vertexCount);
// The same as flags, one per tet: bit f set when face f (tetFace) is a boundary triangle.
std::vector<uint8_t> boundaryFaceFlags(const std::vector<Tet>& tets, size_t vertexCount);
// The triangles the flags name, in the order of boundaryTriangles(), into `out` (replaced).
void boundaryTrianglesFromFlags(const std::vector<Tet>& tets, const std::vector<uint8_t>& flags,
                                std::vector<Tri>& out);

// Vertex-to-tets incidence in compressed form: the tets of vertex v are
// tetIds[offsets[v] .. offsets[v+1]), in increasing order.
struct Incidence {
  std::vector<uint32_t> offsets;  // vertexCount() + 1 entries
  std::vector<uint32_t> tetIds;
};
Incidence vertexTets(const TetMesh& mesh);

// All edges (a < b), sorted.
std::vector<Edge> edges(const TetMesh& mesh);

// The tet of each of `tris`, which must be boundary triangles as boundaryTrianglesFromFlags()
// gives them (in tet order, each tetFace() of its tet), into `out` (replaced): one pass over the
// tets, as no tet but its own has a boundary face. Triangles that are not in that order stop the
// pass, and `out` is then shorter than `tris`.
void boundaryTetsOf(const std::vector<Tet>& tets, const std::vector<Tri>& tris,
                    std::vector<uint32_t>& out);
// For each tet t and face f, the tet across face f, or kNone on the boundary. A face shared by more
// than two tets (non-manifold) links none of them; `nonManifoldFaces` (if given) receives its
// count.
std::vector<std::array<uint32_t, 4>> faceAdjacency(const TetMesh& mesh,
                                                   uint64_t* nonManifoldFaces = nullptr);

// Connected components of tets that share a vertex. `componentOfTet` (if given) gets each tet's
// component id, numbered 0.. in order of first appearance. Returns the number of components.
size_t connectedComponents(const TetMesh& mesh, std::vector<uint32_t>* componentOfTet = nullptr);

}  // namespace tetspray
