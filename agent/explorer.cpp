#include "agent/explorer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rendezvous {
namespace {

// GoalHandling::kAuthors: with no frontier left, the turn on the spot before
// the one retry (move_controller.py turns at -1.3 rad/s and waits 3 s).
constexpr double kAuthorsTurnS = 3.0;
constexpr double kAuthorsTurnRateRps = -1.3;

}  // namespace

Explorer::Explorer(const ExplorerOptions& options, std::unique_ptr<ExplorationStrategy> strategy,
                   TimingStats* timing)
    : options_(options),
      strategy_(std::move(strategy)),
      timing_(timing),
      map_(options.mapping),
      costmap_(map_, options.costmap),
      frontier_detector_(map_),
      planner_(costmap_, options.planner),
      follower_({options.max_speed_mps, options.max_turn_rate_rps, options.lookahead_m}) {
  frontier_min_length_m_ = options.min_frontier_length_m;
  if (strategy_->uses_virtual_frontiers() || options.fbe_skips_traced_frontiers) {
    ExplorationTraceOptions trace = options.trace;
    trace.make_virtual_frontiers = strategy_->uses_virtual_frontiers();
    trace.frontier_length = options.frontier_length;
    trace_.emplace(options.mapping.resolution_m, trace);
  }
}

std::vector<CellClassChange> Explorer::IntegrateScan(const Pose2& pose, const LaserScan& scan) {
  std::vector<CellClassChange> changes;
  {
    ScopedTimer timer(timing_, "map_update");
    changes = map_.IntegrateScan(pose, scan);
    costmap_.Update(changes);
  }
  {
    ScopedTimer timer(timing_, "frontier_update");
    frontier_detector_.Update(changes);
  }
  has_scan_ = true;
  path_needs_check_ = true;
  return changes;
}

bool Explorer::IsBlacklisted(const Point2& point, double time_s, bool retry_all) const {
  return std::any_of(blacklist_.begin(), blacklist_.end(), [&](const BlacklistEntry& entry) {
    const bool active = entry.strikes >= options_.blacklist_strikes || (!retry_all && time_s < entry.retry_time_s);
    return active && (entry.point - point).norm() < options_.blacklist_radius_m;
  });
}

bool Explorer::Blacklist(const Point2& point, double time_s, bool for_good) {
  // Once on short frontiers, a failure weighs double: they are many, mostly
  // views through gaps, and full retries would keep the robot touring them
  // long after the last one that shows anything new. Through unknown space
  // (the last phase) each gets one try.
  const int strike = stats_.unknown_space_since_s    ? options_.blacklist_strikes
                     : stats_.short_frontiers_since_s ? 2
                                                      : 1;
  for (BlacklistEntry& entry : blacklist_) {
    if ((entry.point - point).norm() >= options_.blacklist_radius_m) continue;
    if (!for_good && time_s < entry.retry_time_s) return false;
    entry.strikes = for_good ? options_.blacklist_strikes : entry.strikes + strike;
    entry.retry_time_s = time_s + options_.blacklist_retry_s;
    return true;
  }
  blacklist_.push_back({point, for_good ? options_.blacklist_strikes : strike, time_s + options_.blacklist_retry_s});
  return true;
}

template <typename Accept>
std::optional<CellIndex> Explorer::SnapGoal(const Point2& centroid, const std::vector<CellIndex>& cells,
                                            const Accept& accept) const {
  const CellIndex centroid_cell = map_.CellOf(centroid);
  const int snap_cells = static_cast<int>(options_.goal_snap_radius_m / map_.resolution());
  std::optional<CellIndex> best;
  long best_squared = std::numeric_limits<long>::max();
  for (const CellIndex& cell : cells) {
    const long dx = cell.x - centroid_cell.x, dy = cell.y - centroid_cell.y;
    if (dx * dx + dy * dy < best_squared && accept(cell)) {
      best_squared = dx * dx + dy * dy;
      best = cell;
    }
  }
  // A cell on the frontier itself: driving there reveals what lies beyond
  // even when the centroid of a long, bent frontier lies far from it.
  if (best) return best;
  for (int dy = -snap_cells; dy <= snap_cells; ++dy) {
    for (int dx = -snap_cells; dx <= snap_cells; ++dx) {
      const CellIndex cell{centroid_cell.x + dx, centroid_cell.y + dy};
      if (dx * dx + dy * dy < best_squared && map_.IsFree(cell) && accept(cell)) {
        best_squared = dx * dx + dy * dy;
        best = cell;
      }
    }
  }
  return best;
}

void Explorer::AddCandidate(const Frontier& frontier, bool is_virtual, const Pose2& pose, double time_s, bool retry_all,
                            std::vector<Scored>* scored) {
  const bool by_path = options_.distance == FrontierDistance::kPath;
  // By path, the goal must be reachable; otherwise traversable is enough
  // here and reachability is settled when planning.
  const auto accept = [&](const CellIndex& cell) {
    return costmap_.IsComfortable(cell) && (!by_path || std::isfinite(planner_.CostTo(cell)));
  };
  std::optional<CellIndex> goal_cell;
  if (authors()) {
    // The centroid (none near it: move_base could not go there), unless the
    // robot is or was there: a frontier around the robot (a ring seen from
    // open space) has its centroid where the robot stands, and driving there
    // again would show nothing; then a cell of the frontier, as ours. With
    // unknown space free to plan through, an unknown centroid is a goal.
    const CellIndex exact = map_.CellOf(frontier.centroid);
    const std::optional<CellIndex> centroid_cell =
        options_.planner.unknown_is_free && costmap_.IsClearUnknown(exact) && !by_path
            ? std::optional<CellIndex>(exact)
            : SnapGoal(frontier.centroid, {}, accept);
    if (!centroid_cell) return;
    const Point2 centre = map_.CenterOf(*centroid_cell);
    if ((centre - pose.position()).norm() >= options_.goal_tolerance_m && !IsBlacklisted(centre, time_s, retry_all)) {
      goal_cell = centroid_cell;
    }
  }
  if (!goal_cell) goal_cell = SnapGoal(frontier.centroid, frontier.cells, accept);
  if (!goal_cell) return;
  FrontierCandidate candidate;
  candidate.goal = map_.CenterOf(*goal_cell);
  candidate.centroid = frontier.centroid;
  candidate.length_m = frontier.length_m;
  candidate.is_virtual = is_virtual;
  if (IsBlacklisted(candidate.goal, time_s, retry_all) ||
      (!authors() && IsBlacklisted(candidate.centroid, time_s, retry_all))) {
    return;
  }
  if (by_path) {
    candidate.distance_m = planner_.CostTo(*goal_cell);
  } else {
    double nearest = std::numeric_limits<double>::infinity();
    for (const CellIndex& cell : frontier.cells) {
      nearest = std::min(nearest, (map_.CenterOf(cell) - pose.position()).squaredNorm());
    }
    candidate.distance_m = std::sqrt(nearest);
  }
  scored->push_back({candidate, strategy_->Utility(candidate), &frontier});
}

std::vector<Explorer::Scored> Explorer::ScoreCandidates(const Pose2& pose, double time_s, bool retry_all,
                                                         bool skip_traced) {
  ScopedTimer timer(timing_, "frontier_extraction");
  if (options_.distance == FrontierDistance::kPath) planner_.ComputeCostsFrom(pose.position());
  std::vector<Scored> scored;
  real_frontiers_ = RealFrontiers();
  if (real_frontiers_.empty() && TakeShortFrontiers(time_s)) real_frontiers_ = RealFrontiers();
  for (const Frontier& frontier : real_frontiers_) {
    // FBR: a real frontier whose centroid the trace covers was seen recently enough.
    if (skip_traced && trace_ && trace_->Covers(frontier.centroid)) continue;
    AddCandidate(frontier, /*is_virtual=*/false, pose, time_s, retry_all, &scored);
  }
  for (InheritedFrontier& inherited : inherited_) {
    if (skip_traced && trace_ && trace_->Covers(inherited.frontier.centroid)) continue;
    const size_t before = scored.size();
    AddCandidate(inherited.frontier, /*is_virtual=*/false, pose, time_s, retry_all, &scored);
    if (scored.size() == before) continue;
    if (!inherited.utility) inherited.utility = 10.0 * scored.back().utility;
    scored.back().utility = *inherited.utility;
  }
  if (strategy_->uses_virtual_frontiers()) {
    for (const Frontier& frontier : trace_->virtual_frontiers()) {
      // The authors skip any candidate under the trace; ours clips virtual frontiers by it instead.
      if (skip_traced && authors() && trace_->Covers(frontier.centroid)) continue;
      AddCandidate(frontier, /*is_virtual=*/true, pose, time_s, retry_all, &scored);
    }
  }
  // Stable: equal utilities keep the detector's deterministic order.
  std::stable_sort(scored.begin(), scored.end(),
                   [](const Scored& a, const Scored& b) { return a.utility > b.utility; });
  return scored;
}

void Explorer::StartDriving(double time_s, const Pose2& pose, const Point2& goal, const Point2& candidate_goal,
                            PlannedPath path, double utility, bool is_virtual) {
  selection_failed_ = false;
  // A fresh selection (even of the goal that just timed out, retried because
  // nothing else is left) gets a full progress timeout; a replan or re-rank
  // while driving to the same goal does not.
  if (state_ != ExplorerState::kDriving || !goal_ || (*goal_ - goal).norm() > options_.goal_tolerance_m) {
    ++stats_.goals_selected;
    stats_.virtual_goals_selected += is_virtual;
    if (is_virtual && !stats_.first_virtual_goal_time_s) stats_.first_virtual_goal_time_s = time_s;
    best_goal_distance_m_ = (goal - pose.position()).norm();
    last_progress_time_s_ = time_s;
    if (authors() && state_ != ExplorerState::kDriving) {
      // Standing still counts while driving only (not while waiting or following).
      stuck_reference_ = pose.position();
      stuck_reference_time_s_ = last_moved_time_s_ = time_s;
    }
  }
  goal_ = goal;
  goal_candidate_ = candidate_goal;
  goal_utility_ = utility;
  goal_is_virtual_ = is_virtual;
  follower_.SetPath(std::move(path.points));
  state_ = ExplorerState::kDriving;
  path_needs_check_ = false;
}

bool Explorer::SelectGoal(double time_s, const Pose2& pose, bool keep_current_if_close) {
  std::vector<Scored> scored = ScoreCandidates(pose, time_s, false, true);
  next_reselect_time_s_ = time_s + options_.reselect_period_s;
  reselect_requested_ = false;
  // Frontiers under the trace are left while anything else is there, but
  // taken rather than standing idle: a robot starting in open space sees its
  // first frontier as a ring around it, centroid under its own trace.
  if (scored.empty() && !keep_current_if_close) scored = ScoreCandidates(pose, time_s, false, false);
  // Nothing new to try: retry what failed before, until it fails for good.
  if (scored.empty() && !keep_current_if_close && !authors()) scored = ScoreCandidates(pose, time_s, true, false);
  // Every long frontier failed: the short ones, before giving up; and when
  // those fail too, every frontier again with unknown space to plan through.
  if (scored.empty() && !keep_current_if_close && TakeShortFrontiers(time_s)) {
    scored = ScoreCandidates(pose, time_s, false, false);
  }
  if (scored.empty() && !keep_current_if_close && TakeUnknownSpace(time_s)) {
    scored = ScoreCandidates(pose, time_s, false, false);
  }
  if (scored.empty()) {
    if (keep_current_if_close) return false;
    if (authors()) {
      // Turn on the spot, try once more, then stop (move_controller.py).
      if (turned_for_frontiers_) {
        stats_.stopped_without_frontiers = true;
        Finish();
      } else {
        turned_for_frontiers_ = true;
        turn_end_time_s_ = time_s + kAuthorsTurnS;
      }
      return false;
    }
    // FBE is done when no frontier is left; FBR never is: forgotten poses
    // keep turning into virtual frontiers, so it waits for the next ones.
    if (!strategy_->uses_virtual_frontiers()) Finish();
    return false;
  }
  if (keep_current_if_close && goal_ && authors()) {
    // move_controller.py's updateGoal(), called only on these events: the
    // top candidate replaces the goal unless it is the same frontier (same
    // centroid); the same one that got no nearer since the previous call and
    // has not for progress_timeout_s is banned.
    const Scored& top = scored.front();
    const bool same = top.candidate.centroid == goal_centroid_;
    if (!same || top.candidate.distance_m < goal_frontier_distance_m_) {
      goal_frontier_distance_m_ = top.candidate.distance_m;
      last_progress_time_s_ = time_s;
    }
    if (same && time_s - last_progress_time_s_ > options_.progress_timeout_s) {
      stats_.goals_blacklisted_no_progress += Blacklist(top.candidate.goal, time_s, /*for_good=*/true);
      state_ = ExplorerState::kSelecting;
      return false;
    }
    if (same) return true;
  } else if (keep_current_if_close && goal_) {
    // Keep the current goal while its frontier exists and nothing clearly better appeared.
    for (const Scored& entry : scored) {
      if ((entry.candidate.goal - goal_candidate_).norm() > 1.0) continue;
      if (scored.front().utility < entry.utility + options_.switch_margin) return true;
      break;
    }
  }
  ScopedTimer timer(timing_, "planning");
  // With path distances, ScoreCandidates already searched from this pose.
  bool exhausted = options_.distance == FrontierDistance::kPath;
  for (size_t rank = 0; rank < scored.size(); ++rank) {
    if (!exhausted) {
      if (static_cast<int>(rank) == options_.max_plans_per_selection) break;
      ++stats_.plans;
      std::optional<PlannedPath> path = planner_.PlanPath(pose.position(), scored[rank].candidate.goal);
      if (path) {
        StartDriving(time_s, pose, scored[rank].candidate.goal, scored[rank].candidate.goal, std::move(*path),
                     scored[rank].utility, scored[rank].candidate.is_virtual);
        goal_centroid_ = scored[rank].candidate.centroid;
        goal_frontier_distance_m_ = scored[rank].candidate.distance_m;
        return true;
      }
      exhausted = planner_.last_search_exhausted();
      if (exhausted && !planner_.last_search_left_start()) {
        StartRecovery(time_s, pose);
        return false;
      }
      if (!exhausted) {  // The goal itself was not enterable; the next plan may exhaust.
        stats_.goals_blacklisted_unreachable += Blacklist(scored[rank].candidate.goal, time_s, authors());
        continue;
      }
    }
    // The failed (or Dijkstra) search reached everything reachable: move the
    // goal to a reachable cell of the same frontier (not with the authors'
    // centroid goals), or give the frontier up.
    const std::optional<CellIndex> reachable =
        authors() ? std::nullopt : SnapGoal(scored[rank].candidate.centroid, scored[rank].frontier->cells, [&](const CellIndex& cell) {
          return costmap_.IsComfortable(cell) && std::isfinite(planner_.CostTo(cell));
        });
    if (reachable && !IsBlacklisted(map_.CenterOf(*reachable), time_s, false)) {
      StartDriving(time_s, pose, map_.CenterOf(*reachable), scored[rank].candidate.goal,
                   *planner_.PathFromLastSearch(*reachable), scored[rank].utility, scored[rank].candidate.is_virtual);
      goal_centroid_ = scored[rank].candidate.centroid;
      goal_frontier_distance_m_ = scored[rank].candidate.distance_m;
      return true;
    }
    stats_.goals_blacklisted_unreachable += Blacklist(scored[rank].candidate.goal, time_s, authors());
  }
  return false;
}

bool Explorer::TakeShortFrontiers(double time_s) {
  if (!options_.short_frontiers_before_finishing || frontier_min_length_m_ <= options_.short_frontier_min_length_m) {
    return false;
  }
  frontier_min_length_m_ = options_.short_frontier_min_length_m;
  stats_.short_frontiers_since_s = time_s;
  return true;
}

bool Explorer::TakeUnknownSpace(double time_s) {
  if (!options_.short_frontiers_before_finishing || planner_.unknown_is_free() ||
      frontier_min_length_m_ > options_.short_frontier_min_length_m) {
    return false;
  }
  planner_.PlanThroughUnknown();
  stats_.unknown_space_since_s = time_s;
  blacklist_.clear();  // They failed without the unknown space.
  return true;
}

void Explorer::Finish() {
  state_ = ExplorerState::kFinished;
  goal_.reset();
  follower_.Clear();
}

bool Explorer::PathStillTraversable() const {
  const std::vector<Point2>& path = follower_.path();
  for (size_t i = follower_.index(); i < path.size(); ++i) {
    if (!planner_.CanPass(map_.CellOf(path[i]))) return false;
  }
  return true;
}

VelocityCommand Explorer::Step(double time_s, const Pose2& pose) {
  if (state_ == ExplorerState::kFinished || !has_scan_) return {};
  if (trace_) {
    ScopedTimer timer(timing_, "exploration_trace");
    trace_->Update(time_s, pose.position(), map_);
  }
  if (time_s < turn_end_time_s_) return {0.0, kAuthorsTurnRateRps};
  if (state_ == ExplorerState::kRecovering) {
    if (time_s < recovery_end_time_s_) return follower_.DriveToward(pose, recovery_target_);
    state_ = ExplorerState::kSelecting;
    stuck_reference_ = pose.position();
    stuck_reference_time_s_ = time_s;
  }

  if (state_ == ExplorerState::kDriving) {
    const double goal_distance = (*goal_ - pose.position()).norm();
    if (goal_distance < options_.goal_tolerance_m) {
      // Reached: whatever frontier is left here cannot be seen from here.
      ++stats_.goals_reached;
      inherited_.erase(std::remove_if(inherited_.begin(), inherited_.end(),
                                      [this](const InheritedFrontier& inherited) {
                                        return inherited.frontier.centroid == goal_centroid_;
                                      }),
                       inherited_.end());
      Blacklist(*goal_, time_s, /*for_good=*/true);
      // A stand-in for an unreachable cell of its frontier: that cell gets a strike.
      if ((goal_candidate_ - *goal_).norm() > options_.blacklist_radius_m) Blacklist(goal_candidate_, time_s, false);
      state_ = ExplorerState::kSelecting;
    } else {
      if (goal_distance < best_goal_distance_m_ - options_.progress_step_m) {
        best_goal_distance_m_ = goal_distance;
        last_progress_time_s_ = time_s;
      }
      // kAuthors checks progress only when it re-ranks (SelectGoal).
      if (!authors() && time_s - last_progress_time_s_ > options_.progress_timeout_s) {
        stats_.goals_blacklisted_no_progress += Blacklist(*goal_, time_s, authors());
        state_ = ExplorerState::kSelecting;
      } else if (authors() ? reselect_requested_ : time_s >= next_reselect_time_s_) {
        SelectGoal(time_s, pose, /*keep_current_if_close=*/true);
      } else if (path_needs_check_ && !PathStillTraversable()) {
        ScopedTimer timer(timing_, "planning");
        ++stats_.plans;
        std::optional<PlannedPath> path = planner_.PlanPath(pose.position(), *goal_);
        if (path) {
          StartDriving(time_s, pose, *goal_, goal_candidate_, std::move(*path), goal_utility_, goal_is_virtual_);
        } else {
          stats_.goals_blacklisted_unreachable += Blacklist(*goal_, time_s, authors());
          state_ = ExplorerState::kSelecting;
        }
      }
      path_needs_check_ = false;
    }
  }

  // After a selection that found nothing to drive to, wait before the next.
  if (state_ == ExplorerState::kSelecting && selection_failed_ && time_s < next_reselect_time_s_) return {};
  if (state_ == ExplorerState::kSelecting && !SelectGoal(time_s, pose, false)) {
    selection_failed_ = true;
    return state_ == ExplorerState::kRecovering ? follower_.DriveToward(pose, recovery_target_) : VelocityCommand{};
  }
  if (state_ != ExplorerState::kDriving) return {};

  if ((pose.position() - stuck_reference_).norm() > options_.stuck_distance_m) {
    stuck_reference_ = pose.position();
    stuck_reference_time_s_ = time_s;
    last_moved_time_s_ = time_s;
  } else if (authors()) {
    if (time_s - last_moved_time_s_ > options_.stuck_for_good_s) {
      stats_.stopped_stuck = true;
      Finish();
      return {};
    }
    if (time_s - stuck_reference_time_s_ > options_.stand_still_timeout_s) {
      reselect_requested_ = true;
      stuck_reference_time_s_ = time_s;
    }
  } else if (time_s - stuck_reference_time_s_ > options_.stuck_timeout_s) {
    StartRecovery(time_s, pose);
    return follower_.DriveToward(pose, recovery_target_);
  }
  return follower_.Command(pose);
}

void Explorer::MergeTeammate(const OccupancyMap& map, const SharedTrace* trace, const Pose2& other_in_this) {
  std::vector<CellClassChange> changes;
  {
    ScopedTimer timer(timing_, "map_merge");
    changes = map_.MergeFrom(map, other_in_this);
  }
  {
    ScopedTimer timer(timing_, "map_merge_costmap");
    costmap_.Update(changes);
  }
  {
    ScopedTimer timer(timing_, "map_merge_frontiers");
    frontier_detector_.Update(changes);
  }
  if (trace_ && trace) {
    ScopedTimer timer(timing_, "trace_merge");
    trace_->MergeFrom(*trace, other_in_this);
  }
  path_needs_check_ = true;
  next_reselect_time_s_ = 0.0;  // The goal may now be known: re-rank at once.
  reselect_requested_ = true;
}

void Explorer::MergeTeammateTrace(const SharedTrace& trace, const Pose2& other_in_this) {
  if (!trace_) return;
  {
    ScopedTimer timer(timing_, "trace_merge");
    trace_->MergeFrom(trace, other_in_this);
  }
  reselect_requested_ = true;
}

void Explorer::InheritFrontiers(std::vector<Frontier> frontiers) {
  for (Frontier& frontier : frontiers) inherited_.push_back({std::move(frontier), std::nullopt});
  reselect_requested_ = true;
}

VelocityCommand Explorer::Follow(double time_s, const Pose2& pose, const Point2& target, double distance_m) {
  if (state_ != ExplorerState::kSelecting) {
    state_ = ExplorerState::kSelecting;
    goal_.reset();
    follower_.Clear();
  }
  selection_failed_ = false;
  if (!in_world_) return {};
  // Close enough, and in sight: around a corner (a door) it keeps going,
  // or the radio's line of sight breaks and the cluster splits.
  if ((target - pose.position()).norm() <= distance_m && map_.ClearLine(pose.position(), target)) {
    follower_.Clear();
    return {};
  }
  // Replan every second; a failed plan (the leader not reachable in this
  // map yet) waits for the next second rather than searching every step.
  if (time_s >= next_follow_plan_time_s_ || (follower_.empty() && !follow_plan_failed_)) {
    ScopedTimer timer(timing_, "follow_planning");
    next_follow_plan_time_s_ = time_s + 1.0;
    // The leader's own cell is near walls as often as not: aim at the
    // nearest comfortable cell around it.
    const std::optional<CellIndex> cell =
        SnapGoal(target, {}, [&](const CellIndex& candidate) { return costmap_.IsComfortable(candidate); });
    std::optional<PlannedPath> path;
    if (cell) path = planner_.PlanPath(pose.position(), map_.CenterOf(*cell), PathPlanner::PocketCheck::kSkip);
    follower_.SetPath(path ? std::move(path->points) : std::vector<Point2>{});
    follow_plan_failed_ = !path;
  }
  return follower_.Command(pose);
}

void Explorer::SetInWorld(bool in_world) {
  in_world_ = in_world;
  if (!in_world_) follower_.Clear();
}

void Explorer::Hold(double time_s, const Pose2& pose) {
  last_progress_time_s_ = time_s;
  last_moved_time_s_ = time_s;
  stuck_reference_ = pose.position();
  stuck_reference_time_s_ = time_s;
}

void Explorer::StartRecovery(double time_s, const Pose2& pose) {
  ++stats_.recoveries;
  state_ = ExplorerState::kRecovering;
  recovery_end_time_s_ = time_s + options_.recovery_duration_s;
  // Still where the last recovery started (a quarter of its reach): its
  // direction did not work.
  constexpr double kSamePlace = 0.25;
  if (recovery_place_ && (pose.position() - *recovery_place_).norm() < kSamePlace) {
    const Point2 tried = recovery_target_ - *recovery_place_;
    if (tried.norm() > 1e-6) recovery_directions_tried_.push_back(tried.normalized());
  } else {
    recovery_directions_tried_.clear();
  }
  recovery_place_ = pose.position();
  recovery_target_ = MostOpenPoint(pose, recovery_directions_tried_);
  if (recovery_target_ == pose.position() && !recovery_directions_tried_.empty()) {
    recovery_directions_tried_.clear();  // Every way was tried: start over.
    recovery_target_ = MostOpenPoint(pose, recovery_directions_tried_);
  }
  stuck_reference_time_s_ = time_s;
}

Point2 Explorer::MostOpenPoint(const Pose2& pose, const std::vector<Point2>& tried) const {
  // Away from the walls the robot is pressed against (the mean of occupied
  // cells within 0.4 m), if free that way; else the heading, of 16, with the
  // longest run of free cells up to 1 m.
  constexpr double kNear = 0.4, kReach = 1.0;
  const double cos_tried = std::cos(M_PI / 6.0);
  const auto untried = [&](const Point2& direction) {
    return std::none_of(tried.begin(), tried.end(),
                        [&](const Point2& other) { return direction.dot(other) > cos_tried; });
  };
  const CellIndex center = map_.CellOf(pose.position());
  const int near_cells = static_cast<int>(std::ceil(kNear / map_.resolution()));
  Point2 push = Point2::Zero();
  for (int dy = -near_cells; dy <= near_cells; ++dy) {
    for (int dx = -near_cells; dx <= near_cells; ++dx) {
      if (map_.ClassOf({center.x + dx, center.y + dy}) != CellClass::kOccupied) continue;
      const Point2 away(-dx, -dy);
      const double distance = away.norm();
      if (distance > 0 && distance * map_.resolution() <= kNear) push += away / (distance * distance);
    }
  }
  const auto free_run = [&](const Point2& direction) {
    double run = 0.0;
    while (run < kReach && map_.IsFree(map_.CellOf(pose.position() + (run + map_.resolution()) * direction))) {
      run += map_.resolution();
    }
    return run;
  };
  if (push.norm() > 0) {
    const Point2 away = push.normalized();
    const double run = free_run(away);
    if (run >= 0.2 && untried(away)) return pose.position() + std::min(run, 0.5) * away;
  }
  constexpr int kHeadings = 16;
  double best_run = 0.0;
  Point2 best = pose.position();
  for (int heading = 0; heading < kHeadings; ++heading) {
    const double angle = pose.theta + heading * 2.0 * M_PI / kHeadings;
    const Point2 direction(std::cos(angle), std::sin(angle));
    if (!untried(direction)) continue;
    const double run = free_run(direction);
    if (run > best_run + 1e-9) {
      best_run = run;
      best = pose.position() + run * direction;
    }
  }
  return best;
}

}  // namespace rendezvous
