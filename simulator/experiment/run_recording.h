// A run as ROS 2 messages (ros2/): what each robot saw, believed and meant
// to do, beside the ground truth, for Foxglove, rviz2 or rosbag2. RunTopics
// names the topics and frames, the same for a batch recording (RunRecording,
// `run --record`) and a deployment's view process (`launch --record`,
// `launch --ros2`). Topics (frames in ros2/conversions.h):
//   /map                    nav_msgs/OccupancyGrid   the building (world), at 0 s, latched
//   /tf_static              tf2_msgs/TFMessage       world -> robot_N/map (each start pose), at 0 s, latched
//   /tf                     tf2_msgs/TFMessage       robot_N/map -> robot_N/base_link (odometry)
//   /clock                  rosgraph_msgs/Clock      simulated time
//   /robot_N/ground_truth   geometry_msgs/PoseStamped the true pose (world; batch runs only)
//   /robot_N/scan           sensor_msgs/LaserScan    every scan (robot_N/base_link)
//   /robot_N/map            nav_msgs/OccupancyGrid   its own map (robot_N/map), while it grows, latched
//   /robot_N/frontiers      visualization_msgs/MarkerArray  real and virtual frontiers (robot_N/map)
//   /robot_N/plan           nav_msgs/Path            the path it drives (robot_N/map), on change
// Stamps are simulated time.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "agent/frontier_detector.h"
#include "agent/occupancy_map.h"
#include "agent/team_messages.h"
#include "ros2/message_sink.h"
#include "simulator/experiment/run_config.h"
#include "simulator/world/ground_truth_map.h"
#include "simulator/world/live_world.h"

namespace rendezvous {

class Team;

// The run's topics, to every sink given.
class RunTopics {
 public:
  explicit RunTopics(std::vector<ros2::MessageSink*> sinks) : sinks_(std::move(sinks)) {}
  // The building and the start frames.
  void Start(const GroundTruthMap& map, const std::vector<Pose2>& starts);
  void Clock(double time_s);
  // Each robot's odometry (its map frame) at `time_s`, one /tf message.
  void Odometry(double time_s, const std::vector<std::pair<int, Pose2>>& poses);
  void GroundTruth(int robot, double time_s, const Pose2& pose);
  void Scan(const StampedScan& scan);
  // Its map and, when given, its frontiers.
  void Map(int robot, double time_s, const OccupancyMap& map);
  void Frontiers(int robot, double time_s, const std::vector<Frontier>& real,
                 const std::vector<Frontier>& virtual_frontiers, const OccupancyMap& frame);
  void Plan(int robot, double time_s, const std::vector<Point2>& points);

 private:
  template <typename Message>
  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const Message& message) {
    for (ros2::MessageSink* sink : sinks_) sink->Publish(topic, kind, time_s, message);
  }
  std::vector<ros2::MessageSink*> sinks_;
};

struct RecordingOptions {
  std::string path;           // The MCAP file.
  double map_period_s = 5.0;  // A robot's map and frontiers at most this often (simulated s).
};

// A batch run recorded in an MCAP file: the topics above, /tf, /clock and
// /robot_N/ground_truth every step, maps and frontiers on change at most
// every map_period_s. Recording changes nothing in the run
// (tests/recording_test.cpp).
class RunRecording {
 public:
  // Opens the file and records the building; throws InputError naming the
  // path when it cannot be written.
  RunRecording(const RecordingOptions& options, const RunConfig& config, const GroundTruthMap& map);

  // The start frames, once the world has placed the robots.
  void Begin(const LiveWorld& world);
  void OnScans(const std::vector<StampedScan>& scans);
  // `robot`'s map changed (its scans; merges are seen by their cell count).
  void OnMapChanged(int robot) { robots_[robot].map_dirty = true; }
  // Poses, transforms and clock at `time_s`; maps, frontiers and plans that changed.
  void OnStep(double time_s, const LiveWorld& world, Team& team);
  // Writes the file whole; throws InputError naming the path when it cannot.
  void Close() { sink_.Close(); }

 private:
  struct Robot {
    bool map_dirty = true;
    std::optional<double> map_recorded_s;
    int map_known_cells = -1;
    std::vector<Point2> plan_recorded;
  };

  const RecordingOptions options_;
  const GroundTruthMap& map_;
  ros2::McapSink sink_;
  RunTopics topics_;
  std::vector<Robot> robots_;
};

}  // namespace rendezvous
