#include "simulator/experiment/explorable_area.h"

#include <cmath>
#include <deque>

#include "common/ray_traversal.h"
#include "simulator/world/robot_motion.h"

namespace rendezvous {

ReachableRegion ExplorableFromLattice(const GroundTruthMap& map, const Point2& start,
                                      const ExplorableAreaOptions& options) {
  const GridLimits& limits = map.limits();
  const DiscFootprint robot(map, options.robot_radius_m);
  ReachableRegion region{std::vector<std::uint8_t>(limits.CellCount(), 0),
                         std::vector<std::uint8_t>(limits.CellCount(), 0)};
  const CellIndex start_cell = limits.CellOf(start);
  if (!limits.Contains(start_cell)) return region;

  // Cells the robot's centre can reach, 8-connected.
  std::deque<CellIndex> queue{start_cell};
  region.reachable[limits.Flat(start_cell)] = 1;
  std::vector<CellIndex> samples;
  const int spacing = std::max(1, static_cast<int>(std::lround(options.sample_spacing_m / limits.resolution)));
  while (!queue.empty()) {
    const CellIndex cell = queue.front();
    queue.pop_front();
    if (cell.x % spacing == 0 && cell.y % spacing == 0) samples.push_back(cell);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex next{cell.x + dx, cell.y + dy};
        if (!limits.Contains(next) || region.reachable[limits.Flat(next)]) continue;
        if (!map.IsFree(next) || !robot.FitsAt(limits.CenterOf(next))) continue;
        region.reachable[limits.Flat(next)] = 1;
        queue.push_back(next);
      }
    }
  }
  for (const CellIndex& sample : samples) AddExplorableFrom(map, sample, options, &region.explorable);
  return region;
}

void AddExplorableFrom(const GroundTruthMap& map, const CellIndex& cell, const ExplorableAreaOptions& options,
                       std::vector<std::uint8_t>* explorable) {
  // Every free cell a beam from the cell's centre crosses before it is blocked.
  const GridLimits& limits = map.limits();
  const Point2 origin = limits.CenterOf(cell);
  const double step = 2.0 * M_PI / options.lidar.beam_count;
  for (int beam = 0; beam < options.lidar.beam_count; ++beam) {
    TraverseRay(limits, origin, beam * step, options.lidar.range_m, [&](const CellIndex& crossed) {
      if (!map.IsFree(crossed)) return false;
      (*explorable)[limits.Flat(crossed)] = 1;
      return true;
    });
  }
}

std::vector<std::uint8_t> ExplorableCells(const GroundTruthMap& map, const Point2& start,
                                          const ExplorableAreaOptions& options) {
  std::vector<std::uint8_t> explorable = ExplorableFromLattice(map, start, options).explorable;
  const CellIndex start_cell = map.limits().CellOf(start);
  if (map.limits().Contains(start_cell)) AddExplorableFrom(map, start_cell, options, &explorable);
  return explorable;
}

}  // namespace rendezvous
