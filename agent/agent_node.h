// One robot's agent loop, the same in both modes: batch mode's team
// (simulator/experiment/team.h, an in-process bus) and the deployment's agent process
// (deployment/agent_process.cpp, DDS) each implement the two seams and drive the
// node with what arrives; every piece of team behaviour is here or in
// TeamAgent, once.
//  - AgentRadio: what the node says to its cluster (pose every step, status
//    twice a second, its scans to the leader it follows, its map snapshot at
//    a meeting).
//  - MergeRunner: where a teammate's map is merged, and how long it takes.
//
// Merges are off the control loop. When a merge is due (a teammate's
// snapshot and frame are both here) the node hands the agent to its runner
// and is busy until the runner is done: meanwhile every step coasts on the
// path it was driving (a pure-pursuit copy of the explorer's, or stands
// still if it was not driving), and what arrives (link states, its own
// scans, teammates' messages) waits, in order, to be handled when the merge
// is in. Batch mode models the merge's compute time (ModelledMerges, 0: at
// once, the node is never busy); the deployment merges on a thread of its
// own. The control loop never waits on a merge.
//
// Threads: the node is called from one thread; only the runner may touch the
// agent while the node is busy. The election (TeamAgent::OnElection,
// TickElection) may run in another thread at any time.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "agent/path_follower.h"
#include "agent/team_agent.h"
#include "common/timing_stats.h"

namespace rendezvous {

class AgentRadio {
 public:
  virtual ~AgentRadio() = default;
  // To the recipients team_messages.h gives for the message's kind.
  virtual void Send(TeamMessage message) = 0;
  // Bytes sent so far on every topic (0 where nothing is counted).
  virtual std::uint64_t bytes_sent() const { return 0; }
};

class MergeRunner {
 public:
  virtual ~MergeRunner() = default;
  // Starts merging what is due into `agent` (TeamAgent::RunMerges) at
  // `time_s`. The runner owns the agent until Done returns true.
  virtual void Start(TeamAgent& agent, double time_s) = 0;
  // Whether the merge is in, at `time_s`.
  virtual bool Done(double time_s) = 0;
};

// Batch mode: a merge takes `compute_s` simulated seconds; the agent's map
// changes at the end of it (at once for 0). Deterministic.
class ModelledMerges final : public MergeRunner {
 public:
  explicit ModelledMerges(double compute_s) : compute_s_(compute_s) {}
  void Start(TeamAgent& agent, double time_s) override;
  bool Done(double time_s) override;

 private:
  const double compute_s_;
  TeamAgent* agent_ = nullptr;
  double done_s_ = 0.0;
};

// Gaps between control steps, in bins of 10 ms of simulated time (a run's
// worth of steps without keeping each), for the maximum and a percentile.
class GapHistogram {
 public:
  void Add(double gap_s);
  double max_s() const { return max_s_; }
  // The upper edge of the bin holding the `fraction` quantile (0 without gaps).
  double Percentile(double fraction) const;

 private:
  static constexpr double kBin_s = 0.01;
  std::map<long, long> bins_;
  long count_ = 0;
  double max_s_ = 0.0;
};

// When a node's control loop runs: at the first step at or after each due
// time, every period_s from phase_s (the first due time).
struct LoopSchedule {
  double period_s = 0.1;
  double phase_s = 0.0;
};

class AgentNode {
 public:
  // `radio` and `merges` outlive the node. `on_map_changes`, when set, hears
  // the class changes of each of the robot's own scans (batch mode's coverage).
  using MapChanges = std::function<void(const OccupancyMap& map, const std::vector<CellClassChange>& changes)>;
  // The status goes out at the loop's first step, then every kStatusPeriod_s.
  AgentNode(int self_id, const TeamAgentOptions& options, AgentRadio& radio, MergeRunner& merges,
            TimingStats* timing = nullptr, MapChanges on_map_changes = nullptr, LoopSchedule schedule = {});

  void OnLinkState(const LinkState& state);
  void OnScan(const StampedScan& scan);  // The robot's own lidar.
  // What a teammate said (a scan stamped with this robot's id is dropped).
  void OnPeerMessage(TeamMessage message);
  // Called at every simulation step with the robot's odometry (its map
  // frame): runs a control step when the schedule says one is due, and
  // returns the command, held between control steps.
  VelocityCommand Tick(double time_s, const Pose2& pose);
  // One control step: the robot's command at `time_s` from `pose`. Sends
  // its pose and, when due, its status.
  VelocityCommand Step(double time_s, const Pose2& pose);
  const LoopSchedule& schedule() const { return schedule_; }
  long steps() const { return steps_; }

  // A merge is under way: the agent belongs to the runner.
  bool busy() const { return busy_; }
  // The agent, for inspection while the node is not busy.
  const TeamAgent& agent() const { return agent_; }
  TeamAgent& agent() { return agent_; }
  // Its cluster mates as of the last link state handled.
  const std::vector<int>& cluster_mates() const { return mates_; }
  // The status as of the last step taken while not busy, with the
  // election's side and the control gaps as they are now.
  AgentStatus Status(double time_s) const;
  // Steps taken while a merge was under way, and the simulated time they spanned.
  long coasting_steps() const { return coasting_steps_; }
  double coasting_s() const { return coasting_s_; }
  // How long one step kept the control loop from the next, in simulated
  // seconds, as the deployment measures it (Status reports them).
  // The longest of them while a merge was under way is reported apart.
  void RecordStall(double simulated_s) {
    stalls_.Add(simulated_s);
    if (last_step_coasted_) merging_stall_max_s_ = std::max(merging_stall_max_s_, simulated_s);
  }

 private:
  // What arrives while busy waits; own scans and teammates' are told apart
  // by their robot id.
  using Event = std::variant<LinkState, TeamMessage>;
  void Handle(Event event);
  void HandleMessage(TeamMessage message);
  void StartMergeIfDue(double time_s);
  // Handles what waited once the runner is done; true when not busy.
  bool Settle(double time_s);

  TeamAgent agent_;
  AgentRadio& radio_;
  MergeRunner& merges_;
  const MapChanges on_map_changes_;
  std::vector<int> mates_;
  bool busy_ = false;
  std::vector<Event> waiting_;
  // A copy of the explorer's controller, set when a merge starts.
  PathFollower coast_;
  bool coast_moving_ = false;
  double last_time_s_ = 0.0;
  AgentStatus status_;
  const LoopSchedule schedule_;
  double next_step_s_;
  long steps_ = 0;
  VelocityCommand held_command_;
  double next_status_s_;
  std::optional<double> last_step_s_;
  GapHistogram gaps_, stalls_;
  long coasting_steps_ = 0;
  double coasting_s_ = 0.0;
  bool last_step_coasted_ = false;
  double merging_stall_max_s_ = 0.0;
};

}  // namespace rendezvous
