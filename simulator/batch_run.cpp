#include "simulator/batch_run.h"

#include <algorithm>
#include <chrono>

#include "common/input_error.h"
#include "simulator/episode.h"
#include "simulator/live_world.h"
#include "simulator/team.h"

namespace rendezvous {
namespace {

LayerSnapshot TakeLayers(double time_s, const RunConfig& config, const LiveWorld& world, Team& team) {
  LayerSnapshot layers;
  layers.time_s = time_s;
  layers.cell_m = config.exploration.mapping.resolution_m;
  layers.trace_radius_m = config.exploration.trace.footprint_radius_m;
  for (int id = 0; id < team.size(); ++id) {
    TeamAgent& agent = team.agent(id);
    if (agent.FollowedLeader()) continue;
    const Pose2& frame = world.start(id);
    const OccupancyMap& map = agent.explorer().map();
    ClusterLayer layer;
    layer.leader = id;
    const CellBox box = map.KnownBox();
    for (int flat = 0; flat < box.CellCount(); ++flat) {
      const CellIndex cell = box.Unflat(flat);
      if (map.IsFree(cell)) layer.known_free_cells.push_back(frame * map.CenterOf(cell));
    }
    for (const Frontier& frontier : agent.RealFrontiers()) {
      for (const CellIndex& cell : frontier.cells) layer.frontier_cells.push_back(frame * map.CenterOf(cell));
    }
    if (const std::optional<ExplorationTrace>& trace = agent.explorer().trace()) {
      for (const Frontier& frontier : trace->virtual_frontiers()) {
        for (const CellIndex& cell : frontier.cells) layer.virtual_frontier_cells.push_back(frame * map.CenterOf(cell));
      }
      for (const TracePose& pose : trace->remembered_poses()) layer.trace_poses.push_back(frame * pose.position);
    }
    layers.clusters.push_back(std::move(layer));
  }
  return layers;
}

}  // namespace

RunOutcome RunBatch(const RunConfig& config, const GroundTruthMap& map, TimingStats* timing,
                    const ProgressCallback& progress, double progress_period_s, std::optional<double> layers_at_s,
                    WorldAnalyses* analyses) {
  const auto wall_start = std::chrono::steady_clock::now();
  // The world and the agents, as in a deployment, with the bus for DDS.
  Episode episode(config, map, CoverageSource::kAgentMaps, timing, analyses);
  LiveWorld& world = episode.world();
  Team team(config, timing, [&world](int robot, const OccupancyMap& map, const std::vector<CellClassChange>& changes) {
    world.RecordAgentMap(robot, map, changes);
  });
  const int robots = config.robots;
  double next_progress_s = 0.0;

  std::string end_reason;
  std::optional<LayerSnapshot> layers;
  for (;;) {
    const double time_s = world.time_s();
    for (int id = 0; id < robots; ++id) episode.OnStatus(id, team.node(id).Status(time_s));
    {
      ScopedTimer timer(timing, "team");
      if (const std::optional<LinkState> links = episode.BeginStep()) team.OnLinkState(*links);
    }
    if (layers_at_s && !layers && time_s >= *layers_at_s - 1e-9) layers = TakeLayers(time_s, config, world, team);
    if (const std::optional<std::string> reason = episode.EndReason()) {
      end_reason = *reason;
      break;
    }

    if (world.scan_due()) {
      for (int id = 0; id < robots; ++id) {
        if (!world.Vanished(id)) team.OnScan(world.Scan(id));
      }
    }
    std::vector<StampedPose> odometry;
    for (int id = 0; id < robots; ++id) odometry.push_back(world.Odometry(id));
    const std::vector<VelocityCommand>& commands = team.Step(time_s, odometry);
    if (progress && time_s >= next_progress_s - 1e-9) {
      progress(time_s, world.coverage());
      next_progress_s += progress_period_s;
    }
    episode.EndStep(commands);
  }
  // A run that ended before the asked time shows its end.
  if (layers_at_s && !layers) layers = TakeLayers(world.time_s(), config, world, team);

  RunOutcome outcome = episode.Outcome(end_reason);
  outcome.layers = std::move(layers);
  for (int id = 0; id < robots; ++id) {  // As they are now, not as last reported.
    outcome.final_leaders[id] = team.agent(id).leader();
    outcome.robots[id].stats = team.agent(id).explorer().stats();
    outcome.robots[id].merges = team.agent(id).merges();
    outcome.robots[id].frame_corrections = team.agent(id).frame_corrections();
  }
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return outcome;
}

nlohmann::json ResultJson(const RunConfig& config, const std::string& map_path,
                          const RunOutcome& outcome) {
  using nlohmann::json;
  const auto pose_json = [](const Pose2& pose) { return json::array({pose.x, pose.y, pose.theta}); };
  json robots = json::array();
  for (const RobotOutcome& robot : outcome.robots) {
    json trajectory = json::array();
    for (const TrajectorySample& sample : robot.trajectory) {
      trajectory.push_back({sample.time_s, sample.pose.x, sample.pose.y, sample.pose.theta});
    }
    robots.push_back({
        {"id", robot.id},
        {"start_pose", pose_json(robot.start)},
        {"distance_m", robot.distance_m},
        {"finished_exploring", robot.finished_exploring},
        {"finish_time_s", robot.finished_exploring ? json(robot.finish_time_s) : json(nullptr)},
        {"goals_selected", robot.stats.goals_selected},
        {"goals_reached", robot.stats.goals_reached},
        {"goals_blacklisted_unreachable", robot.stats.goals_blacklisted_unreachable},
        {"goals_blacklisted_no_progress", robot.stats.goals_blacklisted_no_progress},
        {"recoveries", robot.stats.recoveries},
        {"plans", robot.stats.plans},
        {"virtual_goals_selected", robot.stats.virtual_goals_selected},
        {"merges", robot.merges},
        {"frame_corrections", robot.frame_corrections ? json(*robot.frame_corrections) : json(nullptr)},
        {"first_virtual_goal_time_s",
         robot.stats.first_virtual_goal_time_s ? json(*robot.stats.first_virtual_goal_time_s) : json(nullptr)},
        {"stopped_stuck", robot.stats.stopped_stuck},
        {"stopped_without_frontiers", robot.stats.stopped_without_frontiers},
        {"trajectory_columns", {"time_s", "x_m", "y_m", "theta_rad"}},
        {"trajectory", trajectory},
    });
  }
  json cluster_times = json::array();
  for (const std::optional<double>& time_s : outcome.cluster_times_s) {
    cluster_times.push_back(time_s ? json(*time_s) : json(nullptr));
  }
  json events = json::array();
  for (const ClusterEvent& event : outcome.cluster_events) {
    events.push_back({{"time_s", event.time_s}, {"kind", event.kind}, {"clusters", event.clusters}});
  }
  json leaders = json::array();
  for (const std::optional<int>& leader : outcome.final_leaders) leaders.push_back(leader ? json(*leader) : json(nullptr));
  json series = json::array();
  for (const auto& [time_s, value] : outcome.coverage_series) series.push_back({time_s, value});
  return {
      {"description", config.description},
      {"method", config.method},
      {"robots", config.robots},
      {"seed", config.seed},
      {"map", config.map},
      {"map_path", map_path},
      {"end_reason", outcome.end_reason},
      {"rendezvous", outcome.end_reason == "rendezvous"},
      {"time_s", outcome.rendezvous_time_s ? json(*outcome.rendezvous_time_s) : json(nullptr)},
      {"cluster_times_s", cluster_times},
      {"cluster_events", events},
      {"final_leaders", leaders},
      {"area_m2", outcome.known_free_area_m2},
      {"oracle_time_s", outcome.oracle_time_s ? json(*outcome.oracle_time_s) : json(nullptr)},
      {"time_over_oracle", outcome.rendezvous_time_s && outcome.oracle_time_s && *outcome.oracle_time_s > 0
                               ? json(*outcome.rendezvous_time_s / *outcome.oracle_time_s)
                               : json(nullptr)},
      {"sim_time_s", outcome.sim_time_s},
      {"wall_time_s", outcome.wall_time_s},
      {"real_time_factor", outcome.wall_time_s > 0 ? outcome.sim_time_s / outcome.wall_time_s : 0.0},
      {"coverage", outcome.coverage},
      {"known_free_area_m2", outcome.known_free_area_m2},
      {"free_area_m2", outcome.free_area_m2},
      {"explorable_coverage", outcome.explorable_coverage},
      {"explorable_area_m2", outcome.explorable_area_m2},
      {"coverage_series_columns", {"time_s", "coverage"}},
      {"coverage_series", series},
      {"robot_results", robots},
      {"config", ToJson(config)},
  };
}

RunOutcome OutcomeFromResultJson(const nlohmann::json& result, const std::string& source) {
  using nlohmann::json;
  const auto optional_double = [](const json& value) {
    return value.is_null() ? std::nullopt : std::optional<double>(value.get<double>());
  };
  RunOutcome outcome;
  try {
    outcome.end_reason = result.at("end_reason").get<std::string>();
    outcome.rendezvous_time_s = optional_double(result.at("time_s"));
    for (const json& time_s : result.at("cluster_times_s")) outcome.cluster_times_s.push_back(optional_double(time_s));
    for (const json& event : result.at("cluster_events")) {
      outcome.cluster_events.push_back({event.at("time_s").get<double>(), event.at("kind").get<std::string>(),
                                        event.at("clusters").get<std::vector<std::vector<int>>>()});
    }
    for (const json& leader : result.at("final_leaders")) {
      outcome.final_leaders.push_back(leader.is_null() ? std::nullopt : std::optional<int>(leader.get<int>()));
    }
    outcome.oracle_time_s = optional_double(result.at("oracle_time_s"));
    outcome.sim_time_s = result.at("sim_time_s").get<double>();
    outcome.wall_time_s = result.at("wall_time_s").get<double>();
    outcome.coverage = result.at("coverage").get<double>();
    outcome.known_free_area_m2 = result.at("known_free_area_m2").get<double>();
    for (const json& entry : result.at("robot_results")) {
      RobotOutcome robot;
      robot.id = entry.at("id").get<int>();
      const json& start = entry.at("start_pose");
      robot.start = {start.at(0).get<double>(), start.at(1).get<double>(), start.at(2).get<double>()};
      robot.distance_m = entry.at("distance_m").get<double>();
      for (const json& sample : entry.at("trajectory")) {
        robot.trajectory.push_back({sample.at(0).get<double>(),
                                    {sample.at(1).get<double>(), sample.at(2).get<double>(), sample.at(3).get<double>()}});
      }
      outcome.robots.push_back(std::move(robot));
    }
  } catch (const json::exception& error) {
    throw InputError(source + ": malformed result (" + error.what() + ")");
  }
  return outcome;
}

}  // namespace rendezvous
