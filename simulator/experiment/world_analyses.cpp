#include "simulator/experiment/world_analyses.h"

#include "simulator/world/robot_motion.h"

namespace rendezvous {
namespace {

// The options ExplorableCells reads (not the lidar's noise).
bool SameOptions(const ExplorableAreaOptions& a, const ExplorableAreaOptions& b) {
  return a.robot_radius_m == b.robot_radius_m && a.sample_spacing_m == b.sample_spacing_m &&
         a.lidar.range_m == b.lidar.range_m && a.lidar.beam_count == b.lidar.beam_count;
}

}  // namespace

std::vector<std::uint8_t> WorldAnalyses::ExplorableCells(const GroundTruthMap& map, const Point2& start,
                                                         const ExplorableAreaOptions& options) {
  const GridLimits& limits = map.limits();
  const CellIndex start_cell = limits.CellOf(start);
  // Only a start the robot fits on reaches exactly its connected free space;
  // from any other, the search also holds the start cell itself.
  const bool fits = limits.Contains(start_cell) && map.IsFree(start_cell) &&
                    DiscFootprint(map, options.robot_radius_m).FitsAt(limits.CenterOf(start_cell));
  if (!fits) return rendezvous::ExplorableCells(map, start, options);
  std::shared_ptr<const ReachableRegion> region;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const RegionEntry& entry : regions_) {
      if (entry.map == &map && SameOptions(entry.options, options) && entry.cells->reachable[limits.Flat(start_cell)]) {
        region = entry.cells;
        break;
      }
    }
  }
  if (!region) {
    region = std::make_shared<const ReachableRegion>(ExplorableFromLattice(map, start, options));
    std::lock_guard<std::mutex> lock(mutex_);
    regions_.push_back({&map, options, region});
  }
  std::vector<std::uint8_t> explorable = region->explorable;
  AddExplorableFrom(map, start_cell, options, &explorable);
  return explorable;
}

std::optional<OracleMeeting> WorldAnalyses::Oracle(const GroundTruthMap& map, const std::vector<Point2>& starts,
                                                   double robot_radius_m, double speed_mps, WorkerPool* pool) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const OracleEntry& entry : oracles_) {
      if (entry.map == &map && entry.starts == starts && entry.robot_radius_m == robot_radius_m &&
          entry.speed_mps == speed_mps) {
        return entry.meeting;
      }
    }
  }
  const std::optional<OracleMeeting> meeting = ComputeOracleMeeting(map, starts, robot_radius_m, speed_mps, pool);
  std::lock_guard<std::mutex> lock(mutex_);
  oracles_.push_back({&map, starts, robot_radius_m, speed_mps, meeting});
  return meeting;
}

int WorldAnalyses::regions_computed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(regions_.size());
}

int WorldAnalyses::oracles_computed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(oracles_.size());
}

}  // namespace rendezvous
