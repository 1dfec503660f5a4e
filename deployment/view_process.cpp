// The deployment's view process (`rendezvous view`, started by `launch
// --record` or `launch --ros2`): reads every partition of the deployment as
// the observer (DDS Security's read-only role) and hands what it sees to the
// run's ROS 2 topics (simulator/experiment/run_recording.h): an MCAP
// recording, the ROS 2 domain, or both. The agents' partitions are read,
// never written, so radio range is untouched. Every sample is decoded and
// checked as the agents check them; one that does not is dropped with a
// rate-limited line. Ends when the simulator says the run ended.
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "common/input_error.h"
#include "deployment/deployment.h"
#include "deployment/ros2_publisher.h"
#include "deployment/team_radio.h"
#include "simulator/experiment/episode.h"
#include "simulator/experiment/run_recording.h"
#include "simulator/world/map_io.h"
#include "transport/dds_security.h"

namespace rendezvous {
namespace {

using Clock = std::chrono::steady_clock;

// SIGTERM or SIGINT (the launcher stopping the deployment): the loop ends
// and an unfinished recording is removed, not left half-written.
volatile std::sig_atomic_t stopped = 0;
void OnSignal(int) { stopped = 1; }

struct RobotReaders {
  std::unique_ptr<dds::Reader<rendezvous_msg_PoseStamped>> odometry;
  std::unique_ptr<dds::Reader<rendezvous_msg_LaserScan>> scan;
  std::unique_ptr<dds::Reader<rendezvous_msg_OccupancyGrid>> map;
  std::unique_ptr<dds::Reader<rendezvous_msg_Path>> plan;
  std::unique_ptr<dds::Reader<rendezvous_msg_FrontierArray>> frontiers;
};

}  // namespace

int RunViewProcess(const ViewOptions& options) {
  EndWithParent();
  if (options.record_path.empty() && !options.ros2) throw InputError("view: give --record FILE, --ros2 or both");
  const RunConfig config = LoadRunConfig(options.config_path, options.overrides);
  const GroundTruthMap map = LoadRosMap(ResolveMapPath(config));
  const std::vector<Pose2> starts = StartPosesOf(config, map);  // As the simulator places them.
  const TeamDecoding decoding = DecodingFor(config, map.limits());
  const pid_t parent = getppid();
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  // The sinks first: a recording that cannot be written fails before DDS starts.
  std::unique_ptr<ros2::McapSink> recording;
  if (!options.record_path.empty()) {
    recording = std::make_unique<ros2::McapSink>(options.record_path, "rendezvous " + config.method + " over DDS");
  }
  std::unique_ptr<Ros2Publisher> ros2;
  if (options.ros2) ros2 = std::make_unique<Ros2Publisher>(options.ros_domain);
  std::vector<ros2::MessageSink*> sinks;
  if (recording) sinks.push_back(recording.get());
  if (ros2) sinks.push_back(ros2.get());
  RunTopics topics(sinks);
  topics.Start(map, starts);

  const std::string& prefix = options.address.prefix;
  const dds::SecurityFiles security = dds::SecurityFilesIn(options.address.credentials, dds::ObserverRole());
  dds::Participant participant(options.address.domain, options.address.credentials.empty() ? nullptr : &security);
  namespace topic = dds::topics;
  auto clock = dds::OpenReader(participant, topic::kClock, prefix);
  auto run_status = dds::OpenReader(participant, topic::kRunStatus, prefix);
  std::vector<RobotReaders> robots;
  for (int id = 0; id < config.robots; ++id) {
    robots.push_back({dds::OpenReader(participant, topic::kOdometry, prefix, id),
                      dds::OpenReader(participant, topic::kSensorScan, prefix, id),
                      dds::OpenReader(participant, topic::kMapView, prefix, id),
                      dds::OpenReader(participant, topic::kPlan, prefix, id),
                      dds::OpenReader(participant, topic::kFrontiers, prefix, id)});
  }
  dds::RejectionLog rejections("view");
  const OccupancyMap frame(config.exploration.mapping);  // Cells to metres, for frontiers.
  double clock_s = -1.0;
  bool ended = false;
  const auto started = Clock::now();
  while (!ended) {
    if (stopped) {
      std::fprintf(stderr, "view: stopped before the run ended; no recording\n");
      return 1;
    }
    if (getppid() != parent) {
      std::fprintf(stderr, "view: the launcher is gone; stopping\n");
      return 1;
    }
    run_status->TakeEach([&](const rendezvous_msg_RunStatus& sample) { ended |= sample.state == rendezvous_msg_ENDED; });
    clock->TakeEach([&](const rendezvous_msg_Clock& sample) {
      try {
        const double time_s = decoding.Snap(wire::FromTime(sample.sim_time));
        wire::CheckClock(time_s, clock_s, decoding.bounds);
        if (time_s > clock_s) topics.Clock(time_s);
        clock_s = std::max(clock_s, time_s);
      } catch (const std::exception& error) {
        rejections.Drop(clock->topic(), error.what());
      }
    });
    std::vector<std::pair<int, Pose2>> odometry;
    double odometry_s = -1.0;
    for (int id = 0; id < config.robots; ++id) {
      RobotReaders& robot = robots[id];
      TakeChecked(*robot.odometry, decoding, rejections, [&](const StampedPose& pose) {
        wire::CheckSender(pose.robot_id, id, "robot_id");
        wire::CheckStamp(pose.time_s, clock_s, decoding.bounds, "odometry time_s");
        odometry.emplace_back(id, pose.pose);
        odometry_s = std::max(odometry_s, pose.time_s);
      });
      TakeChecked(*robot.scan, decoding, rejections, [&](const StampedScan& scan) {
        wire::CheckSender(scan.robot_id, id, "robot_id");
        wire::CheckTeam(scan, decoding.bounds);
        topics.Scan(scan);
      });
      TakeDecoded(*robot.map, rejections,
                  [&](const rendezvous_msg_OccupancyGrid& grid) {
                    wire::CheckMapSize(grid, decoding.bounds);
                    return decoding.Snapped(wire::MapFromWire(grid, decoding.mapping));
                  },
                  [&](const wire::ReceivedMap& received) {
                    wire::CheckSender(received.robot_id, id, "robot_id");
                    topics.Map(id, received.time_s, received.map);
                  });
      TakeChecked(*robot.plan, decoding, rejections, [&](const wire::StampedPath& path) {
        wire::CheckSender(path.robot_id, id, "robot_id");
        topics.Plan(id, path.time_s, path.points);
      });
      TakeChecked(*robot.frontiers, decoding, rejections, [&](const wire::FrontierSet& set) {
        wire::CheckSender(set.robot_id, id, "robot_id");
        topics.Frontiers(id, set.time_s, set.real, set.virtual_frontiers, frame);
      });
    }
    // Odometry of one step goes out as one /tf message.
    if (!odometry.empty()) topics.Odometry(odometry_s, odometry);
    if (clock_s < 0.0 && Clock::now() - started > std::chrono::seconds(120)) {
      std::fprintf(stderr, "view: no clock from the simulator for 120 s; stopping\n");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (recording) {
    recording->Close();
    if (!options.quiet) std::fprintf(stderr, "view: recorded %s\n", recording->path().c_str());
  }
  return 0;
}

}  // namespace rendezvous
