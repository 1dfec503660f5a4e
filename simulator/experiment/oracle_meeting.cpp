#include "simulator/experiment/oracle_meeting.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <queue>
#include <utility>

#include "simulator/world/robot_motion.h"

namespace rendezvous {
namespace {

constexpr float kUnreached = std::numeric_limits<float>::infinity();

// Where the robot's disc fits, per cell of `limits` (flat index).
struct FitGrid {
  GridLimits limits;
  std::vector<std::uint8_t> fits;
  bool Fits(const CellIndex& cell) const { return limits.Contains(cell) && fits[limits.Flat(cell)] != 0; }
};

// One search's scratch: lengths per cell, the queue, the cells it settled.
struct Search {
  std::vector<float> length;
  std::vector<int> settled;
};

// Dijkstra from `start` (8-connected over the cells the disc fits on, no
// corner cutting; the start itself may be one it does not fit on), settling
// every cell whose length is at most `bound`, in the order (length, cell
// index). With `targets` (flat indices), it stops once all of them are
// settled; a target may be entered even where the disc does not fit (a
// start, searched from the other side). Lengths are the searches' float
// sums: a cell's is the least of its settled neighbours' plus the step.
void Dijkstra(const FitGrid& grid, int start, float bound, Search& search, const std::vector<int>& targets = {}) {
  const GridLimits& limits = grid.limits;
  search.length.assign(limits.CellCount(), kUnreached);
  search.settled.clear();
  const float diagonal = static_cast<float>(std::sqrt(2.0) * limits.resolution);
  const float straight = static_cast<float>(limits.resolution);
  std::vector<std::uint8_t> is_target;
  int targets_left = 0;
  if (!targets.empty()) {
    is_target.assign(limits.CellCount(), 0);
    for (const int target : targets) targets_left += is_target[target]++ == 0;
  }
  const auto enterable = [&](const CellIndex& cell) {
    return grid.Fits(cell) || (!is_target.empty() && limits.Contains(cell) && is_target[limits.Flat(cell)]);
  };
  using Entry = std::pair<float, int>;  // Length, cell.
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  search.length[start] = 0.0f;
  open.push({0.0f, start});
  std::vector<float>& lengths = search.length;
  while (!open.empty()) {
    const auto [cost, flat] = open.top();
    if (cost > bound) break;
    open.pop();
    if (cost > lengths[flat]) continue;
    search.settled.push_back(flat);
    if (!is_target.empty() && is_target[flat] && --targets_left == 0) return;
    const CellIndex cell = limits.Unflat(flat);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const CellIndex next{cell.x + dx, cell.y + dy};
        if ((dx == 0 && dy == 0) || !enterable(next)) continue;
        // No corner cutting: both side cells must fit too.
        if (dx != 0 && dy != 0 && (!grid.Fits({cell.x + dx, cell.y}) || !grid.Fits({cell.x, cell.y + dy}))) continue;
        const float next_cost = cost + (dx != 0 && dy != 0 ? diagonal : straight);
        float& next_length = lengths[limits.Flat(next)];
        if (next_cost >= next_length) continue;
        next_length = next_cost;
        open.push({next_cost, limits.Flat(next)});
      }
    }
  }
}

// The best meeting cell on `grid` for robots at `starts` (flat indices): the
// least, over cells the disc fits on that every robot reaches, of the
// longest robot's length, then of the cell index; each robot's search
// settles the cells within `bound`, which must be at least the answer's
// length. Returns (length, cell), or nullopt when no such cell is within
// `bound`. Searches run on `pool`, each robot's alone: the lengths are
// those of complete searches, so the answer is the same for any thread count.
std::optional<std::pair<float, int>> Meet(const FitGrid& grid, const std::vector<int>& starts, float bound,
                                          WorkerPool* pool) {
  const int robots = static_cast<int>(starts.size());
  const int cells = grid.limits.CellCount();
  // Per worker slot: the longest length over the robots it searched, and how many reached each cell.
  const int slots = pool ? std::max(1, pool->threads()) : 1;
  struct Slot {
    std::vector<float> longest;
    std::vector<std::uint16_t> reached;
    Search search;
    bool busy = false;
  };
  std::vector<Slot> slot(std::min(slots, robots));
  std::mutex mutex;
  ForEachOn(pool, robots, [&](int robot) {
    Slot* mine = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (Slot& candidate : slot) {
        if (!candidate.busy) {
          mine = &candidate;
          break;
        }
      }
      mine->busy = true;
    }
    if (mine->longest.empty()) {
      mine->longest.assign(cells, 0.0f);
      mine->reached.assign(cells, 0);
    }
    Dijkstra(grid, starts[robot], bound, mine->search);
    for (const int flat : mine->search.settled) {
      mine->longest[flat] = std::max(mine->longest[flat], mine->search.length[flat]);
      ++mine->reached[flat];
    }
    std::lock_guard<std::mutex> lock(mutex);
    mine->busy = false;
  });
  std::optional<std::pair<float, int>> best;
  for (int flat = 0; flat < cells; ++flat) {
    int reached = 0;
    float longest = 0.0f;
    for (const Slot& part : slot) {
      if (part.reached.empty()) continue;
      reached += part.reached[flat];
      longest = std::max(longest, part.longest[flat]);
    }
    if (reached == robots && grid.fits[flat] && (!best || longest < best->first)) best = {{longest, flat}};
  }
  return best;
}

// A grid `factor` times coarser: a coarse cell fits where any of its cells
// does (connections kept; it may also pass thin walls: only a first guess).
FitGrid Coarsened(const FitGrid& fine, int factor) {
  FitGrid coarse;
  coarse.limits = fine.limits;
  coarse.limits.resolution = fine.limits.resolution * factor;
  coarse.limits.width = (fine.limits.width + factor - 1) / factor;
  coarse.limits.height = (fine.limits.height + factor - 1) / factor;
  coarse.fits.assign(coarse.limits.CellCount(), 0);
  for (int flat = 0; flat < fine.limits.CellCount(); ++flat) {
    if (!fine.fits[flat]) continue;
    const CellIndex cell = fine.limits.Unflat(flat);
    coarse.fits[coarse.limits.Flat({cell.x / factor, cell.y / factor})] = 1;
  }
  return coarse;
}

// Maps above this many cells get a bound from a coarse first guess.
constexpr int kCoarseAbove = 250000;
constexpr int kCoarseFactor = 8;

}  // namespace

// Every robot's search must reach the best meeting place, and need go no
// further: searches bounded by the meeting's length cover what a lockstep
// of all of them would, and each runs alone (in parallel on `pool`) over
// one array of lengths instead of interleaving over one per robot. The
// bound comes from a place every robot can reach: on big maps the best
// place on a coarse grid, whose true distance to each start a search from
// there measures (with a margin for float sums taken the other way); the
// best place is never worse than it. Without such a place the searches
// are unbounded.
std::optional<OracleMeeting> ComputeOracleMeeting(const GroundTruthMap& map, const std::vector<Point2>& starts,
                                                  double robot_radius_m, double speed_mps, WorkerPool* pool) {
  const GridLimits& limits = map.limits();
  if (starts.empty()) return std::nullopt;
  FitGrid grid;
  grid.limits = limits;
  grid.fits.assign(limits.CellCount(), 0);
  {
    const DiscFootprint robot(map, robot_radius_m);
    ForEachOn(pool, limits.height, [&](int y) {
      for (int x = 0; x < limits.width; ++x) {
        const CellIndex cell{x, y};
        grid.fits[limits.Flat(cell)] = map.IsFree(cell) && robot.FitsAt(limits.CenterOf(cell)) ? 1 : 0;
      }
    });
  }
  std::vector<int> start_cells;
  for (const Point2& start : starts) {
    const CellIndex cell = limits.CellOf(start);
    if (!limits.Contains(cell)) return std::nullopt;  // This robot reaches no cell.
    start_cells.push_back(limits.Flat(cell));
  }

  float bound = kUnreached;
  if (limits.CellCount() > kCoarseAbove && starts.size() > 1) {
    const FitGrid coarse = Coarsened(grid, kCoarseFactor);
    std::vector<int> coarse_starts;
    for (const int flat : start_cells) {
      const CellIndex cell = limits.Unflat(flat);
      coarse_starts.push_back(coarse.limits.Flat({cell.x / kCoarseFactor, cell.y / kCoarseFactor}));
    }
    if (const auto guess = Meet(coarse, coarse_starts, kUnreached, pool)) {
      // A fine cell the disc fits on in the coarse cell, searched from.
      const CellIndex corner = coarse.limits.Unflat(guess->second);
      std::optional<int> from;
      for (int dy = 0; dy < kCoarseFactor && !from; ++dy) {
        for (int dx = 0; dx < kCoarseFactor && !from; ++dx) {
          const CellIndex cell{corner.x * kCoarseFactor + dx, corner.y * kCoarseFactor + dy};
          if (grid.Fits(cell)) from = limits.Flat(cell);
        }
      }
      if (from) {
        Search search;
        Dijkstra(grid, *from, kUnreached, search, start_cells);
        float farthest = 0.0f;
        for (const int flat : start_cells) farthest = std::max(farthest, search.length[flat]);
        if (std::isfinite(farthest)) bound = farthest * 1.001f + static_cast<float>(2.0 * limits.resolution);
      }
    }
  }
  const auto best = Meet(grid, start_cells, bound, pool);
  if (!best) return std::nullopt;
  return OracleMeeting{best->first / speed_mps, limits.CenterOf(limits.Unflat(best->second))};
}

}  // namespace rendezvous
