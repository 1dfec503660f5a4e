// The DDS deployment: a simulator process and one agent process per robot,
// started and watched by a launcher. Each is a function here, called by the
// `rendezvous sim`, `agent` and `launch` subcommands; each returns the
// process exit code and throws InputError for bad input.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "visualizer/gl_context.h"

namespace rendezvous {

// Where a deployment's processes meet: the DDS domain and the partition
// prefix that keeps deployments on one domain apart.
struct DeploymentAddress {
  int domain = 0;
  std::string prefix = "rendezvous";
  // The DDS Security credentials directory (transport/dds_security.h) that
  // the launcher makes; empty: plain, unsecured DDS.
  std::string credentials;
};

struct SimOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  std::string output_directory;
  DeploymentAddress address;
  double real_time_factor = 10.0;
  // An agent whose status has not come for this many wall seconds is lost
  // (AgentLost).
  double agent_timeout_s = 3.0;
  // Wall seconds to wait for every agent; unset: StartupTimeout_s.
  std::optional<double> startup_timeout_s;
  int ready_fd = -1;  // >= 0: write one byte to this descriptor when the run starts.
  // Each step waits for every agent's command answering its odometry, as
  // batch mode steps: the real-time factor becomes a cap, and a slow agent
  // slows the run instead of driving on its last command.
  bool lockstep = false;
  bool quiet = false;
};
// The simulator process: steps the world at the real-time factor, publishes
// sensors and the link state, applies the agents' commands, writes result.json.
int RunSimulatorProcess(const SimOptions& options);

// Whether an agent silent for `wall_s` wall seconds and `simulated_s`
// simulated seconds is lost: both must exceed the timeout, the simulated
// one at the requested pace (agent_timeout_s * real_time_factor), so that
// a machine too busy to keep the simulator's own pace (a team's start on a
// few cores) does not lose agents that are only waiting for a core, while
// a dead one is lost once the world has gone on without it. In lockstep
// the world waits for its agents, so wall time alone counts.
bool AgentLost(double wall_s, double simulated_s, const SimOptions& options);

struct AgentOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  int id = 0;
  DeploymentAddress address;
  bool views = false;  // Also send its map for tools (topics::kMapView).
  // Wall seconds in which DDS joins it to no one more (RollCall,
  // deployment/team_radio.h) before it gives up with kExitNotJoined; unset:
  // JoinTimeout_s of its team.
  std::optional<double> join_timeout_s;
  // Nice levels below its starter's: the launcher gives kAgentNice.
  int nice = 0;
  // >= 0: write the robot's id (one byte) to this descriptor once DDS has
  // joined it to the simulator and every mate with a lower id
  // (RollCall::HearsAllBefore): the launcher starts a large team in waves.
  int joined_fd = -1;
};
// How far below the simulator the launcher runs its agents: the simulator
// stands for the world, which keeps its pace however busy the robots'
// computers are; on a machine shared by the whole team an agent that
// cannot keep up stalls (its control stall) instead of holding the world
// back (the simulator's lag).
inline constexpr int kAgentNice = 5;
// An agent's exit code when DDS did not join it to its deployment in time
// (EX_TEMPFAIL): the launcher starts it again, with a new participant, up
// to kJoinRestarts times before the run.
inline constexpr int kExitNotJoined = 75;
inline constexpr int kJoinRestarts = 2;
// How long an agent of a team of `robots` waits for DDS to join it to one
// more of the simulator and its mates. Under DDS Security every pair
// handshakes, so joining grows with the pairs: on 2 cores 16 agents are
// joined in about 5 s, 32 in 25-30 s, and with 40 some agents waited 60 s
// for their first join while others went on joining. 15 s up to 16
// agents, growing with the pairs beyond, at most Cyclone's own 100 s for a
// handshake (ddsi_handshake.c:143): past that no pending one can succeed.
double JoinTimeout_s(int robots);
// How long the simulator waits for every agent: long enough for each to
// give up and be started again kJoinRestarts times, and at least 120 s.
double StartupTimeout_s(int robots);
// One robot's process: the agent loop (agent/agent_node.h) over DDS.
int RunAgentProcess(const AgentOptions& options);

struct ViewOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  DeploymentAddress address;
  std::string record_path;  // Non-empty: an MCAP recording of the run.
  bool ros2 = false;        // Publish the ROS 2 view on ros_domain.
  int ros_domain = 0;
  bool quiet = false;
};
// The view process: reads the whole deployment (the observer role) and
// records it, publishes it to ROS 2, or both (deployment/view_process.cpp).
int RunViewProcess(const ViewOptions& options);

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
  bool lockstep = false;  // SimOptions::lockstep.
  RenderBackend render_backend = RenderBackend::kAuto;  // For trajectories.png.
  bool quiet = false;
  // Plain DDS, for debugging with DDS tools: any program on the host can
  // then read and write the deployment's topics.
  bool insecure = false;
  // A view process beside them (RunViewProcess): an MCAP recording, the ROS
  // 2 view on ros_domain, or both.
  std::string record_path;
  bool ros2 = false;
  int ros_domain = 0;
  // Agents started at once: a larger team starts in waves, each once DDS
  // has joined the one before (AgentOptions::joined_fd) or after
  // JoinTimeout_s. Under DDS Security every pair of participants
  // handshakes, and Cyclone DDS 0.10.2 resends a handshake message after
  // 1 s without an answer (ddsi_handshake.c:141): on 2 cores a team of 40
  // started at once answered slower than that, handshakes failed
  // ("challenge1 does not match future_challenge") or timed out, and agents
  // crashed in the handshake timer (a race fixed after 0.10:
  // eclipse-cyclonedds/cyclonedds#1548). 16 at once join in about 5 s.
  int start_wave = 16;
};
// Starts the simulator and one agent per robot, watches them, forwards
// Ctrl-C, renders the trajectory PNG from result.json.
int Launch(const LaunchOptions& options);

// When the launcher starts each wave of a team (LaunchOptions::start_wave):
// the first at once, each next one once every agent started so far has said
// that DDS joined it (AgentOptions::joined_fd) or the wave has waited
// `timeout_s`. An agent started again has a new participant, which DDS has
// to join anew: what it said before no longer counts.
class StartWaves {
 public:
  StartWaves(int robots, int wave, double timeout_s);
  struct Wave {
    int first = 0, end = 0;  // The agents to start: ids [first, end); none when equal.
    bool all_joined = false;  // Whether DDS had joined every agent before it.
    double waited_s = 0.0;    // Since the wave before was started.
  };
  // The wave due at `now_s` (seconds on any clock that does not go back),
  // counted as started; an empty one when none is due.
  Wave Due(double now_s);
  void Joined(int id);
  void Restarted(int id);
  int started() const { return started_; }

 private:
  const int robots_, wave_;
  const double timeout_s_;
  int started_ = 0;
  double wave_start_s_ = 0.0;
  std::vector<bool> joined_;
};

// A deployment process ends with the process that started it (the
// launcher): SIGKILL arrives when it dies, set first thing, before the
// config, map and world are loaded. The launcher names itself in this
// environment variable; a child whose parent is another process by then
// (the launcher died while it started) exits at once.
inline constexpr const char* kLauncherPidVariable = "RENDEZVOUS_LAUNCHER_PID";
void EndWithParent();

}  // namespace rendezvous
