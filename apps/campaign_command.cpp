// `rendezvous campaign`: runs a campaign's batch runs on worker threads, one
// result file per run written atomically (so an interrupted campaign resumes
// where it stopped), then reduces them to the table.
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/json_input.h"
#include "common/text.h"
#include "simulator/batch_run.h"
#include "simulator/campaign.h"
#include "simulator/map_io.h"
#include "simulator/world_analyses.h"
#include "visualizer/line_plot.h"
#include "visualizer/trajectory_report.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::atomic<bool> interrupted{false};
void OnInterrupt(int) { interrupted = true; }

// Thrown from the progress callback to abandon a run when Ctrl-C arrives.
struct Interrupted {};

std::string RunPath(const std::string& directory, const CampaignRun& run) {
  return (fs::path(directory) / "runs" / (run.id + ".json")).string();
}

// The record of `run` in `directory`, or nullopt when absent or stale.
std::optional<RunRecord> ReadRecord(const std::string& directory, const CampaignRun& run, json* result = nullptr) {
  const std::string path = RunPath(directory, run);
  std::ifstream file(path);
  if (!file) return std::nullopt;
  json parsed = ParseJsonChecked(file, path);
  if (parsed.is_discarded()) return std::nullopt;  // Not ours (writes are atomic): redo it.
  std::optional<RunRecord> record = RecordFromResult(run, parsed, path);
  if (record && result) *result = std::move(parsed);
  return record;
}

std::string Clock(double seconds) {
  const long total = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  return text;
}

class MapCache {
 public:
  std::shared_ptr<const GroundTruthMap> Get(const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<const GroundTruthMap>& map = maps_[path];
    if (!map) map = std::make_shared<const GroundTruthMap>(LoadRosMap(path));
    return map;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const GroundTruthMap>> maps_;
};

// A picture's file name part: lower case, anything but letters, digits and '-' as '_'.
std::string Slug(const std::string& text) {
  std::string slug = LowerCase(text);
  for (char& c : slug) c = std::isalnum(static_cast<unsigned char>(c)) || c == '-' ? c : '_';
  return slug;
}

std::string Slug(const CampaignCell& cell) { return Slug(cell.environment + "-m" + std::to_string(cell.robots)); }

PlotPoint PointOf(double x, const SampleSummary& summary) {
  return {x, summary.mean.value_or(NAN), summary.stddev.value_or(NAN)};
}

// The campaign's pictures: Fig. 4 (time until the largest cluster has i
// robots, per cell; time to rendezvous against team size, per environment
// with several sizes) and FBR beside FBE on each cell's first seed. Returns
// the Markdown that links them.
std::string WritePictures(const CampaignPlan& plan, const std::vector<CellSummary>& cells,
                          const std::string& directory, MapCache& maps, RenderBackend backend) {
  const fs::path out(directory);
  fs::create_directories(out / "plots");
  fs::create_directories(out / "reports");
  std::string index;
  LinePlotOptions plot_options;
  plot_options.backend = backend;
  index += "## Time until the largest cluster has i robots (Fig. 4, left)\n\n"
           "Mean over the runs that reached i, band: one standard deviation (cut at 0).\n\n";
  std::map<std::string, std::vector<const CellSummary*>> by_environment;
  for (const CellSummary& cell : cells) {
    by_environment[cell.cell->environment].push_back(&cell);
    LinePlot plot;
    plot.title = cell.cell->environment + ", " + std::to_string(cell.cell->robots) + " robots";
    plot.x_label = "largest cluster size i";
    plot.whole_x = true;
    plot.y_label = "t_i (s)";
    plot.y_min = 0.0;
    for (size_t m = 0; m < plan.methods.size(); ++m) {
      PlotSeries series{UpperCase(plan.methods[m]), {}};
      const std::vector<SampleSummary>& times = cell.methods[m].cluster_times_s;
      for (size_t i = 0; i < times.size(); ++i) series.points.push_back(PointOf(i + 1.0, times[i]));
      plot.series.push_back(series);
    }
    const std::string name = "plots/cluster_size_" + Slug(*cell.cell) + ".png";
    WriteLinePlot(plot, plot_options, (out / name).string());
    index += "![" + plot.title + "](" + name + ")\n";
  }
  index += "\n## Time to rendezvous against team size (Fig. 4, right)\n\nMean over the runs that met.\n\n";
  for (const auto& [environment, rows] : by_environment) {
    if (rows.size() < 2) continue;
    LinePlot plot;
    plot.title = environment + ": time to rendezvous";
    plot.x_label = "robots m";
    plot.whole_x = true;
    plot.y_label = "t (s)";
    plot.y_min = 0.0;
    for (size_t m = 0; m < plan.methods.size(); ++m) {
      PlotSeries series{UpperCase(plan.methods[m]), {}};
      for (const CellSummary* row : rows) series.points.push_back(PointOf(row->cell->robots, row->methods[m].time_s));
      plot.series.push_back(series);
    }
    const std::string name = "plots/team_size_" + Slug(environment) + ".png";
    WriteLinePlot(plot, plot_options, (out / name).string());
    index += "![" + plot.title + "](" + name + ")\n";
  }
  index += "\n## Paths, " + UpperCase(plan.methods[0]) + " beside " + UpperCase(plan.methods[1]) +
           " (Fig. 1), each cell's first seed\n\n";
  TrajectoryReportOptions report_options;
  report_options.backend = backend;
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    std::vector<RunOutcome> outcomes;
    const CampaignRun* first = nullptr;
    for (const CampaignRun& run : plan.runs) {
      if (run.cell != static_cast<int>(c) || (first && run.seed != first->seed)) continue;
      if (!first) first = &run;
      const std::string path = RunPath(directory, run);
      std::ifstream file(path);
      outcomes.push_back(OutcomeFromResultJson(ParseJsonChecked(file, path), path));
    }
    report_options.seed = first->seed;
    const std::string name = "reports/" + Slug(plan.cells[c]) + "-s" + std::to_string(first->seed) + ".png";
    WriteComparisonReport(*maps.Get(ResolveMapPath(first->config)), outcomes,
                          {UpperCase(plan.methods[0]), UpperCase(plan.methods[1])}, report_options, (out / name).string());
    index += "![" + plan.cells[c].environment + ", " + std::to_string(plan.cells[c].robots) + " robots](" + name + ")\n";
  }
  return index;
}

void WriteTables(const CampaignPlan& plan, const std::vector<RunRecord>& records, const std::string& directory,
                 MapCache& maps, RenderBackend backend) {
  const std::vector<CellSummary> cells = SummarizeCampaign(plan, records);
  const fs::path out(directory);
  WriteTextAtomically((out / "table.md").string(), CampaignMarkdown(plan, cells));
  WriteTextAtomically((out / "table.csv").string(), CampaignCsv(plan, cells));
  WriteTextAtomically((out / "table.json").string(), CampaignJson(plan, cells).dump(1) + "\n");
  WriteTextAtomically((out / "runs.csv").string(), RunsCsv(plan, records));
  const std::string pictures = WritePictures(plan, cells, directory, maps, backend);
  WriteTextAtomically((out / "index.md").string(),
                      "# Campaign `" + plan.name + "`\n\nThe table: [table.md](table.md) (also [table.csv](table.csv), "
                      "[table.json](table.json)); every run: [runs.csv](runs.csv) and `runs/*.json`.\n\n" + pictures);
}

}  // namespace

int CampaignCommand(const CampaignOptions& options) {
  const RenderBackend backend = BackendOption(options.render_backend);
  const CampaignPlan plan =
      LoadCampaign(options.config_path, options.seeds > 0 ? std::optional<int>(options.seeds) : std::nullopt,
                   options.overrides);
  const std::vector<const CampaignRun*> shard = ShardRuns(plan, options.shard);
  if (options.jobs < 0) throw InputError("--jobs: value " + std::to_string(options.jobs) + " must be >= 1");
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  const std::string directory = options.output_directory.empty() ? "out/" + plan.name : options.output_directory;
  std::error_code error;
  if (fs::exists(directory, error) && !fs::is_directory(directory, error)) {
    throw InputError(directory + ": --out exists and is not a directory");
  }
  fs::create_directories(fs::path(directory) / "runs", error);
  if (error) throw InputError(directory + ": --out cannot be created (" + error.message() + ")");
  // What a campaign killed while writing left behind.
  for (const char* part : {"", "runs", "plots", "reports"}) RemoveStaleTemporaries((fs::path(directory) / part).string());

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
                 already, todo.size(), jobs, directory.c_str());
  }

  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  MapCache maps;
  WorldAnalyses analyses;  // After `maps`, whose maps it points to.
  std::mutex output_mutex;
  std::atomic<size_t> next{0};
  int finished = 0;
  double simulated_s = 0.0;
  std::vector<std::string> failures;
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
        const RunOutcome outcome = RunBatch(
            run.config, *map, nullptr, [](double, double) { if (interrupted) throw Interrupted{}; }, 10.0,
            std::nullopt, &analyses);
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
  for (int i = 0; i < std::min<int>(jobs, static_cast<int>(todo.size())); ++i) workers.emplace_back(worker);
  for (std::thread& thread : workers) thread.join();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (interactive && !todo.empty()) std::fprintf(stderr, "\n");
  const double wall_s = elapsed();
  if (!todo.empty()) {
    std::fprintf(stderr, "%d run(s) in %.1f s wall: %.0f simulated s per wall s\n", finished, wall_s,
                 wall_s > 0 ? simulated_s / wall_s : 0.0);
  }
  if (interrupted) {
    std::fprintf(stderr, "interrupted: %d run(s) written to %s/runs; the same command resumes\n", finished,
                 directory.c_str());
    return 130;
  }
  for (const std::string& failure : failures) std::fprintf(stderr, "%s\n", failure.c_str());

  std::vector<RunRecord> records;
  for (const CampaignRun& run : plan.runs) {
    if (std::optional<RunRecord> record = ReadRecord(directory, run)) records.push_back(*record);
  }
  if (records.size() < plan.runs.size()) {
    if (!failures.empty()) {
      std::printf("%zu run(s) failed (above); %zu of %zu runs are in %s; the table is written once all are\n",
                  failures.size(), records.size(), plan.runs.size(), directory.c_str());
      return 1;
    }
    std::printf("%zu of %zu runs of the campaign are in %s; the table is written once all are (run the other "
                "shards, then `rendezvous campaign --config %s --out DIR --merge SHARD_DIR...`)\n",
                records.size(), plan.runs.size(), directory.c_str(), options.config_path.c_str());
    return 0;
  }
  WriteTables(plan, records, directory, maps, backend);
  std::printf("campaign %s: %zu runs -> %s/index.md (table.md, table.csv, table.json, runs.csv, plots/, reports/)\n",
              plan.name.c_str(), records.size(), directory.c_str());
  return failures.empty() ? 0 : 1;
}

}  // namespace rendezvous
