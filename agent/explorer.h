// One robot's exploration loop: map every scan, keep the frontiers and the
// costmap current, choose a frontier with the strategy, plan to it with A*,
// follow the path, and handle the cases that stop real robots: goals that turn
// out unreachable or toward which it makes no progress (blacklisted), getting
// stuck (a recovery manoeuvre), and running out of frontiers (finished; with
// virtual frontiers, waiting for the next ones).
// All poses are in the robot's own map frame (its start pose).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "agent/costmap.h"
#include "agent/exploration_strategy.h"
#include "agent/exploration_trace.h"
#include "agent/frontier_detector.h"
#include "agent/occupancy_map.h"
#include "agent/path_follower.h"
#include "agent/path_planner.h"
#include "common/timing_stats.h"

namespace rendezvous {

enum class FrontierDistance { kStraightLine, kPath };

// How goals are chosen and kept.
//  * kOurs: the goal is the frontier's cell nearest its centroid; frontiers
//    are re-ranked every reselect_period_s (a new goal must win by
//    switch_margin); failures get strikes and are retried later; a robot that
//    does not move for stuck_timeout_s makes a recovery manoeuvre; with no
//    frontier left FBE finishes and FBR waits for virtual frontiers.
//  * kAuthors, as the authors' scripts/move_controller.py: the goal is the
//    frontier's centroid (the nearest comfortable cell within the snap
//    radius; none: the frontier is left out; where the robot is or was, as a
//    ring seen from open space has it: a cell as ours); kept until reached
//    or unreachable (both banned for good); no periodic re-ranking. It is
//    re-ranked only on a merge or after stand_still_timeout_s without
//    moving, as updateGoal() is called: the top candidate replaces it unless
//    it is the same frontier (same centroid), which is banned for good when
//    the robot is no nearer to it than at the previous re-rank and has not
//    been for progress_timeout_s. A robot that drives on, or whose goal
//    frontier changes, is never banned for lack of progress. Every candidate whose centroid the trace covers
//    is skipped, virtual ones too. No recovery manoeuvre: a robot that has
//    not moved for stuck_for_good_s stops for good. With no frontier left the
//    robot turns on the spot for 3 s, tries once more, then stops for good
//    (FBR too).
// Both: a frontier under the trace is taken when nothing else is left, so no
// robot stands idle while it knows a frontier (the authors' code would ban it).
enum class GoalHandling { kOurs, kAuthors };

struct ExplorerOptions {
  OccupancyMapOptions mapping;
  ExplorationTraceOptions trace;  // Used when the explorer keeps a trace (FBR).
  CostmapOptions costmap;
  PathPlannerOptions planner;
  double alpha = 0.25;  // Utility weight of frontier length against distance.
  // FBR only: virtual frontiers rank as if this much farther (0: the paper).
  double virtual_extra_distance_m = 0.0;
  // FBE only, an ablation (not Yamauchi's FBE): keep an exploration trace as
  // FBR does and skip the real frontiers whose centroid it covers, still
  // ranking real frontiers only, until only frontiers under its trace are
  // left: it takes those then, and finishes when no frontier is left. Until
  // then it drives as explore-first FBR, which takes a virtual frontier over
  // a traced real one when it has one.
  bool fbe_skips_traced_frontiers = false;
  double min_frontier_length_m = 1.5;
  // When no real frontier of min_frontier_length_m is left, take the real
  // frontiers down to short_frontier_min_length_m (from then on) before FBE
  // finishes or FBR is left with virtual frontiers only: doors narrower than
  // min_frontier_length_m otherwise leave whole rooms unseen (explore_lite's
  // "exploration stops early"). And when those fail too, plan through
  // unknown space (as ROS navfn's allow_unknown, its default) and try every
  // frontier again: a robot whose only way out is seen through a gap at a
  // grazing angle otherwise never leaves its first room. Not in the
  // authors' explore_lite (config/authors.json turns it off).
  bool short_frontiers_before_finishing = true;
  double short_frontier_min_length_m = 0.75;
  // kCells: explore_lite's and the authors' measure; for real and virtual frontiers.
  FrontierLength frontier_length = FrontierLength::kCells;
  // kStraightLine: to the frontier's nearest cell, as in the authors' code.
  FrontierDistance distance = FrontierDistance::kStraightLine;
  GoalHandling goal_handling = GoalHandling::kOurs;
  double stand_still_timeout_s = 10.0;  // kAuthors.
  double stuck_for_good_s = 60.0;       // kAuthors.
  double goal_snap_radius_m = 1.0;  // How far a centroid may move to a traversable cell.
  double goal_tolerance_m = 0.3;
  double reselect_period_s = 2.0;   // How often a driving robot re-ranks frontiers.
  double switch_margin = 1.0;       // Utility a new goal must gain to replace the current one.
  double progress_timeout_s = 15.0; // No progress this long: blacklist the goal.
  double progress_step_m = 0.2;     // Getting this much closer counts as progress.
  double blacklist_radius_m = 0.5;
  // A goal that failed (unreachable, no progress) is retried after this long,
  // and given up for good after blacklist_strikes failures near the same
  // place: what is unreachable from far away often is not once seen closer.
  double blacklist_retry_s = 60.0;
  int blacklist_strikes = 3;
  int max_plans_per_selection = 6;  // Bounds A* calls per selection; the rest wait.
  double max_speed_mps = 0.3;
  double max_turn_rate_rps = 1.5;
  double lookahead_m = 0.25;  // Short: pure pursuit cuts corners by about this much (PathFollower).
  double stuck_timeout_s = 5.0;     // Moved less than stuck_distance_m in this time: recover.
  double stuck_distance_m = 0.05;
  double recovery_duration_s = 4.0;  // Driving toward the most open direction.
};

enum class ExplorerState { kSelecting, kDriving, kRecovering, kFinished };

// Counters a run reports.
struct ExplorerStats {
  int goals_selected = 0;
  int goals_reached = 0;
  // Strikes (see ExplorerOptions::blacklist_strikes) given to goals found
  // unreachable, or driven toward with no progress.
  int goals_blacklisted_unreachable = 0;
  int goals_blacklisted_no_progress = 0;
  int recoveries = 0;
  int plans = 0;
  int virtual_goals_selected = 0;
  std::optional<double> first_virtual_goal_time_s;  // When a virtual frontier was first chosen (FBR).
  // kAuthors: stopped for good, having not moved for stuck_for_good_s (a
  // permanent navigation failure), or with no frontier left after its retry.
  bool stopped_stuck = false;
  bool stopped_without_frontiers = false;
  // When it ran out of frontiers of min_frontier_length_m and took shorter ones.
  std::optional<double> short_frontiers_since_s;
  // When, those failing too, it planned through unknown space (ExplorerOptions).
  std::optional<double> unknown_space_since_s;
};

class Explorer {
 public:
  // `timing` may be null; when set, component times are recorded into it.
  Explorer(const ExplorerOptions& options, std::unique_ptr<ExplorationStrategy> strategy,
           TimingStats* timing = nullptr);
  Explorer(const Explorer&) = delete;
  Explorer& operator=(const Explorer&) = delete;

  // Integrates a scan taken at `pose`; returns the map's class changes.
  std::vector<CellClassChange> IntegrateScan(const Pose2& pose, const LaserScan& scan);

  // One control step at `time_s` with the robot at `pose`.
  VelocityCommand Step(double time_s, const Pose2& pose);

  // Merges a teammate's map and (if both keep one) exploration trace; their
  // frame is `other_in_this` in this robot's map frame.
  void MergeTeammate(const OccupancyMap& map, const SharedTrace* trace, const Pose2& other_in_this);

  // The authors' cluster model, where a leader keeps navigating on its own
  // map (move_controller.py): a teammate's trace joins this one's
  // (blob_area.py:24-35) and, for FBR, its real frontiers (this map's
  // frame) are inherited (move_controller.py:73-86), ranked with a utility
  // fixed when they are first ranked, ten times what it is then; one is
  // dropped once reached (lines 31-35).
  void MergeTeammateTrace(const SharedTrace& trace, const Pose2& other_in_this);
  void InheritFrontiers(std::vector<Frontier> frontiers);
  int inherited_frontier_count() const { return static_cast<int>(inherited_.size()); }
  bool uses_virtual_frontiers() const { return strategy_->uses_virtual_frontiers(); }

  // Follower mode, instead of Step: drive to within `distance_m` of `target`
  // (this map's frame). The explorer drops its own goal and selects a new
  // one when Step is called again. Out of the world it does only that, and
  // commands nothing.
  VelocityCommand Follow(double time_s, const Pose2& pose, const Point2& target, double distance_m);
  // Whether the robot is in the world (the authors' cluster model takes a
  // follower out of it soon after it joins, and in the deployment a split
  // brings it back; simulator/world/live_world.h). Out of it nothing it
  // commands would move it, so it no longer plans to follow (the search
  // every follower repeats every second) and its path is dropped; it still
  // maps what it is sent and talks with its team. Back in, it plans at its
  // next Follow.
  void SetInWorld(bool in_world);
  bool in_world() const { return in_world_; }

  // The robot is stopped on purpose at `pose` (its team waits): the time
  // spent is neither lack of progress toward the goal nor being stuck.
  void Hold(double time_s, const Pose2& pose);

  ExplorerState state() const { return state_; }
  bool finished() const { return state_ == ExplorerState::kFinished; }
  const std::optional<Point2>& goal() const { return goal_; }
  const std::vector<Point2>& path() const { return follower_.path(); }
  // The path being driven and the controller driving it (a copy coasts on).
  const PathFollower& follower() const { return follower_; }
  const ExplorerStats& stats() const { return stats_; }
  const OccupancyMap& map() const { return map_; }
  const FrontierDetector& frontiers() const { return frontier_detector_; }
  // The real frontiers at least min_frontier_length_m long (or, once it ran
  // out of those, short_frontier_min_length_m), as ranking sees them.
  std::vector<Frontier> RealFrontiers() {
    return frontier_detector_.ExtractFrontiers(frontier_min_length_m_, options_.frontier_length);
  }
  // The exploration trace: FBR's, or FBE's with fbe_skips_traced_frontiers.
  const std::optional<ExplorationTrace>& trace() const { return trace_; }


 private:
  // A place the robot gave up on, for now (strikes < blacklist_strikes) or for good.
  struct BlacklistEntry {
    Point2 point;
    int strikes = 0;
    double retry_time_s = 0.0;
  };
  struct Scored {
    FrontierCandidate candidate;
    double utility;
    // The frontier: one of real_frontiers_ or of the trace's virtual ones,
    // both left alone until the next ScoreCandidates.
    const Frontier* frontier;
  };
  // Scores `frontier` into `scored` unless it has no acceptable goal or is blacklisted.
  void AddCandidate(const Frontier& frontier, bool is_virtual, const Pose2& pose, double time_s, bool retry_all,
                    std::vector<Scored>* scored);
  // `retry_all` ignores temporary blacklisting (used when nothing else is left);
  // `skip_traced` leaves out the real frontiers whose centroid the trace covers.
  std::vector<Scored> ScoreCandidates(const Pose2& pose, double time_s, bool retry_all, bool skip_traced);
  // The cell nearest the centroid that `accept` approves: one of the
  // frontier's own cells, or else a free cell within the snap radius.
  template <typename Accept>
  std::optional<CellIndex> SnapGoal(const Point2& centroid, const std::vector<CellIndex>& cells,
                                    const Accept& accept) const;
  bool IsBlacklisted(const Point2& point, double time_s, bool retry_all) const;
  // Chooses and plans to a new goal; false when none could be planned this step.
  bool SelectGoal(double time_s, const Pose2& pose, bool keep_current_if_close);
  // `candidate_goal` is the ranked candidate's goal that `goal` stands for
  // (another cell of the same frontier when that one was unreachable).
  void StartDriving(double time_s, const Pose2& pose, const Point2& goal, const Point2& candidate_goal,
                    PlannedPath path, double utility, bool is_virtual);
  // Adds a strike at `point`; `for_good` gives it up at once. Returns false
  // when it adds none: a retry of a place still waiting out its last strike
  // (tried again because nothing else was left) is no new evidence.
  bool Blacklist(const Point2& point, double time_s, bool for_good);
  bool PathStillTraversable() const;
  // Drives toward the most open direction for recovery_duration_s. A
  // recovery that starts where the last one did (it did not get the robot
  // out: something its map does not show blocks that way) takes another
  // direction than each one tried there.
  void StartRecovery(double time_s, const Pose2& pose);
  // A point up to 1 m away in the most open direction not within 30 degrees
  // of a direction in `tried` (for recovery); the robot's own position when
  // no such direction is free.
  Point2 MostOpenPoint(const Pose2& pose, const std::vector<Point2>& tried) const;

  const ExplorerOptions options_;
  const std::unique_ptr<ExplorationStrategy> strategy_;
  TimingStats* const timing_;
  OccupancyMap map_;
  Costmap costmap_;
  FrontierDetector frontier_detector_;
  PathPlanner planner_;
  std::optional<ExplorationTrace> trace_;

  bool authors() const { return options_.goal_handling == GoalHandling::kAuthors; }
  // With short_frontiers_before_finishing, the first time: from now on
  // frontiers down to short_frontier_min_length_m count. Whether it changed.
  bool TakeShortFrontiers(double time_s);
  // Then, the first time: the planner plans through unknown space and
  // every frontier is off the blacklist. Whether it changed.
  bool TakeUnknownSpace(double time_s);
  // Stops the robot for good (kFinished).
  void Finish();

  ExplorerState state_ = ExplorerState::kSelecting;
  bool reselect_requested_ = false;  // kAuthors: re-rank at the next step (a merge, standing still).
  bool turned_for_frontiers_ = false;  // kAuthors: the one turn with no frontier left was made.
  double turn_end_time_s_ = -1.0;
  double last_moved_time_s_ = 0.0;  // kAuthors: when the robot last moved stuck_distance_m.
  bool has_scan_ = false;
  bool path_needs_check_ = false;
  bool selection_failed_ = false;  // The last selection found no goal to drive to.
  std::optional<Point2> goal_;
  // The candidate goal the current goal was chosen for: re-ranking keeps the
  // goal while that candidate stays best, without planning to it again.
  Point2 goal_candidate_ = Point2::Zero();
  // kAuthors: the goal frontier's centroid, and the robot's distance to the
  // frontier when SelectGoal last re-ranked (progress is judged then only).
  Point2 goal_centroid_ = Point2::Zero();
  double goal_frontier_distance_m_ = 0.0;
  double goal_utility_ = 0.0;
  bool goal_is_virtual_ = false;
  PathFollower follower_;
  std::vector<BlacklistEntry> blacklist_;
  std::vector<Frontier> real_frontiers_;  // The last ScoreCandidates' extraction.
  struct InheritedFrontier {
    Frontier frontier;
    std::optional<double> utility;  // Fixed when first ranked.
  };
  std::vector<InheritedFrontier> inherited_;
  double next_reselect_time_s_ = 0.0;
  double best_goal_distance_m_ = 0.0;
  double last_progress_time_s_ = 0.0;
  Point2 stuck_reference_ = Point2::Zero();
  double stuck_reference_time_s_ = 0.0;
  double recovery_end_time_s_ = 0.0;
  bool follow_plan_failed_ = false;
  double next_follow_plan_time_s_ = 0.0;
  bool in_world_ = true;
  Point2 recovery_target_ = Point2::Zero();
  // Where the last recovery started, and the directions (unit vectors)
  // recoveries there have tried without getting the robot away.
  std::optional<Point2> recovery_place_;
  std::vector<Point2> recovery_directions_tried_;
  ExplorerStats stats_;
  double frontier_min_length_m_;  // min_frontier_length_m, or short_frontier_min_length_m once out of those.
};

}  // namespace rendezvous
