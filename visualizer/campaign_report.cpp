#include "visualizer/campaign_report.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "common/atomic_file.h"
#include "common/json_input.h"
#include "common/text.h"
#include "simulator/experiment/run_result.h"
#include "visualizer/line_plot.h"
#include "visualizer/trajectory_report.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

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

}  // namespace

void WriteCampaignReport(const CampaignPlan& plan, const std::vector<RunRecord>& records, const std::string& directory,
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

}  // namespace rendezvous
