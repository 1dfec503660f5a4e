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
  if (held_) {
    waiting_.push_back(std::move(message));
  } else {
    Put(std::move(message));
  }
}

void Team::BusRadio::Release() {
  held_ = false;
  for (TeamMessage& message : waiting_) Put(std::move(message));
  waiting_.clear();
}

void Team::BusRadio::Put(TeamMessage message) {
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

Team::Team(const RunConfig& config, TimingStats* timing, MapChanges on_map_changes, WorkerPool* pool)
    : pool_(pool),
      on_map_changes_(std::move(on_map_changes)),
      scan_changes_(config.robots),
      bus_(config.robots, config.team.bus, config.seed ^ 0x5bd1e995ULL),
      commands_(config.robots) {
  TeamAgentOptions options = TeamAgentOptionsFor(config);
  // Each robot plans within its own control step, on whichever thread runs
  // it: one search scratch per thread serves them all (agent/path_planner.h).
  options.exploration.planner.thread_scratch = true;
  const std::vector<LoopSchedule> schedules = AgentSchedules(config);
  for (int robot = 0; robot < config.robots; ++robot) {
    all_robots_.push_back(robot);
    radios_.emplace_back(bus_, robot, config.robots == 1);
    merges_.emplace_back(config.team.merge_compute_s);
    AgentNode::MapChanges changes;
    if (on_map_changes_) {
      changes = [this, robot](const OccupancyMap&, const std::vector<CellClassChange>& cells) {
        scan_changes_[robot].insert(scan_changes_[robot].end(), cells.begin(), cells.end());
      };
    }
    nodes_.emplace_back(robot, options, radios_.back(), merges_.back(), timing, std::move(changes), schedules[robot]);
  }
}

void Team::ForEachHeld(const std::vector<int>& robots, const std::function<void(int index)>& body) {
  for (const int robot : robots) radios_[robot].Hold();
  ForEachOn(pool_, static_cast<int>(robots.size()), body);
  for (const int robot : robots) radios_[robot].Release();
}

void Team::ReportMapChanges(const std::vector<int>& robots) {
  if (!on_map_changes_) return;
  for (const int robot : robots) {  // Own scans handled (now or queued behind a merge).
    if (scan_changes_[robot].empty()) continue;
    on_map_changes_(robot, nodes_[robot].agent().explorer().map(), scan_changes_[robot]);
    scan_changes_[robot].clear();
  }
}

void Team::OnLinkState(const LinkState& state) {
  bus_.SetClusters(state.cluster_of);
  // Each node answers alone (snapshots to send, merges due); what they send
  // goes on the bus in robot order.
  ForEachHeld(all_robots_, [&](int robot) { nodes_[robot].OnLinkState(state); });
}

void Team::OnScans(const std::vector<StampedScan>& scans) {
  std::vector<int> robots;
  for (const StampedScan& scan : scans) robots.push_back(scan.robot_id);
  ForEachHeld(robots, [&](int index) { nodes_[robots[index]].OnScan(scans[index]); });
  ReportMapChanges(robots);
}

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
  // With a latency, what is sent this step arrives later, so no robot's
  // delivery (and the merges it starts) depends on another's: all deliver at
  // once on the pool, radios held, and then each robot's sends go on the bus
  // before its election is ticked, robot after robot, as one thread would
  // have interleaved them. Without one, a message sent this step reaches the
  // later robots in this step: they deliver one after another.
  const bool at_once = bus_.latency_s() > 0.0;
  if (at_once) {
    for (const int robot : all_robots_) radios_[robot].Hold();
    ForEachOn(pool_, size(), [&](int robot) { Deliver(robot, time_s); });
  }
  for (const int robot : all_robots_) {
    if (at_once) {
      radios_[robot].Release();
    } else {
      Deliver(robot, time_s);
    }
    for (const ElectionMessage& message : agent(robot).TickElection(time_s)) bus_.Broadcast(robot, time_s, message);
  }
  // all_robots_[i] == i: the index is the robot.
  ForEachHeld(all_robots_, [&](int robot) { commands_[robot] = nodes_[robot].Tick(time_s, odometry[robot].pose); });
  ReportMapChanges(all_robots_);
  return commands_;
}

}  // namespace rendezvous
