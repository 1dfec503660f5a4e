#include <doctest/doctest.h>

#include <cmath>

#include "agent/path_follower.h"

namespace rendezvous {
namespace {

PathFollower Along(std::vector<Point2> path) {
  PathFollower follower(PathFollowerOptions{0.3, 1.5, 0.25});
  follower.SetPath(std::move(path));
  return follower;
}

}  // namespace

TEST_CASE("path follower: no path, no command") {
  PathFollower follower(PathFollowerOptions{});
  const VelocityCommand command = follower.Command({0.0, 0.0, 0.0});
  CHECK(command.linear_mps == 0.0);
  CHECK(command.angular_rps == 0.0);
}

TEST_CASE("path follower: drives at full speed along a straight path it faces, and turns on the spot for one behind") {
  PathFollower ahead = Along({{0.0, 0.0}, {0.1, 0.0}, {0.2, 0.0}, {0.3, 0.0}, {0.4, 0.0}});
  VelocityCommand command = ahead.Command({0.0, 0.0, 0.0});
  CHECK(command.linear_mps == doctest::Approx(0.3));
  CHECK(command.angular_rps == doctest::Approx(0.0));
  // Facing away: turns at the limit (toward the shorter side) and does not drive.
  command = ahead.Command({0.0, 0.0, M_PI - 0.2});
  CHECK(command.linear_mps == 0.0);
  CHECK(std::abs(command.angular_rps) == doctest::Approx(1.5));
}

TEST_CASE("path follower: a path that doubles back is followed in order") {
  // Out along y = 0 and back along y = 0.1: from its start the robot is
  // nearer the end of the way back than to points ahead of it out.
  std::vector<Point2> path;
  for (int i = 0; i <= 20; ++i) path.push_back({0.1 * i, 0.0});
  for (int i = 20; i >= 0; --i) path.push_back({0.1 * i, 0.1});
  PathFollower follower = Along(path);
  follower.Command({0.0, 0.0, 0.0});
  CHECK(follower.index() == 0);
  // Half way out, the nearest point ahead is on the way out, not back.
  follower.Command({1.0, 0.0, 0.0});
  CHECK(follower.index() == 10);
  CHECK(follower.Command({1.0, 0.0, 0.0}).linear_mps > 0.25);
  // It never goes back to an earlier point.
  follower.Command({0.0, 0.0, 0.0});
  CHECK(follower.index() >= 10);
}

TEST_CASE("path follower: the last point reached, it stops") {
  PathFollower follower = Along({{0.0, 0.0}, {0.5, 0.0}});
  const VelocityCommand command = follower.Command({0.5, 0.01, 0.0});
  CHECK(command.linear_mps == 0.0);
  CHECK(command.angular_rps == 0.0);
}

}  // namespace rendezvous
