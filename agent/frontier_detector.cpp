#include "agent/frontier_detector.h"

#include <algorithm>
#include <cmath>

namespace rendezvous {
namespace {

constexpr CellIndex kFourNeighbours[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};

}  // namespace

Frontier MakeFrontier(std::vector<CellIndex> cells, double resolution_m, FrontierLength length) {
  Frontier frontier;
  frontier.length_m = cells.size() * resolution_m;
  if (length == FrontierLength::kExtent && !cells.empty()) {
    CellIndex low = cells.front(), high = cells.front();
    for (const CellIndex& cell : cells) {
      low = {std::min(low.x, cell.x), std::min(low.y, cell.y)};
      high = {std::max(high.x, cell.x), std::max(high.y, cell.y)};
    }
    const double diagonal_m = std::hypot(high.x - low.x + 1, high.y - low.y + 1) * resolution_m;
    frontier.length_m = std::min(frontier.length_m, diagonal_m);
  }
  Point2 sum = Point2::Zero();
  for (const CellIndex& cell : cells) sum += Point2((cell.x + 0.5) * resolution_m, (cell.y + 0.5) * resolution_m);
  if (!cells.empty()) frontier.centroid = sum / static_cast<double>(cells.size());
  frontier.cells = std::move(cells);
  return frontier;
}

FrontierDetector::FrontierDetector(const OccupancyMap& map) : map_(map) {}

bool FrontierDetector::IsFrontierCell(const CellIndex& cell) const {
  if (!map_.IsFree(cell)) return false;
  for (const CellIndex& offset : kFourNeighbours) {
    if (!map_.IsKnown({cell.x + offset.x, cell.y + offset.y})) return true;
  }
  return false;
}

void FrontierDetector::Refresh(const CellIndex& cell) {
  if (!flags_.Contains(cell)) return;  // Outside the map: unknown, never a frontier.
  std::uint8_t& flags = flags_.at(cell);
  const bool is_frontier = IsFrontierCell(cell);
  if (is_frontier == ((flags & kFrontier) != 0)) return;
  if (is_frontier) {
    flags |= kFrontier;
    ++frontier_cell_count_;
    if (!(flags & kListed)) {
      flags |= kListed;
      listed_.push_back(cell);
    }
  } else {
    flags &= ~kFrontier;
    --frontier_cell_count_;
  }
}

std::vector<Frontier> FrontiersOf(const OccupancyMap& map, double min_length_m, FrontierLength length) {
  std::vector<CellClassChange> free_cells;
  for (const CellIndex& cell : map.FreeCells()) free_cells.push_back({cell, CellClass::kUnknown, CellClass::kFree});
  FrontierDetector detector(map);
  detector.Update(free_cells);
  return detector.ExtractFrontiers(min_length_m, length);
}

void FrontierDetector::Update(const std::vector<CellClassChange>& changes) {
  flags_.Grow(map_.box());
  // A cell's status depends on its own class and its 4-neighbours' classes.
  for (const CellClassChange& change : changes) {
    Refresh(change.cell);
    for (const CellIndex& offset : kFourNeighbours) {
      Refresh({change.cell.x + offset.x, change.cell.y + offset.y});
    }
  }
}

std::vector<Frontier> FrontierDetector::ExtractFrontiers(double min_length_m, FrontierLength length) {
  // Drop cells that stopped being frontier cells; sorting makes the grouping
  // (and so the whole run) independent of the order cells were listed in.
  // The cells listed up to the last extraction are still in order (removal
  // keeps it): only those listed since are sorted, then merged in.
  const auto dropped = [&](const CellIndex& cell) {
    if (flags_.at(cell) & kFrontier) return false;
    flags_.at(cell) &= ~kListed;
    return true;
  };
  const auto sorted_end = std::remove_if(listed_.begin(), listed_.begin() + sorted_count_, dropped);
  const auto kept_sorted = sorted_end - listed_.begin();
  const auto tail_end = std::remove_if(listed_.begin() + sorted_count_, listed_.end(), dropped);
  listed_.erase(std::move(listed_.begin() + sorted_count_, tail_end, sorted_end), listed_.end());
  const auto in_rows = [](const CellIndex& a, const CellIndex& b) { return a.y != b.y ? a.y < b.y : a.x < b.x; };
  const auto new_begin = listed_.begin() + kept_sorted;
  std::sort(new_begin, listed_.end(), in_rows);
  std::inplace_merge(listed_.begin(), new_begin, listed_.end(), in_rows);
  sorted_count_ = listed_.size();
  // Grouping marks a cell visited by clearing its kListed bit; all are set
  // again at the end.
  std::vector<Frontier> frontiers;
  std::vector<CellIndex> stack;
  for (const CellIndex& seed : listed_) {
    if (!(flags_.at(seed) & kListed)) continue;
    std::vector<CellIndex> cells;
    flags_.at(seed) &= ~kListed;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const CellIndex cell = stack.back();
      stack.pop_back();
      cells.push_back(cell);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const CellIndex next{cell.x + dx, cell.y + dy};
          if (flags_.Get(next) != (kFrontier | kListed)) continue;
          flags_.at(next) &= ~kListed;
          stack.push_back(next);
        }
      }
    }
    if (cells.size() * map_.resolution() < min_length_m) continue;
    frontiers.push_back(MakeFrontier(std::move(cells), map_.resolution(), length));
  }
  for (const CellIndex& cell : listed_) flags_.at(cell) |= kListed;
  return frontiers;
}

}  // namespace rendezvous
