// Planar rigid transforms and points: the value types every module shares.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace rendezvous {

using Point2 = Eigen::Vector2d;

// Wraps an angle to (-pi, pi].
inline double NormalizeAngle(double angle) {
  angle = std::fmod(angle + M_PI, 2.0 * M_PI);
  if (angle <= 0.0) angle += 2.0 * M_PI;
  return angle - M_PI;
}

// A pose in SE(2): position (x, y) in metres and heading theta in radians.
// Also used as the transform that maps points from the pose's frame into its
// parent frame.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Point2 position() const { return {x, y}; }

  // Maps a point given in this pose's frame into the parent frame.
  Point2 operator*(const Point2& local) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * local.x() - s * local.y(), y + s * local.x() + c * local.y()};
  }
  // Composition: (a * b) maps b's frame into a's parent.
  Pose2 operator*(const Pose2& other) const {
    const Point2 p = *this * other.position();
    return {p.x(), p.y(), NormalizeAngle(theta + other.theta)};
  }
  Pose2 inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, NormalizeAngle(-theta)};
  }
};

// Differential-drive command (ROS geometry_msgs/Twist, planar part).
struct VelocityCommand {
  double linear_mps = 0.0;
  double angular_rps = 0.0;
};

}  // namespace rendezvous
