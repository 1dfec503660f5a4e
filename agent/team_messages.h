// What a robot of a team hears and says besides its own sensors, as plain
// values: the simulator's link state (who hears whom, and the relative-pose
// measurements taken when clusters met) and what teammates send (poses,
// scans, map snapshots, status). The DDS adapter (transport/wire.h) maps each
// 1:1 to an IDL type; no transport type appears here.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include "agent/explorer.h"
#include "agent/laser_scan.h"
#include "common/geometry.h"

namespace rendezvous {

// Two clusters met through robots a and b at link-state `epoch`.
struct Meeting {
  std::uint32_t epoch = 0;
  int a = -1;
  int b = -1;
  Pose2 b_in_a_body;  // Measured, with noise.
  Pose2 a_odom;       // a's pose in a's map frame at that moment.
  Pose2 b_odom;       // b's pose in b's map frame.
};

struct LinkState {
  std::uint32_t epoch = 0;  // Grows by one per published state.
  double time_s = 0.0;
  std::vector<std::pair<int, int>> links;
  // The lowest id of each robot's cluster.
  std::vector<int> cluster_of;
  // Every meeting so far between robots that are now in one cluster.
  std::vector<Meeting> meetings;
  // The robots out of the world now, in increasing order (the authors'
  // cluster model takes a follower out soon after it joins; see
  // simulator/world/live_world.h): the world neither moves nor scans them.
  std::vector<int> out_of_world;
};

// A robot's pose in its own map frame (odometry, or what it tells followers).
struct StampedPose {
  int robot_id = -1;
  double time_s = 0.0;
  Pose2 pose;
};

// A scan with the pose (robot's map frame) it was taken at; `following` is
// the leader the robot follows (-1: none), who integrates it.
struct StampedScan {
  int robot_id = -1;
  double time_s = 0.0;
  Pose2 pose;
  LaserScan scan;
  int following = -1;
};

// What a robot knows, sent to the robots it has just met (epoch: the
// meeting's). The trace is absent for strategies that keep none (FBE).
struct MapSnapshot {
  int robot_id = -1;
  double time_s = 0.0;
  std::uint32_t epoch = 0;
  OccupancyMap map;
  std::optional<SharedTrace> trace;
};

// How often an agent tells its cluster (and the simulator) its status.
inline constexpr double kStatusPeriod_s = 0.5;

enum class AgentState : std::uint8_t { kStarting, kExploring, kFollowing, kFinished };

struct AgentStatus {
  int robot_id = -1;
  double time_s = 0.0;
  AgentState state = AgentState::kStarting;
  int leader = -1;
  std::uint64_t term = 0;
  ExplorerStats stats;
  std::uint64_t bytes_sent = 0;
  int merges = 0;  // Teammates' snapshots merged so far.
  // Simulated seconds between consecutive control steps; how long one step
  // kept the agent from the next (its wall time at the requested speed,
  // deployment agents); and the time it coasted while merging
  // (agent/agent_node.h).
  double control_gap_max_s = 0.0;
  double control_gap_p99_s = 0.0;
  double control_stall_max_s = 0.0;
  double control_stall_p99_s = 0.0;
  double control_stall_merging_max_s = 0.0;  // The longest while a merge was under way.
  double coasting_s = 0.0;
  // From a leader only: its frames of its cluster mates (map frame in its
  // map frame), matched against its map (the cluster's). Its followers take
  // them, so that both ends of a link use one transform.
  std::vector<std::pair<int, Pose2>> mate_frames;
};

// What a robot says to its cluster. A new kind of message is a struct
// here and an alternative of this variant, its wire conversion and topic
// (transport/wire.h, transport/topics.h, transport/team_topics.h) and its
// handling in the agent (AgentNode::Handle, TeamAgent).
//  - StampedPose: every control step, to the cluster (best effort);
//  - StampedScan: a follower's scans, to the leader it follows (scan.following);
//  - AgentStatus: twice a second, to the cluster (and the simulator);
//  - MapSnapshot: at a meeting, to the cluster, reliably.
using TeamMessage = std::variant<StampedPose, StampedScan, AgentStatus, std::shared_ptr<const MapSnapshot>>;

// When `message` was sent (its stamp).
inline double SentAt(const TeamMessage& message) {
  struct Stamp {
    double operator()(const StampedPose& pose) const { return pose.time_s; }
    double operator()(const StampedScan& scan) const { return scan.time_s; }
    double operator()(const AgentStatus& status) const { return status.time_s; }
    double operator()(const std::shared_ptr<const MapSnapshot>& snapshot) const { return snapshot->time_s; }
  };
  return std::visit(Stamp{}, message);
}

}  // namespace rendezvous
