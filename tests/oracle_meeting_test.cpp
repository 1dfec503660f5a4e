#include <doctest/doctest.h>

#include "simulator/experiment/oracle_meeting.h"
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
