// `rendezvous launch`: a whole deployment from one config. It starts the
// simulator and one agent per robot as separate processes (posix_spawn; the
// launcher itself never touches DDS, so no process is forked after DDS
// init), with the loopback Cyclone DDS config in their environment and a
// partition prefix of their own. It watches them, forwards Ctrl-C, kills
// what is left when the run ends or fails (children also stop by themselves
// when the launcher disappears), adds the processes' fates to result.json
// and renders trajectories.png from it.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "apps/commands.h"
#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/json_input.h"
#include "common/text.h"
#include "simulator/run_result.h"
#include "simulator/map_io.h"
#include "simulator/run_config.h"
#include "transport/dds.h"
#include "transport/dds_security.h"
#include "visualizer/trajectory_report.h"

extern char** environ;

namespace rendezvous {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t interrupted = 0;
void OnSignal(int) { interrupted = 1; }

struct Child {
  std::string name;
  pid_t pid = -1;
  bool running = false;
  int exit_code = 0;      // When it exited normally.
  int signal_number = 0;  // When a signal ended it.
  bool killed_on_purpose = false;
  std::optional<double> kill_after_s;
};

std::string SelfExecutable() {
  std::error_code error;
  const fs::path path = fs::read_symlink("/proc/self/exe", error);
  if (error) throw InputError("launch: cannot find this executable (/proc/self/exe: " + error.message() + ")");
  return path.string();
}

// Starts `arguments`; with `pass_fd` >= 0, the child gets that descriptor as
// its fd 3 (every other descriptor of ours is close-on-exec or inherited as is).
pid_t Spawn(const std::vector<std::string>& arguments, int pass_fd = -1) {
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (pass_fd >= 0) posix_spawn_file_actions_adddup2(&actions, pass_fd, 3);
  pid_t pid = -1;
  const int status = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (status != 0) throw InputError("launch: cannot start " + arguments[0] + ": " + std::strerror(status));
  return pid;
}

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

int LaunchCommand(const LaunchOptions& options) {
  const RunConfig config = LoadRunConfig(options.config_path, options.overrides);
  const RenderBackend backend = BackendOption(options.render_backend);
  const std::string map_path = ResolveMapPath(config);
  const GroundTruthMap map = LoadRosMap(map_path);  // Checked here, before anything starts.
  if (!(options.real_time_factor > 0.0)) {
    throw InputError("--rtf: value " + std::to_string(options.real_time_factor) + " must be > 0");
  }
  std::map<int, double> kills;
  for (const std::string& kill : options.kills) kills.insert(ParseKill(kill, config.robots));
  const bool created = PrepareOutputDirectory(options.output_directory);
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

  dds::RequireLoopbackConfig();  // Sets CYCLONEDDS_URI for the children.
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

  std::vector<Child> children;
  const auto stop_all = [&children](int signal_number) {
    for (Child& child : children) {
      if (child.running) kill(child.pid, signal_number);
    }
  };
  const auto reap = [&children]() {
    int status = 0;
    for (pid_t pid; (pid = waitpid(-1, &status, WNOHANG)) > 0;) {
      for (Child& child : children) {
        if (child.pid != pid) continue;
        child.running = false;
        if (WIFEXITED(status)) child.exit_code = WEXITSTATUS(status);
        if (WIFSIGNALED(status)) child.signal_number = WTERMSIG(status);
      }
    }
  };
  const auto wait_all = [&](double seconds) {
    const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    while (Clock::now() < deadline &&
           std::any_of(children.begin(), children.end(), [](const Child& child) { return child.running; })) {
      reap();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  const auto shut_down = [&]() {
    stop_all(SIGTERM);
    wait_all(5.0);
    stop_all(SIGKILL);
    wait_all(5.0);
  };

  // The simulator writes a byte here when the run starts; --kill counts from then.
  int ready[2] = {-1, -1};
  if (pipe2(ready, O_CLOEXEC | O_NONBLOCK) != 0) throw InputError(std::string("launch: pipe: ") + std::strerror(errno));
  try {
    std::vector<std::string> sim = {executable, "sim", "--out", options.output_directory, "--rtf",
                                    std::to_string(options.real_time_factor), "--ready-fd", "3"};
    sim.insert(sim.end(), common.begin(), common.end());
    if (options.quiet) sim.push_back("--quiet");
    Child simulator;
    simulator.name = "sim";
    simulator.pid = Spawn(sim, ready[1]);
    simulator.running = true;
    children.push_back(simulator);
    close(ready[1]);
    for (int id = 0; id < config.robots; ++id) {
      std::vector<std::string> agent = {executable, "agent", "--id", std::to_string(id)};
      agent.insert(agent.end(), common.begin(), common.end());
      Child child;
      child.name = "agent " + std::to_string(id);
      child.pid = Spawn(agent);
      child.running = true;
      if (kills.count(id)) child.kill_after_s = kills[id];
      children.push_back(child);
    }
  } catch (...) {
    shut_down();
    throw;
  }
  if (!options.quiet) {
    std::fprintf(stderr, "launch: simulator and %d agents started (domain %d, partitions %s/*, %s)\n", config.robots,
                 options.domain, prefix.c_str(), credentials ? "DDS Security" : "plain DDS: --insecure");
  }

  std::optional<Clock::time_point> run_start;
  for (;;) {
    reap();
    char byte = 0;
    if (!run_start && read(ready[0], &byte, 1) == 1) run_start = Clock::now();
    if (interrupted) {
      std::fprintf(stderr, "launch: interrupted; stopping the deployment\n");
      shut_down();
      if (created && !fs::exists(result_path)) fs::remove_all(options.output_directory, ignored);  // Nothing earlier.
      return 130;
    }
    const double elapsed = run_start ? std::chrono::duration<double>(Clock::now() - *run_start).count() : -1.0;
    for (Child& child : children) {
      if (run_start && child.running && child.kill_after_s && elapsed >= *child.kill_after_s &&
          !child.killed_on_purpose) {
        std::fprintf(stderr, "launch: --kill: SIGKILL to %s (pid %d) %.1f s into the run\n", child.name.c_str(),
                     child.pid, elapsed);
        kill(child.pid, SIGKILL);
        child.killed_on_purpose = true;
      }
    }
    if (!children.front().running) break;  // The simulator ended the run (or failed).
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  close(ready[0]);
  // Agents leave by themselves once they see the run end.
  wait_all(10.0);
  shut_down();

  bool failed = false;
  nlohmann::json processes = nlohmann::json::array();
  for (const Child& child : children) {
    const bool ok = child.killed_on_purpose || (child.signal_number == 0 && child.exit_code == 0);
    if (!ok) {
      failed = true;
      std::fprintf(stderr, "launch: %s (pid %d) %s %d\n", child.name.c_str(), child.pid,
                   child.signal_number ? "was ended by signal" : "exited with code",
                   child.signal_number ? child.signal_number : child.exit_code);
    }
    processes.push_back({{"name", child.name}, {"pid", child.pid}, {"exit_code", child.exit_code},
                         {"signal", child.signal_number}, {"killed_by_launch", child.killed_on_purpose}});
  }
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
    report.backend = backend;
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

}  // namespace rendezvous
