// How much of the building the robots know: the fraction of ground-truth free
// cells that some robot's map has observed. Robot maps live in their own
// frames; the tracker keeps a world-frame bitmap and updates it only around
// newly observed robot cells, so its cost follows the explored area.
#pragma once

#include <cstdint>
#include <vector>

#include "agent/occupancy_map.h"
#include "simulator/world/ground_truth_map.h"

namespace rendezvous {

class CoverageTracker {
 public:
  // `explorable` (per cell, see ExplorableCells) may be empty: then the
  // explorable figures equal the plain ones.
  CoverageTracker(const GroundTruthMap& map, std::vector<std::uint8_t> explorable);

  // Records what `robot_map` (whose frame is `map_frame_in_world`) newly knows,
  // given the class changes its last update returned.
  void Update(const OccupancyMap& robot_map, const Pose2& map_frame_in_world,
              const std::vector<CellClassChange>& changes);

  double coverage() const { return free_cells_ > 0 ? static_cast<double>(known_free_cells_) / free_cells_ : 0.0; }
  double known_free_area_m2() const { return known_free_cells_ * map_.limits().CellArea(); }
  double free_area_m2() const { return free_cells_ * map_.limits().CellArea(); }
  double explorable_coverage() const {
    return explorable_cells_ > 0 ? static_cast<double>(known_explorable_cells_) / explorable_cells_ : 0.0;
  }
  double explorable_area_m2() const { return explorable_cells_ * map_.limits().CellArea(); }

 private:
  const GroundTruthMap& map_;
  std::vector<std::uint8_t> known_;  // Per world cell.
  std::vector<std::uint8_t> explorable_;
  long free_cells_ = 0;
  long known_free_cells_ = 0;
  long explorable_cells_ = 0;
  long known_explorable_cells_ = 0;
};

}  // namespace rendezvous
