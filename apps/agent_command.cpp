// `rendezvous agent --id N`: one robot's process. The agent loop
// (agent/agent_node.h, the one batch mode runs) is driven by this process's
// control thread, woken by its odometry; DDS is only the edge:
//  - partition "<prefix>/sim": its odometry and scans in, cmd_vel out, the
//    link state and run status in;
//  - partition "<prefix>/robot_N": what it says to its cluster (pose, scans
//    while following, election, map and trace snapshots, status, plan);
//  - for each robot of its current cluster, readers in that robot's
//    partition, created and deleted as the link state changes (partitions
//    cannot change in place in Cyclone 0.10), so nothing is heard from a
//    robot outside the cluster.
// Two threads beside it: the election's, timed by the simulator's clock, and
// the map thread, which encodes this robot's snapshots, decodes teammates'
// and runs the node's merges (ThreadedMerges), so the control thread never
// waits on a map: it coasts while a merge is under way.
#include <sys/resource.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "agent/agent_node.h"
#include "apps/commands.h"
#include "common/input_error.h"
#include "rendezvous.h"
#include "simulator/map_io.h"
#include "simulator/run_config.h"
#include "simulator/team.h"
#include "transport/dds_security.h"
#include "transport/topics.h"
#include "transport/rejection_log.h"
#include "transport/wire.h"

namespace rendezvous {
namespace {

using Clock = std::chrono::steady_clock;
template <typename Sample>
using ReaderPtr = std::unique_ptr<dds::Reader<Sample>>;
template <typename Sample>
using WriterPtr = std::unique_ptr<dds::Writer<Sample>>;

template <typename Sample>
ReaderPtr<Sample> MakeReader(dds::Participant& participant, const std::string& topic,
                             const dds_topic_descriptor_t* descriptor, const std::string& partition,
                             const dds::QosSettings& qos) {
  return std::make_unique<dds::Reader<Sample>>(participant, topic, descriptor, partition, qos);
}
template <typename Sample>
WriterPtr<Sample> MakeWriter(dds::Participant& participant, const std::string& topic,
                             const dds_topic_descriptor_t* descriptor, const std::string& partition,
                             const dds::QosSettings& qos) {
  return std::make_unique<dds::Writer<Sample>>(participant, topic, descriptor, partition, qos);
}

// Takes every sample of `reader`, decodes it and hands the value to
// `handle`; a sample that does not decode (WireError, or too large to hold)
// is dropped and reported to `warn`.
template <typename Sample, typename Decode, typename Handle, typename Warn>
void TakeDecoded(dds::Reader<Sample>& reader, const Decode& decode, const Handle& handle, const Warn& warn) {
  reader.TakeEach([&](const Sample& sample) {
    try {
      handle(decode(sample));
    } catch (const std::exception& error) {
      warn(reader.topic(), error.what());
    }
  });
}

const auto kFromWire = [](const auto& sample) { return wire::FromWire(sample); };

// Readers on one teammate's partition, alive while it is in the cluster:
// the control and election threads' ...
struct PeerReaders {
  ReaderPtr<rendezvous_msg_Election> election;
  ReaderPtr<rendezvous_msg_PoseStamped> pose;
  ReaderPtr<rendezvous_msg_LaserScan> scan;
  ReaderPtr<rendezvous_msg_AgentStatus> status;
};
// ... and the map thread's.
struct SnapshotReaders {
  ReaderPtr<rendezvous_msg_OccupancyGrid> map;
  ReaderPtr<rendezvous_msg_ExplorationTrace> trace;
  std::optional<wire::ReceivedMap> received_map;
  std::optional<wire::ReceivedTrace> received_trace;
};

// What passes between the control thread and the map thread.
struct MapLane {
  std::mutex mutex;
  std::vector<std::shared_ptr<const MapSnapshot>> outgoing;  // To encode and send.
  std::vector<std::shared_ptr<const MapSnapshot>> arrived;   // Decoded, for the node.
  TeamAgent* merge = nullptr;                                // To run RunMerges on.
  std::atomic<bool> merge_done{true};
};

// The node's merges, on the map thread.
class ThreadedMerges final : public MergeRunner {
 public:
  explicit ThreadedMerges(MapLane& lane) : lane_(lane) {}
  void Start(TeamAgent& agent, double) override {
    std::lock_guard<std::mutex> lock(lane_.mutex);
    lane_.merge_done = false;
    lane_.merge = &agent;
  }
  bool Done(double) override { return lane_.merge_done; }

 private:
  MapLane& lane_;
};

// The node's radio: its own partition's writers; snapshots go out from the map thread.
class DdsRadio final : public AgentRadio {
 public:
  DdsRadio(dds::Participant& participant, const std::string& partition, int self, MapLane& lane)
      : lane_(lane),
        pose_(participant, wire::RobotTopic(self, "pose"), &rendezvous_msg_PoseStamped_desc, partition, dds::kStreamQos),
        scan_(participant, wire::RobotTopic(self, "scan"), &rendezvous_msg_LaserScan_desc, partition, dds::kScanQos),
        status_(participant, wire::RobotTopic(self, "status"), &rendezvous_msg_AgentStatus_desc, partition,
                dds::kStreamQos),
        map_(participant, wire::RobotTopic(self, "map"), &rendezvous_msg_OccupancyGrid_desc, partition,
             dds::kLatchedQos),
        trace_(participant, wire::RobotTopic(self, "trace"), &rendezvous_msg_ExplorationTrace_desc, partition,
               dds::kLatchedQos) {}

  void SendPose(const StampedPose& pose) override {
    wire::ToWire(pose, [&](const rendezvous_msg_PoseStamped& sample) { pose_.Write(sample, sizeof(sample)); });
  }
  void SendScan(const StampedScan& scan) override {
    wire::ToWire(scan, [&](const rendezvous_msg_LaserScan& sample) {
      scan_.Write(sample, sizeof(sample) + sample.ranges._length * sizeof(float));
    });
  }
  void SendStatus(const AgentStatus& status) override {
    wire::ToWire(status, [&](const rendezvous_msg_AgentStatus& sample) { status_.Write(sample, sizeof(sample)); });
  }
  void SendSnapshot(std::shared_ptr<const MapSnapshot> snapshot) override {
    std::lock_guard<std::mutex> lock(lane_.mutex);
    lane_.outgoing.push_back(std::move(snapshot));
  }
  // On the map thread.
  void Publish(const MapSnapshot& snapshot) {
    wire::MapToWire(snapshot, [&](const rendezvous_msg_OccupancyGrid& grid) {
      map_.Write(grid, sizeof(grid) + grid.data._length);
    });
    wire::TraceToWire(snapshot, [&](const rendezvous_msg_ExplorationTrace& trace) {
      std::size_t size = sizeof(trace) + trace.poses._length * sizeof(rendezvous_msg_TracePose);
      for (std::uint32_t i = 0; i < trace.virtual_frontiers._length; ++i) {
        size += trace.virtual_frontiers._buffer[i].cells._length * sizeof(rendezvous_msg_Cell);
      }
      trace_.Write(trace, size);
    });
  }
  // Besides these writers' (bytes_sent adds them).
  std::function<std::uint64_t()> other_bytes;
  std::uint64_t bytes_sent() const override {
    return pose_.bytes() + scan_.bytes() + status_.bytes() + map_.bytes() + trace_.bytes() +
           (other_bytes ? other_bytes() : 0);
  }

 private:
  MapLane& lane_;
  dds::Writer<rendezvous_msg_PoseStamped> pose_;
  dds::Writer<rendezvous_msg_LaserScan> scan_;
  dds::Writer<rendezvous_msg_AgentStatus> status_;
  dds::Writer<rendezvous_msg_OccupancyGrid> map_;
  dds::Writer<rendezvous_msg_ExplorationTrace> trace_;
};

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

}  // namespace

int AgentCommand(const AgentOptions& options) {
  EndWithParent();
  const RunConfig config = LoadRunConfig(options.config_path, options.overrides);
  if (options.id < 0 || options.id >= config.robots) {
    throw InputError("--id: value " + std::to_string(options.id) + " is not a robot of " + options.config_path +
                     " (robots = " + std::to_string(config.robots) + ")");
  }
  const int self = options.id;
  // Only its size, to bound what teammates may send (wire::TeamBounds).
  const GridLimits building = LoadRosMap(ResolveMapPath(config)).limits();
  const double building_diagonal_m = std::hypot(building.width, building.height) * building.resolution;
  const std::string& prefix = options.address.prefix;
  const pid_t parent = getppid();
  const std::string name = "agent " + std::to_string(self);

  const dds::SecurityFiles security = dds::SecurityFilesIn(options.address.credentials, dds::AgentRole(self));
  dds::Participant participant(options.address.domain, options.address.credentials.empty() ? nullptr : &security);
  const std::string sim = wire::SimPartition(prefix), own = wire::RobotPartition(prefix, self);
  auto odometry = MakeReader<rendezvous_msg_PoseStamped>(participant, wire::RobotTopic(self, "odom"),
                                                         &rendezvous_msg_PoseStamped_desc, sim, dds::kStreamQos);
  auto sensor_scan = MakeReader<rendezvous_msg_LaserScan>(participant, wire::RobotTopic(self, "scan"),
                                                          &rendezvous_msg_LaserScan_desc, sim, dds::kScanQos);
  auto link_state = MakeReader<rendezvous_msg_LinkState>(participant, "link_state", &rendezvous_msg_LinkState_desc, sim,
                                                         dds::kLatchedQos);
  auto run_status = MakeReader<rendezvous_msg_RunStatus>(participant, "run_status", &rendezvous_msg_RunStatus_desc, sim,
                                                         dds::kLatchedQos);
  auto clock = MakeReader<rendezvous_msg_Clock>(participant, "clock", &rendezvous_msg_Clock_desc, sim, dds::kStreamQos);
  auto command_writer = MakeWriter<rendezvous_msg_TwistStamped>(participant, wire::RobotTopic(self, "cmd_vel"),
                                                                &rendezvous_msg_TwistStamped_desc, sim, dds::kStreamQos);
  auto election_writer = MakeWriter<rendezvous_msg_Election>(participant, wire::RobotTopic(self, "election"),
                                                             &rendezvous_msg_Election_desc, own, dds::kElectionQos);
  auto plan_writer = MakeWriter<rendezvous_msg_Path>(participant, wire::RobotTopic(self, "plan"),
                                                     &rendezvous_msg_Path_desc, own, dds::kLatchedQos);
  auto frontier_writer = MakeWriter<rendezvous_msg_FrontierArray>(
      participant, wire::RobotTopic(self, "frontiers"), &rendezvous_msg_FrontierArray_desc, own, dds::kLatchedQos);
  MapLane lane;
  DdsRadio radio(participant, own, self, lane);
  radio.other_bytes = [&]() {
    return command_writer->bytes() + election_writer->bytes() + plan_writer->bytes() + frontier_writer->bytes();
  };
  ThreadedMerges merges(lane);
  AgentNode node(self, TeamAgentOptionsFor(config), radio, merges);
  TeamAgent& agent = node.agent();  // Election side only, from the election thread.
  dds::RejectionLog rejections(name);
  const auto warn = [&rejections](const std::string& topic, const char* what) { rejections.Drop(topic, what); };

  dds::Entity waitset(dds::Check(dds_create_waitset(participant.get()), "create waitset"));
  dds::Check(dds_set_status_mask(odometry->get(), DDS_DATA_AVAILABLE_STATUS), "status mask");
  dds::Check(dds_waitset_attach(waitset.get(), odometry->get(), 0), "attach waitset");

  std::map<int, PeerReaders> peers;
  std::mutex peers_mutex;  // The election thread takes from peers' election readers.
  std::map<int, SnapshotReaders> snapshot_peers;
  std::mutex snapshot_mutex;  // The map thread takes from these.
  const auto sync_peers = [&]() {
    std::scoped_lock lock(peers_mutex, snapshot_mutex);
    const std::vector<int>& mates = node.cluster_mates();
    const auto gone = [&mates](int peer) { return std::find(mates.begin(), mates.end(), peer) == mates.end(); };
    for (auto it = peers.begin(); it != peers.end();) it = gone(it->first) ? peers.erase(it) : ++it;
    for (auto it = snapshot_peers.begin(); it != snapshot_peers.end();) {
      it = gone(it->first) ? snapshot_peers.erase(it) : ++it;
    }
    for (const int peer : mates) {
      if (peers.count(peer)) continue;
      const std::string partition = wire::RobotPartition(prefix, peer);
      PeerReaders readers;
      readers.election = MakeReader<rendezvous_msg_Election>(participant, wire::RobotTopic(peer, "election"),
                                                             &rendezvous_msg_Election_desc, partition, dds::kElectionQos);
      readers.pose = MakeReader<rendezvous_msg_PoseStamped>(participant, wire::RobotTopic(peer, "pose"),
                                                            &rendezvous_msg_PoseStamped_desc, partition, dds::kStreamQos);
      readers.scan = MakeReader<rendezvous_msg_LaserScan>(participant, wire::RobotTopic(peer, "scan"),
                                                          &rendezvous_msg_LaserScan_desc, partition, dds::kScanQos);
      readers.status = MakeReader<rendezvous_msg_AgentStatus>(participant, wire::RobotTopic(peer, "status"),
                                                              &rendezvous_msg_AgentStatus_desc, partition, dds::kStreamQos);
      peers.emplace(peer, std::move(readers));
      SnapshotReaders snapshot;
      snapshot.map = MakeReader<rendezvous_msg_OccupancyGrid>(participant, wire::RobotTopic(peer, "map"),
                                                              &rendezvous_msg_OccupancyGrid_desc, partition, dds::kLatchedQos);
      snapshot.trace = MakeReader<rendezvous_msg_ExplorationTrace>(
          participant, wire::RobotTopic(peer, "trace"), &rendezvous_msg_ExplorationTrace_desc, partition, dds::kLatchedQos);
      snapshot_peers.emplace(peer, std::move(snapshot));
    }
  };

  // What no sample of this run can contradict; the last clock accepted.
  wire::TeamBounds bounds{config.robots, config.time_limit_s};
  bounds.max_map_cells = wire::MaxMapCells(building_diagonal_m, config.lidar.range_m, config.exploration.mapping.resolution_m);
  std::atomic<double> latest_clock_s{-1.0}, requested_speed{1.0};

  // The election thread: heartbeats and votes, timed by the simulator's clock.
  double clock_s = -1.0;
  Worker election_thread;
  election_thread.Start(name + ": election thread", 0, [&]() {
    clock->TakeEach([&](const rendezvous_msg_Clock& sample) {
      try {
        const double time_s = wire::FromTime(sample.sim_time);
        wire::CheckClock(time_s, clock_s, bounds);
        clock_s = std::max(clock_s, time_s);
        latest_clock_s = clock_s;
        if (std::isfinite(sample.requested_real_time_factor) && sample.requested_real_time_factor > 0.0) {
          requested_speed = sample.requested_real_time_factor;
        }
      } catch (const std::exception& error) {
        warn(clock->topic(), error.what());
      }
    });
    if (clock_s >= 0.0) {
      {
        std::lock_guard<std::mutex> lock(peers_mutex);
        for (auto& [peer, readers] : peers) {
          const int id = peer;
          TakeDecoded(*readers.election, kFromWire, [&](const ElectionMessage& message) {
            if (message.sender == id) agent.OnElection(message, clock_s);
          }, warn);
        }
      }
      for (const ElectionMessage& message : agent.TickElection(clock_s)) {
        wire::ToWire(message, clock_s, [&](const rendezvous_msg_Election& sample) {
          election_writer->Write(sample, sizeof(sample));
        });
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  });

  // The map thread: this robot's snapshots out, teammates' in, and merges;
  // below the control thread, which must not wait for a core.
  Worker map_thread;
  map_thread.Start(name + ": map thread", 10, [&]() {
    std::vector<std::shared_ptr<const MapSnapshot>> outgoing;
    TeamAgent* merge = nullptr;
    {
      std::lock_guard<std::mutex> lock(lane.mutex);
      outgoing.swap(lane.outgoing);
      std::swap(merge, lane.merge);
    }
    for (const auto& snapshot : outgoing) radio.Publish(*snapshot);
    if (merge) {
      merge->RunMerges();
      lane.merge_done = true;
    }
    std::vector<std::shared_ptr<const MapSnapshot>> arrived;
    {
      std::lock_guard<std::mutex> lock(snapshot_mutex);
      for (auto& [peer, readers] : snapshot_peers) {
        const int id = peer;
        TakeDecoded(*readers.map,
                    [&](const rendezvous_msg_OccupancyGrid& sample) {
                      wire::CheckMapSize(sample, bounds);
                      return wire::MapFromWire(sample, config.exploration.mapping);
                    },
                    [&](wire::ReceivedMap received) {
                      if (received.robot_id != id) return;
                      readers.received_map.reset();
                      readers.received_map.emplace(std::move(received));
                    },
                    warn);
        TakeDecoded(*readers.trace,
                    [&](const rendezvous_msg_ExplorationTrace& sample) {
                      return wire::TraceFromWire(sample, config.exploration.mapping, config.exploration.trace);
                    },
                    [&](wire::ReceivedTrace received) {
                      if (received.robot_id != id) return;
                      readers.received_trace.reset();
                      readers.received_trace.emplace(std::move(received));
                    },
                    warn);
        // A snapshot is whole once map and trace of one epoch are here.
        if (readers.received_map && readers.received_trace &&
            readers.received_map->epoch == readers.received_trace->epoch) {
          arrived.push_back(std::make_shared<const MapSnapshot>(
              MapSnapshot{id, readers.received_map->time_s, readers.received_map->epoch,
                          std::move(readers.received_map->map), std::move(readers.received_trace->trace)}));
          readers.received_map.reset();
          readers.received_trace.reset();
        }
      }
    }
    if (!arrived.empty()) {
      std::lock_guard<std::mutex> lock(lane.mutex);
      for (auto& snapshot : arrived) lane.arrived.push_back(std::move(snapshot));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  });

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
    if (election_thread.failed || map_thread.failed) return 1;
    if (getppid() != parent) {
      std::fprintf(stderr, "%s: the launcher is gone; stopping\n", name.c_str());
      return 1;
    }
    if (last_odometry && Clock::now() - *last_odometry > std::chrono::seconds(30)) {
      std::fprintf(stderr, "%s: no odometry for 30 s; the simulator is gone\n", name.c_str());
      return 1;
    }

    // The radio: link state first, so readers match the cluster.
    link_state->TakeEach([&](const rendezvous_msg_LinkState& sample) {
      try {
        const LinkState state = wire::FromWire(sample);
        wire::CheckTeam(state, bounds);
        wire::CheckStamp(state.time_s, latest_clock_s, bounds, "link state time_s");
        node.OnLinkState(state);
      } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
        warn("link_state", error.what());
      }
    });
    sync_peers();
    {
      std::lock_guard<std::mutex> lock(peers_mutex);
      for (auto& [peer, readers] : peers) {
        const int id = peer;
        TakeDecoded(*readers.pose, kFromWire, [&](const StampedPose& pose) {
          if (pose.robot_id == id) node.OnPeerPose(pose);
        }, warn);
        TakeDecoded(*readers.scan, kFromWire, [&](const StampedScan& scan) {
          if (scan.robot_id == id) node.OnPeerScan(scan);
        }, warn);
        TakeDecoded(*readers.status, kFromWire, [&](const AgentStatus& status) {
          wire::CheckTeam(status, bounds);
          if (status.robot_id == id) node.OnPeerStatus(status);
        }, warn);
      }
    }
    std::vector<std::shared_ptr<const MapSnapshot>> arrived;
    {
      std::lock_guard<std::mutex> lock(lane.mutex);
      arrived.swap(lane.arrived);
    }
    for (auto& snapshot : arrived) node.OnPeerSnapshot(std::move(snapshot));

    // Own sensors.
    sensor_scan->TakeEach([&](const rendezvous_msg_LaserScan& sample) {
      try {
        const StampedScan scan = wire::FromWire(sample);
        if (scan.robot_id == self) node.OnScan(scan);
      } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
        warn(sensor_scan->topic(), error.what());
      }
    });
    std::optional<StampedPose> pose;
    odometry->TakeEach([&](const rendezvous_msg_PoseStamped& sample) {
      try {
        const StampedPose received = wire::FromWire(sample);
        wire::CheckStamp(received.time_s, latest_clock_s, bounds, "odometry time_s");
        if (received.robot_id == self && received.time_s >= time_s) pose = received;
      } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
        warn(odometry->topic(), error.what());
      }
    });
    if (!pose) {
      // Until the run starts, say that this agent is there.
      if (!running && Clock::now() >= next_starting_status) {
        next_starting_status = Clock::now() + std::chrono::milliseconds(250);
        radio.SendStatus(node.Status(time_s));
      }
      continue;
    }
    last_odometry = Clock::now();
    time_s = pose->time_s;

    const VelocityCommand command = node.Step(time_s, pose->pose);
    wire::ToWire(wire::StampedCommand{self, time_s, command}, [&](const rendezvous_msg_TwistStamped& sample) {
      command_writer->Write(sample, sizeof(sample));
    });
    // What this step kept the loop from the next, at the simulator's pace.
    struct RecordStall {
      AgentNode& node;
      Clock::time_point woken;
      double speed;
      ~RecordStall() { node.RecordStall(std::chrono::duration<double>(Clock::now() - woken).count() * speed); }
    } record_stall{node, woken, requested_speed};
    if (node.busy()) continue;
    const std::optional<Point2>& goal = node.agent().explorer().goal();
    if (goal != published_goal && node.agent().state() == AgentState::kExploring) {
      published_goal = goal;
      wire::PathToWire(self, time_s, node.agent().explorer().path(), [&](const rendezvous_msg_Path& sample) {
        plan_writer->Write(sample, sizeof(sample) + sample.poses._length * sizeof(rendezvous_msg_PoseStamped));
      });
      // What it chose from, for tools (the extraction is the explorer's own, about 0.5 ms).
      wire::FrontierSet frontiers{self, time_s, node.agent().RealFrontiers(), {}};
      if (node.agent().explorer().trace()) frontiers.virtual_frontiers = node.agent().explorer().trace()->virtual_frontiers();
      wire::ToWire(frontiers, [&](const rendezvous_msg_FrontierArray& sample) {
        std::size_t size = sizeof(sample);
        for (std::uint32_t i = 0; i < sample.frontiers._length; ++i) {
          size += sample.frontiers._buffer[i].cells._length * sizeof(rendezvous_msg_Cell);
        }
        frontier_writer->Write(sample, size);
      });
    }
  }
}

}  // namespace rendezvous
