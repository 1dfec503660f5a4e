#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "agent/occupancy_map.h"

namespace rendezvous {
namespace {

LaserScan SingleBeam(double angle, float range, double range_max = 10.0) {
  LaserScan scan;
  scan.angle_min = angle;
  scan.angle_increment = 0.01;
  scan.range_max = range_max;
  scan.ranges = {range};
  return scan;
}

TEST_CASE("occupancy map: a beam marks the cells before its end free and the end occupied") {
  OccupancyMap map(OccupancyMapOptions{});
  const std::vector<CellClassChange> changes = map.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(0.0, 1.0f));
  // Cells 0..19 along +x are traversed, cell 20 (x in [1.0, 1.05)) holds the hit.
  for (int x = 0; x < 20; ++x) CHECK(map.ClassOf({x, 0}) == CellClass::kFree);
  CHECK(map.ClassOf({20, 0}) == CellClass::kOccupied);
  CHECK(map.ClassOf({21, 0}) == CellClass::kUnknown);
  CHECK(map.ClassOf({5, 1}) == CellClass::kUnknown);
  CHECK(changes.size() == 21u);
  CHECK(map.known_cell_count() == 21);
}

TEST_CASE("occupancy map: a line is clear unless a cell it holds occupied lies on it") {
  OccupancyMap map(OccupancyMapOptions{});
  map.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(0.0, 1.0f));  // Free to x = 1.0, occupied at [1.0, 1.05).
  CHECK(map.ClearLine({0.025, 0.025}, {0.9, 0.025}));
  CHECK_FALSE(map.ClearLine({0.025, 0.025}, {1.5, 0.025}));  // Through the wall cell.
  CHECK_FALSE(map.ClearLine({0.025, 0.025}, {1.025, 0.025}));  // Onto it.
  CHECK_FALSE(map.ClearLine({1.5, 0.025}, {0.025, 0.025}));  // Either way.
  CHECK(map.ClearLine({0.025, 0.025}, {0.025, 3.0}));  // Unknown cells do not block.
  CHECK(map.ClearLine({0.5, 0.025}, {0.5, 0.025}));
}

TEST_CASE("occupancy map: a beam with no return clears up to range_max and marks nothing occupied") {
  OccupancyMap map(OccupancyMapOptions{});
  map.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(M_PI / 2, 2.0f, 2.0));
  for (int y = 0; y < 40; ++y) CHECK(map.ClassOf({0, y}) == CellClass::kFree);
  CHECK(map.ClassOf({0, 40}) == CellClass::kUnknown);
}

TEST_CASE("occupancy map: repeated misses turn an occupied cell free and report the change once") {
  OccupancyMap map(OccupancyMapOptions{});
  map.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(0.0, 1.0f));
  REQUIRE(map.ClassOf({20, 0}) == CellClass::kOccupied);
  // Beams passing through the cell: 0.85 - 5 * 0.2 < 0 after the fifth miss.
  int flips = 0;
  for (int i = 0; i < 5; ++i) {
    for (const CellClassChange& change : map.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(0.0, 2.0f))) {
      if (change.cell == CellIndex{20, 0}) {
        CHECK(change.before == CellClass::kOccupied);
        CHECK(change.after == CellClass::kFree);
        ++flips;
      }
    }
  }
  CHECK(flips == 1);
  CHECK(map.ClassOf({20, 0}) == CellClass::kFree);
}

TEST_CASE("occupancy map: grows to negative cell coordinates and keeps what it knew") {
  OccupancyMap map(OccupancyMapOptions{});
  map.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(0.0, 1.0f));
  map.IntegrateScan({-30.0, -20.0, 0.0}, SingleBeam(M_PI, 1.01f));
  CHECK(map.ClassOf({20, 0}) == CellClass::kOccupied);
  CHECK(map.ClassOf(map.CellOf({-31.02, -20.0})) == CellClass::kOccupied);
  CHECK(map.ClassOf(map.CellOf({-30.5, -20.0})) == CellClass::kFree);
  CHECK(map.box().Contains(map.CellOf({-40.0, -30.0})));
}

// The box around the known cells, by looking at every cell.
CellBox KnownBoxByScan(const OccupancyMap& map) {
  int min_x = 1 << 30, min_y = 1 << 30, max_x = -(1 << 30), max_y = -(1 << 30);
  for (int flat = 0; flat < map.box().CellCount(); ++flat) {
    const CellIndex cell = map.box().Unflat(flat);
    if (map.ClassOf(cell) == CellClass::kUnknown) continue;
    min_x = std::min(min_x, cell.x), max_x = std::max(max_x, cell.x);
    min_y = std::min(min_y, cell.y), max_y = std::max(max_y, cell.y);
  }
  if (max_x < min_x) return {};
  return {{min_x, min_y}, max_x - min_x + 1, max_y - min_y + 1};
}

TEST_CASE("occupancy map: the known box follows every scan, merge and copy") {
  OccupancyMap map(OccupancyMapOptions{});
  CHECK(map.KnownBox().CellCount() == 0);
  for (const Pose2& pose : {Pose2{0.0, 0.0, 0.0}, Pose2{-3.0, 2.0, 1.0}, Pose2{4.0, -6.0, 2.5}}) {
    for (const double angle : {0.0, 1.3, -2.2, 3.0}) map.IntegrateScan(pose, SingleBeam(angle, 2.5f));
    CHECK(map.KnownBox() == KnownBoxByScan(map));
  }
  OccupancyMap other(OccupancyMapOptions{});
  other.IntegrateScan({1.0, 1.0, 0.0}, SingleBeam(0.5, 4.0f));
  map.MergeFrom(other, {10.0, -4.0, 0.7});
  CHECK(map.KnownBox() == KnownBoxByScan(map));
  CHECK(map.Cropped().KnownBox() == map.KnownBox());
  std::vector<float> log_odds(map.box().CellCount());
  std::vector<CellClass> classes(map.box().CellCount());
  for (int flat = 0; flat < map.box().CellCount(); ++flat) {
    log_odds[flat] = map.LogOddsOf(map.box().Unflat(flat));
    classes[flat] = map.ClassOf(map.box().Unflat(flat));
  }
  CHECK(OccupancyMap::FromCells(OccupancyMapOptions{}, map.box(), log_odds, classes).KnownBox() == map.KnownBox());
}

TEST_CASE("occupancy map: the free cells, row by row, are those a look at every cell finds, with tiles far apart") {
  OccupancyMap map(OccupancyMapOptions{});
  // Scans 30 m apart: the known box spans tiles nothing was written to.
  map.IntegrateScan({0.0, 0.0, 0.0}, SingleBeam(0.3, 2.0f));
  map.IntegrateScan({30.0, 25.0, 0.0}, SingleBeam(-2.0, 3.0f));
  std::vector<CellIndex> expected;
  const CellBox box = map.box();
  for (int y = box.min.y; y < box.min.y + box.height; ++y) {
    for (int x = box.min.x; x < box.min.x + box.width; ++x) {
      if (map.IsFree({x, y})) expected.push_back({x, y});
    }
  }
  CHECK(expected.size() > 80u);
  CHECK(map.FreeCells() == expected);
}

TEST_CASE("occupancy map: a cropped copy holds the same cells over the known box only") {
  OccupancyMap map(OccupancyMapOptions{});
  for (int i = 0; i < 12; ++i) map.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(0.0, 1.0f));  // Saturated free.
  map.IntegrateScan({-3.0, -2.0, 0.0}, SingleBeam(M_PI / 2, 0.5f));
  const OccupancyMap cropped = map.Cropped();
  CHECK(cropped.box() == map.KnownBox());
  CHECK(cropped.box().CellCount() < map.box().CellCount() / 10);
  CHECK(cropped.known_cell_count() == map.known_cell_count());
  int differences = 0;
  for (int flat = 0; flat < map.box().CellCount(); ++flat) {
    const CellIndex cell = map.box().Unflat(flat);
    differences += cropped.ClassOf(cell) != map.ClassOf(cell) || cropped.LogOddsOf(cell) != map.LogOddsOf(cell);
  }
  CHECK(differences == 0);
  // Saturation came along: the same scans change the same cells of both.
  OccupancyMap original = map, copy = cropped;
  for (const double angle : {0.0, 0.02, M_PI}) {
    const auto a = original.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(angle, 0.6f));
    const auto b = copy.IntegrateScan({0.025, 0.025, 0.0}, SingleBeam(angle, 0.6f));
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i) CHECK((a[i].cell == b[i].cell && a[i].after == b[i].after));
  }
  CHECK(OccupancyMap(OccupancyMapOptions{}).Cropped().box().CellCount() == 0);
}

TEST_CASE("occupancy map: storage reserved for scans from a rectangle does not grow, and maps the same") {
  OccupancyMap reserved(OccupancyMapOptions{}), grown(OccupancyMapOptions{});
  reserved.ReserveForScans({-5.0, -2.0}, {5.0, 3.0}, 10.0);
  const CellBox box = reserved.box();
  for (const Pose2& pose : {Pose2{-5.0, -2.0, 0.0}, Pose2{5.0, 3.0, 1.0}, Pose2{4.99, -1.99, 2.0}, Pose2{0.0, 0.0, -1.0}}) {
    for (const double angle : {0.0, 0.7, 2.4, -3.0}) {
      const auto a = reserved.IntegrateScan(pose, SingleBeam(angle, 9.5f));
      const auto b = grown.IntegrateScan(pose, SingleBeam(angle, 9.5f));
      REQUIRE(a.size() == b.size());
      for (size_t i = 0; i < a.size(); ++i) CHECK((a[i].cell == b[i].cell && a[i].after == b[i].after));
    }
  }
  CHECK(reserved.box() == box);
  CHECK(grown.box() != box);
  CHECK(reserved.known_cell_count() == grown.known_cell_count());
}

}  // namespace
}  // namespace rendezvous
