#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

#include "agent/costmap.h"
#include "agent/path_planner.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

// Maps `world` completely by scanning from the given positions.
struct KnownWorld {
  OccupancyMap map{OccupancyMapOptions{}};
  Costmap costmap{map, CostmapOptions{}};
  PathPlanner planner;

  KnownWorld(const GroundTruthMap& world, const std::vector<Point2>& viewpoints,
             const PathPlannerOptions& planner_options = {})
      : planner(costmap, planner_options) {
    std::mt19937_64 rng(1);
    LidarOptions options;
    options.range_noise_stddev_m = 0.0;
    options.beam_count = 1440;
    for (const Point2& viewpoint : viewpoints) {
      costmap.Update(map.IntegrateScan({viewpoint.x(), viewpoint.y(), 0.0},
                                       SimulateScan(world, {viewpoint.x(), viewpoint.y(), 0.0}, options, rng)));
    }
  }
};

double Length(const std::vector<Point2>& points) {
  double length = 0.0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

TEST_CASE("path planner: planners sharing their thread's scratch, searching in turn, find what each finds alone") {
  const GroundTruthMap world = testing::FourRoomBuilding();
  PathPlannerOptions shared;
  shared.thread_scratch = true;
  // Two robots' maps of different extents (so different search boxes), each
  // with a planner of its own scratch and one sharing.
  KnownWorld a_alone(world, {{2.5, 2.5}}), b_alone(world, {{2.5, 2.5}, {8.5, 7.5}, {3.5, 12.5}});
  KnownWorld a_shared(world, {{2.5, 2.5}}, shared), b_shared(world, {{2.5, 2.5}, {8.5, 7.5}, {3.5, 12.5}}, shared);
  const std::vector<std::pair<Point2, Point2>> trips = {{{2.5, 2.5}, {12.5, 2.5}}, {{2.5, 2.5}, {8.5, 7.5}},
                                                        {{8.5, 7.5}, {3.5, 12.5}}, {{12.5, 2.5}, {2.5, 2.5}}};
  int found = 0;
  for (const auto& [from, to] : trips) {
    for (auto [alone, sharing] : {std::pair{&a_alone, &a_shared}, std::pair{&b_alone, &b_shared}}) {
      const std::optional<PlannedPath> expected = alone->planner.PlanPath(from, to);
      const std::optional<PlannedPath> path = sharing->planner.PlanPath(from, to);
      REQUIRE(path.has_value() == expected.has_value());
      if (!path) continue;
      ++found;
      CHECK(path->cost == expected->cost);
      CHECK(path->points == expected->points);
      // Costs of the last search, read before the other planner searches.
      sharing->planner.ComputeCostsFrom(from);
      alone->planner.ComputeCostsFrom(from);
      CHECK(sharing->planner.CostTo(sharing->map.CellOf(to)) == alone->planner.CostTo(alone->map.CellOf(to)));
    }
  }
  CHECK(found >= 4);
}

TEST_CASE("path planner: open room gives a straight shortest path") {
  const GroundTruthMap world = testing::WorldFromText({"##########",
                                                       "#........#",
                                                       "#........#",
                                                       "#........#",
                                                       "##########"},
                                                      0.5);
  KnownWorld known(world, {{2.5, 1.25}});
  const std::optional<PlannedPath> path = known.planner.PlanPath({1.0, 1.25}, {4.0, 1.25});
  REQUIRE(path);
  CHECK(Length(path->points) == doctest::Approx(3.0).epsilon(0.03));
  CHECK((path->points.front() - Point2(1.0, 1.25)).norm() < 0.05);
  CHECK((path->points.back() - Point2(4.0, 1.25)).norm() < 0.05);
}

TEST_CASE("path planner: goes around a wall through the door and not through the wall") {
  // Two 2 m rooms joined by a 1 m door at the bottom of the dividing wall.
  const GroundTruthMap world = testing::WorldFromText({"##########",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "#........#",
                                                       "#........#",
                                                       "##########"},
                                                      0.5);
  KnownWorld known(world, {{1.0, 1.0}, {3.5, 1.0}, {1.0, 2.5}, {3.5, 2.5}});
  const std::optional<PlannedPath> path = known.planner.PlanPath({1.0, 2.6}, {3.5, 2.6});
  REQUIRE(path);
  double lowest = 10.0;
  for (const Point2& point : path->points) {
    lowest = std::min(lowest, point.y());
    CHECK(world.IsFree(point));
    CHECK_FALSE((point.x() > 2.0 && point.x() < 2.5 && point.y() > 1.5));  // Never inside the wall.
  }
  CHECK(lowest < 1.5);
  CHECK(Length(path->points) > 3.0);
}

TEST_CASE("path planner: an unreachable goal gives no path") {
  const GroundTruthMap world = testing::WorldFromText({"##########",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "##########"},
                                                      0.5);
  KnownWorld known(world, {{1.0, 1.25}, {3.5, 1.25}});
  CHECK_FALSE(known.planner.PlanPath({1.0, 1.25}, {3.5, 1.25}));
  CHECK_FALSE(known.planner.PlanPath({1.0, 1.25}, {20.0, 20.0}));  // Unknown space.
}

TEST_CASE("path planner: the pocket check changes how fast a goal in a pocket fails, never a path") {
  // Two rooms joined by a door, and a closed 1 m closet on the right.
  const GroundTruthMap world = testing::WorldFromText({"##############",
                                                       "#...#....#...#",
                                                       "#...#....#...#",
                                                       "#...#....#...#",
                                                       "#........#...#",
                                                       "#........#...#",
                                                       "##############"},
                                                      0.5);
  for (const bool unknown_is_free : {false, true}) {
    CAPTURE(unknown_is_free);
    PathPlannerOptions options;
    options.unknown_is_free = unknown_is_free;
    KnownWorld known(world, {{1.0, 1.0}, {3.5, 1.0}, {1.0, 2.5}, {3.5, 2.5}, {5.8, 1.5}, {5.8, 2.5}}, options);
    for (double x = 0.8; x < 4.5; x += 0.7) {
      for (double y = 0.8; y < 3.0; y += 0.6) {
        CAPTURE(x);
        CAPTURE(y);
        const std::optional<PlannedPath> checked = known.planner.PlanPath({1.0, 1.0}, {x, y});
        const std::optional<PlannedPath> skipped =
            known.planner.PlanPath({1.0, 1.0}, {x, y}, PathPlanner::PocketCheck::kSkip);
        REQUIRE(checked.has_value() == skipped.has_value());
        if (!checked) continue;
        CHECK(checked->points == skipped->points);
        CHECK(checked->cost == skipped->cost);
      }
    }
    // The closet: no path either way; the check finds out within the
    // closet, without the search through both rooms.
    const Point2 closet(5.8, 2.0);
    CHECK_FALSE(known.planner.PlanPath({1.0, 1.0}, closet));
    const int checked_expansions = known.planner.last_expansion_count();
    CHECK_FALSE(known.planner.PlanPath({1.0, 1.0}, closet, PathPlanner::PocketCheck::kSkip));
    CHECK(checked_expansions < known.planner.last_expansion_count());
  }
}

TEST_CASE("path planner: with unknown space free, a path crosses what is not yet seen, but not a seen wall") {
  // Seen: the left room only (robot at 1.0, 1.25). The right room is
  // unknown; the door between them is unseen too.
  const GroundTruthMap world = testing::WorldFromText({"###########",
                                                       "#...#.....#",
                                                       "#...#.....#",
                                                       "#.........#",
                                                       "###########"},
                                                      0.5);
  OccupancyMap map{OccupancyMapOptions{}};
  Costmap costmap{map, CostmapOptions{}};
  std::mt19937_64 rng(1);
  LidarOptions lidar;
  lidar.range_noise_stddev_m = 0.0;
  lidar.range_m = 1.2;  // The room and its walls only.
  costmap.Update(map.IntegrateScan({1.0, 1.75, 0.0}, SimulateScan(world, {1.0, 1.75, 0.0}, lidar, rng)));
  // A cell beyond the wall, unknown and outside what the map holds.
  const Point2 beyond(2.9, 1.75);
  REQUIRE_FALSE(map.IsKnown(map.CellOf(beyond)));
  PathPlannerOptions options;
  PathPlanner ours(costmap, options);
  CHECK_FALSE(ours.PlanPath({1.0, 1.75}, beyond));
  options.unknown_is_free = true;
  PathPlanner authors(costmap, options);
  const std::optional<PlannedPath> path = authors.PlanPath({1.0, 1.75}, beyond);
  REQUIRE(path);
  // Through the unknown beyond the seen wall's ends, never through the wall.
  for (const Point2& point : path->points) CHECK(map.ClassOf(map.CellOf(point)) != CellClass::kOccupied);
}

TEST_CASE("path planner: a door narrower than the robot blocks, a wider one passes through its middle") {
  // A 0.2 m door (the robot is 0.21 m across): the inscribed zone closes it.
  const GroundTruthMap narrow = testing::WorldFromText({"##############################",
                                                        "#.............#..............#",
                                                        "#.............#..............#",
                                                        "#.............#..............#",
                                                        "#............................#",
                                                        "#............................#",
                                                        "#.............#..............#",
                                                        "#.............#..............#",
                                                        "##############################"},
                                                       0.1);
  KnownWorld narrow_known(narrow, {{0.7, 0.45}, {2.2, 0.45}});
  CHECK_FALSE(narrow_known.planner.PlanPath({0.7, 0.45}, {2.2, 0.45}));
  // 0.75 m door: passes, and the path keeps to its middle.
  const GroundTruthMap wide = testing::WorldFromText({"####################",
                                                      "#........#.........#",
                                                      "#..................#",
                                                      "#..................#",
                                                      "#..................#",
                                                      "#........#.........#",
                                                      "#........#.........#",
                                                      "####################"},
                                                     0.25);
  KnownWorld wide_known(wide, {{1.0, 1.0}, {3.5, 1.0}});
  const std::optional<PlannedPath> path = wide_known.planner.PlanPath({1.0, 1.0}, {3.5, 1.0});
  REQUIRE(path);
  for (const Point2& point : path->points) {
    if (point.x() > 2.25 && point.x() < 2.5) CHECK(std::abs(point.y() - 1.125) < 0.2);
  }
}

TEST_CASE("path planner: Dijkstra costs agree with A* path costs") {
  const GroundTruthMap world = testing::WorldFromText({"##########",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "#........#",
                                                       "##########"},
                                                      0.5);
  KnownWorld known(world, {{1.0, 1.0}, {3.5, 1.0}, {1.0, 1.5}});
  const Point2 start{1.0, 1.6}, goal{3.6, 1.6};
  const std::optional<PlannedPath> path = known.planner.PlanPath(start, goal);
  REQUIRE(path);
  known.planner.ComputeCostsFrom(start);
  CHECK(known.planner.CostTo(known.map.CellOf(goal)) == doctest::Approx(path->cost).epsilon(1e-4));
}

// The search's open list decides which cell is settled next; any error in its
// order leaves some Dijkstra cost above the shortest. Brute force: relax every
// step until nothing changes, with the planner's own step rule (8-connected,
// no corner cutting, entering a cell costs its factor per metre).
TEST_CASE("path planner: Dijkstra costs equal shortest costs found by relaxing every step to a fixed point") {
  const GroundTruthMap world = testing::WorldFromText({"################",
                                                       "#......#.......#",
                                                       "#..##..#..#....#",
                                                       "#..##.....#..#.#",
                                                       "#......#..#..#.#",
                                                       "#.###..#.....#.#",
                                                       "#......#..#....#",
                                                       "################"},
                                                      0.5);
  KnownWorld known(world, {{0.75, 0.75}, {3.0, 2.0}, {4.5, 3.25}, {6.0, 0.75}, {7.25, 3.25}, {3.75, 0.75},
                           {7.25, 0.75}});
  const Point2 start{0.75, 0.75};
  known.planner.ComputeCostsFrom(start);

  const CellBox box = known.costmap.box();
  std::vector<double> shortest(static_cast<size_t>(box.CellCount()), std::numeric_limits<double>::infinity());
  shortest[static_cast<size_t>(box.Flat(known.map.CellOf(start)))] = 0.0;
  const auto passable = [&](const CellIndex& cell) { return box.Contains(cell) && known.planner.CanPass(cell); };
  for (bool changed = true; changed;) {
    changed = false;
    for (int flat = 0; flat < box.CellCount(); ++flat) {
      const CellIndex cell = box.Unflat(flat);
      if (!std::isfinite(shortest[static_cast<size_t>(flat)])) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const CellIndex next{cell.x + dx, cell.y + dy};
          if ((dx == 0 && dy == 0) || !passable(next)) continue;
          if (dx != 0 && dy != 0 && (!passable({cell.x + dx, cell.y}) || !passable({cell.x, cell.y + dy}))) continue;
          // Unseen gaps between beams cost the planner's unknown factor.
          const double factor = known.map.IsKnown(next) ? known.costmap.CostFactor(next)
                                                         : known.planner.options().unknown_cost_factor;
          const double step = (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0) * factor * known.map.resolution();
          double& best = shortest[static_cast<size_t>(box.Flat(next))];
          if (shortest[static_cast<size_t>(flat)] + step < best - 1e-9) {
            best = shortest[static_cast<size_t>(flat)] + step;
            changed = true;
          }
        }
      }
    }
  }
  int reached = 0, costly = 0, free = 0;
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    const double expected = shortest[static_cast<size_t>(flat)];
    if (known.map.IsFree(cell)) ++free;
    if (!std::isfinite(expected)) {
      CHECK_FALSE(std::isfinite(known.planner.CostTo(cell)));
      continue;
    }
    ++reached;
    if (known.costmap.CostFactor(cell) > 1.0) ++costly;
    INFO("cell ", cell.x, ",", cell.y, " known ", known.map.IsKnown(cell));
    REQUIRE(known.planner.CostTo(cell) == doctest::Approx(expected).epsilon(1e-5));
  }
  // Most of what was seen is reached, and cells of every cost are.
  CHECK(reached > free / 2);
  CHECK(costly > reached / 10);
}

}  // namespace
}  // namespace rendezvous
