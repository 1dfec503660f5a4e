// A batch run recorded as ROS 2 messages in an MCAP file (ros2/), for
// Foxglove or rosbag2: what each robot saw, believed and meant to do, beside
// the ground truth. Topics (frames in ros2/conversions.h):
//   /map                    nav_msgs/OccupancyGrid   the building (world), at 0 s
//   /tf_static              tf2_msgs/TFMessage       world -> robot_N/map (each start pose), at 0 s
//   /tf                     tf2_msgs/TFMessage       robot_N/map -> robot_N/base_link (odometry), every step
//   /clock                  rosgraph_msgs/Clock      every step
//   /robot_N/ground_truth   geometry_msgs/PoseStamped the true pose (world), every step
//   /robot_N/scan           sensor_msgs/LaserScan    every scan (robot_N/base_link)
//   /robot_N/map            nav_msgs/OccupancyGrid   its own map (robot_N/map), on change, at most every map_period_s
//   /robot_N/frontiers      visualization_msgs/MarkerArray  real and virtual frontiers, with the map
//   /robot_N/plan           nav_msgs/Path            the path it drives, on change
// Log and publish times are simulated time. Recording changes nothing in
// the run (tests/run_recording_test.cpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "agent/team_messages.h"
#include "ros2/mcap_writer.h"
#include "simulator/experiment/run_config.h"
#include "simulator/world/ground_truth_map.h"
#include "simulator/world/live_world.h"

namespace rendezvous {

class Team;

struct RecordingOptions {
  std::string path;           // The MCAP file.
  double map_period_s = 5.0;  // A robot's map and frontiers at most this often (simulated s).
};

class RunRecording {
 public:
  // Opens the file and records the building; throws InputError naming the
  // path when it cannot be written.
  RunRecording(const RecordingOptions& options, const RunConfig& config, const GroundTruthMap& map);

  // The robots' channels and start frames, once the world has placed them.
  void Begin(const LiveWorld& world);
  void OnScans(const std::vector<StampedScan>& scans);
  // `robot`'s map changed (its scans; merges are seen by their cell count).
  void OnMapChanged(int robot) { robots_[robot].map_dirty = true; }
  // Poses, transforms and clock at `time_s`; maps, frontiers and plans that changed.
  void OnStep(double time_s, const LiveWorld& world, Team& team);
  // Writes the file whole; throws InputError naming the path when it cannot.
  void Close();

 private:
  struct Robot {
    std::uint16_t scan, map, frontiers, plan, ground_truth;
    bool map_dirty = true;
    std::optional<double> map_recorded_s;
    int map_known_cells = -1;
    std::vector<Point2> plan_recorded;
  };
  template <typename Message>
  std::uint16_t Channel(const std::string& topic);
  template <typename Message>
  void Write(std::uint16_t channel, double time_s, const Message& message);

  const RecordingOptions options_;
  ros2::McapWriter writer_;
  std::vector<std::pair<std::string, std::uint16_t>> schemas_;
  std::uint16_t tf_static_, tf_, clock_;
  std::vector<Robot> robots_;
};

}  // namespace rendezvous
