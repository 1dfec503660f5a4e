#include "simulator/experiment/run_result.h"

#include "common/input_error.h"

namespace rendezvous {
namespace {

constexpr struct {
  EndReason reason;
  const char* name;
} kEndReasons[] = {{EndReason::kRendezvous, "rendezvous"},
                   {EndReason::kExplorationComplete, "exploration_complete"},
                   {EndReason::kTimeLimit, "time_limit"},
                   {EndReason::kRunning, "running"}};

}  // namespace

const char* ToString(EndReason reason) {
  for (const auto& entry : kEndReasons) {
    if (entry.reason == reason) return entry.name;
  }
  return "?";
}

EndReason EndReasonFromString(const std::string& text, const std::string& source) {
  for (const auto& entry : kEndReasons) {
    if (text == entry.name) return entry.reason;
  }
  throw InputError(source + ": end_reason '" + text + "' is not rendezvous, exploration_complete, time_limit or running");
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
        {"short_frontiers_since_s",
         robot.stats.short_frontiers_since_s ? json(*robot.stats.short_frontiers_since_s) : json(nullptr)},
        {"unknown_space_since_s",
         robot.stats.unknown_space_since_s ? json(*robot.stats.unknown_space_since_s) : json(nullptr)},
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
    events.push_back({{"time_s", event.time_s}, {"kind", ToString(event.kind)}, {"clusters", event.clusters}});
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
      {"end_reason", ToString(outcome.end_reason)},
      {"rendezvous", outcome.end_reason == EndReason::kRendezvous},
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
    outcome.end_reason = EndReasonFromString(result.at("end_reason").get<std::string>(), source);
    outcome.rendezvous_time_s = optional_double(result.at("time_s"));
    for (const json& time_s : result.at("cluster_times_s")) outcome.cluster_times_s.push_back(optional_double(time_s));
    for (const json& event : result.at("cluster_events")) {
      outcome.cluster_events.push_back({event.at("time_s").get<double>(),
                                        ClusterEventKindFromString(event.at("kind").get<std::string>(), source),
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
