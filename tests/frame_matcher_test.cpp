#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

#include "agent/frame_matcher.h"
#include "agent/occupancy_map.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

// A 12 x 8 m room with an inner wall stub and a pillar: enough structure
// to pin down both translation and rotation.
GroundTruthMap Room() {
  return testing::WorldFromText({"########################",
                                 "#......................#",
                                 "#......................#",
                                 "#.......#..............#",
                                 "#.......#.......##.....#",
                                 "#.......#.......##.....#",
                                 "#.......#..............#",
                                 "#.......#..............#",
                                 "#......................#",
                                 "#......................#",
                                 "#...........#######....#",
                                 "#......................#",
                                 "#......................#",
                                 "#......................#",
                                 "#......................#",
                                 "########################"},
                                0.5);
}

// This robot's map, kept in `frame` (its start pose in the world).
OccupancyMap MapOf(const GroundTruthMap& world, const Pose2& frame, const std::vector<Pose2>& poses) {
  OccupancyMap map(OccupancyMapOptions{});
  std::mt19937_64 rng(3);
  for (const Pose2& pose : poses) map.IntegrateScan(frame.inverse() * pose, SimulateScan(world, pose, LidarOptions{}, rng));
  return map;
}

double HeadingError(const Pose2& a, const Pose2& b) { return std::abs(NormalizeAngle(a.theta - b.theta)); }

TEST_CASE("frame matcher: a scan seen through a transform off by 0.2 m and 0.03 rad is put back within a cell") {
  const GroundTruthMap world = Room();
  const Pose2 frame{1.0, 1.0, 0.4};
  // The map's robot drove past where the scan is taken (a leader just ahead of its follower).
  const OccupancyMap map = MapOf(world, frame, {{3.0, 3.0, 0.0}, {7.6, 4.3, 1.5}, {9.0, 5.5, 2.0}});
  std::mt19937_64 rng(9);
  const Pose2 sensor{7.0, 4.0, 0.7};
  const std::vector<Point2> points = ScanReturns(SimulateScan(world, sensor, LidarOptions{}, rng), 2);
  REQUIRE(points.size() > 100u);
  const Pose2 truth = frame.inverse() * sensor;  // The scan's frame in the map's.
  const Pose2 guess = truth * Pose2{0.15, -0.13, 0.03};

  const std::optional<FrameMatch> match = MatchPoints(map, points, guess, FrameMatchOptions{});
  REQUIRE(match);
  CHECK((match->transform.position() - truth.position()).norm() < 0.08);
  CHECK(HeadingError(match->transform, truth) <= 0.0051);
  CHECK(match->hit_fraction > 0.9);
  CHECK(match->guess_hit_fraction < match->hit_fraction);
  // From the truth nothing is clearly better: no match, so the caller keeps
  // what it has. Two cells off is corrected.
  CHECK_FALSE(MatchPoints(map, points, truth, FrameMatchOptions{}));
  const std::optional<FrameMatch> near = MatchPoints(map, points, truth * Pose2{0.1, 0.0, 0.0}, FrameMatchOptions{});
  REQUIRE(near);
  CHECK((near->transform.position() - truth.position()).norm() < 0.08);
}

TEST_CASE("frame matcher: a teammate's map cells near a meeting recover the teammate's frame") {
  const GroundTruthMap world = Room();
  const Pose2 frame_a{1.0, 1.0, 0.4}, frame_b{10.0, 6.0, -2.5};
  const OccupancyMap a = MapOf(world, frame_a, {{3.0, 3.0, 0.0}, {9.0, 5.5, 2.0}, {6.0, 1.5, -1.0}});
  const OccupancyMap b = MapOf(world, frame_b, {{10.0, 6.0, -2.5}, {7.5, 6.5, 1.0}});
  const Pose2 b_in_a = frame_a.inverse() * frame_b;
  // Met near (8, 5): b's occupied cells around there, in b's frame.
  const std::vector<Point2> cells = OccupiedCellsNear(b, frame_b.inverse() * Point2(8.0, 5.0), 6.0, 500);
  REQUIRE(cells.size() > 100u);
  CHECK(cells.size() <= 500u);
  const std::optional<FrameMatch> match = MatchPoints(a, cells, b_in_a * Pose2{-0.2, 0.1, -0.025}, FrameMatchOptions{});
  REQUIRE(match);
  // The transform maps b's frame into a's: check it where they met.
  const Point2 meeting_in_b = frame_b.inverse() * Point2(8.0, 5.0);
  CHECK((match->transform * meeting_in_b - b_in_a * meeting_in_b).norm() < 0.08);
  CHECK(HeadingError(match->transform, b_in_a) <= 0.0051);
}

TEST_CASE("frame matcher: too few points, or points from another place, give no match") {
  const GroundTruthMap world = Room();
  const OccupancyMap map = MapOf(world, Pose2{}, {{3.0, 3.0, 0.0}, {9.0, 5.5, 2.0}});
  std::vector<Point2> few = {{1.0, 0.0}, {0.0, 1.0}, {-1.0, 0.0}};
  CHECK_FALSE(MatchPoints(map, few, Pose2{3.0, 3.0, 0.0}, FrameMatchOptions{}));
  // A ring of points 1.3 m around the robot in open floor: no wall there.
  std::vector<Point2> ring;
  for (int i = 0; i < 100; ++i) ring.emplace_back(1.3 * std::cos(i * 0.0628), 1.3 * std::sin(i * 0.0628));
  CHECK_FALSE(MatchPoints(map, ring, Pose2{5.0, 3.5, 0.0}, FrameMatchOptions{}));
}

TEST_CASE("frame matcher: scan returns skip beams that saw nothing, and cells near a point are thinned") {
  LaserScan scan;
  scan.angle_min = 0.0;
  scan.angle_increment = M_PI / 2.0;
  scan.range_max = 5.0;
  scan.ranges = {1.0f, 5.0f, 2.0f, 3.0f};
  const std::vector<Point2> points = ScanReturns(scan, 1);
  REQUIRE(points.size() == 3u);
  CHECK(points[0].x() == doctest::Approx(1.0));
  CHECK(points[1].x() == doctest::Approx(-2.0));
  CHECK(points[2].y() == doctest::Approx(-3.0));
  CHECK(ScanReturns(scan, 2).size() == 2u);  // Beams 0 and 2.

  const OccupancyMap map = MapOf(Room(), Pose2{}, {{3.0, 3.0, 0.0}});
  const std::vector<Point2> all = OccupiedCellsNear(map, {3.0, 3.0}, 3.0, 0);
  const std::vector<Point2> thinned = OccupiedCellsNear(map, {3.0, 3.0}, 3.0, 50);
  REQUIRE(all.size() > 50u);
  CHECK(thinned.size() <= 50u);
  CHECK(thinned.size() >= 25u);
  for (const Point2& point : all) CHECK((point - Point2(3.0, 3.0)).norm() <= 3.0);
}

}  // namespace
}  // namespace rendezvous
