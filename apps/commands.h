// The `rendezvous` subcommands. Each returns the process exit code and throws
// InputError for bad input (the caller prints it and exits with 2).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace rendezvous {

enum class RenderBackend;
// Parses --render-backend; throws InputError naming the option.
RenderBackend BackendOption(const std::string& name);


struct RunCommandOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string output_directory;
  std::string render_backend = "auto";  // For trajectories.png: auto, osmesa or egl.
  double frames_every_s = 0.0;  // > 0: also an animation, frames/frame_NNNN.png this often.
  // >= 0: also layers.png, what the exploring robots knew at this simulated
  // time (cluster maps, traces, real and virtual frontiers).
  double layers_at_s = -1.0;
  int threads = 0;  // 0: the machine's cores.
  bool quiet = false;
  std::string record_path;           // Non-empty: an MCAP recording of the run (ROS 2 messages).
  double record_map_period_s = 5.0;  // Each robot's map in it at most this often.
};
int RunCommand(const RunCommandOptions& options);

struct GenerateMapOptions {
  std::string kind;
  unsigned long long seed = 1;
  double resolution_m = 0.05;
  std::string output_yaml;
};
int GenerateMapCommand(const GenerateMapOptions& options);

struct TraceMapOptions {
  std::string image_path;
  // "RRGGBB=X,Y" (a robot drawn in that colour stands at X, Y metres) or
  // "RRGGBB" (located only, e.g. to read start poses off the picture).
  std::vector<std::string> markers;
  double pixels_per_metre = 0.0;
  double resolution_m = 0.05;
  std::vector<std::string> check_points;  // "X,Y": world positions to check and draw.
  std::string output_yaml;
  std::string overlay_png;  // Optional.
  std::string report_json;  // Optional: the fit, markers, areas.
};
// Traces a floor-plan picture into a ROS map (simulator/world/floor_plan_tracer.h)
// and prints the fit and its residual.
int TraceMapCommand(const TraceMapOptions& options);

// `map` is a shipped map name or a YAML path.
int DescribeMapCommand(const std::string& map, bool as_json);

struct BenchOptions {
  std::string config_path;  // Empty: the built-in one-robot Ring run.
  std::vector<std::string> overrides;
  int repeats = 3;
  int threads = 1;
  std::string json_path;  // Optional machine-readable copy of the figures.
};
int BenchCommand(const BenchOptions& options);

struct CampaignOptions {
  std::string config_path;
  std::string output_directory;  // Empty: out/<campaign name>.
  int jobs = 0;                  // 0: one per core.
  int seeds = 0;                 // 0: the campaign file's count.
  std::string shard;             // "i/n", empty: all runs.
  std::vector<std::string> overrides;  // key=value for every run, after the file's "set".
  std::vector<std::string> merge_directories;  // Shard outputs to merge instead of running.
  std::string render_backend = "auto";  // For the plots and reports: auto, osmesa or egl.
  bool quiet = false;
};
int CampaignCommand(const CampaignOptions& options);

// The deployment's subcommands (`launch`, `sim`, `agent`; deployment/),
// added to `app`; RunParsed runs the one parsed, if any.
class DeploymentCommands {
 public:
  std::optional<int> RunParsed() const;

 private:
  friend DeploymentCommands AddDeploymentCommands(CLI::App& app);

// When argv names a subcommand `app` does not have: the error, with the
// closest name ("did you mean"); else "".
std::string SubcommandHint(const CLI::App& app, int argc, char** argv);
  struct Parsed;
  std::shared_ptr<Parsed> parsed_;
};
DeploymentCommands AddDeploymentCommands(CLI::App& app);

// When argv names a subcommand `app` does not have: the error, with the
// closest name ("did you mean"); else "".
std::string SubcommandHint(const CLI::App& app, int argc, char** argv);

}  // namespace rendezvous
