#include "agent/costmap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace rendezvous {

Costmap::Zone::Zone(std::vector<DiscRow> disc) : disc_(std::move(disc)) {
  int cells = 0;
  for (const DiscRow& row : disc_) cells += 2 * row.half_width + 1;
  wide_ = cells > std::numeric_limits<std::uint8_t>::max();
}

void Costmap::Zone::Grow(const CellBox& box, const TileLayout& layout) {
  if (wide_) {
    wide_count_.Grow(box, layout);
  } else {
    narrow_count_.Grow(box, layout);
  }
}

void Costmap::Zone::AddToRow(int y, int x0, int x1, int delta) {
  const auto add = [&](auto& grid) {
    grid.ForEachRun(y, x0, x1, [delta](auto* cells, int count) {
      using Count = std::remove_reference_t<decltype(*cells)>;
      for (int i = 0; i < count; ++i) cells[i] = static_cast<Count>(cells[i] + delta);
    });
  };
  if (wide_) {
    add(wide_count_);
  } else {
    add(narrow_count_);
  }
}

Costmap::Costmap(const OccupancyMap& map, const CostmapOptions& options)
    : map_(map),
      options_(options),
      inscribed_(DiscRows(options.robot_radius_m + options.inscribed_padding_m, map.resolution())),
      margin_(DiscRows(options.robot_radius_m + options.safety_margin_m, map.resolution())),
      caution_(DiscRows(options.caution_radius_m, map.resolution())) {}

bool Costmap::IsUnseenGap(const CellIndex& cell) const {
  if (map_.IsKnown(cell) || inscribed_.Covers(cell)) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (map_.IsFree({cell.x + dx, cell.y + dy})) return true;
    }
  }
  return false;
}

void Costmap::Stamp(const CellIndex& center, int delta) {
  for (Zone* zone : {&inscribed_, &margin_, &caution_}) {
    const CellBox& box = zone->box();
    for (const DiscRow& row : zone->disc()) {
      const int y = center.y + row.dy;
      if (y < box.min.y || y >= box.min.y + box.height) continue;
      const int x0 = std::max(center.x - row.half_width, box.min.x);
      const int x1 = std::min(center.x + row.half_width, box.min.x + box.width - 1);
      if (x0 <= x1) zone->AddToRow(y, x0, x1, delta);
    }
  }
}

void Costmap::Update(const std::vector<CellClassChange>& changes) {
  const CellBox old_box = inscribed_.box();
  if (old_box != map_.box()) {
    // The map grew; the counts inside the old box carry over. Cells occupied
    // before this update near the old border stamped only the part of their
    // disc inside the old box: add the rest.
    for (Zone* zone : {&inscribed_, &margin_, &caution_}) zone->Grow(map_.box(), map_.layout());
    // What each cell was before this update: its change's `before`, else its class.
    std::vector<CellClassChange> sorted = changes;
    std::sort(sorted.begin(), sorted.end(), [](const CellClassChange& a, const CellClassChange& b) {
      return a.cell.y != b.cell.y ? a.cell.y < b.cell.y : a.cell.x < b.cell.x;
    });
    const auto before = [&sorted, this](const CellIndex& cell) {
      const auto it = std::lower_bound(sorted.begin(), sorted.end(), cell, [](const CellClassChange& change, const CellIndex& c) {
        return change.cell.y != c.y ? change.cell.y < c.y : change.cell.x < c.x;
      });
      return it != sorted.end() && it->cell == cell ? it->before : map_.ClassOf(cell);
    };
    const int reach = static_cast<int>(std::ceil(options_.caution_radius_m / map_.resolution())) + 1;
    for (int y = old_box.min.y; y < old_box.min.y + old_box.height; ++y) {
      const bool near_y = y < old_box.min.y + reach || y >= old_box.min.y + old_box.height - reach;
      for (int x = old_box.min.x; x < old_box.min.x + old_box.width; ++x) {
        if (!near_y && x == old_box.min.x + reach && old_box.width > 2 * reach) x = old_box.min.x + old_box.width - reach;
        const CellIndex cell{x, y};
        if (before(cell) != CellClass::kOccupied) continue;
        for (Zone* zone : {&inscribed_, &margin_, &caution_}) {
          for (const DiscRow& row : zone->disc()) {
            for (int dx = -row.half_width; dx <= row.half_width; ++dx) {
              const CellIndex target{cell.x + dx, cell.y + row.dy};
              if (!old_box.Contains(target) && zone->box().Contains(target)) zone->AddToRow(target.y, target.x, target.x, +1);
            }
          }
        }
      }
    }
  }
  for (const CellClassChange& change : changes) {
    const bool was_occupied = change.before == CellClass::kOccupied;
    const bool is_occupied = change.after == CellClass::kOccupied;
    if (was_occupied != is_occupied) Stamp(change.cell, is_occupied ? +1 : -1);
  }
}

}  // namespace rendezvous
