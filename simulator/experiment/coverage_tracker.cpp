#include "simulator/experiment/coverage_tracker.h"

namespace rendezvous {

CoverageTracker::CoverageTracker(const GroundTruthMap& map, std::vector<std::uint8_t> explorable)
    : map_(map), known_(map.limits().CellCount(), 0), explorable_(std::move(explorable)) {
  const std::vector<TerrainCell>& cells = map.cells.cells();
  if (explorable_.empty()) explorable_.assign(cells.size(), 1);
  for (size_t flat = 0; flat < cells.size(); ++flat) {
    if (cells[flat] != TerrainCell::kFree) continue;
    ++free_cells_;
    explorable_cells_ += explorable_[flat];
  }
}

void CoverageTracker::Update(const OccupancyMap& robot_map, const Pose2& map_frame_in_world,
                             const std::vector<CellClassChange>& changes) {
  const GridLimits& limits = map_.limits();
  const Pose2 world_to_map = map_frame_in_world.inverse();
  for (const CellClassChange& change : changes) {
    if (change.before != CellClass::kUnknown) continue;
    // Frames differ by a rotation, so a world cell whose centre falls in this
    // robot cell lies within one cell of the robot cell centre's image.
    const CellIndex center = limits.CellOf(map_frame_in_world * robot_map.CenterOf(change.cell));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex cell{center.x + dx, center.y + dy};
        if (!limits.Contains(cell)) continue;
        const int flat = limits.Flat(cell);
        if (known_[flat] || map_.cells.at(cell) != TerrainCell::kFree) continue;
        if (!robot_map.IsKnown(robot_map.CellOf(world_to_map * limits.CenterOf(cell)))) continue;
        known_[flat] = 1;
        ++known_free_cells_;
        known_explorable_cells_ += explorable_[flat];
      }
    }
  }
}

}  // namespace rendezvous
