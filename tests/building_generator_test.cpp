#include "simulator/world/building_generator.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/input_error.h"
#include "simulator/world/map_description.h"

namespace rendezvous {
namespace {

constexpr std::uint64_t kSeeds[] = {1, 2, 42};

// 255 where `map` holds `value`; rows are grid rows.
cv::Mat CellMask(const GroundTruthMap& map, TerrainCell value) {
  const cv::Mat cells(map.cells.height(), map.cells.width(), CV_8UC1,
                      const_cast<TerrainCell*>(map.cells.cells().data()));
  return cells == static_cast<int>(value);
}

cv::Mat ErodeFree(const GroundTruthMap& map, double radius_m) {
  const int radius = static_cast<int>(std::lround(radius_m / map.limits().resolution));
  cv::Mat eroded;
  cv::erode(CellMask(map, TerrainCell::kFree), eroded,
            cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)),
            cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  return eroded;
}

int ComponentCount(const cv::Mat& mask, int connectivity) {
  cv::Mat labels;
  return cv::connectedComponents(mask, labels, connectivity) - 1;
}

// Loops in the corridor system, i.e. holes in it. Eroding by 0.6 m closes
// every door, and the corridor system is then the largest free component.
int CorridorLoops(const GroundTruthMap& map) {
  cv::Mat labels, stats, centroids;
  const int count =
      cv::connectedComponentsWithStats(ErodeFree(map, 0.6), labels, stats, centroids, 8);
  int largest = 1;
  for (int label = 2; label < count; ++label) {
    if (stats.at<int>(label, cv::CC_STAT_AREA) > stats.at<int>(largest, cv::CC_STAT_AREA)) {
      largest = label;
    }
  }
  // 4-connected pieces of the rest: the outside plus one per enclosed hole.
  const cv::Mat rest = labels != largest;
  return ComponentCount(rest, 4) - 1;
}

struct Expected {
  BuildingKind kind;
  int min_rooms, max_rooms;
  double min_footprint_m2, max_footprint_m2;
};

void CheckBuilding(const Expected& expected) {
  for (std::uint64_t seed : kSeeds) {
    CAPTURE(seed);
    const GeneratedBuilding building = GenerateBuilding(expected.kind, {0.05, seed});
    const MapDescription description = DescribeMap(building.map);
    CHECK(building.map.name == BuildingKindName(expected.kind));
    CHECK(building.room_count >= expected.min_rooms);
    CHECK(building.room_count <= expected.max_rooms);
    const double footprint = description.free_area_m2 + description.occupied_area_m2;
    CHECK(footprint >= expected.min_footprint_m2);
    CHECK(footprint <= expected.max_footprint_m2);
    CHECK(description.free_area_m2 > 0.75 * footprint);
    CHECK(description.free_components == 1);
    // Every door closes under the 0.6 m erosion and the corridors do not, so
    // each room is a region of its own and the corridor system one more.
    CHECK(description.regions == building.room_count + 1);
    // Every door lets a robot 0.7 m across through.
    CHECK(ComponentCount(ErodeFree(building.map, 0.35), 8) == 1);

    // Walls at least two cells thick keep free space away from the outside.
    cv::Mat near_free;
    cv::dilate(CellMask(building.map, TerrainCell::kFree), near_free,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
    CHECK(cv::countNonZero(near_free & CellMask(building.map, TerrainCell::kUnknown)) == 0);

    // About 1 m of unknown all round the building.
    const cv::Rect inside = cv::boundingRect(CellMask(building.map, TerrainCell::kUnknown) == 0);
    const double resolution = building.map.limits().resolution;
    for (int margin_cells : {inside.x, inside.y, building.map.cells.width() - inside.br().x,
                             building.map.cells.height() - inside.br().y}) {
      CHECK(margin_cells * resolution >= 0.85);
      CHECK(margin_cells * resolution <= 1.0);
    }
  }
}

TEST_CASE("building generator: ring has one free component and ~40 rooms") {
  CheckBuilding({BuildingKind::kRing, 36, 44, 3000.0, 3800.0});
}

TEST_CASE("building generator: office has one free component and ~40 rooms") {
  CheckBuilding({BuildingKind::kOffice, 36, 44, 1500.0, 2500.0});
}

TEST_CASE("building generator: campus-1 has one free component and ~100 rooms") {
  CheckBuilding({BuildingKind::kCampus1, 90, 110, 7500.0, 15000.0});
}

TEST_CASE("building generator: campus-2 has one free component and ~100 rooms") {
  CheckBuilding({BuildingKind::kCampus2, 90, 110, 7500.0, 15000.0});
}

TEST_CASE("building generator: corridors loop once in ring, six times in campus-1, never else") {
  for (std::uint64_t seed : kSeeds) {
    CAPTURE(seed);
    CHECK(CorridorLoops(GenerateBuilding(BuildingKind::kRing, {0.05, seed}).map) == 1);
    CHECK(CorridorLoops(GenerateBuilding(BuildingKind::kOffice, {0.05, seed}).map) == 0);
    CHECK(CorridorLoops(GenerateBuilding(BuildingKind::kCampus1, {0.05, seed}).map) == 6);
    CHECK(CorridorLoops(GenerateBuilding(BuildingKind::kCampus2, {0.05, seed}).map) == 0);
  }
}

TEST_CASE("building generator: campus-2 has courtyards, campus-1 fills its outline") {
  auto unknown_share_of_outline = [](BuildingKind kind) {
    const GroundTruthMap map = GenerateBuilding(kind, {}).map;
    const cv::Mat unknown = CellMask(map, TerrainCell::kUnknown);
    const cv::Rect outline = cv::boundingRect(unknown == 0);
    return static_cast<double>(cv::countNonZero(unknown(outline))) / outline.area();
  };
  CHECK(unknown_share_of_outline(BuildingKind::kCampus1) < 0.05);
  CHECK(unknown_share_of_outline(BuildingKind::kCampus2) > 0.25);
}

TEST_CASE("building generator: the same seed gives identical cells, another seed different ones") {
  for (BuildingKind kind : {BuildingKind::kRing, BuildingKind::kOffice, BuildingKind::kCampus1,
                            BuildingKind::kCampus2}) {
    CAPTURE(BuildingKindName(kind));
    const GeneratedBuilding first = GenerateBuilding(kind, {0.05, 7});
    const GeneratedBuilding again = GenerateBuilding(kind, {0.05, 7});
    const GeneratedBuilding other = GenerateBuilding(kind, {0.05, 8});
    CHECK(first.map.cells.width() == again.map.cells.width());
    CHECK(first.map.cells.height() == again.map.cells.height());
    CHECK(first.map.cells.cells() == again.map.cells.cells());
    CHECK(first.map.cells.cells() != other.map.cells.cells());
    CHECK(first.room_count == other.room_count);
  }
}

TEST_CASE("building generator: a coarser resolution keeps rooms and connectivity") {
  for (BuildingKind kind : {BuildingKind::kRing, BuildingKind::kCampus2}) {
    CAPTURE(BuildingKindName(kind));
    const GeneratedBuilding fine = GenerateBuilding(kind, {0.05, 3});
    const GeneratedBuilding coarse = GenerateBuilding(kind, {0.1, 3});
    const MapDescription description = DescribeMap(coarse.map);
    CHECK(coarse.room_count == fine.room_count);
    CHECK(description.free_components == 1);
    CHECK(description.regions == coarse.room_count + 1);
    CHECK(description.width_m == doctest::Approx(DescribeMap(fine.map).width_m).epsilon(0.01));
  }
}

TEST_CASE("building generator: rejects a resolution outside [0.01, 0.25] m") {
  CHECK_THROWS_AS(GenerateBuilding(BuildingKind::kRing, {0.0, 1}), InputError);
  CHECK_THROWS_AS(GenerateBuilding(BuildingKind::kRing, {0.5, 1}), InputError);
  CHECK_THROWS_AS(GenerateBuilding(BuildingKind::kRing, {std::nan(""), 1}), InputError);
}

TEST_CASE("building generator: kind names round-trip and unknown names are rejected") {
  for (BuildingKind kind : {BuildingKind::kRing, BuildingKind::kOffice, BuildingKind::kCampus1,
                            BuildingKind::kCampus2}) {
    CHECK(BuildingKindFromName(BuildingKindName(kind)) == kind);
  }
  CHECK(BuildingKindName(BuildingKind::kCampus1) == "campus-1");
  CHECK_FALSE(BuildingKindFromName("campus1").has_value());
  CHECK_FALSE(BuildingKindFromName("").has_value());
}

}  // namespace
}  // namespace rendezvous
