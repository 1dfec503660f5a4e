// The deployment's simulator process. It alone knows the
// true map and poses; it steps the world at the requested real-time factor,
// publishes each robot's odometry and scans and the link state in the "sim"
// partition, applies the agents' cmd_vel, watches their status (an agent
// silent for agent_timeout_s, in wall time and at the requested pace, is
// lost: its robot stops and gets no links; AgentLost), and writes
// result.json when the run ends.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <thread>

#include "common/atomic_file.h"
#include "common/input_error.h"
#include "common/worker_pool.h"
#include "deployment/deployment.h"
#include "simulator/experiment/episode.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/run_config.h"
#include "transport/dds_security.h"
#include "transport/topics.h"
#include "transport/rejection_log.h"
#include "transport/wire.h"

namespace rendezvous {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration duration) { return std::chrono::duration<double>(duration).count(); }

struct AgentView {
  std::unique_ptr<dds::Writer<rendezvous_msg_PoseStamped>> odometry;
  std::unique_ptr<dds::Writer<rendezvous_msg_LaserScan>> scan;
  std::unique_ptr<dds::Reader<rendezvous_msg_TwistStamped>> command;
  std::unique_ptr<dds::Reader<rendezvous_msg_AgentStatus>> status;
  VelocityCommand last_command;
  double answered_s = -1.0;  // The latest odometry time a command answered.
  Clock::time_point last_heard;
  double last_heard_s = 0.0;  // The simulated time then.
};

void ValidateSimOptions(const SimOptions& options) {
  if (!(options.real_time_factor > 0.0) || options.real_time_factor > 100000.0) {
    throw InputError("--rtf: value " + std::to_string(options.real_time_factor) + " must be in (0, 100000]");
  }
  if (options.address.domain < 0 || options.address.domain > 232) {
    throw InputError("--domain: value " + std::to_string(options.address.domain) + " must be in [0, 232]");
  }
  if (options.address.prefix.empty() || options.address.prefix.find_first_of("*?[]\\") != std::string::npos) {
    throw InputError("--prefix: value '" + options.address.prefix + "' must be non-empty without wildcards");
  }
}

}  // namespace

bool AgentLost(double wall_s, double simulated_s, const SimOptions& options) {
  return wall_s > options.agent_timeout_s &&
         (options.lockstep || simulated_s > options.agent_timeout_s * options.real_time_factor);
}

double StartupTimeout_s(int robots) { return std::max(120.0, (kJoinRestarts + 1) * JoinTimeout_s(robots) + 30.0); }

int RunSimulatorProcess(const SimOptions& options) {
  EndWithParent();
  ValidateSimOptions(options);
  const RunConfig config = LoadRunConfig(options.config_path, options.overrides);
  const std::string map_path = ResolveMapPath(config);
  const GroundTruthMap map = LoadRosMap(map_path);
  PrepareOutputDirectory(options.output_directory);
  // For the start-up analyses, before any agent runs, then the robots' lidars.
  WorkerPool pool(DefaultThreadCount());
  Episode episode(config, map, CoverageSource::kScans, nullptr, nullptr, &pool);
  LiveWorld& world = episode.world();
  const int robots = world.robot_count();
  const pid_t parent = getppid();

  const dds::SecurityFiles security = dds::SecurityFilesIn(options.address.credentials, dds::SimRole());
  dds::Participant participant(options.address.domain, options.address.credentials.empty() ? nullptr : &security);
  const std::string& prefix = options.address.prefix;
  namespace topics = dds::topics;
  // Another simulator on this domain and prefix would mix the two runs.
  if (dds::SomeoneWrites(participant, topics::kClock.name, dds::SimPartition(prefix), std::chrono::milliseconds(1000))) {
    throw InputError("--prefix: value '" + prefix + "' is in use by another deployment on domain " +
                     std::to_string(options.address.domain));
  }
  std::vector<AgentView> agents(robots);
  for (int id = 0; id < robots; ++id) {
    AgentView& agent = agents[id];
    agent.odometry = dds::OpenWriter(participant, topics::kOdometry, prefix, id);
    agent.scan = dds::OpenWriter(participant, topics::kSensorScan, prefix, id);
    agent.command = dds::OpenReader(participant, topics::kCommand, prefix, id);
    agent.status = dds::OpenReader(participant, topics::kStatus, prefix, id);
  }
  auto link_writer = dds::OpenWriter(participant, topics::kLinkState, prefix);
  auto clock_writer = dds::OpenWriter(participant, topics::kClock, prefix);
  auto run_writer = dds::OpenWriter(participant, topics::kRunStatus, prefix);
  const auto publish_run = [&](rendezvous_msg_RunState state, const std::string& reason) {
    std::string frame, end_reason = reason;
    rendezvous_msg_RunStatus sample{};
    sample.header.stamp = wire::ToTime(world.time_s());
    sample.header.frame_id = frame.data();
    sample.state = state;
    sample.end_reason = end_reason.data();
    run_writer->Write(sample, wire::PayloadBytes(sample));
  };

  dds::RejectionLog rejections("sim");
  const wire::TeamBounds bounds{robots, config.time_limit_s};
  const auto take_inputs = [&](Clock::time_point now) {
    for (int id = 0; id < robots; ++id) {
      AgentView& agent = agents[id];
      agent.command->TakeEach([&](const rendezvous_msg_TwistStamped& sample) {
        try {
          const wire::StampedCommand command = wire::FromWire(sample);
          if (command.robot_id != id) return;
          agent.last_command = command.command;
          agent.answered_s = std::max(agent.answered_s, command.time_s);
        } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
          rejections.Drop(agent.command->topic(), error.what());
        }
      });
      agent.status->TakeEach([&](const rendezvous_msg_AgentStatus& sample) {
        try {
          const AgentStatus status = wire::FromWire(sample);
          wire::CheckTeam(status, bounds);
          wire::CheckStamp(status.time_s, world.time_s(), bounds, "status time_s");
          if (status.robot_id != id || !episode.present(id)) return;
          episode.OnStatus(id, status);
          agent.last_heard = now;
          agent.last_heard_s = world.time_s();
        } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
          rejections.Drop(agent.status->topic(), error.what());
        }
      });
    }
  };

  // Wait for every agent to say it is there.
  publish_run(rendezvous_msg_WAITING, "");
  const Clock::time_point wait_start = Clock::now();
  const double startup_timeout_s = options.startup_timeout_s.value_or(StartupTimeout_s(robots));
  for (;;) {
    take_inputs(Clock::now());
    int ready = 0;
    for (int id = 0; id < robots; ++id) ready += episode.status(id).has_value();
    if (ready == robots) break;
    if (Seconds(Clock::now() - wait_start) > startup_timeout_s) {
      std::fprintf(stderr, "rendezvous sim: %d of %d agents reported within %.0f s; giving up\n", ready, robots,
                   startup_timeout_s);
      return 1;
    }
    if (getppid() != parent) return 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!options.quiet) std::fprintf(stderr, "sim: %d agents ready, running at %.0fx real time\n", robots, options.real_time_factor);
  publish_run(rendezvous_msg_RUNNING, "");
  if (options.ready_fd >= 0) {  // Tell the launcher (it times fault injection from here).
    const char byte = 1;
    if (write(options.ready_fd, &byte, 1) != 1) std::fprintf(stderr, "sim: could not signal --ready-fd\n");
    close(options.ready_fd);
  }

  const double step_s = config.simulation.step_s;
  const double wall_per_step = step_s / options.real_time_factor;
  Clock::time_point start = Clock::now();
  for (AgentView& agent : agents) {
    agent.last_heard = start;
    agent.last_heard_s = world.time_s();
  }
  EndReason end_reason = EndReason::kTimeLimit;
  double max_lag_s = 0.0;
  Clock::time_point next_progress = start + std::chrono::seconds(10);
  for (;;) {
    const Clock::time_point now = Clock::now();
    take_inputs(now);
    for (int id = 0; id < robots; ++id) {
      const AgentView& agent = agents[id];
      if (episode.present(id) &&
          AgentLost(Seconds(now - agent.last_heard), world.time_s() - agent.last_heard_s, options)) {
        episode.MarkLost(id);
        std::fprintf(stderr, "sim: agent %d silent for %.1f s (%.1f s simulated) at t = %.1f s: lost\n", id,
                     Seconds(now - agent.last_heard), world.time_s() - agent.last_heard_s, world.time_s());
      }
    }
    if (const std::optional<LinkState> links = episode.BeginStep()) {
      wire::ToWire(*links, [&](const rendezvous_msg_LinkState& sample) {
        link_writer->Write(sample, wire::PayloadBytes(sample));
      });
    }
    if (const std::optional<EndReason> reason = episode.Ended()) {
      end_reason = *reason;
      break;
    }
    if (getppid() != parent) {
      std::fprintf(stderr, "rendezvous sim: the launcher is gone; stopping\n");
      return 1;
    }

    // Scans before odometry, as batch mode hands them over: an agent steps
    // when its odometry arrives, with the step's scan already in.
    if (world.scan_due()) {
      std::vector<int> scanning;
      for (int id = 0; id < robots; ++id) {
        if (episode.present(id) && !world.Vanished(id)) scanning.push_back(id);
      }
      for (const StampedScan& scan : episode.Scans(scanning, &pool)) {
        wire::ToWire(scan, [&](const rendezvous_msg_LaserScan& sample) {
          agents[scan.robot_id].scan->Write(sample, wire::PayloadBytes(sample));
        });
      }
    }
    for (int id = 0; id < robots; ++id) {
      if (!episode.present(id)) continue;
      wire::ToWire(world.Odometry(id), [&](const rendezvous_msg_PoseStamped& sample) {
        agents[id].odometry->Write(sample, wire::PayloadBytes(sample));
      });
    }
    // The clock starts once the first step's sensors are out: that step's
    // lidars and the coverage map's first growth (20-40 ms of wall time
    // with 8 robots) are set-up, not lag.
    if (world.step() == 0) start = Clock::now();
    const double elapsed = Seconds(Clock::now() - start);
    {
      rendezvous_msg_Clock sample{};
      sample.sim_time = wire::ToTime(world.time_s());
      sample.requested_real_time_factor = options.real_time_factor;
      sample.achieved_real_time_factor = elapsed > 0 ? world.time_s() / elapsed : 0.0;
      clock_writer->Write(sample, wire::PayloadBytes(sample));
    }
    max_lag_s = std::max(max_lag_s, elapsed * options.real_time_factor - world.time_s());
    if (!options.quiet && Clock::now() >= next_progress) {
      next_progress += std::chrono::seconds(10);
      std::fprintf(stderr, "sim: t = %.0f / %.0f s, %.1fx real time, largest cluster %d of %d\n", world.time_s(),
                   config.time_limit_s, elapsed > 0 ? world.time_s() / elapsed : 0.0,
                   world.clusters().largest_cluster_size(), robots);
    }
    // Agents answer this step's odometry; their commands drive the next step.
    std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(
                                              std::chrono::duration<double>((world.step() + 1) * wall_per_step)));
    take_inputs(Clock::now());
    // Lockstep: every present agent's answer to this step's odometry, or
    // its silence for agent_timeout_s (then it is lost at the next step).
    while (options.lockstep) {
      const Clock::time_point now = Clock::now();
      bool waiting = false;
      for (int id = 0; id < robots; ++id) {
        waiting |= episode.present(id) && agents[id].answered_s < world.time_s() - 1e-9 &&
                   Seconds(now - agents[id].last_heard) <= options.agent_timeout_s;
      }
      if (!waiting || getppid() != parent) break;
      std::this_thread::sleep_for(std::chrono::microseconds(100));
      take_inputs(Clock::now());
    }
    std::vector<VelocityCommand> commands(robots);
    for (int id = 0; id < robots; ++id) commands[id] = agents[id].last_command;
    episode.EndStep(commands);
  }
  publish_run(rendezvous_msg_ENDED, ToString(end_reason));
  const double wall_s = Seconds(Clock::now() - start);

  RunOutcome outcome = episode.Outcome(end_reason);
  outcome.wall_time_s = wall_s;
  nlohmann::json traffic = nlohmann::json::array();
  for (int id = 0; id < robots; ++id) {
    const std::optional<AgentStatus>& status = episode.status(id);
    const double sent = status ? static_cast<double>(status->bytes_sent) : 0.0;
    const double active_s = episode.lost_time_s(id).value_or(world.time_s());
    traffic.push_back({{"robot", id}, {"bytes_sent", sent}, {"merges", status ? status->merges : 0},
                       {"control_gap_max_s", status ? status->control_gap_max_s : 0.0},
                       {"control_gap_p99_s", status ? status->control_gap_p99_s : 0.0},
                       {"control_stall_max_s", status ? status->control_stall_max_s : 0.0},
                       {"control_stall_p99_s", status ? status->control_stall_p99_s : 0.0},
                       {"control_stall_merging_max_s", status ? status->control_stall_merging_max_s : 0.0},
                       {"coasting_s", status ? status->coasting_s : 0.0},
                       {"bytes_per_sim_s", active_s > 0 ? sent / active_s : 0.0},
                     {"bytes_per_wall_s", wall_s > 0 ? sent / wall_s : 0.0}});
  }
  nlohmann::json result = ResultJson(config, map_path, outcome);
  result["deployment"] = {
      {"transport", "cyclonedds"},
      {"domain", options.address.domain},
      {"partition_prefix", options.address.prefix},
      {"requested_real_time_factor", options.real_time_factor},
      {"lockstep", options.lockstep},
      {"achieved_real_time_factor", wall_s > 0 ? world.time_s() / wall_s : 0.0},
      {"max_lag_s", max_lag_s},
      {"lost_robots", episode.LostRobots()},
      {"leader_events", episode.LeaderEvents()},
      {"leader_agreement_s", episode.LeaderAgreement_s()},
      {"agents", traffic},
      {"rejected_samples", rejections.Counts()},
  };
  const std::string result_path = (std::filesystem::path(options.output_directory) / "result.json").string();
  WriteTextAtomically(result_path, result.dump(1) + "\n");
  if (!options.quiet) {
    std::fprintf(stderr, "sim: %s at %.0f s simulated, %.1f s wall (%.1fx real time) -> %s\n", ToString(end_reason),
                 world.time_s(), wall_s, wall_s > 0 ? world.time_s() / wall_s : 0.0, result_path.c_str());
  }
  // Let the agents see the end before this participant goes away.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  return 0;
}

}  // namespace rendezvous
