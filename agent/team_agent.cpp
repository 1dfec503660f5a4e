#include "agent/team_agent.h"

#include <algorithm>
#include <deque>

#include "agent/exploration_strategy.h"
#include "agent/relative_pose.h"

namespace rendezvous {

int FollowRank(const std::vector<int>& cluster, int leader, int robot) {
  int rank = 0;
  for (const int other : cluster) rank += other != leader && other < robot;
  return rank;
}

TeamAgent::TeamAgent(int self_id, const TeamAgentOptions& options, TimingStats* timing)
    : self_id_(self_id),
      options_(options),
      timing_(timing),
      explorer_(std::make_unique<Explorer>(
          options.exploration,
          MakeExplorationStrategy(options.method, options.exploration.alpha,
                                  options.exploration.virtual_extra_distance_m),
          timing)),
      election_(self_id, options.election),
      cluster_({self_id}) {
  frames_[self_id] = Pose2{};
}

std::vector<CellClassChange> TeamAgent::OnScan(const StampedScan& scan) {
  return explorer_->IntegrateScan(scan.pose, scan.scan);
}

std::optional<MapSnapshot> TeamAgent::OnLinkState(const LinkState& state) {
  if (epoch_ && state.epoch <= *epoch_) return std::nullopt;
  if (self_id_ >= static_cast<int>(state.cluster_of.size())) return std::nullopt;
  const std::set<int> old_cluster(cluster_.begin(), cluster_.end());
  const std::uint32_t last_epoch = epoch_.value_or(0);
  epoch_ = state.epoch;
  {
    std::lock_guard<std::mutex> lock(radio_mutex_);
    cluster_.clear();
    for (int robot = 0; robot < static_cast<int>(state.cluster_of.size()); ++robot) {
      if (state.cluster_of[robot] == state.cluster_of[self_id_]) cluster_.push_back(robot);
    }
  }
  UpdateFrames(state);
  explorer_->SetInWorld(!std::binary_search(state.out_of_world.begin(), state.out_of_world.end(), self_id_));

  // New meetings: each side's old cluster merges the other side's snapshot.
  std::optional<std::uint32_t> snapshot_epoch;
  for (const Meeting& meeting : state.meetings) {
    if (meeting.epoch <= last_epoch) continue;
    for (const auto& [here, there] : {std::pair{meeting.a, meeting.b}, std::pair{meeting.b, meeting.a}}) {
      if (!old_cluster.count(here)) continue;
      if (here == self_id_) snapshot_epoch = std::max(snapshot_epoch.value_or(0), meeting.epoch);
      pending_.push_back({there, meeting.epoch, (there == meeting.b ? meeting.b_odom : meeting.a_odom).position()});
    }
  }
  // A teammate that left the cluster will not send what is still awaited.
  const auto gone = [this](int peer) { return !std::binary_search(cluster_.begin(), cluster_.end(), peer); };
  pending_.erase(std::remove_if(pending_.begin(), pending_.end(),
                                [&gone](const PendingMerge& pending) { return gone(pending.peer); }),
                 pending_.end());
  for (auto it = snapshots_.begin(); it != snapshots_.end();) it = gone(it->first) ? snapshots_.erase(it) : ++it;

  std::optional<MapSnapshot> snapshot;
  if (snapshot_epoch) {
    const std::optional<ExplorationTrace>& trace = explorer_->trace();
    snapshot.emplace(MapSnapshot{self_id_, state.time_s, *snapshot_epoch, explorer_->map().Cropped(),
                                 trace ? std::optional<SharedTrace>(trace->Shared()) : std::nullopt});
  }
  return snapshot;
}

void TeamAgent::UpdateFrames(const LinkState& state) {
  // Breadth-first over the meetings inside this cluster, from this robot.
  std::map<int, std::vector<std::pair<int, Pose2>>> edges;
  for (const Meeting& meeting : state.meetings) {
    const int size = static_cast<int>(state.cluster_of.size());
    if (meeting.a < 0 || meeting.b < 0 || meeting.a >= size || meeting.b >= size) continue;
    if (state.cluster_of[meeting.a] != state.cluster_of[self_id_] ||
        state.cluster_of[meeting.b] != state.cluster_of[self_id_]) {
      continue;
    }
    const Pose2 b_in_a = MapFrameTransform(meeting.a_odom, meeting.b_in_a_body, meeting.b_odom);
    edges[meeting.a].push_back({meeting.b, b_in_a});
    edges[meeting.b].push_back({meeting.a, b_in_a.inverse()});
  }
  // Frames once learned are kept (as in batch mode): meeting again only
  // adds. Matching corrects them (RunMerges, OnPeerScan).
  std::deque<int> queue(1, self_id_);
  std::set<int> seen = {self_id_};
  while (!queue.empty()) {
    const int robot = queue.front();
    queue.pop_front();
    for (const auto& [next, next_in_robot] : edges[robot]) {
      if (!seen.insert(next).second) continue;
      if (!frames_.count(next)) frames_[next] = frames_.at(robot) * next_in_robot;
      queue.push_back(next);
    }
  }
}

std::optional<Pose2> TeamAgent::FrameOf(int peer) const {
  const auto it = frames_.find(peer);
  if (it == frames_.end()) return std::nullopt;
  return it->second;
}

void TeamAgent::OnPeerSnapshot(std::shared_ptr<const MapSnapshot> snapshot) {
  const int peer = snapshot->robot_id;
  if (peer == self_id_ || !std::binary_search(cluster_.begin(), cluster_.end(), peer)) return;
  std::shared_ptr<const MapSnapshot>& held = snapshots_[peer];
  if (held && held->epoch > snapshot->epoch) return;
  held = std::move(snapshot);
}

std::vector<Frontier> TeamAgent::InTheFrameOf(const MapSnapshot& snapshot, const Pose2& peer_frame) const {
  const ExplorerOptions& exploration = options_.exploration;
  std::vector<Frontier> frontiers =
      FrontiersOf(snapshot.map, exploration.min_frontier_length_m, exploration.frontier_length);
  const OccupancyMap& map = explorer_->map();
  for (Frontier& frontier : frontiers) {
    for (CellIndex& cell : frontier.cells) cell = map.CellOf(peer_frame * snapshot.map.CenterOf(cell));
    frontier.centroid = peer_frame * frontier.centroid;
  }
  return frontiers;
}

bool TeamAgent::Mergeable(const PendingMerge& pending) const {
  const auto snapshot = snapshots_.find(pending.peer);
  return snapshot != snapshots_.end() && snapshot->second->epoch >= pending.epoch && FrameOf(pending.peer);
}

bool TeamAgent::MergeDue() const {
  return std::any_of(pending_.begin(), pending_.end(), [this](const PendingMerge& pending) { return Mergeable(pending); });
}

void TeamAgent::RunMerges() {
  for (auto pending = pending_.begin(); pending != pending_.end();) {
    if (!Mergeable(*pending)) {
      ++pending;
      continue;
    }
    const auto snapshot = snapshots_.find(pending->peer);
    const std::optional<Pose2> frame = FrameOf(pending->peer);
    const MapSnapshot& received = *snapshot->second;
    Pose2 peer_frame = *frame;
    if (options_.frame_match_period_s > 0.0) {
      // Where the two robots met, both maps know the place (this one through
      // the robot of its cluster that met the peer, if not itself, which may
      // be hops away by now) and the measurement errs least.
      if (const std::optional<Pose2> better = MatchOnMap(
              OccupiedCellsNear(received.map, pending->peer_at_meeting, 8.0, 400), peer_frame,
              options_.merge_match_search_m)) {
        peer_frame = frames_[pending->peer] = *better;
      }
    }
    if (!options_.leader_keeps_own_map) {
      explorer_->MergeTeammate(received.map, received.trace ? &*received.trace : nullptr, peer_frame);
    } else {
      if (received.trace) explorer_->MergeTeammateTrace(*received.trace, peer_frame);
      // Only with virtual frontiers: the authors inherit when not EXPLORE_LITE (move_controller.py:72).
      if (explorer_->uses_virtual_frontiers()) explorer_->InheritFrontiers(InTheFrameOf(received, peer_frame));
    }
    ++merges_;
    const int peer = pending->peer;
    const std::uint32_t merged_epoch = pending->epoch;
    pending = pending_.erase(pending);
    // Let go of the snapshot once nothing awaits it: no merge with this peer
    // is pending, and no later meeting can use it (its epoch is the one just
    // merged; a later meeting brings a later snapshot).
    if (snapshot->second->epoch == merged_epoch &&
        std::none_of(pending_.begin(), pending_.end(), [peer](const PendingMerge& other) { return other.peer == peer; })) {
      snapshots_.erase(snapshot);
    }
  }
}

bool TeamAgent::InCluster(int robot) const { return std::binary_search(cluster_.begin(), cluster_.end(), robot); }

void TeamAgent::OnElection(const ElectionMessage& message, double time_s) {
  std::lock_guard<std::mutex> lock(radio_mutex_);
  if (!InCluster(message.sender)) return;
  election_.Receive(message, time_s);
}

std::vector<ElectionMessage> TeamAgent::TickElection(double time_s) {
  std::lock_guard<std::mutex> lock(radio_mutex_);
  return election_.Tick(time_s);
}

std::optional<int> TeamAgent::leader() const {
  std::lock_guard<std::mutex> lock(radio_mutex_);
  return election_.leader();
}

std::uint64_t TeamAgent::term() const {
  std::lock_guard<std::mutex> lock(radio_mutex_);
  return election_.term();
}

void TeamAgent::OnPeerPose(const StampedPose& pose) { peer_poses_[pose.robot_id] = pose; }

void TeamAgent::OnPeerStatus(const AgentStatus& status) {
  peer_states_[status.robot_id] = status.state;
  // The leader's frames are matched against the map its goals come from:
  // take them, so that where this robot heads for is where the leader sees
  // it (its own frames are corrected only at merges).
  if (FollowedLeader() != std::optional<int>(status.robot_id)) return;
  const auto own = std::find_if(status.mate_frames.begin(), status.mate_frames.end(),
                                [this](const auto& mate) { return mate.first == self_id_; });
  if (own == status.mate_frames.end()) return;
  const Pose2 leader_frame = own->second.inverse();
  frames_[status.robot_id] = leader_frame;
  for (const auto& [mate, frame] : status.mate_frames) {
    if (mate != self_id_ && InCluster(mate)) frames_[mate] = leader_frame * frame;
  }
}

void TeamAgent::OnPeerScan(const StampedScan& scan) {
  if (scan.following != self_id_ || FollowedLeader() || options_.leader_keeps_own_map) return;
  std::optional<Pose2> frame = FrameOf(scan.robot_id);
  if (!frame || !std::binary_search(cluster_.begin(), cluster_.end(), scan.robot_id)) return;
  if (options_.frame_match_period_s > 0.0) {
    const auto matched = frame_matched_s_.find(scan.robot_id);
    if (matched == frame_matched_s_.end() || scan.time_s - matched->second >= options_.frame_match_period_s) {
      frame_matched_s_[scan.robot_id] = scan.time_s;
      // The scan's points are in the follower's body: match the body's pose.
      if (const std::optional<Pose2> body = MatchOnMap(ScanReturns(scan.scan, 2), *frame * scan.pose,
                                                       options_.frame_match.search_m)) {
        frame = frames_[scan.robot_id] = *body * scan.pose.inverse();
      }
    }
  }
  explorer_->IntegrateScan(*frame * scan.pose, scan.scan);
}

std::optional<Pose2> TeamAgent::MatchOnMap(const std::vector<Point2>& points, const Pose2& guess, double search_m) {
  ScopedTimer timer(timing_, "frame_match");
  FrameMatchOptions options = options_.frame_match;
  options.search_m = search_m;
  const std::optional<FrameMatch> match = MatchPoints(explorer_->map(), points, guess, options);
  if (!match) return std::nullopt;
  ++frame_corrections_;
  return match->transform;
}

std::optional<int> TeamAgent::FollowedLeader() const {
  const std::optional<int> leader = this->leader();
  if (!leader || *leader == self_id_ || !std::binary_search(cluster_.begin(), cluster_.end(), *leader) ||
      !FrameOf(*leader)) {
    return std::nullopt;
  }
  return leader;
}

bool TeamAgent::FollowerBehind(const Pose2& pose) const {
  if (options_.wait_for_followers_m <= 0.0) return false;
  for (const int peer : cluster_) {
    const auto state = peer_states_.find(peer);
    const auto peer_pose = peer_poses_.find(peer);
    const std::optional<Pose2> frame = FrameOf(peer);
    if (peer == self_id_ || state == peer_states_.end() || state->second != AgentState::kFollowing ||
        peer_pose == peer_poses_.end() || !frame) {
      continue;
    }
    const double place_m = options_.follow_distance_m * (FollowRank(cluster_, self_id_, peer) + 1);
    if ((*frame * peer_pose->second.pose.position() - pose.position()).norm() > place_m + options_.wait_for_followers_m) {
      return true;
    }
  }
  return false;
}

std::vector<int> TeamAgent::ClusterMates() const {
  std::vector<int> mates;
  for (const int robot : cluster_) {
    if (robot != self_id_) mates.push_back(robot);
  }
  return mates;
}

VelocityCommand TeamAgent::Step(double time_s, const Pose2& pose) {
  const std::optional<int> leader = FollowedLeader();
  const auto leader_state = leader ? peer_states_.find(*leader) : peer_states_.end();
  if (explorer_->finished() || (leader_state != peer_states_.end() && leader_state->second == AgentState::kFinished)) {
    state_ = AgentState::kFinished;
    return {};
  }
  if (leader) {
    lost_leader_.reset();
    followed_ = leader;
  } else if (followed_ && state_ == AgentState::kFollowing && !lost_leader_) {
    lost_leader_ = LostLeader{*followed_, time_s};
  }
  // A follower that has just lost its leader (out of range or sight) heads
  // for where the leader was last heard of (which the leader waits near):
  // most such splits last a few seconds, at a door.
  if (!leader && lost_leader_ && time_s - lost_leader_->since_s <= options_.regroup_timeout_s) {
    const auto last_pose = peer_poses_.find(lost_leader_->id);
    const std::optional<Pose2> frame = FrameOf(lost_leader_->id);
    if (last_pose != peer_poses_.end() && frame) {
      const Point2 target = *frame * last_pose->second.pose.position();
      // There and still alone: the leader has gone on.
      if ((target - pose.position()).norm() > options_.follow_distance_m + 0.5) {
        return explorer_->Follow(time_s, pose, target, options_.follow_distance_m);
      }
    }
  }
  if (!leader) {
    followed_.reset();
    lost_leader_.reset();
    state_ = AgentState::kExploring;
    // Mates it led at the last step that are out of reach now: they come
    // back to where it was, so it stops for them.
    for (const int robot : followers_) {
      if (!InCluster(robot)) lost_followers_.emplace(robot, time_s);
    }
    // Its cluster mates while it is their elected leader: they follow it
    // (or are about to; their status, every 0.5 s, can come too late to say
    // so when a link flickers at the edge of range).
    followers_.clear();
    if (this->leader() == std::optional<int>(self_id_)) {
      for (const int robot : cluster_) {
        if (robot != self_id_) followers_.push_back(robot);
      }
    }
    for (auto it = lost_followers_.begin(); it != lost_followers_.end();) {
      const bool over = InCluster(it->first) || time_s - it->second > options_.regroup_timeout_s;
      it = over ? lost_followers_.erase(it) : ++it;
    }
    if (!lost_followers_.empty()) {
      explorer_->Hold(time_s, pose);
      return {};
    }
    if (!FollowerBehind(pose)) {
      waiting_since_s_.reset();
    } else if (!waiting_since_s_) {
      waiting_since_s_ = time_s;
    }
    const bool wait = waiting_since_s_ && time_s - *waiting_since_s_ <= options_.max_wait_for_followers_s;
    if (wait) explorer_->Hold(time_s, pose);
    VelocityCommand command = explorer_->Step(time_s, pose);
    if (wait) command.linear_mps = 0.0;
    return command;
  }
  state_ = AgentState::kFollowing;
  followers_.clear();
  lost_followers_.clear();
  const auto leader_pose = peer_poses_.find(*leader);
  if (leader_pose == peer_poses_.end()) return {};  // Wait for where it is.
  const Point2 target = *FrameOf(*leader) * leader_pose->second.pose.position();
  const double distance = options_.follow_distance_m * (FollowRank(cluster_, *leader, self_id_) + 1);
  return explorer_->Follow(time_s, pose, target, distance);
}

AgentStatus TeamAgent::Status(double time_s, std::uint64_t bytes_sent) const {
  AgentStatus status;
  status.robot_id = self_id_;
  status.time_s = time_s;
  status.state = state_;
  {
    std::lock_guard<std::mutex> lock(radio_mutex_);
    status.leader = election_.leader().value_or(-1);
    status.term = election_.term();
  }
  status.stats = explorer_->stats();
  status.bytes_sent = bytes_sent;
  status.merges = merges_;
  if (status.leader == self_id_) {
    for (const int mate : cluster_) {
      const auto frame = frames_.find(mate);
      if (mate != self_id_ && frame != frames_.end()) status.mate_frames.emplace_back(mate, frame->second);
    }
  }
  return status;
}

}  // namespace rendezvous
