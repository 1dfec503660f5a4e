#include "agent/path_planner.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

namespace rendezvous {
namespace {

constexpr CellIndex kSteps[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
constexpr std::uint8_t kNoStep = 8;


float Octile(const CellIndex& a, const CellIndex& b) {
  const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  return static_cast<float>(std::max(dx, dy) + (std::sqrt(2.0) - 1.0) * std::min(dx, dy));
}

// The search's open list: a binary min-heap of entries that pack a
// priority's bits above a cell's flat index. Priorities are finite and
// non-negative, whose bits order as the floats do, so entries order by
// priority, then flat index, in one integer comparison, and a sift picks the
// smaller child without a branch. Entries are unique up to equal values, so
// any correct heap pops the same sequence.
class OpenList {
 public:
  bool empty() const { return heap_.empty(); }
  void clear() { heap_.clear(); }

  void Push(float priority, std::int32_t flat) {
    assert(priority >= 0.0f && priority <= std::numeric_limits<float>::max() && flat >= 0);
    std::uint32_t bits;
    std::memcpy(&bits, &priority, sizeof bits);
    const Entry entry = static_cast<Entry>(bits) << 32 | static_cast<std::uint32_t>(flat);
    heap_.push_back(entry);
    SiftUp(heap_.size() - 1, entry);
  }

  // Removes the smallest entry; its priority and flat index.
  std::pair<float, std::int32_t> Pop() {
    const Entry top = heap_.front();
    const Entry last = heap_.back();
    heap_.pop_back();
    const std::size_t size = heap_.size();
    if (size > 0) {
      // Moves the hole at the root down along the smaller children to a leaf,
      // then the last entry up from there: it belongs near the bottom, so
      // this compares about half as often as sifting it down from the top.
      std::size_t hole = 0, child = 1;
      for (; child + 1 < size; child = 2 * hole + 1) {
        child += heap_[child + 1] < heap_[child];
        heap_[hole] = heap_[child];
        hole = child;
      }
      if (child < size) {
        heap_[hole] = heap_[child];
        hole = child;
      }
      SiftUp(hole, last);
    }
    const auto bits = static_cast<std::uint32_t>(top >> 32);
    float priority;
    std::memcpy(&priority, &bits, sizeof priority);
    return {priority, static_cast<std::int32_t>(top & 0xffffffffu)};
  }

 private:
  using Entry = std::uint64_t;
  void SiftUp(std::size_t hole, Entry entry) {
    while (hole > 0) {
      const std::size_t parent = (hole - 1) / 2;
      if (heap_[parent] <= entry) break;
      heap_[hole] = heap_[parent];
      hole = parent;
    }
    heap_[hole] = entry;
  }

  std::vector<Entry> heap_;  // Kept across searches for its storage.
};

// Scratch values over a box of cells, zero bytes until written, in storage
// the system maps page by page at the first write (ZeroPages): a search
// writes the cells near its path, so scratch laid over a whole map holds
// memory for those alone. Laid over a box larger than its storage, it grows
// by at least an eighth, keeping the pages written (mremap), so a thread's
// scratch laid over one robot's map and then a larger one's is not written
// afresh; the searches' stamps say what a search wrote.
template <typename T>
class ScratchGrid {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  const CellBox& box() const { return box_; }
  void Relay(const CellBox& box) {
    box_ = box;
    const std::size_t bytes = static_cast<std::size_t>(box.CellCount()) * sizeof(T);
    if (bytes > storage_.bytes()) storage_.Resize(std::max(bytes, storage_.bytes() + storage_.bytes() / 8));
  }
  T& operator[](int flat) { return cells()[flat]; }
  const T& at(const CellIndex& cell) const {
    assert(box_.Contains(cell));
    return cells()[box_.Flat(cell)];
  }
  // The value at `cell`, zero bytes outside the box.
  T Get(const CellIndex& cell) const { return box_.Contains(cell) ? at(cell) : T{}; }

 private:
  T* cells() const { return static_cast<T*>(storage_.data()); }

  CellBox box_;
  ZeroPages storage_;
};

}  // namespace

struct PlannerScratch {
  OpenList open;
  std::uint32_t generation = 0;
  // Per cell its stamp and tentative cost, side by side: a search reads both.
  // A stamp of 0 is no search's.
  struct Node {
    std::uint32_t stamp;
    float cost;
  };
  ScratchGrid<Node> node;
  // The step (index into kSteps) that reached each cell; kNoStep at the
  // start. Read only where this search wrote it.
  ScratchGrid<std::uint8_t> parent_step;
};

PathPlanner::PathPlanner(const Costmap& costmap, const PathPlannerOptions& options)
    : costmap_(costmap),
      options_(options),
      unknown_is_free_(options.unknown_is_free),
      own_scratch_(options.thread_scratch ? nullptr : std::make_unique<PlannerScratch>()) {}

PathPlanner::~PathPlanner() = default;

PlannerScratch& PathPlanner::scratch() const {
  if (own_scratch_) return *own_scratch_;
  thread_local PlannerScratch thread_scratch;
  return thread_scratch;
}

std::uint32_t PathPlanner::open_stamp() const { return 2 * scratch().generation; }
std::uint32_t PathPlanner::closed_stamp() const { return 2 * scratch().generation + 1; }

float PathPlanner::EnterFactor(const CellIndex& cell, int flat) const {
  if (flat >= 0) {
    const CellClass cell_class = costmap_.map().ClassAt(flat);
    if (cell_class == CellClass::kFree) {
      return costmap_.IsTraversableAt(flat) ? static_cast<float>(costmap_.CostFactorAt(flat)) : 0.0f;
    }
    if (cell_class != CellClass::kUnknown) return 0.0f;  // Seen, so not a gap.
  }
  return UnknownEnterFactor(cell);
}

float PathPlanner::UnknownEnterFactor(const CellIndex& cell) const {
  const bool enterable = unknown_is_free_ ? costmap_.IsClearUnknown(cell)
                                          : options_.unknown_cost_factor > 0.0 && costmap_.IsUnseenGap(cell);
  return enterable ? static_cast<float>(UnknownCostFactor()) : 0.0f;
}

bool PathPlanner::CanPass(const CellIndex& cell) const {
  const OccupancyMap& map = costmap_.map();
  return EnterFactor(cell, map.box().Contains(cell) ? map.FlatOf(cell) : -1) > 0.0f;
}

bool PathPlanner::CanGoTo(const CellIndex& cell) const {
  return costmap_.IsTraversable(cell) || (unknown_is_free_ && costmap_.IsClearUnknown(cell));
}

double PathPlanner::CostFactor(int flat) const {
  if (flat >= 0 && costmap_.map().ClassAt(flat) != CellClass::kUnknown) return costmap_.CostFactorAt(flat);
  return UnknownCostFactor();
}

double PathPlanner::UnknownCostFactor() const { return unknown_is_free_ ? 1.0 : options_.unknown_cost_factor; }

bool PathPlanner::Search(const CellIndex& start, const std::optional<CellIndex>& goal, int max_expansions) {
  const CellBox& map_box = costmap_.map().box();
  // The map's cells; with unknown space free, also up to a goal beyond them.
  CellBox box = map_box;
  if (unknown_is_free_ && goal && !map_box.Contains(*goal)) {
    const int x0 = std::min(map_box.min.x, goal->x - 1), y0 = std::min(map_box.min.y, goal->y - 1);
    const int x1 = std::max(map_box.min.x + map_box.width, goal->x + 2);
    const int y1 = std::max(map_box.min.y + map_box.height, goal->y + 2);
    box = CellBox{{x0, y0}, x1 - x0, y1 - y0};
  }
  const OccupancyMap& map = costmap_.map();
  const auto map_flat = [&](const CellIndex& cell) { return map_box.Contains(cell) ? map.FlatOf(cell) : -1; };
  // Laid over this search's box afresh: what other searches left there is
  // stamped with earlier generations.
  PlannerScratch& scratch = this->scratch();
  ScratchGrid<PlannerScratch::Node>& node_ = scratch.node;
  ScratchGrid<std::uint8_t>& parent_step_ = scratch.parent_step;
  node_.Relay(box);
  parent_step_.Relay(box);
  ++scratch.generation;
  const std::uint32_t open = open_stamp(), closed = closed_stamp();
  last_expansion_count_ = 0;
  last_search_exhausted_ = false;
  last_search_left_start_ = false;
  if (!box.Contains(start)) return false;

  OpenList& open_list = scratch.open;
  open_list.clear();
  const int start_flat = box.Flat(start);
  node_[start_flat] = {open, 0.0f};
  parent_step_[start_flat] = kNoStep;
  const float weight = static_cast<float>(options_.heuristic_weight);
  open_list.Push(goal ? weight * Octile(start, *goal) : 0.0f, start_flat);
  const int goal_flat = goal && box.Contains(*goal) ? box.Flat(*goal) : -1;
  while (!open_list.empty()) {
    const auto [priority, flat] = open_list.Pop();
    const CellIndex cell = box.Unflat(flat);
    const float cell_cost = node_[flat].cost;
    const float heuristic = goal ? weight * Octile(cell, *goal) : 0.0f;
    // Each cell is expanded once (weighted A* without re-opening, which keeps
    // the suboptimality bound; with weight 1 the first expansion is optimal).
    if (node_[flat].stamp == closed || priority > cell_cost + heuristic + 1e-4f) continue;
    node_[flat].stamp = closed;
    if (++last_expansion_count_ > max_expansions) return false;
    if (flat != start_flat) last_search_left_start_ = true;
    if (flat == goal_flat) return true;
    // Each 4-neighbour's factor, asked once: each is also a corner of two
    // diagonal steps.
    float axis_factors[4] = {-1.0f, -1.0f, -1.0f, -1.0f};
    const auto axis_factor = [&](int index) {
      if (axis_factors[index] < 0.0f) {
        const CellIndex next{cell.x + kSteps[index].x, cell.y + kSteps[index].y};
        axis_factors[index] = EnterFactor(next, map_flat(next));
      }
      return axis_factors[index];
    };
    for (std::uint8_t step_index = 0; step_index < kNoStep; ++step_index) {
      const CellIndex& step = kSteps[step_index];
      const CellIndex next{cell.x + step.x, cell.y + step.y};
      if (!box.Contains(next)) continue;
      const int next_flat = box.Flat(next);
      const std::uint32_t next_stamp = node_[next_flat].stamp;
      if (next_stamp == closed) continue;
      const bool diagonal = step_index >= 4;
      // No corner cutting.
      if (diagonal && (axis_factor(step.x > 0 ? 0 : 1) == 0.0f || axis_factor(step.y > 0 ? 2 : 3) == 0.0f)) continue;
      // The goal is enterable by definition (a search from a goal back to a
      // robot pressed against a wall must still reach the robot).
      float factor;
      const int next_map_flat = map_flat(next);
      if (next_flat == goal_flat) {
        factor = static_cast<float>(CostFactor(next_map_flat));
      } else {
        factor = diagonal ? EnterFactor(next, next_map_flat) : axis_factor(step_index);
        if (factor == 0.0f) continue;
      }
      const float step_length = diagonal ? static_cast<float>(std::sqrt(2.0)) : 1.0f;
      const float next_cost = cell_cost + step_length * factor;
      if (next_stamp == open && node_[next_flat].cost <= next_cost) continue;
      node_[next_flat] = {open, next_cost};
      parent_step_[next_flat] = step_index;
      open_list.Push(next_cost + (goal ? weight * Octile(next, *goal) : 0.0f), next_flat);
    }
  }
  last_search_exhausted_ = true;
  return !goal;
}

std::optional<PlannedPath> PathPlanner::PlanPath(const Point2& start, const Point2& goal, PocketCheck pocket_check) {
  const OccupancyMap& map = costmap_.map();
  const CellIndex start_cell = map.CellOf(start), goal_cell = map.CellOf(goal);
  if (!CanGoTo(goal_cell)) return std::nullopt;
  const double cell_area = map.resolution() * map.resolution();
  const int pocket_cells = static_cast<int>(options_.pocket_check_area_m2 / cell_area);
  if (pocket_check == PocketCheck::kFirst && pocket_cells > 0 && !Search(goal_cell, start_cell, pocket_cells) &&
      last_search_exhausted_) {
    last_search_exhausted_ = false;  // What was exhausted is the goal's pocket, not the robot's reach.
    return std::nullopt;
  }
  if (!Search(start_cell, goal_cell)) return std::nullopt;
  return TracePath(goal_cell);
}

PlannedPath PathPlanner::TracePath(const CellIndex& goal) const {
  const OccupancyMap& map = costmap_.map();
  PlannedPath path;
  path.cost = scratch().node.at(goal).cost * map.resolution();
  CellIndex cell = goal;
  for (std::uint8_t step = scratch().parent_step.at(cell);; step = scratch().parent_step.at(cell)) {
    path.points.push_back(map.CenterOf(cell));
    if (step == kNoStep) break;
    cell = {cell.x - kSteps[step].x, cell.y - kSteps[step].y};
  }
  std::reverse(path.points.begin(), path.points.end());
  return path;
}

std::optional<PlannedPath> PathPlanner::PathFromLastSearch(const CellIndex& cell) const {
  if (!last_search_exhausted_ || !std::isfinite(CostTo(cell))) return std::nullopt;
  return TracePath(cell);
}

void PathPlanner::ComputeCostsFrom(const Point2& start) {
  Search(costmap_.map().CellOf(start), std::nullopt);
}

double PathPlanner::CostTo(const CellIndex& cell) const {
  if (scratch().node.Get(cell).stamp < open_stamp()) {
    return std::numeric_limits<double>::infinity();
  }
  return scratch().node.at(cell).cost * costmap_.map().resolution();
}

}  // namespace rendezvous
