// The `rendezvous` subcommands. Each returns the process exit code and throws
// InputError for bad input (the caller prints it and exits with 2).
#pragma once

#include <string>
#include <vector>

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
  std::vector<std::string> merge_directories;  // Shard outputs to merge instead of running.
  std::string render_backend = "auto";  // For the plots and reports: auto, osmesa or egl.
  bool quiet = false;
};
int CampaignCommand(const CampaignOptions& options);

}  // namespace rendezvous
