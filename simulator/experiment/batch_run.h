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
#include "simulator/experiment/run_recording.h"
#include "simulator/experiment/world_analyses.h"

namespace rendezvous {

// Called every `progress_period_s` of simulated time with the time and coverage.
using ProgressCallback = std::function<void(double time_s, double coverage)>;

// How a batch run is carried out; none of it changes the outcome.
struct BatchOptions {
  TimingStats* timing = nullptr;  // Receives component times.
  ProgressCallback progress;      // Called every progress_period_s of simulated time.
  double progress_period_s = 60.0;
  // The outcome also holds a LayerSnapshot taken at the first step at or
  // after this simulated time (at the end if the run ends before).
  std::optional<double> layers_at_s;
  // Shares the one-off analyses with other runs on the map (world_analyses.h).
  WorldAnalyses* analyses = nullptr;
  // Threads the robots' scans, mapping and control steps run on (a team of
  // several robots); the outcome is the same for any count.
  int threads = 1;
  // Receives the run as ROS 2 messages (run_recording.h), and is closed at its end.
  RunRecording* recording = nullptr;
};

// Runs `config` on `map`. Throws InputError when the robots cannot be placed.
RunOutcome RunBatch(const RunConfig& config, const GroundTruthMap& map, const BatchOptions& options = {});

}  // namespace rendezvous
