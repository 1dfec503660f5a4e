// One run's referee, the same in both modes: it owns the simulated world
// (LiveWorld) and decides, step by step, which robots move (not the
// finished, not the lost), when the links are recomputed, when the run ends
// and why, how long each cluster that met takes to agree on its leader, and
// the outcome. What it knows of the agents is what they report (their
// statuses); the driver says when an agent has fallen silent. Batch mode
// (simulator/experiment/batch_run.cpp) drives it with the in-process team, the
// deployment's simulator process (deployment/sim_process.cpp) with what arrives
// over DDS:
//
//   for (;;) {
//     (statuses in: OnStatus; silent agents: MarkLost)
//     if (auto links = episode.BeginStep()) (send to the agents)
//     if (auto reason = episode.Ended()) break;
//     (sensors out, commands in)
//     episode.EndStep(commands);
//   }
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

#include "agent/occupancy_map.h"
#include "agent/team_messages.h"
#include "common/timing_stats.h"
#include "simulator/experiment/coverage_tracker.h"
#include "simulator/experiment/oracle_meeting.h"
#include "simulator/experiment/run_config.h"
#include "simulator/experiment/run_result.h"
#include "simulator/experiment/world_analyses.h"
#include "simulator/world/live_world.h"

namespace rendezvous {

// The world `config` describes (its seed, physics, sensors and radio).
WorldOptions WorldOptionsOf(const RunConfig& config);
// The starts for `config`'s seed, the same in batch mode and a deployment.
// Throws InputError naming config.source when the robots cannot be placed.
std::vector<Pose2> StartPosesOf(const RunConfig& config, const GroundTruthMap& map);

// Where coverage (the known area) comes from: every scan, integrated into a
// world-frame map here (agents in other processes), or the agents' own maps
// as they integrate their scans (agents in-process: RecordAgentMap, which
// saves a second integration of every scan).
enum class CoverageSource { kScans, kAgentMaps };

class Episode {
 public:
  // Places the robots (StartPosesOf) and computes the explorable area and,
  // for teams, the oracle meeting. `timing` (optional) gets the lidar,
  // coverage and those one-off analyses; `analyses` (optional) shares the
  // analyses with other runs on `map`; `pool` (optional) runs the oracle's
  // searches on its threads.
  Episode(const RunConfig& config, const GroundTruthMap& map, CoverageSource coverage = CoverageSource::kScans,
          TimingStats* timing = nullptr, WorldAnalyses* analyses = nullptr, WorkerPool* pool = nullptr);

  const RunConfig& config() const { return config_; }
  LiveWorld& world() { return world_; }
  const LiveWorld& world() const { return world_; }
  int robot_count() const { return world_.robot_count(); }

  // Lidar scans of `robots` (LiveWorld::Scans, rays cast on `pool`); with
  // CoverageSource::kScans they also count for coverage.
  std::vector<StampedScan> Scans(const std::vector<int>& robots, WorkerPool* pool = nullptr);
  // With CoverageSource::kAgentMaps: `robot`'s own map (in its start frame)
  // changed by `changes` when it integrated its scan.
  void RecordAgentMap(int robot, const OccupancyMap& map, const std::vector<CellClassChange>& changes);
  double coverage() const { return coverage_->coverage(); }

  // What `robot`'s agent reports; a change of leader or term is recorded.
  // Ignored once the robot is lost.
  void OnStatus(int robot, const AgentStatus& status);
  const std::optional<AgentStatus>& status(int robot) const { return robots_[robot].status; }
  // `robot`'s agent has fallen silent: its robot stops and gets no links,
  // and the run ends when the others meet.
  void MarkLost(int robot);
  bool present(int robot) const { return robots_[robot].present; }
  // When `robot` was declared lost.
  std::optional<double> lost_time_s(int robot) const { return robots_[robot].lost_time_s; }

  // The start of a step: a robot whose agent reports it finished stops;
  // the links are recomputed when due and returned, for every agent.
  std::optional<LinkState> BeginStep();
  // After BeginStep: why the run ends now (kRendezvous: every present
  // robot in one cluster, at least two; kExplorationComplete: no robot
  // moves; kTimeLimit), or nullopt.
  std::optional<EndReason> Ended() const;
  // The end of a step: the world advances, robot i with commands[i].
  void EndStep(const std::vector<VelocityCommand>& commands);

  // The outcome so far; each robot's final leader, counters and merges as
  // its last status said.
  RunOutcome Outcome(EndReason end_reason) const;
  // For result.json: the robots lost (robot, when, last status time), every
  // leader change reported (time, robot, leader, term), and the simulated
  // seconds from each meeting that joined clusters until all members
  // reported the same leader, one of them.
  nlohmann::json LostRobots() const { return lost_; }
  nlohmann::json LeaderEvents() const { return leader_events_; }
  nlohmann::json LeaderAgreement_s() const { return agreement_s_; }

 private:
  struct Robot {
    std::optional<AgentStatus> status;
    bool present = true;
    std::optional<double> lost_time_s;
    std::optional<double> finish_time_s;  // When it first reported itself finished.
  };
  // A cluster formed by a meeting, until its members agree on a leader.
  struct Agreement {
    double since_s;
    std::vector<int> members;
  };
  bool finished(int robot) const {
    return robots_[robot].status && robots_[robot].status->state == AgentState::kFinished;
  }
  void TrackAgreements();

  const RunConfig config_;
  const CoverageSource coverage_source_;
  TimingStats* const timing_;
  LiveWorld world_;
  std::optional<OracleMeeting> oracle_;
  std::optional<CoverageTracker> coverage_;
  OccupancyMap sensed_;  // CoverageSource::kScans: every scan, in the world frame.
  std::vector<std::pair<double, double>> coverage_series_;
  const long coverage_every_;
  std::vector<Robot> robots_;
  std::vector<bool> present_, moving_;
  std::vector<Agreement> awaiting_;
  nlohmann::json lost_ = nlohmann::json::array();
  nlohmann::json leader_events_ = nlohmann::json::array();
  nlohmann::json agreement_s_ = nlohmann::json::array();
};

}  // namespace rendezvous
