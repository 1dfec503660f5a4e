#include "agent/path_follower.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rendezvous {

VelocityCommand PathFollower::Command(const Pose2& pose) {
  if (path_.empty()) return {};
  const Point2 position = pose.position();
  std::size_t nearest = index_;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = index_; i < path_.size() && i < index_ + 40; ++i) {
    const double distance = (path_[i] - position).norm();
    if (distance < nearest_distance) {
      nearest_distance = distance;
      nearest = i;
    }
  }
  index_ = nearest;
  std::size_t target = index_;
  while (target + 1 < path_.size() && (path_[target] - position).norm() < options_.lookahead_m) ++target;
  return DriveToward(pose, path_[target]);
}

VelocityCommand PathFollower::DriveToward(const Pose2& pose, const Point2& target) const {
  const Point2 delta = target - pose.position();
  if (delta.norm() < 0.05) return {};
  const double heading_error = NormalizeAngle(std::atan2(delta.y(), delta.x()) - pose.theta);
  constexpr double kTurnInPlace = 0.8;  // Radians; beyond this the robot turns on the spot.
  VelocityCommand command;
  command.angular_rps = std::clamp(2.0 * heading_error, -options_.max_turn_rate_rps, options_.max_turn_rate_rps);
  command.linear_mps = options_.max_speed_mps * std::max(0.0, 1.0 - std::abs(heading_error) / kTurnInPlace);
  return command;
}

}  // namespace rendezvous
