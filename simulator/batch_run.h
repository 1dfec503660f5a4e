// A batch run: the simulator and the robots' agents in one process, stepped
// in simulated time as fast as the CPU allows, deterministic for a seed.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agent/explorer.h"
#include "common/timing_stats.h"
#include "simulator/ground_truth_map.h"
#include "simulator/run_config.h"
#include "simulator/cluster_tracker.h"
#include "simulator/world_analyses.h"

namespace rendezvous {

struct TrajectorySample {
  double time_s;
  Pose2 pose;  // World frame.
};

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
  // "rendezvous" (all robots in one cluster), "exploration_complete" (every
  // cluster's leader ran out of frontiers) or "time_limit".
  std::string end_reason;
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

// Called every `progress_period_s` of simulated time with the time and coverage.
using ProgressCallback = std::function<void(double time_s, double coverage)>;

// Runs `config` on `map`. `timing` (nullable) receives component times.
// Throws InputError when the robots cannot be placed.
// With `layers_at_s`, the outcome also holds a LayerSnapshot taken at the
// first step at or after that simulated time (at the end if it ends before).
// `analyses` (nullable) shares the one-off analyses with other runs on `map`
// (world_analyses.h); the outcome is the same either way.
RunOutcome RunBatch(const RunConfig& config, const GroundTruthMap& map, TimingStats* timing = nullptr,
                    const ProgressCallback& progress = nullptr, double progress_period_s = 60.0,
                    std::optional<double> layers_at_s = std::nullopt, WorldAnalyses* analyses = nullptr);

// result.json: the outcome with the config, map and seed that produced it.
nlohmann::json ResultJson(const RunConfig& config, const std::string& map_path,
                          const RunOutcome& outcome);

// Reads back what pictures need of a result.json: end, times, cluster
// events, leaders and each robot's start and trajectory (counters and
// coverage series are left out). Throws InputError naming `source` when malformed.
RunOutcome OutcomeFromResultJson(const nlohmann::json& result, const std::string& source);

}  // namespace rendezvous
