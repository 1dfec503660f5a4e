// An agent process's team over DDS (deployment/team_radio.h), in one
// process: two robots' participants on the loopback config, a domain of
// their own and a partition prefix unique to the test run.
#include "deployment/team_radio.h"

#include <doctest/doctest.h>

#include <unistd.h>

#include <chrono>
#include <thread>

#include "transport/topics.h"

namespace rendezvous {
namespace {

constexpr int kDomain = 11;

std::string UniquePrefix(const char* test) { return std::string(test) + "-" + std::to_string(getpid()); }

TeamDecoding ThreeRobots() { return {{3, 1000.0}, OccupancyMapOptions{}}; }

// Polls `take` for up to `seconds` until `done`.
template <typename Take, typename Done>
void PollFor(double seconds, const Take& take, const Done& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    take();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

TEST_CASE("team radio: a robot hears a teammate's streamed messages while they are mates, and nothing after") {
  const std::string prefix = UniquePrefix("streamed");
  dds::Participant robot0(kDomain), robot1(kDomain);
  MapLane lane;
  DdsTeamRadio radio(robot1, prefix, 1, lane);
  dds::RejectionLog rejections("test");
  ClusterReaders readers(robot0, prefix, ThreeRobots(), rejections);
  readers.Follow({1});
  std::vector<TeamMessage> heard;
  const auto take = [&]() { readers.TakeMessages([&](TeamMessage message) { heard.push_back(std::move(message)); }); };
  // Until the reader has matched the writer, a pose may go unheard: send until one is heard.
  PollFor(5.0, [&]() { radio.Send(StampedPose{1, 2.5, Pose2{1.0, 2.0, 0.5}}); take(); }, [&]() { return !heard.empty(); });
  REQUIRE(!heard.empty());
  const auto* pose = std::get_if<StampedPose>(&heard.front());
  REQUIRE(pose != nullptr);
  CHECK(pose->robot_id == 1);
  CHECK(pose->time_s == doctest::Approx(2.5));
  CHECK(pose->pose.y == doctest::Approx(2.0));
  AgentStatus status;
  status.robot_id = 1;
  status.time_s = 3.0;
  status.leader = 0;
  radio.Send(status);
  PollFor(2.0, take, [&]() { return std::holds_alternative<AgentStatus>(heard.back()); });
  CHECK(std::get<AgentStatus>(heard.back()).leader == 0);
  CHECK(radio.bytes_sent() > 0);

  readers.Follow({});  // Robot 1 left the cluster.
  heard.clear();
  for (int i = 0; i < 20; ++i) {
    radio.Send(StampedPose{1, 4.0, Pose2{}});
    take();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  CHECK(heard.empty());
  CHECK(rejections.Counts().empty());
}

TEST_CASE("team radio: the roll call names whom DDS has not joined it to, and a followed mate without writers is deaf once") {
  const std::string prefix = UniquePrefix("roll-call");
  dds::Participant robot0(kDomain), robot1(kDomain), sim(kDomain);
  auto run_status = dds::OpenReader(robot0, dds::topics::kRunStatus, prefix);
  RollCall roll_call(robot0, prefix, 0, 3, run_status->get());
  CHECK(roll_call.Unheard() == std::vector<std::string>{"the simulator", "agent 1", "agent 2"});
  CHECK_FALSE(roll_call.HearsAllBefore());  // Not the simulator.
  // Robot 1's roll call: the simulator and robot 0 come before it, robot 2 after.
  auto run_status1 = dds::OpenReader(robot1, dds::topics::kRunStatus, prefix);
  RollCall roll_call1(robot1, prefix, 1, 3, run_status1->get());
  auto sim_run_status = dds::OpenWriter(sim, dds::topics::kRunStatus, prefix);
  auto election1 = dds::OpenWriter(robot1, dds::topics::kElection, prefix, 1);
  std::vector<std::string> unheard;
  PollFor(5.0, [&]() { unheard = roll_call.Unheard(); }, [&]() { return unheard.size() == 1; });
  CHECK(unheard == std::vector<std::string>{"agent 2"});  // It has no writer.
  CHECK(roll_call.HearsAllBefore());  // Robot 2 comes after robot 0.
  PollFor(5.0, [&]() {}, [&]() { return roll_call1.Unheard().size() == 2; });
  CHECK(roll_call1.Unheard() == std::vector<std::string>{"agent 0", "agent 2"});
  CHECK_FALSE(roll_call1.HearsAllBefore());  // Robot 0 has no election writer yet.
  auto election0 = dds::OpenWriter(robot0, dds::topics::kElection, prefix, 0);
  PollFor(5.0, [&]() {}, [&]() { return roll_call1.HearsAllBefore(); });
  CHECK(roll_call1.HearsAllBefore());
  CHECK(roll_call1.Unheard() == std::vector<std::string>{"agent 2"});

  dds::RejectionLog rejections("test");
  ClusterReaders readers(robot0, prefix, ThreeRobots(), rejections);
  // Robot 1's writer matched once one of its heartbeats is heard.
  const auto hear_robot_1 = [&]() {
    ElectionMessage heartbeat;
    heartbeat.sender = 1;
    bool heard = false;
    PollFor(
        5.0,
        [&]() {
          wire::ToWire(heartbeat, 1.0, [&](const rendezvous_msg_Election& sample) { election1->Write(sample, 0); });
          readers.TakeElections([&](const ElectionMessage& message) { heard |= message.sender == 1; });
        },
        [&]() { return heard; });
    REQUIRE(heard);
  };
  readers.Follow({1, 2});
  CHECK(readers.NewlyDeaf(60.0).empty());  // Too soon to say.
  hear_robot_1();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(readers.NewlyDeaf(0.2) == std::vector<int>{2});
  CHECK(readers.NewlyDeaf(0.2).empty());  // Said once.
  readers.Follow({1});
  readers.Follow({1, 2});  // Followed again: said again, in time.
  hear_robot_1();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(readers.NewlyDeaf(0.2) == std::vector<int>{2});
}

TEST_CASE("team radio: a sample on a mate's topic that names another robot, or a robot outside the team, is dropped and counted") {
  const std::string prefix = UniquePrefix("forged");
  dds::Participant robot0(kDomain), rogue(kDomain);
  auto forged = dds::OpenWriter(rogue, dds::topics::kPose, prefix, 1);
  dds::RejectionLog rejections("test");
  ClusterReaders readers(robot0, prefix, ThreeRobots(), rejections);
  readers.Follow({1});
  std::vector<TeamMessage> heard;
  const auto count = [&]() {
    const nlohmann::json counts = rejections.Counts();
    return counts.contains("robot_1/pose") ? counts["robot_1/pose"].get<int>() : 0;
  };
  PollFor(5.0, [&]() {
    wire::ToWire(StampedPose{2, 1.0, Pose2{}}, [&](const rendezvous_msg_PoseStamped& sample) { forged->Write(sample, 0); });
    readers.TakeMessages([&](TeamMessage message) { heard.push_back(std::move(message)); });
  }, [&]() { return count() > 0; });
  CHECK(count() > 0);
  wire::ToWire(StampedPose{7, 1.0, Pose2{}}, [&](const rendezvous_msg_PoseStamped& sample) { forged->Write(sample, 0); });
  const int before = count();
  PollFor(2.0, [&]() { readers.TakeMessages([&](TeamMessage message) { heard.push_back(std::move(message)); }); },
          [&]() { return count() > before; });
  CHECK(count() > before);
  CHECK(heard.empty());
}

TEST_CASE("team radio: a map snapshot goes out through the map lane and arrives whole") {
  const std::string prefix = UniquePrefix("snapshot");
  dds::Participant robot0(kDomain), robot1(kDomain);
  MapLane lane0, lane1;
  DdsTeamRadio radio0(robot0, prefix, 0, lane0), radio1(robot1, prefix, 1, lane1);
  dds::RejectionLog rejections("test");
  ClusterReaders readers0(robot0, prefix, ThreeRobots(), rejections), readers1(robot1, prefix, ThreeRobots(), rejections);
  readers0.Follow({1});

  OccupancyMap map{OccupancyMapOptions{}};
  LaserScan scan;
  scan.angle_increment = 2.0 * 3.14159265358979 / 360.0;
  scan.ranges.assign(360, 3.0f);
  map.IntegrateScan(Pose2{}, scan);
  radio1.Send(std::make_shared<const MapSnapshot>(MapSnapshot{1, 12.0, 4, map, std::nullopt}));
  CHECK(lane1.outgoing.size() == 1);  // Queued for the map thread; nothing encoded on the control thread.
  RunMapLane(lane1, radio1, readers1);  // The sender's map thread publishes it (latched).
  CHECK(lane1.outgoing.empty());
  PollFor(5.0, [&]() { RunMapLane(lane0, radio0, readers0); }, [&]() { return !lane0.arrived.empty(); });
  REQUIRE(lane0.arrived.size() == 1);
  const MapSnapshot& arrived = *lane0.arrived.front();
  CHECK(arrived.robot_id == 1);
  CHECK(arrived.epoch == 4);
  CHECK(arrived.time_s == doctest::Approx(12.0));
  CHECK(arrived.map.KnownBox().width == map.KnownBox().width);
  CHECK(!arrived.trace.has_value());
}

}  // namespace
}  // namespace rendezvous
