// What turns independent robots into a team: the simulator's link state
// (within range and line of sight, multi-hop clusters), consensus leader
// election over the in-process bus, and what happens when clusters meet: a
// noisy relative-pose measurement gives the transform between the robots'
// map frames and the clusters merge their maps and exploration traces. The
// leader of a cluster explores; the others follow it.
#pragma once

#include <optional>
#include <random>
#include <string>
#include <vector>

#include "agent/explorer.h"
#include "agent/leader_election.h"
#include "simulator/cluster_tracker.h"
#include "simulator/communication_links.h"
#include "simulator/ground_truth_map.h"
#include "simulator/message_bus.h"

namespace rendezvous {

struct TeamOptions {
  LinkOptions links;
  double link_period_s = 0.5;           // How often the simulator recomputes links.
  double follow_distance_m = 1.0;       // Chain spacing behind the leader, per follower.
  double relative_pose_noise_m = 0.05;  // Stddev of the meeting measurement, per axis...
  double relative_pose_noise_rad = 0.02;  // ...and of its heading.
  BusOptions bus;
  LeaderElectionOptions election;
};

// One robot as the team sees it; the batch runner owns it.
struct TeamMember {
  Explorer* explorer;
  Pose2 world_pose;  // Ground truth: only the simulator's link and measurement models read it.
  Pose2 map_frame;   // The member's map frame in the world (ground truth).
  Pose2 local_pose() const { return map_frame.inverse() * world_pose; }
};

class Team {
 public:
  Team(int robot_count, const TeamOptions& options, std::uint64_t seed);

  // Recomputes links and clusters at `time_s`; clusters that met merge maps
  // and traces. Records cluster events and t_i.
  void UpdateLinks(double time_s, const GroundTruthMap& map, std::vector<TeamMember>& members);
  // Runs every member's election for one step over the bus.
  void TickElections(double time_s);

  // The command for `robot`: its explorer's step when it leads (or has no
  // leader), following its leader otherwise.
  VelocityCommand Command(int robot, double time_s, std::vector<TeamMember>& members);

  const std::vector<std::vector<int>>& clusters() const { return tracker_.clusters(); }
  int largest_cluster_size() const { return tracker_.largest_cluster_size(); }
  // t_i: the first time the largest cluster had i + 1 robots (nullopt: never).
  const std::vector<std::optional<double>>& cluster_times_s() const { return tracker_.cluster_times_s(); }
  const std::vector<ClusterEvent>& events() const { return tracker_.events(); }
  std::optional<int> leader_of(int robot) const { return elections_[robot].leader(); }
  // The leader `robot` follows now: elected, in its cluster, and with both
  // map frames known to each other. nullopt when `robot` explores itself.
  std::optional<int> FollowedLeader(int robot) const;
  // Followers keep sensing into the cluster map, the one their leader
  // explores with: a follower's scan (taken at `local_pose` in its own map
  // frame) is integrated into its leader's map too. Returns the leader and
  // its map's changes; nullopt when `robot` follows no one.
  std::optional<std::pair<int, std::vector<CellClassChange>>> ShareScan(int robot, const Pose2& local_pose,
                                                                        const LaserScan& scan,
                                                                        std::vector<TeamMember>& members) const;

 private:
  // a and b met; `previous_clusters` are the clusters before the meeting.
  void Meet(int a, int b, const std::vector<std::vector<int>>& previous_clusters, std::vector<TeamMember>& members);
  void CloseFrames(const std::vector<int>& cluster);

  const TeamOptions options_;
  std::mt19937_64 rng_;
  InProcessBus<ElectionMessage> bus_;
  std::vector<LeaderElection> elections_;
  ClusterTracker tracker_;
  // frames_[a][b]: b's map frame in a's, once a has learned it.
  std::vector<std::vector<std::optional<Pose2>>> frames_;
};

}  // namespace rendezvous
