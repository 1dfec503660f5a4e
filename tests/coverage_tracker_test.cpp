// Tests for coverage tracking: robot maps in frames rotated and translated
// from the world, scans of closed rooms, rooms behind walls and the
// explorable mask.
#include "simulator/experiment/coverage_tracker.h"

#include <doctest/doctest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "agent/occupancy_map.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

constexpr double kRoomArea = 25.0;

// Scans the 5 x 5 m room whose free space starts at x = `x0` (y in [0.5, 5.5])
// from a 3 x 3 lattice of world poses, integrating each scan into
// `robot_map` (frame `map_frame_in_world`) and reporting it to `tracker`.
void ScanRoom(const GroundTruthMap& world, double x0, const Pose2& map_frame_in_world, OccupancyMap* robot_map,
              CoverageTracker* tracker) {
  std::mt19937_64 rng(7);
  const LidarOptions lidar;
  const Pose2 world_to_map = map_frame_in_world.inverse();
  double heading = 0.3;
  for (const double dx : {1.0, 2.5, 4.0}) {
    for (const double y : {1.5, 3.0, 4.5}) {
      const Pose2 world_pose{x0 + dx, y, heading};
      heading += 0.7;
      const LaserScan scan = SimulateScan(world, world_pose, lidar, rng);
      const std::vector<CellClassChange> changes = robot_map->IntegrateScan(world_to_map * world_pose, scan);
      tracker->Update(*robot_map, map_frame_in_world, changes);
    }
  }
}

TEST_CASE("coverage tracker: a robot map in a rotated, shifted frame that scans a closed room covers it all") {
  const GroundTruthMap world = testing::ClosedRoom();
  CoverageTracker tracker(world, {});
  CHECK(tracker.coverage() == 0.0);
  CHECK(tracker.free_area_m2() == doctest::Approx(kRoomArea));
  OccupancyMap robot_map(OccupancyMapOptions{});
  ScanRoom(world, 0.5, {1.0, 0.5, 0.7}, &robot_map, &tracker);
  CHECK(tracker.coverage() >= 0.98);
  CHECK(tracker.coverage() <= 1.0);
  CHECK(tracker.known_free_area_m2() == doctest::Approx(kRoomArea).epsilon(0.02));
  CHECK(tracker.known_free_area_m2() <= tracker.free_area_m2());
  // Without a mask the explorable figures are the plain ones.
  CHECK(tracker.explorable_coverage() == tracker.coverage());
  CHECK(tracker.explorable_area_m2() == tracker.free_area_m2());
}

TEST_CASE("coverage tracker: a room behind a solid wall stays uncovered, so coverage is the first room's share") {
  const GroundTruthMap world = testing::TwoClosedRooms();
  CoverageTracker tracker(world, {});
  REQUIRE(tracker.free_area_m2() == doctest::Approx(2 * kRoomArea));
  OccupancyMap robot_map(OccupancyMapOptions{});
  ScanRoom(world, 0.5, {1.0, 0.5, 0.7}, &robot_map, &tracker);
  CHECK(tracker.coverage() == doctest::Approx(kRoomArea / (2 * kRoomArea)).epsilon(0.02));
  CHECK(tracker.known_free_area_m2() >= 0.98 * kRoomArea);
  // Nothing of the second room is known: at most the first room's exact area.
  CHECK(tracker.known_free_area_m2() <= kRoomArea + 1e-9);
}

TEST_CASE("coverage tracker: cells two robots both observe are counted once") {
  const GroundTruthMap world = testing::TwoClosedRooms();
  CoverageTracker tracker(world, {});
  OccupancyMap first_map(OccupancyMapOptions{}), second_map(OccupancyMapOptions{});
  ScanRoom(world, 0.5, {1.0, 0.5, 0.7}, &first_map, &tracker);
  const double after_first = tracker.known_free_area_m2();
  ScanRoom(world, 0.5, {3.0, 4.0, -2.1}, &second_map, &tracker);
  CHECK(tracker.known_free_area_m2() <= kRoomArea + 1e-9);
  CHECK(tracker.known_free_area_m2() >= after_first);
  CHECK(tracker.coverage() == doctest::Approx(0.5).epsilon(0.02));
  // The second room, scanned by the second robot, adds its area.
  ScanRoom(world, 6.0, {3.0, 4.0, -2.1}, &second_map, &tracker);
  CHECK(tracker.coverage() >= 0.98);
}

TEST_CASE("coverage tracker: a mask excluding the second room gives full explorable coverage at half coverage") {
  const GroundTruthMap world = testing::TwoClosedRooms();
  const GridLimits& limits = world.limits();
  std::vector<std::uint8_t> explorable(limits.CellCount(), 0);
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    explorable[flat] = limits.CenterOf(limits.Unflat(flat)).x() < 5.75 ? 1 : 0;
  }
  CoverageTracker tracker(world, explorable);
  CHECK(tracker.explorable_area_m2() == doctest::Approx(kRoomArea));
  CHECK(tracker.free_area_m2() == doctest::Approx(2 * kRoomArea));
  OccupancyMap robot_map(OccupancyMapOptions{});
  ScanRoom(world, 0.5, {1.0, 0.5, 0.7}, &robot_map, &tracker);
  CHECK(tracker.explorable_coverage() >= 0.98);
  CHECK(tracker.explorable_coverage() <= 1.0);
  CHECK(tracker.coverage() == doctest::Approx(0.5).epsilon(0.02));
}

}  // namespace
}  // namespace rendezvous
