#include "simulator/oracle_meeting.h"

#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "simulator/robot_motion.h"

namespace rendezvous {
namespace {

// Shortest 8-connected path lengths (metres) from `start` over the cells a
// robot's disc fits on; infinity where unreachable.
std::vector<float> PathLengthsFrom(const GroundTruthMap& map, const std::vector<std::uint8_t>& fits,
                                   const Point2& start) {
  const GridLimits& limits = map.limits();
  std::vector<float> length(limits.CellCount(), std::numeric_limits<float>::infinity());
  const CellIndex start_cell = limits.CellOf(start);
  if (!limits.Contains(start_cell)) return length;
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  length[limits.Flat(start_cell)] = 0.0f;
  open.push({0.0f, limits.Flat(start_cell)});
  const float diagonal = static_cast<float>(std::sqrt(2.0) * limits.resolution);
  const float straight = static_cast<float>(limits.resolution);
  while (!open.empty()) {
    const auto [cost, flat] = open.top();
    open.pop();
    if (cost > length[flat]) continue;
    const CellIndex cell = limits.Unflat(flat);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex next{cell.x + dx, cell.y + dy};
        if ((dx == 0 && dy == 0) || !limits.Contains(next) || !fits[limits.Flat(next)]) continue;
        // No corner cutting: both side cells must fit too.
        if (dx != 0 && dy != 0 && (!fits[limits.Flat({cell.x + dx, cell.y})] || !fits[limits.Flat({cell.x, cell.y + dy})])) {
          continue;
        }
        const float next_cost = cost + (dx != 0 && dy != 0 ? diagonal : straight);
        if (next_cost >= length[limits.Flat(next)]) continue;
        length[limits.Flat(next)] = next_cost;
        open.push({next_cost, limits.Flat(next)});
      }
    }
  }
  return length;
}

}  // namespace

std::optional<OracleMeeting> ComputeOracleMeeting(const GroundTruthMap& map, const std::vector<Point2>& starts,
                                                  double robot_radius_m, double speed_mps) {
  const GridLimits& limits = map.limits();
  const DiscFootprint robot(map, robot_radius_m);
  std::vector<std::uint8_t> fits(limits.CellCount(), 0);
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    const CellIndex cell = limits.Unflat(flat);
    fits[flat] = map.IsFree(cell) && robot.FitsAt(limits.CenterOf(cell));
  }
  std::vector<float> slowest(limits.CellCount(), 0.0f);
  for (const Point2& start : starts) {
    const std::vector<float> length = PathLengthsFrom(map, fits, start);
    for (int flat = 0; flat < limits.CellCount(); ++flat) slowest[flat] = std::max(slowest[flat], length[flat]);
  }
  int best = -1;
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    if (fits[flat] && std::isfinite(slowest[flat]) && (best < 0 || slowest[flat] < slowest[best])) best = flat;
  }
  if (best < 0) return std::nullopt;
  return OracleMeeting{slowest[best] / speed_mps, limits.CenterOf(limits.Unflat(best))};
}

}  // namespace rendezvous
