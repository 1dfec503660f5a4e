// ROS 2 messages and MCAP recordings (ros2/, simulator/experiment/run_recording.h):
// the CDR layout and the file's framing checked here byte by byte; a whole
// recorded run read back by Foxglove's own MCAP reader, ROS 2 definitions
// and CDR decoder (tests/ros2_decoders, from the npm registry), not by ours.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "common/input_error.h"
#include "ros2/cdr_writer.h"
#include "ros2/conversions.h"
#include "ros2/mcap_writer.h"
#include "ros2/messages.h"
#include "simulator/experiment/batch_run.h"
#include "simulator/experiment/run_config.h"
#include "simulator/world/map_io.h"
#include "tests/cli_runner.h"
#include "tests/temp_dir.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::uint64_t U64At(const std::string& bytes, std::size_t offset) {
  std::uint64_t value = 0;
  std::memcpy(&value, bytes.data() + offset, 8);
  return value;
}

TEST_CASE("ros2 messages: plain CDR, little-endian, aligned from the end of the encapsulation header") {
  CHECK(ros2::Encode(ros2::Clock{{7, 5}}) == Bytes{0, 1, 0, 0, 7, 0, 0, 0, 5, 0, 0, 0});
  // A pose after a 1-character frame: "a\0" takes 4 + 2 bytes, the doubles start at the next multiple of 8.
  ros2::PoseStamped pose;
  pose.header = {{1, 2}, "a"};
  pose.pose = ros2::PlanarPose(1.5, 0.0, 0.0);
  const Bytes bytes = ros2::Encode(pose);
  REQUIRE(bytes.size() == 4 + 8 + 8 + 56);
  CHECK(Bytes(bytes.begin() + 12, bytes.begin() + 18) == Bytes{2, 0, 0, 0, 'a', 0});
  CHECK(Bytes(bytes.begin() + 18, bytes.begin() + 20) == Bytes{0, 0});  // Padding.
  double x = 0.0;
  std::memcpy(&x, bytes.data() + 20, 8);
  CHECK(x == 1.5);
  // Planar yaw as a unit quaternion about z.
  const ros2::Pose turned = ros2::PlanarPose(0.0, 0.0, M_PI / 2.0);
  CHECK(turned.orientation.z == doctest::Approx(std::sqrt(0.5)));
  CHECK(turned.orientation.w == doctest::Approx(std::sqrt(0.5)));
}

TEST_CASE("ros2 messages: each type names itself as rosbag2 does and carries every nested type once") {
  const ros2::MessageType& grid = ros2::TypeOf<ros2::OccupancyGrid>();
  CHECK(grid.name == "nav_msgs/msg/OccupancyGrid");
  CHECK(grid.definition.rfind("std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n", 0) == 0);
  for (const char* nested : {"std_msgs/Header", "nav_msgs/MapMetaData", "builtin_interfaces/Time", "geometry_msgs/Pose",
                             "geometry_msgs/Point", "geometry_msgs/Quaternion"}) {
    CAPTURE(nested);
    const std::string line = "\nMSG: " + std::string(nested) + "\n";
    const std::size_t first = grid.definition.find(line);
    CHECK(first != std::string::npos);
    CHECK(grid.definition.find(line, first + 1) == std::string::npos);
  }
  CHECK(ros2::TypeOf<ros2::MarkerArray>().name == "visualization_msgs/msg/MarkerArray");
}

TEST_CASE("ros2 conversions: a map over its known cells, a scan with inf for no return") {
  OccupancyMapOptions options;
  OccupancyMap map(options);
  CHECK(ros2::MapMessage(map, 0.0, "m").data == std::vector<std::int8_t>{ros2::kUnknownValue});
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = 0.1;
  scan.range_max = 2.0;
  scan.ranges = {1.0f, 2.0f};
  map.IntegrateScan(Pose2{0.0, 0.0, 0.0}, scan);
  const ros2::OccupancyGrid grid = ros2::MapMessage(map, 3.25, "robot_0/map");
  const CellBox known = map.KnownBox();
  CHECK(grid.width == static_cast<std::uint32_t>(known.width));
  CHECK(grid.height == static_cast<std::uint32_t>(known.height));
  CHECK(grid.header.stamp.sec == 3);
  CHECK(grid.header.stamp.nanosec == 250000000u);
  // The cell at the origin's corner is the known box's first cell.
  const int x = static_cast<int>(std::floor((0.5 - grid.origin.position.x) / grid.resolution));
  const int y = static_cast<int>(std::floor((0.0 - grid.origin.position.y) / grid.resolution));
  CHECK(grid.data[y * grid.width + x] == ros2::kFreeValue);
  const int hit = static_cast<int>(std::floor((1.0 + 0.01 - grid.origin.position.x) / grid.resolution));
  CHECK(grid.data[y * grid.width + hit] == ros2::kOccupiedValue);
  const ros2::LaserScan message = ros2::ScanMessage(scan, 1.0, "robot_0/base_link");
  CHECK(message.ranges[0] == 1.0f);
  CHECK(std::isinf(message.ranges[1]));
  CHECK(message.angle_max == doctest::Approx(0.1f));
}

TEST_CASE("mcap writer: magic at both ends, the footer points at the summary, nothing left by a writer never closed") {
  testing::TempDir directory;
  const std::string path = directory.File("run.mcap");
  {
    ros2::McapWriter writer(path);
    const std::uint16_t schema = writer.AddSchema("rosgraph_msgs/msg/Clock", "ros2msg", "builtin_interfaces/Time clock\n");
    const std::uint16_t channel = writer.AddChannel(schema, "/clock", "cdr");
    for (int i = 0; i < 3; ++i) writer.Write(channel, 1000 * i, ros2::Encode(ros2::Clock{{i, 0}}));
    CHECK(schema == 1);
    CHECK(channel == 0);
    CHECK_FALSE(std::filesystem::exists(path));  // Written under a temporary name until closed.
    writer.Close();
    CHECK(writer.message_count() == 3);
  }
  const std::string bytes = testing::ReadFile(path);
  const std::string magic("\x89MCAP0\r\n", 8);
  REQUIRE(bytes.size() > 2 * magic.size() + 28);
  CHECK(bytes.substr(0, 8) == magic);
  CHECK(bytes.substr(bytes.size() - 8) == magic);
  const std::size_t footer = bytes.size() - 8 - 29;
  CHECK(bytes[footer] == 0x02);
  const std::uint64_t summary_start = U64At(bytes, footer + 9);
  const std::uint64_t summary_offsets = U64At(bytes, footer + 17);
  REQUIRE(summary_start < footer);
  CHECK(bytes[summary_start] == 0x03);      // The summary opens with the schema,
  CHECK(bytes[summary_offsets] == 0x0E);    // and its offsets follow it.
  CHECK(bytes[summary_start - 13] == 0x0F);  // The data section ends with DataEnd.
  CHECK(directory.Entries() == std::vector<std::string>{"run.mcap"});

  {
    ros2::McapWriter abandoned(directory.File("abandoned.mcap"));
    abandoned.AddSchema("rosgraph_msgs/msg/Clock", "ros2msg", "builtin_interfaces/Time clock\n");
  }
  CHECK(directory.Entries() == std::vector<std::string>{"run.mcap"});
  CHECK_THROWS_WITH_AS(ros2::McapWriter(directory.File("missing/run.mcap")),
                       doctest::Contains("missing/run.mcap: cannot write file"), InputError);
}

TEST_CASE("recording: a recorded run gives, field for field, the run without") {
  const GroundTruthMap world = testing::LoopCorridor();
  const RunConfig config = ParseRunConfig(
      {{"robots", 2}, {"method", "fbr"}, {"seed", 3}, {"time_limit_s", 300},
       {"starts", {{"min_separation_m", 3.0}, {"out_of_sight", false}}}},
      "test");
  testing::TempDir directory;
  RunRecording recording(RecordingOptions{directory.File("run.mcap"), 1.0}, config, world);
  BatchOptions recorded;
  recorded.recording = &recording;
  const auto result = [&](const BatchOptions& options) {
    nlohmann::json json = ResultJson(config, "inline", RunBatch(config, world, options));
    json.erase("wall_time_s");
    json.erase("real_time_factor");
    return json;
  };
  CHECK(result(recorded) == result({}));
  CHECK(std::filesystem::file_size(directory.File("run.mcap")) > 1000);
}

// Foxglove's reader over a recording the real binary made: every channel
// decodes with Foxglove's definitions, and what it says matches the run.
TEST_CASE("recording: Foxglove's MCAP reader and ROS 2 decoders read every channel of a recorded run") {
  testing::TempDir directory;
  const std::string recording = directory.File("intel.mcap");
  const testing::CliResult run = testing::RunCli(
      {"run", "--set", "map=authors-intel", "--set", "robots=2", "--set",
       "method=fbr", "--set", "time_limit_s=120", "--set", "seed=2", "--out", directory.File("out"), "--record",
       recording, "--record-map-period", "10", "--quiet"});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const testing::CliResult check = testing::RunShell(
      "node " + testing::ShellQuote(RENDEZVOUS_SOURCE_DIR "/tests/ros2_decoders/check_mcap.mjs") + " " +
      testing::ShellQuote(recording));
  INFO("node: " << check.err << " (the decoders come from `bash scripts/setup.sh`)");
  REQUIRE(check.exit_code == 0);
  const nlohmann::json summary = nlohmann::json::parse(check.out);
  const nlohmann::json result = nlohmann::json::parse(testing::ReadFile(directory.File("out/result.json")));
  INFO(summary.dump(1).substr(0, 3000));

  CHECK(summary["profile"] == "ros2");
  CHECK(summary["schema_problems"].empty());  // Our schemas are Foxglove's definitions, field for field.
  CHECK(summary["streamed"] == summary["messages"]);
  CHECK(summary["stream_done"] == true);  // CRCs checked front to back.
  CHECK(summary["ordered"] == true);
  CHECK(summary["stamp_mismatches"] == 0);
  CHECK(summary["compression"] == nlohmann::json::array({"zstd"}));
  const nlohmann::json& topics = summary["topics"];
  std::vector<std::string> names;
  for (const auto& [topic, _] : topics.items()) names.push_back(topic);
  CHECK(names.size() == 4 + 2 * 5);

  // The building, cell for cell as the map file gives it.
  const GroundTruthMap map = LoadRosMap(RENDEZVOUS_SOURCE_DIR "/maps/authors/intel.yaml");
  int free = 0, occupied = 0;
  for (int flat = 0; flat < map.limits().CellCount(); ++flat) {
    const TerrainCell cell = map.cells.at(map.limits().Unflat(flat));
    free += cell == TerrainCell::kFree;
    occupied += cell == TerrainCell::kOccupied;
  }
  const nlohmann::json& building = topics["/map"]["first"];
  CHECK(topics["/map"]["count"] == 1);
  CHECK(building["frame"] == "world");
  CHECK(building["width"] == map.limits().width);
  CHECK(building["height"] == map.limits().height);
  CHECK(building["resolution"].get<double>() == doctest::Approx(map.limits().resolution));
  CHECK(building["free"] == free);
  CHECK(building["occupied"] == occupied);

  // One clock and one /tf per step, through the run's end.
  const double end_s = result["sim_time_s"];
  const double step_s = result["config"]["simulation"]["step_s"];
  CHECK(topics["/clock"]["last_s"].get<double>() == doctest::Approx(end_s));
  CHECK(topics["/clock"]["count"] == std::lround(end_s / step_s) + 1);
  CHECK(topics["/tf"]["count"] == topics["/clock"]["count"]);
  for (int robot = 0; robot < 2; ++robot) {
    CAPTURE(robot);
    const std::string prefix = "/robot_" + std::to_string(robot);
    const nlohmann::json& robot_result = result["robot_results"][robot];
    // The TF chain: world -> robot_N/map at its start pose, robot_N/map -> robot_N/base_link.
    const nlohmann::json& start = topics["/tf_static"]["first"]["transforms"][robot];
    CHECK(start["parent"] == "world");
    CHECK(start["child"] == "robot_" + std::to_string(robot) + "/map");
    CHECK(start["x"].get<double>() == doctest::Approx(robot_result["start_pose"][0].get<double>()));
    CHECK(start["yaw"].get<double>() == doctest::Approx(robot_result["start_pose"][2].get<double>()));
    const nlohmann::json& odometry = topics["/tf"]["last"]["transforms"][robot];
    CHECK(odometry["parent"] == "robot_" + std::to_string(robot) + "/map");
    CHECK(odometry["child"] == "robot_" + std::to_string(robot) + "/base_link");
    // The true pose at the end is the trajectory's last.
    const nlohmann::json& truth = topics[prefix + "/ground_truth"]["last"];
    const nlohmann::json& last = robot_result["trajectory"].back();
    CHECK(truth["x"].get<double>() == doctest::Approx(last[1].get<double>()));
    CHECK(truth["y"].get<double>() == doctest::Approx(last[2].get<double>()));
    // Scans as the lidar takes them.
    const nlohmann::json& scan = topics[prefix + "/scan"]["last"];
    CHECK(scan["beams"] == result["config"]["lidar"]["beam_count"]);
    CHECK(scan["range_max"].get<double>() == doctest::Approx(result["config"]["lidar"]["range_m"].get<double>()));
    CHECK(scan["returns"].get<int>() > 0);
    CHECK(scan["max_return"].get<double>() < scan["range_max"].get<double>());
    CHECK(topics[prefix + "/scan"]["count"].get<int>() > 100);
    // Its own map, growing, in its own frame, at most every 10 s.
    const nlohmann::json& own = topics[prefix + "/map"];
    CHECK(own["last"]["frame"] == "robot_" + std::to_string(robot) + "/map");
    CHECK(own["count"].get<int>() <= std::lround(end_s / 10.0) + 1);
    CHECK(own["last"]["free"].get<int>() > own["first"]["free"].get<int>());
    CHECK(own["last"]["other"] == 0);
    // Frontiers: real and virtual (FBR) markers; a plan that was driven.
    const nlohmann::json& markers = topics[prefix + "/frontiers"]["last"]["markers"];
    REQUIRE(markers.size() == 2);
    CHECK(markers[0]["ns"] == "frontiers");
    CHECK(markers[1]["ns"] == "virtual_frontiers");
    CHECK(topics[prefix + "/plan"]["count"].get<int>() >= robot_result["plans"].get<int>() / 2);
  }
}

TEST_CASE("recording: a recording that cannot be written fails before the run, naming the path") {
  testing::TempDir directory;
  const testing::CliResult run = testing::RunCli(
      {"run", "--set", "time_limit_s=10", "--out", directory.File("out"), "--record", directory.File("no/run.mcap")});
  testing::CheckInputError(run, {directory.File("no/run.mcap"), "cannot write file"});
  CHECK(directory.Entries().empty());
  testing::CheckInputError(
      testing::RunCli({"run", "--out", directory.File("out"), "--record", directory.File("a.mcap"), "--record-map-period", "0"}),
      {"--record-map-period", "0", "> 0"});
}

}  // namespace
}  // namespace rendezvous
