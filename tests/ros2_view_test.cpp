// The ROS 2 view and recording of a deployment (`launch --ros2 --record`,
// deployment/view_process.cpp): the real processes over the real DDS; what
// reaches a ROS 2 subscriber on rt/ topics is taken as raw CDR
// (`dds_probe ros2`) and, like the MCAP file, decoded by Foxglove's ROS 2
// definitions and CDR deserializer (tests/ros2_decoders), not by ours.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/cli_runner.h"
#include "tests/temp_dir.h"

#ifndef RENDEZVOUS_DDS_PROBE
#error "RENDEZVOUS_DDS_PROBE must name the built dds_probe executable"
#endif

namespace rendezvous {
namespace {

using json = nlohmann::json;
using testing::CliResult;
using testing::ShellQuote;

json Decoded(const std::string& script, const std::string& argument) {
  const CliResult decoded = testing::RunShell("node " + ShellQuote(RENDEZVOUS_SOURCE_DIR "/tests/ros2_decoders/" + script) +
                                              " " + ShellQuote(argument));
  INFO("node: " << decoded.err << " (the decoders come from `bash scripts/setup.sh`)");
  REQUIRE(decoded.exit_code == 0);
  return json::parse(decoded.out);
}

TEST_CASE("ros2 view: a deployment on rt/ topics and in MCAP, both decoded by Foxglove's ROS 2 decoders") {
  testing::TempDir dir;
  const std::string config = RENDEZVOUS_SOURCE_DIR "/tests/data/dds_room.json";
  const std::string recording = dir.File("run.mcap"), samples = dir.File("samples");
  REQUIRE(testing::RunShell("mkdir " + ShellQuote(samples)).exit_code == 0);
  // A ROS 2 domain of this test's own: the view publishes in the default partition.
  const int ros_domain = 150 + static_cast<int>(getpid() % 40);
  const std::string probe = ShellQuote(RENDEZVOUS_DDS_PROBE) + " ros2 --domain " + std::to_string(ros_domain) +
                            " --robots 2 --seconds 60 --out " + ShellQuote(samples);
  const std::string launch = "ROS_DOMAIN_ID=" + std::to_string(ros_domain) + " " + ShellQuote(RENDEZVOUS_BINARY) +
                             " launch --config " + ShellQuote(config) + " --out " + ShellQuote(dir.File("run")) +
                             " --prefix test-ros2-" + std::to_string(getpid()) + " --rtf 20 --ros2 --record " +
                             ShellQuote(recording);
  const CliResult run = testing::RunShell(probe + " & " + launch + "; status=$?; wait; exit $status");
  INFO("launch: " << run.err);
  REQUIRE(run.exit_code == 0);
  // The secured deployment moved off the ROS 2 domain (one process cannot hold both).
  CHECK(testing::Contains(run.err, "(domain " + std::to_string(ros_domain + 1) + ","));
  CHECK(testing::Contains(run.err, "ROS 2 view on domain " + std::to_string(ros_domain)));
  const json result = json::parse(testing::ReadFile(dir.File("run/result.json")));
  bool view_ran = false;
  std::vector<std::string> names;
  for (const json& process : result["deployment"]["processes"]) {
    if (process["name"] == "view") view_ran = process["exit_code"] == 0;
    names.push_back(process["name"]);
  }
  CHECK(view_ran);
  // The simulator, the view, then the agents by id.
  CHECK(names == std::vector<std::string>{"sim", "view", "agent 0", "agent 1"});
  const double end_s = result["sim_time_s"];

  const json topics = Decoded("decode_samples.mjs", samples);
  INFO(topics.dump(1).substr(0, 4000));
  for (const auto& [topic, summary] : topics.items()) {
    CAPTURE(topic);
    CHECK(summary["count"].get<int>() >= 1);
  }
  CHECK(topics["rt/map"]["type"] == "nav_msgs/msg/OccupancyGrid");
  CHECK(topics["rt/map"]["last"]["frame"] == "world");
  CHECK(topics["rt/map"]["last"]["width"] == 1437);  // The Ring map, 71.85 x 48.25 m at 0.05 m.
  CHECK(topics["rt/map"]["last"]["height"] == 965);
  // TF: world -> robot_N/map at the config's starts, robot_N/map -> robot_N/base_link.
  const json& starts = topics["rt/tf_static"]["last"]["transforms"];
  REQUIRE(starts.size() == 2);
  CHECK(starts[1]["parent"] == "world");
  CHECK(starts[1]["child"] == "robot_1/map");
  CHECK(starts[1]["x"].get<double>() == doctest::Approx(38.0));
  CHECK(starts[1]["yaw"].get<double>() == doctest::Approx(1.5708));
  const json& odometry = topics["rt/tf"]["last"]["transforms"];
  REQUIRE(odometry.size() >= 1);
  CHECK(odometry[0]["child"].get<std::string>().find("/base_link") != std::string::npos);
  CHECK(topics["rt/clock"]["last"]["clock_s"].get<double>() == doctest::Approx(end_s).epsilon(0.05));
  for (int robot = 0; robot < 2; ++robot) {
    const std::string prefix = "rt/robot_" + std::to_string(robot) + "/";
    CAPTURE(prefix);
    CHECK(topics[prefix + "scan"]["last"]["beams"] == 360);
    CHECK(topics[prefix + "scan"]["last"]["frame"] == "robot_" + std::to_string(robot) + "/base_link");
    const json& map = topics[prefix + "map"]["last"];
    CHECK(map["frame"] == "robot_" + std::to_string(robot) + "/map");
    CHECK(map["free"].get<int>() > 1000);
    CHECK(map["other"] == 0);
    CHECK(map["cells"] == map["width"].get<int>() * map["height"].get<int>());
    CHECK(topics[prefix + "plan"]["last"]["poses"].get<int>() > 1);
    CHECK(topics[prefix + "frontiers"]["last"]["markers"].size() == 2);
  }

  // The recording: what the view saw, read back by Foxglove's MCAP reader.
  const json mcap = Decoded("check_mcap.mjs", recording);
  CHECK(mcap["schema_problems"].empty());
  CHECK(mcap["stream_done"] == true);
  CHECK(mcap["streamed"] == mcap["messages"]);
  for (const char* topic : {"/map", "/tf_static", "/tf", "/clock", "/robot_0/scan", "/robot_0/map", "/robot_1/plan",
                            "/robot_1/frontiers"}) {
    CAPTURE(topic);
    CHECK(mcap["topics"][topic]["count"].get<int>() >= 1);
  }
  CHECK(mcap["topics"]["/clock"]["last_s"].get<double>() == doctest::Approx(end_s).epsilon(0.05));
}

TEST_CASE("ros2 view: a bad ROS_DOMAIN_ID or a --domain the view needs is refused before anything starts") {
  testing::TempDir dir;
  const std::string config = RENDEZVOUS_SOURCE_DIR "/tests/data/dds_room.json";
  const std::string launch = ShellQuote(RENDEZVOUS_BINARY) + " launch --config " + ShellQuote(config) + " --out " +
                             ShellQuote(dir.File("run"));
  testing::CheckInputError(testing::RunShell("ROS_DOMAIN_ID=abc " + launch), {"ROS_DOMAIN_ID", "'abc'", "[0, 232]"});
  testing::CheckInputError(testing::RunShell("ROS_DOMAIN_ID=7 " + launch + " --ros2 --domain 7"),
                           {"--domain", "7", "ROS 2 domain", "--insecure"});
  testing::CheckInputError(testing::RunShell(launch + " --record " + ShellQuote(dir.File("no/run.mcap"))),
                           {"--record", dir.File("no/run.mcap"), "cannot write file"});
  CHECK(dir.Entries().empty());
}

}  // namespace
}  // namespace rendezvous
