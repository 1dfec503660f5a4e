// The world of a multi-process deployment, stepped by the simulator process
// (apps/sim_command.cpp) at a chosen real-time factor: ground truth, robot
// motion under the agents' commands, lidar, the radio (links, clusters, the
// relative-pose measurement at each meeting) and the run's metrics. The
// agents are other processes; what they would see and what they command
// pass through the values here. Transport-free and deterministic given the
// commands.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "agent/team_messages.h"
#include "simulator/batch_run.h"
#include "simulator/cluster_tracker.h"
#include "simulator/coverage_tracker.h"
#include "simulator/ground_truth_map.h"
#include "simulator/oracle_meeting.h"
#include "simulator/robot_motion.h"
#include "simulator/run_config.h"

namespace rendezvous {

class LiveWorld {
 public:
  // Places the robots as a batch run of `config` would (same seed, same
  // starts). Throws InputError when they cannot be placed.
  LiveWorld(const RunConfig& config, const GroundTruthMap& map);

  int robot_count() const { return static_cast<int>(robots_.size()); }
  double time_s() const { return step_ * config_.simulation.step_s; }
  long step() const { return step_; }
  bool scan_due() const { return step_ % scan_every_ == 0; }
  bool links_due() const { return step_ % link_every_ == 0; }

  // Robot `robot`'s odometry: its pose in its own map frame (its start).
  StampedPose Odometry(int robot) const;
  // A lidar scan from robot `robot`'s true pose, with its odometry pose;
  // also recorded for the run's coverage.
  StampedScan Scan(int robot);
  // Recomputes links and clusters (robots with present[i] false, e.g.
  // crashed, have no links) and measures each new meeting.
  LinkState UpdateLinks(const std::vector<bool>& present);
  // Advances one step: robot i drives with commands[i] when moving[i].
  void Step(const std::vector<VelocityCommand>& commands, const std::vector<bool>& moving);

  const ClusterTracker& clusters() const { return tracker_; }
  // Whether every present robot is in one cluster (at least two present).
  bool AllPresentMet(const std::vector<bool>& present) const;
  void MarkFinished(int robot);
  // The run so far as batch mode reports it (leaders are the caller's).
  RunOutcome Outcome(const std::string& end_reason) const;

 private:
  struct Robot {
    Pose2 world_pose;
    RobotOutcome outcome;
  };
  const RunConfig config_;
  const GroundTruthMap& map_;
  std::mt19937_64 noise_rng_;
  std::mt19937_64 meeting_rng_;
  RobotMotion motion_;
  std::vector<Robot> robots_;
  std::optional<OracleMeeting> oracle_;
  std::optional<CoverageTracker> coverage_;  // Set once the starts are known.
  OccupancyMap sensed_;  // Every scan, in the world frame: the team's union map.
  ClusterTracker tracker_;
  std::vector<Meeting> meetings_;
  std::uint32_t epoch_ = 0;
  std::vector<std::pair<double, double>> coverage_series_;
  long step_ = 0;
  long scan_every_, link_every_, trajectory_every_, coverage_every_;
};

}  // namespace rendezvous
