// The command line of the deployment's subcommands: `launch`, and the `sim`
// and `agent` processes it starts.
#include <CLI/CLI.hpp>

#include <cstdlib>

#include "apps/commands.h"
#include "common/input_error.h"
#include "deployment/deployment.h"

namespace rendezvous {

struct DeploymentCommands::Parsed {
  SimOptions sim;
  AgentOptions agent;
  ViewOptions view;
  LaunchOptions launch;
  std::string launch_backend = "auto";
  CLI::App* sim_command = nullptr;
  CLI::App* agent_command = nullptr;
  CLI::App* view_command = nullptr;
  CLI::App* launch_command = nullptr;
};

DeploymentCommands AddDeploymentCommands(CLI::App& app) {
  DeploymentCommands commands;
  commands.parsed_ = std::make_shared<DeploymentCommands::Parsed>();
  DeploymentCommands::Parsed& p = *commands.parsed_;
  // Cyclone DDS maps domain d to UDP ports 7400 + 250 d + ..., so 232 is the last.
  const CLI::Range kDomainIds(0, 232);
  // A partition name: no DDS wildcards ('*', '?') that would match another deployment's.
  const CLI::Validator kPrefixes(
      [](std::string& prefix) -> std::string {
        const bool ok = !prefix.empty() && prefix.size() <= 64 &&
                        prefix.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                            std::string::npos;
        return ok ? std::string() : "value '" + prefix + "' must be 1-64 letters, digits, '_' or '-'";
      },
      "PREFIX");
  // Where a started process finds its deployment (the launcher passes them).
  const auto add_address = [&](CLI::App* command, DeploymentAddress& address) {
    command->add_option("--domain", address.domain, "DDS domain id")->check(kDomainIds);
    command->add_option("--prefix", address.prefix, "Partition prefix of this deployment")->check(kPrefixes);
    command->add_option("--credentials", address.credentials, "DDS Security credentials directory (made by launch)");
  };
  p.sim_command = app.add_subcommand(
      "sim", "Deployment: the simulator process (started by `launch`; needs its agents)");
  p.sim_command->add_option("--config", p.sim.config_path, "JSON config (see config/)")->required();
  p.sim_command->add_option("--set", p.sim.overrides, "Override a config key: key=value");
  p.sim_command->add_option("--out", p.sim.output_directory, "Directory for result.json")->required();
  add_address(p.sim_command, p.sim.address);
  p.sim_command->add_option("--rtf", p.sim.real_time_factor, "Real-time factor: simulated seconds per wall second");
  p.sim_command->add_option("--agent-timeout", p.sim.agent_timeout_s, "Wall seconds of silence after which an agent is lost");
  p.sim_command->add_option("--ready-fd", p.sim.ready_fd, "Write one byte to this file descriptor when the run starts");
  p.sim_command->add_flag("--lockstep", p.sim.lockstep,
                        "Each step waits for every agent's command (the real-time factor becomes a cap)");
  p.sim_command->add_flag("--quiet", p.sim.quiet, "No progress output");

  p.agent_command = app.add_subcommand("agent", "Deployment: one robot's process (started by `launch`)");
  p.agent_command->add_option("--config", p.agent.config_path, "JSON config (see config/)")->required();
  p.agent_command->add_option("--set", p.agent.overrides, "Override a config key: key=value");
  p.agent_command->add_option("--id", p.agent.id, "Robot id, 0 .. robots-1")->required();
  add_address(p.agent_command, p.agent.address);
  p.agent_command->add_flag("--views", p.agent.views, "Also send its map for tools (the view process)");
  p.agent_command->add_option("--join-timeout", p.agent.join_timeout_s,
                              "Wall seconds without DDS joining it to one more of the simulator and its "
                              "teammates before it exits with code 75 (default: 15 up to 16 agents, growing with the team's pairs, "
                              "at most 100)")
      ->check(CLI::PositiveNumber);
  p.agent_command->add_option("--joined-fd", p.agent.joined_fd,
                              "Write the robot's id (one byte) to this file descriptor once DDS has joined it to "
                              "the simulator and every agent with a lower id");
  p.agent_command->add_option("--nice", p.agent.nice,
                              "Run this many nice levels below its starter (launch gives 5, keeping the simulator's pace)")
      ->check(CLI::Range(0, 19));

  p.view_command = app.add_subcommand(
      "view", "Deployment: the view process, records or publishes the run to ROS 2 (started by `launch`)");
  p.view_command->add_option("--config", p.view.config_path, "JSON config (see config/)")->required();
  p.view_command->add_option("--set", p.view.overrides, "Override a config key: key=value");
  add_address(p.view_command, p.view.address);
  p.view_command->add_option("--record", p.view.record_path, "Record the run in this MCAP file");
  p.view_command->add_flag("--ros2", p.view.ros2, "Publish the run to ROS 2 (rt/ topics)");
  p.view_command->add_option("--ros-domain", p.view.ros_domain, "ROS 2 domain id of the view")->check(kDomainIds);
  p.view_command->add_flag("--quiet", p.view.quiet, "No progress output");

  p.launch_command = app.add_subcommand(
      "launch", "Run a deployment: the simulator and one agent process per robot over Cyclone DDS (loopback)");
  p.launch_command->add_option("--config", p.launch.config_path, "JSON config (see config/)")->required();
  p.launch_command->add_option("--set", p.launch.overrides, "Override a config key: key=value");
  p.launch_command->add_option("--out", p.launch.output_directory, "Directory for result.json and trajectories.png")
      ->required();
  p.launch_command->add_option("--rtf", p.launch.real_time_factor, "Real-time factor (default 10)");
  p.launch_command->add_option("--domain", p.launch.domain, "DDS domain id (default: ROS_DOMAIN_ID, else 0)")->check(kDomainIds);
  p.launch_command->add_option("--prefix", p.launch.prefix, "Partition prefix (default: unique per launch)")
      ->check(kPrefixes);
  p.launch_command->add_option("--start-wave", p.launch.start_wave,
                               "Agents started at once; a larger team starts in waves, each once DDS has joined "
                               "the one before (default 16)")
      ->check(CLI::PositiveNumber);
  p.launch_command->add_option("--kill", p.launch.kills, "Fault injection: ID@S sends SIGKILL to agent ID S wall seconds after the run starts");
  p.launch_command->add_option("--render-backend", p.launch_backend, "OpenGL backend for the PNG: auto, osmesa or egl");
  p.launch_command->add_flag("--lockstep", p.launch.lockstep,
                           "Each step waits for every agent's command, as batch mode steps: a slow agent slows the "
                           "run instead of driving on its last command (the real-time factor becomes a cap)");
  p.launch_command->add_flag("--quiet", p.launch.quiet, "No progress output");
  p.launch_command->add_flag("--insecure", p.launch.insecure,
                           "Plain DDS without DDS Security, for debugging: any program on the host can then read and "
                           "write the deployment");
  p.launch_command->add_option("--record", p.launch.record_path,
                               "Also record the run as ROS 2 messages in this MCAP file (Foxglove, rosbag2)");
  p.launch_command->add_flag("--ros2", p.launch.ros2,
                             "Also publish the run to ROS 2 (rviz2, Foxglove) on ROS_DOMAIN_ID (default 0)");

  return commands;
}

std::optional<int> DeploymentCommands::RunParsed() const {
  const Parsed& p = *parsed_;
  if (*p.sim_command) return RunSimulatorProcess(p.sim);
  if (*p.agent_command) return RunAgentProcess(p.agent);
  if (*p.view_command) return RunViewProcess(p.view);
  if (*p.launch_command) {
    LaunchOptions launch = p.launch;
    // ROS 2's domain variable is the ROS 2 view's domain, and the
    // deployment's unless --domain says otherwise.
    const char* ros_domain = std::getenv("ROS_DOMAIN_ID");
    if (ros_domain && *ros_domain) {
      char* end = nullptr;
      const long domain = std::strtol(ros_domain, &end, 10);
      if (*end != '\0' || domain < 0 || domain > 232) {
        throw InputError(std::string("ROS_DOMAIN_ID: value '") + ros_domain + "' must be an integer in [0, 232]");
      }
      launch.ros_domain = static_cast<int>(domain);
    }
    const bool domain_given = p.launch_command->count("--domain") > 0;
    if (!domain_given) launch.domain = launch.ros_domain;
    // A secured deployment cannot share a domain with the view's plain
    // participant in one process (Cyclone configures security per domain).
    if (launch.ros2 && !launch.insecure && launch.domain == launch.ros_domain) {
      if (domain_given) {
        throw InputError("--domain: value " + std::to_string(launch.domain) +
                         " is the ROS 2 domain (ROS_DOMAIN_ID); with --ros2 a secured deployment needs another "
                         "(or --insecure)");
      }
      launch.domain = (launch.ros_domain + 1) % 233;
    }
    launch.render_backend = BackendOption(p.launch_backend);
    return Launch(launch);
  }
  return std::nullopt;
}

}  // namespace rendezvous
