#include "agent/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "common/ray_traversal.h"

namespace rendezvous {

OccupancyMap::OccupancyMap(const OccupancyMapOptions& options)
    : options_(options), log_odds_(0.0f), classes_(CellClass::kUnknown) {}

CellIndex OccupancyMap::CellOf(const Point2& point) const {
  return {static_cast<int>(std::floor(point.x() / options_.resolution_m)),
          static_cast<int>(std::floor(point.y() / options_.resolution_m))};
}

Point2 OccupancyMap::CenterOf(const CellIndex& cell) const {
  return {(cell.x + 0.5) * options_.resolution_m, (cell.y + 0.5) * options_.resolution_m};
}

void OccupancyMap::EnsureContains(const CellBox& box) {
  if (classes_.box().Contains(box)) return;
  const CellBox grown = GrownToContain(classes_.box(), box);
  log_odds_.Reshape(grown);
  classes_.Reshape(grown);
}

void OccupancyMap::Update(const CellIndex& cell, float delta,
                          std::vector<CellClassChange>* changes) {
  const int flat = classes_.box().Flat(cell);
  float& log_odds = log_odds_[flat];
  const CellClass before = classes_[flat];
  // Saturated free cells stay free: skip the write to keep re-traced space cheap.
  if (before == CellClass::kFree && delta < 0.0f && log_odds <= options_.log_odds_min) return;
  log_odds = std::clamp(log_odds + delta, options_.log_odds_min, options_.log_odds_max);
  const CellClass after = log_odds > 0.0f ? CellClass::kOccupied : CellClass::kFree;
  if (after == before) return;
  if (before == CellClass::kUnknown) ++known_cell_count_;
  classes_[flat] = after;
  changes->push_back({cell, before, after});
}

std::vector<CellClassChange> OccupancyMap::IntegrateScan(const Pose2& sensor_pose,
                                                          const LaserScan& scan) {
  const CellIndex origin = CellOf(sensor_pose.position());
  const int reach = static_cast<int>(std::ceil(scan.range_max / options_.resolution_m)) + 1;
  EnsureContains({{origin.x - reach, origin.y - reach}, 2 * reach + 1, 2 * reach + 1});

  GridLimits frame;  // Cell (0, 0) has its corner at this map's origin.
  frame.resolution = options_.resolution_m;
  std::vector<CellClassChange> changes;
  for (int beam = 0; beam < static_cast<int>(scan.ranges.size()); ++beam) {
    const double range = std::min<double>(scan.ranges[beam], scan.range_max);
    const double angle = sensor_pose.theta + scan.AngleOf(beam);
    const Point2 end = sensor_pose.position() + range * Point2(std::cos(angle), std::sin(angle));
    const CellIndex end_cell = CellOf(end);
    // Every cell the beam crosses before its end cell gets a miss. Crossed
    // cells share edges, so even far out, where beams are further apart than
    // a cell, each beam leaves a 4-connected free line the planner can follow.
    TraverseRay(frame, sensor_pose.position(), angle, range, [&](const CellIndex& cell) {
      if (cell == end_cell) return false;
      Update(cell, options_.log_odds_miss, &changes);
      return true;
    });
    if (scan.IsReturn(beam)) Update(end_cell, options_.log_odds_hit, &changes);
  }
  // A cell flipped twice in one scan appears twice; keep its first `before`
  // and last `after` so consumers see each cell once.
  std::vector<CellClassChange> merged;
  merged.reserve(changes.size());
  std::stable_sort(changes.begin(), changes.end(), [](const auto& a, const auto& b) {
    return a.cell.y != b.cell.y ? a.cell.y < b.cell.y : a.cell.x < b.cell.x;
  });
  for (const CellClassChange& change : changes) {
    if (!merged.empty() && merged.back().cell == change.cell) {
      merged.back().after = change.after;
    } else {
      merged.push_back(change);
    }
  }
  merged.erase(std::remove_if(merged.begin(), merged.end(),
                              [](const auto& change) { return change.before == change.after; }),
               merged.end());
  return merged;
}

}  // namespace rendezvous
