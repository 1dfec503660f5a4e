#include "simulator/world/robot_motion.h"

#include <algorithm>
#include <cmath>

namespace rendezvous {

DiscFootprint::DiscFootprint(const GroundTruthMap& map, double radius_m)
    : map_(map), radius_m_(radius_m) {
  // Offsets of every cell whose square may intersect the disc, whatever the
  // centre's position inside its own cell.
  const double radius_cells = radius_m / map.limits().resolution;
  const int reach = static_cast<int>(std::ceil(radius_cells)) + 1;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const double gap_x = std::max(0.0, std::abs(dx) - 1.0), gap_y = std::max(0.0, std::abs(dy) - 1.0);
      if (std::hypot(gap_x, gap_y) < radius_cells) offsets_.push_back({dx, dy});
    }
  }
}

bool DiscFootprint::FitsAt(const Point2& position) const {
  const GridLimits& limits = map_.limits();
  const CellIndex center = limits.CellOf(position);
  const double radius_squared = radius_m_ * radius_m_;
  for (const CellIndex& offset : offsets_) {
    const CellIndex cell{center.x + offset.x, center.y + offset.y};
    if (map_.IsFree(cell)) continue;
    // Exact disc-square test for the candidate cell.
    const Point2 low = limits.origin + Point2(cell.x, cell.y) * limits.resolution;
    const double nearest_x = std::clamp(position.x(), low.x(), low.x() + limits.resolution);
    const double nearest_y = std::clamp(position.y(), low.y(), low.y() + limits.resolution);
    const double dx = position.x() - nearest_x, dy = position.y() - nearest_y;
    if (dx * dx + dy * dy < radius_squared) return false;
  }
  return true;
}

RobotMotion::RobotMotion(const GroundTruthMap& map, const RobotOptions& options)
    : options_(options), footprint_(map, options.radius_m) {}

bool RobotMotion::Step(const VelocityCommand& command, double dt_s, std::mt19937_64& rng,
                       Pose2* pose) const {
  std::normal_distribution<double> speed_noise(1.0, options_.speed_noise_fraction);
  std::normal_distribution<double> turn_noise(1.0, options_.turn_noise_fraction);
  const double speed =
      std::clamp(command.linear_mps, -options_.max_speed_mps, options_.max_speed_mps) * speed_noise(rng);
  const double turn_rate =
      std::clamp(command.angular_rps, -options_.max_turn_rate_rps, options_.max_turn_rate_rps) *
      turn_noise(rng);
  const double mid_heading = pose->theta + 0.5 * turn_rate * dt_s;
  const Point2 next = pose->position() + speed * dt_s * Point2(std::cos(mid_heading), std::sin(mid_heading));
  pose->theta = NormalizeAngle(pose->theta + turn_rate * dt_s);
  if (speed == 0.0) return true;
  if (!footprint_.FitsAt(next)) return false;
  pose->x = next.x();
  pose->y = next.y();
  return true;
}

}  // namespace rendezvous
