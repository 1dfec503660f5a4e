#include "ros2/conversions.h"

#include <cmath>

namespace rendezvous::ros2 {

std::string RobotMapFrame(int robot) { return "robot_" + std::to_string(robot) + "/map"; }
std::string RobotBaseFrame(int robot) { return "robot_" + std::to_string(robot) + "/base_link"; }
std::string RobotTopic(int robot, const std::string& name) { return "/robot_" + std::to_string(robot) + "/" + name; }

OccupancyGrid MapMessage(const OccupancyMap& map, double time_s, const std::string& frame) {
  OccupancyGrid grid;
  grid.header = {TimeOf(time_s), frame};
  grid.map_load_time = grid.header.stamp;
  const CellBox box = map.KnownBox();
  const double resolution = map.resolution();
  grid.resolution = static_cast<float>(resolution);
  if (box.CellCount() == 0) {
    grid.width = grid.height = 1;
    grid.data = {kUnknownValue};
    return grid;
  }
  grid.width = static_cast<std::uint32_t>(box.width);
  grid.height = static_cast<std::uint32_t>(box.height);
  const Point2 corner = map.CenterOf(box.min) - Point2(resolution / 2.0, resolution / 2.0);
  grid.origin = PlanarPose(corner.x(), corner.y(), 0.0);
  grid.data.resize(box.CellCount());
  std::int8_t* out = grid.data.data();
  for (int y = box.min.y; y < box.min.y + box.height; ++y) {  // Row-major from the box's corner.
    for (int x = box.min.x; x < box.min.x + box.width; ++x) {
      const CellClass cell = map.ClassOf({x, y});
      *out++ = cell == CellClass::kFree ? kFreeValue : cell == CellClass::kOccupied ? kOccupiedValue : kUnknownValue;
    }
  }
  return grid;
}

LaserScan ScanMessage(const rendezvous::LaserScan& scan, double time_s, const std::string& frame) {
  LaserScan message;
  message.header = {TimeOf(time_s), frame};
  message.angle_min = static_cast<float>(scan.angle_min);
  message.angle_increment = static_cast<float>(scan.angle_increment);
  message.angle_max = static_cast<float>(scan.AngleOf(std::max<int>(0, static_cast<int>(scan.ranges.size()) - 1)));
  message.range_max = static_cast<float>(scan.range_max);
  message.ranges = scan.ranges;
  // REP 117: a beam that saw nothing is +inf, not range_max.
  for (float& range : message.ranges) {
    if (range >= scan.range_max) range = INFINITY;
  }
  return message;
}

PoseStamped PoseMessage(const Pose2& pose, double time_s, const std::string& frame) {
  return {{TimeOf(time_s), frame}, PlanarPose(pose.x, pose.y, pose.theta)};
}

Path PathMessage(const std::vector<Point2>& waypoints, double time_s, const std::string& frame) {
  Path path;
  path.header = {TimeOf(time_s), frame};
  double heading = 0.0;
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (i + 1 < waypoints.size()) {
      const Point2 step = waypoints[i + 1] - waypoints[i];
      heading = std::atan2(step.y(), step.x());
    }
    path.poses.push_back(PoseMessage({waypoints[i].x(), waypoints[i].y(), heading}, time_s, frame));
  }
  return path;
}

TransformStamped TransformMessage(const Pose2& child_in_parent, double time_s, const std::string& parent,
                                  const std::string& child) {
  TransformStamped transform;
  transform.header = {TimeOf(time_s), parent};
  transform.child_frame_id = child;
  const Pose pose = PlanarPose(child_in_parent.x, child_in_parent.y, child_in_parent.theta);
  transform.translation = pose.position;
  transform.rotation = pose.orientation;
  return transform;
}

MarkerArray FrontierMarkers(const std::vector<Frontier>& real, const std::vector<Frontier>& virtual_frontiers,
                            const OccupancyMap& map, double time_s, const std::string& frame) {
  MarkerArray array;
  auto marker = [&](const std::vector<Frontier>& frontiers, const char* ns, ColorRGBA color) {
    Marker points;
    points.header = {TimeOf(time_s), frame};
    points.ns = ns;
    points.type = Marker::kPoints;
    points.scale = {map.resolution(), map.resolution(), 0.0};
    points.color = color;
    for (const Frontier& frontier : frontiers) {
      for (const CellIndex& cell : frontier.cells) {
        const Point2 center = map.CenterOf(cell);
        points.points.push_back({center.x(), center.y(), 0.0});
      }
    }
    array.markers.push_back(std::move(points));
  };
  marker(real, "frontiers", {0.12f, 0.47f, 0.71f, 1.0f});
  marker(virtual_frontiers, "virtual_frontiers", {1.0f, 0.5f, 0.05f, 1.0f});
  return array;
}

}  // namespace rendezvous::ros2
