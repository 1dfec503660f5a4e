// Frontier detection after Yamauchi (1997), "A frontier-based approach for
// autonomous exploration": a frontier cell is a known free cell with an
// unknown 4-neighbour; frontiers are 8-connected groups of such cells.
// The set of frontier cells is maintained incrementally from the map's class
// changes, so each update costs in proportion to the newly seen area, and
// grouping costs in proportion to the number of frontier cells.
#pragma once

#include <cstdint>
#include <unordered_set>
#include <vector>

#include "agent/growable_grid.h"
#include "agent/occupancy_map.h"

namespace rendezvous {

struct Frontier {
  std::vector<CellIndex> cells;
  // Cell count times resolution, as explore_lite and the authors' code
  // measure it; a jagged edge at the lidar's range counts up to ~2x its arc.
  double length_m = 0.0;
  Point2 centroid = Point2::Zero();
};

class FrontierDetector {
 public:
  explicit FrontierDetector(const OccupancyMap& map);

  // Applies the changes returned by OccupancyMap::IntegrateScan.
  void Update(const std::vector<CellClassChange>& changes);

  // All frontiers at least `min_length_m` long, in a deterministic order.
  std::vector<Frontier> ExtractFrontiers(double min_length_m) const;

  bool IsFrontierCell(const CellIndex& cell) const;
  int frontier_cell_count() const { return static_cast<int>(frontier_cells_.size()); }

 private:
  static std::int64_t Key(const CellIndex& cell) {
    return (static_cast<std::int64_t>(cell.y) << 32) ^ static_cast<std::uint32_t>(cell.x);
  }
  static CellIndex FromKey(std::int64_t key) {
    return {static_cast<int>(static_cast<std::uint32_t>(key)), static_cast<int>(key >> 32)};
  }
  void Refresh(const CellIndex& cell);

  const OccupancyMap& map_;
  std::unordered_set<std::int64_t> frontier_cells_;
};

}  // namespace rendezvous
