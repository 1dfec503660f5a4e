// The agent loop both modes drive (agent/agent_node.h): what it sends, when,
// and what it drops, through a radio that records.
#include "agent/agent_node.h"

#include <doctest/doctest.h>

#include <vector>

namespace rendezvous {
namespace {

class RecordingRadio final : public AgentRadio {
 public:
  void Send(TeamMessage message) override { sent.push_back(std::move(message)); }
  template <typename Message>
  std::vector<Message> Sent() const {
    std::vector<Message> found;
    for (const TeamMessage& message : sent) {
      if (const auto* value = std::get_if<Message>(&message)) found.push_back(*value);
    }
    return found;
  }
  std::vector<TeamMessage> sent;
};

TeamAgentOptions TwoRobots() {
  TeamAgentOptions options;
  options.robot_count = 2;
  return options;
}

LinkState Apart() {
  LinkState state;
  state.epoch = 1;
  state.cluster_of = {0, 1};
  return state;
}

TEST_CASE("agent node: a control step when its schedule is due, a pose each step, the status every 0.5 s") {
  RecordingRadio radio;
  ModelledMerges merges(0.0);
  AgentNode node(0, TwoRobots(), radio, merges, nullptr, nullptr, LoopSchedule{0.2, 0.25});
  node.OnLinkState(Apart());
  for (int tick = 0; tick < 20; ++tick) node.Tick(0.1 * tick, Pose2{0.01 * tick, 0.0, 0.0});
  // Due at 0.25, 0.45, ...: steps at the first tick at or after each, 0.3, 0.5, ..., 1.9.
  CHECK(node.steps() == 9);
  const std::vector<StampedPose> poses = radio.Sent<StampedPose>();
  REQUIRE(poses.size() == 9);
  CHECK(poses[0].time_s == doctest::Approx(0.3));
  CHECK(poses[3].robot_id == 0);
  CHECK(poses[3].time_s == doctest::Approx(0.9));
  CHECK(poses[3].pose.x == doctest::Approx(0.09));
  std::vector<double> status_times;
  for (const AgentStatus& status : radio.Sent<AgentStatus>()) status_times.push_back(status.time_s);
  REQUIRE(status_times.size() == 4);
  CHECK(status_times[0] == doctest::Approx(0.3));
  CHECK(status_times[1] == doctest::Approx(0.9));  // The first step at or after 0.8.
  CHECK(status_times[2] == doctest::Approx(1.3));
  CHECK(status_times[3] == doctest::Approx(1.9));
  // The gaps between control steps are the schedule's.
  CHECK(node.Status(1.9).control_gap_max_s == doctest::Approx(0.2));
}

TEST_CASE("agent node: a teammate's message stamped with its own id is not taken for its own") {
  RecordingRadio radio;
  ModelledMerges merges(0.0);
  AgentNode node(0, TwoRobots(), radio, merges);
  node.OnLinkState(Apart());
  StampedScan forged;
  forged.robot_id = 0;
  forged.scan.ranges.assign(360, 2.0f);
  forged.scan.angle_increment = 2.0 * 3.14159265358979 / 360.0;
  node.OnPeerMessage(forged);  // Would be integrated into its map as its own scan.
  CHECK(node.agent().explorer().map().KnownBox().width == 0);
  node.OnScan(forged);  // Its own lidar.
  CHECK(node.agent().explorer().map().KnownBox().width > 20);
  // Alone, it forwards its scans to nobody.
  CHECK(radio.Sent<StampedScan>().empty());
}

TEST_CASE("agent node: a slow step is a stall, and one while merging is reported apart") {
  RecordingRadio radio;
  ModelledMerges merges(0.0);
  AgentNode node(0, TwoRobots(), radio, merges);
  node.OnLinkState(Apart());
  node.Step(0.0, Pose2{});
  node.RecordStall(0.02);
  node.Step(0.1, Pose2{});
  node.RecordStall(0.4);
  const AgentStatus status = node.Status(0.1);
  CHECK(status.control_stall_max_s == doctest::Approx(0.4));
  CHECK(status.control_stall_merging_max_s == 0.0);  // No merge was under way.
  CHECK(node.coasting_steps() == 0);
}

}  // namespace
}  // namespace rendezvous
