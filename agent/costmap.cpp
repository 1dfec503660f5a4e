#include "agent/costmap.h"

#include <cassert>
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

Costmap::Costmap(const OccupancyMap& map, const CostmapOptions& options)
    : map_(map),
      options_(options),
      lethal_disc_(DiscOffsets(options.robot_radius_m + options.safety_margin_m, map.resolution())),
      caution_disc_(DiscOffsets(options.caution_radius_m, map.resolution())),
      lethal_count_(0),
      caution_count_(0) {}

bool Costmap::IsUnseenGap(const CellIndex& cell) const {
  if (map_.IsKnown(cell) || lethal_count_.Get(cell) != 0) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (map_.IsFree({cell.x + dx, cell.y + dy})) return true;
    }
  }
  return false;
}

void Costmap::Stamp(const CellIndex& center, int delta) {
  for (const CellIndex& offset : caution_disc_) {
    const CellIndex cell{center.x + offset.x, center.y + offset.y};
    if (caution_count_.Contains(cell)) caution_count_.at(cell) += delta;
  }
  for (const CellIndex& offset : lethal_disc_) {
    const CellIndex cell{center.x + offset.x, center.y + offset.y};
    if (lethal_count_.Contains(cell)) lethal_count_.at(cell) += delta;
  }
}

void Costmap::Update(const std::vector<CellClassChange>& changes) {
  if (lethal_count_.box() != map_.box()) {
    // The map grew. Occupied cells near the old border stamped only the
    // part of their disc inside the old box: re-stamp the whole map so the
    // counts stay exact. Growth is rare (amortised doubling).
    lethal_count_ = GrowableGrid<std::uint16_t>(0);
    caution_count_ = GrowableGrid<std::uint16_t>(0);
    lethal_count_.Reshape(map_.box());
    caution_count_.Reshape(map_.box());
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

namespace rendezvous {

std::optional<CellIndex> NearestTraversable(const Costmap& costmap, const CellIndex& cell,
                                            int radius_cells) {
  std::optional<CellIndex> best;
  int best_distance_squared = radius_cells * radius_cells + 1;
  for (int dy = -radius_cells; dy <= radius_cells; ++dy) {
    for (int dx = -radius_cells; dx <= radius_cells; ++dx) {
      const int distance_squared = dx * dx + dy * dy;
      if (distance_squared >= best_distance_squared) continue;
      const CellIndex candidate{cell.x + dx, cell.y + dy};
      if (!costmap.IsTraversable(candidate)) continue;
      best = candidate;
      best_distance_squared = distance_squared;
    }
  }
  return best;
}

}  // namespace rendezvous
