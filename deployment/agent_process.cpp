// One robot's process. The agent loop (agent/agent_node.h, the one batch
// mode runs) is driven by the control thread, woken by the robot's
// odometry; DDS is only the edge (the topics: transport/topics.h):
//  - the "sim" partition: its odometry and scans in, cmd_vel out, the link
//    state, clock and run status in;
//  - its own partition: what it says to its cluster (deployment/team_radio.h),
//    its election messages, plan and frontiers;
//  - its cluster mates' partitions, read while they are mates.
// Two threads beside it: the election's, timed by the simulator's clock, and
// the map thread (RunMapLane), niced below the control thread, so the
// control thread never waits on a map: it coasts while a merge is under way.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "common/input_error.h"
#include "deployment/deployment.h"
#include "deployment/team_radio.h"
#include "simulator/world/map_io.h"
#include "simulator/experiment/run_config.h"
#include "simulator/experiment/team.h"
#include "transport/dds_security.h"

namespace rendezvous {
namespace {

using Clock = std::chrono::steady_clock;

// Wall seconds a cluster mate's writers may stay unmatched before the agent says so.
constexpr double kDeafAfter_s = 10.0;

// Runs `body` on a thread until the guard goes, at `niceness` above the
// process's; an exception it throws is reported and sets `failed`.
struct Worker {
  std::atomic<bool> stop{false}, failed{false};
  std::thread thread;
  template <typename Body>
  void Start(const std::string& name, int niceness, Body body) {
    thread = std::thread([this, name, niceness, body]() {
      // Linux schedules threads as tasks: this one yields to the others.
      if (niceness != 0) setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), getpriority(PRIO_PROCESS, 0) + niceness);
      try {
        while (!stop) body();
      } catch (const std::exception& error) {
        std::fprintf(stderr, "%s: %s\n", name.c_str(), error.what());
        failed = true;
      }
    });
  }
  ~Worker() {
    stop = true;
    if (thread.joinable()) thread.join();
  }
};


// What the robot chose from, for tools: its plan and the frontiers it ranked.
void PublishPlan(TeamAgent& agent, int self, double time_s, dds::Writer<rendezvous_msg_Path>& plans,
                 dds::Writer<rendezvous_msg_FrontierArray>& frontier_writer) {
  wire::PathToWire(self, time_s, agent.explorer().path(),
                   [&](const rendezvous_msg_Path& sample) { plans.Write(sample, wire::PayloadBytes(sample)); });
  // The extraction is the explorer's own, about 0.5 ms.
  wire::FrontierSet frontiers{self, time_s, agent.RealFrontiers(), {}};
  if (agent.explorer().trace()) frontiers.virtual_frontiers = agent.explorer().trace()->virtual_frontiers();
  wire::ToWire(frontiers, [&](const rendezvous_msg_FrontierArray& sample) {
    frontier_writer.Write(sample, wire::PayloadBytes(sample));
  });
}

}  // namespace

double JoinTimeout_s(int robots) {
  constexpr double kSmallTeam_s = 15.0, kHandshakeTimeout_s = 100.0;
  constexpr int kSmallTeam = 16;
  const auto pairs = [](int agents) { return agents * (agents + 1) / 2.0; };  // With the simulator.
  return std::clamp(kSmallTeam_s * pairs(robots) / pairs(kSmallTeam), kSmallTeam_s, kHandshakeTimeout_s);
}

int RunAgentProcess(const AgentOptions& options) {
  EndWithParent();
  if (options.nice > 0) {  // This thread's, and so that of every thread it starts.
    errno = 0;
    const int niceness = getpriority(PRIO_PROCESS, 0);
    if (errno == 0) setpriority(PRIO_PROCESS, 0, niceness + options.nice);
  }
  const RunConfig config = LoadRunConfig(options.config_path, options.overrides);
  if (options.id < 0 || options.id >= config.robots) {
    throw InputError("--id: value " + std::to_string(options.id) + " is not a robot of " + options.config_path +
                     " (robots = " + std::to_string(config.robots) + ")");
  }
  const int self = options.id;
  const double join_timeout_s = options.join_timeout_s.value_or(JoinTimeout_s(config.robots));
  const std::string& prefix = options.address.prefix;
  const pid_t parent = getppid();
  const std::string name = "agent " + std::to_string(self);

  // What no sample of this run can contradict; only the building's size is
  // read, to bound what teammates may send.
  const TeamDecoding decoding = DecodingFor(config, LoadRosMap(ResolveMapPath(config)).limits());
  const wire::TeamBounds& bounds = decoding.bounds;

  const dds::SecurityFiles security = dds::SecurityFilesIn(options.address.credentials, dds::AgentRole(self));
  dds::Participant participant(options.address.domain, options.address.credentials.empty() ? nullptr : &security);
  namespace topics = dds::topics;
  auto odometry = dds::OpenReader(participant, topics::kOdometry, prefix, self);
  auto sensor_scan = dds::OpenReader(participant, topics::kSensorScan, prefix, self);
  auto link_state = dds::OpenReader(participant, topics::kLinkState, prefix);
  auto run_status = dds::OpenReader(participant, topics::kRunStatus, prefix);
  auto clock = dds::OpenReader(participant, topics::kClock, prefix);
  auto command_writer = dds::OpenWriter(participant, topics::kCommand, prefix, self);
  auto election_writer = dds::OpenWriter(participant, topics::kElection, prefix, self);
  auto plan_writer = dds::OpenWriter(participant, topics::kPlan, prefix, self);
  auto frontier_writer = dds::OpenWriter(participant, topics::kFrontiers, prefix, self);
  std::unique_ptr<dds::Writer<rendezvous_msg_OccupancyGrid>> view_writer;
  if (options.views) view_writer = dds::OpenWriter(participant, topics::kMapView, prefix, self);
  MapLane lane;
  DdsTeamRadio radio(participant, prefix, self, lane);
  radio.other_bytes = [&]() {
    return command_writer->bytes() + election_writer->bytes() + plan_writer->bytes() + frontier_writer->bytes() +
           (view_writer ? view_writer->bytes() : 0);
  };
  ThreadedMerges merges(lane);
  AgentNode node(self, TeamAgentOptionsFor(config), radio, merges, nullptr, nullptr, AgentSchedules(config)[self]);
  TeamAgent& agent = node.agent();  // Election side only, from the election thread.
  dds::RejectionLog rejections(name);
  ClusterReaders mates(participant, prefix, decoding, rejections);
  // Until the run starts: the agent says it is there only once DDS has
  // joined it to the simulator and every teammate.
  auto roll_call = std::make_unique<RollCall>(participant, prefix, self, config.robots, run_status->get());
  Clock::time_point last_joined = Clock::now();  // When DDS last joined it to someone.
  size_t unjoined = config.robots;                // The simulator and the mates, until heard.
  bool said_joined = false;                       // On --joined-fd.

  dds::Entity waitset(dds::Check(dds_create_waitset(participant.get()), "create waitset"));
  dds::Check(dds_set_status_mask(odometry->get(), DDS_DATA_AVAILABLE_STATUS), "status mask");
  dds::Check(dds_waitset_attach(waitset.get(), odometry->get(), 0), "attach waitset");

  // The election thread: heartbeats and votes, timed by the simulator's clock.
  std::atomic<double> latest_clock_s{-1.0}, requested_speed{1.0};
  double clock_s = -1.0;
  Worker election_thread;
  election_thread.Start(name + ": election thread", 0, [&]() {
    clock->TakeEach([&](const rendezvous_msg_Clock& sample) {
      try {
        const double time_s = decoding.Snap(wire::FromTime(sample.sim_time));
        wire::CheckClock(time_s, clock_s, bounds);
        clock_s = std::max(clock_s, time_s);
        latest_clock_s = clock_s;
        if (std::isfinite(sample.requested_real_time_factor) && sample.requested_real_time_factor > 0.0) {
          requested_speed = sample.requested_real_time_factor;
        }
      } catch (const std::exception& error) {
        rejections.Drop(clock->topic(), error.what());
      }
    });
    if (clock_s >= 0.0) {
      mates.TakeElections([&](const ElectionMessage& message) { agent.OnElection(message, clock_s); });
      for (const ElectionMessage& message : agent.TickElection(clock_s)) {
        wire::ToWire(message, clock_s, [&](const rendezvous_msg_Election& sample) {
          election_writer->Write(sample, wire::PayloadBytes(sample));
        });
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  });
  // The map thread: below the control thread, which must not wait for a core.
  Worker map_thread;
  map_thread.Start(name + ": map thread", 10, [&]() {
    RunMapLane(lane, radio, mates);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  });

  // The view thread (--views): compresses and sends the copies of the map
  // the control thread leaves, below the control thread.
  std::mutex view_mutex;
  std::shared_ptr<const MapSnapshot> view_pending;
  Worker view_thread;
  if (view_writer) {
    view_thread.Start(name + ": view thread", 10, [&]() {
      std::shared_ptr<const MapSnapshot> view;
      {
        std::lock_guard<std::mutex> lock(view_mutex);
        view.swap(view_pending);
      }
      if (view) {
        wire::MapToWire(*view, [&](const rendezvous_msg_OccupancyGrid& grid) {
          view_writer->Write(grid, wire::PayloadBytes(grid));
        });
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    });
  }
  std::optional<double> view_sent_s;
  int view_known_cells = -1;

  double time_s = 0.0;
  bool running = false;
  std::optional<Clock::time_point> last_odometry;
  Clock::time_point next_starting_status = Clock::now();
  std::optional<Point2> published_goal;
  for (;;) {
    dds::Check(dds_waitset_wait(waitset.get(), nullptr, 0, DDS_MSECS(100)), "wait");
    const Clock::time_point woken = Clock::now();
    bool ended = false;
    run_status->TakeEach([&](const rendezvous_msg_RunStatus& sample) {
      running |= sample.state == rendezvous_msg_RUNNING;
      ended |= sample.state == rendezvous_msg_ENDED;
    });
    if (ended) return 0;
    if (running) roll_call.reset();
    if (election_thread.failed || map_thread.failed || view_thread.failed) return 1;
    if (getppid() != parent) {
      std::fprintf(stderr, "%s: the launcher is gone; stopping\n", name.c_str());
      return 1;
    }
    if (last_odometry && Clock::now() - *last_odometry > std::chrono::seconds(30)) {
      std::fprintf(stderr, "%s: no odometry for 30 s; the simulator is gone\n", name.c_str());
      return 1;
    }

    // Link state first, so the readers match the cluster.
    TakeChecked(*link_state, decoding, rejections, [&](const LinkState& state) {
      wire::CheckTeam(state, bounds);
      wire::CheckStamp(state.time_s, latest_clock_s, bounds, "link state time_s");
      node.OnLinkState(state);
    });
    mates.Follow(node.cluster_mates());
    for (const int peer : mates.NewlyDeaf(kDeafAfter_s)) {
      std::fprintf(stderr, "%s: robot %d is in its cluster but DDS has not matched robot %d's writers in %.0f s\n",
                   name.c_str(), peer, peer, kDeafAfter_s);
    }
    mates.TakeMessages([&](TeamMessage message) { node.OnPeerMessage(std::move(message)); });
    std::vector<std::shared_ptr<const MapSnapshot>> arrived;
    {
      std::lock_guard<std::mutex> lock(lane.mutex);
      arrived.swap(lane.arrived);
    }
    for (auto& snapshot : arrived) node.OnPeerMessage(std::move(snapshot));

    // Own sensors.
    TakeChecked(*sensor_scan, decoding, rejections, [&](const StampedScan& scan) {
      if (scan.robot_id == self) node.OnScan(scan);
    });
    std::optional<StampedPose> pose;
    TakeChecked(*odometry, decoding, rejections, [&](const StampedPose& received) {
      wire::CheckStamp(received.time_s, latest_clock_s, bounds, "odometry time_s");
      if (received.robot_id == self && received.time_s >= time_s) pose = received;
    });
    if (!pose) {
      if (running) continue;
      if (unjoined > 0) {
        const std::vector<std::string> unheard = roll_call->Unheard();
        if (unheard.size() < unjoined) last_joined = Clock::now();
        unjoined = unheard.size();
        if (options.joined_fd >= 0 && !said_joined && roll_call->HearsAllBefore()) {
          const char id = static_cast<char>(self);
          said_joined = true;
          if (write(options.joined_fd, &id, 1) != 1) std::fprintf(stderr, "%s: could not write --joined-fd\n", name.c_str());
          close(options.joined_fd);
        }
        if (unjoined > 0 && Clock::now() - last_joined > std::chrono::duration<double>(join_timeout_s)) {
          std::string names;
          for (const std::string& who : unheard) names += (names.empty() ? "" : ", ") + who;
          std::fprintf(stderr, "%s: DDS joined it to no one in %.0f s and not yet to %s; exiting to be started again\n",
                       name.c_str(), join_timeout_s, names.c_str());
          return kExitNotJoined;
        }
      }
      // Until the run starts, say that this agent is there.
      if (unjoined == 0 && Clock::now() >= next_starting_status) {
        next_starting_status = Clock::now() + std::chrono::milliseconds(250);
        radio.Send(node.Status(time_s));
      }
      continue;
    }
    last_odometry = Clock::now();
    time_s = pose->time_s;

    // Answered at every odometry sample (a lockstep simulator waits for it);
    // the node steps when its schedule says so and holds its command between.
    const VelocityCommand command = node.Tick(time_s, pose->pose);
    wire::ToWire(wire::StampedCommand{self, time_s, command}, [&](const rendezvous_msg_TwistStamped& sample) {
      command_writer->Write(sample, wire::PayloadBytes(sample));
    });
    // What this step kept the loop from the next, at the simulator's pace.
    struct RecordStall {
      AgentNode& node;
      Clock::time_point woken;
      double speed;
      ~RecordStall() { node.RecordStall(std::chrono::duration<double>(Clock::now() - woken).count() * speed); }
    } record_stall{node, woken, requested_speed};
    if (node.busy()) continue;
    const std::optional<Point2>& goal = agent.explorer().goal();
    if (goal != published_goal && agent.state() == AgentState::kExploring) {
      published_goal = goal;
      PublishPlan(agent, self, time_s, *plan_writer, *frontier_writer);
    }
    const OccupancyMap& own_map = agent.explorer().map();
    if (view_writer && own_map.known_cell_count() != view_known_cells &&
        (!view_sent_s || time_s >= *view_sent_s + topics::kMapViewPeriod_s)) {
      auto view = std::make_shared<MapSnapshot>(MapSnapshot{self, time_s, 0, own_map, std::nullopt});
      std::lock_guard<std::mutex> lock(view_mutex);
      view_pending = std::move(view);
      view_sent_s = time_s;
      view_known_cells = own_map.known_cell_count();
    }
  }
}

}  // namespace rendezvous
