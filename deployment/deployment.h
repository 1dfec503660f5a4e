// The DDS deployment: a simulator process and one agent process per robot,
// started and watched by a launcher. Each is a function here, called by the
// `rendezvous sim`, `agent` and `launch` subcommands; each returns the
// process exit code and throws InputError for bad input.
#pragma once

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
  double agent_timeout_s = 3.0;    // Wall seconds without an agent's status: lost.
  // Wall seconds to wait for every agent (16 are joined in about 5 s, 32
  // in 30; an agent DDS does not join is started again after 15 s in which
  // it joined no one more).
  double startup_timeout_s = 120.0;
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

struct AgentOptions {
  std::string config_path;
  std::vector<std::string> overrides;
  int id = 0;
  DeploymentAddress address;
  bool views = false;  // Also send its map for tools (topics::kMapView).
  // Wall seconds in which DDS joins it to no one more (RollCall,
  // deployment/team_radio.h) before it gives up with kExitNotJoined.
  double join_timeout_s = 15.0;
  // Nice levels below its starter's: the launcher gives kAgentNice.
  int nice = 0;
};
// How far below the simulator the launcher runs its agents: the simulator
// stands for the world, which keeps its pace however busy the robots'
// computers are; on a machine shared by the whole team an agent that
// cannot keep up stalls (its control stall) instead of holding the world
// back (the simulator's lag).
inline constexpr int kAgentNice = 5;
// An agent's exit code when DDS did not join it to its deployment in time
// (EX_TEMPFAIL): the launcher starts it again, with a new participant.
inline constexpr int kExitNotJoined = 75;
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
};
// Starts the simulator and one agent per robot, watches them, forwards
// Ctrl-C, renders the trajectory PNG from result.json.
int Launch(const LaunchOptions& options);

// A deployment process ends with the process that started it (the
// launcher): SIGKILL arrives when it dies, set first thing, before the
// config, map and world are loaded. The launcher names itself in this
// environment variable; a child whose parent is another process by then
// (the launcher died while it started) exits at once.
inline constexpr const char* kLauncherPidVariable = "RENDEZVOUS_LAUNCHER_PID";
void EndWithParent();

}  // namespace rendezvous
