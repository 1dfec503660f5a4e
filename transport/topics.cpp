#include "transport/topics.h"

namespace rendezvous::dds {

std::string RobotTopic(int robot, const std::string& name) { return "robot_" + std::to_string(robot) + "/" + name; }
std::string SimPartition(const std::string& prefix) { return prefix + "/sim"; }
std::string RobotPartition(const std::string& prefix, int robot) { return prefix + "/robot_" + std::to_string(robot); }

std::string TopicName(const TopicRow& topic, int robot) {
  return topic.per_robot ? RobotTopic(robot, topic.name) : std::string(topic.name);
}

std::string PartitionOf(const TopicRow& topic, const std::string& prefix, int robot) {
  return topic.partition == Partition::kSim ? SimPartition(prefix) : RobotPartition(prefix, robot);
}

}  // namespace rendezvous::dds
