// Follows a planned path with a pure-pursuit controller: the robot turns
// toward a point lookahead_m ahead of the path point nearest it and drives
// once roughly facing it. Plain values, no map: the explorer drives with it,
// and a deployment agent's control loop coasts on a copy of it while the
// agent merges a teammate's map (agent/agent_node.h).
#pragma once

#include <cstddef>
#include <vector>

#include "common/geometry.h"

namespace rendezvous {

struct PathFollowerOptions {
  double max_speed_mps = 0.3;
  double max_turn_rate_rps = 1.5;
  double lookahead_m = 0.25;  // Short: pure pursuit cuts corners by about this much.
};

class PathFollower {
 public:
  explicit PathFollower(const PathFollowerOptions& options) : options_(options) {}

  void SetPath(std::vector<Point2> path) {
    path_ = std::move(path);
    index_ = 0;
  }
  void Clear() { SetPath({}); }
  const std::vector<Point2>& path() const { return path_; }
  bool empty() const { return path_.empty(); }
  // The path point the robot was last nearest.
  std::size_t index() const { return index_; }

  // The command toward the path's lookahead point from `pose`; none for an
  // empty path. Advances to the path point nearest the robot, looking a
  // little ahead only, so a path that doubles back is followed in order.
  VelocityCommand Command(const Pose2& pose);
  // Turns toward `target` and drives once roughly facing it; none within 5 cm.
  VelocityCommand DriveToward(const Pose2& pose, const Point2& target) const;

 private:
  PathFollowerOptions options_;
  std::vector<Point2> path_;
  std::size_t index_ = 0;
};

}  // namespace rendezvous
