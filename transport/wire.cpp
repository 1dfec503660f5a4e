#include "transport/wire.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include <zlib.h>

namespace rendezvous::wire {
namespace {

template <typename T>
std::string Text(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

double Finite(double value, const char* field) {
  if (!std::isfinite(value)) throw WireError(std::string(field) + " is not finite (" + Text(value) + ")");
  return value;
}

int RobotId(std::int32_t id, const char* field) {
  if (id < 0 || id >= static_cast<std::int32_t>(kMaxRobots)) {
    throw WireError(std::string(field) + " " + Text(id) + " is out of range [0, " + Text(kMaxRobots) + ")");
  }
  return id;
}

// -1 (none) or a robot id.
int OptionalRobotId(std::int32_t id, const char* field) { return id == -1 ? -1 : RobotId(id, field); }

template <typename Sequence>
void CheckLength(const Sequence& sequence, std::uint64_t limit, const char* field) {
  if (sequence._length > limit) {
    throw WireError(std::string(field) + " has " + Text(sequence._length) + " elements, more than " + Text(limit));
  }
  if (sequence._length > 0 && sequence._buffer == nullptr) throw WireError(std::string(field) + " has no buffer");
}

// A non-owning view of `values` as a DDS sequence.
template <typename Sequence, typename T>
Sequence View(std::vector<T>& values) {
  Sequence sequence{};
  sequence._maximum = sequence._length = static_cast<std::uint32_t>(values.size());
  sequence._buffer = values.empty() ? nullptr : values.data();
  sequence._release = false;
  return sequence;
}

rendezvous_msg_Pose ToPose(const Pose2& pose) {
  rendezvous_msg_Pose out{};
  out.position = {pose.x, pose.y, 0.0};
  out.orientation = {0.0, 0.0, std::sin(pose.theta / 2.0), std::cos(pose.theta / 2.0)};
  return out;
}

Pose2 FromPose(const rendezvous_msg_Pose& pose, const char* field) {
  const rendezvous_msg_Quaternion& q = pose.orientation;
  const double x = Finite(pose.position.x, field), y = Finite(pose.position.y, field);
  if (std::abs(x) > kMaxCoordinate_m || std::abs(y) > kMaxCoordinate_m) {
    throw WireError(std::string(field) + " (" + Text(x) + ", " + Text(y) + ") is beyond " + Text(kMaxCoordinate_m) + " m");
  }
  Finite(q.x, field), Finite(q.y, field), Finite(q.z, field), Finite(q.w, field);
  // A rotation is a unit quaternion; one far from unit length (all zeros
  // from a writer that never set it) gives no heading.
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (std::abs(norm - 1.0) > 0.01) {
    throw WireError(std::string(field) + " orientation is not a unit quaternion (norm " + Text(norm) + ")");
  }
  // Yaw of the quaternion (planar robots: x and y are zero).
  const double theta = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {x, y, theta};
}

rendezvous_msg_Pose2D ToPose2D(const Pose2& pose) { return {pose.x, pose.y, pose.theta}; }
Pose2 FromPose2D(const rendezvous_msg_Pose2D& pose, const char* field) {
  const Pose2 out{Finite(pose.x, field), Finite(pose.y, field), Finite(pose.theta, field)};
  if (std::abs(out.x) > kMaxCoordinate_m || std::abs(out.y) > kMaxCoordinate_m) {
    throw WireError(std::string(field) + " (" + Text(out.x) + ", " + Text(out.y) + ") is beyond " +
                    Text(kMaxCoordinate_m) + " m");
  }
  return out;
}

// The box around cells a trace names must fit a map: a far-off pose would
// make the receiver allocate a grid spanning it.
struct CellExtent {
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  void Add(const Point2& cell, const char* field) {
    min_x = std::min(min_x, cell.x());
    min_y = std::min(min_y, cell.y());
    max_x = std::max(max_x, cell.x());
    max_y = std::max(max_y, cell.y());
    const double side = std::sqrt(static_cast<double>(kMaxMapCells));
    if (max_x - min_x > side || max_y - min_y > side || std::abs(cell.x()) > kMaxCellIndex ||
        std::abs(cell.y()) > kMaxCellIndex) {
      throw WireError(std::string(field) + " span more than " + Text(side) + " cells");
    }
  }
};

// Frontiers from the wire, cells bounded in number (and, with `extent`, in span).
std::vector<std::pair<Frontier, bool>> FrontiersFromWire(const dds_sequence_rendezvous_msg_Frontier& sequence,
                                                         const char* field, CellExtent* extent) {
  CheckLength(sequence, kMaxMapCells, field);
  std::vector<std::pair<Frontier, bool>> frontiers;
  std::uint64_t total_cells = 0;
  for (std::uint32_t index = 0; index < sequence._length; ++index) {
    const rendezvous_msg_Frontier& in = sequence._buffer[index];
    CheckLength(in.cells, kMaxMapCells, field);
    total_cells += in.cells._length;
    if (total_cells > kMaxMapCells) throw WireError(std::string(field) + " hold more than " + Text(kMaxMapCells) + " cells");
    Frontier frontier;
    frontier.length_m = Finite(in.length_m, "frontier length_m");
    frontier.centroid = {Finite(in.centroid_x, "frontier centroid_x"), Finite(in.centroid_y, "frontier centroid_y")};
    for (std::uint32_t cell = 0; cell < in.cells._length; ++cell) {
      frontier.cells.push_back({in.cells._buffer[cell].x, in.cells._buffer[cell].y});
      if (extent) extent->Add(Point2(frontier.cells.back().x, frontier.cells.back().y), field);
    }
    frontiers.emplace_back(std::move(frontier), in.is_virtual);
  }
  return frontiers;
}

rendezvous_msg_Header Header(double time_s, std::string& frame_id) {
  rendezvous_msg_Header header{};
  header.stamp = ToTime(time_s);
  header.frame_id = frame_id.data();
  return header;
}

double StampOf(const rendezvous_msg_Header& header) { return FromTime(header.stamp); }

// Percent occupancy of a log-odds value, and back.
std::int8_t Percent(float log_odds) {
  return static_cast<std::int8_t>(std::lround(100.0 / (1.0 + std::exp(-static_cast<double>(log_odds)))));
}
float LogOdds(std::int8_t percent) {
  const double p = std::clamp(percent / 100.0, 0.005, 0.995);
  return static_cast<float>(std::log(p / (1.0 - p)));
}

void FrontiersToWire(const std::vector<Frontier>& frontiers, bool is_virtual,
                     std::vector<std::vector<rendezvous_msg_Cell>>& cells, std::vector<rendezvous_msg_Frontier>& out) {
  cells.resize(frontiers.size());
  for (size_t index = 0; index < frontiers.size(); ++index) {
    for (const CellIndex& cell : frontiers[index].cells) cells[index].push_back({cell.x, cell.y});
  }
  for (size_t index = 0; index < frontiers.size(); ++index) {
    rendezvous_msg_Frontier frontier{};
    frontier.length_m = frontiers[index].length_m;
    frontier.centroid_x = frontiers[index].centroid.x();
    frontier.centroid_y = frontiers[index].centroid.y();
    frontier.is_virtual = is_virtual;
    frontier.cells = View<dds_sequence_rendezvous_msg_Cell>(cells[index]);
    out.push_back(frontier);
  }
}

}  // namespace

void CheckStamp(double time_s, double clock_s, const TeamBounds& bounds, const char* field) {
  if (!(time_s >= 0.0) || time_s > bounds.time_limit_s + bounds.max_ahead_s) {
    throw WireError(std::string(field) + " " + Text(time_s) + " s is outside the run [0, " +
                    Text(bounds.time_limit_s) + "] s");
  }
  if (clock_s >= 0.0 && time_s > clock_s + bounds.max_ahead_s) {
    throw WireError(std::string(field) + " " + Text(time_s) + " s is ahead of the clock (" + Text(clock_s) + " s)");
  }
}

void CheckClock(double time_s, double clock_s, const TeamBounds& bounds) {
  CheckStamp(time_s, -1.0, bounds, "clock");
  if (clock_s >= 0.0 && time_s > clock_s + bounds.max_clock_step_s) {
    throw WireError("clock " + Text(time_s) + " s jumps ahead of " + Text(clock_s) + " s by more than " +
                    Text(bounds.max_clock_step_s) + " s");
  }
}

namespace {
void CheckMember(int id, const TeamBounds& bounds, const std::string& field) {
  if (id < 0 || id >= bounds.robots) {
    throw WireError(field + " " + Text(id) + " is not a robot of the team (" + Text(bounds.robots) + " robots)");
  }
}
}  // namespace

std::uint64_t MaxMapCells(double diagonal_m, double lidar_range_m, double resolution_m) {
  const double side = std::ceil((diagonal_m + 2.0 * lidar_range_m) / resolution_m) + 2.0;
  return static_cast<std::uint64_t>(std::min(side * side, static_cast<double>(kMaxMapCells)));
}

void CheckMapSize(const rendezvous_msg_OccupancyGrid& grid, const TeamBounds& bounds) {
  const std::uint64_t cells = static_cast<std::uint64_t>(grid.info.width) * grid.info.height;
  if (cells > bounds.max_map_cells) {
    throw WireError("info.width x info.height " + Text(grid.info.width) + " x " + Text(grid.info.height) +
                    " is more than this building's maps can span (" + Text(bounds.max_map_cells) + " cells)");
  }
}

void CheckTeam(const LinkState& state, const TeamBounds& bounds) {
  if (static_cast<int>(state.cluster_of.size()) != bounds.robots) {
    throw WireError("cluster_of has " + Text(state.cluster_of.size()) + " robots, not " + Text(bounds.robots));
  }
  for (const int cluster : state.cluster_of) CheckMember(cluster, bounds, "cluster_of");
  for (const auto& [a, b] : state.links) {
    CheckMember(a, bounds, "link");
    CheckMember(b, bounds, "link");
  }
  for (const Meeting& meeting : state.meetings) {
    CheckMember(meeting.a, bounds, "meeting robot");
    CheckMember(meeting.b, bounds, "meeting robot");
  }
}

void CheckTeam(const AgentStatus& status, const TeamBounds& bounds) {
  CheckMember(status.robot_id, bounds, "robot_id");
  if (status.leader != -1) CheckMember(status.leader, bounds, "leader");
  for (const auto& [mate, frame] : status.mate_frames) CheckMember(mate, bounds, "mate_frames robot");
}

void CheckSender(int sender, int topic_robot, const char* field) {
  if (sender != topic_robot) {
    throw WireError(std::string(field) + " " + Text(sender) + " on robot " + Text(topic_robot) + "'s topic");
  }
}

void CheckTeam(const StampedPose& pose, const TeamBounds& bounds) { CheckMember(pose.robot_id, bounds, "robot_id"); }

void CheckTeam(const StampedScan& scan, const TeamBounds& bounds) {
  CheckMember(scan.robot_id, bounds, "robot_id");
  if (scan.following != -1) CheckMember(scan.following, bounds, "following");
}

std::string MapFrame(int robot) { return "robot_" + std::to_string(robot) + "/map"; }

rendezvous_msg_Time ToTime(double time_s) {
  const double seconds = std::floor(time_s);
  std::uint32_t nanoseconds = static_cast<std::uint32_t>(std::lround((time_s - seconds) * 1e9));
  std::int32_t whole = static_cast<std::int32_t>(seconds);
  if (nanoseconds >= 1000000000u) {
    nanoseconds -= 1000000000u;
    ++whole;
  }
  return {whole, nanoseconds};
}

double FromTime(const rendezvous_msg_Time& time) {
  if (time.nanosec >= 1000000000u) throw WireError("stamp.nanosec " + Text(time.nanosec) + " is not below 1e9");
  return time.sec + time.nanosec * 1e-9;
}

void ToWire(const StampedPose& pose, const std::function<void(const rendezvous_msg_PoseStamped&)>& send) {
  std::string frame = MapFrame(pose.robot_id);
  rendezvous_msg_PoseStamped sample{};
  sample.robot_id = pose.robot_id;
  sample.header = Header(pose.time_s, frame);
  sample.pose = ToPose(pose.pose);
  send(sample);
}

StampedPose FromWire(const rendezvous_msg_PoseStamped& sample) {
  return {RobotId(sample.robot_id, "robot_id"), StampOf(sample.header), FromPose(sample.pose, "pose")};
}

void ToWire(const StampedCommand& command, const std::function<void(const rendezvous_msg_TwistStamped&)>& send) {
  std::string frame = "robot_" + std::to_string(command.robot_id) + "/base_link";
  rendezvous_msg_TwistStamped sample{};
  sample.robot_id = command.robot_id;
  sample.header = Header(command.time_s, frame);
  sample.twist.linear = {command.command.linear_mps, 0.0, 0.0};
  sample.twist.angular = {0.0, 0.0, command.command.angular_rps};
  send(sample);
}

StampedCommand FromWire(const rendezvous_msg_TwistStamped& sample) {
  StampedCommand command;
  command.robot_id = RobotId(sample.robot_id, "robot_id");
  command.time_s = StampOf(sample.header);
  command.command.linear_mps = Finite(sample.twist.linear.x, "twist.linear.x");
  command.command.angular_rps = Finite(sample.twist.angular.z, "twist.angular.z");
  return command;
}

void ToWire(const StampedScan& scan, const std::function<void(const rendezvous_msg_LaserScan&)>& send) {
  std::string frame = "robot_" + std::to_string(scan.robot_id) + "/base_scan";
  std::vector<float> ranges = scan.scan.ranges;
  rendezvous_msg_LaserScan sample{};
  sample.robot_id = scan.robot_id;
  sample.header = Header(scan.time_s, frame);
  sample.angle_min = scan.scan.angle_min;
  sample.angle_increment = scan.scan.angle_increment;
  sample.angle_max = scan.scan.angle_min + scan.scan.angle_increment * std::max<int>(0, ranges.size() - 1);
  sample.range_min = 0.0f;
  sample.range_max = static_cast<float>(scan.scan.range_max);
  sample.ranges = View<dds_sequence_float>(ranges);
  sample.sensor_pose = ToPose(scan.pose);
  sample.following = scan.following;
  send(sample);
}

StampedScan FromWire(const rendezvous_msg_LaserScan& sample) {
  StampedScan scan;
  scan.robot_id = RobotId(sample.robot_id, "robot_id");
  scan.time_s = StampOf(sample.header);
  scan.pose = FromPose(sample.sensor_pose, "sensor_pose");
  scan.following = OptionalRobotId(sample.following, "following");
  CheckLength(sample.ranges, kMaxBeams, "ranges");
  scan.scan.angle_min = Finite(sample.angle_min, "angle_min");
  scan.scan.angle_increment = Finite(sample.angle_increment, "angle_increment");
  scan.scan.range_max = Finite(sample.range_max, "range_max");
  if (!(scan.scan.range_max > 0.0) || scan.scan.range_max > 1000.0) {
    throw WireError("range_max " + Text(scan.scan.range_max) + " is outside (0, 1000] m");
  }
  // A lidar has beams (lidar.beam_count >= 4), and a range is a distance.
  if (sample.ranges._length == 0) throw WireError("ranges is empty: a scan has beams");
  scan.scan.ranges.assign(sample.ranges._buffer, sample.ranges._buffer + sample.ranges._length);
  for (std::size_t beam = 0; beam < scan.scan.ranges.size(); ++beam) {
    float& range = scan.scan.ranges[beam];
    if (std::isnan(range) || range < 0.0f) {
      throw WireError("range " + Text(range) + " at beam " + std::to_string(beam) + " is not a distance");
    }
    // +Inf, or beyond range_max: a beam that saw nothing (REP 117).
    if (range > sample.range_max) range = sample.range_max;
  }
  // The map expects beams that saw nothing to report exactly range_max.
  for (float& range : scan.scan.ranges) range = std::min(range, static_cast<float>(scan.scan.range_max));
  return scan;
}

void MapToWire(const MapSnapshot& snapshot, const std::function<void(const rendezvous_msg_OccupancyGrid&)>& send) {
  const OccupancyMap& map = snapshot.map;
  const CellBox box = map.KnownBox();
  std::vector<std::uint8_t> cells(static_cast<size_t>(box.CellCount()));
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    std::int8_t value = -1;
    if (map.IsKnown(cell)) {
      // Keep the class through the rounding: occupied is above 50 %, free at most 50 %.
      value = Percent(map.LogOddsOf(cell));
      value = map.ClassOf(cell) == CellClass::kOccupied ? std::max<std::int8_t>(value, 51) : std::min<std::int8_t>(value, 50);
    }
    cells[flat] = static_cast<std::uint8_t>(value);
  }
  uLongf compressed_size = compressBound(cells.size());
  std::vector<std::uint8_t> compressed(compressed_size);
  if (compress2(compressed.data(), &compressed_size, cells.data(), cells.size(), Z_BEST_SPEED) != Z_OK) {
    throw WireError("zlib could not compress the map");
  }
  compressed.resize(compressed_size);

  std::string frame = MapFrame(snapshot.robot_id);
  std::string encoding = "zlib";
  rendezvous_msg_OccupancyGrid sample{};
  sample.robot_id = snapshot.robot_id;
  sample.header = Header(snapshot.time_s, frame);
  sample.info.map_load_time = sample.header.stamp;
  sample.info.resolution = static_cast<float>(map.resolution());
  sample.info.width = static_cast<std::uint32_t>(box.width);
  sample.info.height = static_cast<std::uint32_t>(box.height);
  sample.info.origin = ToPose({box.min.x * map.resolution(), box.min.y * map.resolution(), 0.0});
  sample.epoch = snapshot.epoch;
  sample.encoding = encoding.data();
  sample.data = View<dds_sequence_octet>(compressed);
  send(sample);
}

void TraceToWire(const MapSnapshot& snapshot, const std::function<void(const rendezvous_msg_ExplorationTrace&)>& send) {
  std::string frame = MapFrame(snapshot.robot_id);
  std::vector<rendezvous_msg_TracePose> poses;
  std::vector<std::vector<rendezvous_msg_Cell>> cells;
  std::vector<rendezvous_msg_Frontier> frontiers;
  rendezvous_msg_ExplorationTrace sample{};
  sample.robot_id = snapshot.robot_id;
  sample.header = Header(snapshot.time_s, frame);
  sample.epoch = snapshot.epoch;
  sample.valid = snapshot.trace.has_value();
  if (snapshot.trace) {
    sample.resolution = snapshot.map.resolution();
    for (const TracePose& pose : snapshot.trace->poses) {
      poses.push_back({pose.time_s, pose.position.x(), pose.position.y()});
    }
    FrontiersToWire(snapshot.trace->virtual_frontiers, true, cells, frontiers);
  }
  sample.poses = View<dds_sequence_rendezvous_msg_TracePose>(poses);
  sample.virtual_frontiers = View<dds_sequence_rendezvous_msg_Frontier>(frontiers);
  send(sample);
}

ReceivedMap MapFromWire(const rendezvous_msg_OccupancyGrid& grid, const OccupancyMapOptions& mapping) {
  const int robot = RobotId(grid.robot_id, "robot_id");
  const double resolution = grid.info.resolution;
  if (std::abs(resolution - mapping.resolution_m) > 1e-6) {
    throw WireError("info.resolution " + Text(resolution) + " is not this team's " + Text(mapping.resolution_m));
  }
  const std::uint64_t cell_count = static_cast<std::uint64_t>(grid.info.width) * grid.info.height;
  if (cell_count > kMaxMapCells) {
    throw WireError("info.width x info.height " + Text(grid.info.width) + " x " + Text(grid.info.height) +
                    " exceeds " + Text(kMaxMapCells) + " cells");
  }
  const std::string encoding = grid.encoding ? grid.encoding : "";
  CheckLength(grid.data, kMaxMapCells, "data");
  std::vector<std::uint8_t> cells(cell_count);
  if (encoding == "zlib") {
    uLongf size = static_cast<uLongf>(cell_count);
    const int status = uncompress(cells.data(), &size, grid.data._buffer, grid.data._length);
    if (status != Z_OK || size != cell_count) {
      throw WireError("data does not inflate to info.width x info.height = " + Text(cell_count) + " cells (zlib " +
                      Text(status) + ")");
    }
  } else if (encoding == "raw") {
    if (grid.data._length != cell_count) {
      throw WireError("data has " + Text(grid.data._length) + " cells, not info.width x info.height = " + Text(cell_count));
    }
    std::copy_n(grid.data._buffer, cell_count, cells.begin());
  } else {
    throw WireError("encoding '" + encoding + "' is neither 'zlib' nor 'raw'");
  }
  const Pose2 origin = FromPose(grid.info.origin, "info.origin");
  if (std::abs(origin.x / resolution) + grid.info.width > kMaxCellIndex ||
      std::abs(origin.y / resolution) + grid.info.height > kMaxCellIndex) {
    throw WireError("info.origin (" + Text(origin.x) + ", " + Text(origin.y) + ") m lies beyond " +
                    Text(kMaxCellIndex) + " cells");
  }
  const CellIndex min{static_cast<int>(std::lround(origin.x / resolution)), static_cast<int>(std::lround(origin.y / resolution))};
  const CellBox box{min, static_cast<int>(grid.info.width), static_cast<int>(grid.info.height)};
  std::vector<float> log_odds(cell_count, 0.0f);
  std::vector<CellClass> classes(cell_count, CellClass::kUnknown);
  for (std::uint64_t flat = 0; flat < cell_count; ++flat) {
    const std::int8_t value = static_cast<std::int8_t>(cells[flat]);
    if (value == -1) continue;
    if (value < 0 || value > 100) throw WireError("data holds " + Text(int{value}) + ", not -1 or 0..100");
    log_odds[flat] = LogOdds(value);
    classes[flat] = log_odds[flat] > 0.0f ? CellClass::kOccupied : CellClass::kFree;
  }
  return {robot, StampOf(grid.header), grid.epoch, OccupancyMap::FromCells(mapping, box, log_odds, classes)};
}

ReceivedTrace TraceFromWire(const rendezvous_msg_ExplorationTrace& trace, const OccupancyMapOptions& mapping) {
  ReceivedTrace received{RobotId(trace.robot_id, "robot_id"), trace.epoch, std::nullopt};
  if (trace.valid) {
    if (std::abs(trace.resolution - mapping.resolution_m) > 1e-6) {
      throw WireError("trace resolution " + Text(trace.resolution) + " is not this team's " + Text(mapping.resolution_m));
    }
    CheckLength(trace.poses, kMaxTracePoses, "trace poses");
    CheckLength(trace.virtual_frontiers, kMaxMapCells, "trace virtual_frontiers");
    SharedTrace& shared = received.trace.emplace();
    std::vector<TracePose>& poses = shared.poses;
    CellExtent extent;
    for (std::uint32_t index = 0; index < trace.poses._length; ++index) {
      const rendezvous_msg_TracePose& pose = trace.poses._buffer[index];
      if (!poses.empty() && pose.time_s < poses.back().time_s) throw WireError("trace poses are not in time order");
      poses.push_back({Finite(pose.time_s, "trace pose time_s"), {Finite(pose.x, "trace pose x"), Finite(pose.y, "trace pose y")}});
      extent.Add(poses.back().position / mapping.resolution_m, "trace poses");
    }
    for (auto& [frontier, is_virtual] : FrontiersFromWire(trace.virtual_frontiers, "virtual frontier cells", &extent)) {
      shared.virtual_frontiers.push_back(std::move(frontier));
    }
  }
  return received;
}

void ToWire(const ElectionMessage& message, double time_s, const std::function<void(const rendezvous_msg_Election&)>& send) {
  std::string frame;
  rendezvous_msg_Election sample{};
  sample.sender = message.sender;
  sample.header = Header(time_s, frame);
  sample.kind = message.kind == ElectionMessage::Kind::kHeartbeat   ? rendezvous_msg_HEARTBEAT
                : message.kind == ElectionMessage::Kind::kCandidacy ? rendezvous_msg_CANDIDACY
                                                                   : rendezvous_msg_VOTE;
  sample.term = message.term;
  sample.leader = message.leader;
  sample.candidate = message.candidate;
  sample.leader_age_s = message.leader_age_s;
  send(sample);
}

ElectionMessage FromWire(const rendezvous_msg_Election& sample) {
  ElectionMessage message;
  switch (sample.kind) {
    case rendezvous_msg_HEARTBEAT: message.kind = ElectionMessage::Kind::kHeartbeat; break;
    case rendezvous_msg_CANDIDACY: message.kind = ElectionMessage::Kind::kCandidacy; break;
    case rendezvous_msg_VOTE: message.kind = ElectionMessage::Kind::kVote; break;
    default: throw WireError("kind " + Text(static_cast<int>(sample.kind)) + " is not HEARTBEAT, CANDIDACY or VOTE");
  }
  message.sender = RobotId(sample.sender, "sender");
  message.term = sample.term;
  message.leader = OptionalRobotId(sample.leader, "leader");
  message.candidate = OptionalRobotId(sample.candidate, "candidate");
  message.leader_age_s = Finite(sample.leader_age_s, "leader_age_s");
  if (message.leader_age_s < 0.0) throw WireError("leader_age_s " + Text(message.leader_age_s) + " is negative");
  return message;
}

void ToWire(const LinkState& state, const std::function<void(const rendezvous_msg_LinkState&)>& send) {
  std::string frame = "world";
  std::vector<rendezvous_msg_Link> links;
  for (const auto& [a, b] : state.links) links.push_back({a, b});
  std::vector<std::int32_t> cluster_of(state.cluster_of.begin(), state.cluster_of.end());
  std::vector<rendezvous_msg_Meeting> meetings;
  for (const Meeting& meeting : state.meetings) {
    meetings.push_back({meeting.epoch, meeting.a, meeting.b, ToPose2D(meeting.b_in_a_body), ToPose2D(meeting.a_odom),
                        ToPose2D(meeting.b_odom)});
  }
  std::vector<std::int32_t> out_of_world(state.out_of_world.begin(), state.out_of_world.end());
  rendezvous_msg_LinkState sample{};
  sample.header = Header(state.time_s, frame);
  sample.epoch = state.epoch;
  sample.links = View<dds_sequence_rendezvous_msg_Link>(links);
  sample.cluster_of = View<dds_sequence_long>(cluster_of);
  sample.meetings = View<dds_sequence_rendezvous_msg_Meeting>(meetings);
  sample.out_of_world = View<dds_sequence_long>(out_of_world);
  send(sample);
}

LinkState FromWire(const rendezvous_msg_LinkState& sample) {
  LinkState state;
  state.epoch = sample.epoch;
  state.time_s = StampOf(sample.header);
  CheckLength(sample.cluster_of, kMaxRobots, "cluster_of");
  CheckLength(sample.links, kMaxRobots * kMaxRobots, "links");
  CheckLength(sample.meetings, kMaxRobots * kMaxRobots, "meetings");
  CheckLength(sample.out_of_world, kMaxRobots, "out_of_world");
  const int robots = static_cast<int>(sample.cluster_of._length);
  const auto robot = [robots](std::int32_t id, const char* field) {
    if (id < 0 || id >= robots) throw WireError(std::string(field) + " " + Text(id) + " is not a robot of " + Text(robots));
    return static_cast<int>(id);
  };
  for (std::uint32_t index = 0; index < sample.cluster_of._length; ++index) {
    state.cluster_of.push_back(robot(sample.cluster_of._buffer[index], "cluster_of"));
  }
  for (std::uint32_t index = 0; index < sample.links._length; ++index) {
    state.links.emplace_back(robot(sample.links._buffer[index].a, "link a"), robot(sample.links._buffer[index].b, "link b"));
  }
  for (std::uint32_t index = 0; index < sample.meetings._length; ++index) {
    const rendezvous_msg_Meeting& in = sample.meetings._buffer[index];
    state.meetings.push_back({in.epoch, robot(in.a, "meeting a"), robot(in.b, "meeting b"),
                              FromPose2D(in.b_in_a_body, "meeting b_in_a_body"), FromPose2D(in.a_odom, "meeting a_odom"),
                              FromPose2D(in.b_odom, "meeting b_odom")});
  }
  for (std::uint32_t index = 0; index < sample.out_of_world._length; ++index) {
    const int id = robot(sample.out_of_world._buffer[index], "out_of_world");
    if (!state.out_of_world.empty() && id <= state.out_of_world.back()) {
      throw WireError("out_of_world " + Text(id) + " after " + Text(state.out_of_world.back()) +
                      ": not in increasing order");
    }
    state.out_of_world.push_back(id);
  }
  return state;
}

void ToWire(const AgentStatus& status, const std::function<void(const rendezvous_msg_AgentStatus&)>& send) {
  std::string frame;
  rendezvous_msg_AgentStatus sample{};
  sample.robot_id = status.robot_id;
  sample.header = Header(status.time_s, frame);
  sample.state = static_cast<rendezvous_msg_AgentState>(status.state);
  sample.leader = status.leader;
  sample.term = status.term;
  sample.goals_selected = status.stats.goals_selected;
  sample.goals_reached = status.stats.goals_reached;
  sample.goals_blacklisted_unreachable = status.stats.goals_blacklisted_unreachable;
  sample.goals_blacklisted_no_progress = status.stats.goals_blacklisted_no_progress;
  sample.recoveries = status.stats.recoveries;
  sample.plans = status.stats.plans;
  sample.virtual_goals_selected = status.stats.virtual_goals_selected;
  sample.bytes_sent = status.bytes_sent;
  sample.merges = status.merges;
  sample.first_virtual_goal_time_s = status.stats.first_virtual_goal_time_s.value_or(-1.0);
  sample.stopped_stuck = status.stats.stopped_stuck;
  sample.stopped_without_frontiers = status.stats.stopped_without_frontiers;
  sample.short_frontiers_since_s = status.stats.short_frontiers_since_s.value_or(-1.0);
  sample.unknown_space_since_s = status.stats.unknown_space_since_s.value_or(-1.0);
  sample.control_gap_max_s = status.control_gap_max_s;
  sample.control_gap_p99_s = status.control_gap_p99_s;
  sample.control_stall_max_s = status.control_stall_max_s;
  sample.control_stall_p99_s = status.control_stall_p99_s;
  sample.control_stall_merging_max_s = status.control_stall_merging_max_s;
  sample.coasting_s = status.coasting_s;
  std::vector<rendezvous_msg_MateFrame> mate_frames;
  for (const auto& [robot, frame] : status.mate_frames) mate_frames.push_back({robot, ToPose2D(frame)});
  sample.mate_frames = View<dds_sequence_rendezvous_msg_MateFrame>(mate_frames);
  send(sample);
}

AgentStatus FromWire(const rendezvous_msg_AgentStatus& sample) {
  AgentStatus status;
  status.robot_id = RobotId(sample.robot_id, "robot_id");
  status.time_s = StampOf(sample.header);
  if (sample.state < rendezvous_msg_STARTING || sample.state > rendezvous_msg_FINISHED) {
    throw WireError("state " + Text(static_cast<int>(sample.state)) + " is not a known AgentState");
  }
  status.state = static_cast<AgentState>(sample.state);
  status.leader = OptionalRobotId(sample.leader, "leader");
  status.term = sample.term;
  status.stats.goals_selected = sample.goals_selected;
  status.stats.goals_reached = sample.goals_reached;
  status.stats.goals_blacklisted_unreachable = sample.goals_blacklisted_unreachable;
  status.stats.goals_blacklisted_no_progress = sample.goals_blacklisted_no_progress;
  status.stats.recoveries = sample.recoveries;
  status.stats.plans = sample.plans;
  status.stats.virtual_goals_selected = sample.virtual_goals_selected;
  status.bytes_sent = sample.bytes_sent;
  if (sample.merges < 0) throw WireError("merges " + Text(sample.merges) + " is negative");
  status.merges = sample.merges;
  if (Finite(sample.first_virtual_goal_time_s, "first_virtual_goal_time_s") >= 0.0) {
    status.stats.first_virtual_goal_time_s = sample.first_virtual_goal_time_s;
  }
  status.stats.stopped_stuck = sample.stopped_stuck;
  status.stats.stopped_without_frontiers = sample.stopped_without_frontiers;
  if (Finite(sample.unknown_space_since_s, "unknown_space_since_s") >= 0.0) {
    status.stats.unknown_space_since_s = sample.unknown_space_since_s;
  }
  if (Finite(sample.short_frontiers_since_s, "short_frontiers_since_s") >= 0.0) {
    status.stats.short_frontiers_since_s = sample.short_frontiers_since_s;
  }
  status.control_gap_max_s = Finite(sample.control_gap_max_s, "control_gap_max_s");
  status.control_gap_p99_s = Finite(sample.control_gap_p99_s, "control_gap_p99_s");
  status.control_stall_max_s = Finite(sample.control_stall_max_s, "control_stall_max_s");
  status.control_stall_p99_s = Finite(sample.control_stall_p99_s, "control_stall_p99_s");
  status.control_stall_merging_max_s = Finite(sample.control_stall_merging_max_s, "control_stall_merging_max_s");
  status.coasting_s = Finite(sample.coasting_s, "coasting_s");
  if (std::min({status.control_gap_max_s, status.control_gap_p99_s, status.control_stall_max_s,
                status.control_stall_p99_s, status.control_stall_merging_max_s, status.coasting_s}) < 0.0) {
    throw WireError("control gaps, stalls or coasting time are negative");
  }
  CheckLength(sample.mate_frames, kMaxRobots, "mate_frames");
  for (std::uint32_t index = 0; index < sample.mate_frames._length; ++index) {
    const rendezvous_msg_MateFrame& in = sample.mate_frames._buffer[index];
    status.mate_frames.emplace_back(RobotId(in.robot_id, "mate_frames robot_id"), FromPose2D(in.frame, "mate_frames frame"));
  }
  return status;
}

void ToWire(const FrontierSet& frontiers, const std::function<void(const rendezvous_msg_FrontierArray&)>& send) {
  std::string frame = MapFrame(frontiers.robot_id);
  std::vector<std::vector<rendezvous_msg_Cell>> real_cells, virtual_cells;
  std::vector<rendezvous_msg_Frontier> out;
  FrontiersToWire(frontiers.real, false, real_cells, out);
  FrontiersToWire(frontiers.virtual_frontiers, true, virtual_cells, out);
  rendezvous_msg_FrontierArray sample{};
  sample.robot_id = frontiers.robot_id;
  sample.header = Header(frontiers.time_s, frame);
  sample.frontiers = View<dds_sequence_rendezvous_msg_Frontier>(out);
  send(sample);
}

FrontierSet FromWire(const rendezvous_msg_FrontierArray& sample) {
  FrontierSet frontiers;
  frontiers.robot_id = RobotId(sample.robot_id, "robot_id");
  frontiers.time_s = StampOf(sample.header);
  for (auto& [frontier, is_virtual] : FrontiersFromWire(sample.frontiers, "frontiers", nullptr)) {
    (is_virtual ? frontiers.virtual_frontiers : frontiers.real).push_back(std::move(frontier));
  }
  return frontiers;
}

void PathToWire(int robot, double time_s, const std::vector<Point2>& points,
                const std::function<void(const rendezvous_msg_Path&)>& send) {
  std::string frame = MapFrame(robot);
  std::vector<rendezvous_msg_PoseStamped> poses;
  for (const Point2& point : points) {
    rendezvous_msg_PoseStamped pose{};
    pose.robot_id = robot;
    pose.header = Header(time_s, frame);
    pose.pose = ToPose({point.x(), point.y(), 0.0});
    poses.push_back(pose);
  }
  rendezvous_msg_Path sample{};
  sample.robot_id = robot;
  sample.header = Header(time_s, frame);
  sample.poses = View<dds_sequence_rendezvous_msg_PoseStamped>(poses);
  send(sample);
}

StampedPath FromWire(const rendezvous_msg_Path& sample) {
  StampedPath path{RobotId(sample.robot_id, "robot_id"), StampOf(sample.header), {}};
  for (std::uint32_t i = 0; i < sample.poses._length; ++i) {
    path.points.push_back(FromPose(sample.poses._buffer[i].pose, "poses").position());
  }
  return path;
}

std::size_t PayloadBytes(const rendezvous_msg_Clock& sample) { return sizeof(sample); }
std::size_t PayloadBytes(const rendezvous_msg_RunStatus& sample) {
  return sizeof(sample) + (sample.end_reason ? std::strlen(sample.end_reason) : 0);
}
std::size_t PayloadBytes(const rendezvous_msg_LinkState& sample) {
  return sizeof(sample) + sample.links._length * sizeof(rendezvous_msg_Link) +
         (sample.cluster_of._length + sample.out_of_world._length) * sizeof(std::int32_t) +
         sample.meetings._length * sizeof(rendezvous_msg_Meeting);
}
std::size_t PayloadBytes(const rendezvous_msg_PoseStamped& sample) { return sizeof(sample); }
std::size_t PayloadBytes(const rendezvous_msg_TwistStamped& sample) { return sizeof(sample); }
std::size_t PayloadBytes(const rendezvous_msg_LaserScan& sample) {
  return sizeof(sample) + sample.ranges._length * sizeof(float);
}
std::size_t PayloadBytes(const rendezvous_msg_AgentStatus& sample) {
  return sizeof(sample) + sample.mate_frames._length * sizeof(rendezvous_msg_MateFrame);
}
std::size_t PayloadBytes(const rendezvous_msg_Election& sample) { return sizeof(sample); }
std::size_t PayloadBytes(const rendezvous_msg_OccupancyGrid& sample) { return sizeof(sample) + sample.data._length; }
std::size_t PayloadBytes(const rendezvous_msg_ExplorationTrace& sample) {
  std::size_t size = sizeof(sample) + sample.poses._length * sizeof(rendezvous_msg_TracePose);
  for (std::uint32_t i = 0; i < sample.virtual_frontiers._length; ++i) {
    size += sample.virtual_frontiers._buffer[i].cells._length * sizeof(rendezvous_msg_Cell);
  }
  return size;
}
std::size_t PayloadBytes(const rendezvous_msg_Path& sample) {
  return sizeof(sample) + sample.poses._length * sizeof(rendezvous_msg_PoseStamped);
}
std::size_t PayloadBytes(const rendezvous_msg_FrontierArray& sample) {
  std::size_t size = sizeof(sample);
  for (std::uint32_t i = 0; i < sample.frontiers._length; ++i) {
    size += sample.frontiers._buffer[i].cells._length * sizeof(rendezvous_msg_Cell);
  }
  return size;
}

}  // namespace rendezvous::wire
