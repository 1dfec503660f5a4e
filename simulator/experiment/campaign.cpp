#include "simulator/experiment/campaign.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/input_error.h"
#include "common/json_input.h"
#include "common/text.h"

namespace rendezvous {
namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& source, const std::string& key, const json& value,
                       const std::string& problem) {
  std::string shown = value.dump();
  if (shown.size() > 60) shown = shown.substr(0, 57) + "...";
  throw InputError(source + ": key '" + key + "': value " + shown + " " + problem);
}

void RejectUnknownKeys(const json& object, const std::vector<std::string>& known, const std::string& source,
                       const std::string& prefix) {
  for (const auto& [key, value] : object.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      Fail(source, prefix + key, value, "is not a campaign key");
    }
  }
}

int ReadInt(const json& object, const std::string& key, int min, int max, const std::string& source,
            const std::string& prefix, std::optional<int> fallback = std::nullopt) {
  if (!object.contains(key)) {
    if (fallback) return *fallback;
    throw InputError(source + ": key '" + prefix + key + "' is missing");
  }
  const json& value = object.at(key);
  if (!value.is_number_integer() || value.get<long long>() < min || value.get<long long>() > max) {
    Fail(source, prefix + key, value, "must be an integer in [" + std::to_string(min) + ", " +
                                          std::to_string(max) + "]");
  }
  return value.get<int>();
}

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

std::string Number(const std::optional<double>& value, const char* format = "%.1f") {
  return value ? Format(format, *value) : "-";
}

std::string IntervalText(const std::optional<Interval>& interval, const char* format = "%.0f") {
  return interval ? "[" + Format(format, interval->low) + ", " + Format(format, interval->high) + "]" : "-";
}

json OptionalJson(const std::optional<double>& value) { return value ? json(*value) : json(nullptr); }

json IntervalJson(const std::optional<Interval>& interval) {
  return interval ? json::array({interval->low, interval->high}) : json(nullptr);
}

json SummaryJson(const SampleSummary& summary) {
  return {{"count", summary.count},
          {"mean", OptionalJson(summary.mean)},
          {"stddev", OptionalJson(summary.stddev)},
          {"mean_ci95", IntervalJson(summary.mean_ci95)}};
}

// Delta_t = (mean of `second` - mean of `first`) / mean of `first`, over the
// seeds `indices` pick; only runs that have a time count in each mean.
std::optional<double> DeltaOfMeans(const std::vector<std::optional<double>>& first,
                                   const std::vector<std::optional<double>>& second,
                                   const std::vector<int>& indices) {
  double sum_first = 0.0, sum_second = 0.0;
  int count_first = 0, count_second = 0;
  for (const int index : indices) {
    if (first[index]) sum_first += *first[index], ++count_first;
    if (second[index]) sum_second += *second[index], ++count_second;
  }
  if (count_first == 0 || count_second == 0 || sum_first <= 0.0) return std::nullopt;
  const double mean_first = sum_first / count_first;
  return (sum_second / count_second - mean_first) / mean_first;
}

std::vector<int> AllIndices(size_t count) {
  std::vector<int> indices(count);
  for (size_t i = 0; i < count; ++i) indices[i] = static_cast<int>(i);
  return indices;
}

}  // namespace

CampaignPlan LoadCampaign(const std::string& path, std::optional<int> seeds,
                          const std::vector<std::string>& overrides) {
  const json campaign = ReadJsonFile(path, "campaign file");
  if (!campaign.is_object()) throw InputError(path + ": not a JSON object");
  RejectUnknownKeys(campaign, {"description", "seeds", "first_seed", "methods", "set", "cells"}, path, "");

  CampaignPlan plan;
  plan.source = path;
  plan.name = std::filesystem::path(path).stem().string();
  if (campaign.contains("description")) {
    if (!campaign["description"].is_string()) Fail(path, "description", campaign["description"], "must be a string");
    plan.description = campaign["description"].get<std::string>();
  }
  const int seed_count = seeds ? *seeds : ReadInt(campaign, "seeds", 1, 100000, path, "", 10);
  if (seed_count < 1 || seed_count > 100000) Fail("--seeds", "seeds", seed_count, "must be in [1, 100000]");
  const int first_seed = ReadInt(campaign, "first_seed", 0, 1 << 30, path, "", 1);

  const json methods = campaign.value("methods", json::array({"fbr", "fbe"}));
  if (!methods.is_array() || methods.size() != 2 || !methods[0].is_string() || !methods[1].is_string() ||
      methods[0] == methods[1]) {
    Fail(path, "methods", methods, "must be two different method names, e.g. [\"fbr\", \"fbe\"]");
  }
  plan.methods = {methods[0].get<std::string>(), methods[1].get<std::string>()};

  const auto set_by_campaign = [](const std::string& key) {
    return key == "robots" || key == "method" || key == "seed";
  };
  // A "set" object (the campaign's or a cell's) as overrides, each checked
  // alone so an error names this file and the key rather than a --set.
  // `robots`: the team size the keys are checked with (starts.poses needs one pose per robot).
  const auto read_set = [&](const json& set, const std::string& name, int robots, std::vector<std::string>* out) {
    if (!set.is_object()) Fail(path, name, set, "must be an object of config keys and values");
    for (const auto& [key, value] : set.items()) {
      if (set_by_campaign(key)) {
        Fail(path, name + "." + key, value, "is set by the campaign itself (cells, methods, seeds)");
      }
      out->push_back(key + "=" + value.dump());
      try {
        ParseRunConfig(json{{"robots", robots}}, path, {out->back()});
      } catch (const InputError& error) {
        const std::string message = error.what();
        const size_t detail = message.find(": key '");
        throw InputError(path + ": " + name + (detail == std::string::npos ? ": " + message : message.substr(detail)));
      }
    }
  };
  std::vector<std::string> common_overrides;
  if (campaign.contains("set")) read_set(campaign["set"], "set", 1, &common_overrides);
  std::vector<std::string> command_line_overrides;
  for (const std::string& assignment : overrides) {
    const std::string key = assignment.substr(0, assignment.find('='));
    if (set_by_campaign(key)) {
      throw InputError("--set " + assignment + ": key '" + key +
                       "' is set by the campaign itself (cells, methods, seeds)");
    }
    command_line_overrides.push_back(assignment);
  }

  if (!campaign.contains("cells") || !campaign["cells"].is_array() || campaign["cells"].empty()) {
    Fail(path, "cells", campaign.value("cells", json()), "must be a non-empty array of cells");
  }
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  for (size_t c = 0; c < campaign["cells"].size(); ++c) {
    const json& entry = campaign["cells"][c];
    const std::string prefix = "cells[" + std::to_string(c) + "].";
    if (!entry.is_object()) Fail(path, "cells[" + std::to_string(c) + "]", entry, "must be an object");
    RejectUnknownKeys(entry, {"environment", "config", "robots", "set", "paper"}, path, prefix);
    for (const char* key : {"environment", "config"}) {
      if (!entry.contains(key) || !entry[key].is_string() || entry[key].get<std::string>().empty()) {
        Fail(path, prefix + key, entry.value(key, json()), "must be a non-empty string");
      }
    }
    CampaignCell cell;
    cell.environment = entry["environment"].get<std::string>();
    // It names the runs' files: no directories, nothing invisible.
    const bool bad_character = std::any_of(cell.environment.begin(), cell.environment.end(), [](char c) {
      return c == '/' || c == '\\' || std::iscntrl(static_cast<unsigned char>(c));
    });
    if (bad_character || cell.environment == "." || cell.environment == "..") {
      Fail(path, prefix + "environment", entry["environment"],
           "must not contain '/', '\\' or control characters, nor be '.' or '..' (it names the runs' files)");
    }
    cell.robots = ReadInt(entry, "robots", 2, 64, path, prefix);
    cell.paper = entry.value("paper", json());
    if (!cell.paper.is_null() && !cell.paper.is_object()) Fail(path, prefix + "paper", cell.paper, "must be an object");
    const std::string config_path = (directory / entry["config"].get<std::string>()).lexically_normal().string();
    if (!std::filesystem::is_regular_file(config_path)) {
      Fail(path, prefix + "config", entry["config"], "names no config file (looked for " + config_path + ")");
    }
    // The campaign's keys, then the cell's, then the command line's.
    std::vector<std::string> cell_overrides = common_overrides;
    if (entry.contains("set")) read_set(entry["set"], prefix + "set", cell.robots, &cell_overrides);
    cell_overrides.insert(cell_overrides.end(), command_line_overrides.begin(), command_line_overrides.end());
    plan.cells.push_back(cell);
    for (int s = 0; s < seed_count; ++s) {
      const std::uint64_t seed = static_cast<std::uint64_t>(first_seed) + s;
      for (const std::string& method : plan.methods) {
        std::vector<std::string> overrides = cell_overrides;
        overrides.push_back("robots=" + std::to_string(cell.robots));
        overrides.push_back("method=\"" + method + "\"");
        overrides.push_back("seed=" + std::to_string(seed));
        CampaignRun run;
        char id[160];
        std::snprintf(id, sizeof id, "%s-m%d-%s-s%03llu", LowerCase(cell.environment).c_str(), cell.robots,
                      method.c_str(), static_cast<unsigned long long>(seed));
        run.id = id;
        run.cell = static_cast<int>(c);
        run.method = method;
        run.seed = seed;
        run.config = LoadRunConfig(config_path, overrides);
        plan.runs.push_back(std::move(run));
      }
    }
  }
  for (size_t i = 0; i < plan.runs.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if (plan.runs[i].id == plan.runs[j].id) {
        Fail(path, "cells", campaign["cells"], "repeats the cell '" + plan.runs[i].id + "' (environment and robots)");
      }
    }
  }
  return plan;
}

std::vector<const CampaignRun*> ShardRuns(const CampaignPlan& plan, const std::string& shard) {
  int index = 1, count = 1;
  char rest = 0;
  if (!shard.empty() && (std::sscanf(shard.c_str(), "%d/%d%c", &index, &count, &rest) != 2 || count < 1 ||
                         index < 1 || index > count)) {
    throw InputError("--shard: value '" + shard + "' must be i/n with 1 <= i <= n, e.g. 2/4");
  }
  std::vector<const CampaignRun*> runs;
  for (size_t i = index - 1; i < plan.runs.size(); i += count) runs.push_back(&plan.runs[i]);
  return runs;
}

std::optional<RunRecord> RecordFromResult(const CampaignRun& run, const json& result, const std::string& source) {
  if (!result.is_object() || !result.contains("config")) throw InputError(source + ": not a result.json");
  if (result["config"] != ToJson(run.config)) return std::nullopt;
  RunRecord record;
  record.cell = run.cell;
  record.method = run.method;
  record.seed = run.seed;
  record.time_limit_s = run.config.time_limit_s;
  try {
    record.rendezvous = result.at("rendezvous").get<bool>();
    record.end_reason = result.at("end_reason").get<std::string>();
    if (!result.at("time_s").is_null()) record.time_s = result["time_s"].get<double>();
    for (const json& time : result.at("cluster_times_s")) {
      record.cluster_times_s.push_back(time.is_null() ? std::nullopt : std::optional<double>(time.get<double>()));
    }
    record.area_m2 = result.at("area_m2").get<double>();
    if (!result.at("oracle_time_s").is_null()) record.oracle_time_s = result["oracle_time_s"].get<double>();
    record.sim_time_s = result.at("sim_time_s").get<double>();
    record.wall_time_s = result.at("wall_time_s").get<double>();
    for (const json& robot : result.value("robot_results", json::array())) {
      record.navigation_failure |= robot.value("stopped_stuck", false);
    }
  } catch (const json::exception& error) {
    throw InputError(source + ": malformed result (" + error.what() + ")");
  }
  if (record.rendezvous != record.time_s.has_value()) {
    throw InputError(source + ": key 'time_s' disagrees with 'rendezvous'");
  }
  return record;
}

std::vector<CellSummary> SummarizeCampaign(const CampaignPlan& plan, const std::vector<RunRecord>& records) {
  std::vector<CellSummary> cells;
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    CellSummary summary;
    summary.cell = &plan.cells[c];
    // times[m][seed]: the paired design, one slot per seed.
    std::map<std::uint64_t, int> seed_slot;
    for (const RunRecord& record : records) {
      if (record.cell == static_cast<int>(c)) seed_slot.emplace(record.seed, 0);
    }
    int slot = 0;
    for (auto& [seed, index] : seed_slot) index = slot++;
    std::vector<std::vector<std::optional<double>>> times(2, std::vector<std::optional<double>>(slot));
    std::vector<std::vector<std::optional<double>>> censored = times, areas = times;
    for (size_t m = 0; m < plan.methods.size(); ++m) {
      MethodSummary method;
      std::vector<double> met, met_paper_rule, all, over_oracle, area;
      std::vector<std::vector<double>> cluster(plan.cells[c].robots);
      for (const RunRecord& record : records) {
        if (record.cell != static_cast<int>(c) || record.method != plan.methods[m]) continue;
        ++method.runs;
        method.navigation_failures += record.navigation_failure;
        const int index = seed_slot[record.seed];
        if (record.time_s) {
          ++method.rendezvous;
          met.push_back(*record.time_s);
          if (!record.navigation_failure) met_paper_rule.push_back(*record.time_s);
          times[m][index] = record.time_s;
          if (record.oracle_time_s && *record.oracle_time_s > 0) over_oracle.push_back(*record.time_s / *record.oracle_time_s);
        }
        const double counted = record.time_s ? *record.time_s : record.time_limit_s;
        all.push_back(counted);
        censored[m][index] = counted;
        area.push_back(record.area_m2);
        areas[m][index] = record.area_m2;
        for (size_t i = 0; i < record.cluster_times_s.size() && i < cluster.size(); ++i) {
          if (record.cluster_times_s[i]) cluster[i].push_back(*record.cluster_times_s[i]);
        }
      }
      if (method.runs > 0) {
        method.success_rate = static_cast<double>(method.rendezvous) / method.runs;
        method.success_rate_ci95 = WilsonInterval95(method.rendezvous, method.runs);
      }
      method.time_s = Summarize(met);
      method.time_censored_s = Summarize(all);
      method.time_paper_rule_s = Summarize(met_paper_rule);
      if (method.runs > method.navigation_failures) {
        method.success_rate_paper_rule =
            static_cast<double>(met_paper_rule.size()) / (method.runs - method.navigation_failures);
      }
      method.time_over_oracle = Summarize(over_oracle);
      method.area_m2 = Summarize(area);
      for (const std::vector<double>& samples : cluster) method.cluster_times_s.push_back(Summarize(samples));
      summary.methods.push_back(method);
    }
    const std::vector<int> all_seeds = AllIndices(slot);
    const auto delta = [&](const std::vector<std::vector<std::optional<double>>>& series) {
      return [&series](const std::vector<int>& indices) { return DeltaOfMeans(series[0], series[1], indices); };
    };
    summary.delta_t = DeltaOfMeans(times[0], times[1], all_seeds);
    summary.delta_t_ci95 = BootstrapInterval95(slot, delta(times));
    summary.delta_t_censored = DeltaOfMeans(censored[0], censored[1], all_seeds);
    summary.delta_t_censored_ci95 = BootstrapInterval95(slot, delta(censored));
    std::vector<double> area_differences;
    for (int i = 0; i < slot; ++i) {
      if (areas[0][i] && areas[1][i] && *areas[1][i] > 0) {
        area_differences.push_back(100.0 * (*areas[0][i] - *areas[1][i]) / *areas[1][i]);
      }
    }
    summary.area_difference_percent = Summarize(area_differences);
    cells.push_back(summary);
  }
  return cells;
}

std::string CampaignMarkdown(const CampaignPlan& plan, const std::vector<CellSummary>& cells) {
  const std::string a = plan.methods[0], b = plan.methods[1];
  const std::string A = UpperCase(a), B = UpperCase(b);
  std::ostringstream out;
  out << "# Campaign `" << plan.name << "`\n\n";
  if (!plan.description.empty()) out << plan.description << "\n\n";
  out << "t: mean time to rendezvous over the runs that met (s); sigma_t: its sample standard deviation; "
         "R: fraction of runs that met. Delta_t = (t_" << B << " - t_" << A << ") / t_" << A
      << ": positive means " << A << " is faster (the convention of the paper's numbers; its text writes the "
         "inverse). Rows \"paper\" are the paper's Table I.\n\n";
  out << "| Environment | m | source | " << A << " t (s) | sigma_t | R | " << B << " t (s) | sigma_t | R | Delta_t |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CellSummary& cell : cells) {
    const MethodSummary& first = cell.methods[0];
    const MethodSummary& second = cell.methods[1];
    out << "| " << cell.cell->environment << " | " << cell.cell->robots << " | ours (" << first.runs << "+"
        << second.runs << " runs) | " << Number(first.time_s.mean) << " | " << Number(first.time_s.stddev) << " | "
        << Format("%.2f", first.success_rate) << " | " << Number(second.time_s.mean) << " | "
        << Number(second.time_s.stddev) << " | " << Format("%.2f", second.success_rate) << " | "
        << Number(cell.delta_t, "%.2f") << " |\n";
    const json& paper = cell.cell->paper;
    if (paper.is_object()) {
      const auto value = [&paper](const char* method, const char* key) -> std::string {
        if (!paper.contains(method) || !paper[method].contains(key) || !paper[method][key].is_number()) return "-";
        return Format("%.2f", paper[method][key].get<double>());
      };
      out << "| | | paper | " << value(a.c_str(), "t") << " | " << value(a.c_str(), "sigma") << " | "
          << value(a.c_str(), "R") << " | " << value(b.c_str(), "t") << " | " << value(b.c_str(), "sigma") << " | "
          << value(b.c_str(), "R") << " | "
          << (paper.contains("delta_t") && paper["delta_t"].is_number() ? Format("%.2f", paper["delta_t"].get<double>())
                                                                        : "-")
          << " |\n";
    }
  }
  out << "\n## Intervals and secondary figures (ours)\n\n"
         "95% intervals: t by Student t over runs that met; R by Wilson; Delta_t by a paired bootstrap over "
         "seeds (2000 resamples). \"censored\" counts a run that never met at the time limit. Area difference: "
         "paired per seed, (A_" << A << " - A_" << B << ") / A_" << B << ", in percent.\n\n";
  out << "| Environment | m | " << A << " t 95% CI | " << A << " R 95% CI | " << B << " t 95% CI | " << B
      << " R 95% CI | Delta_t 95% CI | " << A << " t censored | " << B << " t censored | Delta_t censored [95% CI] | "
      << "area diff % [95% CI] | " << A << " t/t_oracle | " << B << " t/t_oracle |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CellSummary& cell : cells) {
    const MethodSummary& first = cell.methods[0];
    const MethodSummary& second = cell.methods[1];
    const auto rate = [](const MethodSummary& method) {
      return method.runs ? IntervalText(method.success_rate_ci95, "%.2f") : std::string("-");
    };
    out << "| " << cell.cell->environment << " | " << cell.cell->robots << " | " << IntervalText(first.time_s.mean_ci95)
        << " | " << rate(first) << " | " << IntervalText(second.time_s.mean_ci95) << " | " << rate(second) << " | "
        << IntervalText(cell.delta_t_ci95, "%.2f") << " | " << Number(first.time_censored_s.mean, "%.0f") << " | "
        << Number(second.time_censored_s.mean, "%.0f") << " | " << Number(cell.delta_t_censored, "%.2f") << " "
        << IntervalText(cell.delta_t_censored_ci95, "%.2f") << " | " << Number(cell.area_difference_percent.mean)
        << " " << IntervalText(cell.area_difference_percent.mean_ci95, "%.1f") << " | "
        << Number(first.time_over_oracle.mean, "%.1f") << " | " << Number(second.time_over_oracle.mean, "%.1f")
        << " |\n";
  }
  out << "\n## Which runs each averaging rule keeps\n\n"
         "t (the table above) averages the runs that met; censored t counts every run, one that never met at "
         "the time limit; the paper's rule leaves out runs with a permanent navigation failure (a robot stopped "
         "for good, stuck: goal handling \"authors\" only) and averages the others that met.\n\n";
  out << "| Environment | m | " << A << " not met | " << A << " nav. failures | " << A << " t, paper's rule | " << A
      << " R, paper's rule | " << B << " not met | " << B << " nav. failures | " << B << " t, paper's rule | " << B
      << " R, paper's rule |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CellSummary& cell : cells) {
    out << "| " << cell.cell->environment << " | " << cell.cell->robots;
    for (const MethodSummary& method : cell.methods) {
      out << " | " << method.runs - method.rendezvous << " | " << method.navigation_failures << " | "
          << Number(method.time_paper_rule_s.mean) << " | " << Format("%.2f", method.success_rate_paper_rule);
    }
    out << " |\n";
  }
  return out.str();
}

std::string CampaignCsv(const CampaignPlan& plan, const std::vector<CellSummary>& cells) {
  std::ostringstream out;
  out << "environment,robots,method,runs,rendezvous,R,R_ci95_low,R_ci95_high,t_mean_s,t_stddev_s,t_ci95_low_s,"
         "t_ci95_high_s,t_censored_mean_s,t_over_oracle_mean,area_mean_m2,delta_t,delta_t_ci95_low,"
         "delta_t_ci95_high,delta_t_censored,area_difference_percent,navigation_failures,t_paper_rule_mean_s,"
         "R_paper_rule\n";
  const auto cell_text = [](const std::optional<double>& value) { return value ? Format("%.6g", *value) : ""; };
  for (const CellSummary& cell : cells) {
    for (size_t m = 0; m < cell.methods.size(); ++m) {
      const MethodSummary& method = cell.methods[m];
      out << CsvField(cell.cell->environment) << "," << cell.cell->robots << "," << CsvField(plan.methods[m]) << "," << method.runs << ","
          << method.rendezvous << "," << Format("%.6g", method.success_rate) << ","
          << Format("%.6g", method.success_rate_ci95.low) << "," << Format("%.6g", method.success_rate_ci95.high)
          << "," << cell_text(method.time_s.mean) << "," << cell_text(method.time_s.stddev) << ","
          << cell_text(method.time_s.mean_ci95 ? std::optional<double>(method.time_s.mean_ci95->low) : std::nullopt)
          << ","
          << cell_text(method.time_s.mean_ci95 ? std::optional<double>(method.time_s.mean_ci95->high) : std::nullopt)
          << "," << cell_text(method.time_censored_s.mean) << "," << cell_text(method.time_over_oracle.mean) << ","
          << cell_text(method.area_m2.mean) << "," << cell_text(cell.delta_t) << ","
          << cell_text(cell.delta_t_ci95 ? std::optional<double>(cell.delta_t_ci95->low) : std::nullopt) << ","
          << cell_text(cell.delta_t_ci95 ? std::optional<double>(cell.delta_t_ci95->high) : std::nullopt) << ","
          << cell_text(cell.delta_t_censored) << "," << cell_text(cell.area_difference_percent.mean) << ","
          << method.navigation_failures << "," << cell_text(method.time_paper_rule_s.mean) << ","
          << Format("%.6g", method.success_rate_paper_rule) << "\n";
    }
  }
  return out.str();
}

json CampaignJson(const CampaignPlan& plan, const std::vector<CellSummary>& cells) {
  json rows = json::array();
  for (const CellSummary& cell : cells) {
    json methods = json::object();
    for (size_t m = 0; m < cell.methods.size(); ++m) {
      const MethodSummary& method = cell.methods[m];
      json cluster = json::array();
      for (size_t i = 0; i < method.cluster_times_s.size(); ++i) {
        json point = SummaryJson(method.cluster_times_s[i]);
        point["cluster_size"] = i + 1;
        cluster.push_back(point);
      }
      methods[plan.methods[m]] = {{"runs", method.runs},
                                  {"rendezvous", method.rendezvous},
                                  {"R", method.success_rate},
                                  {"R_ci95", {method.success_rate_ci95.low, method.success_rate_ci95.high}},
                                  {"t_s", SummaryJson(method.time_s)},
                                  {"t_censored_s", SummaryJson(method.time_censored_s)},
                                  {"navigation_failures", method.navigation_failures},
                                  {"t_paper_rule_s", SummaryJson(method.time_paper_rule_s)},
                                  {"R_paper_rule", method.success_rate_paper_rule},
                                  {"t_over_oracle", SummaryJson(method.time_over_oracle)},
                                  {"area_m2", SummaryJson(method.area_m2)},
                                  {"cluster_times_s", cluster}};
    }
    rows.push_back({{"environment", cell.cell->environment},
                    {"robots", cell.cell->robots},
                    {"methods", methods},
                    {"delta_t", OptionalJson(cell.delta_t)},
                    {"delta_t_ci95", IntervalJson(cell.delta_t_ci95)},
                    {"delta_t_censored", OptionalJson(cell.delta_t_censored)},
                    {"delta_t_censored_ci95", IntervalJson(cell.delta_t_censored_ci95)},
                    {"area_difference_percent", SummaryJson(cell.area_difference_percent)},
                    {"paper", cell.cell->paper}});
  }
  return {{"campaign", plan.name},
          {"source", plan.source},
          {"description", plan.description},
          {"methods", plan.methods},
          {"delta_t_convention", "(t_" + plan.methods[1] + " - t_" + plan.methods[0] + ") / t_" + plan.methods[0] +
                                     ", positive = " + plan.methods[0] + " faster"},
          {"cells", rows}};
}

std::string RunsCsv(const CampaignPlan& plan, const std::vector<RunRecord>& records) {
  std::ostringstream out;
  out << "environment,robots,method,seed,rendezvous,end_reason,navigation_failure,time_s,oracle_time_s,area_m2,"
         "sim_time_s,wall_time_s";
  int most_robots = 0;
  for (const CampaignCell& cell : plan.cells) most_robots = std::max(most_robots, cell.robots);
  for (int i = 1; i <= most_robots; ++i) out << ",t_" << i << "_s";
  out << "\n";
  for (const RunRecord& record : records) {
    const CampaignCell& cell = plan.cells[record.cell];
    out << CsvField(cell.environment) << "," << cell.robots << "," << CsvField(record.method) << "," << record.seed << ","
        << (record.rendezvous ? "true" : "false") << "," << record.end_reason << ","
        << (record.navigation_failure ? "true" : "false") << ","
        << (record.time_s ? Format("%.6g", *record.time_s) : "") << ","
        << (record.oracle_time_s ? Format("%.6g", *record.oracle_time_s) : "") << ","
        << Format("%.6g", record.area_m2) << "," << Format("%.6g", record.sim_time_s) << ","
        << Format("%.6g", record.wall_time_s);
    for (int i = 0; i < most_robots; ++i) {
      const bool known = i < static_cast<int>(record.cluster_times_s.size()) && record.cluster_times_s[i];
      out << "," << (known ? Format("%.6g", *record.cluster_times_s[i]) : "");
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace rendezvous
