// Batch mode's team: one AgentNode per robot (agent/agent_node.h, the agent
// loop the deployment runs, one per process) talking over the in-process bus
// instead of DDS. The simulator (LiveWorld) hands each node what its radio
// and sensors would: the link state, its scans and odometry; what a node
// says to its cluster (election messages, its pose, scans while following,
// its status, map snapshots when it meets) reaches the nodes of its cluster
// after the bus latency, best-effort messages subject to its loss. Each
// node's control loop runs at its own period and phase (AgentSchedules); the
// election is ticked every simulation step, as the deployment's election
// thread runs beside the control loop; a merge takes team.merge_compute_s
// (ModelledMerges). Deterministic for a seed, whatever the threads: with a
// worker pool, the robots answer a link state, integrate their scans, take
// their messages (merging the snapshots among them) and run their control
// steps at once, each on its own robot, and what they send is put on the bus
// afterwards in robot order, as one thread would have sent it. (Messages
// are taken one robot after another when the bus has no latency: then a
// message sent in a step reaches the later robots in that step.)
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <variant>
#include <vector>

#include "agent/agent_node.h"
#include "common/timing_stats.h"
#include "common/worker_pool.h"
#include "simulator/experiment/message_bus.h"
#include "simulator/experiment/run_config.h"

namespace rendezvous {

// The agent core's options for a run config (batch mode and the agent process).
TeamAgentOptions TeamAgentOptionsFor(const RunConfig& config);
// Each robot's control-loop schedule for a run config: period_s
// team.agent_period_s * (1 + team.agent_period_spread * u), u uniform in
// [-1, 1], and a phase uniform in [0, period_s), drawn from the seed
// (batch mode and the agent process).
std::vector<LoopSchedule> AgentSchedules(const RunConfig& config);

class Team {
 public:
  // `on_map_changes` (may be null) hears the class changes of each robot's
  // own scans in its map.
  using MapChanges =
      std::function<void(int robot, const OccupancyMap& map, const std::vector<CellClassChange>& changes)>;
  // `pool` (optional): the threads the robots' work runs on.
  explicit Team(const RunConfig& config, TimingStats* timing = nullptr, MapChanges on_map_changes = nullptr,
                WorkerPool* pool = nullptr);

  int size() const { return static_cast<int>(nodes_.size()); }
  const AgentNode& node(int robot) const { return nodes_[robot]; }
  const TeamAgent& agent(int robot) const { return nodes_[robot].agent(); }
  TeamAgent& agent(int robot) { return nodes_[robot].agent(); }
  // Whether `robot` has stopped: it or its leader ran out of frontiers.
  bool finished(int robot) const { return agent(robot).state() == AgentState::kFinished; }
  // `robot`'s control loop: its period, its phase (first due time) and the
  // control steps it has run.
  double period_s(int robot) const { return nodes_[robot].schedule().period_s; }
  double phase_s(int robot) const { return nodes_[robot].schedule().phase_s; }
  long steps(int robot) const { return nodes_[robot].steps(); }

  // The simulator's new link state. Every node hears it at once; a robot
  // that took part in a meeting sends its snapshot to its (new) cluster.
  void OnLinkState(const LinkState& state);
  // Each robot's own scan (at most one per robot); a follower also sends it
  // to its leader, who integrates it into its map. `on_map_changes` hears
  // the changes afterwards, in the scans' order.
  void OnScans(const std::vector<StampedScan>& scans);
  // Advances the team to `time_s` with each robot's odometry: delivers what
  // is due, ticks every election, and steps each node whose loop is due.
  // Returns each robot's command, held between its steps.
  const std::vector<VelocityCommand>& Step(double time_s, const std::vector<StampedPose>& odometry);

 private:
  using Message = std::variant<ElectionMessage, TeamMessage>;
  using Bus = InProcessBus<Message>;
  // A node's radio: the bus, from one robot. While held, what the node
  // sends waits in the radio until Release puts it on the bus.
  class BusRadio final : public AgentRadio {
   public:
    BusRadio(Bus& bus, int robot, bool alone) : bus_(bus), robot_(robot), alone_(alone) {}
    void Send(TeamMessage message) override;
    void Hold() { held_ = true; }
    void Release();

   private:
    void Put(TeamMessage message);
    Bus& bus_;
    const int robot_;
    const bool alone_;  // A team of one sends nothing.
    bool held_ = false;
    std::vector<TeamMessage> waiting_;
  };
  void Deliver(int robot, double time_s);
  // body(i) for robots[i], each i, on the pool, their radios held; then the
  // radios release, in the list's order.
  void ForEachHeld(const std::vector<int>& robots, const std::function<void(int index)>& body);
  // Reports the robots' own scans' map changes, in the list's order.
  void ReportMapChanges(const std::vector<int>& robots);

  WorkerPool* const pool_;
  const MapChanges on_map_changes_;
  // Per robot: the changes its own scans made, until ReportMapChanges.
  std::vector<std::vector<CellClassChange>> scan_changes_;
  Bus bus_;
  std::vector<int> all_robots_;  // 0, 1, ..., size() - 1.
  // Built in place, never moved: nodes hold their radio and merge runner.
  std::deque<BusRadio> radios_;
  std::deque<ModelledMerges> merges_;
  std::deque<AgentNode> nodes_;
  std::vector<VelocityCommand> commands_;
};

}  // namespace rendezvous
