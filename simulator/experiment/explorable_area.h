// What a robot could possibly sense: the free cells within lidar range and
// line of sight of some position the robot can drive to from its start. SLAM
// maps such as Intel hold free cells no robot can see (beams through windows,
// smeared clutter); coverage of this area tells exploration failures apart
// from map artefacts.
#pragma once

#include <cstdint>
#include <vector>

#include "simulator/world/ground_truth_map.h"
#include "simulator/world/lidar.h"

namespace rendezvous {

struct ExplorableAreaOptions {
  double robot_radius_m = 0.105;
  double sample_spacing_m = 1.0;  // Lattice of reachable positions the lidar is cast from.
  LidarOptions lidar;
};

// Per ground-truth cell (flat index), 1 when explorable from `start`.
std::vector<std::uint8_t> ExplorableCells(const GroundTruthMap& map, const Point2& start,
                                          const ExplorableAreaOptions& options);

// The two parts ExplorableCells joins, for callers that share the first
// between starts (WorldAnalyses): per cell, where the robot's centre can
// reach from `start` (`reachable`), and what the lidar sees from the
// lattice positions among those (`explorable`). For a start the robot fits
// on, both are the same for every start in its connected free space.
// ExplorableCells(map, start, options) is `explorable` plus what the lidar
// sees from `start` itself (AddExplorableFrom).
struct ReachableRegion {
  std::vector<std::uint8_t> reachable;
  std::vector<std::uint8_t> explorable;
};
ReachableRegion ExplorableFromLattice(const GroundTruthMap& map, const Point2& start,
                                      const ExplorableAreaOptions& options);
// Marks in `explorable` the free cells the lidar sees from `cell`'s centre.
void AddExplorableFrom(const GroundTruthMap& map, const CellIndex& cell, const ExplorableAreaOptions& options,
                       std::vector<std::uint8_t>* explorable);

}  // namespace rendezvous
