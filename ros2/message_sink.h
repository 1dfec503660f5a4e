// Where ROS 2 messages go: an MCAP recording (McapSink, here) or a ROS 2
// domain over DDS (deployment/ros2_publisher.h). One overload per message
// type, so a sink that hands structs to DDS and one that stores CDR share
// every caller: batch recordings and the deployment's view process.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>

#include "ros2/mcap_writer.h"
#include "ros2/messages.h"

namespace rendezvous::ros2 {

// How a topic is offered: kLatched (reliable, transient local, depth 1: a
// map, the static transforms), kStream (reliable, volatile).
enum class TopicKind { kStream, kLatched };

class MessageSink {
 public:
  virtual ~MessageSink() = default;
  // `message` on `topic` ("/robot_0/map"), stamped with simulated `time_s`.
  virtual void Publish(const std::string& topic, TopicKind kind, double time_s, const OccupancyGrid& message) = 0;
  virtual void Publish(const std::string& topic, TopicKind kind, double time_s, const LaserScan& message) = 0;
  virtual void Publish(const std::string& topic, TopicKind kind, double time_s, const PoseStamped& message) = 0;
  virtual void Publish(const std::string& topic, TopicKind kind, double time_s, const Path& message) = 0;
  virtual void Publish(const std::string& topic, TopicKind kind, double time_s, const TFMessage& message) = 0;
  virtual void Publish(const std::string& topic, TopicKind kind, double time_s, const Clock& message) = 0;
  virtual void Publish(const std::string& topic, TopicKind kind, double time_s, const MarkerArray& message) = 0;
};

// An MCAP file (mcap_writer.h): a channel per topic, made at its first
// message, with its type's "ros2msg" schema; messages in CDR, logged at
// their simulated time.
class McapSink final : public MessageSink {
 public:
  McapSink(const std::string& path, const std::string& library) : writer_(path, McapOptions{"ros2", library}) {}
  void Publish(const std::string& topic, TopicKind, double time_s, const OccupancyGrid& message) override { Add(topic, time_s, message); }
  void Publish(const std::string& topic, TopicKind, double time_s, const LaserScan& message) override { Add(topic, time_s, message); }
  void Publish(const std::string& topic, TopicKind, double time_s, const PoseStamped& message) override { Add(topic, time_s, message); }
  void Publish(const std::string& topic, TopicKind, double time_s, const Path& message) override { Add(topic, time_s, message); }
  void Publish(const std::string& topic, TopicKind, double time_s, const TFMessage& message) override { Add(topic, time_s, message); }
  void Publish(const std::string& topic, TopicKind, double time_s, const Clock& message) override { Add(topic, time_s, message); }
  void Publish(const std::string& topic, TopicKind, double time_s, const MarkerArray& message) override { Add(topic, time_s, message); }
  // Writes the file whole (McapWriter::Close).
  void Close() { writer_.Close(); }
  const std::string& path() const { return writer_.path(); }

 private:
  template <typename Message>
  void Add(const std::string& topic, double time_s, const Message& message) {
    auto channel = channels_.find(topic);
    if (channel == channels_.end()) {
      const MessageType& type = TypeOf<Message>();
      auto schema = schemas_.find(type.name);
      if (schema == schemas_.end()) {
        schema = schemas_.emplace(type.name, writer_.AddSchema(type.name, "ros2msg", type.definition)).first;
      }
      channel = channels_.emplace(topic, writer_.AddChannel(schema->second, topic, "cdr")).first;
    }
    writer_.Write(channel->second, NanosecondsOf(time_s), Encode(message));
  }

  McapWriter writer_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
};

}  // namespace rendezvous::ros2
