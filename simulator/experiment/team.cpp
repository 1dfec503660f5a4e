#include "simulator/experiment/team.h"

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

void Team::BusRadio::Send(TeamMessage message) {
  const double time_s = SentAt(message);
  if (const auto* scan = std::get_if<StampedScan>(&message)) {
    const int leader = scan->following;
    bus_.Send(robot_, leader, time_s, std::move(message));
  } else if (std::holds_alternative<std::shared_ptr<const MapSnapshot>>(message)) {
    bus_.Broadcast(robot_, time_s, std::move(message), Bus::Delivery::kReliable);
  } else if (!alone_) {
    bus_.Broadcast(robot_, time_s, std::move(message));
  }
}

std::vector<LoopSchedule> AgentSchedules(const RunConfig& config) {
  std::mt19937_64 rng(config.seed ^ 0x94d049bb133111ebULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<LoopSchedule> schedules;
  for (int robot = 0; robot < config.robots; ++robot) {
    const double period_s =
        config.team.agent_period_s * (1.0 + config.team.agent_period_spread * (2.0 * unit(rng) - 1.0));
    schedules.push_back({period_s, period_s * unit(rng)});
  }
  return schedules;
}

Team::Team(const RunConfig& config, TimingStats* timing, MapChanges on_map_changes)
    : bus_(config.robots, config.team.bus, config.seed ^ 0x5bd1e995ULL), commands_(config.robots) {
  TeamAgentOptions options = TeamAgentOptionsFor(config);
  // The robots plan one after another on this thread: one search scratch
  // serves them all (agent/path_planner.h).
  options.exploration.planner.shared_scratch = MakePlannerScratch();
  const std::vector<LoopSchedule> schedules = AgentSchedules(config);
  for (int robot = 0; robot < config.robots; ++robot) {
    radios_.emplace_back(bus_, robot, config.robots == 1);
    merges_.emplace_back(config.team.merge_compute_s);
    AgentNode::MapChanges changes;
    if (on_map_changes) {
      changes = [on_map_changes, robot](const OccupancyMap& map, const std::vector<CellClassChange>& cells) {
        on_map_changes(robot, map, cells);
      };
    }
    nodes_.emplace_back(robot, options, radios_.back(), merges_.back(), timing, std::move(changes), schedules[robot]);
  }
}

void Team::OnLinkState(const LinkState& state) {
  bus_.SetClusters(state.cluster_of);
  for (AgentNode& node : nodes_) node.OnLinkState(state);
}

void Team::OnScan(const StampedScan& scan) { nodes_[scan.robot_id].OnScan(scan); }

void Team::Deliver(int robot, double time_s) {
  AgentNode& node = nodes_[robot];
  for (Message& message : bus_.Deliver(robot, time_s)) {
    if (auto* election = std::get_if<ElectionMessage>(&message)) {
      node.agent().OnElection(*election, time_s);
    } else {
      node.OnPeerMessage(std::move(std::get<TeamMessage>(message)));
    }
  }
}

const std::vector<VelocityCommand>& Team::Step(double time_s, const std::vector<StampedPose>& odometry) {
  for (int robot = 0; robot < size(); ++robot) {
    Deliver(robot, time_s);
    for (const ElectionMessage& message : agent(robot).TickElection(time_s)) bus_.Broadcast(robot, time_s, message);
  }
  for (int robot = 0; robot < size(); ++robot) commands_[robot] = nodes_[robot].Tick(time_s, odometry[robot].pose);
  return commands_;
}

}  // namespace rendezvous
