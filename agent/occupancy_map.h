// The robot's own occupancy grid, in the frame of its start pose, built from
// lidar scans by log-odds ray updates (Thrun, Burgard, Fox: Probabilistic
// Robotics, ch. 9). A cell is unknown until a beam has touched it; after that
// it is occupied while its log-odds is positive and free otherwise.
#pragma once

#include <cstdint>
#include <vector>

#include "agent/growable_grid.h"
#include "agent/laser_scan.h"
#include "common/geometry.h"

namespace rendezvous {

enum class CellClass : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct OccupancyMapOptions {
  double resolution_m = 0.05;
  float log_odds_hit = 0.85f;
  // Misses weigh less than hits: a beam grazing a wall cell must not clear it.
  float log_odds_miss = -0.2f;
  float log_odds_min = -2.0f;
  float log_odds_max = 3.5f;
};

// A cell whose class changed in one update.
struct CellClassChange {
  CellIndex cell;
  CellClass before;
  CellClass after;
};

class OccupancyMap {
 public:
  explicit OccupancyMap(const OccupancyMapOptions& options);

  // Traces every beam of `scan` taken at `sensor_pose` (in this map's frame):
  // cells along a beam get a miss, the end cell of a return gets a hit.
  // Returns the cells whose class changed, each once.
  std::vector<CellClassChange> IntegrateScan(const Pose2& sensor_pose, const LaserScan& scan);

  CellClass ClassOf(const CellIndex& cell) const { return classes_.Get(cell); }
  bool IsFree(const CellIndex& cell) const { return ClassOf(cell) == CellClass::kFree; }
  bool IsKnown(const CellIndex& cell) const { return ClassOf(cell) != CellClass::kUnknown; }

  CellIndex CellOf(const Point2& point) const;
  Point2 CenterOf(const CellIndex& cell) const;
  double resolution() const { return options_.resolution_m; }
  const OccupancyMapOptions& options() const { return options_; }
  // The cells the map has storage for; everything outside is unknown.
  const CellBox& box() const { return classes_.box(); }
  // Cells of any class but unknown.
  int known_cell_count() const { return known_cell_count_; }

 private:
  void EnsureContains(const CellBox& box);
  void Update(const CellIndex& cell, float delta, std::vector<CellClassChange>* changes);

  const OccupancyMapOptions options_;
  GrowableGrid<float> log_odds_;
  GrowableGrid<CellClass> classes_;
  int known_cell_count_ = 0;
};

}  // namespace rendezvous
