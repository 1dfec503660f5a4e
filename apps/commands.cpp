#include "apps/commands.h"

#include <sys/prctl.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/text.h"
#include "simulator/batch_run.h"
#include "simulator/building_generator.h"
#include "simulator/floor_plan_tracer.h"
#include "simulator/map_description.h"
#include "simulator/map_io.h"
#include "simulator/run_config.h"
#include "visualizer/canvas.h"
#include "visualizer/trajectory_report.h"

#include <opencv2/imgcodecs.hpp>

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

std::string MapPathFor(const std::string& map) {
  RunConfig config;
  config.map = map;
  config.source = "map describe";
  return ResolveMapPath(config);
}


}  // namespace

bool PrepareOutputDirectory(const std::string& directory) {
  std::error_code error;
  if (fs::is_directory(directory, error)) return false;
  if (fs::exists(directory, error)) throw InputError(directory + ": --out exists and is not a directory");
  if (!fs::create_directories(directory, error) || error) {
    throw InputError(directory + ": --out cannot be created (" + error.message() + ")");
  }
  return true;
}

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
    throw InputError("--frames-every: value " + std::to_string(options.frames_every_s) +
                     " must be > 0 and give at most 10000 frames over time_limit_s");
  }
  if (options.layers_at_s != -1.0 && !(options.layers_at_s >= 0.0 && options.layers_at_s <= config.time_limit_s)) {
    throw InputError("--layers-at: value " + std::to_string(options.layers_at_s) + " must be in [0, time_limit_s = " +
                     std::to_string(config.time_limit_s) + "]");
  }
  const std::optional<double> layers_at =
      options.layers_at_s >= 0.0 ? std::optional<double>(options.layers_at_s) : std::nullopt;
  const std::string map_path = ResolveMapPath(config);
  const GroundTruthMap map = LoadRosMap(map_path);
  const bool created = PrepareOutputDirectory(options.output_directory);
  const bool interactive = !options.quiet && ::isatty(STDERR_FILENO);
  const ProgressCallback progress = [&](double time_s, double coverage) {
    if (options.quiet) return;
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
    outcome = RunBatch(config, map, nullptr, progress, 10.0, layers_at);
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
  std::printf("%s on %s, %d robot(s), seed %llu: %s at %.0f s simulated, coverage %.1f%% "
              "(%.1f%% of explorable), %.2f s wall (%.0fx real time) -> %s%s\n",
              config.method.c_str(), config.map.c_str(), config.robots,
              static_cast<unsigned long long>(config.seed), ToString(outcome.end_reason), outcome.sim_time_s,
              100.0 * outcome.coverage, 100.0 * outcome.explorable_coverage, outcome.wall_time_s, outcome.sim_time_s / outcome.wall_time_s,
              result_path.c_str(), png_note.c_str());
  return 0;
}

int GenerateMapCommand(const GenerateMapOptions& options) {
  const std::optional<BuildingKind> kind = BuildingKindFromName(options.kind);
  if (!kind) {
    throw InputError("--kind: value '" + options.kind + "' must be one of: ring, office, campus-1, campus-2");
  }
  BuildingOptions building_options;
  building_options.seed = options.seed;
  building_options.resolution_m = options.resolution_m;
  GeneratedBuilding building;
  try {
    building = GenerateBuilding(*kind, building_options);
  } catch (const InputError& error) {
    throw InputError(std::string("--resolution: ") + error.what());
  }
  SaveRosMap(building.map, options.output_yaml);
  const MapDescription description = DescribeMap(building.map);
  std::printf("%s (seed %llu): %.1f x %.1f m, free %.0f m^2, %d rooms -> %s\n", options.kind.c_str(),
              options.seed, description.width_m, description.height_m, description.free_area_m2,
              building.room_count, options.output_yaml.c_str());
  return 0;
}

namespace {

// "X,Y" in metres; throws InputError naming `option` and the value.
Point2 ParsePoint(const std::string& option, const std::string& text) {
  const size_t comma = text.find(',');
  try {
    size_t used_x = 0, used_y = 0;
    if (comma != std::string::npos) {
      const double x = std::stod(text.substr(0, comma), &used_x);
      const double y = std::stod(text.substr(comma + 1), &used_y);
      if (used_x == comma && used_y == text.size() - comma - 1 && std::isfinite(x) && std::isfinite(y)) return {x, y};
    }
  } catch (const std::exception&) {
  }
  throw InputError(option + ": value '" + text + "' must be X,Y in metres");
}

// "RRGGBB" or "RRGGBB=X,Y".
FloorPlanMarker ParseMarker(const std::string& text) {
  const size_t equals = text.find('=');
  const std::string hex = text.substr(0, equals);
  FloorPlanMarker marker;
  if (hex.size() != 6 || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos) {
    throw InputError("--marker: value '" + text + "' must be RRGGBB or RRGGBB=X,Y");
  }
  for (int i = 0; i < 3; ++i) marker.colour[i] = std::stoi(hex.substr(2 * i, 2), nullptr, 16);
  if (equals != std::string::npos) marker.world = ParsePoint("--marker", text.substr(equals + 1));
  return marker;
}

}  // namespace

int TraceMapCommand(const TraceMapOptions& options) {
  FloorPlanTraceOptions trace_options;
  trace_options.resolution_m = options.resolution_m;
  trace_options.pixels_per_metre = options.pixels_per_metre;
  for (const std::string& text : options.markers) trace_options.markers.push_back(ParseMarker(text));
  std::vector<Point2> checks;
  for (const std::string& text : options.check_points) checks.push_back(ParsePoint("--check", text));
  std::error_code error;
  if (!fs::is_regular_file(options.image_path, error)) throw InputError(options.image_path + ": not a readable file");
  // Every output's directory must exist before anything is traced or written.
  for (const auto& [option, path] : {std::pair<const char*, const std::string&>{"--out", options.output_yaml},
                                     {"--overlay", options.overlay_png},
                                     {"--report", options.report_json}}) {
    const fs::path directory = fs::path(path).parent_path();
    if (!path.empty() && !directory.empty() && !fs::is_directory(directory, error)) {
      throw InputError(std::string(option) + ": directory '" + directory.string() + "' of '" + path + "' does not exist");
    }
  }
  const cv::Mat image = cv::imread(options.image_path, cv::IMREAD_COLOR);
  if (image.empty()) throw InputError(options.image_path + ": not a picture OpenCV can decode");
  FloorPlanTrace trace;
  try {
    trace = TraceFloorPlan(image, trace_options);
  } catch (const InputError& failure) {
    throw InputError(options.image_path + ": " + failure.what());
  }
  trace.map.name = fs::path(options.output_yaml).stem().string();

  nlohmann::json report;
  report["image"] = options.image_path;
  report["metres_per_pixel"] = trace.metres_per_pixel;
  report["pixels_per_metre"] = 1.0 / trace.metres_per_pixel;
  report["offset_m"] = {trace.offset.x(), trace.offset.y()};
  report["rms_residual_m"] = trace.rms_residual_m ? nlohmann::json(*trace.rms_residual_m) : nlohmann::json();
  report["max_residual_m"] = trace.max_residual_m ? nlohmann::json(*trace.max_residual_m) : nlohmann::json();
  report["free_components_before_thickening"] = trace.free_components_before;
  report["free_components_after_thickening"] = trace.free_components_after;
  report["markers"] = nlohmann::json::array();
  std::printf("%s: %.3f px/m (%.4f m/px), offset (%.2f, %.2f) m\n", options.image_path.c_str(),
              1.0 / trace.metres_per_pixel, trace.metres_per_pixel, trace.offset.x(), trace.offset.y());
  for (size_t i = 0; i < trace.markers.size(); ++i) {
    const TracedMarker& marker = trace.markers[i];
    const std::string hex = HexOf(marker.colour);
    std::printf("  marker %s at pixel (%.1f, %.1f): world (%.2f, %.2f)", hex.c_str(), marker.pixel.x(), marker.pixel.y(),
                marker.world.x(), marker.world.y());
    if (marker.residual_m) std::printf(", residual %.2f m", *marker.residual_m);
    if (marker.rim_pixels_not_free > 0) {
      std::printf(", %d of %d pixels around it not free (it may hide a wall)", marker.rim_pixels_not_free,
                  marker.rim_pixels);
    }
    std::printf("%s\n", trace.map.IsFree(marker.world) ? "" : " (NOT on a free cell)");
    report["markers"].push_back({{"colour", hex},
                                 {"pixel", {marker.pixel.x(), marker.pixel.y()}},
                                 {"world_m", {marker.world.x(), marker.world.y()}},
                                 {"residual_m", marker.residual_m ? nlohmann::json(*marker.residual_m) : nlohmann::json()},
                                 {"on_free_cell", trace.map.IsFree(marker.world)},
                                 {"radius_px", marker.radius_px},
                                 {"rim_pixels_not_free", marker.rim_pixels_not_free}});
  }
  if (trace.rms_residual_m) {
    std::printf("  fit residual: rms %.3f m, max %.3f m\n", *trace.rms_residual_m, *trace.max_residual_m);
  }
  report["checks"] = nlohmann::json::array();
  for (const Point2& point : checks) {
    const bool free = trace.map.IsFree(point);
    std::printf("  check (%.2f, %.2f): %s\n", point.x(), point.y(), free ? "free" : "NOT free");
    report["checks"].push_back({{"world_m", {point.x(), point.y()}}, {"on_free_cell", free}});
  }
  if (trace.free_components_after > trace.free_components_before) {
    std::printf("  warning: thickening the walls split the free space (%d -> %d components): a doorway closed\n",
                trace.free_components_before, trace.free_components_after);
  }
  SaveRosMap(trace.map, options.output_yaml);
  const MapDescription description = DescribeMap(trace.map);
  report["map"] = ToJson(description);
  std::printf("  map %.1f x %.1f m at %.3f m, free %.0f m^2 in %d components (largest %.0f m^2) -> %s\n",
              description.width_m, description.height_m, description.resolution_m, description.free_area_m2,
              description.free_components, description.largest_component_area_m2, options.output_yaml.c_str());
  if (!options.overlay_png.empty()) WritePngAtomically(DrawTraceOverlay(image, trace, checks), options.overlay_png);
  if (!options.report_json.empty()) WriteTextAtomically(options.report_json, report.dump(1) + "\n");
  return 0;
}

int DescribeMapCommand(const std::string& map, bool as_json) {
  const std::string path = MapPathFor(map);
  const MapDescription description = DescribeMap(LoadRosMap(path));
  if (as_json) {
    nlohmann::json json = ToJson(description);
    json["map_path"] = path;
    std::cout << json.dump(1) << "\n";
    return 0;
  }
  std::printf("%s\n  size        %d x %d cells at %.3f m = %.1f x %.1f m\n"
              "  free        %.1f m^2\n  occupied    %.1f m^2\n  unknown     %.1f m^2\n"
              "  free components %d (largest %.1f m^2)\n  regions (rooms and corridor pieces) %d\n",
              path.c_str(), description.width_cells, description.height_cells, description.resolution_m,
              description.width_m, description.height_m, description.free_area_m2, description.occupied_area_m2,
              description.unknown_area_m2, description.free_components, description.largest_component_area_m2,
              description.regions);
  return 0;
}

int BenchCommand(const BenchOptions& options) {
  std::vector<std::string> overrides = options.overrides;
  const RunConfig config = options.config_path.empty()
                               ? ParseRunConfig({{"map", "ring"}, {"robots", 1}}, "built-in bench", overrides)
                               : LoadRunConfig(options.config_path, overrides);
  if (options.repeats < 1) throw InputError("--repeats: value " + std::to_string(options.repeats) + " must be >= 1");
  const GroundTruthMap map = LoadRosMap(ResolveMapPath(config));
  TimingStats timing;
  std::vector<double> factors;
  RunOutcome outcome;
  for (int repeat = 0; repeat < options.repeats; ++repeat) {
    outcome = RunBatch(config, map, &timing);
    factors.push_back(outcome.sim_time_s / outcome.wall_time_s);
    std::fprintf(stderr, "  run %d/%d: %.0f s simulated in %.2f s wall, coverage %.1f%%\n", repeat + 1,
                 options.repeats, outcome.sim_time_s, outcome.wall_time_s, 100.0 * outcome.coverage);
  }
  nlohmann::json figures = {{"map", config.map},
                            {"robots", config.robots},
                            {"seed", config.seed},
                            {"repeats", options.repeats},
                            {"sim_time_s", outcome.sim_time_s},
                            {"coverage", outcome.coverage},
                            {"median_sim_seconds_per_wall_second", TimingStats::Median(factors)}};
  std::printf("%s, %d robot(s), seed %llu, %d repeat(s): median %.0f sim-seconds per wall-second\n",
              config.map.c_str(), config.robots, static_cast<unsigned long long>(config.seed), options.repeats,
              TimingStats::Median(factors));
  std::printf("  %-20s %10s %12s %12s\n", "component", "calls", "median_us", "total_s/run");
  for (const auto& [component, samples] : timing.samples()) {
    double total = 0.0;
    for (const double sample : samples) total += sample;
    const double median_us = 1e6 * TimingStats::Median(samples);
    std::printf("  %-20s %10zu %12.1f %12.3f\n", component.c_str(), samples.size() / options.repeats, median_us,
                total / options.repeats);
    figures["components"][component] = {{"calls_per_run", samples.size() / options.repeats},
                                        {"median_us", median_us},
                                        {"total_s_per_run", total / options.repeats}};
  }
  if (!options.json_path.empty()) WriteTextAtomically(options.json_path, figures.dump(1) + "\n");
  return 0;
}

void EndWithParent() {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  const char* launcher = std::getenv(kLauncherPidVariable);
  if (launcher && std::to_string(getppid()) != launcher) std::_Exit(1);
}

}  // namespace rendezvous
