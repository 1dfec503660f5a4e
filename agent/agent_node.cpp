#include "agent/agent_node.h"

#include <algorithm>
#include <cmath>

namespace rendezvous {

void ModelledMerges::Start(TeamAgent& agent, double time_s) {
  agent_ = &agent;
  done_s_ = time_s + compute_s_;
}

bool ModelledMerges::Done(double time_s) {
  if (!agent_) return true;
  constexpr double kEpsilon_s = 1e-9;
  if (time_s + kEpsilon_s < done_s_) return false;
  agent_->RunMerges();
  agent_ = nullptr;
  return true;
}

void GapHistogram::Add(double gap_s) {
  max_s_ = std::max(max_s_, gap_s);
  ++bins_[static_cast<long>(std::ceil(std::max(gap_s, 0.0) / kBin_s - 1e-9))];
  ++count_;
}

double GapHistogram::Percentile(double fraction) const {
  long seen = 0;
  for (const auto& [bin, count] : bins_) {
    seen += count;
    if (seen >= fraction * count_) return std::min(bin * kBin_s, max_s_);
  }
  return 0.0;
}

AgentNode::AgentNode(int self_id, const TeamAgentOptions& options, AgentRadio& radio, MergeRunner& merges,
                     TimingStats* timing, MapChanges on_map_changes, LoopSchedule schedule)
    : agent_(self_id, options, timing),
      radio_(radio),
      merges_(merges),
      on_map_changes_(std::move(on_map_changes)),
      coast_({options.exploration.max_speed_mps, options.exploration.max_turn_rate_rps,
              options.exploration.lookahead_m}),
      status_(agent_.Status(0.0, 0)),
      schedule_(schedule),
      next_step_s_(schedule.phase_s),
      next_status_s_(schedule.phase_s) {}

VelocityCommand AgentNode::Tick(double time_s, const Pose2& pose) {
  constexpr double kEpsilon_s = 1e-9;
  if (time_s + kEpsilon_s < next_step_s_) return held_command_;
  while (next_step_s_ <= time_s + kEpsilon_s) next_step_s_ += schedule_.period_s;
  ++steps_;
  held_command_ = Step(time_s, pose);
  return held_command_;
}

void AgentNode::OnLinkState(const LinkState& state) { Handle(state); }
void AgentNode::OnScan(const StampedScan& scan) { Handle(TeamMessage(scan)); }
void AgentNode::OnPeerMessage(TeamMessage message) {
  const auto* scan = std::get_if<StampedScan>(&message);
  if (scan && scan->robot_id == agent_.id()) return;
  Handle(std::move(message));
}

void AgentNode::Handle(Event event) {
  if (busy_) {
    waiting_.push_back(std::move(event));
    return;
  }
  if (auto* message = std::get_if<TeamMessage>(&event)) {
    HandleMessage(std::move(*message));
    return;
  }
  if (std::optional<MapSnapshot> snapshot = agent_.OnLinkState(std::get<LinkState>(event))) {
    radio_.Send(std::make_shared<const MapSnapshot>(std::move(*snapshot)));
  }
  mates_ = agent_.ClusterMates();
  StartMergeIfDue(last_time_s_);
}

void AgentNode::HandleMessage(TeamMessage message) {
  if (auto* scan = std::get_if<StampedScan>(&message)) {
    if (scan->robot_id != agent_.id()) {
      agent_.OnPeerScan(*scan);
      return;
    }
    const std::vector<CellClassChange> changes = agent_.OnScan(*scan);
    if (on_map_changes_) on_map_changes_(agent_.explorer().map(), changes);
    if (const std::optional<int> leader = agent_.FollowedLeader()) {
      scan->following = *leader;
      radio_.Send(std::move(*scan));
    }
  } else if (auto* pose = std::get_if<StampedPose>(&message)) {
    agent_.OnPeerPose(*pose);
  } else if (auto* status = std::get_if<AgentStatus>(&message)) {
    agent_.OnPeerStatus(*status);
  } else {
    agent_.OnPeerSnapshot(std::move(std::get<std::shared_ptr<const MapSnapshot>>(message)));
    StartMergeIfDue(last_time_s_);
  }
}

void AgentNode::StartMergeIfDue(double time_s) {
  if (busy_ || !agent_.MergeDue()) return;
  // What the robot was doing goes on meanwhile: driving a path (to a goal,
  // or after its leader), or standing.
  coast_ = agent_.explorer().follower();
  coast_moving_ = agent_.explorer().state() == ExplorerState::kDriving || agent_.state() == AgentState::kFollowing;
  busy_ = true;
  merges_.Start(agent_, time_s);
  Settle(time_s);
}

bool AgentNode::Settle(double time_s) {
  if (!busy_) return true;
  if (!merges_.Done(time_s)) return false;
  busy_ = false;
  // In order; a merge this starts makes the rest wait again.
  std::vector<Event> waiting;
  waiting.swap(waiting_);
  for (Event& event : waiting) Handle(std::move(event));
  return !busy_;
}

VelocityCommand AgentNode::Step(double time_s, const Pose2& pose) {
  const double gap_s = last_step_s_ ? time_s - *last_step_s_ : 0.0;
  if (last_step_s_) gaps_.Add(gap_s);
  last_step_s_ = last_time_s_ = time_s;
  VelocityCommand command;
  last_step_coasted_ = !Settle(time_s);
  if (!last_step_coasted_) {
    command = agent_.Step(time_s, pose);
    status_ = agent_.Status(time_s, 0);
  } else {
    ++coasting_steps_;
    coasting_s_ += gap_s;
    if (coast_moving_) command = coast_.Command(pose);
  }
  radio_.Send(StampedPose{agent_.id(), time_s, pose});
  constexpr double kEpsilon_s = 1e-9;
  if (time_s + kEpsilon_s >= next_status_s_) {
    while (next_status_s_ <= time_s + kEpsilon_s) next_status_s_ += kStatusPeriod_s;
    radio_.Send(Status(time_s));
  }
  return command;
}

AgentStatus AgentNode::Status(double time_s) const {
  AgentStatus status = status_;
  status.time_s = time_s;
  status.leader = agent_.leader().value_or(-1);
  status.term = agent_.term();
  status.bytes_sent = radio_.bytes_sent();
  status.control_gap_max_s = gaps_.max_s();
  status.control_gap_p99_s = gaps_.Percentile(0.99);
  status.control_stall_max_s = stalls_.max_s();
  status.control_stall_p99_s = stalls_.Percentile(0.99);
  status.control_stall_merging_max_s = merging_stall_max_s_;
  status.coasting_s = coasting_s_;
  return status;
}

}  // namespace rendezvous
