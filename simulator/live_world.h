// The simulated world: ground truth, robot motion under the agents'
// commands, lidar, the radio (links, clusters, the relative-pose measurement
// at each meeting) and the run's metrics. The deployment's simulator process
// (deployment/sim_process.cpp) steps it at a chosen real-time factor for agents in
// other processes; batch mode (simulator/batch_run.cpp) steps it as fast as
// it can for agents in-process (simulator/team.h). What the agents see and
// command passes through the values here. Transport-free and deterministic
// given the commands.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "agent/team_messages.h"
#include "simulator/cluster_tracker.h"
#include "simulator/coverage_tracker.h"
#include "simulator/ground_truth_map.h"
#include "simulator/oracle_meeting.h"
#include "simulator/robot_motion.h"
#include "simulator/run_config.h"
#include "simulator/run_result.h"
#include "simulator/world_analyses.h"
#include "common/timing_stats.h"

namespace rendezvous {

// Where coverage (the known area) comes from: every scan, integrated into a
// world-frame map here (agents in other processes), or the agents' own maps
// as they integrate their scans (agents in-process: RecordAgentMap, which
// saves a second integration of every scan).
enum class CoverageSource { kScans, kAgentMaps };

class LiveWorld {
 public:
  // Places the robots for `config`'s seed (the same starts in batch mode and
  // a deployment). Throws InputError when they cannot be placed. `timing`
  // (optional) gets the lidar, coverage and one-off analyses; `analyses`
  // (optional) shares those with other runs on `map`.
  LiveWorld(const RunConfig& config, const GroundTruthMap& map, CoverageSource coverage = CoverageSource::kScans,
            TimingStats* timing = nullptr, WorldAnalyses* analyses = nullptr);

  int robot_count() const { return static_cast<int>(robots_.size()); }
  const RunConfig& config() const { return config_; }
  double time_s() const { return step_ * config_.simulation.step_s; }
  long step() const { return step_; }
  bool scan_due() const { return step_ % scan_every_ == 0; }
  bool links_due() const { return step_ % link_every_ == 0; }

  // Robot `robot`'s odometry: its pose in its own map frame (its start).
  StampedPose Odometry(int robot) const;
  // A lidar scan from robot `robot`'s true pose, with its odometry pose;
  // recorded for the run's coverage with CoverageSource::kScans.
  StampedScan Scan(int robot);
  // With CoverageSource::kAgentMaps: `robot`'s own map (in its start frame)
  // changed by `changes` when it integrated its scan.
  void RecordAgentMap(int robot, const OccupancyMap& map, const std::vector<CellClassChange>& changes);
  // Robot `robot`'s start: the origin of its map frame, in the world.
  const Pose2& start(int robot) const { return robots_[robot].outcome.start; }
  double coverage() const { return coverage_->coverage(); }
  // Recomputes links and clusters (robots with present[i] false, e.g.
  // crashed, have no links) and measures each new meeting.
  LinkState UpdateLinks(const std::vector<bool>& present);
  // ClusterModel::kAuthors: whether `robot` has left the world (a follower
  // for follower_vanish_s): it neither moves nor scans any more.
  bool Vanished(int robot) const;
  // Advances one step: robot i drives with commands[i] when moving[i] (and
  // it has not vanished).
  void Step(const std::vector<VelocityCommand>& commands, const std::vector<bool>& moving);

  const ClusterTracker& clusters() const { return tracker_; }
  // Whether every present robot is in one cluster (at least two present).
  bool AllPresentMet(const std::vector<bool>& present) const;
  void MarkFinished(int robot);
  // The run so far as batch mode reports it (leaders are the caller's).
  RunOutcome Outcome(EndReason end_reason) const;

 private:
  struct Robot {
    Pose2 world_pose;
    RobotOutcome outcome;
  };
  const RunConfig config_;
  const GroundTruthMap& map_;
  const CoverageSource coverage_source_;
  TimingStats* const timing_;
  std::mt19937_64 noise_rng_;
  std::mt19937_64 meeting_rng_;
  RobotMotion motion_;
  std::vector<Robot> robots_;
  std::optional<OracleMeeting> oracle_;
  std::optional<CoverageTracker> coverage_;  // Set once the starts are known.
  OccupancyMap sensed_;  // Every scan, in the world frame: the team's union map.
  ClusterTracker tracker_;
  std::vector<Meeting> meetings_;
  std::vector<std::optional<double>> follower_since_s_;  // Per robot: a follower since (kAuthors).
  std::uint32_t epoch_ = 0;
  std::vector<std::pair<double, double>> coverage_series_;
  long step_ = 0;
  long scan_every_, link_every_, trajectory_every_, coverage_every_;
};

}  // namespace rendezvous
