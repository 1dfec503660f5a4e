// `rendezvous bench`: simulation speed and per-component medians.
#include <cstdio>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/timing_stats.h"
#include "simulator/experiment/batch_run.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/run_config.h"

namespace rendezvous {

int BenchCommand(const BenchOptions& options) {
  std::vector<std::string> overrides = options.overrides;
  const RunConfig config = LoadRunConfig(options.config_path, overrides);  // Empty path: the defaults.
  if (options.repeats < 1) throw InputError("--repeats: value " + std::to_string(options.repeats) + " must be >= 1");
  const GroundTruthMap map = LoadRosMap(ResolveMapPath(config));
  TimingStats timing;
  std::vector<double> factors;
  RunOutcome outcome;
  for (int repeat = 0; repeat < options.repeats; ++repeat) {
    BatchOptions batch;
    batch.timing = &timing;
    batch.threads = options.threads;
    outcome = RunBatch(config, map, batch);
    factors.push_back(outcome.sim_time_s / outcome.wall_time_s);
    std::fprintf(stderr, "  run %d/%d: %.0f s simulated in %.2f s wall, coverage %.1f%%\n", repeat + 1,
                 options.repeats, outcome.sim_time_s, outcome.wall_time_s, 100.0 * outcome.coverage);
  }
  nlohmann::json figures = {{"map", config.map},
                            {"robots", config.robots},
                            {"seed", config.seed},
                            {"repeats", options.repeats},
                            {"threads", options.threads},
                            {"sim_time_s", outcome.sim_time_s},
                            {"coverage", outcome.coverage},
                            {"median_sim_seconds_per_wall_second", TimingStats::Median(factors)}};
  std::printf("%s, %d robot(s), seed %llu, %d repeat(s): median %.0f sim-seconds per wall-second\n",
              config.map.c_str(), config.robots, static_cast<unsigned long long>(config.seed), options.repeats,
              TimingStats::Median(factors));
  std::printf("  %-20s %10s %12s %12s\n", "component", "calls", "median_us", "total_s/run");
  for (const auto& [component, samples] : timing.samples()) {
    double total = 0.0;
    for (const double sample : samples) total += sample;
    const double median_us = 1e6 * TimingStats::Median(samples);
    std::printf("  %-20s %10zu %12.1f %12.3f\n", component.c_str(), samples.size() / options.repeats, median_us,
                total / options.repeats);
    figures["components"][component] = {{"calls_per_run", samples.size() / options.repeats},
                                        {"median_us", median_us},
                                        {"total_s_per_run", total / options.repeats}};
  }
  if (!options.json_path.empty()) WriteTextAtomically(options.json_path, figures.dump(1) + "\n");
  return 0;
}


}  // namespace rendezvous
