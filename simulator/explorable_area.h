// What a robot could possibly sense: the free cells within lidar range and
// line of sight of some position the robot can drive to from its start. SLAM
// maps such as Intel hold free cells no robot can see (beams through windows,
// smeared clutter); coverage of this area tells exploration failures apart
// from map artefacts.
#pragma once

#include <cstdint>
#include <vector>

#include "simulator/ground_truth_map.h"
#include "simulator/lidar.h"

namespace rendezvous {

struct ExplorableAreaOptions {
  double robot_radius_m = 0.105;
  double sample_spacing_m = 1.0;  // Lattice of reachable positions the lidar is cast from.
  LidarOptions lidar;
};

// Per ground-truth cell (flat index), 1 when explorable from `start`.
std::vector<std::uint8_t> ExplorableCells(const GroundTruthMap& map, const Point2& start,
                                          const ExplorableAreaOptions& options);

}  // namespace rendezvous
