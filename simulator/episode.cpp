#include "simulator/episode.h"

#include <algorithm>

namespace rendezvous {

Episode::Episode(const RunConfig& config, const GroundTruthMap& map, CoverageSource coverage, TimingStats* timing,
                 WorldAnalyses* analyses)
    : world_(config, map, coverage, timing, analyses),
      robots_(world_.robot_count()),
      present_(world_.robot_count(), true),
      moving_(world_.robot_count(), true) {}

void Episode::OnStatus(int robot, const AgentStatus& status) {
  Robot& entry = robots_[robot];
  if (!entry.present) return;
  if (entry.status && (entry.status->leader != status.leader || entry.status->term != status.term)) {
    leader_events_.push_back(
        {{"time_s", world_.time_s()}, {"robot", robot}, {"leader", status.leader}, {"term", status.term}});
  }
  entry.status = status;
}

void Episode::MarkLost(int robot) {
  Robot& entry = robots_[robot];
  if (!entry.present) return;
  entry.present = false;
  present_[robot] = false;
  entry.lost_time_s = world_.time_s();
  lost_.push_back({{"robot", robot},
                   {"time_s", world_.time_s()},
                   {"last_heard_time_s", entry.status ? entry.status->time_s : 0.0}});
}

std::optional<LinkState> Episode::BeginStep() {
  for (int robot = 0; robot < robot_count(); ++robot) {
    if (finished(robot)) world_.MarkFinished(robot);
    moving_[robot] = present_[robot] && !finished(robot);
  }
  std::optional<LinkState> links;
  if (robot_count() > 1 && world_.links_due()) {
    links = world_.UpdateLinks(present_);
    for (const Meeting& meeting : links->meetings) {
      if (meeting.epoch == links->epoch) awaiting_.push_back({world_.time_s(), world_.clusters().ClusterOf(meeting.a)});
    }
  }
  TrackAgreements();
  return links;
}

void Episode::TrackAgreements() {
  for (auto it = awaiting_.begin(); it != awaiting_.end();) {
    const std::vector<int>& members = it->members;
    const std::vector<int>& now_together = world_.clusters().ClusterOf(members.front());
    if (now_together.size() < members.size() ||
        !std::includes(now_together.begin(), now_together.end(), members.begin(), members.end())) {
      it = awaiting_.erase(it);  // Split (or a member lost) before agreeing.
      continue;
    }
    const std::optional<AgentStatus>& first = robots_[members.front()].status;
    const int leader = first ? first->leader : -1;
    bool agreed = leader >= 0 && std::binary_search(members.begin(), members.end(), leader);
    for (const int member : members) {
      const std::optional<AgentStatus>& status = robots_[member].status;
      agreed &= status && status->leader == leader && status->time_s >= it->since_s;
    }
    if (!agreed) {
      ++it;
      continue;
    }
    agreement_s_.push_back(world_.time_s() - it->since_s);
    it = awaiting_.erase(it);
  }
}

std::optional<EndReason> Episode::Ended() const {
  if (robot_count() > 1 && world_.AllPresentMet(present_)) return EndReason::kRendezvous;
  if (std::none_of(moving_.begin(), moving_.end(), [](bool value) { return value; })) return EndReason::kExplorationComplete;
  if (world_.time_s() >= world_.config().time_limit_s - 1e-9) return EndReason::kTimeLimit;
  return std::nullopt;
}

void Episode::EndStep(const std::vector<VelocityCommand>& commands) { world_.Step(commands, moving_); }

RunOutcome Episode::Outcome(EndReason end_reason) const {
  RunOutcome outcome = world_.Outcome(end_reason);
  for (int robot = 0; robot < robot_count(); ++robot) {
    const std::optional<AgentStatus>& status = robots_[robot].status;
    outcome.final_leaders.push_back(status && status->leader >= 0 ? std::optional<int>(status->leader) : std::nullopt);
    if (status) {
      outcome.robots[robot].stats = status->stats;
      outcome.robots[robot].merges = status->merges;
    }
  }
  return outcome;
}

}  // namespace rendezvous
