#include "simulator/experiment/run_recording.h"

#include "ros2/conversions.h"
#include "simulator/experiment/team.h"

namespace rendezvous {

using ros2::TopicKind;

void RunTopics::Start(const GroundTruthMap& map, const std::vector<Pose2>& starts) {
  ros2::OccupancyGrid building;
  building.header = {{}, ros2::kWorldFrame};
  const GridLimits& limits = map.limits();
  building.resolution = static_cast<float>(limits.resolution);
  building.width = static_cast<std::uint32_t>(limits.width);
  building.height = static_cast<std::uint32_t>(limits.height);
  building.origin = ros2::PlanarPose(limits.origin.x(), limits.origin.y(), 0.0);
  building.data.resize(limits.CellCount());
  for (int flat = 0; flat < limits.CellCount(); ++flat) {
    const TerrainCell cell = map.cells.at(limits.Unflat(flat));
    building.data[flat] = cell == TerrainCell::kFree       ? ros2::kFreeValue
                          : cell == TerrainCell::kOccupied ? ros2::kOccupiedValue
                                                           : ros2::kUnknownValue;
  }
  Publish("/map", TopicKind::kLatched, 0.0, building);
  ros2::TFMessage frames;
  for (int id = 0; id < static_cast<int>(starts.size()); ++id) {
    frames.transforms.push_back(ros2::TransformMessage(starts[id], 0.0, ros2::kWorldFrame, ros2::RobotMapFrame(id)));
  }
  Publish("/tf_static", TopicKind::kLatched, 0.0, frames);
}

void RunTopics::Clock(double time_s) { Publish("/clock", TopicKind::kStream, time_s, ros2::Clock{ros2::TimeOf(time_s)}); }

void RunTopics::Odometry(double time_s, const std::vector<std::pair<int, Pose2>>& poses) {
  ros2::TFMessage message;
  for (const auto& [robot, pose] : poses) {
    message.transforms.push_back(
        ros2::TransformMessage(pose, time_s, ros2::RobotMapFrame(robot), ros2::RobotBaseFrame(robot)));
  }
  Publish("/tf", TopicKind::kStream, time_s, message);
}

void RunTopics::GroundTruth(int robot, double time_s, const Pose2& pose) {
  Publish(ros2::RobotTopic(robot, "ground_truth"), TopicKind::kStream, time_s,
          ros2::PoseMessage(pose, time_s, ros2::kWorldFrame));
}

void RunTopics::Scan(const StampedScan& scan) {
  Publish(ros2::RobotTopic(scan.robot_id, "scan"), TopicKind::kStream, scan.time_s,
          ros2::ScanMessage(scan.scan, scan.time_s, ros2::RobotBaseFrame(scan.robot_id)));
}

void RunTopics::Map(int robot, double time_s, const OccupancyMap& map) {
  Publish(ros2::RobotTopic(robot, "map"), TopicKind::kLatched, time_s,
          ros2::MapMessage(map, time_s, ros2::RobotMapFrame(robot)));
}

void RunTopics::Frontiers(int robot, double time_s, const std::vector<Frontier>& real,
                          const std::vector<Frontier>& virtual_frontiers, const OccupancyMap& frame) {
  Publish(ros2::RobotTopic(robot, "frontiers"), TopicKind::kLatched, time_s,
          ros2::FrontierMarkers(real, virtual_frontiers, frame, time_s, ros2::RobotMapFrame(robot)));
}

void RunTopics::Plan(int robot, double time_s, const std::vector<Point2>& points) {
  Publish(ros2::RobotTopic(robot, "plan"), TopicKind::kLatched, time_s,
          ros2::PathMessage(points, time_s, ros2::RobotMapFrame(robot)));
}

RunRecording::RunRecording(const RecordingOptions& options, const RunConfig& config, const GroundTruthMap& map)
    : options_(options), map_(map), sink_(options.path, "rendezvous " + config.method), topics_({&sink_}) {}

void RunRecording::Begin(const LiveWorld& world) {
  std::vector<Pose2> starts;
  for (int id = 0; id < world.robot_count(); ++id) starts.push_back(world.start(id));
  topics_.Start(map_, starts);
  robots_.assign(world.robot_count(), Robot{});
}

void RunRecording::OnScans(const std::vector<StampedScan>& scans) {
  for (const StampedScan& scan : scans) topics_.Scan(scan);
}

void RunRecording::OnStep(double time_s, const LiveWorld& world, Team& team) {
  topics_.Clock(time_s);
  std::vector<std::pair<int, Pose2>> odometry;
  for (int id = 0; id < world.robot_count(); ++id) odometry.emplace_back(id, world.Odometry(id).pose);
  topics_.Odometry(time_s, odometry);
  for (int id = 0; id < world.robot_count(); ++id) {
    Robot& robot = robots_[id];
    topics_.GroundTruth(id, time_s, world.true_pose(id));
    TeamAgent& agent = team.agent(id);
    const OccupancyMap& map = agent.explorer().map();
    const bool due = !robot.map_recorded_s || time_s >= *robot.map_recorded_s + options_.map_period_s - 1e-9;
    if (due && (robot.map_dirty || map.known_cell_count() != robot.map_known_cells)) {
      topics_.Map(id, time_s, map);
      std::vector<Frontier> virtual_frontiers;
      if (const std::optional<ExplorationTrace>& trace = agent.explorer().trace()) {
        virtual_frontiers = trace->virtual_frontiers();
      }
      topics_.Frontiers(id, time_s, agent.RealFrontiers(), virtual_frontiers, map);
      robot.map_recorded_s = time_s;
      robot.map_dirty = false;
      robot.map_known_cells = map.known_cell_count();
    }
    const std::vector<Point2>& path = agent.explorer().path();
    if (path != robot.plan_recorded) {
      topics_.Plan(id, time_s, path);
      robot.plan_recorded = path;
    }
  }
}

}  // namespace rendezvous
