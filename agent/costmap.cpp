#include "agent/costmap.h"

#include <cmath>

namespace rendezvous {
namespace {

std::vector<CellIndex> DiscOffsets(double radius_m, double resolution_m) {
  const int reach = static_cast<int>(std::ceil(radius_m / resolution_m));
  const double limit = radius_m / resolution_m;
  std::vector<CellIndex> offsets;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      if (std::hypot(dx, dy) <= limit) offsets.push_back({dx, dy});
    }
  }
  return offsets;
}

}  // namespace

Costmap::Costmap(const OccupancyMap& map, const CostmapOptions& options) : map_(map), options_(options) {
  inscribed_.disc = DiscOffsets(options.robot_radius_m + options.inscribed_padding_m, map.resolution());
  margin_.disc = DiscOffsets(options.robot_radius_m + options.safety_margin_m, map.resolution());
  caution_.disc = DiscOffsets(options.caution_radius_m, map.resolution());
}

bool Costmap::IsUnseenGap(const CellIndex& cell) const {
  if (map_.IsKnown(cell) || inscribed_count_.Get(cell) != 0) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (map_.IsFree({cell.x + dx, cell.y + dy})) return true;
    }
  }
  return false;
}

void Costmap::Stamp(const CellIndex& center, int delta) {
  for (Zone* zone : {&inscribed_, &margin_, &caution_}) {
    for (const CellIndex& offset : zone->disc) {
      const CellIndex cell{center.x + offset.x, center.y + offset.y};
      if (zone->count.Contains(cell)) zone->count.at(cell) += delta;
    }
  }
}

void Costmap::Update(const std::vector<CellClassChange>& changes) {
  if (inscribed_.count.box() != map_.box()) {
    // The map grew. Occupied cells near the old border stamped only the
    // part of their disc inside the old box: re-stamp the whole map so the
    // counts stay exact. Growth is rare (amortised).
    for (Zone* zone : {&inscribed_, &margin_, &caution_}) {
      zone->count = GrowableGrid<std::uint16_t>(0);
      zone->count.Reshape(map_.box());
    }
    const CellBox& box = map_.box();
    for (int flat = 0; flat < box.CellCount(); ++flat) {
      const CellIndex cell = box.Unflat(flat);
      if (map_.ClassOf(cell) == CellClass::kOccupied) Stamp(cell, +1);
    }
    return;  // The map already holds these changes.
  }
  for (const CellClassChange& change : changes) {
    const bool was_occupied = change.before == CellClass::kOccupied;
    const bool is_occupied = change.after == CellClass::kOccupied;
    if (was_occupied != is_occupied) Stamp(change.cell, is_occupied ? +1 : -1);
  }
}

}  // namespace rendezvous
