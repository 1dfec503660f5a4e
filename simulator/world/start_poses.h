// Where the robots start: random poses in the largest free component of the
// building, clear of walls, apart and out of each other's sight (so that no
// pair can talk at t = 0), or explicit poses, checked only to be free for the
// robot and connected (a user may place robots in sight on purpose).
#pragma once

#include <random>
#include <string>
#include <vector>

#include "common/geometry.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

struct StartOptions {
  double min_separation_m = 8.0;  // Random starts are at least this far apart...
  double min_clearance_m = 0.35;  // ...this far from any wall...
  bool out_of_sight = true;       // ...and without line of sight to each other.
  std::vector<Pose2> poses;       // Explicit world-frame starts; empty = random.
};

// Throws InputError naming `source` and the key when no valid placement
// exists (an explicit pose off the free space, too many robots for the map).
std::vector<Pose2> ChooseStartPoses(const GroundTruthMap& map, int robot_count,
                                    const StartOptions& options, double robot_radius_m,
                                    std::mt19937_64& rng, const std::string& source);

}  // namespace rendezvous
