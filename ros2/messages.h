// The ROS 2 messages this project publishes and records, as plain structs
// with the fields ROS 2 Humble and Jazzy define (the same for these types),
// each with its CDR encoding (cdr_writer.h) and its type: the name rosbag2
// and MCAP use ("nav_msgs/msg/OccupancyGrid") and the message definition in
// ROS 2 .msg syntax with every nested type after it, as MCAP's "ros2msg"
// schema encoding asks. Fields a viewer needs and this project never sets
// (a marker's texture, mesh) are written with their defaults.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rendezvous::ros2 {

struct Time {  // builtin_interfaces/Time (also Duration's layout).
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
// Simulated seconds as a stamp; negative and non-finite times are 0.
Time TimeOf(double time_s);
std::uint64_t NanosecondsOf(double time_s);

struct Header {  // std_msgs/Header
  Time stamp;
  std::string frame_id;
};
struct Vector3 {  // geometry_msgs/Vector3 and geometry_msgs/Point
  double x = 0.0, y = 0.0, z = 0.0;
};
struct Quaternion {  // geometry_msgs/Quaternion
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
};
struct Pose {  // geometry_msgs/Pose
  Vector3 position;
  Quaternion orientation;
};
// A planar pose: yaw about z.
Pose PlanarPose(double x, double y, double yaw);

struct OccupancyGrid {  // nav_msgs/OccupancyGrid (with its MapMetaData)
  Header header;
  Time map_load_time;
  float resolution = 0.0f;
  std::uint32_t width = 0, height = 0;
  Pose origin;
  std::vector<std::int8_t> data;  // Row-major from the origin; 0 free, 100 occupied, -1 unknown.
};
struct LaserScan {  // sensor_msgs/LaserScan
  Header header;
  float angle_min = 0.0f, angle_max = 0.0f, angle_increment = 0.0f;
  float time_increment = 0.0f, scan_time = 0.0f;
  float range_min = 0.0f, range_max = 0.0f;
  std::vector<float> ranges, intensities;
};
struct PoseStamped {  // geometry_msgs/PoseStamped
  Header header;
  Pose pose;
};
struct Path {  // nav_msgs/Path
  Header header;
  std::vector<PoseStamped> poses;
};
struct TransformStamped {  // geometry_msgs/TransformStamped
  Header header;
  std::string child_frame_id;
  Vector3 translation;
  Quaternion rotation;
};
struct TFMessage {  // tf2_msgs/TFMessage
  std::vector<TransformStamped> transforms;
};
struct Clock {  // rosgraph_msgs/Clock
  Time clock;
};
struct ColorRGBA {  // std_msgs/ColorRGBA
  float r = 0.0f, g = 0.0f, b = 0.0f, a = 1.0f;
};
struct Marker {  // visualization_msgs/Marker
  enum Type : std::int32_t { kLineStrip = 4, kCubeList = 6, kSphereList = 7, kPoints = 8 };
  enum Action : std::int32_t { kAdd = 0, kDelete = 2, kDeleteAll = 3 };
  Header header;
  std::string ns;
  std::int32_t id = 0;
  std::int32_t type = kPoints;
  std::int32_t action = kAdd;
  Pose pose;
  Vector3 scale;
  ColorRGBA color;
  Time lifetime;  // 0: forever.
  bool frame_locked = false;
  std::vector<Vector3> points;
  std::string text;
};
struct MarkerArray {  // visualization_msgs/MarkerArray
  std::vector<Marker> markers;
};

// A message type: its ROS 2 name and its "ros2msg" definition.
struct MessageType {
  std::string name;
  std::string definition;
};

// The CDR encoding of each message, and its type.
std::vector<std::uint8_t> Encode(const OccupancyGrid& message);
std::vector<std::uint8_t> Encode(const LaserScan& message);
std::vector<std::uint8_t> Encode(const PoseStamped& message);
std::vector<std::uint8_t> Encode(const Path& message);
std::vector<std::uint8_t> Encode(const TFMessage& message);
std::vector<std::uint8_t> Encode(const Clock& message);
std::vector<std::uint8_t> Encode(const MarkerArray& message);

template <typename Message>
const MessageType& TypeOf();

}  // namespace rendezvous::ros2
