// `rendezvous campaign`: runs a campaign (simulator/experiment/campaign_runner.h) and,
// once every run is in, writes its table and pictures
// (visualizer/campaign_report.h).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "simulator/experiment/campaign.h"
#include "simulator/experiment/campaign_runner.h"
#include "visualizer/campaign_report.h"

namespace rendezvous {

int CampaignCommand(const CampaignOptions& options) {
  const RenderBackend backend = BackendOption(options.render_backend);
  const CampaignPlan plan =
      LoadCampaign(options.config_path, options.seeds > 0 ? std::optional<int>(options.seeds) : std::nullopt,
                   options.overrides);
  ShardRuns(plan, options.shard);  // Checks --shard before anything is written.
  if (options.jobs < 0) throw InputError("--jobs: value " + std::to_string(options.jobs) + " must be >= 1");
  CampaignRunOptions run_options;
  run_options.jobs = options.jobs > 0 ? options.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  run_options.directory = options.output_directory.empty() ? "out/" + plan.name : options.output_directory;
  run_options.shard = options.shard;
  run_options.merge_directories = options.merge_directories;
  run_options.quiet = options.quiet;
  const std::string& directory = run_options.directory;
  PrepareOutputDirectory(directory);
  PrepareOutputDirectory((std::filesystem::path(directory) / "runs").string());
  // What a campaign killed while writing left behind.
  for (const char* part : {"", "runs", "plots", "reports"}) {
    RemoveStaleTemporaries((std::filesystem::path(directory) / part).string());
  }

  MapCache maps;
  const CampaignProgress progress = RunCampaign(plan, run_options, maps);
  if (progress.interrupted) {
    std::fprintf(stderr, "interrupted: %d run(s) written to %s/runs; the same command resumes\n", progress.finished,
                 directory.c_str());
    return 130;
  }
  for (const std::string& failure : progress.failures) std::fprintf(stderr, "%s\n", failure.c_str());
  const std::vector<RunRecord>& records = progress.records;
  if (records.size() < plan.runs.size()) {
    if (!progress.failures.empty()) {
      std::printf("%zu run(s) failed (above); %zu of %zu runs are in %s; the table is written once all are\n",
                  progress.failures.size(), records.size(), plan.runs.size(), directory.c_str());
      return 1;
    }
    std::printf("%zu of %zu runs of the campaign are in %s; the table is written once all are (run the other "
                "shards, then `rendezvous campaign --config %s --out DIR --merge SHARD_DIR...`)\n",
                records.size(), plan.runs.size(), directory.c_str(), options.config_path.c_str());
    return 0;
  }
  WriteCampaignReport(plan, records, directory, maps, backend);
  std::printf("campaign %s: %zu runs -> %s/index.md (table.md, table.csv, table.json, runs.csv, plots/, reports/)\n",
              plan.name.c_str(), records.size(), directory.c_str());
  return progress.failures.empty() ? 0 : 1;
}

}  // namespace rendezvous
