// How the per-cycle costs of the robot's mapping stack grow with the area it
// has already explored. A robot has mapped an L x L m hall (pillars every 4 m);
// each benchmark then times one cycle at the hall's centre: integrating a
// scan (the lidar, map, costmap, frontier bookkeeping), the lidar alone,
// extracting and grouping the frontiers, planning a fixed 8 m path, and
// merging the hall's map into a teammate's. Incremental updates should stay
// flat as L grows; extraction grows with the frontier (the hall's perimeter),
// not its area. A last benchmark times the search itself where the heuristic
// is poor: a path around a courtyard, as a follower plans to a leader on the
// far side of the authors' Ring.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <random>
#include <utility>

#include "agent/costmap.h"
#include "agent/frontier_detector.h"
#include "agent/path_planner.h"
#include "simulator/world/lidar.h"

namespace rendezvous {
namespace {

// An L x L m hall, walled, with pillars every 4 m; with a courtyard, a
// walled block over its middle half instead of pillars.
GroundTruthMap Hall(double side_m, bool courtyard = false) {
  GridLimits limits;
  limits.resolution = 0.05;
  limits.width = limits.height = static_cast<int>(side_m / limits.resolution);
  GroundTruthMap map{Grid<TerrainCell>(limits, TerrainCell::kFree), "hall"};
  const auto in_courtyard = [&](int x, int y) {
    return courtyard && x >= limits.width / 4 && x < 3 * limits.width / 4 && y >= limits.height / 4 &&
           y < 3 * limits.height / 4;
  };
  for (int y = 0; y < limits.height; ++y) {
    for (int x = 0; x < limits.width; ++x) {
      const bool border = x < 4 || y < 4 || x >= limits.width - 4 || y >= limits.height - 4;
      const bool pillar = !courtyard && (x % 80) < 6 && (y % 80) < 6 && x > 40 && y > 40;
      if (border || pillar || in_courtyard(x, y)) map.cells.at(x, y) = TerrainCell::kOccupied;
    }
  }
  return map;
}

struct MappedHall {
  explicit MappedHall(double side_m, bool courtyard = false) : world(Hall(side_m, courtyard)) {
    for (double y = 2.0; y < side_m - 1.0; y += 4.0) {
      for (double x = 2.0; x < side_m - 1.0; x += 4.0) {
        const CellIndex cell{static_cast<int>(x / 0.05), static_cast<int>(y / 0.05)};
        if (world.cells.at(cell.x, cell.y) == TerrainCell::kFree) Integrate({x, y, 0.0});
      }
    }
    center = {side_m / 2 + 1.0, side_m / 2 + 1.0, 0.0};
  }
  void Integrate(const Pose2& pose) {
    const std::vector<CellClassChange> changes = map.IntegrateScan(pose, SimulateScan(world, pose, LidarOptions{}, rng));
    costmap.Update(changes);
    frontiers.Update(changes);
  }

  GroundTruthMap world;
  std::mt19937_64 rng{1};
  OccupancyMap map{OccupancyMapOptions{}};
  Costmap costmap{map, CostmapOptions{}};
  FrontierDetector frontiers{map};
  PathPlanner planner{costmap, PathPlannerOptions{}};
  Pose2 center;
};

MappedHall& HallOfSide(int side_m, bool courtyard = false) {
  static std::map<std::pair<int, bool>, std::unique_ptr<MappedHall>> halls;
  std::unique_ptr<MappedHall>& hall = halls[{side_m, courtyard}];
  if (!hall) hall = std::make_unique<MappedHall>(side_m, courtyard);
  return *hall;
}

void ScanIntegration(benchmark::State& state) {
  MappedHall& hall = HallOfSide(static_cast<int>(state.range(0)));
  for (auto _ : state) hall.Integrate(hall.center);
  state.counters["known_m2"] = hall.map.known_cell_count() * 0.0025;
}

// The simulated lidar alone (360 beams through the ground truth, no noise).
void LidarBeams(benchmark::State& state) {
  MappedHall& hall = HallOfSide(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(CastBeams(hall.world, hall.center, LidarOptions{}));
}

void FrontierExtraction(benchmark::State& state) {
  MappedHall& hall = HallOfSide(static_cast<int>(state.range(0)));
  size_t count = 0;
  for (auto _ : state) count = hall.frontiers.ExtractFrontiers(1.5).size();
  state.counters["frontier_cells"] = hall.frontiers.frontier_cell_count();
  state.counters["frontiers"] = static_cast<double>(count);
}

void PlanEightMetres(benchmark::State& state) {
  MappedHall& hall = HallOfSide(static_cast<int>(state.range(0)));
  const Point2 start = hall.center.position(), goal = start + Point2(6.0, 5.3);
  for (auto _ : state) benchmark::DoNotOptimize(hall.planner.PlanPath(start, goal));
  state.counters["expansions"] = hall.planner.last_expansion_count();
}

// From the middle of the courtyard's west side to the middle of its east
// side (the straight line crosses the courtyard), as a follower plans.
void PlanAroundCourtyard(benchmark::State& state) {
  const double side_m = static_cast<double>(state.range(0));
  MappedHall& hall = HallOfSide(static_cast<int>(side_m), /*courtyard=*/true);
  const Point2 start(side_m / 8, side_m / 2), goal(7 * side_m / 8, side_m / 2);
  double path_m = 0.0;
  for (auto _ : state) {
    const std::optional<PlannedPath> path = hall.planner.PlanPath(start, goal, PathPlanner::PocketCheck::kSkip);
    if (!path) state.SkipWithError("no path around the courtyard");
    path_m = path ? path->cost : 0.0;
  }
  state.counters["expansions"] = hall.planner.last_expansion_count();
  state.counters["path_cost_m"] = path_m;
  state.counters["ns_per_expansion"] = benchmark::Counter(
      static_cast<double>(hall.planner.last_expansion_count()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Merging the hall's map into a teammate's map of the same hall, in a frame
// turned by half a radian, as a meeting does; the teammate already holds the
// hall, so its storage does not grow. A fresh copy of it per iteration.
void MapMerge(benchmark::State& state) {
  MappedHall& hall = HallOfSide(static_cast<int>(state.range(0)));
  const Pose2 turned{1.0, -2.0, 0.5};
  OccupancyMap teammate(OccupancyMapOptions{});
  teammate.MergeFrom(hall.map, turned);
  std::unique_ptr<OccupancyMap> target;
  for (auto _ : state) {
    state.PauseTiming();
    target = std::make_unique<OccupancyMap>(teammate);
    state.ResumeTiming();
    benchmark::DoNotOptimize(target->MergeFrom(hall.map, turned));
  }
  state.counters["known_cells"] = hall.map.known_cell_count();
}

BENCHMARK(ScanIntegration)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Unit(benchmark::kMicrosecond);
BENCHMARK(LidarBeams)->Arg(20)->Arg(160)->Unit(benchmark::kMicrosecond);
BENCHMARK(FrontierExtraction)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Unit(benchmark::kMicrosecond);
BENCHMARK(PlanEightMetres)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Unit(benchmark::kMicrosecond);
BENCHMARK(PlanAroundCourtyard)->Arg(40)->Arg(80)->Unit(benchmark::kMicrosecond);
BENCHMARK(MapMerge)->Arg(20)->Arg(80)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rendezvous

BENCHMARK_MAIN();
