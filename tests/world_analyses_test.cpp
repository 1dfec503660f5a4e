// Tests for the one-off analyses a campaign's runs share
// (simulator/experiment/world_analyses.h): each answer is the one the plain function
// gives, and it is computed once per free space or set of starts.
#include "simulator/experiment/world_analyses.h"

#include <doctest/doctest.h>

#include <vector>

#include "simulator/experiment/batch_run.h"
#include "simulator/experiment/run_config.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

TEST_CASE("world analyses: the explorable area is the plain one, its lattice part shared by the starts of one room") {
  // Two sealed 5 x 5 m rooms: A has x in [0.5, 5.5], B x in [6.0, 11.0].
  const GroundTruthMap map = testing::TwoClosedRooms();
  const ExplorableAreaOptions options;
  WorldAnalyses analyses;
  const auto check = [&](const Point2& start, int regions) {
    CAPTURE(start.x());
    CAPTURE(start.y());
    const std::vector<std::uint8_t> shared = analyses.ExplorableCells(map, start, options);
    CHECK(shared == ExplorableCells(map, start, options));
    CHECK(analyses.regions_computed() == regions);
    return shared;
  };
  const std::vector<std::uint8_t> a = check({2.0, 2.0}, 1);
  check({4.3, 4.6}, 1);  // Room A again: found.
  const std::vector<std::uint8_t> b = check({8.0, 3.0}, 2);
  CHECK(a != b);
  check({10.2, 1.1}, 2);
  // A start the robot does not fit on (0.1 m from a wall, radius 0.105 m)
  // is computed afresh and not shared.
  check({0.6, 3.0}, 2);
}

TEST_CASE("world analyses: what the lidar sees from the start itself is added to the shared part") {
  // Through a 0.1 m gap the robot cannot pass, each position sees its own
  // fan of the other room; the start's is not the lattice's.
  const GroundTruthMap map = testing::TwoRoomsWithGap(2);
  const ExplorableAreaOptions options;
  const Point2 start{4.2, 2.8};
  REQUIRE(ExplorableCells(map, start, options) != ExplorableFromLattice(map, start, options).explorable);
  WorldAnalyses analyses;
  analyses.ExplorableCells(map, {2.0, 2.0}, options);
  CHECK(analyses.ExplorableCells(map, start, options) == ExplorableCells(map, start, options));
  CHECK(analyses.regions_computed() == 1);
  // Other options are another analysis.
  ExplorableAreaOptions short_range;
  short_range.lidar.range_m = 2.0;
  CHECK(analyses.ExplorableCells(map, {2.0, 2.0}, short_range) == ExplorableCells(map, {2.0, 2.0}, short_range));
  CHECK(analyses.regions_computed() == 2);
}

TEST_CASE("world analyses: the oracle meeting is the plain one, computed once per set of starts") {
  const GroundTruthMap map = testing::FourRoomBuilding();
  WorldAnalyses analyses;
  const std::vector<Point2> starts{{2.5, 2.5}, {15.5, 12.5}};
  const std::optional<OracleMeeting> expected = ComputeOracleMeeting(map, starts, 0.105, 0.3);
  REQUIRE(expected);
  for (int call = 0; call < 2; ++call) {
    const std::optional<OracleMeeting> shared = analyses.Oracle(map, starts, 0.105, 0.3);
    REQUIRE(shared);
    CHECK(shared->time_s == expected->time_s);
    CHECK(shared->place == expected->place);
    CHECK(analyses.oracles_computed() == 1);
  }
  // Other starts, or another speed, are computed.
  const std::vector<Point2> other{{2.5, 2.5}, {15.5, 2.5}};
  CHECK(analyses.Oracle(map, other, 0.105, 0.3)->time_s == ComputeOracleMeeting(map, other, 0.105, 0.3)->time_s);
  CHECK(analyses.Oracle(map, starts, 0.105, 0.6)->time_s == doctest::Approx(expected->time_s / 2));
  CHECK(analyses.oracles_computed() == 3);
}

TEST_CASE("world analyses: a team run that shares them has the outcome of one that does not") {
  const GroundTruthMap map = testing::FourRoomBuilding();
  WorldAnalyses analyses;
  for (const char* method : {"fbr", "fbe"}) {  // FBE after FBR: the same starts, found.
    CAPTURE(method);
    const RunConfig config =
        ParseRunConfig({{"robots", 2}, {"method", method}, {"seed", 3}, {"time_limit_s", 120}}, "test");
    nlohmann::json plain = ResultJson(config, "inline", RunBatch(config, map));
    nlohmann::json shared =
        ResultJson(config, "inline", RunBatch(config, map, BatchOptions{nullptr, nullptr, 60.0, std::nullopt, &analyses}));
    for (nlohmann::json* result : {&plain, &shared}) {
      result->erase("wall_time_s");
      result->erase("real_time_factor");
    }
    CHECK(shared == plain);
    CHECK(shared.at("oracle_time_s").is_number());
  }
  CHECK(analyses.regions_computed() == 1);
  CHECK(analyses.oracles_computed() == 1);
}

}  // namespace
}  // namespace rendezvous
