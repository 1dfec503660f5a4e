#include "simulator/experiment/run_recording.h"

#include "ros2/conversions.h"
#include "simulator/experiment/team.h"

namespace rendezvous {

template <typename Message>
std::uint16_t RunRecording::Channel(const std::string& topic) {
  const ros2::MessageType& type = ros2::TypeOf<Message>();
  std::uint16_t schema = 0;
  for (const auto& [name, id] : schemas_) {
    if (name == type.name) schema = id;
  }
  if (schema == 0) {
    schema = writer_.AddSchema(type.name, "ros2msg", type.definition);
    schemas_.emplace_back(type.name, schema);
  }
  return writer_.AddChannel(schema, topic, "cdr");
}

template <typename Message>
void RunRecording::Write(std::uint16_t channel, double time_s, const Message& message) {
  writer_.Write(channel, ros2::NanosecondsOf(time_s), ros2::Encode(message));
}

RunRecording::RunRecording(const RecordingOptions& options, const RunConfig& config, const GroundTruthMap& map)
    : options_(options),
      writer_(options.path, ros2::McapOptions{"ros2", "rendezvous " + config.method}) {
  const std::uint16_t truth = Channel<ros2::OccupancyGrid>("/map");
  tf_static_ = Channel<ros2::TFMessage>("/tf_static");
  tf_ = Channel<ros2::TFMessage>("/tf");
  clock_ = Channel<ros2::Clock>("/clock");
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
  Write(truth, 0.0, building);
}

void RunRecording::Begin(const LiveWorld& world) {
  for (int id = 0; id < world.robot_count(); ++id) {
    Robot robot;
    robot.ground_truth = Channel<ros2::PoseStamped>(ros2::RobotTopic(id, "ground_truth"));
    robot.scan = Channel<ros2::LaserScan>(ros2::RobotTopic(id, "scan"));
    robot.map = Channel<ros2::OccupancyGrid>(ros2::RobotTopic(id, "map"));
    robot.frontiers = Channel<ros2::MarkerArray>(ros2::RobotTopic(id, "frontiers"));
    robot.plan = Channel<ros2::Path>(ros2::RobotTopic(id, "plan"));
    robots_.push_back(robot);
  }
  ros2::TFMessage starts;
  for (int id = 0; id < world.robot_count(); ++id) {
    starts.transforms.push_back(
        ros2::TransformMessage(world.start(id), 0.0, ros2::kWorldFrame, ros2::RobotMapFrame(id)));
  }
  Write(tf_static_, 0.0, starts);
}

void RunRecording::OnScans(const std::vector<StampedScan>& scans) {
  for (const StampedScan& scan : scans) {
    Write(robots_[scan.robot_id].scan, scan.time_s,
          ros2::ScanMessage(scan.scan, scan.time_s, ros2::RobotBaseFrame(scan.robot_id)));
  }
}

void RunRecording::OnStep(double time_s, const LiveWorld& world, Team& team) {
  Write(clock_, time_s, ros2::Clock{ros2::TimeOf(time_s)});
  ros2::TFMessage odometry;
  for (int id = 0; id < world.robot_count(); ++id) {
    odometry.transforms.push_back(ros2::TransformMessage(world.Odometry(id).pose, time_s, ros2::RobotMapFrame(id),
                                                         ros2::RobotBaseFrame(id)));
  }
  Write(tf_, time_s, odometry);
  for (int id = 0; id < world.robot_count(); ++id) {
    Robot& robot = robots_[id];
    Write(robot.ground_truth, time_s, ros2::PoseMessage(world.true_pose(id), time_s, ros2::kWorldFrame));
    TeamAgent& agent = team.agent(id);
    const OccupancyMap& map = agent.explorer().map();
    const std::string frame = ros2::RobotMapFrame(id);
    const bool due = !robot.map_recorded_s || time_s >= *robot.map_recorded_s + options_.map_period_s - 1e-9;
    if (due && (robot.map_dirty || map.known_cell_count() != robot.map_known_cells)) {
      Write(robot.map, time_s, ros2::MapMessage(map, time_s, frame));
      std::vector<Frontier> virtual_frontiers;
      if (const std::optional<ExplorationTrace>& trace = agent.explorer().trace()) {
        virtual_frontiers = trace->virtual_frontiers();
      }
      Write(robot.frontiers, time_s, ros2::FrontierMarkers(agent.RealFrontiers(), virtual_frontiers, map, time_s, frame));
      robot.map_recorded_s = time_s;
      robot.map_dirty = false;
      robot.map_known_cells = map.known_cell_count();
    }
    const std::vector<Point2>& path = agent.explorer().path();
    if (path != robot.plan_recorded) {
      Write(robot.plan, time_s, ros2::PathMessage(path, time_s, frame));
      robot.plan_recorded = path;
    }
  }
}

void RunRecording::Close() { writer_.Close(); }

}  // namespace rendezvous
