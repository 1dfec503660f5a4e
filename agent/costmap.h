// Where and at what cost the robot may drive on its own map, in the manner
// of ROS costmap_2d's inflation: a known free cell closer to an occupied cell
// than the robot's radius (inscribed) is forbidden; within the radius plus a
// safety margin it is allowed at a high cost (the robot may squeeze through a
// tight door or back away from a wall, but prefers not to); within the
// caution radius it costs a little extra, so paths keep to the middle of
// doors and corridors. Kept up to date incrementally from the occupancy map's
// class changes, so its cost follows the newly seen area, not the map size.
#pragma once

#include <cassert>
#include <cstdint>
#include <vector>

#include "agent/disc_rows.h"
#include "agent/growable_grid.h"
#include "agent/occupancy_map.h"

namespace rendezvous {

struct CostmapOptions {
  double robot_radius_m = 0.105;
  double inscribed_padding_m = 0.02;  // Added to the radius for the forbidden zone.
  double safety_margin_m = 0.1;       // Added to the radius for the costly zone.
  double margin_cost_factor = 10.0;   // Cost multiplier inside the margin.
  double caution_radius_m = 0.35;     // Cells this close to a wall cost extra...
  double caution_cost_factor = 2.0;   // ...this multiplier.
};

class Costmap {
 public:
  Costmap(const OccupancyMap& map, const CostmapOptions& options);

  // Applies the changes returned by OccupancyMap::IntegrateScan.
  void Update(const std::vector<CellClassChange>& changes);

  // Free and outside the inscribed zone: the robot fits here.
  bool IsTraversable(const CellIndex& cell) const {
    return box().Contains(cell) && IsTraversableAt(map_.FlatOf(cell));
  }
  // Traversable and outside the safety margin too: a good place for a goal.
  bool IsComfortable(const CellIndex& cell) const {
    return IsTraversable(cell) && !margin_.CoversAt(map_.FlatOf(cell));
  }
  // Not yet seen, outside the inscribed zone of what has been seen, and next
  // to a seen free cell: the gaps that beams leave between them, not the
  // wide unknown beyond the frontier.
  bool IsUnseenGap(const CellIndex& cell) const;
  // Not yet seen and outside the inscribed zone of what has been seen.
  bool IsClearUnknown(const CellIndex& cell) const {
    return !map_.IsKnown(cell) && !inscribed_.Covers(cell);
  }
  // Cost multiplier (>= 1) for moving through a traversable cell.
  double CostFactor(const CellIndex& cell) const {
    return box().Contains(cell) ? CostFactorAt(map_.FlatOf(cell)) : 1.0;
  }

  // The cells the costmap holds: after each Update, the map's box(). The
  // same queries by the map's index of a cell (OccupancyMap::FlatOf), for
  // loops that already hold the index.
  const CellBox& box() const { return inscribed_.box(); }
  bool IsTraversableAt(int flat) const {
    assert(box() == map_.box() && inscribed_.layout() == map_.layout());
    return map_.ClassAt(flat) == CellClass::kFree && !inscribed_.CoversAt(flat);
  }
  double CostFactorAt(int flat) const {
    if (margin_.CoversAt(flat)) return options_.margin_cost_factor;
    return caution_.CoversAt(flat) ? options_.caution_cost_factor : 1.0;
  }

  const OccupancyMap& map() const { return map_; }
  const CostmapOptions& options() const { return options_; }

 private:
  // The occupied cells within a zone's radius of each cell, counted so that
  // a cell turning free takes its disc back. A count never exceeds the
  // disc's cell count, so it takes one byte a cell when the disc has at most
  // 255 cells (the defaults at 0.05 m: 21, 49 and 145) and two otherwise.
  class Zone {
   public:
    explicit Zone(std::vector<DiscRow> disc);
    const std::vector<DiscRow>& disc() const { return disc_; }
    const CellBox& box() const { return wide_ ? wide_count_.box() : narrow_count_.box(); }
    const TileLayout& layout() const { return wide_ ? wide_count_.layout() : narrow_count_.layout(); }
    bool CoversAt(int flat) const { return wide_ ? wide_count_[flat] != 0 : narrow_count_[flat] != 0; }
    bool Covers(const CellIndex& cell) const { return box().Contains(cell) && CoversAt(layout().Flat(cell)); }
    // Grows over `box` in tiles `layout`, the map's, so that the map's
    // index of a cell is the zone's too.
    void Grow(const CellBox& box, const TileLayout& layout);
    // Adds `delta` to the counts of cells [x0, x1] of row y, all inside box().
    void AddToRow(int y, int x0, int x1, int delta);

   private:
    std::vector<DiscRow> disc_;
    bool wide_;
    GrowableGrid<std::uint8_t> narrow_count_;
    GrowableGrid<std::uint16_t> wide_count_;
  };
  void Stamp(const CellIndex& center, int delta);

  const OccupancyMap& map_;
  const CostmapOptions options_;
  Zone inscribed_, margin_, caution_;
};

}  // namespace rendezvous
