#include <doctest/doctest.h>

#include <random>

#include "simulator/batch_run.h"
#include "simulator/lidar.h"
#include "simulator/robot_motion.h"
#include "simulator/team.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

// A 2 m wide loop corridor around a solid block, 20 x 15 m.
GroundTruthMap Loop() {
  return testing::WorldFromText({
       "########################################",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#....##############################....#",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "#......................................#",
       "########################################"},
      0.5);
}

RunConfig ThreeRobots(const std::string& method) {
  RunConfig config = ParseRunConfig({{"robots", 3}, {"method", method}, {"time_limit_s", 2000}}, "test");
  // Three corners of the loop, out of each other's sight.
  config.starts.poses = {{1.5, 1.5, 0.0}, {18.5, 13.5, 3.1}, {18.5, 1.5, 1.6}};
  config.exploration.trace.decay_time_s = 120.0;
  return config;
}

TEST_CASE("team: three FBR robots in a loop corridor meet and end in one cluster") {
  const RunOutcome outcome = RunBatch(ThreeRobots("fbr"), Loop());
  REQUIRE(outcome.end_reason == "rendezvous");
  REQUIRE(outcome.rendezvous_time_s);
  REQUIRE(outcome.cluster_times_s.size() == 3u);
  CHECK(*outcome.cluster_times_s[0] == 0.0);
  REQUIRE(outcome.cluster_times_s[1]);
  REQUIRE(outcome.cluster_times_s[2]);
  CHECK(*outcome.cluster_times_s[1] > 0.0);
  CHECK(*outcome.cluster_times_s[1] <= *outcome.cluster_times_s[2]);
  CHECK(*outcome.cluster_times_s[2] == doctest::Approx(*outcome.rendezvous_time_s));
  REQUIRE_FALSE(outcome.cluster_events.empty());
  CHECK(outcome.cluster_events.back().kind == "merge");
  CHECK(outcome.cluster_events.back().clusters == std::vector<std::vector<int>>{{0, 1, 2}});
}

TEST_CASE("team: with 30% of election messages lost the team still meets") {
  RunConfig config = ThreeRobots("fbr");
  config.team.bus.loss_probability = 0.3;
  const RunOutcome outcome = RunBatch(config, Loop());
  REQUIRE(outcome.end_reason == "rendezvous");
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
  const GroundTruthMap world = Loop();
  CHECK(without_wall_time(ResultJson(config, "loop", RunBatch(config, world))) ==
        without_wall_time(ResultJson(config, "loop", RunBatch(config, world))));
}

// Two robots side by side in the loop's bottom corridor, each having scanned
// only its own surroundings.
struct MetPair {
  GroundTruthMap world = Loop();
  ExplorerOptions options;
  Explorer first{options, MakeExplorationStrategy("fbe", 0.25)};
  Explorer second{options, MakeExplorationStrategy("fbe", 0.25)};
  std::vector<TeamMember> members;
  Team team{2, TeamOptions{}, 7};

  MetPair() {
    // Map frames rotated and shifted against the world and each other.
    members.push_back({&first, {4.0, 1.5, 0.0}, {4.0, 1.5, 0.3}});
    members.push_back({&second, {6.0, 1.5, 0.0}, {6.0, 1.5, -1.2}});
    std::mt19937_64 rng(3);
    LidarOptions lidar;
    lidar.range_m = 1.5;  // Each sees only a little around itself.
    for (TeamMember& member : members) {
      member.explorer->IntegrateScan(member.local_pose(), SimulateScan(world, member.world_pose, lidar, rng));
    }
  }
};

TEST_CASE("team: robots that link merge maps, elect the lowest id, and the other follows") {
  MetPair pair;
  // Cells near x = 7.3 only the second robot saw (the first saw up to 5.5).
  const Point2 seen_by_second_only(7.3, 1.5);
  const auto known_to = [&](int robot, const Point2& world_point) {
    const TeamMember& member = pair.members[robot];
    const OccupancyMap& map = member.explorer->map();
    return map.IsKnown(map.CellOf(member.map_frame.inverse() * world_point));
  };
  REQUIRE_FALSE(known_to(0, seen_by_second_only));
  pair.team.UpdateLinks(0.0, pair.world, pair.members);
  CHECK(pair.team.clusters() == std::vector<std::vector<int>>{{0, 1}});
  CHECK(known_to(0, seen_by_second_only));  // Merged through the measured transform.
  for (double time_s = 0.0; time_s < 5.0; time_s += 0.1) pair.team.TickElections(time_s);
  CHECK(pair.team.leader_of(0) == 0);
  CHECK(pair.team.leader_of(1) == 0);
  // Move the leader away: the follower drives after it.
  pair.members[0].world_pose = {3.0, 1.5, 0.0};
  const VelocityCommand command = pair.team.Command(1, 5.0, pair.members);
  CHECK(command.linear_mps + std::abs(command.angular_rps) > 0.0);
}

TEST_CASE("team: a follower left behind (stuck) becomes its own cluster, leads itself and explores") {
  MetPair pair;
  pair.team.UpdateLinks(0.0, pair.world, pair.members);
  double time_s = 0.0;
  for (; time_s < 5.0; time_s += 0.1) pair.team.TickElections(time_s);
  REQUIRE(pair.team.FollowedLeader(1) == std::optional<int>(0));
  // The follower does not move (stuck) while the leader drives on round the
  // block, out of sight: the link breaks at the next link update.
  pair.members[0].world_pose = {18.5, 7.0, 0.0};
  pair.team.UpdateLinks(time_s, pair.world, pair.members);
  CHECK(pair.team.clusters() == std::vector<std::vector<int>>{{0}, {1}});
  CHECK_FALSE(pair.team.FollowedLeader(1));  // At once: its leader is not in its cluster.
  // Once the leader times out, the follower elects itself.
  for (const double end = time_s + 5.0; time_s < end; time_s += 0.1) pair.team.TickElections(time_s);
  CHECK(pair.team.leader_of(1) == 1);
  CHECK(pair.team.leader_of(0) == 0);
  // It explores on its own map again: its explorer selects goals itself.
  const int goals_before = pair.second.stats().goals_selected;
  for (int step = 0; step < 30; ++step, time_s += 0.1) pair.team.Command(1, time_s, pair.members);
  CHECK(pair.second.stats().goals_selected > goals_before);
}

TEST_CASE("team: robots out of range or sight stay apart, and a split is recorded") {
  MetPair pair;
  pair.team.UpdateLinks(0.0, pair.world, pair.members);
  REQUIRE(pair.team.clusters().size() == 1u);
  pair.members[1].world_pose = {18.5, 7.0, 0.0};  // Around the block: no line of sight.
  pair.team.UpdateLinks(0.5, pair.world, pair.members);
  CHECK(pair.team.clusters() == std::vector<std::vector<int>>{{0}, {1}});
  REQUIRE(pair.team.events().size() == 2u);
  CHECK(pair.team.events()[0].kind == "merge");
  CHECK(pair.team.events()[1].kind == "split");
  CHECK(pair.team.largest_cluster_size() == 1);
  CHECK(*pair.team.cluster_times_s()[1] == 0.0);
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {

TEST_CASE("team: a follower keeps up with its leader through a door") {
  // Two 4 x 4 m rooms joined by a 1 m door in a 0.25 m wall at x = 4.
  const GroundTruthMap world = testing::WorldFromText({"##################################",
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
  ExplorerOptions options;
  Explorer leader(options, MakeExplorationStrategy("fbe", 0.25));
  Explorer follower(options, MakeExplorationStrategy("fbe", 0.25));
  std::vector<TeamMember> members{{&leader, {2.0, 2.0, 0.0}, {2.0, 2.0, 0.0}},
                                  {&follower, {1.0, 1.0, 0.0}, {1.0, 1.0, 0.5}}};
  Team team(2, TeamOptions{}, 11);
  const RobotMotion motion(world, RobotOptions{});
  std::mt19937_64 rng(5);
  LidarOptions lidar;
  // The leader walks (scripted) through the door to the far room at 0.3 m/s.
  const std::vector<Point2> route{{2.0, 2.0}, {3.5, 2.1}, {5.0, 2.1}, {7.0, 2.0}, {7.0, 3.3}};
  size_t leg = 1;
  int linked_steps = 0, following_steps = 0, steps = 0;
  for (double time_s = 0.0; time_s < 60.0; time_s += 0.1, ++steps) {
    if (leg < route.size()) {
      const Point2 delta = route[leg] - members[0].world_pose.position();
      if (delta.norm() < 0.03) {
        ++leg;
      } else {
        const Point2 next = members[0].world_pose.position() + std::min(0.03, delta.norm()) * delta.normalized();
        members[0].world_pose = {next.x(), next.y(), std::atan2(delta.y(), delta.x())};
      }
    }
    if (steps % 5 == 0) {
      for (TeamMember& member : members) {
        member.explorer->IntegrateScan(member.local_pose(), SimulateScan(world, member.world_pose, lidar, rng));
      }
      team.UpdateLinks(time_s, world, members);
    }
    team.TickElections(time_s);
    linked_steps += team.clusters().size() == 1;
    if (time_s > 3.0) {  // After the election has settled.
      following_steps += team.leader_of(1) == 0;
      motion.Step(team.Command(1, time_s, members), 0.1, rng, &members[1].world_pose);
    }
  }
  CHECK(members[1].world_pose.x > 4.25);  // Through the door, in the far room...
  CHECK((members[1].world_pose.position() - members[0].world_pose.position()).norm() < 2.7);  // ...and in range.
  // Followers plan to the leader's position, not along its path: at the
  // door's corner line of sight breaks for a few seconds (86% linked here)
  // and the cluster re-forms on the other side.
  CHECK(linked_steps > 0.8 * steps);
  CHECK(following_steps > 0.75 * steps);
}

TEST_CASE("team: a follower's scans reach its leader's map") {
  MetPair pair;
  pair.team.UpdateLinks(0.0, pair.world, pair.members);
  for (double time_s = 0.0; time_s < 5.0; time_s += 0.1) pair.team.TickElections(time_s);
  REQUIRE(pair.team.FollowedLeader(1) == std::optional<int>(0));
  CHECK_FALSE(pair.team.FollowedLeader(0));
  // Down the corridor, beyond what either robot has seen (each scanned 1.5 m).
  const Point2 far_world(10.0, 1.5);
  const auto known_to_leader = [&] {
    return pair.first.map().IsKnown(pair.first.map().CellOf(pair.members[0].map_frame.inverse() * far_world));
  };
  REQUIRE_FALSE(known_to_leader());
  std::mt19937_64 rng(5);
  const LaserScan scan = SimulateScan(pair.world, pair.members[1].world_pose, LidarOptions{}, rng);
  const std::optional<std::pair<int, std::vector<CellClassChange>>> shared =
      pair.team.ShareScan(1, pair.members[1].local_pose(), scan, pair.members);
  REQUIRE(shared);
  CHECK(shared->first == 0);
  CHECK_FALSE(shared->second.empty());
  CHECK(known_to_leader());
  // The leader's own scans are not shared: it explores with its own map.
  CHECK_FALSE(pair.team.ShareScan(0, pair.members[0].local_pose(), scan, pair.members));
}

}  // namespace
}  // namespace rendezvous
