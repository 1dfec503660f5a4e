#include <doctest/doctest.h>

#include <cmath>

#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

TEST_CASE("lidar: ray to a wall returns the distance to the wall face") {
  const GroundTruthMap room = testing::ClosedRoom();
  // Inner free space spans [0.5, 5.5] in x and y.
  CHECK(CastRay(room, {3.0, 3.0}, 0.0, 10.0) == doctest::Approx(2.5).epsilon(0.01));
  CHECK(CastRay(room, {3.0, 3.0}, M_PI, 10.0) == doctest::Approx(2.5).epsilon(0.01));
  CHECK(CastRay(room, {1.0, 3.0}, M_PI / 2, 10.0) == doctest::Approx(2.5).epsilon(0.01));
  CHECK(CastRay(room, {1.0, 1.0}, M_PI / 4, 10.0) == doctest::Approx(4.5 * std::sqrt(2.0)).epsilon(0.01));
}

TEST_CASE("lidar: beams beyond the range report range_max and no return") {
  const GroundTruthMap room = testing::ClosedRoom();
  CHECK(CastRay(room, {3.0, 3.0}, 0.0, 1.0) == 1.0);
  std::mt19937_64 rng(3);
  LidarOptions options;
  options.range_m = 2.0;
  options.range_noise_stddev_m = 0.0;
  const LaserScan scan = SimulateScan(room, {3.0, 3.0, 0.0}, options, rng);
  REQUIRE(scan.ranges.size() == 360u);
  for (int beam = 0; beam < 360; ++beam) CHECK_FALSE(scan.IsReturn(beam));
}

TEST_CASE("lidar: a scan of a square room from its centre sees all four walls at 2.5 m") {
  const GroundTruthMap room = testing::ClosedRoom();
  std::mt19937_64 rng(7);
  LidarOptions options;
  options.range_noise_stddev_m = 0.01;
  const LaserScan scan = SimulateScan(room, {3.0, 3.0, 0.3}, options, rng);
  for (int beam = 0; beam < 360; ++beam) {
    const double world_angle = 0.3 + scan.AngleOf(beam);
    const double expected = 2.5 / std::max(std::abs(std::cos(world_angle)), std::abs(std::sin(world_angle)));
    CHECK(scan.IsReturn(beam));
    CHECK(scan.ranges[beam] == doctest::Approx(expected).epsilon(0.03));
  }
}

TEST_CASE("lidar: line of sight is blocked by a wall between two points") {
  const GroundTruthMap map = testing::WorldFromText({"#######",
                                                     "#..#..#",
                                                     "#..#..#",
                                                     "#.....#",
                                                     "#######"},
                                                    1.0);
  CHECK_FALSE(HasLineOfSight(map, {1.5, 3.5}, {4.5, 3.5}));
  CHECK(HasLineOfSight(map, {1.5, 1.5}, {5.5, 1.5}));
  CHECK(HasLineOfSight(map, {1.5, 3.5}, {1.5, 1.5}));
}

}  // namespace
}  // namespace rendezvous
