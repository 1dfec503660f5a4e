#include <doctest/doctest.h>

#include <cmath>
#include <optional>
#include <random>

#include "agent/exploration_strategy.h"
#include "agent/explorer.h"
#include "common/input_error.h"
#include "simulator/experiment/batch_run.h"
#include "simulator/world/lidar.h"
#include "simulator/world/map_io.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

TEST_CASE("exploration strategy: FBE utility is alpha * length - (1 - alpha) * distance") {
  const FrontierUtilityStrategy strategy(0.25, false);
  FrontierCandidate long_far, short_near;
  long_far.length_m = 8.0;
  long_far.distance_m = 4.0;
  short_near.length_m = 2.0;
  short_near.distance_m = 1.0;
  CHECK(strategy.Utility(long_far) == doctest::Approx(0.25 * 8.0 - 0.75 * 4.0));
  CHECK(strategy.Utility(short_near) == doctest::Approx(0.25 * 2.0 - 0.75 * 1.0));
  CHECK(strategy.Utility(short_near) > strategy.Utility(long_far));  // Distance dominates at alpha = 1/4.
  REQUIRE(MakeExplorationStrategy("fbe", 0.25) != nullptr);
  CHECK_FALSE(MakeExplorationStrategy("fbe", 0.25)->uses_virtual_frontiers());
  REQUIRE(MakeExplorationStrategy("fbr", 0.25) != nullptr);
  CHECK(MakeExplorationStrategy("fbr", 0.25)->uses_virtual_frontiers());
  CHECK(MakeExplorationStrategy("nonsense", 0.25) == nullptr);
}

TEST_CASE("exploration strategy: a virtual frontier's extra distance lets a farther real frontier win") {
  FrontierCandidate real_far, virtual_near;
  real_far.length_m = 2.0;
  real_far.distance_m = 12.0;
  virtual_near.length_m = 2.0;
  virtual_near.distance_m = 2.0;
  virtual_near.is_virtual = true;
  const FrontierUtilityStrategy paper(0.25, true);
  CHECK(paper.Utility(virtual_near) > paper.Utility(real_far));  // The paper's FBR: nearest wins.
  // 10 m farther is exactly the handicap: a tie; any more and the real one wins.
  const FrontierUtilityStrategy tied(0.25, true, 10.0);
  CHECK(tied.Utility(virtual_near) == doctest::Approx(tied.Utility(real_far)));
  const FrontierUtilityStrategy handicapped(0.25, true, 10.5);
  CHECK(handicapped.Utility(real_far) > handicapped.Utility(virtual_near));
  CHECK(handicapped.Utility(real_far) == doctest::Approx(paper.Utility(real_far)));  // Real ones unchanged.
  CHECK(MakeExplorationStrategy("fbr", 0.25, 10.5)->Utility(virtual_near) ==
        doctest::Approx(handicapped.Utility(virtual_near)));
  // FBE has no virtual frontiers; the handicap does not apply to it.
  CHECK_FALSE(MakeExplorationStrategy("fbe", 0.25, 10.5)->uses_virtual_frontiers());
}

TEST_CASE("explorer: one robot explores a small building to >= 95% coverage and finishes") {
  const GroundTruthMap world = testing::SmallBuilding();
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    const RunOutcome outcome = RunBatch(testing::OneRobot(seed), world);
    CHECK(outcome.end_reason == EndReason::kExplorationComplete);
    CHECK(outcome.coverage >= 0.95);
    CHECK(outcome.sim_time_s < 600.0);
    REQUIRE(outcome.robots.size() == 1u);
    CHECK(outcome.robots[0].finished_exploring);
    CHECK(outcome.robots[0].distance_m > 1.0);
    // Coverage never decreases over time.
    for (size_t i = 1; i < outcome.coverage_series.size(); ++i) {
      CHECK(outcome.coverage_series[i].second >= outcome.coverage_series[i - 1].second);
    }
  }
}

TEST_CASE("explorer: a room behind a door narrower than the minimum frontier is explored before finishing") {
  // 0.25 m per character. The main room (left) opens through a 0.75 m gap
  // into a 0.75 m corridor that leads, round a corner, to a second room:
  // every frontier toward it is shorter than min_frontier_length_m (1.5 m).
  const GroundTruthMap world = testing::WorldFromText({"##########################",
                                                       "#..........#...#.........#",
                                                       "#..........#.............#",
                                                       "#..........#.............#",
                                                       "#..........#...#.........#",
                                                       "#..........#...#.........#",
                                                       "#..........#...#.........#",
                                                       "#..............#.........#",
                                                       "#..............#.........#",
                                                       "#..............#.........#",
                                                       "#..........#...#.........#",
                                                       "#..........#####.........#",
                                                       "#..........#   #.........#",
                                                       "##########################"},
                                                      0.25);
  const auto run = [&](bool short_frontiers) {
    RunConfig config = testing::OneRobot(1);
    config.starts.poses = {{1.0, 1.5, 0.0}};
    config.exploration.short_frontiers_before_finishing = short_frontiers;
    return RunBatch(config, world);
  };
  const RunOutcome stops_early = run(false);
  CHECK(stops_early.end_reason == EndReason::kExplorationComplete);
  CHECK(stops_early.explorable_coverage < 0.7);  // The second room stays unseen.
  CHECK_FALSE(stops_early.robots[0].stats.short_frontiers_since_s);
  const RunOutcome explores = run(true);
  CHECK(explores.end_reason == EndReason::kExplorationComplete);
  CHECK(explores.explorable_coverage >= 0.95);
  REQUIRE(explores.robots[0].stats.short_frontiers_since_s);
  // It took the short ones when it would otherwise have stopped, not before.
  CHECK(*explores.robots[0].stats.short_frontiers_since_s == doctest::Approx(stops_early.robots[0].finish_time_s).epsilon(0.2));
}

TEST_CASE("explorer: a room seen through a slit too narrow to enter is given up and the run still ends") {
  // The right room is visible through a 0.1 m slit only.
  const GroundTruthMap world = testing::WorldFromText({"####################################",
                                                       "#................#.................#",
                                                       "#................#.................#",
                                                       "#................#.................#",
                                                       "#..................................#",
                                                       "#................#.................#",
                                                       "#................#.................#",
                                                       "#................#.................#",
                                                       "####################################"},
                                                      0.1);
  RunConfig config = testing::OneRobot(1);
  config.starts.poses = {{0.8, 0.45, 0.0}};
  config.exploration.min_frontier_length_m = 0.5;
  const RunOutcome outcome = RunBatch(config, world);
  CHECK(outcome.end_reason == EndReason::kExplorationComplete);
  const ExplorerStats& stats = outcome.robots[0].stats;
  CHECK(stats.goals_blacklisted_unreachable + stats.goals_blacklisted_no_progress > 0);
  // One place behind the slit, struck once per blacklist_retry_s until given
  // up for good; the retries in between (nothing else was left) are no
  // strikes and not counted (counting them gave 61); then once more through
  // unknown space, the last phase before finishing.
  CHECK(stats.goals_blacklisted_unreachable == config.exploration.blacklist_strikes + 1);
  CHECK(stats.unknown_space_since_s);
  for (const TrajectorySample& sample : outcome.robots[0].trajectory) CHECK(sample.pose.x < 1.75);
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {

TEST_CASE("explorer: FBR keeps driving to virtual frontiers after the real ones are exhausted") {
  const GroundTruthMap world = testing::SmallBuilding();
  RunConfig fbe = testing::OneRobot(1);
  RunConfig fbr = fbe;
  fbr.method = "fbr";
  fbr.exploration.trace.decay_time_s = 60.0;  // Forget fast so the small building decays in time.
  fbe.time_limit_s = fbr.time_limit_s = 600.0;
  const RunOutcome fbe_outcome = RunBatch(fbe, world);
  const RunOutcome fbr_outcome = RunBatch(fbr, world);
  // FBE stops when the building is explored; FBR never runs out of frontiers.
  CHECK(fbe_outcome.end_reason == EndReason::kExplorationComplete);
  CHECK(fbr_outcome.end_reason == EndReason::kTimeLimit);
  CHECK(fbr_outcome.coverage >= 0.95);
  const ExplorerStats& stats = fbr_outcome.robots[0].stats;
  CHECK(stats.virtual_goals_selected > 0);
  CHECK(fbr_outcome.robots[0].distance_m > fbe_outcome.robots[0].distance_m);
  // It moves during the last minutes too, long after the real frontiers ran out.
  const std::vector<TrajectorySample>& trajectory = fbr_outcome.robots[0].trajectory;
  double late_distance = 0.0;
  for (size_t i = trajectory.size() - 100; i + 1 < trajectory.size(); ++i) {
    late_distance += (trajectory[i + 1].pose.position() - trajectory[i].pose.position()).norm();
  }
  CHECK(late_distance > 3.0);
}

// A zigzag corridor: three 19.5 m lanes, 2.5 m wide (a frontier across a
// narrower one is shorter than the 1.5 m minimum once inflated walls are
// cut off), joined at alternate ends by 3 m passages (3 m of wall between lanes, so the trace does not
// reach through into the next lane). The lidar (10 m) cannot see a lane's
// far end from its start, so exploring takes driving, longer than the short
// decay the next test uses.
GroundTruthMap Zigzag() {
  const std::string wall(80, '#');
  const std::string lane = "#" + std::string(78, '.') + "#";
  const std::string open_right = "#" + std::string(68, '#') + std::string(10, '.') + "#";
  const std::string open_left = "#" + std::string(10, '.') + std::string(69, '#');
  std::vector<std::string> rows{wall};
  for (const std::string& passage : {open_right, open_left, std::string()}) {
    for (int i = 0; i < 10; ++i) rows.push_back(lane);
    for (int i = 0; !passage.empty() && i < 12; ++i) rows.push_back(passage);
  }
  rows.push_back(wall);
  return testing::WorldFromText(rows, 0.25);
}

// Coverage (of the run's series) at `time_s`: the last sample at or before it.
double CoverageAt(const RunOutcome& outcome, double time_s) {
  double coverage = 0.0;
  for (const auto& [time, value] : outcome.coverage_series) {
    if (time <= time_s) coverage = value;
  }
  return coverage;
}

TEST_CASE("explorer: FBR with a large virtual-frontier handicap explores first and backtracks after") {
  const GroundTruthMap world = Zigzag();
  RunConfig config = testing::OneRobot(1);
  config.method = "fbr";
  config.exploration.trace.decay_time_s = 20.0;
  config.time_limit_s = 900.0;
  config.starts.poses = {{1.0, 12.5, 0.0}};  // The closed end of the top lane.
  const RunOutcome paper = RunBatch(config, world);
  config.exploration.virtual_extra_distance_m = 10000.0;
  const RunOutcome explore_first = RunBatch(config, world);
  REQUIRE(paper.robots[0].stats.first_virtual_goal_time_s.has_value());
  REQUIRE(explore_first.robots[0].stats.first_virtual_goal_time_s.has_value());
  const double paper_first = *paper.robots[0].stats.first_virtual_goal_time_s;
  const double explore_first_first = *explore_first.robots[0].stats.first_virtual_goal_time_s;
  CAPTURE(paper_first);
  CAPTURE(explore_first_first);
  // The paper's FBR turns back for forgotten places while lanes are unexplored;
  // with the handicap the robot goes on until the zigzag is known.
  CHECK(CoverageAt(paper, paper_first) < 0.9);
  CHECK(CoverageAt(explore_first, explore_first_first) >= 0.95);
  CHECK(explore_first_first > paper_first);
  CHECK(explore_first.coverage >= 0.95);
}

TEST_CASE("explorer: a real frontier whose centroid the trace covers is skipped by FBR, and by FBE only when asked") {
  const GroundTruthMap world = testing::SmallBuilding();
  const Pose2 pose{2.0, 2.0, 0.0};
  LidarOptions lidar;
  lidar.range_m = 3.0;  // Leaves frontiers inside the building.
  std::mt19937_64 rng(1);
  const LaserScan scan = SimulateScan(world, pose, lidar, rng);
  struct FirstStep {
    std::optional<Point2> goal;
    bool finished;
  };
  const auto first_step = [&](const std::string& method, bool skip, const SharedTrace* teammate) {
    ExplorerOptions options;
    options.fbe_skips_traced_frontiers = skip;
    Explorer explorer(options, MakeExplorationStrategy(method, 0.25, 10000.0));
    explorer.IntegrateScan(pose, scan);
    if (teammate) explorer.MergeTeammate(OccupancyMap(options.mapping), teammate, Pose2{});
    explorer.Step(0.0, pose);
    return FirstStep{explorer.goal(), explorer.finished()};
  };
  const auto first_goal = [&](const std::string& method, bool skip, const SharedTrace* teammate) {
    const FirstStep step = first_step(method, skip, teammate);
    REQUIRE(step.goal.has_value());
    return *step.goal;
  };
  const Point2 plain = first_goal("fbe", false, nullptr);
  // The frontier plain FBE chose, and a teammate's trace over its centroid.
  Explorer mapped(ExplorerOptions{}, MakeExplorationStrategy("fbe", 0.25));
  mapped.IntegrateScan(pose, scan);
  const std::vector<Frontier> frontiers = mapped.RealFrontiers();
  REQUIRE(frontiers.size() >= 2u);
  const auto distance_to = [&](const Frontier& frontier, const Point2& point) {
    double best = 1e300;
    for (const CellIndex& cell : frontier.cells) best = std::min(best, (mapped.map().CenterOf(cell) - point).norm());
    return best;
  };
  const Frontier& chosen = *std::min_element(frontiers.begin(), frontiers.end(), [&](const Frontier& a, const Frontier& b) {
    return distance_to(a, plain) < distance_to(b, plain);
  });
  REQUIRE(distance_to(chosen, plain) < 0.1);
  const SharedTrace teammate{{{0.0, chosen.centroid}}, {}};

  // Its own trace covers only the start: the same choice.
  CHECK((first_goal("fbe", true, nullptr) - plain).norm() < 1e-9);
  CHECK((first_goal("fbr", false, nullptr) - plain).norm() < 1e-9);
  // Plain FBE keeps no trace and takes no teammate's.
  CHECK((first_goal("fbe", false, &teammate) - plain).norm() < 1e-9);
  // With the teammate's trace over it, that frontier is left for another.
  for (const std::string method : {"fbe", "fbr"}) {
    CAPTURE(method);
    const Point2 other = first_goal(method, method == "fbe", &teammate);
    CHECK(distance_to(chosen, other) > 0.5);
  }

  // With every frontier under the teammate's trace (and no virtual frontier
  // yet), FBR and FBE with the rule take the best of the traced ones, as
  // plain FBE: no robot stands idle while it knows a frontier.
  std::vector<TracePose> everywhere;
  for (const Frontier& frontier : frontiers) everywhere.push_back({0.0, frontier.centroid});
  const SharedTrace covering{everywhere, {}};
  for (const std::string method : {"fbe", "fbr"}) {
    CAPTURE(method);
    const FirstStep step = first_step(method, method == "fbe", &covering);
    CHECK_FALSE(step.finished);
    REQUIRE(step.goal.has_value());
    CHECK((*step.goal - plain).norm() < 1e-9);
  }
}

// A 30 x 30 m hall at 0.1 m cells: free inside a 0.3 m wall.
GroundTruthMap OpenHall() {
  GridLimits limits;
  limits.resolution = 0.1;
  limits.width = limits.height = 300;
  GroundTruthMap map{Grid<TerrainCell>(limits, TerrainCell::kOccupied), "hall"};
  for (int y = 3; y < 297; ++y) {
    for (int x = 3; x < 297; ++x) map.cells.at(x, y) = TerrainCell::kFree;
  }
  return map;
}

TEST_CASE("explorer: a robot starting in open space explores, whatever its method and goal handling") {
  // Its first frontier is the ring at lidar range around it, whose centroid
  // lies under its own trace: FBR once skipped it and, with no virtual
  // frontier for 333 s, stood still.
  const GroundTruthMap world = OpenHall();
  for (const std::string method : {"fbr", "fbe"}) {
    for (const std::string handling : {"ours", "authors"}) {
      CAPTURE(method);
      CAPTURE(handling);
      RunConfig config = ParseRunConfig(
          {{"robots", 1}, {"method", method}, {"time_limit_s", 120}, {"starts", {{"poses", {{15.0, 15.0, 0.0}}}}},
           {"exploration", {{"goal_handling", handling}}}},
          "test");
      const RunOutcome outcome = RunBatch(config, world);
      REQUIRE(outcome.robots.size() == 1u);
      CHECK(outcome.robots[0].stats.goals_selected >= 1);
      CHECK(outcome.robots[0].distance_m > 5.0);
      CHECK(outcome.coverage > 0.6);
    }
  }
}

TEST_CASE("explorer: the authors' goal handling judges progress only when it re-ranks") {
  // move_controller.py checks a goal's progress in updateGoal(), which runs
  // on a merge or after 10 s standing still, not while the robot drives: a
  // robot creeping toward its goal at 1 cm/s (0.15 m per progress timeout,
  // short of the 0.2 m our handling asks) keeps it; one that cannot move
  // stops for good after 60 s.
  for (const double speed : {0.01, 0.0}) {
    CAPTURE(speed);
    RunConfig config = testing::OneRobot(1);
    config.time_limit_s = 120.0;
    config.exploration.goal_handling = GoalHandling::kAuthors;
    config.exploration.short_frontiers_before_finishing = false;  // As in their code.
    config.exploration.max_speed_mps = speed;
    const RunOutcome outcome = RunBatch(config, testing::SmallBuilding());
    const ExplorerStats& stats = outcome.robots[0].stats;
    if (speed > 0.0) {
      CHECK(stats.goals_blacklisted_no_progress == 0);
      CHECK(stats.goals_selected == 1);
      CHECK_FALSE(stats.stopped_stuck);
      CHECK(outcome.robots[0].distance_m > 0.5);
    } else {
      CHECK(stats.stopped_stuck);
      CHECK(stats.goals_reached == 0);
    }
  }
}

TEST_CASE("explorer: FBE that skips traced frontiers drives as explore-first FBR until FBR's first virtual goal") {
  const GroundTruthMap world = Zigzag();
  RunConfig config = testing::OneRobot(1);
  config.exploration.trace.decay_time_s = 20.0;
  config.time_limit_s = 900.0;
  config.starts.poses = {{1.0, 12.5, 0.0}};
  config.method = "fbr";
  config.exploration.virtual_extra_distance_m = 10000.0;
  const RunOutcome fbr = RunBatch(config, world);
  config.method = "fbe";
  config.exploration.fbe_skips_traced_frontiers = true;
  const RunOutcome fbe_traced = RunBatch(config, world);
  REQUIRE(fbr.robots[0].stats.first_virtual_goal_time_s.has_value());
  const double patrol_from = *fbr.robots[0].stats.first_virtual_goal_time_s;
  const auto same_until = [](const RunOutcome& a, const RunOutcome& b) {
    const auto& x = a.robots[0].trajectory;
    const auto& y = b.robots[0].trajectory;
    size_t i = 0;
    while (i < x.size() && i < y.size() && (x[i].pose.position() - y[i].pose.position()).norm() < 1e-9) ++i;
    return i < x.size() ? x[i].time_s : 1e300;
  };
  CAPTURE(patrol_from);
  CHECK(same_until(fbr, fbe_traced) >= patrol_from);
  // It is still FBE: no virtual goals, and it stops once no real frontier is left.
  CHECK(fbe_traced.robots[0].stats.virtual_goals_selected == 0);
  CHECK(fbe_traced.robots[0].finished_exploring);
}

TEST_CASE("explorer: a robot out of the world follows without planning or commanding, and plans again back in it") {
  const GroundTruthMap world = testing::SmallBuilding();
  Explorer explorer(ExplorerOptions{}, MakeExplorationStrategy("fbe", 0.25));
  const Pose2 pose{2.0, 2.0, 0.0};
  std::mt19937_64 rng(1);
  explorer.IntegrateScan(pose, SimulateScan(world, pose, LidarOptions{}, rng));
  const Point2 leader{6.0, 2.0};
  const VelocityCommand following = explorer.Follow(0.0, pose, leader, 1.0);
  CHECK(following.linear_mps + std::abs(following.angular_rps) > 0.0);
  REQUIRE_FALSE(explorer.path().empty());
  CHECK(explorer.path().back().x() > 4.5);

  explorer.SetInWorld(false);
  CHECK_FALSE(explorer.in_world());
  CHECK(explorer.path().empty());
  for (double time_s = 1.0; time_s < 5.0; time_s += 0.1) {
    const VelocityCommand command = explorer.Follow(time_s, pose, leader, 1.0);
    CHECK(command.linear_mps == 0.0);
    CHECK(command.angular_rps == 0.0);
  }
  CHECK(explorer.path().empty());
  CHECK(explorer.state() == ExplorerState::kSelecting);

  explorer.SetInWorld(true);
  CHECK(explorer.in_world());
  const VelocityCommand back = explorer.Follow(5.0, pose, leader, 1.0);
  CHECK(back.linear_mps + std::abs(back.angular_rps) > 0.0);
  REQUIRE_FALSE(explorer.path().empty());
  CHECK(explorer.path().back().x() > 4.5);
}

TEST_CASE("explorer: a robot that its recoveries do not move tries a new direction each time") {
  // Something the map does not show (on Intel: a single unknown cell of the
  // SLAM map, 0.106 m from a robot of radius 0.105 m) holds the robot where
  // it is; it can still turn. The same recovery over and over would hold it
  // for good.
  const GroundTruthMap world = testing::SmallBuilding();
  Explorer explorer(ExplorerOptions{}, MakeExplorationStrategy("fbe", 0.25));
  Pose2 pose{2.0, 2.0, 0.0};
  std::mt19937_64 rng(1);
  explorer.IntegrateScan(pose, SimulateScan(world, pose, LidarOptions{}, rng));
  std::vector<Point2> directions;  // Where recoveries drove, at most one per 30 degrees.
  for (double time_s = 0.0; time_s < 120.0; time_s += 0.1) {
    const VelocityCommand command = explorer.Step(time_s, pose);
    pose.theta = NormalizeAngle(pose.theta + command.angular_rps * 0.1);
    if (explorer.state() != ExplorerState::kRecovering || command.linear_mps <= 0.0) continue;
    const Point2 heading(std::cos(pose.theta), std::sin(pose.theta));
    if (std::none_of(directions.begin(), directions.end(),
                     [&](const Point2& seen) { return heading.dot(seen) > std::cos(M_PI / 6.0); })) {
      directions.push_back(heading);
    }
  }
  CHECK(explorer.stats().recoveries >= 6);
  CHECK(directions.size() >= 4);
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {

TEST_CASE("explorer: a robot that cannot plan its way out through known space plans through unknown space before finishing") {
  // The authors' Campus-2, seed 3: the start room's way out is seen only at
  // grazing angles, its frontier a thin ray of free cells; without unknown
  // space to plan through every goal fails and the robot never moves.
  const GroundTruthMap map = LoadRosMap(RENDEZVOUS_SOURCE_DIR "/maps/authors/campus-2.yaml");
  const auto run = [&](bool before_finishing) {
    RunConfig config = ParseRunConfig({{"map", "authors-campus-2"}, {"robots", 1}, {"seed", 3}}, "test");
    config.exploration.short_frontiers_before_finishing = before_finishing;
    return RunBatch(config, map);
  };
  const RunOutcome stays = run(false);
  CHECK(stays.end_reason == EndReason::kExplorationComplete);
  CHECK(stays.explorable_coverage < 0.05);
  CHECK(stays.robots[0].stats.goals_reached == 0);
  const RunOutcome leaves = run(true);
  CHECK(leaves.end_reason == EndReason::kExplorationComplete);
  CHECK(leaves.explorable_coverage >= 0.97);
  REQUIRE(leaves.robots[0].stats.unknown_space_since_s);
  REQUIRE(leaves.robots[0].stats.short_frontiers_since_s);
  // The phases in order: short frontiers, then unknown space, where it would have stopped.
  CHECK(*leaves.robots[0].stats.unknown_space_since_s >= *leaves.robots[0].stats.short_frontiers_since_s);
  CHECK(*leaves.robots[0].stats.unknown_space_since_s == doctest::Approx(stays.robots[0].finish_time_s).epsilon(0.05));
}

}  // namespace
}  // namespace rendezvous
