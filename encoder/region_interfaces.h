// Region interfaces in the simplifier (issue 12). The faces between tets of different regions
// (material ids, subdomains) form internal surfaces, which users look at as much as the boundary:
// the physics happens there. They are kept like the boundary:
//  - a vertex on an interface moves only along it: onto a neighbour across an edge that has tets
//    of every region the vertex touches (so on a junction of three regions, along the junction);
//  - no collapse removes the last tets of a region;
//  - in default mode the interface faces join the boundary's in the error quadrics, so a collapse
//    that moves an interface costs what moving the boundary as far would (collapse_cost.h).
// Every tet keeps its region through the collapses (a half-edge collapse only renames a vertex of
// the tets it keeps), so every level's tets carry the labels of input tets.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/mesh.h"
#include "encoder/collapse_mesh.h"

namespace tetspray {

// One class per distinct combination of labels over all region sets (0, 1, ... in order of first
// appearance); empty when there are no region sets or all tets share one class.
std::vector<uint32_t> regionClasses(const std::vector<CellLabels>& regions, size_t tetCount);

// The faces shared by two tets of different classes, each once, oriented outward from the tet of
// the lower class (tetFace()), so that the interface between two classes is oriented consistently
// and its dihedral angles can be told from its normals (FeatureEdges). Empty when tetClass is.
std::vector<Tri> interfaceFaces(const std::vector<Tet>& tets,
                                const std::vector<uint32_t>& tetClass);

class RegionInterfaces {
 public:
  // tetClass: one class per tet of the mesh the CollapseMesh was made from, or empty (no
  // interfaces: everything is allowed).
  RegionInterfaces(const CollapseMesh& mesh, std::vector<uint32_t> tetClass);

  // v2 may collapse onto its neighbour v1 as far as the interfaces go (see the top of the file).
  bool allows(uint32_t v2, uint32_t v1) const;
  // Called just before the collapse of v2 onto v1 is performed: counts the tets it removes.
  void collapsing(uint32_t v2, uint32_t v1);

  // What the collapse costs read of the interfaces (collapse_cost.h):
  // Whether the mesh has interfaces at all (two classes or more).
  bool any() const { return !tetClass_.empty(); }
  // Whether v's tets belong to two classes or more (v lies on an interface).
  bool onInterface(uint32_t v) const;
  // The faces through v that two tets of different classes share (their corners in no
  // particular orientation).
  void facesThrough(uint32_t v, std::vector<Tri>& out) const;
  // The interface faces of the mesh as it is, each once (corners in no particular orientation).
  void currentFaces(std::vector<Tri>& out) const;
  // The fins the collapse of v2 onto v1 removes: a tet (v1, v2, a, b) around the edge whose
  // faces opposite v1 and opposite v2 both lie on an interface, between it and two tets of one
  // other class. The collapse glues those two tets together, so the interface loses both faces,
  // however far a and b reach, while a quadric at v1 sees v2's planes pass close to it. One
  // (a, b) per fin.
  void finsRemoved(uint32_t v2, uint32_t v1, std::vector<std::array<uint32_t, 2>>& out) const;

 private:
  const CollapseMesh& mesh_;
  std::vector<uint32_t> tetClass_;
  std::vector<uint64_t> alive_;  // tets per class
  // Scratch: (class, tets of v2's star, tets around the edge) per class seen.
  struct Count {
    uint32_t cls;
    uint32_t star, ring;
  };
  mutable std::vector<Count> counts_;

  // The tet of v's star other than t that has the corners a and b as well (across the face
  // (v, a, b) of t), or kNone at the boundary.
  uint32_t across(uint32_t v, uint32_t t, uint32_t a, uint32_t b) const;
};

}  // namespace tetspray
