// How long the trajectory report of a Campus-size run takes: campus-1 (about
// 100 rooms) with three robots' two-hour trajectories sampled every second,
// two of them joining the first's cluster. Renders per backend (OSMesa, and
// EGL where it works), and the whole report written as a PNG.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "common/input_error.h"
#include "simulator/world/building_generator.h"
#include "visualizer/gl_context.h"
#include "visualizer/trajectory_report.h"

namespace rendezvous {
namespace {

struct CampusRun {
  CampusRun() : map(GenerateBuilding(BuildingKind::kCampus1, BuildingOptions{}).map) {
    const GridLimits& limits = map.limits();
    const Point2 size = limits.resolution * Point2(limits.width, limits.height);
    std::mt19937_64 rng(1);
    std::normal_distribution<double> turn(0.0, 0.3);
    for (int id = 0; id < 3; ++id) {
      RobotOutcome robot;
      robot.id = id;
      // A random walk at 0.3 m/s, turned back at the building's edges.
      Pose2 pose{size.x() * (0.2 + 0.3 * id), size.y() * 0.5, 0.0};
      robot.start = pose;
      for (int second = 0; second <= 7200; ++second) {
        robot.trajectory.push_back({static_cast<double>(second), pose});
        pose.theta += turn(rng);
        const Point2 next =
            pose.position() + 0.3 * Point2(std::cos(pose.theta), std::sin(pose.theta));
        if (next.x() < 2.0 || next.y() < 2.0 || next.x() > size.x() - 2.0 ||
            next.y() > size.y() - 2.0) {
          pose.theta += M_PI;
        } else {
          pose.x = next.x();
          pose.y = next.y();
        }
      }
      outcome.robots.push_back(robot);
    }
    outcome.cluster_events = {{3000.0, ClusterEventKind::kMerge, {{0, 1}, {2}}}, {5000.0, ClusterEventKind::kMerge, {{0, 1, 2}}}};
    outcome.end_reason = EndReason::kRendezvous;
    outcome.rendezvous_time_s = 5000.0;
  }

  GroundTruthMap map;
  RunOutcome outcome;
};

const CampusRun& Campus() {
  static const CampusRun run;
  return run;
}

void RenderCampusReport(benchmark::State& state) {
  const RenderBackend backend = static_cast<RenderBackend>(state.range(0));
  try {
    const GlContext probe(backend, 16, 16);
    state.SetLabel(RenderBackendName(backend) + ": " + probe.renderer());
  } catch (const InputError& error) {
    state.SkipWithError(error.what());
    return;
  }
  const CampusRun& campus = Campus();  // Generated before the clock starts.
  TrajectoryReportOptions options;
  options.backend = backend;
  options.method = "FBR";
  for (auto _ : state) {
    benchmark::DoNotOptimize(RenderReport(campus.map, {campus.outcome}, {"FBR"}, options));
  }
}

void WriteCampusReport(benchmark::State& state) {
  const CampusRun& campus = Campus();
  TrajectoryReportOptions options;
  options.method = "FBR";
  const std::string path = "/tmp/rendezvous_render_bench.png";
  for (auto _ : state) WriteTrajectoryReport(campus.map, campus.outcome, options, path);
  std::remove(path.c_str());
}

BENCHMARK(RenderCampusReport)
    ->Arg(static_cast<int>(RenderBackend::kOsMesa))
    ->Arg(static_cast<int>(RenderBackend::kEgl))
    ->Unit(benchmark::kMillisecond);
BENCHMARK(WriteCampusReport)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rendezvous

BENCHMARK_MAIN();
