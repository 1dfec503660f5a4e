// A test tool that joins a running deployment as an independent DDS
// participant (same loopback config, same domain and partition prefix):
//
//   dds_probe listen --domain D --prefix P --robots N --seconds S
//     Reads the link state and every robot's election messages. A robot that
//     names a leader, candidate or vote for a robot it has never shared a
//     cluster with has heard it through the radio model's walls: printed as
//     a violation. So is a link state whose epoch does not follow the last
//     one heard (two simulators in one partition). Samples that do not
//     decode (a rogue's) are counted apart. Prints one JSON line: samples,
//     link states, violations, malformed, and every robot a link state put
//     out of the world.
//     Exits 1 on a violation or when it saw no election traffic at all.
//
//   dds_probe rogue --domain D --prefix P --robot R --seconds S [--wait-for-clock 0]
//     Once the run's clock ticks (or at once), writes malformed samples as robot R (bad zlib map, oversized map,
//     unknown encoding, election from an impossible sender, NaN scan pose,
//     status naming an impossible leader)
//     and a link state naming robots that do not exist, every 0.1 s.
//
//   dds_probe ros2 --domain D --robots N --seconds S --out DIR
//     Subscribes, as a ROS 2 node would, to the ROS 2 view's topics in the
//     default partition of domain D (rt/map, rt/tf_static, rt/tf, rt/clock,
//     rt/robot_<i>/{scan,map,plan,frontiers}) and keeps each topic's first
//     and last sample as the raw CDR bytes that arrived: DIR/<n>.first.cdr,
//     DIR/<n>.last.cdr, and DIR/index.json {topic: {type, count, file}}.
//     Ends S seconds on, or 2 s after rt/clock fell silent.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <zlib.h>

#include <dds/ddsi/ddsi_serdata.h>

#include <fstream>
#include <memory>

#include "ros2.h"
#include "rendezvous.h"
#include "transport/topics.h"
#include "transport/wire.h"

namespace {

using namespace rendezvous;
using Clock = std::chrono::steady_clock;

struct Arguments {
  std::string mode, prefix, out;
  int domain = 0, robots = 0, robot = 0;
  double seconds = 10.0;
  bool wait_for_clock = true;  // Rogue: start writing once the run's clock ticks (0: at once).
};

Arguments Parse(int argc, char** argv) {
  Arguments arguments;
  if (argc < 2) throw std::runtime_error("usage: dds_probe listen|rogue --domain D --prefix P ...");
  arguments.mode = argv[1];
  for (int index = 2; index + 1 < argc; index += 2) {
    const std::string key = argv[index], value = argv[index + 1];
    if (key == "--domain") arguments.domain = std::stoi(value);
    else if (key == "--prefix") arguments.prefix = value;
    else if (key == "--robots") arguments.robots = std::stoi(value);
    else if (key == "--robot") arguments.robot = std::stoi(value);
    else if (key == "--seconds") arguments.seconds = std::stod(value);
    else if (key == "--wait-for-clock") arguments.wait_for_clock = value != "0";
    else if (key == "--out") arguments.out = value;
    else throw std::runtime_error("unknown option " + key);
  }
  if (arguments.prefix.empty() && arguments.mode != "ros2") throw std::runtime_error("--prefix is required");
  return arguments;
}

int Listen(const Arguments& arguments) {
  dds::Participant participant(arguments.domain);
  const int robots = arguments.robots;
  dds::Reader<rendezvous_msg_LinkState> links(participant, "link_state", &rendezvous_msg_LinkState_desc,
                                              dds::SimPartition(arguments.prefix), dds::kLatchedQos);
  std::vector<std::unique_ptr<dds::Reader<rendezvous_msg_Election>>> elections;
  for (int robot = 0; robot < robots; ++robot) {
    elections.push_back(std::make_unique<dds::Reader<rendezvous_msg_Election>>(
        participant, dds::RobotTopic(robot, "election"), &rendezvous_msg_Election_desc,
        dds::RobotPartition(arguments.prefix, robot), dds::kElectionQos));
  }
  // together[i][j]: i and j have shared a cluster in some link state seen.
  std::vector<std::vector<bool>> together(robots, std::vector<bool>(robots, false));
  for (int robot = 0; robot < robots; ++robot) together[robot][robot] = true;
  long samples = 0, states = 0, violations = 0, malformed = 0;
  std::uint32_t last_epoch = 0;
  std::set<int> out_of_world;  // Every robot a link state put out of the world.
  const Clock::time_point end = Clock::now() + std::chrono::milliseconds(static_cast<long>(arguments.seconds * 1000));
  while (Clock::now() < end) {
    links.TakeEach([&](const rendezvous_msg_LinkState& sample) {
      LinkState state;
      try {
        state = wire::FromWire(sample);
      } catch (const wire::WireError&) {  // A rogue's, say: not the run's.
        ++malformed;
        return;
      }
      ++states;
      if (state.epoch <= last_epoch) {
        ++violations;
        std::fprintf(stderr, "dds_probe: link state epoch %u after %u: another simulator in this partition\n",
                     state.epoch, last_epoch);
      }
      last_epoch = state.epoch;
      out_of_world.insert(state.out_of_world.begin(), state.out_of_world.end());
      for (int a = 0; a < robots && a < static_cast<int>(state.cluster_of.size()); ++a) {
        for (int b = 0; b < robots && b < static_cast<int>(state.cluster_of.size()); ++b) {
          if (state.cluster_of[a] == state.cluster_of[b]) together[a][b] = true;
        }
      }
    });
    for (int robot = 0; robot < robots; ++robot) {
      elections[robot]->TakeEach([&](const rendezvous_msg_Election& sample) {
        ElectionMessage message;
        try {
          message = wire::FromWire(sample);
        } catch (const wire::WireError&) {
          ++malformed;
          return;
        }
        ++samples;
        for (const int named : {message.leader, message.candidate}) {
          if (named < 0 || named >= robots || together[robot][named]) continue;
          ++violations;
          std::fprintf(stderr, "dds_probe: robot %d names robot %d (term %llu) without ever sharing a cluster\n",
                       robot, named, static_cast<unsigned long long>(message.term));
        }
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::string out_of_world_list;
  for (const int robot : out_of_world) out_of_world_list += (out_of_world_list.empty() ? "" : ", ") + std::to_string(robot);
  std::printf(
      "{\"election_samples\": %ld, \"link_states\": %ld, \"violations\": %ld, \"malformed\": %ld, "
      "\"out_of_world\": [%s]}\n",
      samples, states, violations, malformed, out_of_world_list.c_str());
  return violations == 0 && samples > 0 && states > 0 ? 0 : 1;
}

int Rogue(const Arguments& arguments) {
  dds::Participant participant(arguments.domain);
  if (arguments.wait_for_clock) {
    // Not before the run's clock ticks: a simulator refuses to start while
    // another participant writes a clock under its prefix, as this one will.
    dds::Reader<rendezvous_msg_Clock> clock(participant, "clock", &rendezvous_msg_Clock_desc,
                                            dds::SimPartition(arguments.prefix), dds::kStreamQos);
    const Clock::time_point give_up = Clock::now() + std::chrono::seconds(60);
    bool ticking = false;
    while (!ticking && Clock::now() < give_up) {
      clock.TakeEach([&](const rendezvous_msg_Clock&) { ticking = true; });
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (!ticking) throw std::runtime_error("no clock under this prefix within 60 s");
  }
  const int robot = arguments.robot;
  const std::string partition = dds::RobotPartition(arguments.prefix, robot);
  dds::Writer<rendezvous_msg_OccupancyGrid> maps(participant, dds::RobotTopic(robot, "map"),
                                                 &rendezvous_msg_OccupancyGrid_desc, partition, dds::kLatchedQos);
  dds::Writer<rendezvous_msg_Election> elections(participant, dds::RobotTopic(robot, "election"),
                                                 &rendezvous_msg_Election_desc, partition, dds::kElectionQos);
  dds::Writer<rendezvous_msg_LaserScan> scans(participant, dds::RobotTopic(robot, "scan"),
                                              &rendezvous_msg_LaserScan_desc, partition, dds::kScanQos);
  dds::Writer<rendezvous_msg_AgentStatus> statuses(participant, dds::RobotTopic(robot, "status"),
                                                   &rendezvous_msg_AgentStatus_desc, partition, dds::kStreamQos);
  dds::Writer<rendezvous_msg_LinkState> links(participant, "link_state", &rendezvous_msg_LinkState_desc,
                                              dds::SimPartition(arguments.prefix), dds::kLatchedQos);
  dds::Writer<rendezvous_msg_Clock> clocks(participant, "clock", &rendezvous_msg_Clock_desc,
                                           dds::SimPartition(arguments.prefix), dds::kStreamQos);
  dds::Writer<rendezvous_msg_PoseStamped> odometry(participant, dds::RobotTopic(robot, "odom"),
                                                   &rendezvous_msg_PoseStamped_desc,
                                                   dds::SimPartition(arguments.prefix), dds::kStreamQos);
  std::vector<std::uint8_t> garbage(4096, 0xAB);
  std::vector<std::uint8_t> bomb;
  {
    const std::vector<std::uint8_t> unknown(8192u * 8192u, 255);
    uLongf size = compressBound(static_cast<uLong>(unknown.size()));
    bomb.resize(size);
    compress(bomb.data(), &size, unknown.data(), static_cast<uLong>(unknown.size()));
    bomb.resize(size);
  }
  char zlib[] = "zlib", png[] = "png", frame[] = "";
  long written = 0;
  const Clock::time_point end = Clock::now() + std::chrono::milliseconds(static_cast<long>(arguments.seconds * 1000));
  while (Clock::now() < end) {
    rendezvous_msg_OccupancyGrid grid{};
    grid.robot_id = robot;
    grid.header.frame_id = frame;
    grid.info.resolution = 0.05f;
    grid.info.width = 100;
    grid.info.height = 100;
    grid.info.origin.orientation.w = 1.0;
    grid.epoch = 1000000;
    grid.encoding = zlib;
    grid.data = {static_cast<std::uint32_t>(garbage.size()), static_cast<std::uint32_t>(garbage.size()), garbage.data(), false};
    maps.Write(grid, garbage.size());  // Not zlib data.
    grid.info.width = grid.info.height = 100000;
    maps.Write(grid, garbage.size());  // Claims 10^10 cells.
    grid.info.width = grid.info.height = 64;
    grid.encoding = png;
    maps.Write(grid, garbage.size());  // Unknown encoding.
    // Last, as the latched reader keeps only the last: a zlib bomb, 8192 x 8192 unknown cells in about 64 KB.
    grid.encoding = zlib;
    grid.info.width = grid.info.height = 8192;
    grid.data = {static_cast<std::uint32_t>(bomb.size()), static_cast<std::uint32_t>(bomb.size()), bomb.data(), false};
    maps.Write(grid, bomb.size());

    rendezvous_msg_Election election{};
    // Cyclone refuses out-of-range enum values at write time, so the bad
    // fields here are the ones only the receiver can judge.
    election.sender = 4000;
    election.header.frame_id = frame;
    election.kind = rendezvous_msg_HEARTBEAT;
    election.leader_age_s = -1.0;
    elections.Write(election, sizeof(election));

    std::vector<float> ranges(360, 1.0f);
    rendezvous_msg_LaserScan scan{};
    scan.robot_id = robot;
    scan.header.frame_id = frame;
    scan.range_max = 10.0f;
    scan.angle_increment = 0.017f;
    scan.ranges = {360, 360, ranges.data(), false};
    scan.sensor_pose.position.x = std::nan("");
    scan.following = 0;
    scans.Write(scan, sizeof(scan));

    rendezvous_msg_AgentStatus status{};
    status.robot_id = robot;
    status.header.frame_id = frame;
    status.state = rendezvous_msg_EXPLORING;
    status.leader = 5000;
    statuses.Write(status, sizeof(status));
    status.leader = 777;  // Decodes, but no robot of the team.
    statuses.Write(status, sizeof(status));

    // Well-formed but impossible: a clock and odometry far past the run.
    rendezvous_msg_Clock clock{};
    clock.sim_time.sec = 2000000000;
    clocks.Write(clock, sizeof(clock));
    rendezvous_msg_PoseStamped pose{};
    pose.robot_id = robot;
    pose.header.frame_id = frame;
    pose.header.stamp.sec = 2000000000;
    pose.pose.orientation.w = 1.0;
    odometry.Write(pose, sizeof(pose));

    std::vector<std::int32_t> cluster_of = {0, 0, 0};
    std::vector<rendezvous_msg_Link> bad_links = {{0, 17}};
    rendezvous_msg_LinkState state{};
    state.header.frame_id = frame;
    state.epoch = 4000000000u;
    state.cluster_of = {3, 3, cluster_of.data(), false};
    state.links = {1, 1, bad_links.data(), false};
    links.Write(state, sizeof(state));
    written += 10;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::printf("{\"rogue_samples\": %ld}\n", written);
  return 0;
}

int Ros2(const Arguments& arguments) {
  if (arguments.out.empty()) throw std::runtime_error("--out is required");
  dds::Participant participant(arguments.domain);
  struct Raw {
    std::string topic, type;
    dds::Entity reader;
    long count = 0;
    std::vector<unsigned char> first, last;
  };
  std::vector<std::unique_ptr<Raw>> raws;
  const auto subscribe = [&](const std::string& topic, const dds_topic_descriptor_t* descriptor, bool latched) {
    dds_qos_t* qos = dds::MakeEndpointQos({true, latched, latched ? 1 : 100});
    auto raw = std::make_unique<Raw>();
    raw->topic = topic;
    raw->type = descriptor->m_typename;
    raw->reader = dds::Entity(dds::Check(
        dds_create_reader(participant.get(), participant.Topic(topic, descriptor), qos, nullptr), "reader " + topic));
    dds_delete_qos(qos);
    raws.push_back(std::move(raw));
  };
  subscribe("rt/map", &nav_msgs_msg_dds__OccupancyGrid__desc, true);
  subscribe("rt/tf_static", &tf2_msgs_msg_dds__TFMessage__desc, true);
  subscribe("rt/tf", &tf2_msgs_msg_dds__TFMessage__desc, false);
  subscribe("rt/clock", &rosgraph_msgs_msg_dds__Clock__desc, false);
  for (int robot = 0; robot < arguments.robots; ++robot) {
    const std::string prefix = "rt/robot_" + std::to_string(robot) + "/";
    subscribe(prefix + "scan", &sensor_msgs_msg_dds__LaserScan__desc, false);
    subscribe(prefix + "map", &nav_msgs_msg_dds__OccupancyGrid__desc, true);
    subscribe(prefix + "plan", &nav_msgs_msg_dds__Path__desc, true);
    subscribe(prefix + "frontiers", &visualization_msgs_msg_dds__MarkerArray__desc, true);
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(arguments.seconds);
  Clock::time_point last_clock = Clock::now();
  long clocks = 0;
  while (Clock::now() < deadline && !(clocks > 0 && Clock::now() - last_clock > std::chrono::seconds(2))) {
    if (raws[3]->count != clocks) {  // rt/clock
      clocks = raws[3]->count;
      last_clock = Clock::now();
    }
    for (auto& raw : raws) {
      for (;;) {
        ddsi_serdata* samples[8] = {};
        dds_sample_info_t infos[8];
        const dds_return_t taken = dds_takecdr(raw->reader.get(), samples, 8, infos, DDS_ANY_STATE);
        if (taken <= 0) break;
        for (dds_return_t i = 0; i < taken; ++i) {
          if (infos[i].valid_data) {
            std::vector<unsigned char> bytes(ddsi_serdata_size(samples[i]));
            ddsi_serdata_to_ser(samples[i], 0, bytes.size(), bytes.data());
            if (raw->count++ == 0) raw->first = bytes;
            raw->last = std::move(bytes);
          }
          ddsi_serdata_unref(samples[i]);
        }
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::string index = "{";
  for (std::size_t n = 0; n < raws.size(); ++n) {
    const Raw& raw = *raws[n];
    const std::string file = arguments.out + "/" + std::to_string(n);
    std::ofstream(file + ".first.cdr", std::ios::binary).write(reinterpret_cast<const char*>(raw.first.data()), raw.first.size());
    std::ofstream(file + ".last.cdr", std::ios::binary).write(reinterpret_cast<const char*>(raw.last.data()), raw.last.size());
    index += std::string(n ? ", " : "") + "\"" + raw.topic + "\": {\"type\": \"" + raw.type +
             "\", \"count\": " + std::to_string(raw.count) + ", \"file\": \"" + std::to_string(n) + "\"}";
  }
  std::ofstream(arguments.out + "/index.json") << index << "}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Arguments arguments = Parse(argc, argv);
    if (arguments.mode == "listen") return Listen(arguments);
    if (arguments.mode == "rogue") return Rogue(arguments);
    if (arguments.mode == "ros2") return Ros2(arguments);
    throw std::runtime_error("unknown mode " + arguments.mode);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "dds_probe: %s\n", error.what());
    return 2;
  }
}
