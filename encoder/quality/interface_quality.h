// Region interfaces in the rate-distortion tool (issue 12): for every region label set of the
// stream, each level's interface surface (the faces between two tets whose labels in that set
// differ) against the input's for the same set, measured like the boundary (percentDistance()),
// and whether it stays within the boundary's error at that level (withinBoundaryError()).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "decoder/format.h"
#include "decoder/mesh.h"
#include "encoder/quality/surface.h"
#include "encoder/quality/surface_distance.h"
#include "encoder/quality/triangle_bvh.h"

namespace tetspray::quality {

struct InterfaceQuality {
  std::string set;         // the region set's name
  uint64_t triangles = 0;  // the level's interface triangles
  // False when exactly one of the level and the input has interface triangles for this set (the
  // level lost its interface, typically): there is no distance, `distance` holds NaNs.
  bool measured = true;
  PercentDistance distance;    // both empty: all zero (the surfaces are the same)
  bool withinBoundary = true;  // see withinBoundaryError()
};

// The input's interface surface of one region set of the stream.
struct InterfaceReference {
  std::string set;
  Surface surface;
  std::unique_ptr<TriangleBvh> bvh;  // over `surface` (by reference); null when it is empty
};

// One reference per region set the stream names, in the stream's order, from the input's set of
// the same name. Throws std::runtime_error naming the set if the input has no such set.
std::vector<InterfaceReference> interfaceReferences(const TetMesh& input,
                                                    const std::vector<std::string>& streamSets);

// The largest distance a vertex moves onto the stream's grid: half a grid step along every axis
// (the encoder rounds to the nearest grid point). The last level, which has the input's tets on
// the grid, is this close to the input, boundary and interfaces alike; no level can do better in
// general. In the input's units.
double quantizationFloor(const format::Header& header);

// The boundary's error at a level as withinBoundaryError() allows it, all in % of the diagonal:
// min(its upper bound, its distance found * (1 + the refinement's tolerance)) + 2 floors.
//  - Found distances are sampled, up to the refinement's tolerance below the truth where it
//    converged (the bound is then within that tolerance): the interface may exceed the boundary's
//    found distance by that much before it is farther beyond the sampling noise.
//  - Not the bound alone: where the refinement stopped on its query budget the bound is loose.
//    Flat faces at distance 0 keep bounds of 0.3 % of the diagonal (the two-region box with a
//    bent interface at its exact levels), which would pass interfaces up to 400 floors away as
//    within the error of an exact boundary. The verdict thus compares the figures the table
//    shows, the boundary's with the tolerance the refinement certifies.
//  - 2 floors: the simplifier's error is that of the level at the input's positions (half-edge
//    collapses keep them); the grid then moves every vertex by at most a floor, which changes a
//    surface's Hausdorff distance by at most a floor (every point of a triangle moves by at most
//    what its corners do). Interface and boundary errors equal before the grid may thus differ by
//    2 floors after it: a flat box's boundary on grid planes stays exact while its interface at
//    x = 1, between two planes, is a floor away at every level (the last level is at most a floor
//    away from the input, boundary and interfaces alike). max(boundary, floor) would call such a
//    level's interface outside the boundary's error by less than the grid's own error.
double boundaryAllowance(double boundaryPercent, double boundaryBoundPercent, double tolerance,
                         double floorPercent);
// Whether an interface is within the boundary's error at a level: it has a distance, at most
// `allowance` (boundaryAllowance()).
bool withinBoundaryError(const InterfaceQuality& q, double allowance);

// Measures the interfaces of successive levels; a set whose interface is the same as at the
// previous level keeps that level's distances (as the boundary does, rate_distortion.cpp).
class InterfaceMeasurer {
 public:
  InterfaceMeasurer(const std::vector<InterfaceReference>& refs, const DistanceOptions& options,
                    double diagonal);
  // level.regions: the stream's sets, in its order (Decoder::toMesh()).
  std::vector<InterfaceQuality> measure(const TetMesh& level);

 private:
  InterfaceQuality measureSet(size_t set, const Surface& s) const;

  const std::vector<InterfaceReference>& refs_;
  const DistanceOptions& options_;
  double diagonal_;
  std::vector<std::vector<std::array<double, 9>>> previousKey_;
  std::vector<InterfaceQuality> previous_;
};

}  // namespace tetspray::quality
