#include <cstdio>
#include <cstdlib>
#include "agent/explorer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rendezvous {

Explorer::Explorer(const ExplorerOptions& options, std::unique_ptr<ExplorationStrategy> strategy,
                   TimingStats* timing)
    : options_(options),
      strategy_(std::move(strategy)),
      timing_(timing),
      map_(options.mapping),
      costmap_(map_, options.costmap),
      frontier_detector_(map_),
      planner_(costmap_, options.planner) {}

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

bool Explorer::IsBlacklisted(const Point2& point) const {
  return std::any_of(blacklist_.begin(), blacklist_.end(), [&](const Point2& bad) {
    return (bad - point).norm() < options_.blacklist_radius_m;
  });
}

std::vector<Explorer::Scored> Explorer::ScoreCandidates(const Pose2& pose) {
  ScopedTimer timer(timing_, "frontier_extraction");
  const std::vector<Frontier> frontiers =
      frontier_detector_.ExtractFrontiers(options_.min_frontier_length_m);
  if (options_.distance == FrontierDistance::kPath) planner_.ComputeCostsFrom(pose.position());
  const int snap_cells = static_cast<int>(options_.goal_snap_radius_m / map_.resolution());
  std::vector<Scored> scored;
  for (const Frontier& frontier : frontiers) {
    // Snap the centroid to the nearest traversable cell of the frontier itself,
    // or failing that to any traversable cell near the centroid.
    const CellIndex centroid_cell = map_.CellOf(frontier.centroid);
    std::optional<CellIndex> goal_cell;
    int best_squared = std::numeric_limits<int>::max();
    for (const CellIndex& cell : frontier.cells) {
      const int squared = (cell.x - centroid_cell.x) * (cell.x - centroid_cell.x) +
                          (cell.y - centroid_cell.y) * (cell.y - centroid_cell.y);
      if (squared < best_squared && costmap_.IsTraversable(cell)) {
        best_squared = squared;
        goal_cell = cell;
      }
    }
    if (!goal_cell || best_squared > snap_cells * snap_cells) {
      goal_cell = NearestTraversable(costmap_, centroid_cell, snap_cells);
    }
    if (!goal_cell) continue;
    FrontierCandidate candidate;
    candidate.goal = map_.CenterOf(*goal_cell);
    candidate.centroid = frontier.centroid;
    candidate.length_m = frontier.length_m;
    if (IsBlacklisted(candidate.goal) || IsBlacklisted(candidate.centroid)) continue;
    if (options_.distance == FrontierDistance::kPath) {
      candidate.distance_m = planner_.CostTo(*goal_cell);
      if (!std::isfinite(candidate.distance_m)) continue;  // Unreachable.
    } else {
      double nearest = std::numeric_limits<double>::infinity();
      for (const CellIndex& cell : frontier.cells) {
        nearest = std::min(nearest, (map_.CenterOf(cell) - pose.position()).squaredNorm());
      }
      candidate.distance_m = std::sqrt(nearest);
    }
    scored.push_back({candidate, strategy_->Utility(candidate)});
  }
  // Stable: equal utilities keep the detector's deterministic order.
  std::stable_sort(scored.begin(), scored.end(),
                   [](const Scored& a, const Scored& b) { return a.utility > b.utility; });
  return scored;
}

std::vector<FrontierCandidate> Explorer::RankedCandidates(const Pose2& pose) {
  std::vector<FrontierCandidate> ranked;
  for (const Scored& scored : ScoreCandidates(pose)) ranked.push_back(scored.candidate);
  return ranked;
}

void Explorer::StartDriving(double time_s, const Pose2& pose, const Point2& goal, PlannedPath path,
                            double utility) {
  if (!goal_ || (*goal_ - goal).norm() > options_.goal_tolerance_m) {
    ++stats_.goals_selected;
    best_goal_distance_m_ = (goal - pose.position()).norm();
    last_progress_time_s_ = time_s;
  }
  goal_ = goal;
  goal_utility_ = utility;
  path_ = std::move(path.points);
  path_index_ = 0;
  state_ = ExplorerState::kDriving;
  path_needs_check_ = false;
}

bool Explorer::SelectGoal(double time_s, const Pose2& pose, bool keep_current_if_close) {
  const std::vector<Scored> scored = ScoreCandidates(pose);
  next_reselect_time_s_ = time_s + options_.reselect_period_s;
  if (getenv("DBG")) fprintf(stderr, "t=%.1f select keep=%d frontiers=%zu candidates=%zu blacklist=%zu pose=%.2f,%.2f\n", time_s, keep_current_if_close, frontier_detector_.ExtractFrontiers(options_.min_frontier_length_m).size(), scored.size(), blacklist_.size(), pose.x, pose.y);
  if (scored.empty()) {
    if (!keep_current_if_close) {
      state_ = ExplorerState::kFinished;
      goal_.reset();
      path_.clear();
    }
    return false;
  }
  if (keep_current_if_close && goal_) {
    // Keep the current goal while its frontier exists and nothing clearly better appeared.
    for (const Scored& entry : scored) {
      if ((entry.candidate.goal - *goal_).norm() > 1.0) continue;
      if (scored.front().utility < entry.utility + options_.switch_margin) return true;
      break;
    }
  }
  ScopedTimer timer(timing_, "planning");
  int plans = 0;
  for (const Scored& entry : scored) {
    if (plans++ == options_.max_plans_per_selection) break;
    ++stats_.plans;
    std::optional<PlannedPath> path = planner_.PlanPath(pose.position(), entry.candidate.goal);
    if (getenv("DBG")) fprintf(stderr, "  plan %d expansions %d dist %.1f box %dx%d\n", (bool)path, planner_.last_expansion_count(), entry.candidate.distance_m, map_.box().width, map_.box().height);
    if (path) {
      StartDriving(time_s, pose, entry.candidate.goal, std::move(*path), entry.utility);
      return true;
    }
    Blacklist(entry.candidate.goal);
    if (getenv("DBG")) fprintf(stderr, "  unreachable goal %.2f,%.2f expansions %d start traversable %d lethal %d\n", entry.candidate.goal.x(), entry.candidate.goal.y(), planner_.last_expansion_count(), costmap_.IsTraversable(map_.CellOf(pose.position())), costmap_.IsFreeButLethal(map_.CellOf(pose.position())));
    ++stats_.goals_blacklisted_unreachable;
  }
  return false;
}

bool Explorer::PathStillTraversable() const {
  for (size_t i = path_index_; i < path_.size(); ++i) {
    const CellIndex cell = map_.CellOf(path_[i]);
    if (!costmap_.IsTraversable(cell) && !costmap_.IsFreeButLethal(cell) &&
        !(options_.planner.unknown_cost_factor > 0.0 && costmap_.IsUnseenGap(cell))) {
      return false;
    }
  }
  return true;
}

VelocityCommand Explorer::FollowPath(const Pose2& pose) {
  // Advance to the path point nearest the robot, looking a little ahead only,
  // so a path that doubles back is followed in order.
  const Point2 position = pose.position();
  size_t nearest = path_index_;
  double nearest_distance = std::numeric_limits<double>::infinity();
  for (size_t i = path_index_; i < path_.size() && i < path_index_ + 40; ++i) {
    const double distance = (path_[i] - position).norm();
    if (distance < nearest_distance) {
      nearest_distance = distance;
      nearest = i;
    }
  }
  path_index_ = nearest;
  size_t target = path_index_;
  while (target + 1 < path_.size() && (path_[target] - position).norm() < options_.lookahead_m) {
    ++target;
  }
  const Point2 delta = path_[target] - position;
  const double heading_error = NormalizeAngle(std::atan2(delta.y(), delta.x()) - pose.theta);
  constexpr double kTurnInPlace = 0.8;  // Radians; beyond this the robot turns on the spot.
  VelocityCommand command;
  command.angular_rps =
      std::clamp(2.0 * heading_error, -options_.max_turn_rate_rps, options_.max_turn_rate_rps);
  command.linear_mps =
      options_.max_speed_mps * std::max(0.0, 1.0 - std::abs(heading_error) / kTurnInPlace);
  return command;
}

VelocityCommand Explorer::Step(double time_s, const Pose2& pose) {
  if (state_ == ExplorerState::kFinished || !has_scan_) return {};
  if (state_ == ExplorerState::kRecovering) {
    if (time_s < recovery_end_time_s_) return {-0.5 * options_.max_speed_mps, 0.8 * options_.max_turn_rate_rps};
    state_ = ExplorerState::kSelecting;
    stuck_reference_ = pose.position();
    stuck_reference_time_s_ = time_s;
  }

  if (state_ == ExplorerState::kDriving) {
    const double goal_distance = (*goal_ - pose.position()).norm();
    if (goal_distance < options_.goal_tolerance_m) {
      // Reached: whatever frontier is left here cannot be seen from here.
      ++stats_.goals_reached;
      Blacklist(*goal_);
      state_ = ExplorerState::kSelecting;
    } else {
      if (goal_distance < best_goal_distance_m_ - options_.progress_step_m) {
        best_goal_distance_m_ = goal_distance;
        last_progress_time_s_ = time_s;
      }
      if (time_s - last_progress_time_s_ > options_.progress_timeout_s) {
        ++stats_.goals_blacklisted_no_progress;
        Blacklist(*goal_);
        state_ = ExplorerState::kSelecting;
      } else if (time_s >= next_reselect_time_s_) {
        SelectGoal(time_s, pose, /*keep_current_if_close=*/true);
      } else if (path_needs_check_ && !PathStillTraversable()) {
        ScopedTimer timer(timing_, "planning");
        ++stats_.plans;
        std::optional<PlannedPath> path = planner_.PlanPath(pose.position(), *goal_);
        if (path) {
          StartDriving(time_s, pose, *goal_, std::move(*path), goal_utility_);
        } else {
          ++stats_.goals_blacklisted_unreachable;
          Blacklist(*goal_);
          state_ = ExplorerState::kSelecting;
        }
      }
      path_needs_check_ = false;
    }
  }

  if (state_ == ExplorerState::kSelecting && !SelectGoal(time_s, pose, false)) return {};
  if (state_ != ExplorerState::kDriving) return {};

  if ((pose.position() - stuck_reference_).norm() > options_.stuck_distance_m) {
    stuck_reference_ = pose.position();
    stuck_reference_time_s_ = time_s;
  } else if (time_s - stuck_reference_time_s_ > options_.stuck_timeout_s) {
    ++stats_.recoveries;
    state_ = ExplorerState::kRecovering;
    recovery_end_time_s_ = time_s + options_.recovery_duration_s;
    stuck_reference_time_s_ = time_s;
    return {-0.5 * options_.max_speed_mps, 0.8 * options_.max_turn_rate_rps};
  }
  return FollowPath(pose);
}

}  // namespace rendezvous
