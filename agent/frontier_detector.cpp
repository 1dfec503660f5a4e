#include "agent/frontier_detector.h"

#include <algorithm>

namespace rendezvous {
namespace {

constexpr CellIndex kFourNeighbours[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};

}  // namespace

FrontierDetector::FrontierDetector(const OccupancyMap& map) : map_(map) {}

bool FrontierDetector::IsFrontierCell(const CellIndex& cell) const {
  if (!map_.IsFree(cell)) return false;
  for (const CellIndex& offset : kFourNeighbours) {
    if (!map_.IsKnown({cell.x + offset.x, cell.y + offset.y})) return true;
  }
  return false;
}

void FrontierDetector::Refresh(const CellIndex& cell) {
  if (IsFrontierCell(cell)) {
    frontier_cells_.insert(Key(cell));
  } else {
    frontier_cells_.erase(Key(cell));
  }
}

void FrontierDetector::Update(const std::vector<CellClassChange>& changes) {
  // A cell's status depends on its own class and its 4-neighbours' classes.
  for (const CellClassChange& change : changes) {
    Refresh(change.cell);
    for (const CellIndex& offset : kFourNeighbours) {
      Refresh({change.cell.x + offset.x, change.cell.y + offset.y});
    }
  }
}

std::vector<Frontier> FrontierDetector::ExtractFrontiers(double min_length_m) const {
  // Sorted seeds make the grouping (and so the whole run) independent of the
  // hash set's iteration order.
  std::vector<std::int64_t> seeds(frontier_cells_.begin(), frontier_cells_.end());
  std::sort(seeds.begin(), seeds.end());
  std::unordered_set<std::int64_t> visited;
  visited.reserve(seeds.size());
  std::vector<Frontier> frontiers;
  std::vector<CellIndex> stack;
  for (const std::int64_t seed : seeds) {
    if (!visited.insert(seed).second) continue;
    Frontier frontier;
    stack.assign(1, FromKey(seed));
    while (!stack.empty()) {
      const CellIndex cell = stack.back();
      stack.pop_back();
      frontier.cells.push_back(cell);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const CellIndex next{cell.x + dx, cell.y + dy};
          const std::int64_t key = Key(next);
          if (frontier_cells_.count(key) && visited.insert(key).second) stack.push_back(next);
        }
      }
    }
    frontier.length_m = frontier.cells.size() * map_.resolution();
    if (frontier.length_m < min_length_m) continue;
    Point2 sum = Point2::Zero();
    for (const CellIndex& cell : frontier.cells) sum += map_.CenterOf(cell);
    frontier.centroid = sum / static_cast<double>(frontier.cells.size());
    frontiers.push_back(std::move(frontier));
  }
  return frontiers;
}

}  // namespace rendezvous
