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

// Where the robot's disc fits, per cell of `limits`, with a border of cells
// it does not fit on around the map, so a neighbour is one offset away and
// needs no bounds test. A padded index, (y + 1) * stride + x + 1, orders
// cells as the map's flat index does (row-major), so ties break alike.
struct FitGrid {
  GridLimits limits;
  int stride = 0;
  std::vector<std::uint8_t> fits;  // Padded.
  void Reset(const GridLimits& map_limits) {
    limits = map_limits;
    stride = limits.width + 2;
    fits.assign(static_cast<std::size_t>(stride) * (limits.height + 2), 0);
  }
  int Padded(const CellIndex& cell) const { return (cell.y + 1) * stride + cell.x + 1; }
  CellIndex Unpadded(int padded) const { return {padded % stride - 1, padded / stride - 1}; }
  int size() const { return static_cast<int>(fits.size()); }
};

// One search's scratch: lengths per cell, the queue, the cells it settled.
struct Search {
  std::vector<float> length;
  std::vector<int> settled;
};

// Dijkstra from `start` (a padded index; 8-connected over the cells the
// disc fits on, no corner cutting; the start itself may be one it does not
// fit on), settling every cell whose length is at most `bound`, in the order
// (length, cell index). With `targets` (padded indices), it stops once all
// of them are settled; a target may be entered even where the disc does not
// fit (a start, searched from the other side). Lengths are the searches'
// float sums: a cell's is the least of its settled neighbours' plus the step.
void Dijkstra(const FitGrid& grid, int start, float bound, Search& search, const std::vector<int>& targets = {}) {
  search.length.assign(grid.size(), kUnreached);
  search.settled.clear();
  const float diagonal = static_cast<float>(std::sqrt(2.0) * grid.limits.resolution);
  const float straight = static_cast<float>(grid.limits.resolution);
  const int row = grid.stride;
  const std::uint8_t* fits = grid.fits.data();
  std::vector<std::uint8_t> enterable;  // With targets: where the disc fits, and the targets.
  int targets_left = 0;
  if (!targets.empty()) {
    enterable = grid.fits;
    for (const int target : targets) {
      targets_left += enterable[target] != 2;
      enterable[target] = 2;
    }
  }
  const std::uint8_t* enter = targets.empty() ? fits : enterable.data();
  using Entry = std::pair<float, int>;  // Length, cell.
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  float* lengths = search.length.data();
  lengths[start] = 0.0f;
  open.push({0.0f, start});
  const auto relax = [&](int next, float next_cost) {
    if (next_cost >= lengths[next]) return;
    lengths[next] = next_cost;
    open.push({next_cost, next});
  };
  while (!open.empty()) {
    const auto [cost, here] = open.top();
    if (cost > bound) break;
    open.pop();
    if (cost > lengths[here]) continue;
    search.settled.push_back(here);
    if (!targets.empty() && enterable[here] == 2 && --targets_left == 0) return;
    // Straight steps; a diagonal one only where both side cells fit.
    const bool west = fits[here - 1], east = fits[here + 1], south = fits[here - row], north = fits[here + row];
    if (enter[here - 1]) relax(here - 1, cost + straight);
    if (enter[here + 1]) relax(here + 1, cost + straight);
    if (enter[here - row]) relax(here - row, cost + straight);
    if (enter[here + row]) relax(here + row, cost + straight);
    if (south && west && enter[here - row - 1]) relax(here - row - 1, cost + diagonal);
    if (south && east && enter[here - row + 1]) relax(here - row + 1, cost + diagonal);
    if (north && west && enter[here + row - 1]) relax(here + row - 1, cost + diagonal);
    if (north && east && enter[here + row + 1]) relax(here + row + 1, cost + diagonal);
  }
}

// The best meeting cell on `grid` for robots at `starts` (padded indices): the
// least, over cells the disc fits on that every robot reaches, of the
// longest robot's length, then of the cell index; each robot's search
// settles the cells within `bound`, which must be at least the answer's
// length. Returns (length, padded cell), or nullopt when no such cell is within
// `bound`. Searches run on `pool`, each robot's alone: the lengths are
// those of complete searches, so the answer is the same for any thread count.
std::optional<std::pair<float, int>> Meet(const FitGrid& grid, const std::vector<int>& starts, float bound,
                                          WorkerPool* pool) {
  const int robots = static_cast<int>(starts.size());
  const int cells = grid.size();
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
  GridLimits limits = fine.limits;
  limits.resolution = fine.limits.resolution * factor;
  limits.width = (fine.limits.width + factor - 1) / factor;
  limits.height = (fine.limits.height + factor - 1) / factor;
  FitGrid coarse;
  coarse.Reset(limits);
  for (int flat = 0; flat < fine.limits.CellCount(); ++flat) {
    const CellIndex cell = fine.limits.Unflat(flat);
    if (fine.fits[fine.Padded(cell)]) coarse.fits[coarse.Padded({cell.x / factor, cell.y / factor})] = 1;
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
  grid.Reset(limits);
  {
    const DiscFootprint robot(map, robot_radius_m);
    ForEachOn(pool, limits.height, [&](int y) {
      for (int x = 0; x < limits.width; ++x) {
        const CellIndex cell{x, y};
        grid.fits[grid.Padded(cell)] = map.IsFree(cell) && robot.FitsAt(limits.CenterOf(cell)) ? 1 : 0;
      }
    });
  }
  std::vector<int> start_cells;
  for (const Point2& start : starts) {
    const CellIndex cell = limits.CellOf(start);
    if (!limits.Contains(cell)) return std::nullopt;  // This robot reaches no cell.
    start_cells.push_back(grid.Padded(cell));
  }

  float bound = kUnreached;
  if (limits.CellCount() > kCoarseAbove && starts.size() > 1) {
    const FitGrid coarse = Coarsened(grid, kCoarseFactor);
    std::vector<int> coarse_starts;
    for (const int padded : start_cells) {
      const CellIndex cell = grid.Unpadded(padded);
      coarse_starts.push_back(coarse.Padded({cell.x / kCoarseFactor, cell.y / kCoarseFactor}));
    }
    if (const auto guess = Meet(coarse, coarse_starts, kUnreached, pool)) {
      // A fine cell the disc fits on in the coarse cell, searched from.
      const CellIndex corner = coarse.Unpadded(guess->second);
      std::optional<int> from;
      for (int dy = 0; dy < kCoarseFactor && !from; ++dy) {
        for (int dx = 0; dx < kCoarseFactor && !from; ++dx) {
          const CellIndex cell{corner.x * kCoarseFactor + dx, corner.y * kCoarseFactor + dy};
          if (limits.Contains(cell) && grid.fits[grid.Padded(cell)]) from = grid.Padded(cell);
        }
      }
      if (from) {
        Search search;
        Dijkstra(grid, *from, kUnreached, search, start_cells);
        float farthest = 0.0f;
        for (const int padded : start_cells) farthest = std::max(farthest, search.length[padded]);
        if (std::isfinite(farthest)) bound = farthest * 1.001f + static_cast<float>(2.0 * limits.resolution);
      }
    }
  }
  const auto best = Meet(grid, start_cells, bound, pool);
  if (!best) return std::nullopt;
  return OracleMeeting{best->first / speed_mps, limits.CenterOf(grid.Unpadded(best->second))};
}

}  // namespace rendezvous
