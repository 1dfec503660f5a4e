#include "simulator/world/lidar.h"

#include <cmath>
#include <limits>

#include "common/ray_traversal.h"

namespace rendezvous {

double CastRay(const GroundTruthMap& map, const Point2& origin, double angle, double max_range) {
  return TraverseRay(map.limits(), origin, angle, max_range,
                     [&map](const CellIndex& cell) { return map.IsFree(cell); });
}

bool HasLineOfSight(const GroundTruthMap& map, const Point2& from, const Point2& to) {
  const Point2 delta = to - from;
  const double distance = delta.norm();
  if (distance == 0.0) return map.IsFree(from);
  return CastRay(map, from, std::atan2(delta.y(), delta.x()), distance) >= distance;
}

namespace {

// A full turn of beams from -pi, without ranges.
LaserScan ScanGeometry(const LidarOptions& options) {
  LaserScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2.0 * M_PI / options.beam_count;
  scan.range_max = options.range_m;
  return scan;
}

}  // namespace

std::vector<double> CastBeams(const GroundTruthMap& map, const Pose2& pose, const LidarOptions& options) {
  const LaserScan geometry = ScanGeometry(options);
  std::vector<double> ranges(options.beam_count);
  for (int beam = 0; beam < options.beam_count; ++beam) {
    ranges[beam] = CastRay(map, pose.position(), pose.theta + geometry.AngleOf(beam), options.range_m);
  }
  return ranges;
}

LaserScan AddRangeNoise(const std::vector<double>& ranges, const LidarOptions& options, std::mt19937_64& rng) {
  LaserScan scan = ScanGeometry(options);
  scan.ranges.resize(ranges.size());
  std::normal_distribution<double> noise(0.0, options.range_noise_stddev_m);
  for (size_t beam = 0; beam < ranges.size(); ++beam) {
    const double range = ranges[beam];
    // A return keeps its noise but never reaches range_max, which means "no return".
    const double noisy = range < options.range_m
                             ? std::clamp(range + noise(rng), 0.0, std::nextafter(options.range_m, 0.0))
                             : options.range_m;
    scan.ranges[beam] = static_cast<float>(noisy);
  }
  return scan;
}

LaserScan SimulateScan(const GroundTruthMap& map, const Pose2& pose, const LidarOptions& options,
                       std::mt19937_64& rng) {
  return AddRangeNoise(CastBeams(map, pose, options), options, rng);
}

}  // namespace rendezvous
