// A batch run: the simulator and the robots' agents in one process, stepped
// in simulated time as fast as the CPU allows, deterministic for a seed.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/timing_stats.h"
#include "simulator/world/ground_truth_map.h"
#include "simulator/experiment/run_config.h"
#include "simulator/experiment/run_result.h"
#include "simulator/experiment/world_analyses.h"

namespace rendezvous {

// Called every `progress_period_s` of simulated time with the time and coverage.
using ProgressCallback = std::function<void(double time_s, double coverage)>;

// Runs `config` on `map`. `timing` (nullable) receives component times.
// Throws InputError when the robots cannot be placed.
// With `layers_at_s`, the outcome also holds a LayerSnapshot taken at the
// first step at or after that simulated time (at the end if it ends before).
// `analyses` (nullable) shares the one-off analyses with other runs on `map`
// (world_analyses.h); the outcome is the same either way.
RunOutcome RunBatch(const RunConfig& config, const GroundTruthMap& map, TimingStats* timing = nullptr,
                    const ProgressCallback& progress = nullptr, double progress_period_s = 60.0,
                    std::optional<double> layers_at_s = std::nullopt, WorldAnalyses* analyses = nullptr);

}  // namespace rendezvous
