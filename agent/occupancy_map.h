// The robot's own occupancy grid, in the frame of its start pose, built from
// lidar scans by log-odds ray updates (Thrun, Burgard, Fox: Probabilistic
// Robotics, ch. 9). A cell is unknown until a beam has touched it; after that
// it is occupied while its log-odds is positive and free otherwise.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "agent/growable_grid.h"
#include "agent/laser_scan.h"
#include "common/geometry.h"

namespace rendezvous {

enum class CellClass : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

struct OccupancyMapOptions {
  double resolution_m = 0.05;
  float log_odds_hit = 0.85f;
  // Misses weigh less than hits: a beam grazing a wall cell must not clear it.
  float log_odds_miss = -0.2f;
  float log_odds_min = -2.0f;
  float log_odds_max = 3.5f;
};

// A cell whose class changed in one update.
struct CellClassChange {
  CellIndex cell;
  CellClass before;
  CellClass after;
};

class OccupancyMap {
 public:
  explicit OccupancyMap(const OccupancyMapOptions& options);

  // Traces every beam of `scan` taken at `sensor_pose` (in this map's frame):
  // cells along a beam get a miss, the end cell of a return gets a hit.
  // Returns the cells whose class changed, each once.
  std::vector<CellClassChange> IntegrateScan(const Pose2& sensor_pose, const LaserScan& scan);

  // Adds the evidence of `other`, whose frame is `other_in_this` in this
  // map's frame (see MapFrameTransform in agent/relative_pose.h).
  //
  // Rule: the log-odds of a cell becomes the clamped sum of this map's and
  // other's log-odds there. With the 0.5 prior (log-odds 0) this is Bayes'
  // fusion of independent evidence, the same update IntegrateScan applies per
  // beam; a cell only other knew takes other's value and class. The sum
  // assumes the two maps share no scans: merging the same map twice, or
  // merging back a map that already holds this map's evidence, counts that
  // evidence twice (harmless for cells both see alike, as the sign decides
  // the class and the sum is clamped, but it makes them harder to overturn).
  //
  // Sampling: each cell of this map under other's known region takes the
  // value of the cell of `other` that contains its centre (backward mapping,
  // nearest neighbour). Pushing other's cells forward instead would, for a
  // rotated frame, leave some cells of this map with no source (holes in
  // free space) and hit others twice. Backward mapping visits each cell of
  // this map once, so no holes appear and each change is reported once; the
  // price is that at oblique angles a cell of other with no 4-neighbour of
  // its class (a lone hit touching a wall only at a corner) can fall between
  // samples. Walls, 4-connected runs of cells, come through, shifted by at
  // most a cell, and the costmap's inflation covers such a one-cell gap.
  //
  // Grows this map to cover other's known region. Costs O(area of the box
  // around other's known cells, rotated into this frame): at most twice that
  // box. Returns the cells whose class changed, each once, ordered by y then x,
  // as IntegrateScan does, so the costmap and frontier detector can be updated
  // incrementally. Merging a map with no known cell changes nothing.
  std::vector<CellClassChange> MergeFrom(const OccupancyMap& other, const Pose2& other_in_this);

  // A map holding `classes` and `log_odds` (row-major over `box`, as many
  // as box.CellCount(); log-odds clamped to the options' bounds), e.g. one
  // received from a teammate.
  static OccupancyMap FromCells(const OccupancyMapOptions& options, const CellBox& box,
                                const std::vector<float>& log_odds, const std::vector<CellClass>& classes);
  // Gives the map, now, the storage every scan of at most `range_max` taken
  // from inside the rectangle [low, high] needs (it grows on demand
  // otherwise, copying what it holds): for a map whose extent is known in
  // advance, such as the simulator's own in the world frame.
  void ReserveForScans(const Point2& low, const Point2& high, double range_max);
  // The smallest box holding every known cell (empty when none is known).
  CellBox KnownBox() const;
  // The free cells, row by row (by y, then x). Tiles of the storage that
  // were never written are skipped unread.
  std::vector<CellIndex> FreeCells() const;
  // A copy over KnownBox() only (growth leaves margins that hold nothing):
  // the same cells, for a snapshot a teammate holds.
  OccupancyMap Cropped() const;
  // The cell's log-odds; 0 (the prior) for a cell never touched.
  float LogOddsOf(const CellIndex& cell) const { return log_odds_.Get(cell); }

  CellClass ClassOf(const CellIndex& cell) const { return ClassIn(cells_.Get(cell)); }
  bool IsFree(const CellIndex& cell) const { return ClassOf(cell) == CellClass::kFree; }
  bool IsKnown(const CellIndex& cell) const { return ClassOf(cell) != CellClass::kUnknown; }
  // The index of a cell inside box() in the map's storage, and the class by
  // that index, for loops that already hold the index.
  int FlatOf(const CellIndex& cell) const { return cells_.Flat(cell); }
  // The tiles of the map's storage (see GrowableGrid), which FlatOf follows.
  const TileLayout& layout() const { return cells_.layout(); }
  CellClass ClassAt(int flat) const { return ClassIn(cells_[flat]); }
  // Whether no cell this map holds occupied lies on the segment (unknown
  // cells do not block): what the robot would expect to see from `from`.
  bool ClearLine(const Point2& from, const Point2& to) const;

  CellIndex CellOf(const Point2& point) const;
  Point2 CenterOf(const CellIndex& cell) const;
  double resolution() const { return options_.resolution_m; }
  const OccupancyMapOptions& options() const { return options_; }
  // The cells the map has storage for; everything outside is unknown.
  const CellBox& box() const { return cells_.box(); }
  // Cells of any class but unknown.
  int known_cell_count() const { return known_cell_count_; }

 private:
  // A cell's byte: its class, plus kSaturated when it is free at the minimum
  // log-odds, where a miss changes nothing. The beam loop tests that with
  // one byte a cell instead of a float, which keeps more of the map in cache.
  static constexpr std::uint8_t kClassBits = 3, kSaturated = 4;
  static constexpr std::uint8_t kSaturatedFree = static_cast<std::uint8_t>(CellClass::kFree) | kSaturated;
  static CellClass ClassIn(std::uint8_t cell) { return static_cast<CellClass>(cell & kClassBits); }

  void EnsureContains(const CellBox& box);
  // Counts `cell`, unknown until now, as known.
  void BecameKnown(const CellIndex& cell) {
    ++known_cell_count_;
    known_min_ = {std::min(known_min_.x, cell.x), std::min(known_min_.y, cell.y)};
    known_max_ = {std::max(known_max_.x, cell.x), std::max(known_max_.y, cell.y)};
  }
  // The cells a scan of at most `range_max` from `origin` may touch.
  CellBox ScanBox(const CellIndex& origin, double range_max) const;
  // Writes a cell's log-odds and class (and so whether it is saturated).
  void Set(int flat, float log_odds, CellClass cell_class);
  // Adds `delta` to the cell's log-odds and records a class change, unless
  // it is a miss on a saturated free cell (which changes nothing).
  void Update(const CellIndex& cell, float delta, std::vector<CellClassChange>* changes) {
    const int flat = FlatOf(cell);
    // Saturated free cells stay free: skip the write to keep re-traced space cheap.
    if (delta < 0.0f && cells_[flat] == kSaturatedFree) return;
    Apply(cell, flat, delta, changes);
  }
  [[gnu::noinline]] void Apply(const CellIndex& cell, int flat, float delta, std::vector<CellClassChange>* changes);

  const OccupancyMapOptions options_;
  GrowableGrid<float> log_odds_;
  GrowableGrid<std::uint8_t> cells_;  // Class and saturation, see kSaturated.
  int known_cell_count_ = 0;
  // The bounds of the known cells (empty while none is): cells never become
  // unknown again, so each cell that becomes known widens them.
  CellIndex known_min_{std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
  CellIndex known_max_{std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
};

}  // namespace rendezvous
