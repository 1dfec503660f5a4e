#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "simulator/experiment/batch_run.h"
#include "simulator/experiment/episode.h"
#include "simulator/world/cluster_tracker.h"
#include "simulator/world/lidar.h"
#include "simulator/world/live_world.h"
#include "simulator/world/robot_motion.h"
#include "simulator/experiment/team.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

RunConfig ThreeRobots(const std::string& method) {
  RunConfig config = ParseRunConfig({{"robots", 3}, {"method", method}, {"time_limit_s", 2000}}, "test");
  // Three corners of the loop, out of each other's sight.
  config.starts.poses = {{1.5, 1.5, 0.0}, {18.5, 13.5, 3.1}, {18.5, 1.5, 1.6}};
  config.exploration.trace.decay_time_s = 120.0;
  return config;
}

TEST_CASE("team: three FBR robots in a loop corridor meet and end in one cluster") {
  const RunOutcome outcome = RunBatch(ThreeRobots("fbr"), testing::LoopCorridor());
  REQUIRE(outcome.end_reason == EndReason::kRendezvous);
  REQUIRE(outcome.rendezvous_time_s);
  REQUIRE(outcome.cluster_times_s.size() == 3u);
  CHECK(*outcome.cluster_times_s[0] == 0.0);
  REQUIRE(outcome.cluster_times_s[1]);
  REQUIRE(outcome.cluster_times_s[2]);
  CHECK(*outcome.cluster_times_s[1] > 0.0);
  CHECK(*outcome.cluster_times_s[1] <= *outcome.cluster_times_s[2]);
  CHECK(*outcome.cluster_times_s[2] == doctest::Approx(*outcome.rendezvous_time_s));
  REQUIRE_FALSE(outcome.cluster_events.empty());
  CHECK(outcome.cluster_events.back().kind == ClusterEventKind::kMerge);
  CHECK(outcome.cluster_events.back().clusters == std::vector<std::vector<int>>{{0, 1, 2}});
  // The first pair merged each other's snapshots before the third robot
  // came (the run ends at the last meeting, before its merges).
  int merges = 0;
  for (const RobotOutcome& robot : outcome.robots) {
    merges += robot.merges;
    CHECK(robot.frame_corrections);  // Batch mode reports it (the deployment does not).
  }
  CHECK(merges >= 2);
}

TEST_CASE("team: with 30% of election messages lost the team still meets") {
  RunConfig config = ThreeRobots("fbr");
  config.team.bus.loss_probability = 0.3;
  const RunOutcome outcome = RunBatch(config, testing::LoopCorridor());
  REQUIRE(outcome.end_reason == EndReason::kRendezvous);
  REQUIRE(outcome.cluster_times_s.size() == 3u);
  REQUIRE(outcome.cluster_times_s[1]);
  REQUIRE(outcome.cluster_times_s[2]);
  CHECK(*outcome.cluster_times_s[1] <= *outcome.cluster_times_s[2]);
}

TEST_CASE("team: the same seed gives the same team run") {
  const RunConfig config = ThreeRobots("fbe");
  const auto without_wall_time = [](nlohmann::json result) {
    result.erase("wall_time_s");
    result.erase("real_time_factor");
    return result;
  };
  const GroundTruthMap world = testing::LoopCorridor();
  CHECK(without_wall_time(ResultJson(config, "loop", RunBatch(config, world))) ==
        without_wall_time(ResultJson(config, "loop", RunBatch(config, world))));
}

// Two robots side by side in the loop's bottom corridor, each having scanned
// only its own surroundings, fed to the in-process team by hand: the test
// plays the simulator (link states, odometry) and moves the robots itself.
struct MetPair {
  // `merge_compute_s`: team.merge_compute_s (0: merges are instant).
  explicit MetPair(double merge_compute_s = 0.0)
      : config(ParseRunConfig({{"robots", 2}, {"method", "fbe"}, {"team", {{"merge_compute_s", merge_compute_s}}}},
                              "test")) {
    LidarOptions lidar;
    lidar.range_m = 1.5;  // Each sees only a little around itself.
    for (int robot = 0; robot < 2; ++robot) Scan(robot, lidar);
  }
  GroundTruthMap world = testing::LoopCorridor();
  RunConfig config;
  // Map frames (the starts) rotated and shifted against the world and each other.
  std::vector<Pose2> starts{{4.0, 1.5, 0.3}, {6.0, 1.5, -1.2}};
  std::vector<Pose2> poses{{4.0, 1.5, 0.0}, {6.0, 1.5, 0.0}};  // World.
  Team team{config};
  double time_s = 0.0;
  std::uint32_t epoch = 0;
  Pose2 Odometry(int robot) const { return starts[robot].inverse() * poses[robot]; }
  void Scan(int robot, const LidarOptions& lidar = LidarOptions{}) {
    std::mt19937_64 rng(3 + robot);
    team.OnScans({{robot, time_s, Odometry(robot), SimulateScan(world, poses[robot], lidar, rng)}});
  }
  // The simulator's link state: linked (one cluster, with the exact meeting
  // measured now) or apart.
  void Link(bool linked) {
    LinkState state;
    state.epoch = ++epoch;
    state.time_s = time_s;
    state.cluster_of = linked ? std::vector<int>{0, 0} : std::vector<int>{0, 1};
    if (linked) {
      state.links = {{0, 1}};
      state.meetings = {{epoch, 0, 1, poses[0].inverse() * poses[1], Odometry(0), Odometry(1)}};
    }
    team.OnLinkState(state);
  }
  std::vector<VelocityCommand> Run(double duration_s) {
    std::vector<VelocityCommand> commands;
    for (const double end = time_s + duration_s; time_s < end - 1e-9; time_s += 0.1) {
      commands = team.Step(time_s, {{0, time_s, Odometry(0)}, {1, time_s, Odometry(1)}});
    }
    return commands;
  }
  bool KnownTo(int robot, const Point2& world_point) const {
    const OccupancyMap& map = team.agent(robot).explorer().map();
    return map.IsKnown(map.CellOf(starts[robot].inverse() * world_point));
  }
};

TEST_CASE("team: robots that link merge maps over the bus, elect the lowest id, and the other follows") {
  MetPair pair;
  // Cells near x = 7.3 only the second robot saw (the first saw up to 5.5).
  const Point2 seen_by_second_only(7.3, 1.5);
  REQUIRE_FALSE(pair.KnownTo(0, seen_by_second_only));
  pair.Link(true);
  CHECK_FALSE(pair.KnownTo(0, seen_by_second_only));  // The snapshot is still on its way...
  pair.Run(5.0);
  CHECK(pair.KnownTo(0, seen_by_second_only));  // ...merged through the measured transform.
  CHECK(pair.team.agent(0).merges() == 1);
  CHECK(pair.team.agent(1).merges() == 1);
  CHECK(pair.team.agent(0).leader() == std::optional<int>(0));
  CHECK(pair.team.agent(1).leader() == std::optional<int>(0));
  CHECK(pair.team.agent(1).FollowedLeader() == std::optional<int>(0));
  // Move the leader away: the follower drives after it, once the leader's
  // pose has reached it over the bus.
  pair.poses[0] = {3.0, 1.5, 0.0};
  const std::vector<VelocityCommand> commands = pair.Run(0.3);
  CHECK(commands[1].linear_mps + std::abs(commands[1].angular_rps) > 0.0);
  CHECK(pair.team.agent(1).state() == AgentState::kFollowing);
}

TEST_CASE("team: a merge that takes time: the robot coasts on its path meanwhile, and what it hears waits") {
  MetPair pair(2.0);
  const Point2 seen_by_second_only(7.3, 1.5);
  pair.Run(3.0);  // Each explores alone: robot 0 drives toward a goal.
  REQUIRE(pair.team.agent(0).explorer().state() == ExplorerState::kDriving);
  pair.Link(true);
  pair.Run(0.2);  // The snapshots are here: the merges have begun.
  REQUIRE(pair.team.node(0).busy());
  CHECK(pair.team.agent(0).merges() == 0);
  CHECK_FALSE(pair.KnownTo(0, seen_by_second_only));
  // The explorer is left alone: each step is the path follower's, from a copy.
  PathFollower coast = pair.team.agent(0).explorer().follower();
  const std::vector<VelocityCommand> commands = pair.Run(0.1);
  const VelocityCommand expected = coast.Command(pair.Odometry(0));
  CHECK(commands[0].linear_mps == doctest::Approx(expected.linear_mps));
  CHECK(commands[0].angular_rps == doctest::Approx(expected.angular_rps));
  CHECK(std::abs(commands[0].linear_mps) + std::abs(commands[0].angular_rps) > 0.0);
  // Its own scan from elsewhere waits for the merge, as in a deployment agent.
  pair.poses[0] = {2.0, 1.5, 3.14};
  const Point2 west(0.7, 1.5);
  REQUIRE_FALSE(pair.KnownTo(0, west));
  pair.Scan(0);
  CHECK_FALSE(pair.KnownTo(0, west));
  pair.Run(1.5);
  CHECK(pair.team.node(0).busy());
  pair.Run(0.3);  // 2 s after it began: in, then what waited.
  CHECK_FALSE(pair.team.node(0).busy());
  CHECK(pair.team.agent(0).merges() == 1);
  CHECK(pair.KnownTo(0, seen_by_second_only));
  CHECK(pair.KnownTo(0, west));
  CHECK(pair.team.node(0).coasting_steps() >= 18);
  CHECK(pair.team.node(0).coasting_steps() <= 21);
  CHECK(pair.team.node(0).coasting_s() == doctest::Approx(0.1 * pair.team.node(0).coasting_steps()).epsilon(0.1));
}

TEST_CASE("team: a follower left behind (stuck) becomes its own cluster, leads itself and explores") {
  MetPair pair;
  pair.Link(true);
  pair.Run(5.0);
  REQUIRE(pair.team.agent(1).FollowedLeader() == std::optional<int>(0));
  // The leader drives on round the block while the follower is stuck: the
  // link state says they are apart.
  pair.poses[0] = {18.5, 7.0, 0.0};
  pair.Link(false);
  CHECK_FALSE(pair.team.agent(1).FollowedLeader());  // At once: its leader is not in its cluster.
  // Once the leader times out, the follower elects itself.
  pair.Run(5.0);
  CHECK(pair.team.agent(1).leader() == std::optional<int>(1));
  CHECK(pair.team.agent(0).leader() == std::optional<int>(0));
  // It seeks its leader for regroup_timeout_s (30 s), then explores on its
  // own map again: its explorer selects goals itself.
  CHECK(pair.team.agent(1).state() == AgentState::kFollowing);
  pair.Run(26.0);
  CHECK(pair.team.agent(1).state() == AgentState::kExploring);
  CHECK(pair.team.agent(1).explorer().stats().goals_selected > 0);
}

TEST_CASE("team: a follower's scans reach its leader's map over the bus") {
  MetPair pair;
  pair.Link(true);
  pair.Run(5.0);
  REQUIRE(pair.team.agent(1).FollowedLeader() == std::optional<int>(0));
  REQUIRE_FALSE(pair.team.agent(0).FollowedLeader());
  // Down the corridor, beyond what either robot has seen (each scanned 1.5 m).
  const Point2 far_world(10.0, 1.5);
  REQUIRE_FALSE(pair.KnownTo(0, far_world));
  pair.Scan(1);
  CHECK(pair.KnownTo(1, far_world));  // Its own map first...
  CHECK_FALSE(pair.KnownTo(0, far_world));
  pair.Run(0.2);
  CHECK(pair.KnownTo(0, far_world));  // ...then its leader's.
  // The leader's own scans are not shared: it explores with its own map.
  pair.poses[0] = {2.0, 1.5, 3.14};
  pair.Scan(0);
  pair.Run(0.2);
  CHECK_FALSE(pair.KnownTo(1, {0.5, 3.5}));
}

TEST_CASE("team: each agent's loop runs at its own period and phase") {
  const RunConfig config =
      ParseRunConfig({{"robots", 3}, {"team", {{"agent_period_s", 0.3}, {"agent_period_spread", 0.5}}}}, "test");
  Team team(config);
  std::vector<std::optional<double>> first_step_s(3);
  const std::vector<StampedPose> odometry{{0, 0.0, {}}, {1, 0.0, {}}, {2, 0.0, {}}};
  for (long step = 0; step < 300; ++step) {
    const double time_s = step * 0.1;
    team.Step(time_s, odometry);
    for (int robot = 0; robot < 3; ++robot) {
      if (!first_step_s[robot] && team.steps(robot) > 0) first_step_s[robot] = time_s;
    }
  }
  for (int robot = 0; robot < 3; ++robot) {
    const double period_s = team.period_s(robot);
    CHECK(period_s >= 0.15 - 1e-9);
    CHECK(period_s <= 0.45 + 1e-9);
    // Its first step is the first simulation step at or after its phase...
    REQUIRE(first_step_s[robot]);
    CHECK(*first_step_s[robot] >= team.phase_s(robot) - 1e-9);
    CHECK(*first_step_s[robot] < team.phase_s(robot) + 0.1);
    // ...and it steps about once per period over the 30 s.
    CHECK(std::abs(team.steps(robot) - (30.0 - *first_step_s[robot]) / period_s) <= 1.5);
  }
  CHECK(team.period_s(0) != team.period_s(1));
  CHECK(team.period_s(1) != team.period_s(2));
  // By default every agent steps every 0.1 s step.
  const Team lockstep(ParseRunConfig({{"robots", 3}}, "test"));
  for (int robot = 0; robot < 3; ++robot) CHECK(lockstep.period_s(robot) == doctest::Approx(0.1));
}

TEST_CASE("team: agents with loops of different periods meet, deterministically") {
  RunConfig config = ThreeRobots("fbr");
  config.time_limit_s = 600.0;
  config.team.agent_period_s = 0.2;
  config.team.agent_period_spread = 0.5;
  const GroundTruthMap world = testing::LoopCorridor();
  const RunOutcome outcome = RunBatch(config, world);
  REQUIRE(outcome.cluster_times_s.size() == 3u);
  REQUIRE(outcome.cluster_times_s[1]);  // Two of them met.
  REQUIRE_FALSE(outcome.cluster_events.empty());
  CHECK(outcome.cluster_events.front().kind == ClusterEventKind::kMerge);
  // The same seed, the same asynchronous run.
  const RunOutcome again = RunBatch(config, world);
  CHECK(again.sim_time_s == outcome.sim_time_s);
  CHECK(again.cluster_events.size() == outcome.cluster_events.size());
  for (int robot = 0; robot < 3; ++robot) {
    CHECK(again.robots[robot].distance_m == outcome.robots[robot].distance_m);
    CHECK(again.robots[robot].stats.goals_selected == outcome.robots[robot].stats.goals_selected);
  }
}

TEST_CASE("team: with the authors' cluster model a follower stops and stops scanning 5 s after it joins") {
  const GroundTruthMap world = testing::LoopCorridor();
  RunConfig config = ParseRunConfig({{"robots", 2},
                                     {"method", "fbe"},
                                     {"time_limit_s", 60},
                                     {"starts", {{"poses", {{4.0, 1.5, 0.0}, {6.0, 1.5, 0.0}}}}},
                                     {"team", {{"cluster_model", "authors"}}}},
                                    "test");
  LiveWorld live(WorldOptionsOf(config), world, StartPosesOf(config, world));
  live.UpdateLinks({true, true});
  REQUIRE(live.clusters().clusters().size() == 1u);
  CHECK_FALSE(live.Vanished(1));
  CHECK(live.UpdateLinks({true, true}).out_of_world.empty());
  const std::vector<VelocityCommand> forward(2, VelocityCommand{0.3, 0.0});
  const auto position = [&](int robot) { return live.Odometry(robot).pose.position(); };
  while (live.time_s() < 4.9) live.Step(forward, {true, true});
  CHECK_FALSE(live.Vanished(1));
  const Point2 before = position(1);
  while (live.time_s() < 7.0) live.Step(forward, {true, true});
  CHECK(live.Vanished(1));
  CHECK_FALSE(live.Vanished(0));  // The leader stays.
  CHECK(live.UpdateLinks({true, true}).out_of_world == std::vector<int>{1});  // Its agent is told.
  CHECK((position(1) - before).norm() < 0.1 * 0.3 + 1e-9);  // At most the step before it vanished.
  CHECK(position(0).x() > 1.8);
}

TEST_CASE("team: a follower keeps up with its leader through a door") {
  // Two 4 x 4 m rooms joined by a 1 m door in a 0.25 m wall at x = 4.
  const GroundTruthMap rooms = testing::WorldFromText({"##################################",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#...............................#",
                                                       "#...............................#",
                                                       "#...............................#",
                                                       "#...............................#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "#................#...............#",
                                                       "##################################"},
                                                      0.25);
  RunConfig config = ParseRunConfig({{"robots", 2}, {"method", "fbe"}}, "test");
  config.starts.poses = {{2.0, 2.0, 0.0}, {1.0, 1.0, 0.5}};  // In range and sight: linked at once.
  LiveWorld world(WorldOptionsOf(config), rooms, StartPosesOf(config, rooms));
  Team team(config);
  // The leader is driven (scripted) through the door to the far room at
  // 0.3 m/s; its agent still leads the cluster, its own commands are ignored.
  const std::vector<Point2> route{{3.5, 2.1}, {5.0, 2.1}, {7.0, 2.0}, {7.0, 3.3}};
  const auto toward = [](const Pose2& pose, const Point2& target) {
    const Point2 delta = target - pose.position();
    const double error = NormalizeAngle(std::atan2(delta.y(), delta.x()) - pose.theta);
    return VelocityCommand{std::abs(error) < 0.3 ? 0.3 : 0.0, std::clamp(2.0 * error, -1.5, 1.5)};
  };
  const auto world_pose = [&world](int robot) { return world.start(robot) * world.Odometry(robot).pose; };
  size_t leg = 0;
  int linked_steps = 0, following_steps = 0, steps = 0;
  for (; world.time_s() < 60.0 - 1e-9; ++steps) {
    const double time_s = world.time_s();
    if (world.links_due()) team.OnLinkState(world.UpdateLinks({true, true}));
    if (world.scan_due()) {
      team.OnScans(world.Scans({0, 1}));
    }
    std::vector<VelocityCommand> commands = team.Step(time_s, {world.Odometry(0), world.Odometry(1)});
    if (leg < route.size() && (route[leg] - world_pose(0).position()).norm() < 0.05) ++leg;
    commands[0] = leg < route.size() ? toward(world_pose(0), route[leg]) : VelocityCommand{};
    linked_steps += world.clusters().clusters().size() == 1;
    const bool follower_moves = time_s > 3.0;  // After the election has settled.
    following_steps += follower_moves && team.agent(1).FollowedLeader() == std::optional<int>(0);
    world.Step(commands, {true, follower_moves});
  }
  REQUIRE(leg == route.size());
  const Pose2 leader = world_pose(0), follower = world_pose(1);
  CHECK(follower.x > 4.25);  // Through the door, in the far room...
  CHECK((follower.position() - leader.position()).norm() < 2.7);  // ...and in range.
  // Followers plan to the leader's position, not along its path: at the
  // door's corner line of sight can break for a few seconds and the cluster
  // re-forms on the other side.
  CHECK(linked_steps > 0.8 * steps);
  CHECK(following_steps > 0.75 * (steps - 30));
}

}  // namespace
}  // namespace rendezvous
