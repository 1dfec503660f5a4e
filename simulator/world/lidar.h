// A simulated 2D lidar: rays cast through the ground-truth grid (every
// non-free cell blocks), with Gaussian range noise.
#pragma once

#include <random>
#include <vector>

#include "agent/laser_scan.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

struct LidarOptions {
  double range_m = 10.0;
  int beam_count = 360;
  double range_noise_stddev_m = 0.01;
};

// Distance from `origin` along `angle` to the first blocking cell, capped at
// `max_range` (exact cell-boundary traversal, Amanatides & Woo 1987).
double CastRay(const GroundTruthMap& map, const Point2& origin, double angle, double max_range);

// Whether the straight segment between two points crosses only free cells.
bool HasLineOfSight(const GroundTruthMap& map, const Point2& from, const Point2& to);

// A scan from `pose`: the noise-free ranges (CastBeams: pure, so scans of
// several robots can be cast at once) with noise drawn from `rng`
// (AddRangeNoise, beam by beam: the draws' order is the scan's).
LaserScan SimulateScan(const GroundTruthMap& map, const Pose2& pose, const LidarOptions& options,
                       std::mt19937_64& rng);
std::vector<double> CastBeams(const GroundTruthMap& map, const Pose2& pose, const LidarOptions& options);
LaserScan AddRangeNoise(const std::vector<double>& ranges, const LidarOptions& options, std::mt19937_64& rng);

}  // namespace rendezvous
