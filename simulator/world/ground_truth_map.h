// The building as the simulator knows it: every cell free, occupied or
// unknown. Unknown cells are not traversable and block the lidar like walls.
#pragma once

#include <cstdint>
#include <string>

#include "common/grid.h"

namespace rendezvous {

enum class TerrainCell : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

struct GroundTruthMap {
  Grid<TerrainCell> cells;
  std::string name;  // For reports: the shipped map's name or the YAML path.

  const GridLimits& limits() const { return cells.limits(); }
  bool IsFree(const CellIndex& cell) const {
    return cells.limits().Contains(cell) && cells.at(cell) == TerrainCell::kFree;
  }
  bool IsFree(const Point2& point) const { return IsFree(limits().CellOf(point)); }
};

}  // namespace rendezvous
