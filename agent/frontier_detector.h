// Frontier detection after Yamauchi (1997), "A frontier-based approach for
// autonomous exploration": a frontier cell is a known free cell with an
// unknown 4-neighbour; frontiers are 8-connected groups of such cells.
// The set of frontier cells is maintained incrementally from the map's class
// changes, so each update costs in proportion to the newly seen area, and
// grouping costs in proportion to the number of frontier cells.
#pragma once

#include <cstdint>
#include <vector>

#include "agent/growable_grid.h"
#include "agent/occupancy_map.h"

namespace rendezvous {

// How a frontier's length is measured.
enum class FrontierLength {
  // Cell count times resolution, as explore_lite and the authors' code
  // measure it; a jagged edge at the lidar's range counts up to ~2x its arc.
  kCells,
  // The cell count capped by the diagonal of the cells' bounding box. A line
  // measures as with kCells; an area seen only from afar, rays of free cells
  // with unknown ones between them (every free cell there is a frontier
  // cell), measures as its diagonal, not as the sum of its rays.
  kExtent,
};

struct Frontier {
  std::vector<CellIndex> cells;
  double length_m = 0.0;  // As FrontierLength says.
  Point2 centroid = Point2::Zero();
};

// A frontier over `cells` (any order) of a map with the given resolution:
// its length and centroid, measured the same way for real and virtual ones.
Frontier MakeFrontier(std::vector<CellIndex> cells, double resolution_m,
                      FrontierLength length = FrontierLength::kCells);

// The frontiers of a whole map, as a detector fed every cell would give them.
std::vector<Frontier> FrontiersOf(const OccupancyMap& map, double min_length_m,
                                  FrontierLength length = FrontierLength::kCells);

class FrontierDetector {
 public:
  explicit FrontierDetector(const OccupancyMap& map);

  // Applies the changes returned by OccupancyMap::IntegrateScan.
  void Update(const std::vector<CellClassChange>& changes);

  // All frontiers of at least `min_length_m` cell count times resolution
  // (whatever `length` measures), in a deterministic order.
  // Not const: it compacts the cell list.
  std::vector<Frontier> ExtractFrontiers(double min_length_m, FrontierLength length = FrontierLength::kCells);

  // Whether `cell` is a frontier cell by definition (from the map, not the cache).
  bool IsFrontierCell(const CellIndex& cell) const;
  int frontier_cell_count() const { return frontier_cell_count_; }

 private:
  void Refresh(const CellIndex& cell);

  const OccupancyMap& map_;
  // Per cell: kFrontier when it is a frontier cell, kListed when it is in
  // listed_, a superset of the frontier cells compacted on extraction.
  static constexpr std::uint8_t kFrontier = 1, kListed = 2;
  GrowableGrid<std::uint8_t> flags_;
  std::vector<CellIndex> listed_;
  size_t sorted_count_ = 0;  // listed_'s first cells, in row order as of the last extraction.
  int frontier_cell_count_ = 0;
};

}  // namespace rendezvous
