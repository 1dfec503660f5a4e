#include "simulator/lidar.h"

#include <cmath>
#include <limits>

namespace rendezvous {

double CastRay(const GroundTruthMap& map, const Point2& origin, double angle, double max_range) {
  const GridLimits& limits = map.limits();
  const double direction_x = std::cos(angle), direction_y = std::sin(angle);
  const Point2 start = (origin - limits.origin) / limits.resolution;  // In cell units.
  int x = static_cast<int>(std::floor(start.x())), y = static_cast<int>(std::floor(start.y()));
  const int step_x = direction_x > 0 ? 1 : -1, step_y = direction_y > 0 ? 1 : -1;
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const double delta_x = direction_x != 0 ? std::abs(1.0 / direction_x) : kInfinity;
  const double delta_y = direction_y != 0 ? std::abs(1.0 / direction_y) : kInfinity;
  double next_x = direction_x > 0 ? (x + 1 - start.x()) * delta_x
                                  : direction_x < 0 ? (start.x() - x) * delta_x : kInfinity;
  double next_y = direction_y > 0 ? (y + 1 - start.y()) * delta_y
                                  : direction_y < 0 ? (start.y() - y) * delta_y : kInfinity;
  const double max_cells = max_range / limits.resolution;
  double travelled = 0.0;
  while (travelled < max_cells) {
    if (!map.IsFree(CellIndex{x, y})) return std::min(travelled * limits.resolution, max_range);
    if (next_x < next_y) {
      travelled = next_x;
      next_x += delta_x;
      x += step_x;
    } else {
      travelled = next_y;
      next_y += delta_y;
      y += step_y;
    }
  }
  return max_range;
}

bool HasLineOfSight(const GroundTruthMap& map, const Point2& from, const Point2& to) {
  const Point2 delta = to - from;
  const double distance = delta.norm();
  if (distance == 0.0) return map.IsFree(from);
  return CastRay(map, from, std::atan2(delta.y(), delta.x()), distance) >= distance;
}

LaserScan SimulateScan(const GroundTruthMap& map, const Pose2& pose, const LidarOptions& options,
                       std::mt19937_64& rng) {
  LaserScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2.0 * M_PI / options.beam_count;
  scan.range_max = options.range_m;
  scan.ranges.resize(options.beam_count);
  std::normal_distribution<double> noise(0.0, options.range_noise_stddev_m);
  for (int beam = 0; beam < options.beam_count; ++beam) {
    const double range = CastRay(map, pose.position(), pose.theta + scan.AngleOf(beam), options.range_m);
    // A return keeps its noise but never reaches range_max, which means "no return".
    const double noisy = range < options.range_m
                             ? std::clamp(range + noise(rng), 0.0, std::nextafter(options.range_m, 0.0))
                             : options.range_m;
    scan.ranges[beam] = static_cast<float>(noisy);
  }
  return scan;
}

}  // namespace rendezvous
