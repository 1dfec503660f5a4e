// A campaign: the paper's grid of batch runs (environments x team sizes x
// methods x seeds, paired by seed so FBR and FBE start from the same poses)
// and the table it reduces to. Planning and tables live here; running the
// plan on worker threads is the `campaign` command's job.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "simulator/experiment/run_config.h"
#include "simulator/experiment/statistics.h"

namespace rendezvous {

// One (environment, team size) row of the table.
struct CampaignCell {
  std::string environment;  // As the table names it, e.g. "Ring".
  int robots = 0;
  nlohmann::json paper;  // The paper's published figures for this row, or null.
};

struct CampaignRun {
  std::string id;  // e.g. "ring-m3-fbr-s04": the run's file name.
  int cell = 0;    // Index into CampaignPlan::cells.
  std::string method;
  std::uint64_t seed = 0;
  RunConfig config;
};

struct CampaignPlan {
  std::string source;
  std::string name;  // The campaign file's stem.
  std::string description;
  std::vector<std::string> methods;  // Two methods: the table compares methods[0] against methods[1].
  std::vector<CampaignCell> cells;
  std::vector<CampaignRun> runs;  // Cell by cell, then seed, then method.
};

// Reads a campaign file. `seeds` (when set) replaces the file's seed count;
// `overrides` ("key=value", as `run --set`) apply to every run after the
// file's own "set" and each cell's "set" (e.g. the cell's map and fixed
// starts), e.g. a parameter of one method that the other ignores.
// Every run's config is loaded and validated here, so a bad campaign fails
// before anything runs. Throws InputError naming the file, key and value.
CampaignPlan LoadCampaign(const std::string& path, std::optional<int> seeds = std::nullopt,
                          const std::vector<std::string>& overrides = {});

// Parses "i/n" (1 <= i <= n) and returns the runs of shard i: every n-th run.
std::vector<const CampaignRun*> ShardRuns(const CampaignPlan& plan, const std::string& shard);

// What the table needs from one run's result.json.
struct RunRecord {
  int cell = 0;
  std::string method;
  std::uint64_t seed = 0;
  bool rendezvous = false;
  std::string end_reason;
  std::optional<double> time_s;
  std::vector<std::optional<double>> cluster_times_s;
  double area_m2 = 0.0;
  std::optional<double> oracle_time_s;
  double time_limit_s = 0.0;
  // A robot stopped for good, stuck (goal handling "authors"): the paper
  // leaves such runs out.
  bool navigation_failure = false;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
};

// Reads a result.json of `run`; nullopt when it is not that run's result
// (a different config: a stale run to redo). Throws InputError when malformed.
std::optional<RunRecord> RecordFromResult(const CampaignRun& run, const nlohmann::json& result,
                                          const std::string& source);

struct MethodSummary {
  int runs = 0;
  int rendezvous = 0;
  double success_rate = 0.0;  // R.
  Interval success_rate_ci95;
  SampleSummary time_s;                 // Over runs that met (the paper's t).
  SampleSummary time_censored_s;        // Every run, a run that never met counted at the time limit.
  // The paper's rule: runs with a permanent navigation failure left out;
  // t over the others that met, R over the others.
  int navigation_failures = 0;
  SampleSummary time_paper_rule_s;
  double success_rate_paper_rule = 0.0;
  SampleSummary time_over_oracle;       // t / t_oracle over runs that met.
  SampleSummary area_m2;
  std::vector<SampleSummary> cluster_times_s;  // t_i for i = 1..robots, over runs that reached i.
};

struct CellSummary {
  const CampaignCell* cell = nullptr;
  std::vector<MethodSummary> methods;  // As CampaignPlan::methods.
  // Delta_t = (t_second - t_first) / t_first: positive when the first method
  // (FBR) is faster. This is the convention of the paper's numbers.
  std::optional<double> delta_t;
  std::optional<Interval> delta_t_ci95;  // Paired bootstrap over seeds.
  std::optional<double> delta_t_censored;
  std::optional<Interval> delta_t_censored_ci95;
  // Paired area difference (A_first - A_second) / A_second, in percent.
  SampleSummary area_difference_percent;
};

std::vector<CellSummary> SummarizeCampaign(const CampaignPlan& plan, const std::vector<RunRecord>& records);

// The table in three forms, plus the data of the paper's Fig. 4.
std::string CampaignMarkdown(const CampaignPlan& plan, const std::vector<CellSummary>& cells);
std::string CampaignCsv(const CampaignPlan& plan, const std::vector<CellSummary>& cells);
nlohmann::json CampaignJson(const CampaignPlan& plan, const std::vector<CellSummary>& cells);
// One row per run, for pandas.
std::string RunsCsv(const CampaignPlan& plan, const std::vector<RunRecord>& records);

}  // namespace rendezvous
