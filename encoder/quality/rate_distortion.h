// The rate-distortion curve of a stream against the mesh it was made from: for every level, the
// bytes a decoder needs to reach it and how far its boundary surface and volume are from the
// input's, and, for every region label set of the stream, how far its interface surface is from
// the input's (interface_quality.h). The stream is fed to the decoder (its public API only) one
// byte at a time, so the byte count of a level is exactly the length of the shortest prefix that
// decodes it. Levels decode to positions on the stream's quantized grid, mapped back to the input's
// coordinates.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "decoder/mesh.h"
#include "encoder/quality/interface_quality.h"
#include "encoder/quality/surface_distance.h"

namespace tetspray::quality {

struct LevelQuality {
  uint32_t level = 0;
  uint64_t bytes = 0;        // stream prefix that decodes this level
  double streamPercent = 0;  // bytes, % of the whole stream
  uint64_t vertices = 0, tets = 0, boundaryTriangles = 0;
  // Distances between the level's boundary and the input's, % of the input's bbox diagonal.
  double hausdorff = 0, rms = 0;
  double toInput = 0, fromInput = 0;  // one-sided Hausdorff: level -> input, input -> level
  double hausdorffBound = 0;          // the true Hausdorff distance is at most this
  // Where the Hausdorff distance was found (input coordinates): on the level's boundary (the
  // level is that far from the input there) or on the input's (the input is that far from it).
  glm::dvec3 worstPoint{0.0};
  bool worstOnLevel = true;
  double volumeDifference = 0;  // |V_level - V_input| / V_input, in %
  uint64_t queries = 0;  // distance queries of both directions (0: the previous level's boundary)
  uint64_t splits = 0;   // patches split by the refinement, both directions
  // One per region set of the stream, in its order (empty without sets); withinBoundary set.
  std::vector<InterfaceQuality> interfaces;
  bool interfacesWithinBoundary = true;  // every set's
  double interfaceAllowance = 0;  // the boundary's error, % (boundaryAllowance()); 0 without sets
};

struct RateDistortion {
  uint64_t streamBytes = 0;
  double diagonal = 0, inputVolume = 0;
  uint64_t inputVertices = 0, inputTets = 0, inputBoundaryTriangles = 0;
  double quantizationFloor = 0;  // % of the diagonal (interface_quality.h)
  // The stream's region sets and the input's interface triangles for each.
  std::vector<std::string> regionSets;
  std::vector<uint64_t> inputInterfaceTriangles;
  std::vector<LevelQuality> levels;
};

struct QualityOptions {
  DistanceOptions distance;
  // Called as each level is measured, with the number of levels the stream has.
  std::function<void(const LevelQuality&, uint32_t levels)> onLevel;
};

// Throws std::runtime_error if the stream does not decode to its end, the input has no boundary
// or no volume, or lacks a region set the stream has.
RateDistortion rateDistortion(const TetMesh& input, const std::string& stream,
                              const QualityOptions& options);

}  // namespace tetspray::quality
