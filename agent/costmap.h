// Where the robot may drive on its own map: known free cells farther than its
// radius (plus a margin) from any occupied cell. Cells near walls carry an
// extra cost so paths keep to the middle of doors and corridors. Kept up to
// date incrementally from the occupancy map's class changes, so its cost
// follows the newly seen area rather than the map size.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "agent/growable_grid.h"
#include "agent/occupancy_map.h"

namespace rendezvous {

struct CostmapOptions {
  double robot_radius_m = 0.105;
  double safety_margin_m = 0.05;  // Added to the radius for the lethal zone.
  double caution_radius_m = 0.35; // Cells this close to a wall cost extra.
  double caution_cost = 3.0;      // Extra cost per metre in the caution zone.
};

class Costmap {
 public:
  Costmap(const OccupancyMap& map, const CostmapOptions& options);

  // Applies the changes returned by OccupancyMap::IntegrateScan.
  void Update(const std::vector<CellClassChange>& changes);

  // Free and clear of the lethal zone.
  bool IsTraversable(const CellIndex& cell) const {
    return map_.IsFree(cell) && lethal_count_.Get(cell) == 0;
  }
  // Not yet seen, clear of the lethal zone of what has been seen, and next
  // to a seen free cell: the gaps that beams leave between them, not the
  // wide unknown beyond the frontier.
  bool IsUnseenGap(const CellIndex& cell) const;
  // Free but inside the lethal zone: the robot may only drive out of it.
  bool IsFreeButLethal(const CellIndex& cell) const {
    return map_.IsFree(cell) && lethal_count_.Get(cell) > 0;
  }
  // Cost multiplier (>= 1) for moving through a traversable cell.
  double CostFactor(const CellIndex& cell) const {
    return caution_count_.Get(cell) > 0 ? 1.0 + options_.caution_cost : 1.0;
  }

  const OccupancyMap& map() const { return map_; }
  const CostmapOptions& options() const { return options_; }

 private:
  void Stamp(const CellIndex& center, int delta);

  const OccupancyMap& map_;
  const CostmapOptions options_;
  std::vector<CellIndex> lethal_disc_;   // Offsets within the lethal radius.
  std::vector<CellIndex> caution_disc_;  // Offsets within the caution radius.
  GrowableGrid<std::uint16_t> lethal_count_;   // Occupied cells within the lethal radius.
  GrowableGrid<std::uint16_t> caution_count_;  // Occupied cells within the caution radius.
};

}  // namespace rendezvous

namespace rendezvous {

// The traversable cell nearest to `cell` within `radius_cells` (Euclidean,
// ties broken by scan order), if any.
std::optional<CellIndex> NearestTraversable(const Costmap& costmap, const CellIndex& cell,
                                            int radius_cells);

}  // namespace rendezvous
