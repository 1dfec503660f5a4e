#include "agent/occupancy_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>

#include "common/ray_traversal.h"

namespace rendezvous {

OccupancyMap::OccupancyMap(const OccupancyMapOptions& options)
    : options_(options) {}

CellIndex OccupancyMap::CellOf(const Point2& point) const {
  return {static_cast<int>(std::floor(point.x() / options_.resolution_m)),
          static_cast<int>(std::floor(point.y() / options_.resolution_m))};
}

Point2 OccupancyMap::CenterOf(const CellIndex& cell) const {
  return {(cell.x + 0.5) * options_.resolution_m, (cell.y + 0.5) * options_.resolution_m};
}

void OccupancyMap::EnsureContains(const CellBox& box) {
  if (cells_.box().Contains(box)) return;
  const CellBox grown = GrownToContain(cells_.box(), box);
  cells_.Grow(grown);
  log_odds_.Grow(grown, cells_.layout());
}

void OccupancyMap::Set(int flat, float log_odds, CellClass cell_class) {
  log_odds_[flat] = log_odds;
  const bool saturated = cell_class == CellClass::kFree && log_odds <= options_.log_odds_min;
  cells_[flat] = static_cast<std::uint8_t>(cell_class) | (saturated ? kSaturated : 0);
}

void OccupancyMap::Apply(const CellIndex& cell, int flat, float delta, std::vector<CellClassChange>* changes) {
  const CellClass before = ClassAt(flat);
  const float log_odds = std::clamp(log_odds_[flat] + delta, options_.log_odds_min, options_.log_odds_max);
  const CellClass after = log_odds > 0.0f ? CellClass::kOccupied : CellClass::kFree;
  Set(flat, log_odds, after);
  if (after == before) return;
  if (before == CellClass::kUnknown) BecameKnown(cell);
  changes->push_back({cell, before, after});
}

CellBox OccupancyMap::ScanBox(const CellIndex& origin, double range_max) const {
  const int reach = static_cast<int>(std::ceil(range_max / options_.resolution_m)) + 1;
  return {{origin.x - reach, origin.y - reach}, 2 * reach + 1, 2 * reach + 1};
}

void OccupancyMap::ReserveForScans(const Point2& low, const Point2& high, double range_max) {
  const CellBox first = ScanBox(CellOf(low), range_max), last = ScanBox(CellOf(high), range_max);
  EnsureContains({first.min, last.min.x + last.width - first.min.x, last.min.y + last.height - first.min.y});
}

std::vector<CellClassChange> OccupancyMap::IntegrateScan(const Pose2& sensor_pose,
                                                          const LaserScan& scan) {
  const CellBox reach_box = ScanBox(CellOf(sensor_pose.position()), scan.range_max);
  EnsureContains(reach_box);
  const int reach = reach_box.width / 2;

  GridLimits frame;  // Cell (0, 0) has its corner at this map's origin.
  frame.resolution = options_.resolution_m;
  std::vector<CellClassChange> changes;
  // The beam loop makes no call: it lists the cells a miss changes (those
  // not saturated free), and they are updated after the beam. A beam crosses
  // each cell once, so this is the order of updates cell by cell.
  const TileLayout& layout = cells_.layout();
  const std::uint8_t* const cells = cells_.data();
  // The storage index of a cell of the reach box, in two parts (see TraverseRayFlat).
  std::vector<int> row_parts(reach_box.height), column_parts(reach_box.width);
  for (int i = 0; i < reach_box.height; ++i) row_parts[i] = layout.RowPart(reach_box.min.y + i);
  for (int i = 0; i < reach_box.width; ++i) column_parts[i] = layout.ColumnPart(reach_box.min.x + i);
  const float miss = options_.log_odds_miss;
  const std::uint8_t skipped = miss < 0.0f ? kSaturatedFree : std::uint8_t{0xff};  // No cell holds 0xff.
  // A beam of `reach` cells crosses at most 2 * reach + 2 cells.
  std::vector<int> missed(2 * static_cast<size_t>(reach) + 4);
  for (int beam = 0; beam < static_cast<int>(scan.ranges.size()); ++beam) {
    const double range = std::min<double>(scan.ranges[beam], scan.range_max);
    const double angle = sensor_pose.theta + scan.AngleOf(beam);
    const double direction_x = std::cos(angle), direction_y = std::sin(angle);
    const Point2 end = sensor_pose.position() + range * Point2(direction_x, direction_y);
    const CellIndex end_cell = CellOf(end);
    const int end_flat = FlatOf(end_cell);
    // Every cell the beam crosses before its end cell gets a miss. Crossed
    // cells share edges, so even far out, where beams are further apart than
    // a cell, each beam leaves a 4-connected free line the planner can follow.
    int* next = missed.data();
    TraverseRayFlat(frame, reach_box.min, row_parts.data(), column_parts.data(), sensor_pose.position(),
                    direction_x, direction_y, range, [&](const int flat) {
                      if (flat == end_flat) return false;
                      *next = flat;
                      next += cells[flat] != skipped;
                      return true;
                    });
    for (const int* flat = missed.data(); flat != next; ++flat) Apply(layout.Unflat(*flat), *flat, miss, &changes);
    if (scan.IsReturn(beam)) Update(end_cell, options_.log_odds_hit, &changes);
  }
  // A cell flipped twice in one scan appears twice; keep its first `before`
  // and last `after` so consumers see each cell once.
  std::vector<CellClassChange> merged;
  merged.reserve(changes.size());
  std::stable_sort(changes.begin(), changes.end(), [](const auto& a, const auto& b) {
    return a.cell.y != b.cell.y ? a.cell.y < b.cell.y : a.cell.x < b.cell.x;
  });
  for (const CellClassChange& change : changes) {
    if (!merged.empty() && merged.back().cell == change.cell) {
      merged.back().after = change.after;
    } else {
      merged.push_back(change);
    }
  }
  merged.erase(std::remove_if(merged.begin(), merged.end(),
                              [](const auto& change) { return change.before == change.after; }),
               merged.end());
  return merged;
}

bool OccupancyMap::ClearLine(const Point2& from, const Point2& to) const {
  const Point2 delta = to - from;
  const double distance = delta.norm();
  GridLimits frame;  // Cell (0, 0) has its corner at this map's origin.
  frame.resolution = options_.resolution_m;
  bool clear = true;
  TraverseRay(frame, from, std::atan2(delta.y(), delta.x()), distance, [&](const CellIndex& cell) {
    clear = ClassOf(cell) != CellClass::kOccupied;
    return clear;
  });
  return clear && ClassOf(CellOf(to)) != CellClass::kOccupied;
}

CellBox OccupancyMap::KnownBox() const {
  if (known_cell_count_ == 0) return {};
  return {known_min_, known_max_.x - known_min_.x + 1, known_max_.y - known_min_.y + 1};
}

std::vector<CellIndex> OccupancyMap::FreeCells() const {
  std::vector<CellIndex> free;
  const CellBox known = KnownBox();
  for (int y = known.min.y; y < known.min.y + known.height; ++y) {
    for (int x = known.min.x; x < known.min.x + known.width; ++x) {
      if (!cells_.TileWritten({x, y})) {
        x |= TileLayout::kTileSide - 1;  // The rest of this tile's row is unknown.
        continue;
      }
      if (IsFree({x, y})) free.push_back({x, y});
    }
  }
  return free;
}

OccupancyMap OccupancyMap::Cropped() const {
  OccupancyMap copy(options_);
  const CellBox known = KnownBox();
  copy.log_odds_ = log_odds_.Over(known);
  copy.cells_ = cells_.Over(known);
  copy.known_cell_count_ = known_cell_count_;
  copy.known_min_ = known_min_;
  copy.known_max_ = known_max_;
  return copy;
}

OccupancyMap OccupancyMap::FromCells(const OccupancyMapOptions& options, const CellBox& box,
                                     const std::vector<float>& log_odds, const std::vector<CellClass>& classes) {
  OccupancyMap map(options);
  map.EnsureContains(box);
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    if (classes[flat] == CellClass::kUnknown) continue;
    map.Set(map.FlatOf(cell), std::clamp(log_odds[flat], options.log_odds_min, options.log_odds_max),
            classes[flat]);
    map.BecameKnown(cell);
  }
  return map;
}

std::vector<CellClassChange> OccupancyMap::MergeFrom(const OccupancyMap& other,
                                                     const Pose2& other_in_this) {
  // Growing this map would move the cells being read.
  if (&other == this) return MergeFrom(OccupancyMap(other), other_in_this);

  // Other's storage box carries growth margins that hold nothing: bound its
  // known cells so this map grows no more than the evidence needs.
  const CellBox known = other.KnownBox();
  if (known.CellCount() == 0) return {};
  const int min_x = known.min.x, min_y = known.min.y;
  const int max_x = known.min.x + known.width - 1, max_y = known.min.y + known.height - 1;

  // The known region's corners in this frame bound the cells to fill.
  const double source_resolution = other.resolution();
  Point2 low = Point2::Constant(std::numeric_limits<double>::infinity());
  Point2 high = -low;
  for (const int x : {min_x, max_x + 1}) {
    for (const int y : {min_y, max_y + 1}) {
      const Point2 corner = other_in_this * Point2(x * source_resolution, y * source_resolution);
      low = low.cwiseMin(corner);
      high = high.cwiseMax(corner);
    }
  }
  const CellIndex first = CellOf(low), last = CellOf(high);
  const CellBox bound{first, last.x - first.x + 1, last.y - first.y + 1};

  // One step along this map's x axis moves the sample point by a constant
  // vector in other's frame.
  const Pose2 this_to_other = other_in_this.inverse();
  const Point2 step =
      options_.resolution_m * Point2(std::cos(this_to_other.theta), std::sin(this_to_other.theta));
  // The source cell's column (or row) of a sample's x (or y) in other's
  // frame, from the coordinate over the resolution: its floor. Truncation
  // corrected by one below zero is that floor for every quotient in int range
  // (samples lie within a few cells of other's known box), without
  // std::floor's branch.
  const auto source_index = [](double quotient) {
    const int truncated = static_cast<int>(quotient);
    return truncated - (static_cast<double>(truncated) > quotient);
  };
  // The flat index in other of a source cell it knows; -1 for any other cell.
  const auto known_source_flat = [&](int source_x, int source_y) {
    if (source_x < min_x || source_x > max_x || source_y < min_y || source_y > max_y) return -1;
    const int source_flat = other.FlatOf({source_x, source_y});
    return other.ClassAt(source_flat) == CellClass::kUnknown ? -1 : source_flat;
  };
  const auto source_flat_at = [&](const Point2& row_start, int i) {
    const Point2 sample = row_start + i * step;
    return known_source_flat(source_index(sample.x() / source_resolution),
                             source_index(sample.y() / source_resolution));
  };
  // The samples of a row inside other's known box form one run of i. Its
  // ends, solved for in source cell units, are widened by a cell and a margin
  // far above rounding, so every sample the exact test above accepts lies
  // within them.
  const auto row_candidates = [&](const Point2& row_start, int width) {
    constexpr double kMargin = 1e-6;
    double first = 0.0, last = width - 1;
    const auto clip = [&](double start, double delta, int low, int high) {
      start /= source_resolution;
      delta /= source_resolution;
      if (std::abs(delta) < 1e-12) {
        if (start < low - kMargin || start > high + 1 + kMargin) last = -1.0;
        return;
      }
      double enter = (low - kMargin - start) / delta, leave = (high + 1 + kMargin - start) / delta;
      if (enter > leave) std::swap(enter, leave);
      first = std::max(first, std::floor(enter) - 1.0);
      last = std::min(last, std::ceil(leave) + 1.0);
    };
    clip(row_start.x(), step.x(), min_x, max_x);
    clip(row_start.y(), step.y(), min_y, max_y);
    first = std::min(first, static_cast<double>(width));  // Both in [-1, width] before the cast.
    last = std::max(last, -1.0);
    return std::pair<int, int>{static_cast<int>(first), static_cast<int>(last)};
  };

  // Per row of `bound`, the first and last sample on a known cell of other
  // (first > last when none): a row is searched from both ends, so the scan
  // stops at the known region instead of crossing it. The rotated corners
  // bound a box up to twice the known region's area, and growing storage to
  // it at every merge (each growth adds an eighth) would compound over
  // repeated merges: grow only to the cells that get evidence, plus a cell for
  // the planner's look at unknown neighbours.
  std::vector<std::pair<int, int>> known_run(bound.height, {0, -1});
  int low_x = std::numeric_limits<int>::max(), low_y = low_x;
  int high_x = std::numeric_limits<int>::min(), high_y = high_x;
  for (int row = 0; row < bound.height; ++row) {
    const Point2 row_start = this_to_other * CenterOf({bound.min.x, bound.min.y + row});
    auto [first, last] = row_candidates(row_start, bound.width);
    while (first <= last && source_flat_at(row_start, first) < 0) ++first;
    while (last > first && source_flat_at(row_start, last) < 0) --last;
    if (first > last) continue;
    known_run[row] = {first, last};
    low_x = std::min(low_x, bound.min.x + first);
    high_x = std::max(high_x, bound.min.x + last);
    low_y = std::min(low_y, bound.min.y + row);
    high_y = std::max(high_y, bound.min.y + row);
  }
  if (high_x < low_x) return {};
  EnsureContains({{low_x - 1, low_y - 1}, high_x - low_x + 3, high_y - low_y + 3});

  // Most of a merge adds free evidence to cells saturated free, which
  // changes nothing (see Update; evidence of 0 changes nothing either). A
  // sample can change such a cell only where other holds a log-odds above 0
  // (or NaN): the blocks of 8 x 8 of other's cells that hold one are marked,
  // and a saturated free cell whose sample falls elsewhere is skipped
  // without reading other.
  constexpr int kBlockShift = 3;
  const int block_min_x = min_x >> kBlockShift, block_min_y = min_y >> kBlockShift;
  const int blocks_x = (max_x >> kBlockShift) - block_min_x + 1;
  std::vector<std::uint8_t> raising_block(static_cast<size_t>(blocks_x) * ((max_y >> kBlockShift) - block_min_y + 1));
  other.log_odds_.ForEachWrittenTile([&](const CellBox& tile, const float* values) {
    for (int row = 0; row < TileLayout::kTileSide; ++row) {
      const int y = tile.min.y + row;
      if (y < min_y || y > max_y) continue;
      for (int column = 0; column < TileLayout::kTileSide; ++column) {
        const int x = tile.min.x + column;
        if (!(values[row * TileLayout::kTileSide + column] <= 0.0f) && x >= min_x && x <= max_x) {
          raising_block[static_cast<size_t>((y >> kBlockShift) - block_min_y) * blocks_x + (x >> kBlockShift) -
                        block_min_x] = 1;
        }
      }
    }
  });
  const auto may_raise = [&](int source_x, int source_y) {
    return source_x >= min_x && source_x <= max_x && source_y >= min_y && source_y <= max_y &&
           raising_block[static_cast<size_t>((source_y >> kBlockShift) - block_min_y) * blocks_x +
                         (source_x >> kBlockShift) - block_min_x];
  };

  // The same samples again (same arithmetic, so the same cells), now written:
  // a row's source cells first, in a loop of arithmetic alone, then their
  // reads and the updates (a tenth faster than one loop doing both; see
  // docs/benchmarks.md).
  std::vector<CellClassChange> changes;
  std::vector<int> source_x(bound.width), source_y(bound.width);
  const std::uint8_t* const cells = cells_.data();  // Updates write cells, never move them.
  for (int row = 0; row < bound.height; ++row) {
    const Point2 row_start = this_to_other * CenterOf({bound.min.x, bound.min.y + row});
    const int first = known_run[row].first, count = known_run[row].second - first + 1;
    for (int k = 0; k < count; ++k) {
      const Point2 sample = row_start + (first + k) * step;
      source_x[k] = source_index(sample.x() / source_resolution);
      source_y[k] = source_index(sample.y() / source_resolution);
    }
    const int row_part = layout().RowPart(bound.min.y + row);
    for (int k = 0; k < count; ++k) {
      const int x = bound.min.x + first + k;
      if (cells[row_part + layout().ColumnPart(x)] == kSaturatedFree && !may_raise(source_x[k], source_y[k])) continue;
      const int source_flat = known_source_flat(source_x[k], source_y[k]);
      if (source_flat >= 0) Update({x, bound.min.y + row}, other.log_odds_[source_flat], &changes);
    }
  }
  return changes;
}

}  // namespace rendezvous
