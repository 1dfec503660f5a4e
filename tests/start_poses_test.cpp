// Tests for choosing start poses: random starts respect clearance, separation
// and line of sight and stay in the largest free component; explicit starts
// are checked; impossible requests fail with an InputError naming the key.
#include "simulator/world/start_poses.h"

#include <doctest/doctest.h>

#include <random>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "simulator/world/lidar.h"
#include "simulator/world/map_description.h"
#include "simulator/world/robot_motion.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

constexpr double kRobotRadius = 0.105;

GroundTruthMap Building() { return testing::FourRoomBuilding(); }

// A 7 x 3 m room and, sealed off beside it, a 3 x 3 m pocket (x in [9, 12]).
GroundTruthMap RoomWithPocket() {
  return testing::WorldFromText({"#############",
                                 "#.......#...#",
                                 "#.......#...#",
                                 "#.......#...#",
                                 "#############"},
                                1.0, 0.1);
}

std::string ErrorOf(const GroundTruthMap& map, int robots, const StartOptions& options) {
  std::mt19937_64 rng(1);
  try {
    ChooseStartPoses(map, robots, options, kRobotRadius, rng, "test.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_CASE("start poses: random starts are clear of walls, apart and out of each other's sight") {
  const GroundTruthMap map = Building();
  StartOptions options;
  options.min_separation_m = 5.0;
  options.min_clearance_m = 0.35;
  options.out_of_sight = true;
  const DiscFootprint clearance(map, options.min_clearance_m);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    std::mt19937_64 rng(seed);
    const std::vector<Pose2> starts = ChooseStartPoses(map, 3, options, kRobotRadius, rng, "test.json");
    REQUIRE(starts.size() == 3u);
    for (size_t i = 0; i < starts.size(); ++i) {
      CAPTURE(i);
      CHECK(map.IsFree(starts[i].position()));
      CHECK(clearance.FitsAt(starts[i].position()));
      CHECK(starts[i].theta >= -M_PI);
      CHECK(starts[i].theta <= M_PI);
      for (size_t j = i + 1; j < starts.size(); ++j) {
        CAPTURE(j);
        CHECK((starts[i].position() - starts[j].position()).norm() >= options.min_separation_m);
        CHECK_FALSE(HasLineOfSight(map, starts[i].position(), starts[j].position()));
      }
    }
  }
}

TEST_CASE("start poses: random starts may see each other when out_of_sight is off") {
  // One open 7 x 3 m room: two robots 1 m apart always see each other, so a
  // placement exists only when line of sight is allowed.
  const GroundTruthMap map = testing::WorldFromText({"#########",
                                                     "#.......#",
                                                     "#.......#",
                                                     "#.......#",
                                                     "#########"},
                                                    1.0, 0.1);
  StartOptions options;
  options.min_separation_m = 1.0;
  options.out_of_sight = false;
  std::mt19937_64 rng(3);
  const std::vector<Pose2> starts = ChooseStartPoses(map, 2, options, kRobotRadius, rng, "test.json");
  REQUIRE(starts.size() == 2u);
  CHECK((starts[0].position() - starts[1].position()).norm() >= 1.0);
  CHECK(HasLineOfSight(map, starts[0].position(), starts[1].position()));

  options.out_of_sight = true;
  CHECK(Contains(ErrorOf(map, 2, options), "key 'robots'"));
}

TEST_CASE("start poses: random starts all lie in the largest free component, never in a sealed pocket") {
  const GroundTruthMap map = RoomWithPocket();
  int component_count = 0;
  const std::vector<int> labels = LabelFreeComponents(map, &component_count);
  REQUIRE(component_count == 2);
  const int room_label = labels[map.limits().Flat(map.limits().CellOf({4.0, 2.5}))];
  const int pocket_label = labels[map.limits().Flat(map.limits().CellOf({10.5, 2.5}))];
  REQUIRE(room_label != pocket_label);

  StartOptions options;
  options.min_separation_m = 0.0;
  options.out_of_sight = false;
  // The pocket holds 30% of the free cells: 40 starts drawn from all free
  // space would land there at least once with probability 1 - 0.7^40.
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    CAPTURE(seed);
    std::mt19937_64 rng(seed);
    for (const Pose2& start : ChooseStartPoses(map, 4, options, kRobotRadius, rng, "test.json")) {
      CAPTURE(start.x);
      CAPTURE(start.y);
      CHECK(start.x < 8.0);
      CHECK(labels[map.limits().Flat(map.limits().CellOf(start.position()))] == room_label);
    }
  }
}

TEST_CASE("start poses: the same rng seed gives the same poses, another seed other poses") {
  const GroundTruthMap map = Building();
  StartOptions options;
  options.min_separation_m = 5.0;
  std::mt19937_64 first_rng(42), second_rng(42), other_rng(43);
  const std::vector<Pose2> first = ChooseStartPoses(map, 3, options, kRobotRadius, first_rng, "test.json");
  const std::vector<Pose2> second = ChooseStartPoses(map, 3, options, kRobotRadius, second_rng, "test.json");
  const std::vector<Pose2> other = ChooseStartPoses(map, 3, options, kRobotRadius, other_rng, "test.json");
  REQUIRE(first.size() == 3u);
  REQUIRE(second.size() == 3u);
  bool all_same_as_other = true;
  for (size_t i = 0; i < first.size(); ++i) {
    CHECK(first[i].x == second[i].x);
    CHECK(first[i].y == second[i].y);
    CHECK(first[i].theta == second[i].theta);
    all_same_as_other = all_same_as_other && first[i].x == other[i].x && first[i].y == other[i].y;
  }
  CHECK_FALSE(all_same_as_other);
}

TEST_CASE("start poses: valid explicit poses are returned unchanged") {
  const GroundTruthMap map = RoomWithPocket();
  StartOptions options;
  options.poses = {{2.0, 2.0, 0.5}, {6.0, 2.5, -1.0}};
  std::mt19937_64 rng(1);
  const std::vector<Pose2> starts = ChooseStartPoses(map, 2, options, kRobotRadius, rng, "test.json");
  REQUIRE(starts.size() == 2u);
  CHECK(starts[0].x == 2.0);
  CHECK(starts[0].y == 2.0);
  CHECK(starts[0].theta == 0.5);
  CHECK(starts[1].x == 6.0);
  CHECK(starts[1].y == 2.5);
  CHECK(starts[1].theta == -1.0);
}

TEST_CASE("start poses: an explicit pose inside or touching a wall is an InputError naming starts.poses[0]") {
  const GroundTruthMap map = RoomWithPocket();
  StartOptions options;
  options.poses = {{0.5, 0.5, 0.0}};  // In the outer wall.
  std::string error = ErrorOf(map, 1, options);
  CHECK(Contains(error, "test.json"));
  CHECK(Contains(error, "starts.poses[0]"));
  CHECK(Contains(error, "[0.5, 0.5, 0]"));
  CHECK(Contains(error, "not free space"));

  options.poses = {{1.05, 2.0, 0.0}};  // A free cell, but the disc overlaps the wall at x < 1.
  error = ErrorOf(map, 1, options);
  CHECK(Contains(error, "starts.poses[0]"));
  CHECK(Contains(error, "not free space"));

  options.poses = {{-3.0, 2.0, 0.0}};  // Off the map.
  CHECK(Contains(ErrorOf(map, 1, options), "starts.poses[0]"));
}

TEST_CASE("start poses: explicit poses in two disconnected components are an InputError 'not connected'") {
  const GroundTruthMap map = RoomWithPocket();
  StartOptions options;
  options.poses = {{3.0, 2.0, 0.0}, {10.5, 2.5, 0.0}};
  const std::string error = ErrorOf(map, 2, options);
  CHECK(Contains(error, "test.json"));
  CHECK(Contains(error, "starts.poses[1]"));
  CHECK(Contains(error, "not connected"));
}

TEST_CASE("start poses: an impossible separation is an InputError naming 'robots' and the count") {
  const GroundTruthMap map = RoomWithPocket();
  StartOptions options;
  options.min_separation_m = 50.0;
  options.out_of_sight = false;
  const std::string error = ErrorOf(map, 2, options);
  CHECK(Contains(error, "test.json"));
  CHECK(Contains(error, "key 'robots'"));
  CHECK(Contains(error, "value 2"));
  CHECK(Contains(error, "cannot place"));
}

}  // namespace
}  // namespace rendezvous
