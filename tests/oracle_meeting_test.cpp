#include <doctest/doctest.h>

#include <cmath>
#include <queue>

#include "simulator/experiment/episode.h"
#include "simulator/experiment/oracle_meeting.h"
#include "simulator/experiment/run_config.h"
#include "simulator/world/map_io.h"
#include "simulator/world/robot_motion.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

TEST_CASE("oracle meeting: two robots in a straight corridor meet halfway") {
  const GroundTruthMap corridor = testing::WorldFromText({"######################",
                                                          "#....................#",
                                                          "#....................#",
                                                          "######################"},
                                                         0.5);
  const std::optional<OracleMeeting> meeting = ComputeOracleMeeting(corridor, {{1.0, 1.0}, {9.0, 1.0}}, 0.105, 0.3);
  REQUIRE(meeting);
  CHECK(meeting->time_s == doctest::Approx(4.0 / 0.3).epsilon(0.02));
  CHECK(meeting->place.x() == doctest::Approx(5.0).epsilon(0.02));
}

TEST_CASE("oracle meeting: with four robots the place halves the two outermost robots' gap") {
  // The searches stop at the first place every robot has reached: robots 1
  // and 2, close to robot 0, reach x = 5 long before robots 0 and 3 do.
  const GroundTruthMap corridor = testing::WorldFromText({"######################",
                                                          "#....................#",
                                                          "#....................#",
                                                          "######################"},
                                                         0.5);
  const std::optional<OracleMeeting> meeting =
      ComputeOracleMeeting(corridor, {{1.0, 1.0}, {2.0, 1.0}, {3.0, 1.0}, {9.0, 1.0}}, 0.105, 0.3);
  REQUIRE(meeting);
  CHECK(meeting->time_s == doctest::Approx(4.0 / 0.3).epsilon(0.02));
  CHECK(meeting->place.x() == doctest::Approx(5.0).epsilon(0.02));
  // One robot is already at the meeting place.
  const std::optional<OracleMeeting> alone = ComputeOracleMeeting(corridor, {{4.0, 1.0}}, 0.105, 0.3);
  REQUIRE(alone);
  CHECK(alone->time_s == 0.0);
}

TEST_CASE("oracle meeting: the slowest robot's detour around a wall sets the time") {
  // Robot 1 must go round the wall (through the gap at the bottom).
  const GroundTruthMap world = testing::WorldFromText({"##########",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "#........#",
                                                       "##########"},
                                                      0.5);
  const std::optional<OracleMeeting> meeting = ComputeOracleMeeting(world, {{1.0, 2.25}, {3.5, 2.25}}, 0.105, 0.3);
  REQUIRE(meeting);
  // Straight-line separation 2.5 m; around the wall's end (y = 1.0) it is longer.
  CHECK(meeting->time_s > 1.25 / 0.3);
  CHECK(meeting->time_s < 4.0 / 0.3);
}

TEST_CASE("oracle meeting: robots in sealed rooms cannot meet") {
  const GroundTruthMap world = testing::WorldFromText({"##########",
                                                       "#...#....#",
                                                       "#...#....#",
                                                       "##########"},
                                                      0.5);
  CHECK_FALSE(ComputeOracleMeeting(world, {{1.0, 1.0}, {3.5, 1.0}}, 0.105, 0.3));
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {

// The definition, searched the plain way: every robot's complete Dijkstra
// (8-connected over the cells its disc fits on, no corner cutting), then the
// fitting cell whose farthest robot is nearest (ties: the lowest index).
std::optional<std::pair<double, Point2>> Reference(const GroundTruthMap& map, const std::vector<Point2>& starts) {
  const GridLimits& limits = map.limits();
  const DiscFootprint disc(map, 0.105);
  std::vector<std::uint8_t> fits(limits.CellCount());
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    const CellIndex cell = limits.Unflat(flat);
    fits[flat] = map.IsFree(cell) && disc.FitsAt(limits.CenterOf(cell));
  }
  const auto fit = [&](const CellIndex& c) { return limits.Contains(c) && fits[limits.Flat(c)]; };
  std::vector<float> longest(limits.CellCount(), 0.0f);
  std::vector<int> reached(limits.CellCount(), 0);
  for (const Point2& start : starts) {
    std::vector<float> length(limits.CellCount(), INFINITY);
    using Entry = std::pair<float, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    const int first = limits.Flat(limits.CellOf(start));
    length[first] = 0.0f;
    open.push({0.0f, first});
    while (!open.empty()) {
      const auto [cost, flat] = open.top();
      open.pop();
      if (cost > length[flat]) continue;
      longest[flat] = std::max(longest[flat], cost);
      ++reached[flat];
      const CellIndex cell = limits.Unflat(flat);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const CellIndex next{cell.x + dx, cell.y + dy};
          if ((dx == 0 && dy == 0) || !fit(next)) continue;
          if (dx != 0 && dy != 0 && (!fit({cell.x + dx, cell.y}) || !fit({cell.x, cell.y + dy}))) continue;
          const float step = static_cast<float>(dx != 0 && dy != 0 ? std::sqrt(2.0) * limits.resolution : limits.resolution);
          if (cost + step >= length[limits.Flat(next)]) continue;
          length[limits.Flat(next)] = cost + step;
          open.push({cost + step, limits.Flat(next)});
        }
      }
    }
  }
  std::optional<std::pair<float, int>> best;
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    if (reached[flat] == static_cast<int>(starts.size()) && fits[flat] && (!best || longest[flat] < best->first)) {
      best = {{longest[flat], flat}};
    }
  }
  if (!best) return std::nullopt;
  return {{best->first / 0.3, limits.CenterOf(limits.Unflat(best->second))}};
}

TEST_CASE("oracle meeting: the definition's answer, on a small world and on a big map on any thread count") {
  const GroundTruthMap small = testing::LoopCorridor();
  const std::vector<Point2> few = {{1.0, 1.0}, {4.0, 1.0}, {1.5, 3.5}};
  const auto expected_small = Reference(small, few);
  REQUIRE(expected_small);
  const std::optional<OracleMeeting> got_small = ComputeOracleMeeting(small, few, 0.105, 0.3);
  REQUIRE(got_small);
  CHECK(got_small->time_s == expected_small->first);
  CHECK(got_small->place == expected_small->second);

  // The Ring map (1.4M cells): its searches are bounded from a coarse first guess.
  const GroundTruthMap ring = LoadRosMap(RENDEZVOUS_SOURCE_DIR "/maps/ring.yaml");
  RunConfig config = ParseRunConfig({{"map", "ring"}, {"robots", 6}, {"seed", 4}}, "test");
  std::vector<Point2> starts;
  for (const Pose2& pose : StartPosesOf(config, ring)) starts.push_back(pose.position());
  const auto expected = Reference(ring, starts);
  REQUIRE(expected);
  WorkerPool two(2);
  for (WorkerPool* pool : {static_cast<WorkerPool*>(nullptr), &two}) {
    const std::optional<OracleMeeting> got = ComputeOracleMeeting(ring, starts, 0.105, 0.3, pool);
    REQUIRE(got);
    CHECK(got->time_s == expected->first);
    CHECK(got->place == expected->second);
  }
}

}  // namespace
}  // namespace rendezvous
