// The oracle meeting time, for scale: with the true map and every start
// known, the earliest time all robots could stand at one place, each driving
// its shortest collision-free path at full speed (the best meeting point for
// the slowest robot). The real team, which knows neither, is judged by
// t / t_oracle.
#pragma once

#include <optional>
#include <vector>

#include "common/worker_pool.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

struct OracleMeeting {
  double time_s;
  Point2 place;
};

// nullopt when no place is reachable by all robots. Each robot's path is
// its shortest over the cells its disc fits on (8-connected, no corner
// cutting); among equally good places the lowest cell index. The robots'
// searches run on `pool` when given; the answer is the same for any count.
std::optional<OracleMeeting> ComputeOracleMeeting(const GroundTruthMap& map, const std::vector<Point2>& starts,
                                                  double robot_radius_m, double speed_mps, WorkerPool* pool = nullptr);

}  // namespace rendezvous
