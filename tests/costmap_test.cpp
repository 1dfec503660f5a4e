#include <doctest/doctest.h>

#include <random>

#include "agent/costmap.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

// A costmap built from scratch over `map`: every occupied cell stamped once.
void ExpectSameAsFromScratch(const OccupancyMap& map, const Costmap& incremental) {
  Costmap fresh(map, incremental.options());
  std::vector<CellClassChange> all;
  const CellBox& box = map.box();
  for (int y = box.min.y; y < box.min.y + box.height; ++y) {
    for (int x = box.min.x; x < box.min.x + box.width; ++x) {
      if (map.ClassOf({x, y}) == CellClass::kOccupied) all.push_back({{x, y}, CellClass::kUnknown, CellClass::kOccupied});
    }
  }
  fresh.Update(all);
  int differences = 0;
  for (int y = box.min.y; y < box.min.y + box.height; ++y) {
    for (int x = box.min.x; x < box.min.x + box.width; ++x) {
      differences += fresh.IsTraversable({x, y}) != incremental.IsTraversable({x, y}) ||
                     fresh.CostFactor({x, y}) != incremental.CostFactor({x, y});
    }
  }
  CHECK(differences == 0);
}

TEST_CASE("costmap: zones around a wall: forbidden within the radius, costly in the margin, dearer in caution") {
  const GroundTruthMap room = testing::ClosedRoom();  // Free in [0.5, 5.5].
  OccupancyMap map{OccupancyMapOptions{}};
  Costmap costmap(map, CostmapOptions{});
  std::mt19937_64 rng(1);
  LidarOptions lidar;
  lidar.range_noise_stddev_m = 0.0;
  lidar.beam_count = 1440;
  costmap.Update(map.IntegrateScan({3.0, 3.0, 0.0}, SimulateScan(room, {3.0, 3.0, 0.0}, lidar, rng)));
  // Distances from the wall face at x = 0.5.
  CHECK_FALSE(costmap.IsTraversable(map.CellOf({0.6, 3.0})));  // 0.1 m: the robot does not fit.
  CHECK(costmap.IsTraversable(map.CellOf({0.72, 3.0})));       // 0.22 m: fits, inside the margin...
  CHECK_FALSE(costmap.IsComfortable(map.CellOf({0.72, 3.0})));
  CHECK(costmap.CostFactor(map.CellOf({0.72, 3.0})) == CostmapOptions{}.margin_cost_factor);
  CHECK(costmap.IsComfortable(map.CellOf({0.8, 3.0})));         // 0.3 m: past the margin, in caution.
  CHECK(costmap.CostFactor(map.CellOf({0.8, 3.0})) == CostmapOptions{}.caution_cost_factor);
  CHECK(costmap.CostFactor(map.CellOf({3.0, 3.0})) == 1.0);     // The middle of the room.
  CHECK(costmap.CostFactor(map.CellOf({1.05, 3.0})) == 1.0);    // 0.55 m: past caution.

  // A caution disc of more than 255 cells (1.0 m at 0.05 m: 1257 cells)
  // counts in two bytes a cell; the same questions, the same answers.
  CostmapOptions wide_caution;
  wide_caution.caution_radius_m = 1.0;
  Costmap wide(map, wide_caution);
  std::vector<CellClassChange> all;
  for (int flat = 0; flat < map.box().CellCount(); ++flat) {
    if (map.ClassOf(map.box().Unflat(flat)) == CellClass::kOccupied) all.push_back({map.box().Unflat(flat), CellClass::kUnknown, CellClass::kOccupied});
  }
  wide.Update(all);
  CHECK_FALSE(wide.IsTraversable(map.CellOf({0.6, 3.0})));
  CHECK(wide.CostFactor(map.CellOf({0.72, 3.0})) == wide_caution.margin_cost_factor);
  CHECK(wide.CostFactor(map.CellOf({1.05, 3.0})) == wide_caution.caution_cost_factor);
  CHECK(wide.CostFactor(map.CellOf({1.45, 3.0})) == wide_caution.caution_cost_factor);  // 0.95 m.
  CHECK(wide.CostFactor(map.CellOf({3.0, 3.0})) == 1.0);
}

TEST_CASE("costmap: incremental updates across map growth equal a costmap built from scratch") {
  const GroundTruthMap world = testing::WorldFromText({"################################",
                                                       "#..............................#",
                                                       "#....#.........#.........#.....#",
                                                       "#......#.......................#",
                                                       "#.........#.........#..........#",
                                                       "#..............................#",
                                                       "################################"},
                                                      1.0);
  CostmapOptions options;
  SUBCASE("the defaults: counts of one byte") {}
  SUBCASE("a caution disc of 1257 cells: counts of two bytes") { options.caution_radius_m = 1.0; }
  OccupancyMap map{OccupancyMapOptions{}};
  Costmap costmap(map, options);
  std::mt19937_64 rng(2);
  LidarOptions lidar;
  lidar.range_m = 6.0;  // Short: each new position grows the map.
  // The pillar at x = 7 is seen 5.9 m away, next to the first box's border,
  // so its inflation is cut off there until the map grows.
  const Pose2 first{1.1, 3.5, 0.0};
  costmap.Update(map.IntegrateScan(first, SimulateScan(world, first, lidar, rng)));
  for (double x = 4.0; x < 30.0; x += 4.0) {
    const Pose2 pose{x, 1.5, 0.0};
    costmap.Update(map.IntegrateScan(pose, SimulateScan(world, pose, lidar, rng)));
  }
  ExpectSameAsFromScratch(map, costmap);
  // Walking back re-observes walls (class flips) without growth.
  for (double x = 28.0; x > 0.0; x -= 3.0) {
    const Pose2 pose{x, 2.5, 0.0};
    costmap.Update(map.IntegrateScan(pose, SimulateScan(world, pose, lidar, rng)));
  }
  ExpectSameAsFromScratch(map, costmap);
}

}  // namespace
}  // namespace rendezvous
