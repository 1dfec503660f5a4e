// End-to-end tests of the `rendezvous` executable: bad configs, maps and
// starts exit 2 with one diagnostic line and leave no output behind; help,
// map commands and a tiny run work; runs are deterministic for a seed.
#include <doctest/doctest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <system_error>
#include <vector>


#include "tests/cli_runner.h"
#include "tests/temp_dir.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using testing::CheckInputError;
using testing::CliResult;
using testing::Contains;
using testing::ReadFile;
using testing::RunCli;
using testing::ShellQuote;
using testing::TempDir;

// ROS map files for inline worlds: '#' wall, '.' free, anything else
// unknown; 0.5 m per character at 0.05 m per cell.
std::string PgmFromText(const std::vector<std::string>& rows) {
  constexpr int kPerChar = 10;
  const int width = static_cast<int>(rows.front().size()) * kPerChar;
  const int height = static_cast<int>(rows.size()) * kPerChar;
  std::string pgm = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n";
  for (const std::string& row : rows) {
    for (int repeat = 0; repeat < kPerChar; ++repeat) {
      for (const char symbol : row) {
        const char shade = symbol == '#' ? 0 : symbol == '.' ? static_cast<char>(254) : static_cast<char>(205);
        pgm.append(kPerChar, shade);
      }
    }
  }
  return pgm;
}

std::string MapYaml(const std::string& image, const std::string& resolution = "0.05") {
  return "image: " + image + "\nresolution: " + resolution +
         "\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
}

// Two 3 x 3 m rooms joined by a 1 m door (free area 18.5 m^2); walls 0.5 m.
const std::vector<std::string> kTwoRooms = {"###############",  //
                                            "#......#......#",  //
                                            "#......#......#",  //
                                            "#.............#",  //
                                            "#.............#",  //
                                            "#......#......#",  //
                                            "#......#......#",  //
                                            "###############"};
constexpr double kTwoRoomsFreeArea = 18.5;

// One 3 x 3 m room.
const std::vector<std::string> kRoom = {"########", "#......#", "#......#", "#......#",
                                        "#......#", "#......#", "#......#", "########"};

// Writes `rows` as <stem>.pgm and <stem>.yaml into `dir`; returns the YAML path.
std::string WriteMap(const TempDir& dir, const std::string& stem, const std::vector<std::string>& rows) {
  dir.Write(stem + ".pgm", PgmFromText(rows));
  return dir.Write(stem + ".yaml", MapYaml(stem + ".pgm"));
}

// Runs `rendezvous run` on `config_text` written to dir/config.json, with
// dir/out as --out; checks that the run fails and leaves no output directory.
CliResult RunExpectingNoOutput(const TempDir& dir, const std::string& config_text,
                               const std::vector<std::string>& extra_args = {}) {
  const std::string config = dir.Write("config.json", config_text);
  const std::string out = dir.File("out");
  std::vector<std::string> args = {"run", "--config", config, "--out", out, "--quiet"};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const CliResult result = RunCli(args);
  CHECK_FALSE(fs::exists(out));
  return result;
}

// --- Config errors ---------------------------------------------------------

TEST_CASE("cli: a config with an unknown key exits 2 with one line naming the file and key") {
  TempDir dir;
  const CliResult result = RunExpectingNoOutput(dir, R"({"map": "ring", "robts": 2})");
  CheckInputError(result, {dir.File("config.json"), "unknown key 'robts'"});
}

TEST_CASE("cli: a config with an out-of-range value exits 2 with one line naming the file, key and value") {
  TempDir dir;
  const CliResult result = RunExpectingNoOutput(dir, R"({"map": "ring", "robots": 0})");
  CheckInputError(result, {dir.File("config.json"), "key 'robots'", "value 0"});
}

TEST_CASE("cli: a config value of the wrong type exits 2 with one line naming the file, key and value") {
  TempDir dir;
  const CliResult result = RunExpectingNoOutput(dir, R"({"map": "ring", "time_limit_s": "long"})");
  CheckInputError(result, {dir.File("config.json"), "key 'time_limit_s'", "\"long\"", "must be a number"});
}

TEST_CASE("cli: a config that is not valid JSON exits 2 with one line naming the file") {
  TempDir dir;
  const CliResult result = RunExpectingNoOutput(dir, "{\"map\": \"ring\", \"robots\": \n");
  CheckInputError(result, {dir.File("config.json"), "not valid JSON"});
}

TEST_CASE("cli: a missing config file exits 2 with one line naming the file") {
  TempDir dir;
  const std::string config = dir.File("absent.json");
  const CliResult result = RunCli({"run", "--config", config, "--out", dir.File("out"), "--quiet"});
  CheckInputError(result, {config, "cannot open config file"});
  CHECK_FALSE(fs::exists(dir.File("out")));
}

TEST_CASE("cli: --set with an out-of-range value exits 2 with one line naming the key and value") {
  TempDir dir;
  const CliResult result = RunExpectingNoOutput(dir, R"({"map": "ring"})", {"--set", "lidar.range_m=-1"});
  CheckInputError(result, {"--set lidar.range_m=-1", "key 'lidar.range_m'", "value -1"});
}

TEST_CASE("cli: --set without '=' exits 2 with one line naming the assignment") {
  TempDir dir;
  const CliResult result = RunExpectingNoOutput(dir, R"({"map": "ring"})", {"--set", "lidar.range_m"});
  CheckInputError(result, {"--set lidar.range_m", "expected key=value"});
}

// --- Map errors ------------------------------------------------------------

// A config in `dir` whose map is dir/<yaml_name> (relative to the config).
std::string ConfigWithMap(const std::string& yaml_name) {
  return R"({"map": ")" + yaml_name + R"(", "robots": 1, "time_limit_s": 60})";
}

TEST_CASE("cli: a config naming a missing map YAML exits 2 with one line naming the YAML file") {
  TempDir dir;
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("absent.yaml"));
  CheckInputError(result, {dir.File("config.json"), "key 'map'", "\"absent.yaml\"", "nor an existing file",
                           dir.File("absent.yaml")});
}

TEST_CASE("cli: a garbled map YAML exits 2 with one line naming the YAML file") {
  TempDir dir;
  dir.Write("map.yaml", "image: [unclosed\nresolution: {\n");
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("map.yaml"));
  CheckInputError(result, {dir.File("map.yaml"), "not valid YAML"});
}

TEST_CASE("cli: a map with zero resolution exits 2 with one line naming the file, key and value") {
  TempDir dir;
  dir.Write("room.pgm", PgmFromText(kRoom));
  dir.Write("map.yaml", MapYaml("room.pgm", "0"));
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("map.yaml"));
  CheckInputError(result, {dir.File("map.yaml"), "key 'resolution'", "value 0 "});
}

TEST_CASE("cli: a map with negative resolution exits 2 with one line naming the file, key and value") {
  TempDir dir;
  dir.Write("room.pgm", PgmFromText(kRoom));
  dir.Write("map.yaml", MapYaml("room.pgm", "-0.05"));
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("map.yaml"));
  CheckInputError(result, {dir.File("map.yaml"), "key 'resolution'", "value -0.05"});
}

TEST_CASE("cli: a map whose image file is missing exits 2 with one line naming the YAML, key and image") {
  TempDir dir;
  dir.Write("map.yaml", MapYaml("absent.pgm"));
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("map.yaml"));
  CheckInputError(result, {dir.File("map.yaml"), "key 'image'", "absent.pgm", "not found"});
}

TEST_CASE("cli: a map whose image is not an image exits 2 with one line naming the image file") {
  TempDir dir;
  dir.Write("garbage.png", "this is not an image\n");
  dir.Write("map.yaml", MapYaml("garbage.png"));
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("map.yaml"));
  CheckInputError(result, {dir.File("garbage.png")});
}

TEST_CASE("cli: a map whose PGM image is truncated exits 2 with one line naming the image file") {
  TempDir dir;
  dir.Write("truncated.pgm", PgmFromText(kRoom).substr(0, 200));
  dir.Write("map.yaml", MapYaml("truncated.pgm"));
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("map.yaml"));
  CheckInputError(result, {dir.File("truncated.pgm"), "truncated"});
}

TEST_CASE("cli: a map whose PNG image is truncated exits 2 with only the one diagnostic line on stderr") {
  TempDir dir;
  const char kTruncatedPng[] = "\x89PNG\r\n\x1a\n\0\0\0\rIHDRgarbage";
  dir.Write("truncated.png", std::string(kTruncatedPng, sizeof kTruncatedPng - 1));
  dir.Write("map.yaml", MapYaml("truncated.png"));
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("map.yaml"));
  CheckInputError(result, {dir.File("truncated.png")});
}

TEST_CASE("cli: a map without free cells exits 2 with one line naming the YAML file") {
  TempDir dir;
  WriteMap(dir, "solid", {"####", "####", "####"});
  const CliResult result = RunExpectingNoOutput(dir, ConfigWithMap("solid.yaml"));
  CheckInputError(result, {dir.File("solid.yaml"), "no free cells"});
}

// --- Start errors ----------------------------------------------------------

TEST_CASE("cli: an explicit start inside a wall exits 2 with one line naming the key and pose") {
  TempDir dir;
  WriteMap(dir, "room", kRoom);
  const CliResult result = RunExpectingNoOutput(
      dir, R"({"map": "room.yaml", "robots": 1, "starts": {"poses": [[0.1, 0.1, 0]]}})");
  CheckInputError(result, {"key 'starts.poses[0]'", "[0.1, 0.1, 0]", "not free space"});
}

TEST_CASE("cli: too many robots for a tiny map exits 2 with one line naming 'robots' and the map") {
  TempDir dir;
  WriteMap(dir, "room", kRoom);
  const CliResult result = RunExpectingNoOutput(dir, R"({"map": "room.yaml", "robots": 10})");
  CheckInputError(result, {"key 'robots'", "value 10", "cannot place", "'room'"});
}

TEST_CASE("cli: a failed placement leaves an existing --out directory empty") {
  TempDir dir;
  WriteMap(dir, "room", kRoom);
  const std::string config = dir.Write("config.json", R"({"map": "room.yaml", "robots": 10})");
  const std::string out = dir.File("out");
  fs::create_directory(out);
  const CliResult result = RunCli({"run", "--config", config, "--out", out, "--quiet"});
  CheckInputError(result, {"cannot place"});
  REQUIRE(fs::is_directory(out));
  CHECK(dir.Entries(out).empty());
}

TEST_CASE("cli: start placement errors name the config file") {
  TempDir dir;
  WriteMap(dir, "room", kRoom);
  const CliResult result = RunExpectingNoOutput(dir, R"({"map": "room.yaml", "robots": 10})");
  CheckInputError(result, {dir.File("config.json"), "key 'robots'"});
}

// --- Command line ----------------------------------------------------------

TEST_CASE("cli: an unknown subcommand exits 2") {
  const CliResult result = RunCli({"frobnicate"});
  CHECK(result.exit_code == 2);
  CHECK_FALSE(result.err.empty());
}

TEST_CASE("cli: no subcommand exits 2") {
  const CliResult result = RunCli({});
  CHECK(result.exit_code == 2);
  CHECK_FALSE(result.err.empty());
}

TEST_CASE("cli: a missing required option exits 2 naming the option and creates nothing") {
  TempDir dir;
  const std::string config = dir.Write("config.json", R"({"map": "ring"})");
  CliResult result = RunCli({"run", "--config", config});
  CHECK(result.exit_code == 2);
  CHECK(Contains(result.err, "--out"));
  result = RunCli({"run", "--out", dir.File("out")});
  CHECK(result.exit_code == 2);
  CHECK(Contains(result.err, "--config"));
  CHECK_FALSE(fs::exists(dir.File("out")));
  result = RunCli({"map", "generate", "--kind", "ring"});
  CHECK(result.exit_code == 2);
  CHECK(Contains(result.err, "--out"));
  result = RunCli({"map", "describe"});
  CHECK(result.exit_code == 2);
}

TEST_CASE("cli: --help exits 0 and prints the usage of run, map generate, map describe and bench") {
  struct HelpCase {
    std::vector<std::string> args;
    std::vector<std::string> expected;
  };
  const std::vector<HelpCase> cases = {
      {{"--help"}, {"Usage:", "run", "map", "bench"}},
      {{"run", "--help"}, {"Usage:", "run", "--config", "--set", "--out", "--quiet"}},
      {{"map", "generate", "--help"}, {"Usage:", "generate", "--kind", "--seed", "--resolution", "--out"}},
      {{"map", "describe", "--help"}, {"Usage:", "describe", "--json"}},
      {{"bench", "--help"}, {"Usage:", "bench", "--config", "--set", "--repeats", "--json"}},
  };
  for (const HelpCase& help : cases) {
    CAPTURE(help.args.front());
    CAPTURE(help.args.size());
    const CliResult result = RunCli(help.args);
    INFO("stdout: " << result.out);
    CHECK(result.exit_code == 0);
    for (const std::string& part : help.expected) {
      CAPTURE(part);
      CHECK(Contains(result.out, part));
    }
  }
}

TEST_CASE("cli: map generate with an unknown --kind exits 2 with one line naming --kind and writes nothing") {
  TempDir dir;
  const std::string out = dir.File("nope.yaml");
  const CliResult result = RunCli({"map", "generate", "--kind", "nope", "--out", out});
  CheckInputError(result, {"--kind", "'nope'"});
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(dir.File("nope.pgm")));
}

TEST_CASE("cli: map trace turns the authors' Office frame into a map, an overlay and a report") {
  TempDir dir;
  const std::string frame = RENDEZVOUS_SOURCE_DIR "/maps/authors/frames/office.png";
  const CliResult result =
      RunCli({"map", "trace", frame, "--marker", "1f77b4=-13,14", "--marker", "ff7f0e=18,-5", "--marker",
              "2ca02c=-16,-28", "--check", "36,-30", "--out", dir.File("office.yaml"), "--overlay",
              dir.File("overlay.png"), "--report", dir.File("report.json")});
  INFO("stderr: " << result.err);
  REQUIRE(result.exit_code == 0);
  CHECK(Contains(result.out, "fit residual"));
  CHECK(Contains(result.out, "check (36.00, -30.00): free"));
  for (const char* file : {"office.yaml", "office.pgm", "overlay.png"}) CHECK(fs::exists(dir.File(file)));
  const json report = json::parse(ReadFile(dir.File("report.json")));
  CHECK(report["rms_residual_m"].get<double>() < 0.05);
  CHECK(report["pixels_per_metre"].get<double>() == doctest::Approx(11.24).epsilon(0.01));
  // The traced map loads as any map does; its frame is the authors' world frame.
  const CliResult described = RunCli({"map", "describe", dir.File("office.yaml"), "--json"});
  REQUIRE(described.exit_code == 0);
  CHECK(json::parse(described.out)["free_area_m2"].get<double>() > 1500.0);
}

TEST_CASE("cli: map trace with a bad marker exits 2 with one line naming it and writes nothing") {
  TempDir dir;
  const std::string frame = RENDEZVOUS_SOURCE_DIR "/maps/authors/frames/office.png";
  const std::string out = dir.File("plan.yaml");
  CheckInputError(RunCli({"map", "trace", frame, "--marker", "12345=1,2", "--out", out}), {"--marker", "'12345=1,2'"});
  CheckInputError(RunCli({"map", "trace", frame, "--marker", "ff00ff=1,2", "--marker", "1f77b4=0,0", "--out", out}),
                  {frame, "ff00ff", "appears nowhere"});
  CheckInputError(RunCli({"map", "trace", frame, "--marker", "1f77b4", "--out", out}), {"at least two markers"});
  CheckInputError(RunCli({"map", "trace", dir.File("missing.png"), "--pixels-per-metre", "10", "--out", out}),
                  {"missing.png"});
  // An overlay into a missing directory fails before the map is written.
  CheckInputError(RunCli({"map", "trace", frame, "--marker", "1f77b4=-13,14", "--marker", "ff7f0e=18,-5", "--out", out,
                          "--overlay", dir.File("no/such/dir/overlay.png")}),
                  {"--overlay", "does not exist"});
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(dir.File("plan.pgm")));
}

TEST_CASE("cli: map describe on a shipped map name prints its size and free area") {
  const CliResult result = RunCli({"map", "describe", "intel"});
  INFO("stderr: " << result.err);
  CHECK(result.exit_code == 0);
  CHECK(Contains(result.out, "intel.yaml"));
  CHECK(Contains(result.out, "size"));
  CHECK(Contains(result.out, "0.050 m"));
  CHECK(Contains(result.out, "free"));
  CHECK(Contains(result.out, "m^2"));
  CHECK(Contains(result.out, "free components"));
}

TEST_CASE("cli: map describe --json prints JSON with free_area_m2, regions and free_components") {
  const CliResult result = RunCli({"map", "describe", "intel", "--json"});
  INFO("stderr: " << result.err);
  CHECK(result.exit_code == 0);
  const json description = json::parse(result.out, nullptr, /*allow_exceptions=*/false);
  REQUIRE_FALSE(description.is_discarded());
  REQUIRE(description.is_object());
  REQUIRE(description.contains("free_area_m2"));
  REQUIRE(description.contains("regions"));
  REQUIRE(description.contains("free_components"));
  CHECK(description["free_area_m2"].get<double>() > 100.0);
  CHECK(description["regions"].get<int>() >= 1);
  CHECK(description["free_components"].get<int>() >= 1);
  CHECK(description["resolution_m"].get<double>() == doctest::Approx(0.05));
}

TEST_CASE("cli: map describe on a missing map YAML exits 2 with one line naming it") {
  TempDir dir;
  const CliResult result = RunCli({"map", "describe", dir.File("absent.yaml")});
  CheckInputError(result, {dir.File("absent.yaml"), "nor an existing file"});
}

// --- Runs ------------------------------------------------------------------

// Writes the two-room map and a one-robot config into `dir`, runs it into
// dir/<out_name>, and returns the parsed result.json (null on failure).
json RunTwoRooms(const TempDir& dir, const std::string& out_name, std::uint64_t seed) {
  WriteMap(dir, "two_rooms", kTwoRooms);
  const std::string config = dir.Write(
      "config.json", R"({"map": "two_rooms.yaml", "robots": 1, "time_limit_s": 600, "seed": )" +
                         std::to_string(seed) + "}");
  const std::string out = dir.File(out_name);
  const CliResult result = RunCli({"run", "--config", config, "--out", out, "--quiet"});
  INFO("stderr: " << result.err);
  CHECK(result.exit_code == 0);
  CHECK(result.err.empty());
  if (result.exit_code != 0) return json();
  const json parsed = json::parse(ReadFile(out + "/result.json"), nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded()) return json();
  return parsed;
}

TEST_CASE("cli: a tiny run explores two rooms and writes result.json and trajectories.png") {
  TempDir dir;
  const json result = RunTwoRooms(dir, "out", 3);
  REQUIRE(result.is_object());
  for (const char* key : {"method", "robots", "seed", "map", "sim_time_s", "wall_time_s", "coverage",
                          "explorable_coverage", "coverage_series", "robot_results", "end_reason"}) {
    CAPTURE(key);
    CHECK(result.contains(key));
  }
  CHECK(result["method"] == "fbe");
  CHECK(result["robots"] == 1);
  CHECK(result["seed"] == 3);
  CHECK(result["map"] == "two_rooms.yaml");
  CHECK(result["end_reason"] == "exploration_complete");
  CHECK(result["coverage"].get<double>() >= 0.95);
  CHECK(result["coverage"].get<double>() <= 1.0);
  CHECK(result["explorable_coverage"].get<double>() >= 0.95);
  CHECK(result["free_area_m2"].get<double>() == doctest::Approx(kTwoRoomsFreeArea));
  CHECK(result["sim_time_s"].get<double>() > 0.0);
  CHECK(result["sim_time_s"].get<double>() <= 600.0);
  CHECK(result["wall_time_s"].get<double>() >= 0.0);
  REQUIRE(result["coverage_series"].is_array());
  CHECK_FALSE(result["coverage_series"].empty());
  REQUIRE(result["robot_results"].is_array());
  REQUIRE(result["robot_results"].size() == 1u);
  const json& robot = result["robot_results"][0];
  REQUIRE(robot.contains("start_pose"));
  REQUIRE(robot.contains("distance_m"));
  REQUIRE(robot.contains("trajectory"));
  CHECK(robot["start_pose"].size() == 3u);
  CHECK(robot["distance_m"].get<double>() > 0.0);
  REQUIRE(robot["trajectory"].is_array());
  REQUIRE_FALSE(robot["trajectory"].empty());
  CHECK(robot["trajectory"][0].size() == 4u);
  CHECK(robot["trajectory"].back()[0].get<double>() == doctest::Approx(result["sim_time_s"].get<double>()));

  const std::string png = ReadFile(dir.File("out/trajectories.png"));
  CHECK(png.size() > 8u);
  CHECK(png.substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  // Exactly the two outputs, no temporaries left behind.
  CHECK(dir.Entries(dir.File("out")) == std::vector<std::string>{"result.json", "trajectories.png"});
}

TEST_CASE("cli: --layers-at also writes layers.png, and out of range it is a one-line error") {
  TempDir dir;
  WriteMap(dir, "two_rooms", kTwoRooms);
  const std::string config = dir.Write(
      "config.json", R"({"map": "two_rooms.yaml", "robots": 1, "method": "fbr", "time_limit_s": 600})");
  const CliResult run = RunCli({"run", "--config", config, "--out", dir.File("out"), "--quiet", "--layers-at", "20"});
  INFO("stderr: " << run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(dir.Entries(dir.File("out")) == std::vector<std::string>{"layers.png", "result.json", "trajectories.png"});
  CHECK(ReadFile(dir.File("out/layers.png")).substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  CheckInputError(RunCli({"run", "--config", config, "--out", dir.File("bad"), "--layers-at", "601"}),
                  {"--layers-at", "601"});
  CHECK_FALSE(fs::exists(dir.File("bad")));
}

TEST_CASE("cli: the same seed gives the same result.json, another seed another start pose") {
  TempDir dir;
  json first = RunTwoRooms(dir, "first", 11);
  json second = RunTwoRooms(dir, "second", 11);
  const json other = RunTwoRooms(dir, "other", 12);
  REQUIRE(first.is_object());
  REQUIRE(second.is_object());
  REQUIRE(other.is_object());
  for (json* result : {&first, &second}) {
    result->erase("wall_time_s");
    result->erase("real_time_factor");
  }
  CHECK(first.dump() == second.dump());
  CHECK(first["robot_results"][0]["start_pose"] != other["robot_results"][0]["start_pose"]);
}


// --- Campaigns -------------------------------------------------------------

// A two-robot campaign on the two-room map: the robots start in different
// rooms and meet through the door. Returns the campaign file's path.
std::string WriteTwoRoomCampaign(const TempDir& dir, int seeds) {
  WriteMap(dir, "two_rooms", kTwoRooms);
  dir.Write("pair.json", R"({"map": "two_rooms.yaml", "time_limit_s": 300,
                            "starts": {"poses": [[1.5, 3.0, 0.0], [5.5, 3.0, 3.14]]}})");
  return dir.Write("pairs.json", R"({"seeds": )" + std::to_string(seeds) + R"(, "set": {"write_png": false},
      "cells": [{"environment": "TwoRooms", "config": "pair.json", "robots": 2}]})");
}

TEST_CASE("cli: a campaign writes one JSON per run and the tables, and a rerun resumes without redoing runs") {
  TempDir dir;
  const std::string campaign = WriteTwoRoomCampaign(dir, 2);
  const std::string out = dir.File("out");
  const CliResult first = RunCli({"campaign", "--config", campaign, "--out", out, "--jobs", "2"});
  INFO("stderr: " << first.err);
  REQUIRE(first.exit_code == 0);
  CHECK(dir.Entries(out + "/runs") == std::vector<std::string>{"tworooms-m2-fbe-s001.json", "tworooms-m2-fbe-s002.json",
                                                               "tworooms-m2-fbr-s001.json", "tworooms-m2-fbr-s002.json"});
  CHECK(dir.Entries(out) == std::vector<std::string>{"index.md", "plots", "reports", "runs", "runs.csv", "table.csv",
                                                     "table.json", "table.md"});
  // Fig. 4 per cell (no team-size plot: one size only) and FBR beside FBE on seed 1, linked from the index.
  CHECK(dir.Entries(out + "/plots") == std::vector<std::string>{"cluster_size_tworooms-m2.png"});
  CHECK(dir.Entries(out + "/reports") == std::vector<std::string>{"tworooms-m2-s1.png"});
  CHECK(ReadFile(out + "/reports/tworooms-m2-s1.png").substr(0, 8) == std::string("\x89PNG\r\n\x1a\n", 8));
  const std::string index = ReadFile(out + "/index.md");
  CHECK(Contains(index, "(plots/cluster_size_tworooms-m2.png)"));
  CHECK(Contains(index, "(reports/tworooms-m2-s1.png)"));
  const json table = json::parse(ReadFile(out + "/table.json"));
  REQUIRE(table["cells"].size() == 1u);
  CHECK(table["cells"][0]["environment"] == "TwoRooms");
  CHECK(table["cells"][0]["methods"]["fbr"]["runs"] == 2);
  CHECK(table["cells"][0]["methods"]["fbr"]["R"] == 1.0);
  CHECK(table["cells"][0]["methods"]["fbe"]["R"] == 1.0);
  CHECK(Contains(ReadFile(out + "/table.md"), "| TwoRooms | 2 | ours (2+2 runs) |"));

  // The same run, but for its wall time.
  const auto result_without_wall_time = [&out](const std::string& name) {
    json result = json::parse(ReadFile(out + "/runs/" + name), nullptr, /*allow_exceptions=*/false);
    if (result.is_object()) result.erase("wall_time_s"), result.erase("real_time_factor");
    return result;
  };
  const json before = result_without_wall_time("tworooms-m2-fbr-s001.json");
  const std::string before_text = ReadFile(out + "/runs/tworooms-m2-fbr-s001.json");
  // What a campaign killed while plotting leaves (pid 2147483646 runs nothing) is removed at the next.
  dir.Write("out/plots/.cluster_size_tworooms-m2.tmp2147483646.png", "partial");
  const CliResult second = RunCli({"campaign", "--config", campaign, "--out", out});
  CHECK(second.exit_code == 0);
  CHECK(Contains(second.err, "4 already done, 0 to run"));
  CHECK(dir.Entries(out + "/plots") == std::vector<std::string>{"cluster_size_tworooms-m2.png"});
  CHECK(ReadFile(out + "/runs/tworooms-m2-fbr-s001.json") == before_text);
  // A run from another config is stale and redone.
  const std::string stale = ReadFile(out + "/runs/tworooms-m2-fbe-s001.json");
  std::ofstream(out + "/runs/tworooms-m2-fbr-s001.json") << stale;
  const CliResult third = RunCli({"campaign", "--config", campaign, "--out", out});
  CHECK(Contains(third.err, "3 already done, 1 to run"));
  CHECK(result_without_wall_time("tworooms-m2-fbr-s001.json") == before);
}

TEST_CASE("cli: campaign shards merged give the same table as one campaign") {
  TempDir dir;
  const std::string campaign = WriteTwoRoomCampaign(dir, 1);
  REQUIRE(RunCli({"campaign", "--config", campaign, "--out", dir.File("all"), "--quiet"}).exit_code == 0);
  const CliResult shard = RunCli({"campaign", "--config", campaign, "--out", dir.File("s1"), "--shard", "1/2"});
  CHECK(shard.exit_code == 0);
  CHECK(Contains(shard.out, "1 of 2 runs"));
  CHECK_FALSE(fs::exists(dir.File("s1/table.json")));
  REQUIRE(RunCli({"campaign", "--config", campaign, "--out", dir.File("s2"), "--shard", "2/2", "--quiet"}).exit_code == 0);
  const CliResult merged = RunCli({"campaign", "--config", campaign, "--out", dir.File("merged"), "--merge",
                                   dir.File("s1"), "--merge", dir.File("s2")});
  INFO("stderr: " << merged.err);
  REQUIRE(merged.exit_code == 0);
  CHECK(ReadFile(dir.File("merged/table.json")) == ReadFile(dir.File("all/table.json")));
}

TEST_CASE("cli: Ctrl-C stops a campaign with exit 130, leaves no partial file, and the rerun resumes") {
  TempDir dir;
  // Robots that cannot hear each other (1 cm range) never meet, so FBR runs
  // until the (huge) time limit unless interrupted.
  WriteMap(dir, "two_rooms", kTwoRooms);
  dir.Write("deaf.json", R"({"map": "two_rooms.yaml", "time_limit_s": 1000000, "team": {"comm_range_m": 0.01},
                            "starts": {"poses": [[1.5, 3.0, 0.0], [5.5, 3.0, 3.14]]}})");
  const std::string campaign = dir.Write("long.json", R"({"seeds": 1, "set": {"write_png": false},
      "cells": [{"environment": "Deaf", "config": "deaf.json", "robots": 2}]})");
  const std::string out = dir.File("out");
  const std::string command = ShellQuote(RENDEZVOUS_BINARY) + " campaign --quiet --jobs 1 --config " +
                              ShellQuote(campaign) + " --out " + ShellQuote(out) +
                              " >/dev/null 2>&1 & pid=$!; sleep 1.5; kill -INT $pid; "
                              "(sleep 30; kill -9 $pid 2>/dev/null) >/dev/null 2>&1 & wait $pid; echo $?";
  FILE* pipe = popen(command.c_str(), "r");
  REQUIRE(pipe != nullptr);
  char buffer[64] = {0};
  const size_t count = fread(buffer, 1, sizeof buffer - 1, pipe);
  pclose(pipe);
  CHECK(std::string(buffer, count) == "130\n");
  // Nothing half-written: no temporaries, no table.
  for (const std::string& entry : dir.Entries(out + "/runs")) CHECK(entry.find(".tmp") == std::string::npos);
  CHECK_FALSE(fs::exists(out + "/table.json"));
}

TEST_CASE("cli: bad campaign arguments exit 2 with one line and run nothing") {
  TempDir dir;
  const std::string campaign = WriteTwoRoomCampaign(dir, 1);
  CheckInputError(RunCli({"campaign", "--config", campaign, "--out", dir.File("o"), "--shard", "3/2"}),
                  {"--shard", "3/2"});
  CheckInputError(RunCli({"campaign", "--config", dir.File("absent.json")}), {dir.File("absent.json")});
  CheckInputError(RunCli({"campaign", "--config", campaign, "--out", dir.File("o"), "--render-backend", "vulkan"}),
                  {"--render-backend", "vulkan"});
  const std::string bad = dir.Write("bad.json", R"({"seeds": 2, "cells": [{"environment": "X", "config": "pair.json",
                                                     "robots": 2}], "set": {"lidar.range_m": "far"}})");
  CheckInputError(RunCli({"campaign", "--config", bad, "--out", dir.File("o")}), {"bad.json", "lidar.range_m", "far"});
  // 0 once silently meant the defaults.
  for (const std::string option : {"--jobs", "--seeds"}) {
    CheckInputError(RunCli({"campaign", "--config", campaign, "--out", dir.File("o"), option, "0"}),
                    {option + ": Value 0 not in range 1 to 1000000"});
  }
  CheckInputError(RunCli({"campaign", "--config", dir.File("")}), {"is a directory"});
  CHECK_FALSE(fs::exists(dir.File("o")));
}

}  // namespace
}  // namespace rendezvous
