// The `rendezvous` subcommands. Each returns the process exit code and throws
// InputError for bad input (the caller prints it and exits with 2).
#pragma once

#include <string>
#include <vector>

namespace rendezvous {

enum class RenderBackend;
// Parses --render-backend; throws InputError naming the option.
RenderBackend BackendOption(const std::string& name);

// Creates --out `directory` if needed; returns whether this call created it.
// Throws InputError when it exists as a file or cannot be created.
bool PrepareOutputDirectory(const std::string& directory);

struct RunCommandOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string output_directory;
  std::string render_backend = "auto";  // For trajectories.png: auto, osmesa or egl.
  double frames_every_s = 0.0;  // > 0: also an animation, frames/frame_NNNN.png this often.
  // >= 0: also layers.png, what the exploring robots knew at this simulated
  // time (cluster maps, traces, real and virtual frontiers).
  double layers_at_s = -1.0;
  bool quiet = false;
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
// Traces a floor-plan picture into a ROS map (simulator/floor_plan_tracer.h)
// and prints the fit and its residual.
int TraceMapCommand(const TraceMapOptions& options);

// `map` is a shipped map name or a YAML path.
int DescribeMapCommand(const std::string& map, bool as_json);

struct BenchOptions {
  std::string config_path;  // Empty: the built-in one-robot Ring run.
  std::vector<std::string> overrides;
  int repeats = 3;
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

// Where a deployment's processes meet: the DDS domain and the partition
// prefix that keeps deployments on one domain apart.
struct DeploymentAddress {
  int domain = 0;
  std::string prefix = "rendezvous";
  // The DDS Security credentials directory (transport/dds_security.h) that
  // `launch` makes; empty: plain, unsecured DDS.
  std::string credentials;
};

struct SimOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string output_directory;
  DeploymentAddress address;
  double real_time_factor = 10.0;
  double agent_timeout_s = 3.0;    // Wall seconds without an agent's status: lost.
  double startup_timeout_s = 60.0; // Wall seconds to wait for every agent.
  int ready_fd = -1;  // >= 0: write one byte to this descriptor when the run starts.
  bool quiet = false;
};
// The simulator process: steps the world at the real-time factor, publishes
// sensors and the link state, applies the agents' commands, writes result.json.
int SimCommand(const SimOptions& options);

// A deployment process ends with the process that started it (the
// launcher): SIGKILL arrives when it dies, set first thing, before the
// config, map and world are loaded. The launcher names itself in this
// environment variable; a child whose parent is another process by then
// (the launcher died while it started) exits at once.
inline constexpr const char* kLauncherPidVariable = "RENDEZVOUS_LAUNCHER_PID";
void EndWithParent();

struct AgentOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  int id = 0;
  DeploymentAddress address;
};
// One robot's process: the agent core in its own loop over DDS.
int AgentCommand(const AgentOptions& options);

struct LaunchOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string output_directory;
  double real_time_factor = 10.0;
  int domain = 0;
  std::string prefix;  // Empty: unique per launch.
  // Fault injection: "ID@S" kills agent ID with SIGKILL S wall seconds after
  // the run starts (every agent reported and the simulator's clock runs).
  std::vector<std::string> kills;
  std::string render_backend = "auto";
  bool quiet = false;
  // Plain DDS, for debugging with DDS tools: any program on the host can
  // then read and write the deployment's topics.
  bool insecure = false;
};
// Starts the simulator and one agent per robot, watches them, forwards
// Ctrl-C, renders the trajectory PNG from result.json.
int LaunchCommand(const LaunchOptions& options);

}  // namespace rendezvous
