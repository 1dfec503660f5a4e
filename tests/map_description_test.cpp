#include "simulator/world/map_description.h"

#include <doctest/doctest.h>

namespace rendezvous {
namespace {

void Fill(GroundTruthMap& map, int x0, int y0, int x1, int y1, TerrainCell value) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) map.cells.at(x, y) = value;
  }
}

// 6.75 x 4 m at 0.05 m: two 3 x 3 m rooms side by side behind a 0.25 m wall,
// joined by a 1 m door if `door`, under a 0.5 m strip of unknown.
GroundTruthMap TwoRooms(bool door) {
  GridLimits limits;
  limits.resolution = 0.05;
  limits.width = 135;
  limits.height = 80;
  GroundTruthMap map;
  map.cells = Grid<TerrainCell>(limits, TerrainCell::kOccupied);
  Fill(map, 0, 70, 135, 80, TerrainCell::kUnknown);
  Fill(map, 5, 5, 65, 65, TerrainCell::kFree);
  Fill(map, 70, 5, 130, 65, TerrainCell::kFree);
  if (door) Fill(map, 65, 25, 70, 45, TerrainCell::kFree);
  return map;
}

TEST_CASE("map description: two rooms joined by a door are one component and two regions") {
  const MapDescription description = DescribeMap(TwoRooms(true));
  CHECK(description.width_cells == 135);
  CHECK(description.height_cells == 80);
  CHECK(description.resolution_m == doctest::Approx(0.05));
  CHECK(description.width_m == doctest::Approx(6.75));
  CHECK(description.height_m == doctest::Approx(4.0));
  CHECK(description.free_area_m2 == doctest::Approx(18.25));
  CHECK(description.unknown_area_m2 == doctest::Approx(3.375));
  CHECK(description.occupied_area_m2 == doctest::Approx(27.0 - 18.25 - 3.375));
  CHECK(description.free_components == 1);
  CHECK(description.largest_component_area_m2 == doctest::Approx(18.25));
  CHECK(description.regions == 2);
}

TEST_CASE("map description: two rooms without a door are two components") {
  const MapDescription description = DescribeMap(TwoRooms(false));
  CHECK(description.free_area_m2 == doctest::Approx(18.0));
  CHECK(description.free_components == 2);
  CHECK(description.largest_component_area_m2 == doctest::Approx(9.0));
  CHECK(description.regions == 2);
}

TEST_CASE("map description: a region must keep 1 m^2 after the erosion") {
  GroundTruthMap map = TwoRooms(false);
  // Shrinks the right room to 1.5 x 1.5 m: 0.09 m^2 survive the erosion.
  Fill(map, 70, 5, 130, 65, TerrainCell::kOccupied);
  Fill(map, 70, 5, 100, 35, TerrainCell::kFree);
  const MapDescription description = DescribeMap(map);
  CHECK(description.free_components == 2);
  CHECK(description.regions == 1);
}

TEST_CASE("map description: free components label free cells and only them") {
  for (bool door : {true, false}) {
    CAPTURE(door);
    const GroundTruthMap map = TwoRooms(door);
    int count = 0;
    const std::vector<int> labels = LabelFreeComponents(map, &count);
    CHECK(count == (door ? 1 : 2));
    REQUIRE(labels.size() == static_cast<std::size_t>(map.limits().CellCount()));
    const GridLimits& limits = map.limits();
    const int left = labels[limits.Flat({10, 10})];
    const int right = labels[limits.Flat({120, 60})];
    CHECK(left >= 0);
    CHECK(right >= 0);
    CHECK(right < count);
    CHECK((left == right) == door);
    CHECK(labels[limits.Flat({67, 10})] == -1);  // Wall.
    CHECK(labels[limits.Flat({67, 75})] == -1);  // Unknown.
    int mislabelled = 0;
    for (int index = 0; index < limits.CellCount(); ++index) {
      if ((labels[index] >= 0) != map.IsFree(limits.Unflat(index))) ++mislabelled;
    }
    CHECK(mislabelled == 0);
  }
  CHECK(LabelFreeComponents(TwoRooms(true), nullptr).size() == 135u * 80u);
}

TEST_CASE("map description: an empty grid has no area and no components") {
  const GroundTruthMap empty;
  const MapDescription description = DescribeMap(empty);
  CHECK(description.width_cells == 0);
  CHECK(description.free_area_m2 == 0.0);
  CHECK(description.free_components == 0);
  CHECK(description.regions == 0);
  int count = -1;
  CHECK(LabelFreeComponents(empty, &count).empty());
  CHECK(count == 0);
}

TEST_CASE("map description: JSON keys are the field names") {
  const nlohmann::json json = ToJson(DescribeMap(TwoRooms(true)));
  CHECK(json.size() == 12);
  CHECK(json.at("free_border_cells") == 0);
  CHECK(json.at("width_cells") == 135);
  CHECK(json.at("height_cells") == 80);
  CHECK(json.at("resolution_m").get<double>() == doctest::Approx(0.05));
  CHECK(json.at("width_m").get<double>() == doctest::Approx(6.75));
  CHECK(json.at("height_m").get<double>() == doctest::Approx(4.0));
  CHECK(json.at("free_area_m2").get<double>() == doctest::Approx(18.25));
  CHECK(json.at("occupied_area_m2").get<double>() == doctest::Approx(5.375));
  CHECK(json.at("unknown_area_m2").get<double>() == doctest::Approx(3.375));
  CHECK(json.at("free_components") == 1);
  CHECK(json.at("largest_component_area_m2").get<double>() == doctest::Approx(18.25));
  CHECK(json.at("regions") == 2);
}

}  // namespace
}  // namespace rendezvous
