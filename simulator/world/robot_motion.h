// Differential-drive motion on the ground truth: the commanded velocities are
// clipped to the robot's limits, perturbed by actuation noise and integrated;
// a step that would put the robot's disc on a non-free cell is not taken.
#pragma once

#include <random>
#include <vector>

#include "common/geometry.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

struct RobotOptions {
  double radius_m = 0.105;
  double max_speed_mps = 0.3;
  double max_turn_rate_rps = 1.5;
  double speed_noise_fraction = 0.05;  // Stddev of the actual/commanded speed ratio.
  double turn_noise_fraction = 0.05;
};

// A disc on the ground truth: whether it fits at a position without
// overlapping any blocking cell.
class DiscFootprint {
 public:
  DiscFootprint(const GroundTruthMap& map, double radius_m);
  bool FitsAt(const Point2& position) const;

 private:
  const GroundTruthMap& map_;
  const double radius_m_;
  std::vector<CellIndex> offsets_;  // Cells a disc of radius_m may touch.
};

class RobotMotion {
 public:
  RobotMotion(const GroundTruthMap& map, const RobotOptions& options);

  // Advances `pose` by `dt_s`; returns false when blocked (the pose then only
  // rotates).
  bool Step(const VelocityCommand& command, double dt_s, std::mt19937_64& rng, Pose2* pose) const;

 private:
  const RobotOptions options_;
  const DiscFootprint footprint_;
};

}  // namespace rendezvous
