#include "simulator/batch_run.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "common/input_error.h"
#include "simulator/coverage_tracker.h"
#include "simulator/explorable_area.h"
#include "simulator/lidar.h"
#include "simulator/oracle_meeting.h"
#include "simulator/robot_motion.h"
#include "simulator/start_poses.h"
#include "simulator/team.h"

namespace rendezvous {
namespace {

struct SimulatedRobot {
  Pose2 world_pose;
  Pose2 map_frame;  // The robot's map frame (its start) in the world.
  std::unique_ptr<Explorer> explorer;
  RobotOutcome outcome;
};

// Steps between events of a given period, at least one.
long StepsPer(double period_s, double step_s) {
  return std::max(1L, std::lround(period_s / step_s));
}

}  // namespace

namespace {

LayerSnapshot TakeLayers(double time_s, const RunConfig& config, std::vector<SimulatedRobot>& robots,
                         const Team& team) {
  LayerSnapshot layers;
  layers.time_s = time_s;
  layers.cell_m = config.exploration.mapping.resolution_m;
  layers.trace_radius_m = config.exploration.trace.footprint_radius_m;
  for (int id = 0; id < static_cast<int>(robots.size()); ++id) {
    if (robots.size() > 1 && team.FollowedLeader(id)) continue;
    SimulatedRobot& robot = robots[id];
    Explorer& explorer = *robot.explorer;
    const OccupancyMap& map = explorer.map();
    ClusterLayer layer;
    layer.leader = id;
    const CellBox box = map.KnownBox();
    for (int flat = 0; flat < box.CellCount(); ++flat) {
      const CellIndex cell = box.Unflat(flat);
      if (map.IsFree(cell)) layer.known_free_cells.push_back(robot.map_frame * map.CenterOf(cell));
    }
    for (const Frontier& frontier : explorer.RealFrontiers()) {
      for (const CellIndex& cell : frontier.cells) layer.frontier_cells.push_back(robot.map_frame * map.CenterOf(cell));
    }
    if (explorer.trace()) {
      for (const Frontier& frontier : explorer.trace()->virtual_frontiers()) {
        for (const CellIndex& cell : frontier.cells) {
          layer.virtual_frontier_cells.push_back(robot.map_frame * map.CenterOf(cell));
        }
      }
      for (const TracePose& pose : explorer.trace()->remembered_poses()) {
        layer.trace_poses.push_back(robot.map_frame * pose.position);
      }
    }
    layers.clusters.push_back(std::move(layer));
  }
  return layers;
}

}  // namespace

RunOutcome RunBatch(const RunConfig& config, const GroundTruthMap& map, TimingStats* timing,
                    const ProgressCallback& progress, double progress_period_s, std::optional<double> layers_at_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Independent streams: placing robots must not shift the noise sequence.
  std::mt19937_64 start_rng(config.seed);
  std::mt19937_64 noise_rng(config.seed ^ 0x9e3779b97f4a7c15ULL);

  const std::vector<Pose2> starts = ChooseStartPoses(map, config.robots, config.starts,
                                                     config.robot.radius_m, start_rng, config.source);
  const RobotMotion motion(map, config.robot);
  ExplorableAreaOptions explorable_options;
  explorable_options.robot_radius_m = config.robot.radius_m;
  explorable_options.lidar = config.lidar;
  std::vector<std::uint8_t> explorable;
  {
    ScopedTimer timer(timing, "explorable_area");
    explorable = ExplorableCells(map, starts.front().position(), explorable_options);
  }
  CoverageTracker coverage(map, std::move(explorable));
  std::vector<SimulatedRobot> robots(config.robots);
  for (int id = 0; id < config.robots; ++id) {
    SimulatedRobot& robot = robots[id];
    robot.world_pose = starts[id];
    robot.map_frame = starts[id];
    robot.explorer = std::make_unique<Explorer>(
        config.exploration, MakeExplorationStrategy(config.method, config.exploration.alpha), timing);
    robot.outcome.id = id;
    robot.outcome.start = starts[id];
  }

  const double step_s = config.simulation.step_s;
  const long scan_every = StepsPer(1.0 / config.simulation.scan_rate_hz, step_s);
  const long coverage_every = StepsPer(config.simulation.coverage_period_s, step_s);
  const long trajectory_every = StepsPer(config.simulation.trajectory_period_s, step_s);
  const long progress_every = StepsPer(progress_period_s, step_s);
  const long last_step = std::lround(config.time_limit_s / step_s);

  std::optional<OracleMeeting> oracle;
  if (config.robots > 1) {
    ScopedTimer timer(timing, "oracle_meeting");
    std::vector<Point2> start_positions;
    for (const Pose2& start : starts) start_positions.push_back(start.position());
    oracle = ComputeOracleMeeting(map, start_positions, config.robot.radius_m, config.robot.max_speed_mps);
  }
  const long link_every = StepsPer(config.team.link_period_s, step_s);
  Team team(config.robots, config.team, config.seed ^ 0x2545f4914f6cdd1dULL);
  std::vector<TeamMember> members;
  for (SimulatedRobot& robot : robots) members.push_back({robot.explorer.get(), robot.world_pose, robot.map_frame});

  RunOutcome outcome;
  outcome.end_reason = "time_limit";
  long step = 0;
  for (;; ++step) {
    const double time_s = step * step_s;
    for (size_t id = 0; id < robots.size(); ++id) members[id].world_pose = robots[id].world_pose;
    if (config.robots > 1) {
      ScopedTimer timer(timing, "team");
      if (step % link_every == 0) team.UpdateLinks(time_s, map, members);
      team.TickElections(time_s);
    }
    if (layers_at_s && !outcome.layers && time_s >= *layers_at_s - 1e-9) {
      outcome.layers = TakeLayers(time_s, config, robots, team);
    }
    if (config.robots > 1 && team.largest_cluster_size() == config.robots) {
      outcome.end_reason = "rendezvous";
      outcome.rendezvous_time_s = time_s;
      break;
    }
    bool all_finished = true;
    for (size_t id = 0; id < robots.size(); ++id) {
      SimulatedRobot& robot = robots[id];
      const Pose2 local_pose = robot.map_frame.inverse() * robot.world_pose;
      if (step % scan_every == 0) {
        LaserScan scan;
        {
          ScopedTimer timer(timing, "scan");
          scan = SimulateScan(map, robot.world_pose, config.lidar, noise_rng);
        }
        const std::vector<CellClassChange> changes = robot.explorer->IntegrateScan(local_pose, scan);
        {
          ScopedTimer timer(timing, "coverage");
          coverage.Update(robot.explorer->map(), robot.map_frame, changes);
        }
        // Followers keep sensing into the cluster's map, which is the map
        // their leader explores with (the scan reaches it over the bus).
        if (const auto shared = team.ShareScan(static_cast<int>(id), local_pose, scan, members)) {
          ScopedTimer timer(timing, "coverage");
          coverage.Update(robots[shared->first].explorer->map(), robots[shared->first].map_frame, shared->second);
        }
      }
      if (step % trajectory_every == 0) robot.outcome.trajectory.push_back({time_s, robot.world_pose});
      const VelocityCommand command = team.Command(static_cast<int>(id), time_s, members);
      // A cluster is done when its leader has run out of frontiers.
      const std::optional<int> leader = team.leader_of(static_cast<int>(id));
      const bool done = robot.explorer->finished() || (leader && robots[*leader].explorer->finished());
      if (done) {
        if (!robot.outcome.finished_exploring) {
          robot.outcome.finished_exploring = true;
          robot.outcome.finish_time_s = time_s;
        }
        continue;
      }
      all_finished = false;
      const Point2 before = robot.world_pose.position();
      motion.Step(command, step_s, noise_rng, &robot.world_pose);
      robot.outcome.distance_m += (robot.world_pose.position() - before).norm();
    }
    if (step % coverage_every == 0) outcome.coverage_series.emplace_back(time_s, coverage.coverage());
    if (progress && step % progress_every == 0) progress(time_s, coverage.coverage());
    if (all_finished) {
      outcome.end_reason = "exploration_complete";
      break;
    }
    if (step >= last_step) break;
  }
  // A run that ended before the asked time shows its end.
  if (layers_at_s && !outcome.layers) outcome.layers = TakeLayers(step * step_s, config, robots, team);
  if (oracle) outcome.oracle_time_s = oracle->time_s;
  outcome.cluster_times_s = team.cluster_times_s();
  outcome.cluster_events = team.events();
  for (int id = 0; id < config.robots; ++id) outcome.final_leaders.push_back(team.leader_of(id));
  outcome.sim_time_s = step * step_s;
  if (outcome.coverage_series.empty() || outcome.coverage_series.back().first != outcome.sim_time_s) {
    outcome.coverage_series.emplace_back(outcome.sim_time_s, coverage.coverage());
  }
  for (SimulatedRobot& robot : robots) {
    if (robot.outcome.trajectory.back().time_s != outcome.sim_time_s) {
      robot.outcome.trajectory.push_back({outcome.sim_time_s, robot.world_pose});
    }
    robot.outcome.stats = robot.explorer->stats();
    outcome.robots.push_back(std::move(robot.outcome));
  }
  outcome.coverage = coverage.coverage();
  outcome.known_free_area_m2 = coverage.known_free_area_m2();
  outcome.free_area_m2 = coverage.free_area_m2();
  outcome.explorable_coverage = coverage.explorable_coverage();
  outcome.explorable_area_m2 = coverage.explorable_area_m2();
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
