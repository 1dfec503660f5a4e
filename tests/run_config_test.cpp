#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/input_error.h"
#include "simulator/experiment/config_reference.h"
#include "simulator/experiment/run_config.h"

namespace rendezvous {
namespace {

using nlohmann::json;

std::string ErrorOf(const json& config, const std::vector<std::string>& overrides = {}) {
  try {
    ParseRunConfig(config, "test.json", overrides);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("run config: every key of the options table has a meaning in the reference, and every meaning a key") {
  CHECK(KeysWithoutMeaning().empty());
  CHECK(MeaningsWithoutKey().empty());
  CHECK(ConfigKeys().size() > 60);
  const std::string table = ConfigReferenceMarkdown();
  for (const ConfigKey& key : ConfigKeys()) CHECK(table.find("| `" + key.key + "` |") != std::string::npos);
}

TEST_CASE("run config: defaults are the paper's parameters") {
  const RunConfig config = ParseRunConfig(json::object(), "test.json");
  CHECK(config.method == "fbe");
  CHECK(config.robots == 1);
  CHECK(config.time_limit_s == 7200.0);
  CHECK(config.robot.max_speed_mps == 0.3);
  CHECK(config.robot.radius_m == 0.105);
  CHECK(config.lidar.range_m == 10.0);
  CHECK(config.lidar.beam_count == 360);
  CHECK(config.exploration.alpha == 0.25);
  CHECK(config.exploration.virtual_extra_distance_m == 0.0);  // The paper's FBR.
  CHECK_FALSE(config.exploration.fbe_skips_traced_frontiers);  // Yamauchi's FBE.
  CHECK(config.exploration.frontier_length == FrontierLength::kCells);  // explore_lite's.
  CHECK(config.exploration.min_frontier_length_m == 1.5);
  CHECK(config.exploration.progress_timeout_s == 15.0);
  CHECK(config.exploration.mapping.resolution_m == 0.05);
  CHECK(config.team.regroup_timeout_s == 30.0);  // Not in the paper (its code never splits a cluster).
  CHECK(config.team.links.hold_s == 2.0);         // Neither is this.
  CHECK(config.team.frame_match_period_s == 5.0);  // Nor this.
}

TEST_CASE("run config: nested keys and --set overrides are applied, derived fields follow") {
  const RunConfig config = ParseRunConfig({{"lidar", {{"range_m", 8.0}}}, {"robot", {{"radius_m", 0.2}}}},
                                          "test.json", {"seed=42", "map=office", "exploration.distance=path", "exploration.frontier_length=extent"});
  CHECK(config.lidar.range_m == 8.0);
  CHECK(config.seed == 42u);
  CHECK(config.map == "office");
  CHECK(config.exploration.distance == FrontierDistance::kPath);
  CHECK(config.exploration.frontier_length == FrontierLength::kExtent);
  CHECK(config.exploration.costmap.robot_radius_m == 0.2);
}

TEST_CASE("run config: unknown keys, wrong types and out-of-range values name the key and value") {
  CHECK(ErrorOf({{"robts", 3}}) == "test.json: unknown key 'robts' (did you mean 'robots'?)");
  CHECK(ErrorOf({{"lidar", {{"range", 3}}}}) == "test.json: unknown key 'lidar.range' (did you mean 'lidar.range_m'?)");
  CHECK(ErrorOf({{"colour", 3}}) == "test.json: unknown key 'colour'");  // Nothing close.
  CHECK(ErrorOf({{"robots", 0}}) == "test.json: key 'robots': value 0 must be an integer in [1, 64]");
  CHECK(ErrorOf({{"robots", 2.5}}) == "test.json: key 'robots': value 2.5 must be an integer in [1, 64]");
  CHECK(ErrorOf({{"lidar", {{"range_m", -3}}}}) ==
        "test.json: key 'lidar.range_m': value -3 must be a number in (0, 100]");
  CHECK(ErrorOf({{"method", "random"}}) == "test.json: key 'method': value \"random\" must be one of: fbe, fbr");
  CHECK(ErrorOf({{"exploration", {{"frontier_length", "area"}}}}) ==
        "test.json: key 'exploration.frontier_length': value \"area\" must be one of: cells, extent");
  CHECK(ErrorOf({{"lidar", 5}}) == "test.json: key 'lidar': value 5 must be an object");
  CHECK(ErrorOf({{"seed", -1}}) == "test.json: key 'seed': value -1 must be a non-negative integer");
  CHECK(ErrorOf({{"team", {{"regroup_timeout_s", -1}}}}) ==
        "test.json: key 'team.regroup_timeout_s': value -1 must be a number in [0, 10000]");
  CHECK(ErrorOf({{"team", {{"link_hold_s", 61}}}}) ==
        "test.json: key 'team.link_hold_s': value 61 must be a number in [0, 60]");
  CHECK(ErrorOf({{"team", {{"frame_match_period_s", -5}}}}) ==
        "test.json: key 'team.frame_match_period_s': value -5 must be a number in [0, 10000]");
  CHECK(ErrorOf(json::object(), {"lidar.range_m=abc"}) ==
        "--set lidar.range_m=abc: key 'lidar.range_m': value \"abc\" must be a number");
  CHECK(ErrorOf(json::object(), {"nonsense"}) == "--set nonsense: expected key=value");
  CHECK(ErrorOf({{"robots", 2}, {"starts", {{"poses", {{1, 2, 0}}}}}}) ==
        "test.json: key 'starts.poses': 1 poses given for 2 robots");
  CHECK(ErrorOf({{"starts", {{"poses", {{1, "x", 0}}}}}}) ==
        "test.json: key 'starts.poses[0]': value [1,\"x\",0] must be [x, y, theta] in metres and radians");
}

TEST_CASE("run config: ToJson lists every key and parses back to the same config") {
  RunConfig config = ParseRunConfig({{"robots", 3}, {"lidar", {{"beam_count", 180}}}}, "test.json");
  const json written = ToJson(config);
  CHECK(written["robots"] == 3);
  CHECK(written["lidar"]["beam_count"] == 180);
  CHECK(written["exploration"]["distance"] == "straight_line");
  CHECK(ToJson(ParseRunConfig(written, "round-trip")) == written);
}

TEST_CASE("run config: every shipped config file loads and names a shipped map that exists") {
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(RENDEZVOUS_SOURCE_DIR "/config")) {
    if (entry.path().extension() != ".json") continue;
    const RunConfig config = LoadRunConfig(entry.path().string());
    CHECK_MESSAGE(std::filesystem::exists(ResolveMapPath(config)), entry.path());
    ++loaded;
  }
  CHECK(loaded >= 5);
}

TEST_CASE("run config: a missing or garbled file is a one-line error naming it") {
  CHECK_THROWS_WITH_AS(LoadRunConfig("/nonexistent/x.json"), "/nonexistent/x.json: cannot open config file",
                       InputError);
  const std::string path = std::filesystem::temp_directory_path() / "rendezvous_garbled_config.json";
  { std::ofstream(path) << "{\"robots\": 3,"; }
  CHECK_THROWS_WITH_AS(LoadRunConfig(path), (path + ": not valid JSON").c_str(), InputError);
  std::filesystem::remove(path);
  const std::string directory = std::filesystem::temp_directory_path().string();
  CHECK_THROWS_WITH_AS(LoadRunConfig(directory), (directory + ": is a directory, not a config file").c_str(),
                       InputError);
}

TEST_CASE("run config: nesting past 64 levels and a key given twice are errors, found while parsing") {
  const std::string path = std::filesystem::temp_directory_path() / "rendezvous_hostile_config.json";
  // 100,000 levels once overflowed the stack (SIGSEGV).
  for (const int depth : {100000, 65}) {
    CAPTURE(depth);
    { std::ofstream(path) << "{\"seed\": " << std::string(depth, '[') << std::string(depth, ']') << "}"; }
    CHECK_THROWS_WITH_AS(LoadRunConfig(path), (path + ": JSON nested deeper than 64 levels").c_str(), InputError);
  }
  { std::ofstream(path) << "{\"robots\": 3, \"team\": {\"comm_range_m\": 5}, \"robots\": 4}"; }
  CHECK_THROWS_WITH_AS(LoadRunConfig(path), (path + ": key 'robots' appears twice in one object").c_str(),
                       InputError);
  // The same key in two objects is fine.
  { std::ofstream(path) << "{\"robots\": 3, \"starts\": {\"poses\": [[1, 1, 0], [2, 2, 0], [3, 3, 0]]}}"; }
  CHECK(LoadRunConfig(path).robots == 3);
  std::filesystem::remove(path);
  // --set values get the same checks.
  CHECK(ErrorOf(json::object(), {"seed=" + std::string(100, '[') + std::string(100, ']')}) ==
        "--set seed=" + std::string(100, '[') + std::string(100, ']') + ": JSON nested deeper than 64 levels");
}

}  // namespace
}  // namespace rendezvous
