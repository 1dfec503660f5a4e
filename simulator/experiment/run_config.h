// Everything a batch run is configured by, with the defaults of the paper and
// the authors' code inline. JSON configs are parsed and validated here and
// nowhere else: unknown keys, wrong types and out-of-range values are errors
// that name the source, the key and the value.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agent/explorer.h"
#include "simulator/world/lidar.h"
#include "simulator/world/robot_motion.h"
#include "simulator/world/start_poses.h"
#include "simulator/experiment/team_options.h"

namespace rendezvous {

struct SimulationOptions {
  double step_s = 0.1;              // Physics and control period.
  double scan_rate_hz = 2.0;        // Lidar scans integrated into the maps per second.
  double coverage_period_s = 10.0;  // Coverage-over-time sampling.
  double trajectory_period_s = 1.0; // Pose sampling for result.json.
};

struct RunConfig {
  std::string description;   // Free text, copied into result.json.
  std::string map = "ring";  // A shipped map's name or a path to a ROS map YAML.
  int robots = 1;
  std::string method = "fbe";
  std::uint64_t seed = 1;
  double time_limit_s = 7200.0;
  bool write_png = true;
  SimulationOptions simulation;
  RobotOptions robot;
  LidarOptions lidar;
  StartOptions starts;
  ExplorerOptions exploration;
  TeamOptions team;

  // Where the config came from (named in errors found later, e.g. when
  // placing robots) and the directory `map` is resolved against.
  std::string source = "config";
  std::string base_directory = ".";
  // Set when `map` came from the command line ("--set map=..."): the path is
  // then relative to the working directory, and errors name the option.
  std::string map_source;
};

// Parses and validates a config file, then applies `overrides` ("key=value",
// dotted keys; values parsed as JSON, else taken as strings). Throws InputError.
RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides = {});

// Same, from JSON already in memory; `source` names it in errors.
RunConfig ParseRunConfig(const nlohmann::json& json, const std::string& source,
                         const std::vector<std::string>& overrides = {});

// The config as JSON with every key (defaults filled in), as result.json records it.
nlohmann::json ToJson(const RunConfig& config);

// Every key of the options table, in its order: the default and what the
// key accepts (simulator/experiment/config_reference.h adds what it means).
struct ConfigKey {
  std::string key;
  nlohmann::json default_value;
  std::string accepts;
};
std::vector<ConfigKey> ConfigKeys();

// Resolves `config.map` to a YAML path: a shipped map name ("ring", "intel",
// ...) or a path, relative to the config's directory (or, given with --set,
// to the working directory). Throws InputError.
std::string ResolveMapPath(const RunConfig& config);

// Directory holding the shipped maps (RENDEZVOUS_MAPS_DIR overrides it).
std::string ShippedMapsDirectory();
std::vector<std::string> ShippedMapNames();

}  // namespace rendezvous
