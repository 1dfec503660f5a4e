// One robot of a team: the robot's explorer and leader election plus what
// it learns over the radio (the simulator's link state, teammates' poses,
// scans, map snapshots and status). Transport-free: AgentNode
// (agent/agent_node.h) drives it in both modes.
//
// Team mechanics:
//  - A robot hears only the robots of its current cluster.
//  - Frames: every meeting's measurement links two robots' map frames; a
//    robot knows a teammate's frame when a chain of meetings inside its
//    cluster connects them. A leader sends its frames of its mates in its
//    status, and its followers take them.
//  - On a meeting (a, b), each member of a's cluster as it was before merges
//    b's snapshot (map and trace as b had them at the meeting), and the
//    other way round. a and b send their snapshots at once, before merging
//    anything of that meeting.
//  - The elected leader explores; followers line up behind it by id
//    (follow_distance_m apart), and their scans go into the leader's map.
//    The leader waits for a follower that has fallen behind. After a split
//    they regroup for up to regroup_timeout_s: a follower that lost its
//    leader heads for where it was last heard of, and the leader stops for
//    the followers it lost.
//  - A robot stops when it or its leader has run out of frontiers.
//
// Threads: the election (OnElection, TickElection, leader, term) may run in
// a thread of its own; everything else is called from one thread at a time
// (agent/agent_node.h hands the agent to a merge thread while it merges).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "agent/explorer.h"
#include "agent/frame_matcher.h"
#include "agent/leader_election.h"
#include "agent/team_messages.h"

namespace rendezvous {

struct TeamAgentOptions {
  int robot_count = 1;
  std::string method = "fbr";
  ExplorerOptions exploration;
  LeaderElectionOptions election;
  double follow_distance_m = 1.0;
  // A leader stops driving (it may still turn) while a follower is farther
  // than its place in the line plus this margin, for at most
  // max_wait_for_followers_s at a time: followers are no faster than their
  // leader and would otherwise drop out of range. 0 disables waiting.
  double wait_for_followers_m = 1.2;
  double max_wait_for_followers_s = 10.0;
  // After a split, for at most this long: a follower that lost its leader
  // heads for where the leader was last heard of (until it gets there), and
  // a leader that lost followers stops for them. Most splits
  // are a door frame or corner breaking the line of sight for a few seconds.
  double regroup_timeout_s = 30.0;
  // The meeting's relative-pose measurement fixes a teammate's frame only
  // roughly (a small rotation error moves far cells by metres), so it is
  // corrected by matching what the teammate saw against this robot's map
  // (agent/frame_matcher.h): the teammate's occupied cells near where the
  // meeting took place at every merge, and a follower's scan every this
  // many seconds while it follows (the leader draws those scans into its
  // map). 0: the measurement alone.
  double frame_match_period_s = 5.0;
  FrameMatchOptions frame_match;
  // At a merge the transform can be off by more (the frame may come from a
  // meeting far from here), so the search goes this far.
  double merge_match_search_m = 0.5;
  // The authors' cluster model (ClusterModel::kAuthors): a robot keeps
  // navigating on its own map; at a merge it takes the teammate's trace and,
  // for FBR, inherits its frontiers (Explorer::InheritFrontiers); followers'
  // scans are not drawn into the leader's map.
  bool leader_keeps_own_map = false;
};

// A follower's place in the line behind `leader`: 0 for the lowest id of
// `cluster` other than the leader.
int FollowRank(const std::vector<int>& cluster, int leader, int robot);

class TeamAgent {
 public:
  TeamAgent(int self_id, const TeamAgentOptions& options, TimingStats* timing = nullptr);

  int id() const { return self_id_; }
  // The robot's own lidar; returns its map's class changes.
  std::vector<CellClassChange> OnScan(const StampedScan& scan);
  // A new link state (older or repeated ones are ignored). Returns this
  // robot's snapshot when it took part in a new meeting: send it now.
  std::optional<MapSnapshot> OnLinkState(const LinkState& state);
  // Whether a meeting's snapshot and the teammate's frame are both here:
  // RunMerges would merge it. The merges are the slow part (frame matching,
  // the map, costmap and frontiers): AgentNode runs them off its control loop.
  bool MergeDue() const;
  void RunMerges();
  void OnElection(const ElectionMessage& message, double time_s);
  void OnPeerPose(const StampedPose& pose);
  void OnPeerScan(const StampedScan& scan);
  void OnPeerStatus(const AgentStatus& status);
  // Shared, not copied: in batch mode one snapshot reaches the whole cluster.
  void OnPeerSnapshot(std::shared_ptr<const MapSnapshot> snapshot);

  // Advances the election to `time_s`; returns the messages to broadcast to
  // the cluster. Times passed to OnElection and TickElection must not decrease.
  std::vector<ElectionMessage> TickElection(double time_s);
  // One control step at `time_s` with the robot at `pose` (its map frame).
  VelocityCommand Step(double time_s, const Pose2& pose);

  // The other members of the robot's cluster: the robots it listens to.
  std::vector<int> ClusterMates() const;
  // The leader this robot follows now: elected, in its cluster, frame known.
  std::optional<int> FollowedLeader() const;
  // `peer`'s map frame in this robot's, when known.
  std::optional<Pose2> FrameOf(int peer) const;
  AgentState state() const { return state_; }
  AgentStatus Status(double time_s, std::uint64_t bytes_sent) const;
  const Explorer& explorer() const { return *explorer_; }
  std::vector<Frontier> RealFrontiers() { return explorer_->RealFrontiers(); }
  std::optional<int> leader() const;  // The elected leader, nullopt while electing.
  std::uint64_t term() const;
  // For inspection when no election thread runs (tests).
  const LeaderElection& election() const { return election_; }
  // Meetings whose snapshot has not arrived yet.
  int pending_merges() const { return static_cast<int>(pending_.size()); }
  // Teammates' snapshots held: until merged, or kept for a later meeting.
  int held_snapshots() const { return static_cast<int>(snapshots_.size()); }
  int merges() const { return merges_; }
  // Teammate frames corrected by matching (see TeamAgentOptions).
  int frame_corrections() const { return frame_corrections_; }

 private:
  void UpdateFrames(const LinkState& state);
  // The real frontiers of a teammate's snapshot, in this robot's map frame.
  std::vector<Frontier> InTheFrameOf(const MapSnapshot& snapshot, const Pose2& peer_frame) const;
  // The transform near `guess` that lays `points` on this robot's map;
  // nullopt when none is clearly better than the guess.
  std::optional<Pose2> MatchOnMap(const std::vector<Point2>& points, const Pose2& guess, double search_m);
  bool InCluster(int robot) const;  // Call with radio_mutex_ held.
  // Whether a robot following this one is farther behind than it should be.
  bool FollowerBehind(const Pose2& pose) const;

  const int self_id_;
  const TeamAgentOptions options_;
  TimingStats* const timing_;
  std::unique_ptr<Explorer> explorer_;
  // Guards election_ and cluster_, which the election thread reads too.
  mutable std::mutex radio_mutex_;
  LeaderElection election_;
  AgentState state_ = AgentState::kStarting;

  std::optional<std::uint32_t> epoch_;  // Of the last link state handled.
  std::vector<int> cluster_ = {};       // Sorted, self included.
  std::map<int, Pose2> frames_;         // Teammates' map frames in this one.
  struct PendingMerge {
    int peer;
    std::uint32_t epoch;
    Point2 peer_at_meeting;  // The peer's position at the meeting, in its map frame.
  };
  std::vector<PendingMerge> pending_;
  bool Mergeable(const PendingMerge& pending) const;
  // Latest received per peer; let go once merged unless a later meeting's.
  std::map<int, std::shared_ptr<const MapSnapshot>> snapshots_;
  std::map<int, StampedPose> peer_poses_;
  std::map<int, AgentState> peer_states_;
  int merges_ = 0;
  int frame_corrections_ = 0;
  std::map<int, double> frame_matched_s_;  // When a follower's scan was last matched.
  std::optional<double> waiting_since_s_;  // Since when the leader waits for a follower.
  std::optional<int> followed_;             // The leader followed at the last step.
  struct LostLeader {
    int id;
    double since_s;
  };
  std::optional<LostLeader> lost_leader_;  // Out of reach since; still sought.
  std::vector<int> followers_;              // Its cluster mates at the last step it led them.
  std::map<int, double> lost_followers_;   // Mates it led that are out of reach, since when.
};

}  // namespace rendezvous
