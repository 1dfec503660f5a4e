// The robot stack's types as ROS 2 messages (messages.h), for recordings and
// the ROS 2 view. Frames follow REP 105 per robot: "world" (the building's
// map frame), "robot_N/map" (robot N's own map frame, its start pose in the
// world), "robot_N/base_link" (the robot; the lidar sits at its centre).
#pragma once

#include <string>
#include <vector>

#include "agent/frontier_detector.h"
#include "agent/laser_scan.h"
#include "agent/occupancy_map.h"
#include "common/geometry.h"
#include "ros2/messages.h"

namespace rendezvous::ros2 {

inline const std::string kWorldFrame = "world";
std::string RobotMapFrame(int robot);
std::string RobotBaseFrame(int robot);
// "/robot_N/<name>"
std::string RobotTopic(int robot, const std::string& name);

// ROS occupancy values.
inline constexpr std::int8_t kFreeValue = 0, kOccupiedValue = 100, kUnknownValue = -1;

// A robot's map over the box of its known cells (a 1 x 1 unknown grid when
// nothing is known).
OccupancyGrid MapMessage(const OccupancyMap& map, double time_s, const std::string& frame);
// A lidar scan taken at `time_s` (range_min 0: the simulated lidar has none).
LaserScan ScanMessage(const rendezvous::LaserScan& scan, double time_s, const std::string& frame);
PoseStamped PoseMessage(const Pose2& pose, double time_s, const std::string& frame);
// A path of waypoints; each heads to the next (the last keeps the one before).
Path PathMessage(const std::vector<Point2>& waypoints, double time_s, const std::string& frame);
TransformStamped TransformMessage(const Pose2& child_in_parent, double time_s, const std::string& parent,
                                  const std::string& child);
// Real frontiers (namespace "frontiers", blue) and virtual ones
// ("virtual_frontiers", orange) as two point markers of their cells, each
// marker replacing the one before it.
MarkerArray FrontierMarkers(const std::vector<Frontier>& real, const std::vector<Frontier>& virtual_frontiers,
                            const OccupancyMap& map, double time_s, const std::string& frame);

}  // namespace rendezvous::ros2
