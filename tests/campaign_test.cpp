// Campaign plans (cells x seeds x methods, paired by seed), shards, reading
// results back, and the table's figures on hand-made records.
#include <doctest/doctest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "common/input_error.h"
#include "simulator/experiment/campaign.h"
#include "tests/temp_dir.h"

namespace rendezvous {
namespace {

using nlohmann::json;
using testing::TempDir;

// A campaign file in `dir` over a one-line base config; `extra` is spliced
// into the top-level object.
std::string WriteCampaign(const TempDir& dir, const std::string& cells, const std::string& extra = "") {
  dir.Write("base.json", R"({"map": "ring", "time_limit_s": 1000})");
  return dir.Write("grid.json", "{" + extra + R"("cells": )" + cells + "}");
}

const char* kTwoCells =
    R"([{"environment": "Ring", "config": "base.json", "robots": 3, "paper": {"fbr": {"t": 10}}},
        {"environment": "Office", "config": "base.json", "robots": 5}])";

void CheckCampaignError(const std::string& path, const std::vector<std::string>& parts) {
  try {
    LoadCampaign(path);
    FAIL("LoadCampaign accepted a bad campaign");
  } catch (const InputError& error) {
    const std::string message = error.what();
    INFO(message);
    CHECK(message.find(path) != std::string::npos);
    for (const std::string& part : parts) {
      CAPTURE(part);
      CHECK(message.find(part) != std::string::npos);
    }
  }
}

TEST_CASE("campaign: a plan has every cell x seed x method, paired by seed, with configs overridden") {
  TempDir dir;
  const CampaignPlan plan = LoadCampaign(WriteCampaign(dir, kTwoCells, R"("seeds": 3, "set": {"write_png": false},)"));
  CHECK(plan.name == "grid");
  CHECK(plan.methods == std::vector<std::string>{"fbr", "fbe"});
  REQUIRE(plan.cells.size() == 2u);
  CHECK(plan.cells[0].paper["fbr"]["t"] == 10);
  CHECK(plan.cells[1].paper.is_null());
  REQUIRE(plan.runs.size() == 2u * 3u * 2u);
  CHECK(plan.runs[0].id == "ring-m3-fbr-s001");
  CHECK(plan.runs[1].id == "ring-m3-fbe-s001");
  CHECK(plan.runs.back().id == "office-m5-fbe-s003");
  for (const CampaignRun& run : plan.runs) {
    CHECK(run.config.method == run.method);
    CHECK(run.config.seed == run.seed);
    CHECK(run.config.robots == plan.cells[run.cell].robots);
    CHECK_FALSE(run.config.write_png);
    CHECK(run.config.time_limit_s == 1000.0);
  }
  // Pairs differ only in the method.
  json first = ToJson(plan.runs[0].config), second = ToJson(plan.runs[1].config);
  first.erase("method");
  second.erase("method");
  CHECK(first == second);
  // --seeds replaces the file's count.
  CHECK(LoadCampaign(dir.File("grid.json"), 1).runs.size() == 4u);
  // --set applies to every run, after the file's "set".
  const CampaignPlan overridden =
      LoadCampaign(dir.File("grid.json"), 1, {"exploration.virtual_extra_distance_m=20", "write_png=true"});
  for (const CampaignRun& run : overridden.runs) {
    CHECK(run.config.exploration.virtual_extra_distance_m == 20.0);
    CHECK(run.config.write_png);
  }
  for (const CampaignRun& run : plan.runs) CHECK(run.config.exploration.virtual_extra_distance_m == 0.0);
}

TEST_CASE("campaign: a cell's set applies after the campaign's and before the command line's") {
  TempDir dir;
  const std::string path = WriteCampaign(
      dir,
      R"([{"environment": "Ring", "config": "base.json", "robots": 3,
           "set": {"lidar.range_m": 8, "starts.poses": [[1, 2, 0], [3, 4, 0], [5, 6, 0]]}},
          {"environment": "Office", "config": "base.json", "robots": 3}])",
      R"("seeds": 1, "set": {"lidar.range_m": 9, "write_png": false},)");
  const CampaignPlan plan = LoadCampaign(path);
  REQUIRE(plan.runs.size() == 4u);
  CHECK(plan.runs[0].config.lidar.range_m == 8.0);
  REQUIRE(plan.runs[0].config.starts.poses.size() == 3u);
  CHECK(plan.runs[0].config.starts.poses[2].x == 5.0);
  CHECK(plan.runs[2].config.lidar.range_m == 9.0);
  CHECK(plan.runs[2].config.starts.poses.empty());
  const CampaignPlan overridden = LoadCampaign(path, std::nullopt, {"lidar.range_m=7", "starts.poses=[]"});
  for (const CampaignRun& run : overridden.runs) {
    CHECK(run.config.lidar.range_m == 7.0);
    CHECK(run.config.starts.poses.empty());
  }
  CheckCampaignError(WriteCampaign(dir, R"([{"environment": "Ring", "config": "base.json", "robots": 3,
                                             "set": {"lidar.range_m": -2}}])"),
                     {"cells[0].set", "lidar.range_m", "-2"});
}

TEST_CASE("campaign: every shipped campaign loads, and its runs are Table I's runs by id") {
  const std::string directory = RENDEZVOUS_SOURCE_DIR "/config/campaigns";
  const CampaignPlan table = LoadCampaign(directory + "/table1.json");
  REQUIRE(table.runs.size() == 180u);
  // With seeds up to 50, as the largest shipped campaign.
  const CampaignPlan wide = LoadCampaign(directory + "/table1.json", 50);
  std::map<std::string, const CampaignRun*> by_id;
  for (const CampaignRun& run : wide.runs) by_id[run.id] = &run;
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    if (entry.path().extension() != ".json") continue;
    CAPTURE(entry.path().string());
    const CampaignPlan plan = LoadCampaign(entry.path().string());
    ++loaded;
    // Same ids mean the same map, robots, method and seed, so runs of one
    // file can be merged into, or read beside, another's.
    for (const CampaignRun& run : plan.runs) {
      CAPTURE(run.id);
      const auto match = by_id.find(run.id);
      REQUIRE(match != by_id.end());
      // The authors'-setup grids run the same cells on the authors' buildings.
      const bool authors = plan.name.rfind("table1-authors", 0) == 0;
      CHECK(run.config.map == (authors ? "authors-" : "") + match->second->config.map);
      CHECK(run.config.robots == match->second->config.robots);
      CHECK(run.config.seed == match->second->config.seed);
      CHECK(run.config.method == match->second->config.method);
      // The files copy Table I's cells: the paper's figures must not drift.
      const CampaignCell& cell = plan.cells[run.cell];
      const CampaignCell& table_cell = wide.cells[match->second->cell];
      CHECK(cell.environment == table_cell.environment);
      CHECK(cell.paper == table_cell.paper);
    }
  }
  CHECK(loaded >= 4);
  // The explore-first generalisation grid: Table I's runs with alpha 0.87 and
  // virtual frontiers ranked 150 m farther, nothing else changed.
  const CampaignPlan explore_first = LoadCampaign(directory + "/table1-explore-first.json");
  REQUIRE(explore_first.runs.size() == table.runs.size());
  for (size_t i = 0; i < table.runs.size(); ++i) {
    CHECK(explore_first.runs[i].config.exploration.alpha == 0.87);
    CHECK(explore_first.runs[i].config.exploration.virtual_extra_distance_m == 150.0);
    RunConfig expected = explore_first.runs[i].config;
    expected.exploration.alpha = table.runs[i].config.exploration.alpha;
    expected.exploration.virtual_extra_distance_m = table.runs[i].config.exploration.virtual_extra_distance_m;
    CHECK(ToJson(expected) == ToJson(table.runs[i].config));
  }
}

TEST_CASE("campaign: a bad --set is a one-line error naming it") {
  TempDir dir;
  const std::string path = WriteCampaign(dir, kTwoCells);
  const auto error_of = [&path](const std::string& assignment) {
    try {
      LoadCampaign(path, std::nullopt, {assignment});
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  CHECK(error_of("seed=3").find("--set seed=3: key 'seed' is set by the campaign") == 0);
  CHECK(error_of("exploration.virtual_extra_distance_m=-1").find("--set exploration.virtual_extra_distance_m=-1") == 0);
  CHECK(error_of("exploration.virtual_extra_distance_m=-1").find("-1") != std::string::npos);
  CHECK(error_of("no_such_key=1").find("no_such_key") != std::string::npos);
  CHECK(error_of("novalue").find("--set novalue: expected key=value") == 0);
}

TEST_CASE("campaign: bad campaign files are one-line errors naming the file and key") {
  TempDir dir;
  CheckCampaignError(WriteCampaign(dir, kTwoCells, R"("sedes": 3,)"), {"'sedes'"});
  CheckCampaignError(WriteCampaign(dir, kTwoCells, R"("seeds": 0,)"), {"'seeds'", "0"});
  CheckCampaignError(WriteCampaign(dir, kTwoCells, R"("methods": ["fbr"],)"), {"'methods'"});
  CheckCampaignError(WriteCampaign(dir, kTwoCells, R"("set": {"robots": 4},)"), {"'set.robots'"});
  CheckCampaignError(WriteCampaign(dir, kTwoCells, R"("set": {"lidar.range_m": -1},)"), {"lidar.range_m", "-1"});
  CheckCampaignError(WriteCampaign(dir, R"([{"environment": "Ring", "config": "none.json", "robots": 3}])"),
                     {"'cells[0].config'", "none.json"});
  CheckCampaignError(WriteCampaign(dir, R"([{"environment": "Ring", "config": "base.json", "robots": 1}])"),
                     {"'cells[0].robots'", "1"});
  CheckCampaignError(WriteCampaign(dir, R"([{"environment": "Ring", "config": "base.json", "robots": 3, "x": 1}])"),
                     {"'cells[0].x'"});
  CheckCampaignError(WriteCampaign(dir, R"([{"environment": "Ring", "config": "base.json", "robots": 3},
                                            {"environment": "ring", "config": "base.json", "robots": 3}])"),
                     {"'cells'", "ring-m3"});
  CheckCampaignError(WriteCampaign(dir, "[]"), {"'cells'"});
  // Names become file names: caught when the campaign loads, not after simulating.
  CheckCampaignError(WriteCampaign(dir, R"([{"environment": "Ring/A", "config": "base.json", "robots": 3}])"),
                     {"'cells[0].environment'", "Ring/A", "names the runs' files"});
  CheckCampaignError(WriteCampaign(dir, R"([{"environment": "..", "config": "base.json", "robots": 3}])"),
                     {"'cells[0].environment'"});
  CheckCampaignError(dir.Write("broken.json", "{"), {"broken.json: not valid JSON"});
  CheckCampaignError(dir.Write("list.json", "[1]"), {"list.json: not a JSON object"});
}

TEST_CASE("campaign: shards split the runs without overlap and cover them all") {
  TempDir dir;
  const CampaignPlan plan = LoadCampaign(WriteCampaign(dir, kTwoCells, R"("seeds": 5,)"));
  std::multiset<std::string> seen;
  for (int i = 1; i <= 3; ++i) {
    for (const CampaignRun* run : ShardRuns(plan, std::to_string(i) + "/3")) seen.insert(run->id);
  }
  CHECK(seen.size() == plan.runs.size());
  CHECK(std::set<std::string>(seen.begin(), seen.end()).size() == plan.runs.size());
  CHECK(ShardRuns(plan, "").size() == plan.runs.size());
  CHECK(ShardRuns(plan, "2/3").front() == &plan.runs[1]);
  for (const char* bad : {"0/3", "4/3", "1/0", "x", "1/2/3", "1/2x"}) {
    CAPTURE(bad);
    CHECK_THROWS_AS(ShardRuns(plan, bad), InputError);
  }
}

json ResultFor(const CampaignRun& run, std::optional<double> time_s) {
  return {{"config", ToJson(run.config)},
          {"rendezvous", time_s.has_value()},
          {"end_reason", time_s ? "rendezvous" : "time_limit"},
          {"time_s", time_s ? json(*time_s) : json(nullptr)},
          {"cluster_times_s", {0.0, time_s ? json(*time_s) : json(nullptr)}},
          {"area_m2", 100.0},
          {"oracle_time_s", 50.0},
          {"sim_time_s", time_s.value_or(1000.0)},
          {"wall_time_s", 1.0}};
}

TEST_CASE("campaign: a result is read back only for the run whose config produced it") {
  TempDir dir;
  const CampaignPlan plan = LoadCampaign(WriteCampaign(dir, kTwoCells, R"("seeds": 1,)"));
  const std::optional<RunRecord> record = RecordFromResult(plan.runs[0], ResultFor(plan.runs[0], 120.0), "r.json");
  REQUIRE(record);
  CHECK(record->rendezvous);
  CHECK(*record->time_s == 120.0);
  CHECK(record->method == "fbr");
  CHECK(record->cluster_times_s.size() == 2u);
  // The FBE run's result is stale for the FBR run: redo it.
  CHECK_FALSE(RecordFromResult(plan.runs[0], ResultFor(plan.runs[1], 120.0), "r.json"));
  json broken = ResultFor(plan.runs[0], 120.0);
  broken.erase("area_m2");
  CHECK_THROWS_AS(RecordFromResult(plan.runs[0], broken, "r.json"), InputError);
  CHECK_THROWS_AS(RecordFromResult(plan.runs[0], json::array(), "r.json"), InputError);
}

TEST_CASE("campaign: the table's t, R, Delta_t and area difference on hand-made runs") {
  TempDir dir;
  const CampaignPlan plan = LoadCampaign(WriteCampaign(
      dir, R"([{"environment": "Ring", "config": "base.json", "robots": 2, "paper": {"delta_t": 0.66}}])",
      R"("seeds": 2,)"));
  // Seed 1: FBR 100 s, FBE 300 s. Seed 2: FBR 200 s, FBE never (limit 1000 s).
  std::vector<RunRecord> records;
  const std::vector<std::optional<double>> times = {100.0, 300.0, 200.0, std::nullopt};
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    json result = ResultFor(plan.runs[i], times[i]);
    result["area_m2"] = plan.runs[i].method == "fbr" ? 90.0 : 100.0;
    // Seed 2's FBR run met, but one robot had stopped for good, stuck.
    if (i == 2) result["robot_results"] = {{{"stopped_stuck", false}}, {{"stopped_stuck", true}}};
    records.push_back(*RecordFromResult(plan.runs[i], result, "r.json"));
  }
  const std::vector<CellSummary> cells = SummarizeCampaign(plan, records);
  REQUIRE(cells.size() == 1u);
  const MethodSummary& fbr = cells[0].methods[0];
  const MethodSummary& fbe = cells[0].methods[1];
  CHECK(fbr.runs == 2);
  CHECK(fbr.success_rate == 1.0);
  CHECK(fbe.success_rate == 0.5);
  CHECK(*fbr.time_s.mean == 150.0);
  CHECK(*fbe.time_s.mean == 300.0);
  CHECK(fbe.time_s.count == 1);
  CHECK(*fbe.time_censored_s.mean == 650.0);
  CHECK(*fbr.time_over_oracle.mean == doctest::Approx(3.0));
  // Positive: FBR faster, the paper's numbers' convention.
  CHECK(*cells[0].delta_t == doctest::Approx(1.0));
  CHECK(*cells[0].delta_t_censored == doctest::Approx((650.0 - 150.0) / 150.0));
  CHECK(*cells[0].area_difference_percent.mean == doctest::Approx(-10.0));
  REQUIRE(fbe.cluster_times_s.size() == 2u);
  CHECK(fbe.cluster_times_s[1].count == 1);
  CHECK(*fbe.cluster_times_s[1].mean == 300.0);
  // The paper's rule leaves out the run with the navigation failure.
  CHECK(fbr.navigation_failures == 1);
  CHECK(fbr.time_paper_rule_s.count == 1);
  CHECK(*fbr.time_paper_rule_s.mean == 100.0);
  CHECK(fbr.success_rate_paper_rule == 1.0);
  CHECK(fbe.navigation_failures == 0);
  CHECK(fbe.success_rate_paper_rule == 0.5);

  const std::string markdown = CampaignMarkdown(plan, cells);
  CHECK(markdown.find("| Ring | 2 | ours (2+2 runs) | 150.0 | 70.7 | 1.00 | 300.0 | - | 0.50 | 1.00 |") !=
        std::string::npos);
  CHECK(markdown.find("| | | paper |") != std::string::npos);
  CHECK(markdown.find("0.66") != std::string::npos);
  const json table = CampaignJson(plan, cells);
  CHECK(table["cells"][0]["methods"]["fbe"]["R"] == 0.5);
  CHECK(table["delta_t_convention"].get<std::string>().find("positive = fbr faster") != std::string::npos);
  const std::string csv = CampaignCsv(plan, cells);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 3);
  const std::string runs = RunsCsv(plan, records);
  CHECK(std::count(runs.begin(), runs.end(), '\n') == 5);
  CHECK(runs.find("Ring,2,fbe,2,false,time_limit,false,,50") != std::string::npos);
  CHECK(runs.find("Ring,2,fbr,2,true,rendezvous,true,200") != std::string::npos);
  CHECK(markdown.find("| Ring | 2 | 0 | 1 | 100.0 | 1.00 | 1 | 0 | 300.0 | 0.50 |") != std::string::npos);
}

TEST_CASE("campaign: CSV fields with a comma or a quote are quoted as RFC 4180 says") {
  TempDir dir;
  const CampaignPlan plan = LoadCampaign(WriteCampaign(
      dir, R"([{"environment": "Ring, \"A\"", "config": "base.json", "robots": 2}])", R"("seeds": 1,)"));
  std::vector<RunRecord> records;
  for (const CampaignRun& run : plan.runs) records.push_back(*RecordFromResult(run, ResultFor(run, 100.0), "r.json"));
  const std::string runs = RunsCsv(plan, records);
  CHECK(runs.find("\n\"Ring, \"\"A\"\"\",2,fbr,1,true,") != std::string::npos);
  const std::string table = CampaignCsv(plan, SummarizeCampaign(plan, records));
  CHECK(table.find("\n\"Ring, \"\"A\"\"\",2,fbr,") != std::string::npos);
  // Every row has as many fields as the header once quoted commas are not counted.
  const auto fields = [](const std::string& line) {
    int count = 1;
    bool quoted = false;
    for (const char c : line) {
      if (c == '"') quoted = !quoted;
      count += c == ',' && !quoted;
    }
    return count;
  };
  std::istringstream lines(runs);
  std::string header, line;
  std::getline(lines, header);
  while (std::getline(lines, line)) CHECK(fields(line) == fields(header));
}

}  // namespace
}  // namespace rendezvous
