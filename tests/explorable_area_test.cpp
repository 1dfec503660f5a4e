// Tests for the explorable area: what the robot can reach, plus what its
// lidar sees from there, and nothing else.
#include "simulator/experiment/explorable_area.h"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

using testing::TwoRoomsWithGap;  // Rooms A (x 0.5-5.5 m) and B (x 6-11 m), a gap at y = 3 m.

// Fraction of the free cells with centres in [x_min, x_max] that are explorable.
double ExplorableFraction(const GroundTruthMap& map, const std::vector<std::uint8_t>& explorable, double x_min,
                          double x_max) {
  const GridLimits& limits = map.limits();
  int free = 0, seen = 0;
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    const CellIndex cell = limits.Unflat(flat);
    const double x = limits.CenterOf(cell).x();
    if (x < x_min || x > x_max || !map.IsFree(cell)) continue;
    ++free;
    seen += explorable[flat];
  }
  REQUIRE(free > 0);
  return static_cast<double>(seen) / free;
}

bool IsExplorable(const GroundTruthMap& map, const std::vector<std::uint8_t>& explorable, const Point2& point) {
  return explorable[map.limits().Flat(map.limits().CellOf(point))] != 0;
}

constexpr double kStartX = 2.0, kStartY = 2.0;

TEST_CASE("explorable area: both rooms are explorable when a door the robot fits through joins them") {
  const GroundTruthMap map = TwoRoomsWithGap(20);  // A 1 m door.
  const std::vector<std::uint8_t> explorable = ExplorableCells(map, {kStartX, kStartY}, ExplorableAreaOptions{});
  REQUIRE(explorable.size() == static_cast<size_t>(map.limits().CellCount()));
  CHECK(ExplorableFraction(map, explorable, 0.5, 5.5) >= 0.99);
  CHECK(ExplorableFraction(map, explorable, 6.0, 11.0) >= 0.99);
  CHECK(IsExplorable(map, explorable, {6.25, 0.75}));
  CHECK(IsExplorable(map, explorable, {10.75, 5.25}));
  // Walls are never explorable.
  CHECK_FALSE(IsExplorable(map, explorable, {0.25, 3.0}));
  CHECK_FALSE(IsExplorable(map, explorable, {5.75, 1.0}));
}

TEST_CASE("explorable area: a free pocket sealed off by walls is not explorable") {
  const GroundTruthMap map = TwoRoomsWithGap(0);
  const std::vector<std::uint8_t> explorable = ExplorableCells(map, {kStartX, kStartY}, ExplorableAreaOptions{});
  CHECK(ExplorableFraction(map, explorable, 0.5, 5.5) >= 0.99);
  CHECK(ExplorableFraction(map, explorable, 6.0, 11.0) == 0.0);
}

TEST_CASE("explorable area: through a gap narrower than the robot, cells in line of sight are explorable, "
          "cells around the corner are not") {
  const GroundTruthMap map = TwoRoomsWithGap(2);  // 0.1 m, less than the 0.21 m robot diameter.
  const std::vector<std::uint8_t> explorable = ExplorableCells(map, {kStartX, kStartY}, ExplorableAreaOptions{});
  CHECK(ExplorableFraction(map, explorable, 0.5, 5.5) >= 0.99);
  // Straight through the gap along y = 3.025 (a row of lidar sample positions).
  CHECK(IsExplorable(map, explorable, {5.75, 3.025}));  // The gap itself.
  CHECK(IsExplorable(map, explorable, {6.1, 3.025}));
  CHECK(IsExplorable(map, explorable, {8.0, 3.025}));
  CHECK(IsExplorable(map, explorable, {10.9, 3.025}));
  // Around the corner, behind the wall as seen through the gap.
  CHECK_FALSE(IsExplorable(map, explorable, {6.25, 0.75}));
  CHECK_FALSE(IsExplorable(map, explorable, {6.25, 5.25}));
  CHECK_FALSE(IsExplorable(map, explorable, {6.1, 2.5}));
  CHECK_FALSE(IsExplorable(map, explorable, {10.75, 0.75}));
  CHECK_FALSE(IsExplorable(map, explorable, {10.75, 5.25}));
  CHECK_FALSE(IsExplorable(map, explorable, {8.5, 1.5}));
  // Only a narrow fan of the second room is visible.
  const double second_room = ExplorableFraction(map, explorable, 6.0, 11.0);
  CHECK(second_room > 0.0);
  CHECK(second_room < 0.2);
}

TEST_CASE("explorable area: a start outside the map leaves nothing explorable") {
  const GroundTruthMap map = TwoRoomsWithGap(20);
  const std::vector<std::uint8_t> outside = ExplorableCells(map, {-5.0, 2.0}, ExplorableAreaOptions{});
  REQUIRE(outside.size() == static_cast<size_t>(map.limits().CellCount()));
  CHECK(std::count(outside.begin(), outside.end(), std::uint8_t{1}) == 0);
}

}  // namespace
}  // namespace rendezvous
