#include "simulator/experiment/oracle_meeting.h"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

#include "simulator/world/robot_motion.h"

namespace rendezvous {

// One Dijkstra search per robot (8-connected, over the cells its disc fits
// on, no corner cutting), all run in lockstep: the next cell expanded is the
// one with the shortest path length in any robot's queue. A cell is settled
// by its last robot when the lockstep reaches its slowest robot's length, so
// the first cell every robot has settled is the best meeting place, and the
// searches stop there: each covers only the cells within the meeting
// distance of its start, and the disc test is made only for cells a search
// reaches. Each robot's search pops in the order its own queue would
// (length, then cell index), so lengths, the time and the place (the lowest
// cell index among equally good ones) are those of complete searches.
std::optional<OracleMeeting> ComputeOracleMeeting(const GroundTruthMap& map, const std::vector<Point2>& starts,
                                                  double robot_radius_m, double speed_mps) {
  const GridLimits& limits = map.limits();
  const DiscFootprint robot(map, robot_radius_m);
  const int robots = static_cast<int>(starts.size());
  if (robots == 0) return std::nullopt;

  // Per cell: 0 not tested yet, 1 the disc fits, 2 it does not.
  std::vector<std::uint8_t> fit(limits.CellCount(), 0);
  const auto fits = [&](const CellIndex& cell) {
    std::uint8_t& state = fit[limits.Flat(cell)];
    if (state == 0) state = map.IsFree(cell) && robot.FitsAt(limits.CenterOf(cell)) ? 1 : 2;
    return state == 1;
  };
  std::vector<std::vector<float>> length(robots, std::vector<float>(limits.CellCount(),
                                                                     std::numeric_limits<float>::infinity()));
  std::vector<int> settled_by(limits.CellCount(), 0);  // Robots that have settled the cell.

  using Entry = std::pair<float, int>;  // Length, cell.
  using Queue = std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>>;
  std::vector<Queue> open(robots);
  for (int r = 0; r < robots; ++r) {
    const CellIndex start_cell = limits.CellOf(starts[r]);
    if (!limits.Contains(start_cell)) return std::nullopt;  // This robot reaches no cell.
    length[r][limits.Flat(start_cell)] = 0.0f;
    open[r].push({0.0f, limits.Flat(start_cell)});
  }
  const float diagonal = static_cast<float>(std::sqrt(2.0) * limits.resolution);
  const float straight = static_cast<float>(limits.resolution);
  // The robot whose queue holds the least entry (ties: the lowest robot),
  // each robot's top entry once: O(log robots) per step, not O(robots).
  using Head = std::pair<Entry, int>;  // A robot's top entry, the robot.
  using Heads = std::priority_queue<Head, std::vector<Head>, std::greater<Head>>;
  Heads heads;
  for (int r = 0; r < robots; ++r) heads.push({open[r].top(), r});
  while (true) {
    if (heads.empty()) return std::nullopt;  // Every search is exhausted: no place all reach.
    const int r = heads.top().second;
    heads.pop();
    const auto [cost, flat] = open[r].top();
    open[r].pop();
    // Back among the heads with its next entry once this step has pushed its neighbours.
    struct Requeue {
      const Queue& queue;
      Heads& all;
      int robot;
      ~Requeue() {
        if (!queue.empty()) all.push({queue.top(), robot});
      }
    } requeue{open[r], heads, r};
    std::vector<float>& lengths = length[r];
    if (cost > lengths[flat]) continue;
    const CellIndex cell = limits.Unflat(flat);
    // A start the disc does not fit at is left, but is no meeting place.
    if (++settled_by[flat] == robots && fits(cell)) {
      return OracleMeeting{cost / speed_mps, limits.CenterOf(cell)};
    }
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex next{cell.x + dx, cell.y + dy};
        if ((dx == 0 && dy == 0) || !limits.Contains(next) || !fits(next)) continue;
        // No corner cutting: both side cells must fit too.
        if (dx != 0 && dy != 0 && (!fits({cell.x + dx, cell.y}) || !fits({cell.x, cell.y + dy}))) continue;
        const float next_cost = cost + (dx != 0 && dy != 0 ? diagonal : straight);
        if (next_cost >= lengths[limits.Flat(next)]) continue;
        lengths[limits.Flat(next)] = next_cost;
        open[r].push({next_cost, limits.Flat(next)});
      }
    }
  }
}

}  // namespace rendezvous
