#include "agent/exploration_trace.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <unordered_set>

namespace rendezvous {
namespace {

std::int64_t Key(const CellIndex& cell) {
  return (static_cast<std::int64_t>(cell.y) << 32) ^ static_cast<std::uint32_t>(cell.x);
}

CellBox BoundsOf(const std::vector<CellIndex>& cells) {
  if (cells.empty()) return {};
  int min_x = cells.front().x, max_x = min_x, min_y = cells.front().y, max_y = min_y;
  for (const CellIndex& cell : cells) {
    min_x = std::min(min_x, cell.x);
    max_x = std::max(max_x, cell.x);
    min_y = std::min(min_y, cell.y);
    max_y = std::max(max_y, cell.y);
  }
  return {{min_x, min_y}, max_x - min_x + 1, max_y - min_y + 1};
}

bool Overlap(const CellBox& a, const CellBox& b) {
  return a.min.x < b.min.x + b.width && b.min.x < a.min.x + a.width && a.min.y < b.min.y + b.height &&
         b.min.y < a.min.y + a.height;
}

}  // namespace

ExplorationTrace::ExplorationTrace(double resolution_m, const ExplorationTraceOptions& options)
    : resolution_m_(resolution_m),
      options_(options),
      disc_(DiscRows(options.footprint_radius_m, resolution_m)) {}

SharedTrace ExplorationTrace::Shared() const {
  return {{remembered_.begin(), remembered_.end()}, virtual_frontiers_};
}

CellIndex ExplorationTrace::CellOf(const Point2& point) const {
  return {static_cast<int>(std::floor(point.x() / resolution_m_)),
          static_cast<int>(std::floor(point.y() / resolution_m_))};
}

CellBox ExplorationTrace::DiscBox(const Point2& center) const {
  const CellIndex cell = CellOf(center);
  const int reach = static_cast<int>(std::ceil(options_.footprint_radius_m / resolution_m_));
  return {{cell.x - reach, cell.y - reach}, 2 * reach + 1, 2 * reach + 1};
}

void ExplorationTrace::Stamp(const Point2& center, int delta) {
  const CellIndex cell = CellOf(center);
  const CellBox needed = DiscBox(center);
  if (!coverage_count_.box().Contains(needed)) {
    coverage_count_.Grow(GrownToContain(coverage_count_.box(), needed));
  }
  for (const DiscRow& row : disc_) {
    coverage_count_.ForEachRun(cell.y + row.dy, cell.x - row.half_width, cell.x + row.half_width,
                               [delta](std::uint16_t* run, int count) {
                                 for (int i = 0; i < count; ++i) run[i] = static_cast<std::uint16_t>(run[i] + delta);
                               });
  }
}

void ExplorationTrace::Update(double time_s, const Point2& position, const OccupancyMap& map) {
  // The trace (and so the clipping) changes only when a pose comes or goes;
  // only a pose that comes covers more.
  bool changed = false;
  CellBox stamped;
  if (time_s - last_pose_time_s_ >= options_.pose_period_s - 1e-9) {
    remembered_.push_back({time_s, position});
    Stamp(position, +1);
    stamped = DiscBox(position);
    last_pose_time_s_ = time_s;
    changed = true;
  }
  while (!remembered_.empty() && time_s - remembered_.front().time_s > options_.decay_time_s) {
    changed = true;
    Stamp(remembered_.front().position, -1);
    const TracePose forgotten = remembered_.front();
    remembered_.pop_front();
    if (!options_.make_virtual_frontiers) continue;
    forgotten_batch_.push_back(forgotten);
    if (static_cast<int>(forgotten_batch_.size()) == options_.poses_per_virtual_frontier) {
      if (options_.geometry == VirtualFrontierGeometry::kAuthors) {
        forgotten_batch_.erase(forgotten_batch_.begin(), forgotten_batch_.end() - 1);  // This forgetting's disc only.
      }
      AddVirtualFrontiers(map);  // Of uncovered cells only: nothing of them to clip.
      forgotten_batch_.clear();
    }
  }
  if (!changed) return;
  if (stamped.CellCount() > 0) ClipVirtualFrontiers(stamped);
}

void ExplorationTrace::MergeFrom(const SharedTrace& other, const Pose2& other_in_this) {
  // Robots that meet again (or met through a third) already hold some of each
  // other's poses: a pose of the same time within a robot's diameter of one
  // held is that pose, mapped through another chain of frames. Taking it
  // twice would double the trace at every re-meeting.
  constexpr double kSamePose = 0.2;
  const auto already_held = [this](const TracePose& pose) {
    const auto first = std::lower_bound(remembered_.begin(), remembered_.end(), pose.time_s - 1e-6,
                                        [](const TracePose& a, double time_s) { return a.time_s < time_s; });
    for (auto it = first; it != remembered_.end() && it->time_s <= pose.time_s + 1e-6; ++it) {
      if ((it->position - pose.position).norm() < kSamePose) return true;
    }
    return false;
  };
  std::deque<TracePose> mapped;
  for (const TracePose& pose : other.poses) {
    const TracePose here{pose.time_s, other_in_this * pose.position};
    if (already_held(here)) continue;
    mapped.push_back(here);
    Stamp(here.position, +1);
  }
  // Time order keeps forgetting oldest-first.
  std::deque<TracePose> merged;
  std::merge(remembered_.begin(), remembered_.end(), mapped.begin(), mapped.end(), std::back_inserter(merged),
             [](const TracePose& a, const TracePose& b) { return a.time_s < b.time_s; });
  remembered_.swap(merged);
  if (!options_.make_virtual_frontiers) return;
  // The teammate's virtual frontiers join this robot's as frontiers of their
  // own: F-bar of the cluster is the union of the robots' sets of virtual
  // frontiers, each still the contour of one forgotten batch. Regrouping all
  // their cells into 8-connected pieces would fuse neighbouring contours
  // (consecutive batches leave touching contours along a corridor) into one
  // "frontier" hundreds of metres long whose length then outranks everything.
  // Robots that meet again must not collect copies of each other's: a copy
  // comes back through another chain of frames a cell or two off, so a
  // teammate cell next to one held (within 2 cells) is that cell.
  std::vector<CellIndex> cells;
  for (const Frontier& frontier : virtual_frontiers_) cells.insert(cells.end(), frontier.cells.begin(), frontier.cells.end());
  // Cells within 2 of a held one, as a grid over the held cells' box: one
  // look-up per teammate cell.
  CellBox near_box;
  if (!cells.empty()) {
    const CellBox held = BoundsOf(cells);
    near_box = {{held.min.x - 2, held.min.y - 2}, held.width + 4, held.height + 4};
  }
  std::vector<std::uint8_t> near(static_cast<size_t>(near_box.CellCount()), 0);
  for (const CellIndex& cell : cells) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) near[near_box.Flat({cell.x + dx, cell.y + dy})] = 1;
    }
  }
  const auto near_held = [&near, &near_box](const CellIndex& cell) {
    return near_box.Contains(cell) && near[near_box.Flat(cell)] != 0;
  };
  // A teammate cell that two of its frontiers share is taken once.
  std::unordered_set<std::int64_t> taken;
  for (const Frontier& frontier : other.virtual_frontiers) {
    std::vector<CellIndex> kept;
    for (const CellIndex& cell : frontier.cells) {
      const CellIndex here =
          CellOf(other_in_this * Point2((cell.x + 0.5) * resolution_m_, (cell.y + 0.5) * resolution_m_));
      if (!near_held(here) && taken.insert(Key(here)).second) kept.push_back(here);
    }
    // What is left of it (mapping and dedup may cut it) stays its own: only
    // its own cells are grouped, and pieces shorter than the minimum go.
    for (Frontier& piece : Pieces(kept)) AppendVirtualFrontier(std::move(piece));
  }
  ClipVirtualFrontiers(coverage_count_.box());
}

void ExplorationTrace::AddVirtualFrontiers(const OccupancyMap& map) {
  // The forgotten region: cells of the batch's discs not covered by the
  // remaining trace. Its contour is every such cell with a 4-neighbour
  // outside it; only known free cells can be driven to, so only they count.
  std::vector<std::int64_t> region;
  for (const TracePose& pose : forgotten_batch_) {
    const CellIndex center = CellOf(pose.position);
    for (const DiscRow& row : disc_) {
      for (int dx = -row.half_width; dx <= row.half_width; ++dx) {
        const CellIndex cell{center.x + dx, center.y + row.dy};
        if (!Covers(cell)) region.push_back(Key(cell));
      }
    }
  }
  std::sort(region.begin(), region.end());
  region.erase(std::unique(region.begin(), region.end()), region.end());
  const auto in_region = [&region](const CellIndex& cell) {
    return std::binary_search(region.begin(), region.end(), Key(cell));
  };
  const bool authors = options_.geometry == VirtualFrontierGeometry::kAuthors;
  std::vector<CellIndex> contour;
  for (const std::int64_t key : region) {
    const CellIndex cell{static_cast<int>(static_cast<std::uint32_t>(key)), static_cast<int>(key >> 32)};
    const CellIndex neighbours[] = {{cell.x + 1, cell.y}, {cell.x - 1, cell.y}, {cell.x, cell.y + 1}, {cell.x, cell.y - 1}};
    if (authors) {
      // The remaining trace's edge: next to a covered cell.
      if (std::any_of(std::begin(neighbours), std::end(neighbours), [this](const CellIndex& n) { return Covers(n); })) {
        contour.push_back(cell);
      }
      continue;
    }
    if (!map.IsFree(cell)) continue;
    if (std::any_of(std::begin(neighbours), std::end(neighbours), [&](const CellIndex& n) { return !in_region(n); })) {
      contour.push_back(cell);
    }
  }
  for (Frontier& piece : Pieces(contour)) AppendVirtualFrontier(std::move(piece));
}

void ExplorationTrace::AppendVirtualFrontier(Frontier frontier) {
  virtual_bounds_.push_back(BoundsOf(frontier.cells));
  virtual_frontiers_.push_back(std::move(frontier));
}

void ExplorationTrace::ClipVirtualFrontiers(const CellBox& changed) {
  const auto covered = [this](const CellIndex& cell) { return Covers(cell); };
  const auto untouched = [&](size_t i) {
    return !Overlap(virtual_bounds_[i], changed) ||
           std::none_of(virtual_frontiers_[i].cells.begin(), virtual_frontiers_[i].cells.end(), covered);
  };
  size_t first = 0;
  while (first < virtual_frontiers_.size() && untouched(first)) ++first;
  if (first == virtual_frontiers_.size()) return;
  // Each clipped frontier is replaced, in place, by its pieces.
  std::vector<Frontier> frontiers;
  std::vector<CellBox> bounds;
  frontiers.reserve(virtual_frontiers_.size());
  bounds.reserve(virtual_frontiers_.size());
  for (size_t i = 0; i < virtual_frontiers_.size(); ++i) {
    if (i < first || (i > first && untouched(i))) {
      frontiers.push_back(std::move(virtual_frontiers_[i]));
      bounds.push_back(virtual_bounds_[i]);
      continue;
    }
    std::vector<CellIndex> kept;
    std::remove_copy_if(virtual_frontiers_[i].cells.begin(), virtual_frontiers_[i].cells.end(),
                        std::back_inserter(kept), covered);
    for (Frontier& piece : Pieces(kept)) {
      bounds.push_back(BoundsOf(piece.cells));
      frontiers.push_back(std::move(piece));
    }
  }
  virtual_frontiers_.swap(frontiers);
  virtual_bounds_.swap(bounds);
}

std::vector<Frontier> ExplorationTrace::Pieces(const std::vector<CellIndex>& cells) const {
  std::vector<std::int64_t> unvisited;
  unvisited.reserve(cells.size());
  for (const CellIndex& cell : cells) unvisited.push_back(Key(cell));
  std::sort(unvisited.begin(), unvisited.end());
  unvisited.erase(std::unique(unvisited.begin(), unvisited.end()), unvisited.end());
  std::vector<char> visited(unvisited.size(), 0);
  const auto index_of = [&unvisited](const CellIndex& cell) -> long {
    const auto it = std::lower_bound(unvisited.begin(), unvisited.end(), Key(cell));
    return it != unvisited.end() && *it == Key(cell) ? it - unvisited.begin() : -1;
  };
  std::vector<Frontier> pieces;
  std::vector<CellIndex> stack;
  for (size_t seed = 0; seed < unvisited.size(); ++seed) {
    if (visited[seed]) continue;
    visited[seed] = 1;
    const std::int64_t key = unvisited[seed];
    stack.assign(1, {static_cast<int>(static_cast<std::uint32_t>(key)), static_cast<int>(key >> 32)});
    std::vector<CellIndex> cells;
    while (!stack.empty()) {
      const CellIndex cell = stack.back();
      stack.pop_back();
      cells.push_back(cell);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const long next = index_of({cell.x + dx, cell.y + dy});
          if (next < 0 || visited[next]) continue;
          visited[next] = 1;
          stack.push_back({cell.x + dx, cell.y + dy});
        }
      }
    }
    if (cells.size() * resolution_m_ < options_.min_virtual_frontier_length_m) continue;
    pieces.push_back(MakeFrontier(std::move(cells), resolution_m_, options_.frontier_length));
  }
  return pieces;
}

}  // namespace rendezvous
