// The referee both modes share (simulator/experiment/episode.h): who moves, links,
// why a run ends, lost agents, leader agreement, leader events.
#include "simulator/experiment/episode.h"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include "simulator/experiment/run_config.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

// Robots in ClosedRoom() at explicit starts, without actuation noise.
RunConfig RoomConfig(const nlohmann::json& starts) {
  return ParseRunConfig({{"robots", starts.size()},
                         {"method", "fbe"},
                         {"time_limit_s", 30},
                         {"starts", {{"poses", starts}}},
                         {"robot", {{"speed_noise_fraction", 0.0}, {"turn_noise_fraction", 0.0}}}},
                        "test");
}

AgentStatus StatusOf(int robot, double time_s, int leader, AgentState state = AgentState::kExploring) {
  AgentStatus status;
  status.robot_id = robot;
  status.time_s = time_s;
  status.leader = leader;
  status.term = 1;
  status.state = state;
  return status;
}

// Steps until the episode ends (or `steps` run), every robot driving ahead.
std::string RunUntilEnd(Episode& episode, int steps, const VelocityCommand& command = {}) {
  for (int step = 0; step < steps; ++step) {
    episode.BeginStep();
    if (const std::optional<EndReason> reason = episode.Ended()) return ToString(*reason);
    episode.EndStep(std::vector<VelocityCommand>(episode.robot_count(), command));
  }
  return "";
}

TEST_CASE("episode: robots in sight meet at the first link update and the run ends in rendezvous") {
  const GroundTruthMap map = testing::ClosedRoom();
  Episode episode(RoomConfig({{1.5, 1.5, 0.0}, {3.5, 1.5, 0.0}}), map);
  const std::optional<LinkState> links = episode.BeginStep();
  REQUIRE(links);
  CHECK(links->links == std::vector<std::pair<int, int>>{{0, 1}});
  CHECK(episode.Ended() == std::optional<EndReason>(EndReason::kRendezvous));
}

TEST_CASE("episode: a lost robot stops and no longer counts, and the others' meeting ends the run") {
  const GroundTruthMap map = testing::ClosedRoom();
  // 0 and 1 meet at once; 2 is 3.8 m from 1, out of range.
  Episode episode(RoomConfig({{1.5, 1.5, 0.0}, {3.5, 1.5, 0.0}, {5.0, 5.0, 3.14}}), map);
  episode.BeginStep();
  REQUIRE_FALSE(episode.Ended());
  episode.EndStep({{}, {}, {}});
  episode.MarkLost(2);
  CHECK_FALSE(episode.present(2));
  CHECK(episode.lost_time_s(2) == doctest::Approx(0.1));
  const Pose2 before = episode.world().Odometry(2).pose;
  CHECK(RunUntilEnd(episode, 20, {0.3, 0.0}) == "rendezvous");
  CHECK(episode.world().Odometry(2).pose.x == doctest::Approx(before.x));  // It never drove.
  REQUIRE(episode.LostRobots().size() == 1u);
  CHECK(episode.LostRobots()[0].at("robot") == 2);
  // What it says afterwards is not heard.
  episode.OnStatus(2, StatusOf(2, 5.0, 2));
  CHECK_FALSE(episode.status(2));
}

TEST_CASE("episode: when every agent reports it finished no robot moves and the run ends") {
  const GroundTruthMap map = testing::ClosedRoom();
  Episode episode(RoomConfig({{1.5, 1.5, 0.0}}), map);
  CHECK(RunUntilEnd(episode, 3) == "");
  episode.OnStatus(0, StatusOf(0, 0.3, 0, AgentState::kFinished));
  CHECK(RunUntilEnd(episode, 3) == "exploration_complete");
  const RunOutcome outcome = episode.Outcome(EndReason::kExplorationComplete);
  CHECK(outcome.robots[0].finished_exploring);
  CHECK(outcome.final_leaders == std::vector<std::optional<int>>{0});
  // Alone, and not finished: the time limit.
  Episode alone(RoomConfig({{1.5, 1.5, 0.0}}), map);
  CHECK(RunUntilEnd(alone, 400) == "time_limit");
}

TEST_CASE("episode: a cluster that met agrees once every member reports the same leader, one of them") {
  const GroundTruthMap map = testing::ClosedRoom();
  // 0 and 1 meet; 2 is out of range and reports leader 0 too, which counts for nothing.
  Episode episode(RoomConfig({{1.5, 1.5, 0.0}, {3.5, 1.5, 0.0}, {5.0, 5.0, 3.14}}), map);
  for (int robot = 0; robot < 3; ++robot) episode.OnStatus(robot, StatusOf(robot, 0.0, robot));
  REQUIRE(episode.BeginStep());  // The meeting, at 0 s.
  for (int step = 0; step < 10; ++step) {
    episode.EndStep({{}, {}, {}});
    const double time_s = episode.world().time_s();
    // Robot 1 takes 0 as its leader from 0.5 s on; 0 keeps itself.
    episode.OnStatus(0, StatusOf(0, time_s, 0));
    episode.OnStatus(1, StatusOf(1, time_s, time_s >= 0.5 - 1e-9 ? 0 : 1));
    episode.BeginStep();
  }
  REQUIRE(episode.LeaderAgreement_s().size() == 1u);
  CHECK(episode.LeaderAgreement_s()[0].get<double>() == doctest::Approx(0.5));
  // Robot 1's change of leader is an event; repeated statuses are not.
  REQUIRE(episode.LeaderEvents().size() == 1u);
  CHECK(episode.LeaderEvents()[0].at("robot") == 1);
  CHECK(episode.LeaderEvents()[0].at("leader") == 0);
}

}  // namespace
}  // namespace rendezvous
