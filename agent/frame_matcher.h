// Correcting the transform into a teammate's frame by matching what the
// teammate saw against this robot's map: correlative matching (Olson, "Real-time
// correlative scan matching", ICRA 2009, at one resolution). The meeting's
// relative-pose measurement is off by a small rotation (0.02 rad by default),
// and a rotation moves cells far from where the robots met by metres (1 m at
// 50 m): a follower's scans drawn through it paint walls across doors of the
// leader's map. Matching near where the robots are now keeps that error from
// growing as the cluster travels.
#pragma once

#include <optional>
#include <vector>

#include "agent/laser_scan.h"
#include "agent/occupancy_map.h"
#include "common/geometry.h"

namespace rendezvous {

struct FrameMatchOptions {
  double search_m = 0.3;           // Translations tried, each way, in steps of one map cell.
  double search_rad = 0.04;        // Rotations tried, each way, about the points' centroid.
  double step_rad = 0.005;
  int min_points = 40;             // Fewer (open space) say too little to match.
  double min_hit_fraction = 0.5;   // Of the points on or beside an occupied cell at the best transform.
  // The best transform must lay this many more of the points on the walls
  // than the guess does: where the guess is as good (along a bare
  // corridor, or already right) noise would only make it wander.
  double min_gain = 0.05;
};

struct FrameMatch {
  Pose2 transform;             // The points' frame into the map's frame.
  double hit_fraction = 0.0;   // At `transform`.
  double guess_hit_fraction = 0.0;
};

// The transform within the search window around `guess` that lays `points`
// (in their own frame) best onto `map`'s occupied cells: a point on an
// occupied cell scores 2, beside one (4-neighbour) 1. Ties go to the
// transform nearest the guess. Nothing when there are too few points, when
// the best transform still leaves too many of them off the walls (the map
// does not know that place, or the points are not from it), or when it is
// not clearly better than the guess.
std::optional<FrameMatch> MatchPoints(const OccupancyMap& map, const std::vector<Point2>& points, const Pose2& guess,
                                      const FrameMatchOptions& options);

// The end points of every `stride`-th beam that returned, in the robot's frame.
std::vector<Point2> ScanReturns(const LaserScan& scan, int stride);

// Centres of `map`'s occupied cells within `radius_m` of `center`, every
// k-th in scan order so that at most `max_points` remain.
std::vector<Point2> OccupiedCellsNear(const OccupancyMap& map, const Point2& center, double radius_m, int max_points);

}  // namespace rendezvous
