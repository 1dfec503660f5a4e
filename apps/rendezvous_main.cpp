// rendezvous: multi-robot exploration and rendezvous in unknown buildings.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "apps/commands.h"
#include "simulator/experiment/config_reference.h"
#include "common/input_error.h"
#include "transport/dds.h"

int main(int argc, char** argv) {
  using namespace rendezvous;
  CLI::App app{"rendezvous: multi-robot frontier-based exploration and rendezvous (FBE, FBR)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "rendezvous " RENDEZVOUS_VERSION);
  const CLI::Range kCounts(1, 1000000);

  RunCommandOptions run;
  CLI::App* run_command = app.add_subcommand("run", "Run one experiment in simulated time (batch mode)");
  run_command->add_option("--config", run.config_path, "JSON config (see config/); default: the built-in defaults");
  run_command->add_option("--set", run.overrides, "Override a config key: key=value, e.g. lidar.range_m=8");
  run_command->add_option("--out", run.output_directory, "Directory for result.json and trajectories.png")
      ->required();
  run_command->add_option("--render-backend", run.render_backend, "OpenGL backend for the PNG: auto, osmesa or egl");
  run_command->add_option("--frames-every", run.frames_every_s,
                          "Also write an animation: frames/frame_NNNN.png every this many simulated seconds");
  run_command->add_option("--layers-at", run.layers_at_s,
                          "Also write layers.png: cluster maps, traces, real and virtual frontiers at this simulated time");
  run_command->add_option("--threads", run.threads,
                          "Threads a team's robots run on (default: every core); the result is the same for any count")
      ->check(CLI::Range(1, 1024));
  run_command->add_flag("--quiet", run.quiet, "No progress output");
  run_command->add_option("--record", run.record_path,
                          "Also record the run as ROS 2 messages in this MCAP file (Foxglove, rosbag2)");
  run_command->add_option("--record-map-period", run.record_map_period_s,
                          "Record each robot's map and frontiers at most this often, simulated seconds");

  CLI::App* map_command = app.add_subcommand("map", "Generate or describe building maps");
  map_command->require_subcommand(1);
  GenerateMapOptions generate;
  CLI::App* generate_command = map_command->add_subcommand("generate", "Generate a synthetic building");
  generate_command->add_option("--kind", generate.kind, "ring, office, campus-1 or campus-2")->required();
  generate_command->add_option("--seed", generate.seed, "Layout seed");
  generate_command->add_option("--resolution", generate.resolution_m, "Metres per cell");
  generate_command->add_option("--out", generate.output_yaml, "Output ROS map YAML (PGM beside it)")->required();
  TraceMapOptions trace;
  CLI::App* trace_command =
      map_command->add_subcommand("trace", "Trace a floor-plan picture (free/outside/wall colours) into a ROS map");
  trace_command->add_option("image", trace.image_path, "Picture (PNG, ...)")->required();
  trace_command->add_option("--marker", trace.markers,
                            "RRGGBB=X,Y: the robot drawn in this colour stands at X,Y m (fits scale and offset); "
                            "RRGGBB: only locate it");
  trace_command->add_option("--pixels-per-metre", trace.pixels_per_metre,
                            "Scale, when fewer than two markers have a position");
  trace_command->add_option("--resolution", trace.resolution_m, "Metres per cell (default 0.05)");
  trace_command->add_option("--check", trace.check_points, "X,Y: a world position to check for free space and draw");
  trace_command->add_option("--overlay", trace.overlay_png, "Also write the picture with the trace laid over it");
  trace_command->add_option("--report", trace.report_json, "Also write the fit, markers and areas as JSON");
  trace_command->add_option("--out", trace.output_yaml, "Output ROS map YAML (PGM beside it)")->required();
  std::string describe_map;
  bool describe_json = false;
  CLI::App* describe_command = map_command->add_subcommand("describe", "Size, free area, components, rooms");
  describe_command->add_option("map", describe_map, "Shipped map name or ROS map YAML")->required();
  describe_command->add_flag("--json", describe_json, "Print JSON");

  CLI::App* config_command = app.add_subcommand("config", "About run configs");
  config_command->require_subcommand(1);
  CLI::App* reference_command = config_command->add_subcommand(
      "reference", "Print every config key with its default, what it accepts and what it means (Markdown)");

  BenchOptions bench;
  CLI::App* bench_command =
      app.add_subcommand("bench", "Simulation speed and per-component medians (default: one robot on Ring)");
  bench_command->add_option("--config", bench.config_path, "JSON config instead of the built-in run");
  bench_command->add_option("--set", bench.overrides, "Override a config key: key=value");
  bench_command->add_option("--repeats", bench.repeats, "Runs to take medians over")->check(kCounts);
  bench_command->add_option("--threads", bench.threads, "Threads a team's robots run on (default 1)")
      ->check(CLI::Range(1, 1024));
  bench_command->add_option("--json", bench.json_path, "Also write the figures as JSON");

  CampaignOptions campaign;
  CLI::App* campaign_command = app.add_subcommand(
      "campaign", "Run a grid of paired FBR/FBE batch runs (e.g. the paper's Table I) and write the table");
  campaign_command->add_option("--config", campaign.config_path, "Campaign JSON (see config/campaigns/)")
      ->required();
  campaign_command->add_option("--out", campaign.output_directory,
                               "Output directory (default out/<campaign>); holds runs/ and the tables");
  campaign_command->add_option("--jobs", campaign.jobs, "Runs in parallel (default: one per core)")
      ->check(kCounts);
  campaign_command->add_option("--seeds", campaign.seeds, "Seeds per cell instead of the file's count")
      ->check(kCounts);
  campaign_command->add_option("--set", campaign.overrides,
                               "Override a config key in every run (after the file's \"set\"): key=value");
  campaign_command->add_option("--shard", campaign.shard, "Run only shard i of n (i/n, 1-based), e.g. 2/4");
  campaign_command->add_option("--merge", campaign.merge_directories,
                               "Merge finished runs from these shard output directories, then write the table");
  campaign_command->add_option("--render-backend", campaign.render_backend,
                               "OpenGL backend for plots and reports: auto, osmesa or egl");
  campaign_command->add_flag("--quiet", campaign.quiet, "No progress output");

  const DeploymentCommands deployment = AddDeploymentCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help, --version.
    const std::string hint = SubcommandHint(app, argc, argv);
    std::fprintf(stderr, "rendezvous: error: %s\n", hint.empty() ? error.what() : hint.c_str());
    return 2;
  }
  try {
    if (*run_command) return RunCommand(run);
    if (*generate_command) return GenerateMapCommand(generate);
    if (*trace_command) return TraceMapCommand(trace);
    if (*describe_command) return DescribeMapCommand(describe_map, describe_json);
    if (*reference_command) {
      std::fputs(ConfigReferenceMarkdown().c_str(), stdout);
      return 0;
    }
    if (*bench_command) return BenchCommand(bench);
    if (*campaign_command) return CampaignCommand(campaign);
    if (const std::optional<int> code = deployment.RunParsed()) return *code;
  } catch (const InputError& error) {
    std::fprintf(stderr, "rendezvous: error: %s\n", error.what());
    return 2;
  } catch (const dds::DdsError& error) {
    std::fprintf(stderr, "rendezvous: error: %s\n", error.what());
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "rendezvous: internal error: %s\n", error.what());
    return 1;
  }
  return 0;
}
