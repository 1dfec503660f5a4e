// Tests for the simulated world (simulator/world/live_world.h): odometry in
// each robot's own map frame, motion under commands, the radio (links,
// clusters, meetings, epochs), the sensor and link schedules, the lidar; and
// what the referee (simulator/experiment/episode.h) adds on top: starts as a
// batch run places them, coverage and the recorded finish.
#include "simulator/world/live_world.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "simulator/experiment/batch_run.h"
#include "simulator/experiment/episode.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/run_config.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

GroundTruthMap Building() { return testing::FourRoomBuilding(); }

// `robots` robots in ClosedRoom() at explicit starts, without actuation noise.
RunConfig RoomConfig(const nlohmann::json& starts, const nlohmann::json& extra = nlohmann::json::object()) {
  nlohmann::json json = {{"robots", starts.size()},
                         {"method", "fbe"},
                         {"starts", {{"poses", starts}}},
                         {"robot", {{"speed_noise_fraction", 0.0}, {"turn_noise_fraction", 0.0}}}};
  json.update(extra, /*merge_objects=*/true);
  return ParseRunConfig(json, "test");
}

LiveWorld WorldOf(const RunConfig& config, const GroundTruthMap& map) {
  return LiveWorld(WorldOptionsOf(config), map, StartPosesOf(config, map));
}

void CheckPose(const Pose2& actual, const Pose2& expected, double tolerance = 1e-9) {
  CHECK(actual.x == doctest::Approx(expected.x).epsilon(tolerance));
  CHECK(actual.y == doctest::Approx(expected.y).epsilon(tolerance));
  CHECK(std::abs(NormalizeAngle(actual.theta - expected.theta)) <= tolerance);
}

TEST_CASE("episode: random starts are those of a batch run with the same seed") {
  const GroundTruthMap map = Building();
  for (const std::uint64_t seed : {1u, 7u}) {
    CAPTURE(seed);
    RunConfig config = ParseRunConfig({{"robots", 3}, {"seed", seed}, {"time_limit_s", 0.5}}, "test");
    const Episode episode(config, map);
    const RunOutcome live = episode.Outcome(EndReason::kTimeLimit);
    const RunOutcome batch = RunBatch(config, map);
    REQUIRE(live.robots.size() == 3u);
    REQUIRE(batch.robots.size() == 3u);
    for (int robot = 0; robot < 3; ++robot) {
      CAPTURE(robot);
      CHECK(live.robots[robot].id == robot);
      CHECK(live.robots[robot].start.x == batch.robots[robot].start.x);
      CHECK(live.robots[robot].start.y == batch.robots[robot].start.y);
      CHECK(live.robots[robot].start.theta == batch.robots[robot].start.theta);
    }
    // The oracle meeting is computed from the same starts.
    REQUIRE(live.oracle_time_s);
    REQUIRE(batch.oracle_time_s);
    CHECK(*live.oracle_time_s == doctest::Approx(*batch.oracle_time_s));
  }
  // Another seed places them elsewhere.
  const LiveWorld one = WorldOf(ParseRunConfig({{"robots", 3}, {"seed", 1}}, "test"), map);
  const LiveWorld seven = WorldOf(ParseRunConfig({{"robots", 3}, {"seed", 7}}, "test"), map);
  CHECK(one.start(0).position() != seven.start(0).position());
}

TEST_CASE("episode: on the shipped ring map a seed gives the batch run's starts") {
  RunConfig config = ParseRunConfig({{"map", "ring"}, {"robots", 2}, {"seed", 3}, {"time_limit_s", 0.2}}, "test");
  const GroundTruthMap map = LoadRosMap(ResolveMapPath(config));
  const Episode episode(config, map);
  const RunOutcome live = episode.Outcome(EndReason::kTimeLimit);
  const RunOutcome batch = RunBatch(config, map);
  REQUIRE(live.robots.size() == 2u);
  REQUIRE(batch.robots.size() == 2u);
  for (int robot = 0; robot < 2; ++robot) {
    CHECK(live.robots[robot].start.x == batch.robots[robot].start.x);
    CHECK(live.robots[robot].start.y == batch.robots[robot].start.y);
    CHECK(live.robots[robot].start.theta == batch.robots[robot].start.theta);
  }
}

TEST_CASE("live world: odometry starts at the identity and follows the robot in its own frame") {
  const GroundTruthMap map = testing::ClosedRoom();
  const RunConfig config = RoomConfig({{2.0, 2.0, M_PI / 2}, {4.5, 4.5, 0.3}});
  LiveWorld world = WorldOf(config, map);
  CHECK(world.robot_count() == 2);
  CHECK(world.step() == 0);
  CHECK(world.time_s() == 0.0);
  for (int robot = 0; robot < 2; ++robot) {
    const StampedPose odometry = world.Odometry(robot);
    CHECK(odometry.robot_id == robot);
    CHECK(odometry.time_s == 0.0);
    CheckPose(odometry.pose, Pose2{});
  }

  // Robot 0 drives forward for 1 s (10 steps of 0.1 s at 0.3 m/s); robot 1
  // is commanded too but not moving.
  const std::vector<VelocityCommand> commands = {{0.3, 0.0}, {0.3, 0.5}};
  for (int step = 0; step < 10; ++step) world.Step(commands, {true, false});
  CHECK(world.step() == 10);
  CHECK(world.time_s() == doctest::Approx(1.0));
  const StampedPose odometry = world.Odometry(0);
  CHECK(odometry.time_s == doctest::Approx(1.0));
  // Forward in its own frame (x), whatever its heading in the world.
  CheckPose(odometry.pose, Pose2{0.3, 0.0, 0.0}, 1e-6);
  CheckPose(world.Odometry(1).pose, Pose2{});

  CHECK(world.Track(0).distance_m == doctest::Approx(0.3).epsilon(1e-6));
  CHECK(world.Track(1).distance_m == 0.0);
  // World poses: robot 0 went up (+y) from its start.
  const RobotTrack track = world.Track(0);
  REQUIRE_FALSE(track.trajectory.empty());
  CHECK(track.trajectory.front().time_s == 0.0);
  CHECK(track.trajectory.back().time_s == doctest::Approx(1.0));
  CheckPose(track.trajectory.back().pose, Pose2{2.0, 2.3, M_PI / 2}, 1e-6);
  CheckPose(world.true_pose(0), Pose2{2.0, 2.3, M_PI / 2}, 1e-6);
  CheckPose(world.Track(1).trajectory.back().pose, Pose2{4.5, 4.5, 0.3});

  // Turning in place changes the heading, not the distance.
  for (int step = 0; step < 10; ++step) world.Step({{0.0, 1.0}, {0.0, 0.0}}, {true, true});
  CHECK(world.Odometry(0).pose.theta == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(world.Odometry(0).pose.x == doctest::Approx(0.3).epsilon(1e-6));
  CHECK(world.Track(0).distance_m == doctest::Approx(0.3).epsilon(1e-6));

  // Driving on accumulates distance.
  for (int step = 0; step < 5; ++step) world.Step({{0.2, 0.0}, {0.2, 0.0}}, {true, true});
  CHECK(world.Track(0).distance_m == doctest::Approx(0.4).epsilon(1e-6));
  CHECK(world.Track(1).distance_m == doctest::Approx(0.1).epsilon(1e-6));
  CHECK(world.Odometry(0).pose.x == doctest::Approx(0.3 + 0.1 * std::cos(1.0)).epsilon(1e-6));
  CHECK(world.Odometry(0).pose.y == doctest::Approx(0.1 * std::sin(1.0)).epsilon(1e-6));
}

TEST_CASE("live world: robots in range and in sight link, meet once, and stay met") {
  const GroundTruthMap map = testing::ClosedRoom();
  // 0 and 1 are 2 m apart in sight; 2 is 3.8 m from 1 and 5 m from 0.
  const RunConfig config = RoomConfig({{1.5, 1.5, 0.0}, {3.5, 1.5, 2.0}, {5.0, 5.0, -1.0}});
  LiveWorld world = WorldOf(config, map);
  const std::vector<bool> all(3, true);
  for (int step = 0; step < 5; ++step) world.Step({{}, {}, {}}, {false, false, false});

  const LinkState first = world.UpdateLinks(all);
  CHECK(first.epoch == 1u);
  CHECK(first.time_s == doctest::Approx(0.5));
  CHECK(first.links == std::vector<std::pair<int, int>>{{0, 1}});
  CHECK(first.cluster_of == std::vector<int>{0, 0, 2});
  REQUIRE(first.meetings.size() == 1u);
  const Meeting meeting = first.meetings[0];
  CHECK(meeting.epoch == 1u);
  CHECK(meeting.a == 0);
  CHECK(meeting.b == 1);
  // 1 seen from 0: 2 m ahead, heading 2 rad, within the measurement noise.
  CHECK(std::abs(meeting.b_in_a_body.x - 2.0) < 0.3);
  CHECK(std::abs(meeting.b_in_a_body.y) < 0.3);
  CHECK(std::abs(NormalizeAngle(meeting.b_in_a_body.theta - 2.0)) < 0.1);
  CheckPose(meeting.a_odom, Pose2{});
  CheckPose(meeting.b_odom, Pose2{});
  CHECK(world.AllPresentMet(all) == false);
  CHECK(world.AllPresentMet({true, true, false}));
  CHECK_FALSE(world.AllPresentMet({true, false, false}));  // One robot alone has met no one.
  REQUIRE(world.clusters().cluster_times_s().size() == 3u);
  REQUIRE(world.clusters().cluster_times_s()[1]);
  CHECK(*world.clusters().cluster_times_s()[1] == doctest::Approx(0.5));
  CHECK_FALSE(world.clusters().cluster_times_s()[2]);

  // Still linked: no new meeting, the old one is still listed.
  world.Step({{}, {}, {}}, {false, false, false});
  const LinkState second = world.UpdateLinks(all);
  CHECK(second.epoch == 2u);
  CHECK(second.links == first.links);
  REQUIRE(second.meetings.size() == 1u);
  CHECK(second.meetings[0].epoch == 1u);
  CHECK(second.meetings[0].b_in_a_body.x == meeting.b_in_a_body.x);

  // Robot 1 crashed: no links, and 0 and 1 are no longer one cluster.
  const LinkState third = world.UpdateLinks({true, false, true});
  CHECK(third.epoch == 3u);
  CHECK(third.links.empty());
  CHECK(third.cluster_of == std::vector<int>{0, 1, 2});
  CHECK(third.meetings.empty());
  CHECK_FALSE(world.AllPresentMet({true, false, true}));

  // Back: a new meeting, listed with the first.
  const LinkState fourth = world.UpdateLinks(all);
  CHECK(fourth.epoch == 4u);
  CHECK(fourth.cluster_of == std::vector<int>{0, 0, 2});
  REQUIRE(fourth.meetings.size() == 2u);
  CHECK(fourth.meetings[0].epoch == 1u);
  CHECK(fourth.meetings[1].epoch == 4u);
  CHECK(fourth.meetings[1].a == 0);
  CHECK(fourth.meetings[1].b == 1);
  // t_2 keeps the first time.
  CHECK(*world.clusters().cluster_times_s()[1] == doctest::Approx(0.5));

  const std::vector<ClusterEvent>& events = world.clusters().events();
  REQUIRE_FALSE(events.empty());
  CHECK(events.front().kind == ClusterEventKind::kMerge);
  CHECK(events.front().time_s == doctest::Approx(0.5));
}

// A room split by a wall half across it (x in [2.0, 2.5], y in [0.5, 2.0]).
GroundTruthMap SplitRoom() {
  return testing::WorldFromText({"##########",
                                 "#........#",
                                 "#........#",
                                 "#...#....#",
                                 "#...#....#",
                                 "#...#....#",
                                 "##########"},
                                0.5);
}

TEST_CASE("live world: a wall between robots in range keeps them apart unless sight is not needed") {
  const GroundTruthMap map = SplitRoom();
  // 2.1 m apart, the wall between them.
  const nlohmann::json starts = {{1.2, 1.0, 0.0}, {3.3, 1.0, 0.0}};
  LiveWorld world = WorldOf(RoomConfig(starts), map);
  const LinkState state = world.UpdateLinks({true, true});
  CHECK(state.links.empty());
  CHECK(state.cluster_of == std::vector<int>{0, 1});
  CHECK(state.meetings.empty());
  CHECK_FALSE(world.AllPresentMet({true, true}));
  CHECK_FALSE(world.clusters().cluster_times_s()[1]);

  LiveWorld radio_through_walls = WorldOf(RoomConfig(starts, {{"team", {{"line_of_sight", false}}}}), map);
  const LinkState linked = radio_through_walls.UpdateLinks({true, true});
  CHECK(linked.links == std::vector<std::pair<int, int>>{{0, 1}});
  CHECK(linked.meetings.size() == 1u);
  CHECK(radio_through_walls.AllPresentMet({true, true}));
}

TEST_CASE("live world: scans and link updates follow their rates") {
  const GroundTruthMap map = testing::ClosedRoom();
  const RunConfig config =
      RoomConfig({{1.5, 1.5, 0.0}, {4.5, 4.5, 0.0}},
                 {{"simulation", {{"scan_rate_hz", 5.0}}}, {"team", {{"link_period_s", 0.3}}}});
  LiveWorld world = WorldOf(config, map);
  std::vector<long> scans, links;
  for (int step = 0; step <= 12; ++step) {
    if (world.scan_due()) scans.push_back(world.step());
    if (world.links_due()) links.push_back(world.step());
    world.Step({{}, {}}, {false, false});
  }
  CHECK(scans == std::vector<long>{0, 2, 4, 6, 8, 10, 12});
  CHECK(links == std::vector<long>{0, 3, 6, 9, 12});

  // The defaults: 2 Hz scans and links every 0.5 s, at 0.1 s steps.
  LiveWorld defaults = WorldOf(RoomConfig({{1.5, 1.5, 0.0}, {4.5, 4.5, 0.0}}), map);
  std::vector<long> due;
  for (int step = 0; step <= 10; ++step) {
    if (defaults.scan_due() && defaults.links_due()) due.push_back(defaults.step());
    defaults.Step({{}, {}}, {false, false});
  }
  CHECK(due == std::vector<long>{0, 5, 10});
}

TEST_CASE("episode: a scan carries the odometry pose and adds to coverage") {
  const GroundTruthMap map = testing::ClosedRoom();
  const RunConfig config = RoomConfig({{1.5, 1.5, 0.5}, {4.5, 4.5, 0.0}});
  Episode episode(config, map);
  LiveWorld& world = episode.world();
  CHECK(episode.Outcome(EndReason::kTimeLimit).coverage == 0.0);

  for (int step = 0; step < 4; ++step) world.Step({{0.3, 0.0}, {}}, {true, false});
  const StampedScan scan = episode.Scans({0}).front();
  CHECK(scan.robot_id == 0);
  CHECK(scan.time_s == doctest::Approx(0.4));
  CHECK(scan.following == -1);
  CheckPose(scan.pose, world.Odometry(0).pose);
  CHECK(scan.pose.x == doctest::Approx(0.12).epsilon(1e-6));
  CHECK(static_cast<int>(scan.scan.ranges.size()) == config.lidar.beam_count);
  CHECK(scan.scan.range_max == config.lidar.range_m);
  int returns = 0;
  for (int beam = 0; beam < static_cast<int>(scan.scan.ranges.size()); ++beam) {
    returns += scan.scan.IsReturn(beam);
    // A closed 5 x 5 m room: every wall is within its diagonal.
    CHECK(scan.scan.ranges[beam] < 7.2f);
  }
  CHECK(returns == config.lidar.beam_count);

  const RunOutcome after_one = episode.Outcome(EndReason::kTimeLimit);
  CHECK(after_one.coverage > 0.5);
  CHECK(after_one.coverage <= 1.0);
  CHECK(after_one.known_free_area_m2 > 10.0);
  CHECK(after_one.free_area_m2 == doctest::Approx(25.0).epsilon(0.05));
  CHECK(after_one.explorable_coverage > 0.5);

  episode.Scans({1});
  const RunOutcome after_two = episode.Outcome(EndReason::kTimeLimit);
  CHECK(after_two.coverage >= after_one.coverage);
  CHECK(after_two.known_free_area_m2 >= after_one.known_free_area_m2);
  // The coverage series ends at the current time.
  REQUIRE_FALSE(after_two.coverage_series.empty());
  CHECK(after_two.coverage_series.back().first == doctest::Approx(0.4));
  CHECK(after_two.coverage_series.back().second == after_two.coverage);
}

TEST_CASE("episode: finishing (the first report of it) and the end of the run are recorded") {
  const GroundTruthMap map = testing::ClosedRoom();
  Episode episode(RoomConfig({{1.5, 1.5, 0.0}, {3.5, 1.5, 0.0}}), map);
  AgentStatus finished;
  finished.robot_id = 1;
  finished.state = AgentState::kFinished;
  for (int step = 0; step < 6; ++step) {
    if (step == 3) episode.OnStatus(1, finished);
    episode.BeginStep();
    if (step == 5) episode.OnStatus(1, finished);  // Reported again: only the first time counts.
    episode.EndStep({{}, {}});
  }
  const RunOutcome outcome = episode.Outcome(EndReason::kRendezvous);
  CHECK(outcome.end_reason == EndReason::kRendezvous);
  REQUIRE(outcome.rendezvous_time_s);
  CHECK(*outcome.rendezvous_time_s == doctest::Approx(0.6));
  CHECK(outcome.sim_time_s == doctest::Approx(0.6));
  CHECK_FALSE(outcome.robots[0].finished_exploring);
  CHECK(outcome.robots[1].finished_exploring);
  CHECK(outcome.robots[1].finish_time_s == doctest::Approx(0.3));
  CHECK_FALSE(episode.Outcome(EndReason::kTimeLimit).rendezvous_time_s);
}

TEST_CASE("world: no file of the simulated world includes the experiment harness") {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(RENDEZVOUS_SOURCE_DIR "/simulator/world")) {
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    CAPTURE(entry.path().string());
    CHECK(text.str().find("#include \"simulator/experiment/") == std::string::npos);
    ++files;
  }
  CHECK(files >= 10);
}

}  // namespace
}  // namespace rendezvous
