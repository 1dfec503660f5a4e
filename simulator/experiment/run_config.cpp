#include "simulator/experiment/run_config.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <functional>
#include <sstream>
#include <utility>

#include "common/input_error.h"
#include "common/json_input.h"
#include "common/text.h"

namespace rendezvous {
namespace {

using nlohmann::json;

std::string Show(const json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

[[noreturn]] void Fail(const std::string& source, const std::string& key, const json& value,
                       const std::string& problem) {
  throw InputError(source + ": key '" + key + "': value " + Show(value) + " " + problem);
}

// "(0, 100]" or "[0, 100]".
std::string Interval(double min, double max, bool min_open) {
  return std::string(min_open ? "(" : "[") + FormatNumber(min) + ", " + FormatNumber(max) + "]";
}

// One settable key: how to read it from JSON, how to write it back, and
// what it accepts (for the reference).
struct Option {
  std::string key;
  std::function<void(const json&, const std::string& source)> read;
  std::function<json()> write;
  std::string accepts;
};

std::string OrList(const std::vector<std::string>& names) {
  std::string list;
  for (size_t i = 0; i < names.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + ("`" + names[i] + "`");
  }
  return list;
}

class OptionTable {
 public:
  explicit OptionTable(RunConfig& config) { Build(config); }

  const Option* Find(const std::string& key) const {
    for (const Option& option : options_) {
      if (option.key == key) return &option;
    }
    return nullptr;
  }
  bool IsSection(const std::string& key) const {
    for (const Option& option : options_) {
      if (option.key.rfind(key + ".", 0) == 0) return true;
    }
    return false;
  }
  const std::vector<Option>& options() const { return options_; }

 private:
  void Number(const std::string& key, double& field, double min, double max, bool min_open) {
    options_.push_back(
        {key,
         [&field, key, min, max, min_open](const json& value, const std::string& source) {
           if (!value.is_number()) Fail(source, key, value, "must be a number");
           const double number = value.get<double>();
           if (!std::isfinite(number) || number > max || number < min || (min_open && number == min)) {
             Fail(source, key, value, "must be a number in " + Interval(min, max, min_open));
           }
           field = number;
         },
         [&field] { return json(field); },
         "number in " + Interval(min, max, min_open)});
  }
  void Integer(const std::string& key, int& field, int min, int max) {
    options_.push_back({key,
                        [&field, key, min, max](const json& value, const std::string& source) {
                          if (!value.is_number_integer() || value.get<long long>() < min ||
                              value.get<long long>() > max) {
                            Fail(source, key, value,
                                 "must be an integer in [" + std::to_string(min) + ", " +
                                     std::to_string(max) + "]");
                          }
                          field = value.get<int>();
                        },
                        [&field] { return json(field); },
                        "integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]"});
  }
  void Boolean(const std::string& key, bool& field) {
    options_.push_back({key,
                        [&field, key](const json& value, const std::string& source) {
                          if (!value.is_boolean()) Fail(source, key, value, "must be true or false");
                          field = value.get<bool>();
                        },
                        [&field] { return json(field); },
                        "`true` or `false`"});
  }
  void Text(const std::string& key, std::string& field, std::vector<std::string> allowed,
            bool may_be_empty = false) {
    options_.push_back({key,
                        [&field, key, allowed, may_be_empty](const json& value, const std::string& source) {
                          if (!value.is_string() || (!may_be_empty && value.get<std::string>().empty())) {
                            Fail(source, key, value, may_be_empty ? "must be a string" : "must be a non-empty string");
                          }
                          const std::string text = value.get<std::string>();
                          if (!allowed.empty() &&
                              std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
                            std::string list;
                            for (const std::string& name : allowed) list += (list.empty() ? "" : ", ") + name;
                            Fail(source, key, value, "must be one of: " + list);
                          }
                          field = text;
                        },
                        [&field] { return json(field); },
                        allowed.empty() ? (may_be_empty ? "text" : "non-empty text") : OrList(allowed)});
  }

  // A key whose value is one of `names`, each standing for an enumerator.
  template <typename Enum>
  void Choice(const std::string& key, Enum& field, std::vector<std::pair<std::string, Enum>> names) {
    options_.push_back({key,
                        [&field, key, names](const json& value, const std::string& source) {
                          std::string list;
                          for (const auto& [name, enumerator] : names) {
                            if (value == name) {
                              field = enumerator;
                              return;
                            }
                            list += (list.empty() ? "" : ", ") + name;
                          }
                          Fail(source, key, value, "must be one of: " + list);
                        },
                        [&field, names] {
                          for (const auto& [name, enumerator] : names) {
                            if (enumerator == field) return json(name);
                          }
                          return json(nullptr);
                        },
                        [&names] {
                          std::vector<std::string> list;
                          for (const auto& name : names) list.push_back(name.first);
                          return OrList(list);
                        }()});
  }

  void Build(RunConfig& c) {
    Text("description", c.description, {}, /*may_be_empty=*/true);
    Text("map", c.map, {});
    Integer("robots", c.robots, 1, 64);
    Text("method", c.method, {"fbe", "fbr"});
    options_.push_back({"seed",
                        [&c](const json& value, const std::string& source) {
                          if (!value.is_number_integer() || (!value.is_number_unsigned() && value.get<long long>() < 0)) {
                            Fail(source, "seed", value, "must be a non-negative integer");
                          }
                          c.seed = value.get<std::uint64_t>();
                        },
                        [&c] { return json(c.seed); },
                        "integer >= 0"});
    Number("time_limit_s", c.time_limit_s, 0.0, 1e7, true);
    Boolean("write_png", c.write_png);

    SimulationOptions& sim = c.simulation;
    Number("simulation.step_s", sim.step_s, 0.001, 1.0, false);
    Number("simulation.scan_rate_hz", sim.scan_rate_hz, 0.0, 100.0, true);
    Number("simulation.coverage_period_s", sim.coverage_period_s, 0.0, 1e6, true);
    Number("simulation.trajectory_period_s", sim.trajectory_period_s, 0.0, 1e6, true);

    RobotOptions& robot = c.robot;
    Number("robot.radius_m", robot.radius_m, 0.0, 2.0, true);
    Number("robot.max_speed_mps", robot.max_speed_mps, 0.0, 5.0, true);
    Number("robot.max_turn_rate_rps", robot.max_turn_rate_rps, 0.0, 10.0, true);
    Number("robot.speed_noise_fraction", robot.speed_noise_fraction, 0.0, 0.5, false);
    Number("robot.turn_noise_fraction", robot.turn_noise_fraction, 0.0, 0.5, false);

    LidarOptions& lidar = c.lidar;
    Number("lidar.range_m", lidar.range_m, 0.0, 100.0, true);
    Integer("lidar.beam_count", lidar.beam_count, 4, 10000);
    Number("lidar.range_noise_stddev_m", lidar.range_noise_stddev_m, 0.0, 1.0, false);

    StartOptions& starts = c.starts;
    Number("starts.min_separation_m", starts.min_separation_m, 0.0, 1000.0, false);
    Number("starts.min_clearance_m", starts.min_clearance_m, 0.0, 5.0, false);
    Boolean("starts.out_of_sight", starts.out_of_sight);
    options_.push_back(
        {"starts.poses",
         [&starts](const json& value, const std::string& source) {
           const std::string key = "starts.poses";
           if (!value.is_array()) Fail(source, key, value, "must be a list of [x, y, theta]");
           starts.poses.clear();
           for (size_t i = 0; i < value.size(); ++i) {
             const json& pose = value[i];
             const bool valid = pose.is_array() && pose.size() == 3 &&
                                std::all_of(pose.begin(), pose.end(), [](const json& number) {
                                  return number.is_number() && std::isfinite(number.get<double>());
                                });
             if (!valid) {
               Fail(source, key + "[" + std::to_string(i) + "]", pose, "must be [x, y, theta] in metres and radians");
             }
             starts.poses.push_back({pose[0].get<double>(), pose[1].get<double>(), pose[2].get<double>()});
           }
         },
         [&starts] {
           json poses = json::array();
           for (const Pose2& pose : starts.poses) poses.push_back({pose.x, pose.y, pose.theta});
           return poses;
         },
         "`[[x, y, theta], ...]` (m, rad), one per robot, or `[]`"});

    ExplorerOptions& e = c.exploration;
    Number("mapping.resolution_m", e.mapping.resolution_m, 0.005, 1.0, false);
    Number("exploration.alpha", e.alpha, 0.0, 1.0, false);
    Number("exploration.virtual_extra_distance_m", e.virtual_extra_distance_m, 0.0, 1e6, false);
    Boolean("exploration.fbe_skips_traced_frontiers", e.fbe_skips_traced_frontiers);
    Number("exploration.min_frontier_length_m", e.min_frontier_length_m, 0.0, 100.0, false);
    Boolean("exploration.short_frontiers_before_finishing", e.short_frontiers_before_finishing);
    Number("exploration.short_frontier_min_length_m", e.short_frontier_min_length_m, 0.0, 100.0, false);
    Choice("exploration.frontier_length", e.frontier_length,
           {{"cells", FrontierLength::kCells}, {"extent", FrontierLength::kExtent}});
    Choice("exploration.distance", e.distance,
           {{"straight_line", FrontierDistance::kStraightLine}, {"path", FrontierDistance::kPath}});
    Boolean("exploration.plan_through_unknown", e.planner.unknown_is_free);
    Choice("exploration.goal_handling", e.goal_handling,
           {{"ours", GoalHandling::kOurs}, {"authors", GoalHandling::kAuthors}});
    Number("exploration.stand_still_timeout_s", e.stand_still_timeout_s, 0.0, 1e4, true);
    Number("exploration.stuck_for_good_s", e.stuck_for_good_s, 0.0, 1e6, true);
    Number("exploration.goal_tolerance_m", e.goal_tolerance_m, 0.0, 10.0, true);
    Number("exploration.reselect_period_s", e.reselect_period_s, 0.0, 1e4, true);
    Number("exploration.progress_timeout_s", e.progress_timeout_s, 0.0, 1e4, true);
    Number("exploration.blacklist_radius_m", e.blacklist_radius_m, 0.0, 10.0, false);
    Number("exploration.safety_margin_m", e.costmap.safety_margin_m, 0.0, 1.0, false);
    Number("exploration.caution_radius_m", e.costmap.caution_radius_m, 0.0, 5.0, false);
    Number("exploration.lookahead_m", e.lookahead_m, 0.0, 5.0, true);
    Number("exploration.stuck_timeout_s", e.stuck_timeout_s, 0.0, 1e4, true);

    TeamOptions& team = c.team;
    Choice("team.cluster_model", team.links.model, {{"ours", ClusterModel::kOurs}, {"authors", ClusterModel::kAuthors}});
    Number("team.follower_vanish_s", team.links.follower_vanish_s, 0.0, 1e6, false);
    Number("team.comm_range_m", team.links.range_m, 0.0, 1000.0, true);
    Boolean("team.line_of_sight", team.links.require_line_of_sight);
    Number("team.link_period_s", team.link_period_s, 0.0, 60.0, true);
    Number("team.link_hold_s", team.links.hold_s, 0.0, 60.0, false);
    Number("team.follow_distance_m", team.follow_distance_m, 0.0, 10.0, true);
    Number("team.wait_for_followers_m", team.wait_for_followers_m, 0.0, 100.0, false);
    Number("team.max_wait_for_followers_s", team.max_wait_for_followers_s, 0.0, 1e4, false);
    Number("team.regroup_timeout_s", team.regroup_timeout_s, 0.0, 1e4, false);
    Number("team.relative_pose_noise_m", team.relative_pose_noise_m, 0.0, 1.0, false);
    Number("team.relative_pose_noise_rad", team.relative_pose_noise_rad, 0.0, 1.0, false);
    Number("team.frame_match_period_s", team.frame_match_period_s, 0.0, 1e4, false);
    Number("team.bus_latency_s", team.bus.latency_s, 0.0, 10.0, false);
    Number("team.bus_loss_probability", team.bus.loss_probability, 0.0, 0.95, false);
    Number("team.heartbeat_period_s", team.election.heartbeat_period_s, 0.0, 60.0, true);
    Number("team.peer_timeout_s", team.election.peer_timeout_s, 0.0, 600.0, true);
    Number("team.agent_period_s", team.agent_period_s, 0.0, 60.0, true);
    Number("team.agent_period_spread", team.agent_period_spread, 0.0, 0.9, false);
    Number("team.merge_compute_s", team.merge_compute_s, 0.0, 60.0, false);

    ExplorationTraceOptions& trace = e.trace;
    Number("trace.pose_period_s", trace.pose_period_s, 0.0, 1e4, true);
    Number("trace.footprint_radius_m", trace.footprint_radius_m, 0.0, 50.0, true);
    Number("trace.decay_time_s", trace.decay_time_s, 0.0, 1e6, true);
    Integer("trace.poses_per_virtual_frontier", trace.poses_per_virtual_frontier, 1, 100000);
    Number("trace.min_virtual_frontier_length_m", trace.min_virtual_frontier_length_m, 0.0, 100.0, false);
    Choice("trace.virtual_frontier_geometry", trace.geometry,
           {{"ours", VirtualFrontierGeometry::kBatchContour}, {"authors", VirtualFrontierGeometry::kAuthors}});
  }

  std::vector<Option> options_;
};

void ApplyValue(const OptionTable& table, const std::string& key, const json& value,
                const std::string& source) {
  if (const Option* option = table.Find(key)) {
    option->read(value, source);
    return;
  }
  if (table.IsSection(key)) {
    if (!value.is_object()) Fail(source, key, value, "must be an object");
    for (auto it = value.begin(); it != value.end(); ++it) {
      ApplyValue(table, key + "." + it.key(), it.value(), source);
    }
    return;
  }
  // A typo is most likely of a key (or section) at the same depth.
  std::vector<std::string> names;
  for (const Option& option : table.options()) {
    for (size_t dot = option.key.find('.'); dot != std::string::npos; dot = option.key.find('.', dot + 1)) {
      names.push_back(option.key.substr(0, dot));
    }
    names.push_back(option.key);
  }
  throw InputError(source + ": unknown key '" + key + "'" + DidYouMean(key, names));
}

// Fields derived from others, filled after every value is read.
void Finish(RunConfig& config) {
  config.exploration.costmap.robot_radius_m = config.robot.radius_m;
  config.exploration.max_speed_mps = config.robot.max_speed_mps;
  config.exploration.max_turn_rate_rps = config.robot.max_turn_rate_rps;
}

}  // namespace

RunConfig ParseRunConfig(const json& json_config, const std::string& source,
                         const std::vector<std::string>& overrides) {
  RunConfig config;
  OptionTable table(config);
  if (!json_config.is_object()) throw InputError(source + ": the config must be a JSON object");
  for (auto it = json_config.begin(); it != json_config.end(); ++it) {
    ApplyValue(table, it.key(), it.value(), source);
  }
  for (const std::string& assignment : overrides) {
    const std::string where = "--set " + assignment;
    const size_t equals = assignment.find('=');
    if (equals == std::string::npos || equals == 0) {
      throw InputError(where + ": expected key=value");
    }
    const std::string key = assignment.substr(0, equals), text = assignment.substr(equals + 1);
    json value = ParseJsonChecked(text, where);
    if (value.is_discarded()) value = text;  // Bare words are strings: --set map=office.
    ApplyValue(table, key, value, where);
    if (key == "map") config.map_source = where;
  }
  if (!config.starts.poses.empty() && static_cast<int>(config.starts.poses.size()) != config.robots) {
    throw InputError(source + ": key 'starts.poses': " + std::to_string(config.starts.poses.size()) +
                     " poses given for " + std::to_string(config.robots) + " robots");
  }
  Finish(config);
  return config;
}

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) {
    RunConfig config = ParseRunConfig(json::object(), "built-in defaults", overrides);
    config.source = "built-in defaults";
    return config;
  }
  const json json_config = ReadJsonFile(path, "config file");
  RunConfig config = ParseRunConfig(json_config, path, overrides);
  config.source = path;
  config.base_directory = std::filesystem::path(path).parent_path().string();
  if (config.base_directory.empty()) config.base_directory = ".";
  return config;
}

std::vector<ConfigKey> ConfigKeys() {
  RunConfig defaults;
  OptionTable table(defaults);
  std::vector<ConfigKey> keys;
  for (const Option& option : table.options()) keys.push_back({option.key, option.write(), option.accepts});
  return keys;
}

json ToJson(const RunConfig& config) {
  RunConfig copy = config;
  OptionTable table(copy);
  json result = json::object();
  for (const Option& option : table.options()) {
    json* node = &result;
    std::stringstream parts(option.key);
    std::string part;
    std::vector<std::string> path;
    while (std::getline(parts, part, '.')) path.push_back(part);
    for (size_t i = 0; i + 1 < path.size(); ++i) node = &(*node)[path[i]];
    (*node)[path.back()] = option.write();
  }
  return result;
}

std::string ShippedMapsDirectory() {
  if (const char* directory = std::getenv("RENDEZVOUS_MAPS_DIR")) return directory;
  return RENDEZVOUS_SOURCE_DIR "/maps";
}

std::vector<std::string> ShippedMapNames() {
  return {"ring",          "office",        "intel",           "campus-1",         "campus-2",
          "authors-ring", "authors-office", "authors-intel", "authors-campus-1", "authors-campus-2"};
}

std::string ResolveMapPath(const RunConfig& config) {
  const std::vector<std::string> names = ShippedMapNames();
  if (std::find(names.begin(), names.end(), config.map) != names.end()) {
    const std::string directory = ShippedMapsDirectory();
    // The authors' buildings, traced from their result videos, are in maps/authors/.
    const std::string authors = "authors-";
    if (config.map.compare(0, authors.size(), authors) == 0) {
      return directory + "/authors/" + config.map.substr(authors.size()) + ".yaml";
    }
    return config.map == "intel" ? directory + "/intel/intel.yaml" : directory + "/" + config.map + ".yaml";
  }
  // A map given with --set is the user's path, relative to where they are;
  // one in the config file is relative to the file.
  const bool set_on_command_line = !config.map_source.empty();
  std::filesystem::path path(config.map);
  if (path.is_relative() && !set_on_command_line) path = std::filesystem::path(config.base_directory) / path;
  const std::string where = set_on_command_line ? config.map_source : config.source + ": key 'map'";
  std::error_code error;
  if (!std::filesystem::exists(path, error)) {
    std::string list;
    for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
    throw InputError(where + ": value \"" + config.map + "\" is neither a shipped map (" + list +
                     ") nor an existing file ('" + path.string() + "')" + DidYouMean(config.map, names));
  }
  return path.string();
}

}  // namespace rendezvous
