// What a run produced, in both modes, and the one place result.json is
// written and read back.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agent/explorer.h"
#include "common/geometry.h"
#include "simulator/world/cluster_tracker.h"
#include "simulator/world/live_world.h"
#include "simulator/experiment/run_config.h"

namespace rendezvous {

// Why a run ended: every robot in one cluster; no robot moves any more (every
// cluster's leader ran out of frontiers); the time limit. kRunning: a
// picture of a run taken before its end.
enum class EndReason { kRendezvous, kExplorationComplete, kTimeLimit, kRunning };
// "rendezvous", "exploration_complete", "time_limit", "running".
const char* ToString(EndReason reason);
// The reason `text` names; InputError naming `source` for any other text.
EndReason EndReasonFromString(const std::string& text, const std::string& source);

struct RobotOutcome {
  int id = 0;
  Pose2 start;  // World frame; also the origin of the robot's own map frame.
  double distance_m = 0.0;
  bool finished_exploring = false;  // Ran out of frontiers.
  double finish_time_s = -1.0;
  std::vector<TrajectorySample> trajectory;
  ExplorerStats stats;
  int merges = 0;  // Teammates' snapshots merged into its map.
  // Teammate frames corrected by matching; the deployment does not report it.
  std::optional<int> frame_corrections;
};

// What the exploring robots knew at one moment, for pictures, in the world
// frame: per robot that explores itself (a cluster's leader, or a robot on
// its own), its map's known free cells, its real and virtual frontiers and
// its exploration trace. Not part of result.json.
struct ClusterLayer {
  int leader = -1;
  std::vector<Point2> known_free_cells;  // Cell centres.
  std::vector<Point2> frontier_cells;
  std::vector<Point2> virtual_frontier_cells;
  std::vector<Point2> trace_poses;
};
struct LayerSnapshot {
  double time_s = 0.0;
  double cell_m = 0.05;            // The robots' map resolution.
  double trace_radius_m = 1.5;     // Footprint of a trace pose.
  std::vector<ClusterLayer> clusters;
};

struct RunOutcome {
  EndReason end_reason = EndReason::kTimeLimit;
  std::optional<double> rendezvous_time_s;
  std::vector<std::optional<double>> cluster_times_s;  // t_i, i = 1..robots.
  std::vector<ClusterEvent> cluster_events;
  std::vector<std::optional<int>> final_leaders;  // Each robot's elected leader at the end.
  // Earliest possible meeting with full knowledge (teams only; see oracle_meeting.h).
  std::optional<double> oracle_time_s;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double coverage = 0.0;
  double known_free_area_m2 = 0.0;
  double free_area_m2 = 0.0;
  // The same against the free area a robot could sense (ExplorableCells).
  double explorable_coverage = 0.0;
  double explorable_area_m2 = 0.0;
  std::vector<std::pair<double, double>> coverage_series;  // (time_s, coverage).
  std::vector<RobotOutcome> robots;
  std::optional<LayerSnapshot> layers;  // When RunBatch was asked for one.
};

// result.json: the outcome with the config, map and seed that produced it.
nlohmann::json ResultJson(const RunConfig& config, const std::string& map_path,
                          const RunOutcome& outcome);

// Reads back what pictures need of a result.json: end, times, cluster
// events, leaders and each robot's start and trajectory (counters and
// coverage series are left out). Throws InputError naming `source` when malformed.
RunOutcome OutcomeFromResultJson(const nlohmann::json& result, const std::string& source);

}  // namespace rendezvous
