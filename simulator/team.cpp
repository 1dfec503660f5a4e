#include "simulator/team.h"

#include <random>

namespace rendezvous {

TeamAgentOptions TeamAgentOptionsFor(const RunConfig& config) {
  TeamAgentOptions options;
  options.robot_count = config.robots;
  options.method = config.method;
  options.exploration = config.exploration;
  options.election = config.team.election;
  options.follow_distance_m = config.team.follow_distance_m;
  options.wait_for_followers_m = config.team.wait_for_followers_m;
  options.max_wait_for_followers_s = config.team.max_wait_for_followers_s;
  options.regroup_timeout_s = config.team.regroup_timeout_s;
  options.frame_match_period_s = config.team.frame_match_period_s;
  options.leader_keeps_own_map = config.team.links.model == ClusterModel::kAuthors;
  return options;
}

Team::Team(const RunConfig& config, TimingStats* timing)
    : commands_(config.robots), bus_(config.robots, config.team.bus, config.seed ^ 0x5bd1e995ULL) {
  const TeamAgentOptions options = TeamAgentOptionsFor(config);
  std::mt19937_64 rng(config.seed ^ 0x94d049bb133111ebULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int robot = 0; robot < config.robots; ++robot) {
    agents_.emplace_back(robot, options, timing);
    const double period_s =
        config.team.agent_period_s * (1.0 + config.team.agent_period_spread * (2.0 * unit(rng) - 1.0));
    const double phase_s = period_s * unit(rng);
    loops_.push_back({period_s, phase_s, phase_s, phase_s});
  }
}

void Team::OnLinkState(const LinkState& state) {
  bus_.SetClusters(state.cluster_of);
  for (TeamAgent& agent : agents_) {
    if (std::optional<MapSnapshot> snapshot = agent.OnLinkState(state)) {
      bus_.Broadcast(agent.id(), state.time_s, std::make_shared<const MapSnapshot>(std::move(*snapshot)),
                     Bus::Delivery::kReliable);
    }
  }
}

std::vector<CellClassChange> Team::OnScan(const StampedScan& scan) {
  TeamAgent& agent = agents_[scan.robot_id];
  std::vector<CellClassChange> changes = agent.OnScan(scan);
  if (const std::optional<int> leader = agent.FollowedLeader()) {
    StampedScan shared = scan;
    shared.following = *leader;
    bus_.Send(scan.robot_id, *leader, scan.time_s, shared);
  }
  return changes;
}

void Team::Deliver(int robot, double time_s) {
  TeamAgent& agent = agents_[robot];
  for (Message& message : bus_.Deliver(robot, time_s)) {
    if (auto* election = std::get_if<ElectionMessage>(&message)) {
      agent.OnElection(*election, time_s);
    } else if (auto* pose = std::get_if<StampedPose>(&message)) {
      agent.OnPeerPose(*pose);
    } else if (auto* scan = std::get_if<StampedScan>(&message)) {
      agent.OnPeerScan(*scan);
    } else if (auto* status = std::get_if<AgentStatus>(&message)) {
      agent.OnPeerStatus(*status);
    } else {
      agent.OnPeerSnapshot(std::move(std::get<std::shared_ptr<const MapSnapshot>>(message)));
    }
  }
}

const std::vector<VelocityCommand>& Team::Step(double time_s, const std::vector<StampedPose>& odometry) {
  constexpr double kEpsilon_s = 1e-9;
  for (int robot = 0; robot < size(); ++robot) {
    Deliver(robot, time_s);
    for (const ElectionMessage& message : agents_[robot].TickElection(time_s)) bus_.Broadcast(robot, time_s, message);
  }
  for (int robot = 0; robot < size(); ++robot) {
    Loop& loop = loops_[robot];
    if (time_s + kEpsilon_s < loop.next_s) continue;
    while (loop.next_s <= time_s + kEpsilon_s) loop.next_s += loop.period_s;
    ++loop.steps;
    TeamAgent& agent = agents_[robot];
    commands_[robot] = agent.Step(time_s, odometry[robot].pose);
    if (agents_.size() == 1) continue;
    bus_.Broadcast(robot, time_s, StampedPose{robot, time_s, odometry[robot].pose});
    if (time_s + kEpsilon_s >= loop.next_status_s) {
      while (loop.next_status_s <= time_s + kEpsilon_s) loop.next_status_s += kStatusPeriod_s;
      bus_.Broadcast(robot, time_s, agent.Status(time_s, 0));
    }
  }
  return commands_;
}

}  // namespace rendezvous
