// `rendezvous agent --id N`: one robot's process. The agent core
// (agent/team_agent.h) runs in this process's own loop, woken by its
// odometry; DDS is only the edge:
//  - partition "<prefix>/sim": its odometry and scans in, cmd_vel out, the
//    link state and run status in;
//  - partition "<prefix>/robot_N": what it says to its cluster (pose, scans
//    while following, election, map and trace snapshots, status, plan);
//  - for each robot of its current cluster, readers in that robot's
//    partition, created and deleted as the link state changes (partitions
//    cannot change in place in Cyclone 0.10), so nothing is heard from a
//    robot outside the cluster.
// The election runs in a thread of its own, timed by the simulator's clock,
// so heartbeats and votes go on while the explorer merges a map (which can
// take a good part of a wall second on a large map).
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "agent/team_agent.h"
#include "apps/commands.h"
#include "common/input_error.h"
#include "rendezvous.h"
#include "simulator/map_io.h"
#include "simulator/run_config.h"
#include "simulator/team.h"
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

// Gaps between control steps, in bins of 10 ms of simulated time (a run's
// worth of steps without keeping each), for the maximum and a percentile.
class GapHistogram {
 public:
  void Add(double gap_s) {
    max_s_ = std::max(max_s_, gap_s);
    ++bins_[static_cast<long>(std::ceil(std::max(gap_s, 0.0) / kBin_s - 1e-9))];
    ++count_;
  }
  double max_s() const { return max_s_; }
  // The upper edge of the bin holding the `fraction` quantile (0 without gaps).
  double Percentile(double fraction) const {
    long seen = 0;
    for (const auto& [bin, count] : bins_) {
      seen += count;
      if (seen >= fraction * count_) return std::min(bin * kBin_s, max_s_);
    }
    return 0.0;
  }

 private:
  static constexpr double kBin_s = 0.01;
  std::map<long, long> bins_;
  long count_ = 0;
  double max_s_ = 0.0;
};

// Readers on one teammate's partition, alive while it is in the cluster.
struct PeerReaders {
  ReaderPtr<rendezvous_msg_Election> election;
  ReaderPtr<rendezvous_msg_PoseStamped> pose;
  ReaderPtr<rendezvous_msg_LaserScan> scan;
  ReaderPtr<rendezvous_msg_AgentStatus> status;
  ReaderPtr<rendezvous_msg_OccupancyGrid> map;
  ReaderPtr<rendezvous_msg_ExplorationTrace> trace;
  std::optional<wire::ReceivedMap> received_map;
  std::optional<wire::ReceivedTrace> received_trace;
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
  TeamAgent agent(self, TeamAgentOptionsFor(config));
  const pid_t parent = getppid();
  const std::string name = "agent " + std::to_string(self);

  dds::Participant participant(options.address.domain);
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
  auto pose_writer = MakeWriter<rendezvous_msg_PoseStamped>(participant, wire::RobotTopic(self, "pose"),
                                                            &rendezvous_msg_PoseStamped_desc, own, dds::kStreamQos);
  auto scan_writer = MakeWriter<rendezvous_msg_LaserScan>(participant, wire::RobotTopic(self, "scan"),
                                                          &rendezvous_msg_LaserScan_desc, own, dds::kScanQos);
  auto election_writer = MakeWriter<rendezvous_msg_Election>(participant, wire::RobotTopic(self, "election"),
                                                             &rendezvous_msg_Election_desc, own, dds::kElectionQos);
  auto map_writer = MakeWriter<rendezvous_msg_OccupancyGrid>(participant, wire::RobotTopic(self, "map"),
                                                             &rendezvous_msg_OccupancyGrid_desc, own, dds::kLatchedQos);
  auto trace_writer = MakeWriter<rendezvous_msg_ExplorationTrace>(
      participant, wire::RobotTopic(self, "trace"), &rendezvous_msg_ExplorationTrace_desc, own, dds::kLatchedQos);
  auto status_writer = MakeWriter<rendezvous_msg_AgentStatus>(participant, wire::RobotTopic(self, "status"),
                                                              &rendezvous_msg_AgentStatus_desc, own, dds::kStreamQos);
  auto plan_writer = MakeWriter<rendezvous_msg_Path>(participant, wire::RobotTopic(self, "plan"),
                                                     &rendezvous_msg_Path_desc, own, dds::kLatchedQos);
  auto frontier_writer = MakeWriter<rendezvous_msg_FrontierArray>(
      participant, wire::RobotTopic(self, "frontiers"), &rendezvous_msg_FrontierArray_desc, own, dds::kLatchedQos);
  const auto bytes_sent = [&]() {
    return command_writer->bytes() + pose_writer->bytes() + scan_writer->bytes() + election_writer->bytes() +
           map_writer->bytes() + trace_writer->bytes() + status_writer->bytes() + plan_writer->bytes() +
           frontier_writer->bytes();
  };
  dds::RejectionLog rejections(name);
  const auto warn = [&rejections](const std::string& topic, const char* what) { rejections.Drop(topic, what); };

  dds::Entity waitset(dds::Check(dds_create_waitset(participant.get()), "create waitset"));
  dds::Check(dds_set_status_mask(odometry->get(), DDS_DATA_AVAILABLE_STATUS), "status mask");
  dds::Check(dds_waitset_attach(waitset.get(), odometry->get(), 0), "attach waitset");

  std::map<int, PeerReaders> peers;
  std::mutex peers_mutex;  // The election thread takes from peers' election readers.
  const auto sync_peers = [&]() {
    std::lock_guard<std::mutex> lock(peers_mutex);
    const std::vector<int> mates = agent.ClusterMates();
    for (auto it = peers.begin(); it != peers.end();) {
      it = std::find(mates.begin(), mates.end(), it->first) == mates.end() ? peers.erase(it) : ++it;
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
      readers.map = MakeReader<rendezvous_msg_OccupancyGrid>(participant, wire::RobotTopic(peer, "map"),
                                                             &rendezvous_msg_OccupancyGrid_desc, partition, dds::kLatchedQos);
      readers.trace = MakeReader<rendezvous_msg_ExplorationTrace>(
          participant, wire::RobotTopic(peer, "trace"), &rendezvous_msg_ExplorationTrace_desc, partition, dds::kLatchedQos);
      peers.emplace(peer, std::move(readers));
    }
  };

  // The election thread. It also sends the status twice a simulated second
  // (the simulator takes silence for a crash), from the explorer's side as
  // last published into `status` and the election's side as it is now.
  std::atomic<bool> stop_radio{false}, radio_failed{false};
  // What no sample of this run can contradict; the last clock accepted.
  wire::TeamBounds bounds{config.robots, config.time_limit_s};
  bounds.max_map_cells = wire::MaxMapCells(building_diagonal_m, config.lidar.range_m, config.exploration.mapping.resolution_m);
  std::atomic<double> latest_clock_s{-1.0};
  std::mutex status_mutex;
  AgentStatus status = agent.Status(0.0, 0);
  std::thread radio([&]() {
    try {
      double clock_s = -1.0, next_status_s = 0.0;
      while (!stop_radio) {
        clock->TakeEach([&](const rendezvous_msg_Clock& sample) {
          try {
            const double time_s = wire::FromTime(sample.sim_time);
            wire::CheckClock(time_s, clock_s, bounds);
            clock_s = std::max(clock_s, time_s);
            latest_clock_s = clock_s;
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
          if (clock_s >= next_status_s) {
            next_status_s = clock_s + kStatusPeriod_s;
            AgentStatus now;
            {
              std::lock_guard<std::mutex> lock(status_mutex);
              now = status;
            }
            now.time_s = clock_s;
            now.leader = agent.leader().value_or(-1);
            now.term = agent.term();
            now.bytes_sent = bytes_sent();
            wire::ToWire(now, [&](const rendezvous_msg_AgentStatus& sample) { status_writer->Write(sample, sizeof(sample)); });
          }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    } catch (const std::exception& error) {
      std::fprintf(stderr, "%s: election thread: %s\n", name.c_str(), error.what());
      radio_failed = true;
    }
  });
  struct JoinOnExit {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~JoinOnExit() {
      stop = true;
      thread.join();
    }
  } join_radio{stop_radio, radio};

  double time_s = 0.0;
  bool running = false;
  std::optional<Clock::time_point> last_odometry;
  Clock::time_point next_starting_status = Clock::now();
  std::optional<Point2> published_goal;
  GapHistogram control_gaps;
  std::optional<double> last_step_s;
  for (;;) {
    dds::Check(dds_waitset_wait(waitset.get(), nullptr, 0, DDS_MSECS(100)), "wait");
    bool ended = false;
    run_status->TakeEach([&](const rendezvous_msg_RunStatus& sample) {
      running |= sample.state == rendezvous_msg_RUNNING;
      ended |= sample.state == rendezvous_msg_ENDED;
    });
    if (ended) return 0;
    if (radio_failed) return 1;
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
        if (const std::optional<MapSnapshot> snapshot = agent.OnLinkState(state)) {
          wire::MapToWire(*snapshot, [&](const rendezvous_msg_OccupancyGrid& grid) {
            map_writer->Write(grid, sizeof(grid) + grid.data._length);
          });
          wire::TraceToWire(*snapshot, [&](const rendezvous_msg_ExplorationTrace& trace) {
            std::size_t size = sizeof(trace) + trace.poses._length * sizeof(rendezvous_msg_TracePose);
            for (std::uint32_t i = 0; i < trace.virtual_frontiers._length; ++i) {
              size += trace.virtual_frontiers._buffer[i].cells._length * sizeof(rendezvous_msg_Cell);
            }
            trace_writer->Write(trace, size);
          });
        }
      } catch (const std::exception& error) {  // WireError, or a sample too large to hold.
        warn("link_state", error.what());
      }
    });
    sync_peers();

    // What the cluster said, taken under the lock and handled after it.
    std::vector<std::shared_ptr<const MapSnapshot>> snapshots;
    {
      std::lock_guard<std::mutex> lock(peers_mutex);
      for (auto& [peer, readers] : peers) {
        const int id = peer;
        TakeDecoded(*readers.pose, kFromWire, [&](const StampedPose& pose) {
          if (pose.robot_id == id) agent.OnPeerPose(pose);
        }, warn);
        TakeDecoded(*readers.scan, kFromWire, [&](const StampedScan& scan) {
          if (scan.robot_id == id) agent.OnPeerScan(scan);
        }, warn);
        TakeDecoded(*readers.status, kFromWire, [&](const AgentStatus& status) {
          wire::CheckTeam(status, bounds);
          if (status.robot_id == id) agent.OnPeerStatus(status);
        }, warn);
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
          snapshots.push_back(std::make_shared<const MapSnapshot>(
              MapSnapshot{id, readers.received_map->time_s, readers.received_map->epoch,
                          std::move(readers.received_map->map), std::move(readers.received_trace->trace)}));
          readers.received_map.reset();
          readers.received_trace.reset();
        }
      }
    }

    // Own sensors.
    sensor_scan->TakeEach([&](const rendezvous_msg_LaserScan& sample) {
      try {
        StampedScan scan = wire::FromWire(sample);
        if (scan.robot_id != self) return;
        agent.OnScan(scan);
        if (const std::optional<int> leader = agent.FollowedLeader()) {
          scan.following = *leader;
          wire::ToWire(scan, [&](const rendezvous_msg_LaserScan& out) {
            scan_writer->Write(out, sizeof(out) + out.ranges._length * sizeof(float));
          });
        }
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
        wire::ToWire(agent.Status(time_s, bytes_sent()), [&](const rendezvous_msg_AgentStatus& sample) {
          status_writer->Write(sample, sizeof(sample));
        });
      }
      for (auto& snapshot : snapshots) agent.OnPeerSnapshot(std::move(snapshot));
      continue;
    }
    last_odometry = Clock::now();
    time_s = pose->time_s;

    if (last_step_s) control_gaps.Add(time_s - *last_step_s);
    last_step_s = time_s;
    const VelocityCommand command = agent.Step(time_s, pose->pose);
    wire::ToWire(wire::StampedCommand{self, time_s, command}, [&](const rendezvous_msg_TwistStamped& sample) {
      command_writer->Write(sample, sizeof(sample));
    });
    wire::ToWire(StampedPose{self, time_s, pose->pose}, [&](const rendezvous_msg_PoseStamped& sample) {
      pose_writer->Write(sample, sizeof(sample));
    });
    const std::optional<Point2>& goal = agent.explorer().goal();
    if (goal != published_goal && agent.state() == AgentState::kExploring) {
      published_goal = goal;
      wire::PathToWire(self, time_s, agent.explorer().path(), [&](const rendezvous_msg_Path& sample) {
        plan_writer->Write(sample, sizeof(sample) + sample.poses._length * sizeof(rendezvous_msg_PoseStamped));
      });
      // What it chose from, for tools (the extraction is the explorer's own, about 0.5 ms).
      wire::FrontierSet frontiers{self, time_s, agent.RealFrontiers(), {}};
      if (agent.explorer().trace()) frontiers.virtual_frontiers = agent.explorer().trace()->virtual_frontiers();
      wire::ToWire(frontiers, [&](const rendezvous_msg_FrontierArray& sample) {
        std::size_t size = sizeof(sample);
        for (std::uint32_t i = 0; i < sample.frontiers._length; ++i) {
          size += sample.frontiers._buffer[i].cells._length * sizeof(rendezvous_msg_Cell);
        }
        frontier_writer->Write(sample, size);
      });
    }
    {
      std::lock_guard<std::mutex> lock(status_mutex);
      status = agent.Status(time_s, 0);
      status.control_gap_max_s = control_gaps.max_s();
      status.control_gap_p99_s = control_gaps.Percentile(0.99);
    }
    // Last, after this step's command went out: merges are the slow part.
    for (auto& snapshot : snapshots) agent.OnPeerSnapshot(std::move(snapshot));
  }
}

}  // namespace rendezvous
