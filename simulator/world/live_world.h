// The simulated world: ground truth, robot motion under the agents'
// commands, the lidar and the radio (links, clusters, the relative-pose
// measurement at each meeting). It knows nothing of experiments: the
// experiment's referee (simulator/experiment/episode.h) places the robots,
// decides who moves and when a run ends, and measures coverage and the
// outcome. The deployment's simulator process (deployment/sim_process.cpp)
// steps it at a chosen real-time factor for agents in other processes; batch
// mode (simulator/experiment/batch_run.cpp) as fast as it can for agents
// in-process. Transport-free and deterministic given the commands.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "agent/team_messages.h"
#include "common/timing_stats.h"
#include "common/worker_pool.h"
#include "simulator/world/cluster_tracker.h"
#include "simulator/world/ground_truth_map.h"
#include "simulator/world/lidar.h"
#include "simulator/world/robot_motion.h"

namespace rendezvous {

// What the world is made of, besides the map and the starts.
struct WorldOptions {
  std::uint64_t seed = 1;  // Motion and lidar noise, meeting measurements.
  double step_s = 0.1;     // Physics period.
  double scan_rate_hz = 2.0;
  double trajectory_period_s = 1.0;  // Pose sampling of each robot's track.
  RobotOptions robot;
  LidarOptions lidar;
  LinkOptions links;
  double link_period_s = 0.5;  // How often links and clusters are recomputed.
  double relative_pose_noise_m = 0.05;  // Stddev of the meeting measurement, per axis...
  double relative_pose_noise_rad = 0.02;  // ...and of its heading.
};

struct TrajectorySample {
  double time_s;
  Pose2 pose;  // World frame.
};

// Where a robot went.
struct RobotTrack {
  Pose2 start;  // World frame; also the origin of the robot's own map frame.
  double distance_m = 0.0;
  std::vector<TrajectorySample> trajectory;  // Every trajectory_period_s, and the present.
};

// Simulation steps per `period_s` (at least one): something done every
// period_s happens at steps 0, n, 2n, ...
long StepsPer(double period_s, double step_s);

class LiveWorld {
 public:
  // Robot i starts at starts[i] (world frame). `timing` (optional) gets the lidar.
  LiveWorld(const WorldOptions& options, const GroundTruthMap& map, const std::vector<Pose2>& starts,
            TimingStats* timing = nullptr);

  int robot_count() const { return static_cast<int>(robots_.size()); }
  const WorldOptions& options() const { return options_; }
  const GroundTruthMap& map() const { return map_; }
  double time_s() const { return step_ * options_.step_s; }
  long step() const { return step_; }
  bool scan_due() const { return step_ % scan_every_ == 0; }
  bool links_due() const { return step_ % link_every_ == 0; }

  // Robot `robot`'s odometry: its pose in its own map frame (its start).
  StampedPose Odometry(int robot) const;
  // A lidar scan from robot `robot`'s true pose, with its odometry pose.
  StampedScan Scan(int robot);
  // The scans of `robots`, in that order, as Scan one after another gives
  // them; the rays are cast on `pool`'s threads (optional).
  std::vector<StampedScan> Scans(const std::vector<int>& robots, WorkerPool* pool = nullptr);
  // Robot `robot`'s start: the origin of its map frame, in the world.
  const Pose2& start(int robot) const { return robots_[robot].track.start; }
  // Where robot `robot` truly is (world frame): for the referee's metrics, never for agents.
  const Pose2& true_pose(int robot) const { return robots_[robot].world_pose; }
  // Recomputes links and clusters (robots with present[i] false, e.g.
  // crashed, have no links), measures each new meeting and lists the
  // robots out of the world (Vanished), so that their agents know.
  LinkState UpdateLinks(const std::vector<bool>& present);
  // ClusterModel::kAuthors: whether `robot` is out of the world (a follower
  // for follower_vanish_s): it neither moves nor scans. In a batch run that
  // is for good; in the deployment a robot whose cluster splits (a teammate
  // lost) leads its own again and comes back.
  bool Vanished(int robot) const;
  // Advances one step: robot i drives with commands[i] when moving[i] (and
  // it has not vanished).
  void Step(const std::vector<VelocityCommand>& commands, const std::vector<bool>& moving);

  const ClusterTracker& clusters() const { return tracker_; }
  // Whether every present robot is in one cluster (at least two present).
  bool AllPresentMet(const std::vector<bool>& present) const;
  // Robot `robot`'s track up to now (the present pose included).
  RobotTrack Track(int robot) const;

 private:
  struct Robot {
    Pose2 world_pose;
    RobotTrack track;
  };
  const WorldOptions options_;
  const GroundTruthMap& map_;
  TimingStats* const timing_;
  std::mt19937_64 noise_rng_;
  std::mt19937_64 meeting_rng_;
  RobotMotion motion_;
  std::vector<Robot> robots_;
  ClusterTracker tracker_;
  std::vector<Meeting> meetings_;
  std::vector<std::optional<double>> follower_since_s_;  // Per robot: a follower since (kAuthors).
  std::uint32_t epoch_ = 0;
  long step_ = 0;
  long scan_every_, link_every_, trajectory_every_;
};

}  // namespace rendezvous
