// The oracle meeting time, for scale: with the true map and every start
// known, the earliest time all robots could stand at one place, each driving
// its shortest collision-free path at full speed (the best meeting point for
// the slowest robot). The real team, which knows neither, is judged by
// t / t_oracle.
#pragma once

#include <optional>
#include <vector>

#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

struct OracleMeeting {
  double time_s;
  Point2 place;
};

// nullopt when no place is reachable by all robots.
std::optional<OracleMeeting> ComputeOracleMeeting(const GroundTruthMap& map, const std::vector<Point2>& starts,
                                                  double robot_radius_m, double speed_mps);

}  // namespace rendezvous
