// `rendezvous run`: one batch run (simulator/experiment/batch_run.h) and its pictures.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <utility>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/text.h"
#include "common/worker_pool.h"
#include "simulator/experiment/batch_run.h"
#include "simulator/world/map_description.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/run_config.h"
#include "visualizer/trajectory_report.h"

namespace rendezvous {
namespace {
namespace fs = std::filesystem;
}  // namespace

RenderBackend BackendOption(const std::string& name) {
  try {
    return RenderBackendFromName(name);
  } catch (const InputError& error) {
    throw InputError(std::string("--render-backend: ") + error.what());
  }
}

int RunCommand(const RunCommandOptions& options) {
  const RunConfig config = LoadRunConfig(options.config_path, options.overrides);
  TrajectoryReportOptions report;
  report.backend = BackendOption(options.render_backend);
  report.method = UpperCase(config.method);
  report.seed = config.seed;
  if (options.frames_every_s < 0.0 ||
      (options.frames_every_s > 0.0 && config.time_limit_s / options.frames_every_s > 10000.0)) {
    throw InputError("--frames-every: value " + FormatNumber(options.frames_every_s) +
                     " must be > 0 and give at most 10000 frames over time_limit_s");
  }
  if (options.layers_at_s != -1.0 && !(options.layers_at_s >= 0.0 && options.layers_at_s <= config.time_limit_s)) {
    throw InputError("--layers-at: value " + FormatNumber(options.layers_at_s) + " must be in [0, time_limit_s = " +
                     FormatNumber(config.time_limit_s) + "]");
  }
  if (!(options.record_map_period_s > 0.0)) {
    throw InputError("--record-map-period: value " + FormatNumber(options.record_map_period_s) + " must be > 0");
  }
  const std::optional<double> layers_at =
      options.layers_at_s >= 0.0 ? std::optional<double>(options.layers_at_s) : std::nullopt;
  const std::string map_path = ResolveMapPath(config);
  const GroundTruthMap map = LoadRosMap(map_path);
  if (const int border = FreeBorderCells(map); border > 0) {
    std::fprintf(stderr, "rendezvous: warning: %s: %s\n", map_path.c_str(), FreeBorderWarning(border).c_str());
  }
  const bool created = PrepareOutputDirectory(options.output_directory);
  // Opened before the run (which may be inside --out): one that cannot be
  // written fails before any work, and leaves no --out it made.
  std::optional<RunRecording> recording;
  if (!options.record_path.empty()) {
    try {
      recording.emplace(RecordingOptions{options.record_path, options.record_map_period_s}, config, map);
    } catch (...) {
      if (created) fs::remove(options.output_directory);
      throw;
    }
  }
  const bool interactive = !options.quiet && ::isatty(STDERR_FILENO);
  // Start-up analyses (starts, explorable area, oracle) take seconds on big maps: say so.
  const bool big_map = !options.quiet && map.limits().CellCount() > 1000000;
  const auto started = std::chrono::steady_clock::now();
  if (big_map) {
    std::fprintf(stderr, "  start-up: placing robots, explorable area%s on %d x %d cells...\n",
                 config.robots > 1 ? ", oracle meeting" : "", map.limits().width, map.limits().height);
  }
  bool first_progress = true;
  const ProgressCallback progress = [&](double time_s, double coverage) {
    if (options.quiet) return;
    if (big_map && std::exchange(first_progress, false)) {
      std::fprintf(stderr, "  start-up done in %.1f s\n",
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
    }
    if (interactive) {
      std::fprintf(stderr, "\r  simulated %6.0f / %.0f s, coverage %5.1f%%", time_s, config.time_limit_s,
                   100.0 * coverage);
    } else if (static_cast<long>(time_s) % 600 == 0) {
      std::fprintf(stderr, "  simulated %.0f / %.0f s, coverage %.1f%%\n", time_s, config.time_limit_s,
                   100.0 * coverage);
    }
  };
  RunOutcome outcome;
  try {
    BatchOptions batch;
    batch.progress = progress;
    batch.progress_period_s = 10.0;
    batch.layers_at_s = layers_at;
    batch.threads = options.threads > 0 ? options.threads : DefaultThreadCount();
    batch.recording = recording ? &*recording : nullptr;
    outcome = RunBatch(config, map, batch);
  } catch (...) {
    if (created) fs::remove(options.output_directory);
    throw;
  }
  if (interactive) std::fprintf(stderr, "\n");
  const std::string result_path = (fs::path(options.output_directory) / "result.json").string();
  WriteTextAtomically(result_path, ResultJson(config, map_path, outcome).dump(1) + "\n");
  std::string png_note;
  std::optional<LayerSnapshot> layers = std::move(outcome.layers);
  outcome.layers.reset();
  if (config.write_png) {
    const std::string png_path = (fs::path(options.output_directory) / "trajectories.png").string();
    WriteTrajectoryReport(map, outcome, report, png_path);
    png_note = ", " + png_path;
  }
  if (layers) {
    if (layers->time_s < options.layers_at_s - 1e-9) {
      std::fprintf(stderr, "rendezvous: warning: --layers-at %s: the run ended at %s s; layers.png shows its end\n",
                   FormatNumber(options.layers_at_s).c_str(), FormatNumber(layers->time_s).c_str());
    }
    RunOutcome at = OutcomeAt(outcome, layers->time_s);
    at.layers = std::move(layers);
    TrajectoryReportOptions layer_report = report;
    layer_report.method = report.method + " layers";
    const std::string png_path = (fs::path(options.output_directory) / "layers.png").string();
    WriteTrajectoryReport(map, at, layer_report, png_path);
    png_note += ", " + png_path;
  }
  if (options.frames_every_s > 0.0) {
    const std::string frames = (fs::path(options.output_directory) / "frames").string();
    std::error_code error;
    fs::create_directories(frames, error);
    if (error) throw InputError(frames + ": cannot create the frames directory (" + error.message() + ")");
    const int count = WriteTrajectoryFrames(map, outcome, report, options.frames_every_s, frames);
    png_note += ", " + std::to_string(count) + " frames in " + frames;
  }
  if (!options.record_path.empty()) png_note += ", " + options.record_path;
  std::printf("%s on %s, %d robot(s), seed %llu: %s at %.0f s simulated, coverage %.1f%% "
              "(%.1f%% of explorable), %.2f s wall (%.0fx real time) -> %s%s\n",
              config.method.c_str(), config.map.c_str(), config.robots,
              static_cast<unsigned long long>(config.seed), ToString(outcome.end_reason), outcome.sim_time_s,
              100.0 * outcome.coverage, 100.0 * outcome.explorable_coverage, outcome.wall_time_s, outcome.sim_time_s / outcome.wall_time_s,
              result_path.c_str(), png_note.c_str());
  return 0;
}

}  // namespace rendezvous
