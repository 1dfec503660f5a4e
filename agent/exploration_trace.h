// The exploration trace and information decay of frontier-based rendezvous
// (FBR; Tellaroli et al., "Frontier-Based Exploration for Multi-Robot
// Rendezvous in Communication-Restricted Unknown Environments", Sec. III).
// The trace is the union of discs around the robot's recent poses (one every
// pose_period_s). Poses older than decay_time_s are forgotten; every
// poses_per_virtual_frontier forgotten poses, the contour of (their discs
// minus the remaining trace) inside known free space becomes virtual
// frontiers, which lure the robot back to places it has not seen for a while
// (and so toward teammates who may have passed there). Virtual frontiers are
// clipped by the trace at every update and dropped when shorter than the
// minimum length. Cells are those of the robot's map (same frame and size).
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "agent/disc_rows.h"
#include "agent/frontier_detector.h"
#include "agent/growable_grid.h"
#include "agent/occupancy_map.h"

namespace rendezvous {

// Where virtual frontiers come from.
//  * kBatchContour (ours): every poses_per_virtual_frontier forgotten poses,
//    the contour of their discs minus the remaining trace, in known free space.
//  * kAuthors (scripts/blob_area.py): on every poses_per_virtual_frontier-th
//    forgetting, only the disc forgotten then: the remaining trace's edge
//    inside it (an arc of a few metres; here the uncovered cells of the disc
//    next to a covered one), not masked by the map.
enum class VirtualFrontierGeometry { kBatchContour, kAuthors };

struct ExplorationTraceOptions {
  double pose_period_s = 2.0;
  double footprint_radius_m = 1.5;
  double decay_time_s = 333.0;  // 1 / 0.003 in the authors' code.
  int poses_per_virtual_frontier = 9;
  double min_virtual_frontier_length_m = 1.5;
  VirtualFrontierGeometry geometry = VirtualFrontierGeometry::kBatchContour;
  // False: a trace of poses only, which makes and takes no virtual frontiers
  // (FBE's ablation in ExplorerOptions::fbe_skips_traced_frontiers).
  bool make_virtual_frontiers = true;
  FrontierLength frontier_length = FrontierLength::kCells;  // Set by the explorer.
};

struct TracePose {
  double time_s;
  Point2 position;  // In the map frame.
};

// What a robot gives its teammates of its trace, in its map frame and cells:
// the remembered poses (time-ordered) and the virtual frontiers. The
// coverage follows from the poses, so a snapshot carries no grid.
struct SharedTrace {
  std::vector<TracePose> poses;
  std::vector<Frontier> virtual_frontiers;
};

class ExplorationTrace {
 public:
  ExplorationTrace(double resolution_m, const ExplorationTraceOptions& options);

  double resolution() const { return resolution_m_; }
  // Records the robot at `position` when a pose period has passed, forgets
  // poses older than the decay time (turning every batch of them into
  // virtual frontiers, against `map`'s free space) and clips the virtual
  // frontiers by the trace.
  void Update(double time_s, const Point2& position, const OccupancyMap& map);

  // Adds a teammate's remembered poses (their positions mapped by
  // `other_in_this` into this trace's frame, times kept) and virtual
  // frontiers; virtual frontiers inside either robot's trace are then clipped.
  void MergeFrom(const SharedTrace& other, const Pose2& other_in_this);
  SharedTrace Shared() const;

  // Whether `cell` lies inside the disc of a remembered pose.
  bool Covers(const CellIndex& cell) const { return coverage_count_.Get(cell) > 0; }
  bool Covers(const Point2& point) const { return Covers(CellOf(point)); }

  const std::vector<Frontier>& virtual_frontiers() const { return virtual_frontiers_; }
  const std::deque<TracePose>& remembered_poses() const { return remembered_; }
  const ExplorationTraceOptions& options() const { return options_; }

 private:
  CellIndex CellOf(const Point2& point) const;
  // The box around the disc of a pose at `center`.
  CellBox DiscBox(const Point2& center) const;
  void Stamp(const Point2& center, int delta);
  void AddVirtualFrontiers(const OccupancyMap& map);
  void AppendVirtualFrontier(Frontier frontier);
  // Removes the cells the trace covers from the virtual frontiers whose cells
  // reach into `changed`, the only place where coverage grew since the last
  // clip (after a clip no virtual frontier cell is covered).
  void ClipVirtualFrontiers(const CellBox& changed);
  // Splits `cells` into 8-connected pieces at least the minimum length long.
  std::vector<Frontier> Pieces(const std::vector<CellIndex>& cells) const;

  const double resolution_m_;
  const ExplorationTraceOptions options_;
  std::vector<DiscRow> disc_;  // The footprint.
  GrowableGrid<std::uint16_t> coverage_count_;  // Remembered discs covering each cell.
  std::deque<TracePose> remembered_;
  std::vector<TracePose> forgotten_batch_;
  std::vector<Frontier> virtual_frontiers_;
  std::vector<CellBox> virtual_bounds_;  // The box around each virtual frontier's cells.
  double last_pose_time_s_ = -1e300;
};

}  // namespace rendezvous
