// The ROS 2 view of a deployment: the run's topics (ros2/message_sink.h)
// published over DDS as a ROS 2 node's would be, for rviz2, Foxglove or
// `ros2 topic echo` with rmw_cyclonedds_cpp: topic "rt/<name>", the types of
// idl/ros2.idl (rosidl's names, final, no keys), the default partition,
// reliable; maps and static transforms also transient local (depth 1), as
// map_server and static_transform_publisher offer them.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "ros2/message_sink.h"
#include "transport/dds.h"

namespace rendezvous {

class Ros2Publisher final : public ros2::MessageSink {
 public:
  // A plain participant on `domain` (DDS Security's participants cannot
  // share a process's domain with it: the deployment runs on another).
  explicit Ros2Publisher(int domain);
  ~Ros2Publisher() override;

  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const ros2::OccupancyGrid& message) override;
  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const ros2::LaserScan& message) override;
  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const ros2::PoseStamped& message) override;
  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const ros2::Path& message) override;
  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const ros2::TFMessage& message) override;
  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const ros2::Clock& message) override;
  void Publish(const std::string& topic, ros2::TopicKind kind, double time_s, const ros2::MarkerArray& message) override;

 private:
  // The writer of `topic`, made at its first sample.
  dds_entity_t WriterFor(const std::string& topic, ros2::TopicKind kind, const dds_topic_descriptor_t* descriptor);
  void Write(dds_entity_t writer, const void* sample, const std::string& topic);

  dds::Participant participant_;
  std::map<std::string, std::unique_ptr<dds::Entity>> writers_;
};

}  // namespace rendezvous
