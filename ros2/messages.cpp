#include "ros2/messages.h"

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "ros2/cdr_writer.h"

namespace rendezvous::ros2 {
namespace {

// Each type's own .msg text (ROS 2 Humble's, comments and constants a
// decoder does not need left out) and the types its fields name.
struct Definition {
  const char* text;
  std::vector<const char*> uses;
};

const std::map<std::string, Definition>& Definitions() {
  static const std::map<std::string, Definition> definitions = {
      {"builtin_interfaces/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"builtin_interfaces/Duration", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/Time"}}},
      {"std_msgs/ColorRGBA", {"float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n", {}}},
      {"geometry_msgs/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/Pose",
       {"geometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n",
        {"geometry_msgs/Point", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/PoseStamped",
       {"std_msgs/Header header\ngeometry_msgs/Pose pose\n", {"std_msgs/Header", "geometry_msgs/Pose"}}},
      {"geometry_msgs/Transform",
       {"geometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n",
        {"geometry_msgs/Vector3", "geometry_msgs/Quaternion"}}},
      {"geometry_msgs/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n",
        {"std_msgs/Header", "geometry_msgs/Transform"}}},
      {"nav_msgs/MapMetaData",
       {"builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\n"
        "geometry_msgs/Pose origin\n",
        {"builtin_interfaces/Time", "geometry_msgs/Pose"}}},
      {"nav_msgs/OccupancyGrid",
       {"std_msgs/Header header\nnav_msgs/MapMetaData info\nint8[] data\n",
        {"std_msgs/Header", "nav_msgs/MapMetaData"}}},
      {"nav_msgs/Path",
       {"std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
        {"std_msgs/Header", "geometry_msgs/PoseStamped"}}},
      {"sensor_msgs/LaserScan",
       {"std_msgs/Header header\nfloat32 angle_min\nfloat32 angle_max\nfloat32 angle_increment\n"
        "float32 time_increment\nfloat32 scan_time\nfloat32 range_min\nfloat32 range_max\n"
        "float32[] ranges\nfloat32[] intensities\n",
        {"std_msgs/Header"}}},
      {"sensor_msgs/CompressedImage",
       {"std_msgs/Header header\nstring format\nuint8[] data\n", {"std_msgs/Header"}}},
      {"tf2_msgs/TFMessage", {"geometry_msgs/TransformStamped[] transforms\n", {"geometry_msgs/TransformStamped"}}},
      {"rosgraph_msgs/Clock", {"builtin_interfaces/Time clock\n", {"builtin_interfaces/Time"}}},
      {"visualization_msgs/UVCoordinate", {"float32 u\nfloat32 v\n", {}}},
      {"visualization_msgs/MeshFile", {"string filename\nuint8[] data\n", {}}},
      {"visualization_msgs/Marker",
       {"int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\n"
        "int32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\n"
        "int32 MESH_RESOURCE=10\nint32 TRIANGLE_LIST=11\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\n"
        "int32 DELETEALL=3\n"
        "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\n"
        "geometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\n"
        "bool frame_locked\ngeometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\n"
        "string texture_resource\nsensor_msgs/CompressedImage texture\n"
        "visualization_msgs/UVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\n"
        "visualization_msgs/MeshFile mesh_file\nbool mesh_use_embedded_materials\n",
        {"std_msgs/Header", "geometry_msgs/Pose", "geometry_msgs/Vector3", "std_msgs/ColorRGBA",
         "builtin_interfaces/Duration", "geometry_msgs/Point", "sensor_msgs/CompressedImage",
         "visualization_msgs/UVCoordinate", "visualization_msgs/MeshFile"}}},
      {"visualization_msgs/MarkerArray", {"visualization_msgs/Marker[] markers\n", {"visualization_msgs/Marker"}}},
  };
  return definitions;
}

// The type `name` ("nav_msgs/OccupancyGrid"): its text, then each type it
// uses, once, depth first, after a separator line and "MSG: <name>".
MessageType Assemble(const std::string& name) {
  const std::map<std::string, Definition>& definitions = Definitions();
  std::string text = definitions.at(name).text;
  std::set<std::string> done = {name};
  std::vector<std::string> pending(definitions.at(name).uses.rbegin(), definitions.at(name).uses.rend());
  while (!pending.empty()) {
    const std::string used = pending.back();
    pending.pop_back();
    if (!done.insert(used).second) continue;
    const Definition& definition = definitions.at(used);
    text += std::string(80, '=') + "\nMSG: " + used + "\n" + definition.text;
    pending.insert(pending.end(), definition.uses.rbegin(), definition.uses.rend());
  }
  const std::size_t slash = name.find('/');
  return {name.substr(0, slash) + "/msg" + name.substr(slash), text};
}

void Put(CdrWriter& out, const Time& time) {
  out.Write(time.sec);
  out.Write(time.nanosec);
}
void Put(CdrWriter& out, const Header& header) {
  Put(out, header.stamp);
  out.WriteString(header.frame_id);
}
void Put(CdrWriter& out, const Vector3& vector) {
  out.Write(vector.x);
  out.Write(vector.y);
  out.Write(vector.z);
}
void Put(CdrWriter& out, const Quaternion& rotation) {
  out.Write(rotation.x);
  out.Write(rotation.y);
  out.Write(rotation.z);
  out.Write(rotation.w);
}
void Put(CdrWriter& out, const Pose& pose) {
  Put(out, pose.position);
  Put(out, pose.orientation);
}
void Put(CdrWriter& out, const ColorRGBA& color) {
  out.Write(color.r);
  out.Write(color.g);
  out.Write(color.b);
  out.Write(color.a);
}
void Put(CdrWriter& out, const PoseStamped& pose) {
  Put(out, pose.header);
  Put(out, pose.pose);
}
void Put(CdrWriter& out, const Marker& marker) {
  Put(out, marker.header);
  out.WriteString(marker.ns);
  out.Write(marker.id);
  out.Write(marker.type);
  out.Write(marker.action);
  Put(out, marker.pose);
  Put(out, marker.scale);
  Put(out, marker.color);
  Put(out, marker.lifetime);
  out.WriteBool(marker.frame_locked);
  out.WriteCount(marker.points.size());
  for (const Vector3& point : marker.points) Put(out, point);
  out.WriteCount(0);         // colors
  out.WriteString("");       // texture_resource
  Put(out, Header{});        // texture: header,
  out.WriteString("");       //   format,
  out.WriteCount(0);         //   data
  out.WriteCount(0);         // uv_coordinates
  out.WriteString(marker.text);
  out.WriteString("");       // mesh_resource
  out.WriteString("");       // mesh_file: filename,
  out.WriteCount(0);         //   data
  out.WriteBool(false);      // mesh_use_embedded_materials
}

}  // namespace

Time TimeOf(double time_s) {
  const std::uint64_t nanoseconds = NanosecondsOf(time_s);
  return {static_cast<std::int32_t>(nanoseconds / 1000000000ull),
          static_cast<std::uint32_t>(nanoseconds % 1000000000ull)};
}

std::uint64_t NanosecondsOf(double time_s) {
  if (!std::isfinite(time_s) || time_s <= 0.0) return 0;
  const double limit_s = static_cast<double>(std::numeric_limits<std::int32_t>::max());
  return static_cast<std::uint64_t>(std::llround(std::min(time_s, limit_s) * 1e9));
}

Pose PlanarPose(double x, double y, double yaw) {
  Pose pose;
  pose.position = {x, y, 0.0};
  pose.orientation = {0.0, 0.0, std::sin(yaw / 2.0), std::cos(yaw / 2.0)};
  return pose;
}

std::vector<std::uint8_t> Encode(const OccupancyGrid& message) {
  CdrWriter out;
  Put(out, message.header);
  Put(out, message.map_load_time);
  out.Write(message.resolution);
  out.Write(message.width);
  out.Write(message.height);
  Put(out, message.origin);
  out.WriteSequence(message.data);
  return out.Take();
}

std::vector<std::uint8_t> Encode(const LaserScan& message) {
  CdrWriter out;
  Put(out, message.header);
  for (const float value : {message.angle_min, message.angle_max, message.angle_increment, message.time_increment,
                            message.scan_time, message.range_min, message.range_max}) {
    out.Write(value);
  }
  out.WriteSequence(message.ranges);
  out.WriteSequence(message.intensities);
  return out.Take();
}

std::vector<std::uint8_t> Encode(const PoseStamped& message) {
  CdrWriter out;
  Put(out, message);
  return out.Take();
}

std::vector<std::uint8_t> Encode(const Path& message) {
  CdrWriter out;
  Put(out, message.header);
  out.WriteCount(message.poses.size());
  for (const PoseStamped& pose : message.poses) Put(out, pose);
  return out.Take();
}

std::vector<std::uint8_t> Encode(const TFMessage& message) {
  CdrWriter out;
  out.WriteCount(message.transforms.size());
  for (const TransformStamped& transform : message.transforms) {
    Put(out, transform.header);
    out.WriteString(transform.child_frame_id);
    Put(out, transform.translation);
    Put(out, transform.rotation);
  }
  return out.Take();
}

std::vector<std::uint8_t> Encode(const Clock& message) {
  CdrWriter out;
  Put(out, message.clock);
  return out.Take();
}

std::vector<std::uint8_t> Encode(const MarkerArray& message) {
  CdrWriter out;
  out.WriteCount(message.markers.size());
  for (const Marker& marker : message.markers) Put(out, marker);
  return out.Take();
}

#define RENDEZVOUS_ROS2_TYPE(Message, name)   \
  template <>                                 \
  const MessageType& TypeOf<Message>() {      \
    static const MessageType type = Assemble(name); \
    return type;                              \
  }
RENDEZVOUS_ROS2_TYPE(OccupancyGrid, "nav_msgs/OccupancyGrid")
RENDEZVOUS_ROS2_TYPE(LaserScan, "sensor_msgs/LaserScan")
RENDEZVOUS_ROS2_TYPE(PoseStamped, "geometry_msgs/PoseStamped")
RENDEZVOUS_ROS2_TYPE(Path, "nav_msgs/Path")
RENDEZVOUS_ROS2_TYPE(TFMessage, "tf2_msgs/TFMessage")
RENDEZVOUS_ROS2_TYPE(Clock, "rosgraph_msgs/Clock")
RENDEZVOUS_ROS2_TYPE(MarkerArray, "visualization_msgs/MarkerArray")
#undef RENDEZVOUS_ROS2_TYPE

}  // namespace rendezvous::ros2
