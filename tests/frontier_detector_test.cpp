#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "agent/frontier_detector.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

// A closed corridor 9 m long with 2 m of free width. The lidar's reach, not
// the walls, limits what one scan sees: frontiers form where the range ends.
GroundTruthMap Corridor() {
  return testing::WorldFromText({"####################",
                                 "#..................#",
                                 "#..................#",
                                 "#..................#",
                                 "#..................#",
                                 "####################"},
                                0.5);
}

struct MappedWorld {
  OccupancyMap map{OccupancyMapOptions{}};
  FrontierDetector detector{map};
};

void ScanFrom(const GroundTruthMap& world, const Pose2& pose, double range, MappedWorld* mapped) {
  std::mt19937_64 rng(1);
  LidarOptions options;
  options.range_m = range;
  options.range_noise_stddev_m = 0.0;
  options.beam_count = 720;
  mapped->detector.Update(mapped->map.IntegrateScan(pose, SimulateScan(world, pose, options, rng)));
}

TEST_CASE("frontier detector: a scan down a corridor leaves one frontier across it at the range limit") {
  const GroundTruthMap world = Corridor();
  MappedWorld mapped;
  ScanFrom(world, {1.0, 1.5, 0.0}, 3.0, &mapped);
  const std::vector<Frontier> frontiers = mapped.detector.ExtractFrontiers(1.0);
  REQUIRE(frontiers.size() == 1u);
  // The arc of radius 3 m across the 2 m corridor is 2.04 m long; the cell
  // count of its jagged edge over-counts it, as in explore_lite.
  CHECK(frontiers[0].length_m > 1.8);
  CHECK(frontiers[0].length_m < 5.0);
  CHECK(frontiers[0].centroid.x() == doctest::Approx(3.8).epsilon(0.05));
  CHECK(frontiers[0].centroid.y() == doctest::Approx(1.5).epsilon(0.1));
}

TEST_CASE("frontier length: extent caps the cell count by the bounding box diagonal") {
  const double resolution = 0.05;
  std::vector<CellIndex> line, rays;
  for (int x = 0; x < 40; ++x) line.push_back({x, 7});
  // Ten parallel rays of free cells, unknown cells between them.
  for (int y = 0; y < 20; y += 2) {
    for (int x = 0; x < 40; ++x) rays.push_back({x, y});
  }
  CHECK(MakeFrontier(line, resolution, FrontierLength::kCells).length_m == doctest::Approx(2.0));
  CHECK(MakeFrontier(line, resolution, FrontierLength::kExtent).length_m == doctest::Approx(2.0));
  CHECK(MakeFrontier(rays, resolution, FrontierLength::kCells).length_m == doctest::Approx(20.0));
  CHECK(MakeFrontier(rays, resolution, FrontierLength::kExtent).length_m ==
        doctest::Approx(std::hypot(40.0, 19.0) * resolution));
  // The centroid does not depend on the length measure.
  const Frontier cells = MakeFrontier(rays, resolution, FrontierLength::kCells);
  const Frontier extent = MakeFrontier(rays, resolution, FrontierLength::kExtent);
  CHECK((cells.centroid - extent.centroid).norm() == doctest::Approx(0.0));
  CHECK(cells.cells == extent.cells);
}

TEST_CASE("frontier detector: far from the robot the lidar's rays leave an area of frontier cells, which extent measures by its size") {
  // A 30 m square hall: beyond about 2.9 m from the robot, 360 beams are
  // further apart than a 5 cm cell, so every free cell out there has an
  // unknown neighbour.
  std::vector<std::string> rows(62, "#" + std::string(60, '.') + "#");
  rows.front() = rows.back() = std::string(62, '#');
  const GroundTruthMap world = testing::WorldFromText(rows, 0.5);
  MappedWorld mapped;
  std::mt19937_64 rng(1);
  LidarOptions options;
  options.range_m = 10.0;
  options.range_noise_stddev_m = 0.0;
  options.beam_count = 360;
  const Pose2 pose{15.5, 15.5, 0.0};
  mapped.detector.Update(mapped.map.IntegrateScan(pose, SimulateScan(world, pose, options, rng)));
  const auto longest = [&](FrontierLength length) {
    double best = 0.0;
    for (const Frontier& frontier : mapped.detector.ExtractFrontiers(1.0, length)) best = std::max(best, frontier.length_m);
    return best;
  };
  const double by_cells = longest(FrontierLength::kCells), by_extent = longest(FrontierLength::kExtent);
  CAPTURE(by_cells);
  CAPTURE(by_extent);
  CHECK(by_cells > 200.0);  // Hundreds of metres of "frontier" inside a 20 m disc.
  CHECK(by_extent > 10.0);
  CHECK(by_extent <= std::hypot(20.2, 20.2));
}

TEST_CASE("frontier detector: frontiers shorter than the minimum length are dropped") {
  const GroundTruthMap world = Corridor();
  MappedWorld mapped;
  ScanFrom(world, {1.0, 1.5, 0.0}, 3.0, &mapped);
  REQUIRE(mapped.detector.ExtractFrontiers(1.0).size() == 1u);
  CHECK(mapped.detector.ExtractFrontiers(6.0).empty());
}

TEST_CASE("frontier detector: seeing the rest of the corridor removes the old frontier") {
  const GroundTruthMap world = Corridor();
  MappedWorld mapped;
  ScanFrom(world, {1.0, 1.5, 0.0}, 3.0, &mapped);
  ScanFrom(world, {3.5, 1.5, 0.0}, 3.0, &mapped);
  const std::vector<Frontier> moved = mapped.detector.ExtractFrontiers(1.0);
  REQUIRE(moved.size() == 1u);
  CHECK(moved[0].centroid.x() == doctest::Approx(6.3).epsilon(0.05));
  ScanFrom(world, {8.0, 1.5, 0.0}, 10.0, &mapped);
  CHECK(mapped.detector.ExtractFrontiers(1.0).empty());
}

TEST_CASE("frontier detector: incremental cells equal a full rescan of the map") {
  const GroundTruthMap world = Corridor();
  MappedWorld mapped;
  ScanFrom(world, {1.0, 1.5, 0.3}, 2.0, &mapped);
  ScanFrom(world, {2.5, 1.0, 0.0}, 3.0, &mapped);
  ScanFrom(world, {4.0, 2.0, 0.0}, 10.0, &mapped);
  int rescanned = 0;
  const CellBox& box = mapped.map.box();
  for (int flat = 0; flat < box.CellCount(); ++flat) rescanned += mapped.detector.IsFrontierCell(box.Unflat(flat));
  CHECK(rescanned == mapped.detector.frontier_cell_count());
}

TEST_CASE("frontier detector: FrontiersOf a map finds what the incremental detector found") {
  const GroundTruthMap world = Corridor();
  MappedWorld mapped;
  ScanFrom(world, {1.0, 1.5, 0.3}, 2.0, &mapped);
  const std::vector<Frontier> incremental = mapped.detector.ExtractFrontiers(0.5);
  const std::vector<Frontier> whole = FrontiersOf(mapped.map, 0.5);
  REQUIRE(whole.size() == incremental.size());
  REQUIRE_FALSE(whole.empty());
  for (size_t i = 0; i < whole.size(); ++i) {
    CHECK(whole[i].cells.size() == incremental[i].cells.size());
    CHECK((whole[i].centroid - incremental[i].centroid).norm() < 1e-9);
  }
}

TEST_CASE("frontier detector: extractions between scans give, cell for cell, what a detector fed the whole map gives") {
  // Each extraction sorts only the cells listed since the last one and merges
  // them into the rest: the order must be that of a full sort every time.
  const GroundTruthMap world = testing::FourRoomBuilding();
  MappedWorld mapped;
  int compared = 0;
  for (const Pose2& pose : {Pose2{2.0, 2.0, 0.0}, Pose2{3.0, 2.5, 1.0}, Pose2{7.0, 2.0, 2.0}, Pose2{2.5, 6.5, -1.0},
                            Pose2{7.5, 7.0, 0.5}, Pose2{5.0, 4.5, 3.0}}) {
    if (!world.IsFree(pose.position())) continue;
    ScanFrom(world, pose, 3.0, &mapped);
    const std::vector<Frontier> incremental = mapped.detector.ExtractFrontiers(0.2);
    const std::vector<Frontier> whole = FrontiersOf(mapped.map, 0.2);
    REQUIRE(incremental.size() == whole.size());
    for (size_t i = 0; i < whole.size(); ++i) CHECK(incremental[i].cells == whole[i].cells);
    ++compared;
  }
  CHECK(compared >= 4);
}

}  // namespace
}  // namespace rendezvous
