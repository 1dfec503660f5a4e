#include "simulator/experiment/campaign_runner.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/json_input.h"
#include "simulator/experiment/batch_run.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/world_analyses.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::atomic<bool> interrupted{false};
void OnInterrupt(int) { interrupted = true; }

// Thrown from the progress callback to abandon a run when Ctrl-C arrives.
struct Interrupted {};

std::string Clock(double seconds) {
  const long total = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  return text;
}

}  // namespace

std::shared_ptr<const GroundTruthMap> MapCache::Get(const std::string& path) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::shared_ptr<const GroundTruthMap>& map = maps_[path];
  if (!map) map = std::make_shared<const GroundTruthMap>(LoadRosMap(path));
  return map;
}

std::string RunPath(const std::string& directory, const CampaignRun& run) {
  return (fs::path(directory) / "runs" / (run.id + ".json")).string();
}

std::optional<RunRecord> ReadRecord(const std::string& directory, const CampaignRun& run, json* result) {
  const std::string path = RunPath(directory, run);
  std::ifstream file(path);
  if (!file) return std::nullopt;
  json parsed = ParseJsonChecked(file, path);
  if (parsed.is_discarded()) return std::nullopt;  // Not ours (writes are atomic): redo it.
  std::optional<RunRecord> record = RecordFromResult(run, parsed, path);
  if (record && result) *result = std::move(parsed);
  return record;
}

CampaignProgress RunCampaign(const CampaignPlan& plan, const CampaignRunOptions& options, MapCache& maps) {
  const std::vector<const CampaignRun*> shard = ShardRuns(plan, options.shard);
  const std::string& directory = options.directory;
  CampaignProgress progress;
  // Merging shards: copy each shard's finished runs in, run nothing.
  for (const std::string& source : options.merge_directories) {
    if (!fs::is_directory(fs::path(source) / "runs")) throw InputError(source + ": --merge names no campaign output (no runs/)");
    int copied = 0;
    for (const CampaignRun& run : plan.runs) {
      json result;
      if (ReadRecord(directory, run) || !ReadRecord(source, run, &result)) continue;
      WriteTextAtomically(RunPath(directory, run), result.dump(1) + "\n");
      ++copied;
    }
    std::printf("merged %d run(s) from %s\n", copied, source.c_str());
  }

  std::vector<const CampaignRun*> todo;
  if (options.merge_directories.empty()) {
    for (const CampaignRun* run : shard) {
      if (!ReadRecord(directory, *run)) todo.push_back(run);
    }
  }
  const int already = static_cast<int>(shard.size() - todo.size());
  const bool interactive = !options.quiet && ::isatty(STDERR_FILENO);
  if (options.merge_directories.empty()) {
    std::fprintf(stderr, "campaign %s: %zu runs%s, %d already done, %zu to run on %d worker(s) -> %s\n",
                 plan.name.c_str(), shard.size(),
                 options.shard.empty() ? "" : (" in shard " + options.shard + " of " +
                                               std::to_string(plan.runs.size())).c_str(),
                 already, todo.size(), options.jobs, directory.c_str());
  }

  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  WorldAnalyses analyses;  // Points into `maps`, which outlives it.
  std::mutex output_mutex;
  std::atomic<size_t> next{0};
  int& finished = progress.finished;
  double simulated_s = 0.0;
  std::vector<std::string>& failures = progress.failures;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  const auto show_progress = [&](const std::string& line) {  // Caller holds output_mutex.
    const double seconds = elapsed();
    const double eta = finished > 0 ? seconds / finished * (todo.size() - finished) : 0.0;
    if (interactive) {
      const int width = 30;
      const int filled = todo.empty() ? width : static_cast<int>(width * finished / todo.size());
      std::fprintf(stderr, "\r\033[K%s\n[%s%s] %d/%zu runs, elapsed %s, ETA %s", line.c_str(),
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), finished, todo.size(),
                   Clock(seconds).c_str(), finished > 0 ? Clock(eta).c_str() : "?");
    } else if (!options.quiet) {
      std::fprintf(stderr, "[%d/%zu, elapsed %s, ETA %s] %s\n", finished, todo.size(), Clock(seconds).c_str(),
                   finished > 0 ? Clock(eta).c_str() : "?", line.c_str());
    }
  };
  const auto worker = [&] {
    for (size_t index = next++; index < todo.size() && !interrupted; index = next++) {
      const CampaignRun& run = *todo[index];
      std::string line;
      try {
        const std::string map_path = ResolveMapPath(run.config);
        const std::shared_ptr<const GroundTruthMap> map = maps.Get(map_path);
        BatchOptions batch;
        batch.progress = [](double, double) { if (interrupted) throw Interrupted{}; };
        batch.progress_period_s = 10.0;
        batch.analyses = &analyses;
        const RunOutcome outcome = RunBatch(run.config, *map, batch);
        WriteTextAtomically(RunPath(directory, run), ResultJson(run.config, map_path, outcome).dump(1) + "\n");
        char text[200];
        std::snprintf(text, sizeof text, "%s: %s at %.0f s (%.1f s wall)", run.id.c_str(),
                      ToString(outcome.end_reason), outcome.sim_time_s, outcome.wall_time_s);
        line = text;
        std::lock_guard<std::mutex> lock(output_mutex);
        simulated_s += outcome.sim_time_s;
      } catch (const Interrupted&) {
        return;
      } catch (const std::exception& failure) {
        line = run.id + ": FAILED: " + failure.what();
        std::lock_guard<std::mutex> lock(output_mutex);
        failures.push_back(line);
      }
      std::lock_guard<std::mutex> lock(output_mutex);
      ++finished;
      show_progress(line);
    }
  };
  std::vector<std::thread> workers;
  for (int i = 0; i < std::min<int>(options.jobs, static_cast<int>(todo.size())); ++i) workers.emplace_back(worker);
  for (std::thread& thread : workers) thread.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (interactive && !todo.empty()) std::fprintf(stderr, "\n");
  const double wall_s = elapsed();
  if (!todo.empty()) {
    std::fprintf(stderr, "%d run(s) in %.1f s wall: %.0f simulated s per wall s\n", finished, wall_s,
                 wall_s > 0 ? simulated_s / wall_s : 0.0);
  }
  progress.interrupted = interrupted;
  interrupted = false;

  for (const CampaignRun& run : plan.runs) {
    if (std::optional<RunRecord> record = ReadRecord(directory, run)) progress.records.push_back(*record);
  }
  return progress;
}

}  // namespace rendezvous
