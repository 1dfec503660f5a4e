// Batch mode's team: one TeamAgent per robot (the agent core the
// deployment runs, one per process) talking over the in-process bus instead
// of DDS. The simulator (LiveWorld) hands each agent what its radio and
// sensors would: the link state, its scans and odometry; what an agent says
// to its cluster (election messages, its pose, scans while following, its
// status, map snapshots when it meets) reaches the agents of its cluster
// after the bus latency, best-effort messages subject to its loss. Each
// agent's control loop runs at its own period and phase (TeamOptions); the
// election is ticked every simulation step, as the deployment's election
// thread runs beside the control loop. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <variant>
#include <vector>

#include "agent/team_agent.h"
#include "common/timing_stats.h"
#include "simulator/message_bus.h"
#include "simulator/run_config.h"

namespace rendezvous {

// The agent core's options for a run config (batch mode and the agent process).
TeamAgentOptions TeamAgentOptionsFor(const RunConfig& config);

class Team {
 public:
  Team(const RunConfig& config, TimingStats* timing = nullptr);

  int size() const { return static_cast<int>(agents_.size()); }
  const TeamAgent& agent(int robot) const { return agents_[robot]; }
  TeamAgent& agent(int robot) { return agents_[robot]; }
  // Whether `robot` has stopped: it or its leader ran out of frontiers.
  bool finished(int robot) const { return agents_[robot].state() == AgentState::kFinished; }
  // `robot`'s control loop: its period, its phase (first due time) and the
  // control steps it has run.
  double period_s(int robot) const { return loops_[robot].period_s; }
  double phase_s(int robot) const { return loops_[robot].phase_s; }
  long steps(int robot) const { return loops_[robot].steps; }

  // The simulator's new link state. Every agent hears it at once; a robot
  // that took part in a meeting sends its snapshot to its (new) cluster.
  void OnLinkState(const LinkState& state);
  // `robot`'s own scan. Returns the class changes of its own map; a follower
  // also sends the scan to its leader, who integrates it into its map.
  std::vector<CellClassChange> OnScan(const StampedScan& scan);
  // Advances the team to `time_s` with each robot's odometry: delivers what
  // is due, ticks every election, and runs each agent whose loop is due
  // (its step, then its pose and, twice a second, its status to the
  // cluster). Returns each robot's command, held between its steps.
  const std::vector<VelocityCommand>& Step(double time_s, const std::vector<StampedPose>& odometry);

 private:
  using Message = std::variant<ElectionMessage, StampedPose, StampedScan, AgentStatus,
                               std::shared_ptr<const MapSnapshot>>;
  using Bus = InProcessBus<Message>;
  struct Loop {
    double period_s;
    double phase_s;
    double next_s;  // Next due time.
    double next_status_s;
    long steps = 0;
  };
  void Deliver(int robot, double time_s);

  std::deque<TeamAgent> agents_;  // TeamAgent holds a mutex: built in place, never moved.
  std::vector<Loop> loops_;
  std::vector<VelocityCommand> commands_;
  Bus bus_;
};

}  // namespace rendezvous
