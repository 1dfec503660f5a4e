// The one-off analyses a run makes of its world before it starts, the
// explorable area (explorable_area.h) and the oracle meeting
// (oracle_meeting.h), shared by the runs of a campaign. A cell's runs share
// their map, and FBR and FBE of a seed share their starts, so most runs
// would recompute what an earlier run found. Each answer is the one the
// plain function gives: the explorable area's lattice part is shared by
// the starts in one connected free space (ReachableRegion), and the oracle
// by runs with the same starts.
#pragma once

#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "simulator/experiment/explorable_area.h"
#include "simulator/world/ground_truth_map.h"
#include "simulator/experiment/oracle_meeting.h"

namespace rendezvous {

// Safe to share between threads. Maps are told apart by address: each must
// outlive the cache and stay unchanged (the campaign's map cache keeps them).
class WorldAnalyses {
 public:
  // ExplorableCells(map, start, options).
  std::vector<std::uint8_t> ExplorableCells(const GroundTruthMap& map, const Point2& start,
                                            const ExplorableAreaOptions& options);
  // ComputeOracleMeeting(map, starts, robot_radius_m, speed_mps, pool).
  std::optional<OracleMeeting> Oracle(const GroundTruthMap& map, const std::vector<Point2>& starts,
                                      double robot_radius_m, double speed_mps, WorkerPool* pool = nullptr);

  // How many of each were computed rather than found, for tests.
  int regions_computed() const;
  int oracles_computed() const;

 private:
  struct RegionEntry {
    const GroundTruthMap* map;
    ExplorableAreaOptions options;
    std::shared_ptr<const ReachableRegion> cells;
  };
  struct OracleEntry {
    const GroundTruthMap* map;
    std::vector<Point2> starts;
    double robot_radius_m;
    double speed_mps;
    std::optional<OracleMeeting> meeting;
  };
  mutable std::mutex mutex_;
  std::vector<RegionEntry> regions_;
  std::vector<OracleEntry> oracles_;
};

}  // namespace rendezvous
