// Grid path planning on the robot's costmap: A* with the octile heuristic for
// one goal (Hart, Nilsson, Raphael 1968) and Dijkstra for path costs to every
// reachable cell (used when frontiers are ranked by path distance). 8-connected,
// no corner cutting. Search scratch is kept between calls and invalidated by a
// generation stamp, so a search costs only the cells it expands.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "agent/costmap.h"

namespace rendezvous {

// What a search writes: per cell its stamp, cost and parent step, and the
// open list. Its contents mean nothing between searches (a generation stamp
// invalidates them), so planners that never search at the same time may
// share one: batch mode's team, whose robots each plan within one step of
// their own on some thread, keeps one scratch per thread instead of one per
// robot. Its grids span the searched map's box but hold memory only for the
// pages searches have written (agent/path_planner.cpp, ScratchGrid).
struct PlannerScratch;

struct PathPlannerOptions {
  // Cost factor for driving through unseen gaps (Costmap::IsUnseenGap); 0
  // forbids it. Far from the robot, beams are further apart than a cell and
  // leave unseen cells between them; like ROS navfn's allow_unknown, planning
  // through them keeps frontiers seen through such space reachable, and the
  // path is re-checked as the robot sees more.
  double unknown_cost_factor = 2.0;
  // Every unknown cell outside the inscribed zone of what has been seen is
  // traversable at the cost of free space, and may be a goal: a ROS global
  // costmap whose obstacle layer does not track unknown space, as the
  // authors' move_base has it (their params set no track_unknown_space; the
  // ROS default is false: inferred, not read in their code).
  bool unknown_is_free = false;
  // Weighted A* (Pohl 1970): paths cost at most this factor more than the
  // shortest, for far fewer expansions. 1 gives exact shortest paths.
  double heuristic_weight = 1.5;
  // Before searching from the start, PlanPath searches from the goal over at
  // most this area: a goal enclosed in a smaller pocket (free space seen
  // through a gap too narrow to pass) is then known to be unreachable without
  // searching everything the robot can reach. 0 disables the check.
  double pocket_check_area_m2 = 50.0;
  // true: the planner searches in the scratch of the thread it runs on,
  // shared with every such planner on that thread (see PlannerScratch); a
  // search and the reading of its costs (CostTo, the path) must then happen
  // on one thread with no other such planner searching between. false: its own.
  bool thread_scratch = false;
};

struct PlannedPath {
  std::vector<Point2> points;  // Cell centres from start to goal.
  double cost = 0.0;           // Metres weighted by the costmap's factors.
};

class PathPlanner {
 public:
  PathPlanner(const Costmap& costmap, const PathPlannerOptions& options);
  ~PathPlanner();

  // Whether PlanPath first searches around the goal for a pocket (see
  // pocket_check_area_m2). The path is the same either way, since a goal is
  // reachable from the start exactly when the start is from the goal (steps
  // enter cells by the same test both ways); the check only makes a goal in
  // a pocket fail fast, and costs up to its area in expansions for every
  // other goal. kSkip is for goals that are seldom in a pocket, such as the
  // teammate a follower drives to.
  enum class PocketCheck { kFirst, kSkip };
  // Shortest path from `start` to `goal`, or nullopt when the goal is not
  // traversable (CanGoTo) or not reachable.
  std::optional<PlannedPath> PlanPath(const Point2& start, const Point2& goal,
                                      PocketCheck pocket_check = PocketCheck::kFirst);
  // Whether a path may end at `cell`: traversable, or with unknown_is_free
  // a clear unknown cell.
  bool CanGoTo(const CellIndex& cell) const;
  // Whether a path may pass through `cell`, as the search decides.
  bool CanPass(const CellIndex& cell) const;
  const PathPlannerOptions& options() const { return options_; }
  // Whether unknown space counts as free now (options().unknown_is_free, or
  // switched on by the explorer's last phase before finishing).
  bool unknown_is_free() const { return unknown_is_free_; }
  void PlanThroughUnknown() { unknown_is_free_ = true; }

  // Runs Dijkstra from `start` over everything reachable; afterwards CostTo
  // and PathFromLastSearch answer for any cell until the next search.
  void ComputeCostsFrom(const Point2& start);
  double CostTo(const CellIndex& cell) const;

  // Whether the last search visited every cell reachable from its start: a
  // Dijkstra search, or an A* search that failed. An exhausted search holds a
  // path to every reachable cell: the shortest with heuristic_weight 1
  // (consistent heuristic), within that weight of the shortest otherwise.
  bool last_search_exhausted() const { return last_search_exhausted_; }
  // Whether the last search reached any cell but its start. When not, the
  // robot is boxed in (its own map puts walls too close around it): no goal
  // is reachable, and that says nothing about the goals.
  bool last_search_left_start() const { return last_search_left_start_; }
  // The shortest path to `cell` from an exhausted last search, if reached.
  std::optional<PlannedPath> PathFromLastSearch(const CellIndex& cell) const;

  // Cells expanded by the last search, for benchmarks.
  int last_expansion_count() const { return last_expansion_count_; }

 private:
  // One search; with `goal` it stops there (A*), without it explores all
  // (Dijkstra). After `max_expansions` it gives up (false, not exhausted).
  bool Search(const CellIndex& start, const std::optional<CellIndex>& goal,
              int max_expansions = std::numeric_limits<int>::max());
  // The cost factor for entering `cell` (`flat` indexes the map's box, -1
  // for a cell outside it), 0 when the search may not.
  float EnterFactor(const CellIndex& cell, int flat) const;
  float UnknownEnterFactor(const CellIndex& cell) const;
  // The factor for entering `flat` (-1: outside the map) whether or not a
  // step may: a search's goal is entered either way.
  double CostFactor(int flat) const;
  // An unknown cell's, where a step may enter it.
  double UnknownCostFactor() const;
  // Follows parents from `goal` (visited by the last search) to the start.
  PlannedPath TracePath(const CellIndex& goal) const;

  // This search's stamps: a cell stamped at least open_stamp() has a
  // tentative cost this search, one stamped closed_stamp() was expanded.
  // Stamps of earlier searches are smaller.
  std::uint32_t open_stamp() const;
  std::uint32_t closed_stamp() const;
  // The scratch searches use: this thread's (thread_scratch) or its own.
  PlannerScratch& scratch() const;

  const Costmap& costmap_;
  const PathPlannerOptions options_;
  bool unknown_is_free_;
  const std::unique_ptr<PlannerScratch> own_scratch_;  // Null with thread_scratch.
  int last_expansion_count_ = 0;
  bool last_search_exhausted_ = false;
  bool last_search_left_start_ = false;
};

}  // namespace rendezvous
