// The launcher: a whole deployment from one config. It starts the
// simulator and one agent per robot as separate processes
// (deployment/process_group.h), with the loopback Cyclone DDS config in their environment and a
// partition prefix of their own; a team larger than LaunchOptions::start_wave
// starts in waves. It watches them, starts again an agent
// that DDS did not join to the deployment before the run, forwards Ctrl-C, kills
// what is left when the run ends or fails (children also stop by themselves
// when the launcher disappears), adds the processes' fates to result.json
// and renders trajectories.png from it.
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/json_input.h"
#include "common/text.h"
#include "deployment/deployment.h"
#include "deployment/process_group.h"
#include "simulator/experiment/run_result.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/run_config.h"
#include "transport/dds.h"
#include "transport/dds_security.h"
#include "visualizer/trajectory_report.h"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t interrupted = 0;
void OnSignal(int) { interrupted = 1; }

// "ID@S" -> (ID, S).
std::pair<int, double> ParseKill(const std::string& text, int robots) {
  const size_t at = text.find('@');
  try {
    size_t used = 0;
    const int id = std::stoi(text.substr(0, at), &used);
    const double after = std::stod(text.substr(at + 1));
    if (at == std::string::npos || used != at || id < 0 || id >= robots || !(after >= 0.0)) throw std::invalid_argument(text);
    return {id, after};
  } catch (const std::exception&) {
    throw InputError("--kill: value '" + text + "' is not ID@SECONDS with ID a robot (0.." +
                     std::to_string(robots - 1) + ") and SECONDS >= 0");
  }
}

std::string DefaultPrefix() {
  std::random_device device;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "rdv-%d-%08x", static_cast<int>(getpid()), device());
  return buffer;
}

}  // namespace

StartWaves::StartWaves(int robots, int wave, double timeout_s)
    : robots_(robots), wave_(std::max(1, wave)), timeout_s_(timeout_s), joined_(robots, false) {}

StartWaves::Wave StartWaves::Due(double now_s) {
  Wave due{started_, started_};
  if (started_ == robots_) return due;
  due.all_joined = std::all_of(joined_.begin(), joined_.begin() + started_, [](bool joined) { return joined; });
  due.waited_s = now_s - wave_start_s_;
  if (started_ > 0 && !due.all_joined && due.waited_s <= timeout_s_) return due;
  due.end = started_ = std::min(robots_, started_ + wave_);
  wave_start_s_ = now_s;
  return due;
}

void StartWaves::Joined(int id) {
  if (id >= 0 && id < started_) joined_[id] = true;
}

void StartWaves::Restarted(int id) {
  if (id >= 0 && id < robots_) joined_[id] = false;
}

int Launch(const LaunchOptions& options) {
  const RunConfig config = LoadRunConfig(options.config_path, options.overrides);
  const std::string map_path = ResolveMapPath(config);
  const GroundTruthMap map = LoadRosMap(map_path);  // Checked here, before anything starts.
  if (!(options.real_time_factor > 0.0)) {
    throw InputError("--rtf: value " + FormatNumber(options.real_time_factor) + " must be > 0");
  }
  std::map<int, double> kills;
  for (const std::string& kill : options.kills) kills.insert(ParseKill(kill, config.robots));
  const bool view = options.ros2 || !options.record_path.empty();
  // Sets CYCLONEDDS_URI for the children.
  if (dds::IsShippedLoopbackConfig(dds::RequireLoopbackConfig()) &&
      config.robots + 1 + view > dds::kShippedConfigParticipants) {
    throw InputError(config.source + ": key 'robots': value " + std::to_string(config.robots) +
                     " is more agents than a deployment can have on this host: with the simulator" +
                     (view ? " and the view" : "") + " that is " + std::to_string(config.robots + 1 + view) +
                     " DDS participants, and config/cyclonedds-loopback.xml gives a host " +
                     std::to_string(dds::kShippedConfigParticipants) + " (MaxAutoParticipantIndex)");
  }
  const bool created = PrepareOutputDirectory(options.output_directory);
  if (!options.record_path.empty()) {  // The view process writes it (maybe inside --out): checked before anything starts.
    const fs::path directory = fs::path(options.record_path).parent_path();
    const std::string where = directory.empty() ? "." : directory.string();
    std::error_code error;
    if (!fs::is_directory(where, error) || access(where.c_str(), W_OK) != 0) {
      if (created) fs::remove_all(options.output_directory, error);
      throw InputError("--record: " + options.record_path + ": cannot write file (no writable directory)");
    }
  }
  const fs::path result_path = fs::path(options.output_directory) / "result.json";
  std::error_code ignored;
  // A stale result must not pass for this run's, nor be lost if this run
  // writes none: it waits aside until this run's result is there.
  struct EarlierResult {
    fs::path result, aside;
    ~EarlierResult() {
      std::error_code error;
      if (fs::exists(result, error)) {
        fs::remove(aside, error);
      } else if (fs::exists(aside, error)) {
        fs::rename(aside, result, error);
        std::fprintf(stderr, "launch: the earlier %s is kept\n", result.string().c_str());
      }
    }
  } earlier{result_path, fs::path(options.output_directory) / ".result.json.earlier"};
  if (fs::exists(result_path, ignored)) fs::rename(result_path, earlier.aside, ignored);

  // Each child checks that its parent is still this process once it has
  // asked to die with it (EndWithParent).
  setenv(kLauncherPidVariable, std::to_string(getpid()).c_str(), 1);
  const std::string prefix = options.prefix.empty() ? DefaultPrefix() : options.prefix;
  const std::string executable = SelfExecutable();
  std::vector<std::string> common = {"--config", options.config_path, "--domain", std::to_string(options.domain),
                                     "--prefix", prefix};
  // Made before any child starts (and before any DDS call: children are forked); gone with the deployment.
  std::optional<dds::DeploymentCredentials> credentials;
  if (!options.insecure) {
    credentials.emplace(options.domain, prefix, config.robots);
    common.push_back("--credentials");
    common.push_back(credentials->directory());
  }
  for (const std::string& override_text : options.overrides) {
    common.push_back("--set");
    common.push_back(override_text);
  }

  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  ProcessGroup children;

  // The simulator writes a byte here when the run starts; --kill counts from then.
  int ready[2] = {-1, -1};
  if (pipe2(ready, O_CLOEXEC | O_NONBLOCK) != 0) throw InputError(std::string("launch: pipe: ") + std::strerror(errno));
  std::vector<std::string> sim = {executable, "sim", "--out", options.output_directory, "--rtf",
                                  FormatNumber(options.real_time_factor), "--ready-fd", "3"};
  sim.insert(sim.end(), common.begin(), common.end());
  if (options.quiet) sim.push_back("--quiet");
  if (options.lockstep) sim.push_back("--lockstep");
  children.Start("sim", sim, ready[1]);
  close(ready[1]);
  // Each agent writes its id here once DDS has joined it to everyone
  // started before it; kept open for agents started again.
  int joined[2] = {-1, -1};
  if (pipe2(joined, O_CLOEXEC | O_NONBLOCK) != 0) throw InputError(std::string("launch: pipe: ") + std::strerror(errno));
  const Clock::time_point launched = Clock::now();
  const auto seconds_since_launch = [launched] { return std::chrono::duration<double>(Clock::now() - launched).count(); };
  StartWaves waves(config.robots, options.start_wave, JoinTimeout_s(config.robots));
  std::vector<size_t> agent_child(config.robots);  // Each agent's index in children.children().
  std::vector<int> agent_restarts(config.robots, 0);
  const auto start_wave = [&](const StartWaves::Wave& wave) {
    for (int id = wave.first; id < wave.end; ++id) {
      std::vector<std::string> agent = {executable, "agent", "--id", std::to_string(id), "--nice",
                                        std::to_string(kAgentNice), "--joined-fd", "3"};
      agent.insert(agent.end(), common.begin(), common.end());
      if (view) agent.push_back("--views");
      children.Start("agent " + std::to_string(id), agent, joined[1]).kill_after_s =
          kills.count(id) ? std::optional<double>(kills[id]) : std::nullopt;
      agent_child[id] = children.children().size() - 1;
    }
  };
  // The view before the agents: result.json lists the simulator, the view,
  // then the agents by id, however many waves they start in.
  if (view) {
    std::vector<std::string> viewer = {executable, "view"};
    viewer.insert(viewer.end(), common.begin(), common.end());
    if (!options.record_path.empty()) viewer.insert(viewer.end(), {"--record", options.record_path});
    if (options.ros2) viewer.insert(viewer.end(), {"--ros2", "--ros-domain", std::to_string(options.ros_domain)});
    if (options.quiet) viewer.push_back("--quiet");
    children.Start("view", viewer);
  }
  start_wave(waves.Due(seconds_since_launch()));
  const int first_wave = waves.started();
  if (!options.quiet) {
    const std::string later = first_wave == config.robots ? ""
                              : "; the other " + std::to_string(config.robots - first_wave) + " in waves of " +
                                    std::to_string(options.start_wave) + " as DDS joins them";
    std::fprintf(stderr, "launch: simulator and %d agent%s started (domain %d, partitions %s/*, %s)%s%s\n", first_wave,
                 first_wave == 1 ? "" : "s",
                 options.domain, prefix.c_str(), credentials ? "DDS Security" : "plain DDS: --insecure",
                 options.ros2 ? (", ROS 2 view on domain " + std::to_string(options.ros_domain)).c_str() : "",
                 later.c_str());
  }

  std::optional<Clock::time_point> run_start;
  for (;;) {
    children.Reap();
    char byte = 0;
    if (!run_start && read(ready[0], &byte, 1) == 1) run_start = Clock::now();
    for (char id = 0; read(joined[0], &id, 1) == 1;) waves.Joined(id);
    if (const StartWaves::Wave wave = waves.Due(seconds_since_launch()); wave.end > wave.first) {
      start_wave(wave);
      if (!options.quiet) {
        std::fprintf(stderr, "launch: agents %d to %d started (DDS had %s the %d before them in %.0f s)\n",
                     wave.first, wave.end - 1, wave.all_joined ? "joined" : "not yet joined all of", wave.first,
                     wave.waited_s);
      }
    }
    if (interrupted) {
      std::fprintf(stderr, "launch: interrupted; stopping the deployment\n");
      children.ShutDown();
      if (created && !fs::exists(result_path)) fs::remove_all(options.output_directory, ignored);  // Nothing earlier.
      return 130;
    }
    if (run_start) children.InjectKills(std::chrono::duration<double>(Clock::now() - *run_start).count());
    if (!children.children().front().running) break;  // The simulator ended the run (or failed).
    // Before the start, an agent that DDS did not join to the deployment
    // is started again, with a new participant; any other end stops the launch.
    if (!run_start && !children.RestartEndedWith(kExitNotJoined, kJoinRestarts,
                                                          "DDS had not joined it to the deployment")) {
      children.ShutDown();
      if (created && !fs::exists(result_path)) fs::remove_all(options.output_directory, ignored);
      return 1;
    }
    for (int id = 0; id < waves.started(); ++id) {
      if (children.children()[agent_child[id]].restarts != agent_restarts[id]) {
        agent_restarts[id] = children.children()[agent_child[id]].restarts;
        waves.Restarted(id);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  close(ready[0]);
  close(joined[0]);
  close(joined[1]);
  // Agents leave by themselves once they see the run end.
  children.WaitAll(10.0);
  children.ShutDown();
  nlohmann::json processes;
  const bool failed = !children.Fates(&processes);
  if (!fs::exists(result_path)) {
    std::fprintf(stderr, "launch: the simulator wrote no %s\n", result_path.string().c_str());
    return 1;
  }
  nlohmann::json result;
  {
    std::ifstream in(result_path);
    result = ParseJsonChecked(in, result_path.string());
  }
  if (result.is_discarded()) throw InputError(result_path.string() + ": the simulator's result is not JSON");
  result["deployment"]["processes"] = processes;
  WriteTextAtomically(result_path.string(), result.dump(1) + "\n");
  std::string png_note;
  if (config.write_png) {
    TrajectoryReportOptions report;
    report.backend = options.render_backend;
    report.method = UpperCase(config.method) + " over DDS";
    report.seed = config.seed;
    const std::string png_path = (fs::path(options.output_directory) / "trajectories.png").string();
    WriteTrajectoryReport(map, OutcomeFromResultJson(result, result_path.string()), report, png_path);
    png_note = ", " + png_path;
  }
  const nlohmann::json& deployment = result["deployment"];
  std::printf("%s on %s over DDS, %d agents, seed %llu: %s at %.0f s simulated, %.1fx real time (asked %.0fx) -> %s%s\n",
              config.method.c_str(), config.map.c_str(), config.robots, static_cast<unsigned long long>(config.seed),
              result.value("end_reason", "?").c_str(), result.value("sim_time_s", 0.0),
              deployment.value("achieved_real_time_factor", 0.0), options.real_time_factor, result_path.string().c_str(),
              png_note.c_str());
  return failed ? 1 : 0;
}

void EndWithParent() {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  const char* launcher = std::getenv(kLauncherPidVariable);
  if (launcher && std::to_string(getppid()) != launcher) std::_Exit(1);
}

}  // namespace rendezvous
