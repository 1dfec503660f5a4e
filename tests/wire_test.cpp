// Tests for the DDS adapter (transport/wire.h) without DDS: every ToWire hands
// its sample to a callback, where FromWire reads it back (the sample's
// sequences live only for the call). Round trips keep the values; samples a
// rogue or broken writer could send are rejected with a WireError that names
// the field.
#include "transport/topics.h"
#include "transport/wire.h"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "agent/exploration_trace.h"
#include "agent/frontier_detector.h"
#include "agent/occupancy_map.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

using wire::WireError;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Wraps a callback handed to ToWire: when the call's statement ends, checks
// that it ran exactly once (a check inside a callback that never runs
// would pass). Use: wire::ToWire(value, MustRun()([&](const auto& sample) {...}));
struct MustRun {
  ~MustRun() { CHECK_MESSAGE(calls == 1, "the callback ran " << calls << " times"); }
  template <typename Body>
  auto operator()(Body body) {
    return [this, body](const auto& sample) {
      ++calls;
      body(sample);
    };
  }
  int calls = 0;
};

double AngleBetween(double a, double b) { return std::abs(NormalizeAngle(a - b)); }

double Probability(float log_odds) { return 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds))); }

// A non-owning sequence view of `values`, as wire.cpp makes them.
template <typename Sequence, typename T>
Sequence ViewOf(std::vector<T>& values) {
  Sequence sequence{};
  sequence._maximum = sequence._length = static_cast<std::uint32_t>(values.size());
  sequence._buffer = values.empty() ? nullptr : values.data();
  sequence._release = false;
  return sequence;
}

// A map of ClosedRoom() seen from two poses, with lidar noise.
OccupancyMap SensedRoom(const OccupancyMapOptions& mapping) {
  const GroundTruthMap world = testing::ClosedRoom();
  LidarOptions lidar;
  lidar.range_m = 4.0;
  std::mt19937_64 rng(7);
  OccupancyMap map(mapping);
  for (const Pose2& pose : {Pose2{2.0, 2.0, 0.3}, Pose2{4.0, 3.5, -2.0}}) {
    map.IntegrateScan(pose, SimulateScan(world, pose, lidar, rng));
  }
  return map;
}

MapSnapshot SnapshotOf(int robot, std::uint32_t epoch, const OccupancyMap& map,
                       std::optional<SharedTrace> trace = std::nullopt) {
  return MapSnapshot{robot, 12.75, epoch, map, std::move(trace)};
}

TEST_CASE("wire: names of topics, partitions and frames") {
  CHECK(dds::RobotTopic(3, "map") == "robot_3/map");
  CHECK(dds::RobotTopic(0, "cmd_vel") == "robot_0/cmd_vel");
  CHECK(dds::SimPartition("p") == "p/sim");
  CHECK(dds::RobotPartition("p", 2) == "p/robot_2");
  CHECK(wire::MapFrame(7) == "robot_7/map");
}

TEST_CASE("wire: times split into sec and nanosec and come back") {
  rendezvous_msg_Time time = wire::ToTime(12.25);
  CHECK(time.sec == 12);
  CHECK(time.nanosec == 250000000u);
  CHECK(wire::FromTime(time) == doctest::Approx(12.25).epsilon(1e-12));

  time = wire::ToTime(0.0);
  CHECK(time.sec == 0);
  CHECK(time.nanosec == 0u);

  // Rounding up to a whole second carries into sec.
  time = wire::ToTime(1.9999999999);
  CHECK(time.sec == 2);
  CHECK(time.nanosec == 0u);

  time = wire::ToTime(-0.5);
  CHECK(time.sec == -1);
  CHECK(time.nanosec == 500000000u);
  CHECK(wire::FromTime(time) == doctest::Approx(-0.5));

  time = wire::ToTime(4321.000000123);
  CHECK(time.sec == 4321);
  CHECK(time.nanosec == 123u);

  CHECK_THROWS_WITH_AS(wire::FromTime({1, 1000000000u}), doctest::Contains("stamp.nanosec"), WireError);
  CHECK_NOTHROW(wire::FromTime({1, 999999999u}));
}

TEST_CASE("wire: a stamped pose round-trips, headings near +-pi included") {
  for (const double theta : {0.0, 0.7, -1.2, M_PI, -M_PI + 1e-9, M_PI - 1e-9, 3.14, -3.14}) {
    CAPTURE(theta);
    const StampedPose pose{3, 17.125, {1.5, -2.25, theta}};
    wire::ToWire(pose, MustRun()([&](const rendezvous_msg_PoseStamped& sample) {
      CHECK(sample.robot_id == 3);
      CHECK(std::string(sample.header.frame_id) == "robot_3/map");
      CHECK(sample.header.stamp.sec == 17);
      CHECK(sample.header.stamp.nanosec == 125000000u);
      const StampedPose back = wire::FromWire(sample);
      CHECK(back.robot_id == 3);
      CHECK(back.time_s == doctest::Approx(17.125));
      CHECK(back.pose.x == 1.5);
      CHECK(back.pose.y == -2.25);
      CHECK(AngleBetween(back.pose.theta, theta) < 1e-9);
      CHECK(back.pose.theta >= -M_PI);
      CHECK(back.pose.theta <= M_PI);
    }));
  }
}

TEST_CASE("wire: a path is a list of stamped poses in the robot's map frame") {
  const std::vector<Point2> points = {{1.0, 2.0}, {3.5, -4.25}, {0.0, 0.0}};
  wire::PathToWire(2, 3.5, points, MustRun()([&](const rendezvous_msg_Path& path) {
    CHECK(path.robot_id == 2);
    CHECK(std::string(path.header.frame_id) == "robot_2/map");
    CHECK(wire::FromTime(path.header.stamp) == doctest::Approx(3.5));
    REQUIRE(path.poses._length == 3u);
    for (std::uint32_t index = 0; index < path.poses._length; ++index) {
      const StampedPose pose = wire::FromWire(path.poses._buffer[index]);
      CHECK(pose.robot_id == 2);
      CHECK(pose.pose.x == points[index].x());
      CHECK(pose.pose.y == points[index].y());
      CHECK(pose.pose.theta == 0.0);
      CHECK(std::string(path.poses._buffer[index].header.frame_id) == "robot_2/map");
    }
  }));
  wire::PathToWire(0, 0.0, {}, MustRun()([&](const rendezvous_msg_Path& path) { CHECK(path.poses._length == 0u); }));
  // And back, as the view process reads it.
  wire::PathToWire(2, 3.5, points, MustRun()([&](const rendezvous_msg_Path& path) {
    const wire::StampedPath back = wire::FromWire(path);
    CHECK(back.robot_id == 2);
    CHECK(back.time_s == doctest::Approx(3.5));
    CHECK(back.points == points);
  }));
}

TEST_CASE("wire: a stamped command round-trips") {
  wire::StampedCommand command;
  command.robot_id = 2;
  command.time_s = 3.5;
  command.command = {0.25, -0.7};
  wire::ToWire(command, MustRun()([&](const rendezvous_msg_TwistStamped& sample) {
    CHECK(std::string(sample.header.frame_id) == "robot_2/base_link");
    CHECK(sample.twist.linear.x == 0.25);
    CHECK(sample.twist.angular.z == -0.7);
    const wire::StampedCommand back = wire::FromWire(sample);
    CHECK(back.robot_id == 2);
    CHECK(back.time_s == doctest::Approx(3.5));
    CHECK(back.command.linear_mps == 0.25);
    CHECK(back.command.angular_rps == -0.7);

    rendezvous_msg_TwistStamped bad = sample;
    bad.twist.angular.z = kNaN;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("twist.angular.z"), WireError);
    bad = sample;
    bad.twist.linear.x = std::numeric_limits<double>::infinity();
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("twist.linear.x"), WireError);
  }));
}

TEST_CASE("wire: a stamped scan round-trips with its pose and whom it follows") {
  for (const int following : {1, -1}) {
    CAPTURE(following);
    StampedScan scan;
    scan.robot_id = 4;
    scan.time_s = 100.5;
    scan.pose = {0.5, 1.25, -2.5};
    scan.scan.angle_min = -M_PI;
    scan.scan.angle_increment = 2.0 * M_PI / 5.0;
    scan.scan.range_max = 8.0;
    scan.scan.ranges = {1.0f, 2.5f, 8.0f, 0.125f, 7.75f};
    scan.following = following;
    wire::ToWire(scan, MustRun()([&](const rendezvous_msg_LaserScan& sample) {
      CHECK(sample.ranges._length == 5u);
      CHECK(sample.angle_max == doctest::Approx(-M_PI + 4 * 2.0 * M_PI / 5.0).epsilon(1e-6));
      const StampedScan back = wire::FromWire(sample);
      CHECK(back.robot_id == 4);
      CHECK(back.time_s == doctest::Approx(100.5));
      CHECK(back.pose.x == 0.5);
      CHECK(back.pose.y == 1.25);
      CHECK(AngleBetween(back.pose.theta, -2.5) < 1e-9);
      CHECK(back.following == following);
      CHECK(back.scan.angle_min == doctest::Approx(-M_PI).epsilon(1e-6));
      CHECK(back.scan.angle_increment == doctest::Approx(2.0 * M_PI / 5.0).epsilon(1e-6));
      CHECK(back.scan.range_max == 8.0);
      CHECK(back.scan.ranges == scan.scan.ranges);
      CHECK(back.scan.IsReturn(0));
      CHECK_FALSE(back.scan.IsReturn(2));
    }));
  }
}

TEST_CASE("wire: beams that saw nothing come back as exactly range_max") {
  StampedScan scan;
  scan.robot_id = 0;
  scan.scan.range_max = 5.0;
  scan.scan.angle_increment = 0.1;
  scan.scan.ranges = {20.0f, std::numeric_limits<float>::infinity(), 4.5f};
  wire::ToWire(scan, MustRun()([&](const rendezvous_msg_LaserScan& sample) {
    const StampedScan back = wire::FromWire(sample);
    CHECK(back.scan.ranges == std::vector<float>{5.0f, 5.0f, 4.5f});
  }));
}

TEST_CASE("wire: a scan without beams, or with a negative or NaN range, is refused") {
  StampedScan scan;
  scan.robot_id = 1;
  scan.scan.range_max = 5.0;
  scan.scan.angle_increment = 0.1;
  wire::ToWire(scan, MustRun()([&](const rendezvous_msg_LaserScan& sample) {
    CHECK(sample.ranges._length == 0u);
    CHECK_THROWS_WITH_AS(wire::FromWire(sample), "ranges is empty: a scan has beams", WireError);
  }));
  scan.scan.ranges = {1.0f, -1.0f, 2.0f};
  wire::ToWire(scan, MustRun()([&](const rendezvous_msg_LaserScan& sample) {
    CHECK_THROWS_WITH_AS(wire::FromWire(sample), "range -1 at beam 1 is not a distance", WireError);
  }));
  scan.scan.ranges = {1.0f, 2.0f, std::numeric_limits<float>::quiet_NaN()};
  wire::ToWire(scan, MustRun()([&](const rendezvous_msg_LaserScan& sample) {
    CHECK_THROWS_WITH_AS(wire::FromWire(sample), doctest::Contains("at beam 2 is not a distance"), WireError);
  }));
}

TEST_CASE("wire: election messages of every kind round-trip") {
  const std::vector<ElectionMessage> messages = {
      {ElectionMessage::Kind::kHeartbeat, 2, 42, -1, -1, ElectionMessage::kNeverHeard},
      {ElectionMessage::Kind::kHeartbeat, 1, 7, 0, -1, 1.5},
      {ElectionMessage::Kind::kCandidacy, 3, 43, -1, 3, 0.0},
      {ElectionMessage::Kind::kVote, 5, 43, 2, 3, 0.25},
  };
  for (const ElectionMessage& message : messages) {
    CAPTURE(static_cast<int>(message.kind));
    wire::ToWire(message, 9.5, MustRun()([&](const rendezvous_msg_Election& sample) {
      CHECK(wire::FromTime(sample.header.stamp) == doctest::Approx(9.5));
      const ElectionMessage back = wire::FromWire(sample);
      CHECK(back.kind == message.kind);
      CHECK(back.sender == message.sender);
      CHECK(back.term == message.term);
      CHECK(back.leader == message.leader);
      CHECK(back.candidate == message.candidate);
      CHECK(back.leader_age_s == message.leader_age_s);
    }));
  }
}

TEST_CASE("wire: a link state round-trips links, clusters, meetings and who is out of the world") {
  LinkState state;
  state.epoch = 7;
  state.time_s = 12.5;
  state.links = {{0, 1}, {1, 3}};
  state.cluster_of = {0, 0, 2, 0};
  state.out_of_world = {1, 3};
  state.meetings = {{4, 0, 1, {1.0, 0.5, 0.25}, {2.0, -1.0, 3.0}, {-0.5, 0.75, -3.1}},
                    {6, 1, 3, {0.0, 2.0, -0.5}, {0.0, 0.0, 0.0}, {5.0, 5.0, 1.0}}};
  wire::ToWire(state, MustRun()([&](const rendezvous_msg_LinkState& sample) {
    CHECK(sample.cluster_of._length == 4u);
    const LinkState back = wire::FromWire(sample);
    CHECK(back.epoch == 7u);
    CHECK(back.time_s == doctest::Approx(12.5));
    CHECK(back.links == state.links);
    CHECK(back.cluster_of == state.cluster_of);
    CHECK(back.out_of_world == state.out_of_world);
    REQUIRE(back.meetings.size() == 2u);
    for (size_t index = 0; index < 2; ++index) {
      const Meeting& in = state.meetings[index];
      const Meeting& out = back.meetings[index];
      CHECK(out.epoch == in.epoch);
      CHECK(out.a == in.a);
      CHECK(out.b == in.b);
      for (const auto& [p, q] : {std::pair{in.b_in_a_body, out.b_in_a_body}, std::pair{in.a_odom, out.a_odom},
                                 std::pair{in.b_odom, out.b_odom}}) {
        CHECK(q.x == p.x);
        CHECK(q.y == p.y);
        CHECK(q.theta == p.theta);
      }
    }
  }));
}

TEST_CASE("wire: an empty link state round-trips") {
  LinkState state;
  state.epoch = 1;
  wire::ToWire(state, MustRun()([&](const rendezvous_msg_LinkState& sample) {
    const LinkState back = wire::FromWire(sample);
    CHECK(back.epoch == 1u);
    CHECK(back.links.empty());
    CHECK(back.cluster_of.empty());
    CHECK(back.meetings.empty());
    CHECK(back.out_of_world.empty());
  }));
}

TEST_CASE("wire: an agent status round-trips state, leader, term, counters and mate frames") {
  AgentStatus status;
  status.robot_id = 6;
  status.time_s = 88.5;
  status.state = AgentState::kFollowing;
  status.leader = 0;
  status.term = 5;
  status.stats = {1, 2, 3, 4, 5, 6, 7, 321.5, true, false, 400.25, 512.5};
  status.bytes_sent = 123456789012ull;
  status.mate_frames = {{2, {1.5, -3.25, 0.125}}, {7, {-40.0, 12.0, -3.0}}};
  status.control_gap_max_s = 4.5;
  status.control_gap_p99_s = 0.25;
  status.control_stall_max_s = 0.75;
  status.control_stall_p99_s = 0.125;
  status.control_stall_merging_max_s = 0.5;
  status.coasting_s = 3.5;
  wire::ToWire(status, MustRun()([&](const rendezvous_msg_AgentStatus& sample) {
    CHECK(sample.state == rendezvous_msg_FOLLOWING);
    const AgentStatus back = wire::FromWire(sample);
    REQUIRE(back.mate_frames.size() == 2);
    CHECK(back.mate_frames[0].first == 2);
    CHECK(back.mate_frames[0].second.x == 1.5);
    CHECK(back.mate_frames[0].second.y == -3.25);
    CHECK(back.mate_frames[0].second.theta == 0.125);
    CHECK(back.mate_frames[1].first == 7);
    CHECK(back.mate_frames[1].second.x == -40.0);
    CHECK(back.mate_frames[1].second.theta == -3.0);
    CHECK(back.robot_id == 6);
    CHECK(back.time_s == doctest::Approx(88.5));
    CHECK(back.state == AgentState::kFollowing);
    CHECK(back.leader == 0);
    CHECK(back.term == 5u);
    CHECK(back.stats.goals_selected == 1);
    CHECK(back.stats.goals_reached == 2);
    CHECK(back.stats.goals_blacklisted_unreachable == 3);
    CHECK(back.stats.goals_blacklisted_no_progress == 4);
    CHECK(back.stats.recoveries == 5);
    CHECK(back.stats.plans == 6);
    CHECK(back.stats.virtual_goals_selected == 7);
    CHECK(back.stats.first_virtual_goal_time_s == 321.5);
    CHECK(back.stats.stopped_stuck);
    CHECK_FALSE(back.stats.stopped_without_frontiers);
    CHECK(back.stats.short_frontiers_since_s == 400.25);
    CHECK(back.stats.unknown_space_since_s == 512.5);
    CHECK(back.bytes_sent == 123456789012ull);
    CHECK(back.control_gap_max_s == 4.5);
    CHECK(back.control_gap_p99_s == 0.25);
    CHECK(back.control_stall_max_s == 0.75);
    CHECK(back.control_stall_p99_s == 0.125);
    CHECK(back.control_stall_merging_max_s == 0.5);
    CHECK(back.coasting_s == 3.5);
  }));

  // Every state, and no leader.
  for (const AgentState state :
       {AgentState::kStarting, AgentState::kExploring, AgentState::kFollowing, AgentState::kFinished}) {
    status.state = state;
    status.leader = -1;
    wire::ToWire(status, MustRun()([&](const rendezvous_msg_AgentStatus& sample) {
      const AgentStatus back = wire::FromWire(sample);
      CHECK(back.state == state);
      CHECK(back.leader == -1);
    }));
  }
  // No virtual goal yet travels as a negative time and comes back as none;
  // a non-finite one is a wire error.
  status.stats.first_virtual_goal_time_s.reset();
  wire::ToWire(status, MustRun()([&](const rendezvous_msg_AgentStatus& sample) {
    CHECK(sample.first_virtual_goal_time_s < 0.0);
    CHECK_FALSE(wire::FromWire(sample).stats.first_virtual_goal_time_s.has_value());
    rendezvous_msg_AgentStatus bad = sample;
    bad.first_virtual_goal_time_s = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(wire::FromWire(bad), WireError);
  }));
}

TEST_CASE("wire: a map snapshot round-trips every cell's class, compressed") {
  const OccupancyMapOptions mapping;
  const OccupancyMap map = SensedRoom(mapping);
  const CellBox box = map.KnownBox();
  REQUIRE(box.CellCount() > 5000);
  wire::MapToWire(SnapshotOf(3, 9, map), MustRun()([&](const rendezvous_msg_OccupancyGrid& grid) {
    CHECK(grid.robot_id == 3);
    CHECK(grid.epoch == 9u);
    CHECK(std::string(grid.encoding) == "zlib");
    CHECK(std::string(grid.header.frame_id) == "robot_3/map");
    CHECK(grid.info.width == static_cast<std::uint32_t>(box.width));
    CHECK(grid.info.height == static_cast<std::uint32_t>(box.height));
    CHECK(grid.info.resolution == doctest::Approx(0.05));
    CHECK(grid.info.origin.position.x == doctest::Approx(box.min.x * 0.05));
    CHECK(grid.info.origin.position.y == doctest::Approx(box.min.y * 0.05));
    // Even a map of few, noisy scans (varied percent values) compresses.
    CHECK(grid.data._length > 0u);
    CHECK(grid.data._length * 2u < grid.info.width * grid.info.height);

    const wire::ReceivedMap received = wire::MapFromWire(grid, mapping);
    CHECK(received.robot_id == 3);
    CHECK(received.epoch == 9u);
    CHECK(received.time_s == doctest::Approx(12.75));
    CHECK(received.map.KnownBox() == box);
    CHECK(received.map.known_cell_count() == map.known_cell_count());
    int class_mismatches = 0, free_cells = 0, occupied_cells = 0;
    double worst_probability_error = 0.0, worst_log_odds_error_near_half = 0.0;
    for (int flat = 0; flat < box.CellCount(); ++flat) {
      const CellIndex cell = box.Unflat(flat);
      const CellClass original = map.ClassOf(cell);
      class_mismatches += received.map.ClassOf(cell) != original;
      free_cells += original == CellClass::kFree;
      occupied_cells += original == CellClass::kOccupied;
      if (original == CellClass::kUnknown) {
        CHECK(received.map.LogOddsOf(cell) == 0.0f);
        continue;
      }
      const float before = map.LogOddsOf(cell), after = received.map.LogOddsOf(cell);
      worst_probability_error = std::max(worst_probability_error, std::abs(Probability(before) - Probability(after)));
      // Percent steps are finest in log-odds near p = 0.5.
      if (std::abs(before) <= 1.5f) {
        worst_log_odds_error_near_half = std::max(worst_log_odds_error_near_half, std::abs(double{before} - after));
      }
    }
    CHECK(class_mismatches == 0);
    CHECK(free_cells > 1000);
    CHECK(occupied_cells > 50);
    CHECK(worst_probability_error <= 0.005 + 1e-6);
    CHECK(worst_log_odds_error_near_half < 0.05);
  }));
}

TEST_CASE("wire: map cells built from known values come back at their percent") {
  const OccupancyMapOptions mapping;
  // A 3 x 2 box away from the origin, with an unknown cell in it.
  const CellBox box{{-7, 4}, 3, 2};
  const std::vector<float> log_odds = {-2.0f, -0.2f, 0.0f, 0.85f, 3.5f, 0.0f};
  const std::vector<CellClass> classes = {CellClass::kFree,     CellClass::kFree,     CellClass::kUnknown,
                                          CellClass::kOccupied, CellClass::kOccupied, CellClass::kFree};
  const OccupancyMap map = OccupancyMap::FromCells(mapping, box, log_odds, classes);
  wire::MapToWire(SnapshotOf(0, 1, map), MustRun()([&](const rendezvous_msg_OccupancyGrid& grid) {
    const wire::ReceivedMap received = wire::MapFromWire(grid, mapping);
    REQUIRE(received.map.KnownBox() == box);
    for (int flat = 0; flat < box.CellCount(); ++flat) {
      CAPTURE(flat);
      const CellIndex cell = box.Unflat(flat);
      CHECK(received.map.ClassOf(cell) == classes[flat]);
      if (classes[flat] == CellClass::kUnknown) continue;
      const double percent_before = std::lround(100.0 * Probability(log_odds[flat]));
      CHECK(100.0 * Probability(received.map.LogOddsOf(cell)) == doctest::Approx(percent_before).epsilon(0.001));
    }
    // -2 is 12 %, whose log-odds is within 0.01 of -2; 0 stays 0 (free).
    CHECK(received.map.LogOddsOf(box.Unflat(0)) == doctest::Approx(-2.0f).epsilon(0.01));
    CHECK(received.map.LogOddsOf(box.Unflat(5)) == 0.0f);
  }));
}

TEST_CASE("wire: a mostly free map compresses to a small fraction of its cells") {
  const OccupancyMapOptions mapping;
  // 300 x 200 cells of saturated free space with a wall row and unknown corner.
  const CellBox box{{-150, -100}, 300, 200};
  std::vector<float> log_odds(box.CellCount(), mapping.log_odds_min);
  std::vector<CellClass> classes(box.CellCount(), CellClass::kFree);
  for (int flat = 0; flat < box.CellCount(); ++flat) {
    const CellIndex cell = box.Unflat(flat);
    if (cell.y == 20) {
      log_odds[flat] = mapping.log_odds_max;
      classes[flat] = CellClass::kOccupied;
    } else if (cell.x > 100 && cell.y > 50) {
      log_odds[flat] = 0.0f;
      classes[flat] = CellClass::kUnknown;
    }
  }
  const OccupancyMap map = OccupancyMap::FromCells(mapping, box, log_odds, classes);
  wire::MapToWire(SnapshotOf(0, 1, map), MustRun()([&](const rendezvous_msg_OccupancyGrid& grid) {
    CHECK(std::string(grid.encoding) == "zlib");
    CHECK(grid.info.width * grid.info.height == 60000u);
    CHECK(grid.data._length * 50u < grid.info.width * grid.info.height);
    const wire::ReceivedMap received = wire::MapFromWire(grid, mapping);
    CHECK(received.map.KnownBox() == box);
    CHECK(received.map.known_cell_count() == map.known_cell_count());
    CHECK(received.map.ClassOf({0, 20}) == CellClass::kOccupied);
    CHECK(received.map.ClassOf({0, 19}) == CellClass::kFree);
    CHECK(received.map.ClassOf({120, 60}) == CellClass::kUnknown);
  }));
}

TEST_CASE("wire: an empty map round-trips as an empty map") {
  const OccupancyMapOptions mapping;
  const OccupancyMap map(mapping);
  wire::MapToWire(SnapshotOf(1, 2, map), MustRun()([&](const rendezvous_msg_OccupancyGrid& grid) {
    CHECK(grid.info.width == 0u);
    CHECK(grid.info.height == 0u);
    const wire::ReceivedMap received = wire::MapFromWire(grid, mapping);
    CHECK(received.map.known_cell_count() == 0);
    CHECK(received.map.KnownBox().CellCount() == 0);
  }));
}

TEST_CASE("wire: an exploration trace round-trips its poses and virtual frontiers") {
  const OccupancyMapOptions mapping;
  const ExplorationTraceOptions trace_options;
  const std::vector<TracePose> poses = {{2.0, {0.5, 0.25}}, {4.0, {1.5, -0.75}}, {6.5, {-2.0, 3.0}}};
  std::vector<Frontier> frontiers = {MakeFrontier({{10, 10}, {11, 10}, {12, 11}}, mapping.resolution_m),
                                     MakeFrontier({{-40, 5}, {-40, 6}}, mapping.resolution_m)};
  const SharedTrace trace{poses, frontiers};
  const OccupancyMap map(mapping);
  wire::TraceToWire(SnapshotOf(2, 5, map, trace), MustRun()([&](const rendezvous_msg_ExplorationTrace& sample) {
    CHECK(sample.valid);
    CHECK(sample.robot_id == 2);
    CHECK(sample.epoch == 5u);
    CHECK(sample.resolution == mapping.resolution_m);
    CHECK(sample.poses._length == 3u);
    REQUIRE(sample.virtual_frontiers._length == 2u);
    CHECK(sample.virtual_frontiers._buffer[0].is_virtual);

    const wire::ReceivedTrace received = wire::TraceFromWire(sample, mapping);
    CHECK(received.robot_id == 2);
    CHECK(received.epoch == 5u);
    REQUIRE(received.trace);
    REQUIRE(received.trace->poses.size() == poses.size());
    for (size_t index = 0; index < poses.size(); ++index) {
      CHECK(received.trace->poses[index].time_s == poses[index].time_s);
      CHECK(received.trace->poses[index].position == poses[index].position);
    }
    REQUIRE(received.trace->virtual_frontiers.size() == frontiers.size());
    for (size_t index = 0; index < frontiers.size(); ++index) {
      const Frontier& out = received.trace->virtual_frontiers[index];
      CHECK(out.cells == frontiers[index].cells);
      CHECK(out.length_m == frontiers[index].length_m);
      CHECK(out.centroid == frontiers[index].centroid);
    }
    // Merged, it covers the discs of its poses.
    ExplorationTrace merged(mapping.resolution_m, trace_options);
    merged.MergeFrom(*received.trace, Pose2{});
    CHECK(merged.Covers(Point2(0.5, 0.25)));
    CHECK(merged.Covers(Point2(-2.0, 4.4)));
    CHECK_FALSE(merged.Covers(Point2(-2.0, 4.6)));
  }));
}

TEST_CASE("wire: a trace that forgot poses into virtual frontiers round-trips them") {
  // A robot that drove along a free corridor long enough to forget its
  // first poses has virtual frontiers; they come through cell for cell.
  const OccupancyMapOptions mapping;
  ExplorationTraceOptions trace_options;
  trace_options.decay_time_s = 20.0;
  trace_options.poses_per_virtual_frontier = 2;
  const GroundTruthMap world = testing::WorldFromText({"##############################",
                                                      "#............................#",
                                                      "#............................#",
                                                      "#............................#",
                                                      "#............................#",
                                                      "##############################"},
                                                     0.5);
  LidarOptions lidar;
  lidar.range_m = 8.0;
  std::mt19937_64 rng(3);
  OccupancyMap map(mapping);
  ExplorationTrace trace(mapping.resolution_m, trace_options);
  for (int step = 0; step <= 60; ++step) {
    const double time_s = step * 1.0;
    const Pose2 pose{1.0 + 0.2 * step, 1.5, 0.0};
    if (step % 2 == 0) map.IntegrateScan(pose, SimulateScan(world, pose, lidar, rng));
    trace.Update(time_s, pose.position(), map);
  }
  REQUIRE_FALSE(trace.virtual_frontiers().empty());
  REQUIRE_FALSE(trace.remembered_poses().empty());
  wire::TraceToWire(SnapshotOf(0, 3, map, trace.Shared()), MustRun()([&](const rendezvous_msg_ExplorationTrace& sample) {
    const wire::ReceivedTrace received = wire::TraceFromWire(sample, mapping);
    REQUIRE(received.trace);
    REQUIRE(received.trace->poses.size() == trace.remembered_poses().size());
    for (size_t index = 0; index < trace.remembered_poses().size(); ++index) {
      CHECK(received.trace->poses[index].time_s == trace.remembered_poses()[index].time_s);
      CHECK(received.trace->poses[index].position == trace.remembered_poses()[index].position);
    }
    REQUIRE(received.trace->virtual_frontiers.size() == trace.virtual_frontiers().size());
    for (size_t index = 0; index < trace.virtual_frontiers().size(); ++index) {
      CHECK(received.trace->virtual_frontiers[index].cells == trace.virtual_frontiers()[index].cells);
      CHECK(received.trace->virtual_frontiers[index].length_m == trace.virtual_frontiers()[index].length_m);
    }
  }));
}

TEST_CASE("wire: a snapshot without a trace sends valid = false and reads back none") {
  const OccupancyMapOptions mapping;
  const OccupancyMap map(mapping);
  wire::TraceToWire(SnapshotOf(4, 8, map), MustRun()([&](const rendezvous_msg_ExplorationTrace& sample) {
    CHECK_FALSE(sample.valid);
    CHECK(sample.poses._length == 0u);
    CHECK(sample.virtual_frontiers._length == 0u);
    const wire::ReceivedTrace received = wire::TraceFromWire(sample, mapping);
    CHECK(received.robot_id == 4);
    CHECK(received.epoch == 8u);
    CHECK_FALSE(received.trace.has_value());
  }));
}

TEST_CASE("wire: malformed poses, commands and scans are rejected naming the field") {
  wire::ToWire(StampedPose{1, 2.0, {1.0, 2.0, 0.5}}, [&](const rendezvous_msg_PoseStamped& sample) {
    rendezvous_msg_PoseStamped bad = sample;
    bad.robot_id = -5;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("robot_id -5"), WireError);
    bad.robot_id = 5000;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("robot_id 5000"), WireError);
    bad.robot_id = static_cast<std::int32_t>(wire::kMaxRobots);
    CHECK_THROWS_AS(wire::FromWire(bad), WireError);
    bad.robot_id = static_cast<std::int32_t>(wire::kMaxRobots) - 1;
    CHECK_NOTHROW(wire::FromWire(bad));

    bad = sample;
    bad.pose.position.x = kNaN;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("pose is not finite"), WireError);
    bad = sample;
    bad.pose.orientation.w = kNaN;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("pose"), WireError);
    bad = sample;
    bad.pose.orientation = {0.0, 0.0, 0.0, 0.0};  // Never set: no heading (it once read as 0).
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("orientation is not a unit quaternion (norm 0)"),
                         WireError);
    bad = sample;
    bad.header.stamp.nanosec = 1000000000u;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("stamp.nanosec"), WireError);
  });

  wire::ToWire(wire::StampedCommand{1, 0.0, {0.1, 0.0}}, [&](const rendezvous_msg_TwistStamped& sample) {
    rendezvous_msg_TwistStamped bad = sample;
    bad.robot_id = -1;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("robot_id"), WireError);
  });

  StampedScan scan;
  scan.robot_id = 0;
  scan.scan.range_max = 5.0;
  scan.scan.angle_increment = 0.5;
  scan.scan.ranges = {1.0f, 2.0f, 3.0f};
  wire::ToWire(scan, MustRun()([&](const rendezvous_msg_LaserScan& sample) {
    REQUIRE_NOTHROW(wire::FromWire(sample));
    rendezvous_msg_LaserScan bad = sample;
    bad.ranges._buffer = nullptr;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("ranges has no buffer"), WireError);
    // The length is checked before the buffer is read, so a short buffer
    // claiming too many beams is safe to pass.
    bad = sample;
    bad.ranges._length = bad.ranges._maximum = wire::kMaxBeams + 1;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("ranges has 65537 elements"), WireError);
    bad = sample;
    bad.following = -2;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("following -2"), WireError);
    bad = sample;
    bad.sensor_pose.position.y = kNaN;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("sensor_pose"), WireError);
    bad = sample;
    bad.range_max = 0.0f;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("range_max"), WireError);
    bad.range_max = 2000.0f;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("range_max"), WireError);
    bad = sample;
    bad.angle_increment = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("angle_increment"), WireError);
  }));
}

TEST_CASE("wire: malformed occupancy grids are rejected naming the field") {
  const OccupancyMapOptions mapping;
  const OccupancyMap map = SensedRoom(mapping);
  wire::MapToWire(SnapshotOf(1, 1, map), MustRun()([&](const rendezvous_msg_OccupancyGrid& grid) {
    REQUIRE_NOTHROW(wire::MapFromWire(grid, mapping));

    rendezvous_msg_OccupancyGrid bad = grid;
    bad.robot_id = 5000;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("robot_id 5000"), WireError);

    // zlib with garbage in it.
    std::vector<std::uint8_t> garbage(64);
    for (size_t index = 0; index < garbage.size(); ++index) garbage[index] = static_cast<std::uint8_t>(index * 37 + 11);
    bad = grid;
    bad.data = ViewOf<dds_sequence_octet>(garbage);
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("data does not inflate"), WireError);

    // Valid zlib of another size: one row fewer, one row more.
    bad = grid;
    bad.info.height = grid.info.height - 1;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("data does not inflate"), WireError);
    bad.info.height = grid.info.height + 1;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("data does not inflate"), WireError);

    bad = grid;
    std::string png = "png";
    bad.encoding = png.data();
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("encoding 'png'"), WireError);
    bad.encoding = nullptr;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("encoding"), WireError);

    // Too many cells: rejected before anything is allocated.
    bad = grid;
    bad.info.width = 1u << 16;
    bad.info.height = 1u << 16;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("info.width x info.height"), WireError);

    bad = grid;
    bad.info.resolution = 0.1f;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("info.resolution"), WireError);
    OccupancyMapOptions other_team = mapping;
    other_team.resolution_m = 0.1;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(grid, other_team), doctest::Contains("info.resolution"), WireError);

    bad = grid;
    bad.data._buffer = nullptr;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("data has no buffer"), WireError);

    bad = grid;
    bad.info.origin.position.x = kNaN;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("info.origin"), WireError);
  }));
}

TEST_CASE("wire: raw occupancy grids are read as they are, and out-of-range values rejected") {
  const OccupancyMapOptions mapping;
  const OccupancyMap map(mapping);
  wire::MapToWire(SnapshotOf(1, 1, map), MustRun()([&](const rendezvous_msg_OccupancyGrid& grid) {
    std::string raw = "raw";
    // 4 x 2 cells from cell (0, 0): unknown, 0 %, 50 %, 100 %, then 12 %, 80 %, unknown, 3 %.
    std::vector<std::uint8_t> cells = {0xff, 0, 50, 100, 12, 80, 0xff, 3};
    rendezvous_msg_OccupancyGrid sample = grid;
    sample.encoding = raw.data();
    sample.info.width = 4;
    sample.info.height = 2;
    sample.info.origin.position.x = 0.0;
    sample.info.origin.position.y = 0.0;
    sample.data = ViewOf<dds_sequence_octet>(cells);
    const wire::ReceivedMap received = wire::MapFromWire(sample, mapping);
    CHECK(received.map.KnownBox() == CellBox{{0, 0}, 4, 2});
    CHECK(received.map.known_cell_count() == 6);
    CHECK(received.map.ClassOf({0, 0}) == CellClass::kUnknown);
    CHECK(received.map.ClassOf({1, 0}) == CellClass::kFree);
    CHECK(received.map.ClassOf({2, 0}) == CellClass::kFree);
    CHECK(received.map.ClassOf({3, 0}) == CellClass::kOccupied);
    CHECK(received.map.ClassOf({0, 1}) == CellClass::kFree);
    CHECK(received.map.ClassOf({1, 1}) == CellClass::kOccupied);
    CHECK(received.map.ClassOf({2, 1}) == CellClass::kUnknown);
    CHECK(received.map.ClassOf({3, 1}) == CellClass::kFree);
    CHECK(received.map.LogOddsOf({2, 0}) == 0.0f);
    CHECK(received.map.LogOddsOf({1, 1}) == doctest::Approx(std::log(0.8 / 0.2)).epsilon(1e-5));
    // Clamped to the map's bounds.
    CHECK(received.map.LogOddsOf({3, 0}) == mapping.log_odds_max);
    CHECK(received.map.LogOddsOf({1, 0}) == mapping.log_odds_min);

    rendezvous_msg_OccupancyGrid bad = sample;
    std::vector<std::uint8_t> out_of_range = cells;
    out_of_range[3] = 120;
    bad.data = ViewOf<dds_sequence_octet>(out_of_range);
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("data holds 120"), WireError);
    out_of_range[3] = static_cast<std::uint8_t>(-2);
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("data holds -2"), WireError);

    bad = sample;
    bad.info.width = 3;
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("data has 8 cells"), WireError);
  }));
}

TEST_CASE("wire: malformed traces are rejected naming the field") {
  const OccupancyMapOptions mapping;
  const std::vector<TracePose> poses = {{2.0, {0.5, 0.25}}, {4.0, {1.5, -0.75}}};
  const SharedTrace trace{poses, {MakeFrontier({{1, 1}, {2, 1}}, mapping.resolution_m)}};
  const OccupancyMap map(mapping);
  wire::TraceToWire(SnapshotOf(2, 5, map, trace), MustRun()([&](const rendezvous_msg_ExplorationTrace& sample) {
    REQUIRE_NOTHROW(wire::TraceFromWire(sample, mapping));
    rendezvous_msg_ExplorationTrace bad = sample;
    bad.resolution = 0.1;
    CHECK_THROWS_WITH_AS(wire::TraceFromWire(bad, mapping), doctest::Contains("trace resolution"),
                         WireError);

    std::vector<rendezvous_msg_TracePose> unordered = {{4.0, 0.0, 0.0}, {2.0, 1.0, 1.0}};
    bad = sample;
    bad.poses = ViewOf<dds_sequence_rendezvous_msg_TracePose>(unordered);
    CHECK_THROWS_WITH_AS(wire::TraceFromWire(bad, mapping), doctest::Contains("time order"),
                         WireError);

    std::vector<rendezvous_msg_TracePose> not_finite = {{1.0, kNaN, 0.0}};
    bad.poses = ViewOf<dds_sequence_rendezvous_msg_TracePose>(not_finite);
    CHECK_THROWS_WITH_AS(wire::TraceFromWire(bad, mapping), doctest::Contains("trace pose x"),
                         WireError);

    bad = sample;
    bad.poses._buffer = nullptr;
    CHECK_THROWS_WITH_AS(wire::TraceFromWire(bad, mapping), doctest::Contains("trace poses has no buffer"),
                         WireError);

    bad = sample;
    bad.robot_id = -3;
    CHECK_THROWS_WITH_AS(wire::TraceFromWire(bad, mapping), doctest::Contains("robot_id -3"),
                         WireError);

    // A frontier with cells but no buffer.
    std::vector<rendezvous_msg_Frontier> frontiers(sample.virtual_frontiers._buffer,
                                                   sample.virtual_frontiers._buffer + sample.virtual_frontiers._length);
    frontiers[0].cells._buffer = nullptr;
    bad = sample;
    bad.virtual_frontiers = ViewOf<dds_sequence_rendezvous_msg_Frontier>(frontiers);
    CHECK_THROWS_WITH_AS(wire::TraceFromWire(bad, mapping),
                         doctest::Contains("virtual frontier cells has no buffer"), WireError);

    // Poses far apart would make the receiver allocate a grid spanning them.
    std::vector<rendezvous_msg_TracePose> far_apart = {{1.0, 0.0, 0.0}, {2.0, 2000.0, 2000.0}};
    bad = sample;
    bad.poses = ViewOf<dds_sequence_rendezvous_msg_TracePose>(far_apart);
    CHECK_THROWS_WITH_AS(wire::TraceFromWire(bad, mapping), doctest::Contains("trace poses span"),
                         WireError);
    std::vector<rendezvous_msg_TracePose> far_off = {{1.0, 1e6, 0.0}};
    bad.poses = ViewOf<dds_sequence_rendezvous_msg_TracePose>(far_off);
    CHECK_THROWS_AS(wire::TraceFromWire(bad, mapping), WireError);
  }));
}

TEST_CASE("wire: an occupied cell barely above even odds stays occupied, and a far-off origin is refused") {
  const OccupancyMapOptions mapping;
  const CellBox box{{0, 0}, 2, 1};
  // From -2: four hits and seven misses leave a tiny positive log-odds (occupied).
  const OccupancyMap map = OccupancyMap::FromCells(mapping, box, {2.98e-8f, -1e-8f},
                                                   {CellClass::kOccupied, CellClass::kFree});
  wire::MapToWire(SnapshotOf(0, 1, map), MustRun()([&](const rendezvous_msg_OccupancyGrid& grid) {
    const wire::ReceivedMap received = wire::MapFromWire(grid, mapping);
    CHECK(received.map.ClassOf({0, 0}) == CellClass::kOccupied);
    CHECK(received.map.ClassOf({1, 0}) == CellClass::kFree);
    rendezvous_msg_OccupancyGrid bad = grid;
    bad.info.origin.position.x = 2147483600 * 0.05;
    CHECK_THROWS_AS(wire::MapFromWire(bad, mapping), WireError);
    bad.info.origin.position.x = 5e7;  // Beyond 2^30 cells of 5 cm.
    CHECK_THROWS_WITH_AS(wire::MapFromWire(bad, mapping), doctest::Contains("info.origin"), WireError);
  }));
}

TEST_CASE("wire: malformed election, status and link state samples are rejected naming the field") {
  wire::ToWire(ElectionMessage{ElectionMessage::Kind::kHeartbeat, 1, 3, 0, -1, 0.5}, 1.0,
               MustRun()([&](const rendezvous_msg_Election& sample) {
                 REQUIRE_NOTHROW(wire::FromWire(sample));
                 rendezvous_msg_Election bad = sample;
                 bad.kind = static_cast<rendezvous_msg_ElectionKind>(7);
                 CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("kind 7"), WireError);
                 bad = sample;
                 bad.sender = -1;
                 CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("sender -1"), WireError);
                 bad = sample;
                 bad.leader = 4096;
                 CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("leader 4096"), WireError);
                 bad = sample;
                 bad.candidate = -7;
                 CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("candidate -7"), WireError);
                 bad = sample;
                 bad.leader_age_s = -1.0;
                 CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("leader_age_s"), WireError);
                 bad.leader_age_s = kNaN;
                 CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("leader_age_s"), WireError);
               }));

  AgentStatus status;
  status.robot_id = 2;
  wire::ToWire(status, MustRun()([&](const rendezvous_msg_AgentStatus& sample) {
    REQUIRE_NOTHROW(wire::FromWire(sample));
    rendezvous_msg_AgentStatus bad = sample;
    bad.state = static_cast<rendezvous_msg_AgentState>(9);
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("state 9"), WireError);
    bad = sample;
    bad.leader = -4;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("leader -4"), WireError);
  }));
  status.mate_frames = {{1, {0.0, 0.0, 0.0}}};
  wire::ToWire(status, MustRun()([&](const rendezvous_msg_AgentStatus& sample) {
    REQUIRE_NOTHROW(wire::FromWire(sample));
    rendezvous_msg_AgentStatus bad = sample;
    rendezvous_msg_MateFrame frame = sample.mate_frames._buffer[0];
    bad.mate_frames._buffer = &frame;
    frame.robot_id = -2;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("mate_frames robot_id -2"), WireError);
    frame = sample.mate_frames._buffer[0];
    frame.frame.theta = kNaN;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("mate_frames frame"), WireError);
    bad.mate_frames._length = wire::kMaxRobots + 1;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("mate_frames has 1025 elements"), WireError);
  }));

  LinkState state;
  state.epoch = 2;
  state.links = {{0, 1}};
  state.cluster_of = {0, 0, 2};
  state.meetings = {{2, 0, 1, {}, {}, {}}};
  wire::ToWire(state, MustRun()([&](const rendezvous_msg_LinkState& sample) {
    REQUIRE_NOTHROW(wire::FromWire(sample));
    std::vector<rendezvous_msg_Link> links = {{0, 1}, {2, 5}};
    rendezvous_msg_LinkState bad = sample;
    bad.links = ViewOf<dds_sequence_rendezvous_msg_Link>(links);
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("link b 5 is not a robot of 3"), WireError);
    links = {{-1, 0}};
    bad.links = ViewOf<dds_sequence_rendezvous_msg_Link>(links);
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("link a -1"), WireError);

    std::vector<std::int32_t> cluster_of = {0, 0, 3};
    bad = sample;
    bad.cluster_of = ViewOf<dds_sequence_long>(cluster_of);
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("cluster_of 3"), WireError);

    std::vector<std::int32_t> out_of_world = {1, 3};
    bad = sample;
    bad.out_of_world = ViewOf<dds_sequence_long>(out_of_world);
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("out_of_world 3 is not a robot of 3"), WireError);
    out_of_world = {1, 1};
    bad.out_of_world = ViewOf<dds_sequence_long>(out_of_world);
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("out_of_world 1 after 1: not in increasing order"),
                         WireError);
    out_of_world = {0, 2};
    bad.out_of_world = ViewOf<dds_sequence_long>(out_of_world);
    CHECK(wire::FromWire(bad).out_of_world == std::vector<int>{0, 2});

    std::vector<rendezvous_msg_Meeting> meetings(sample.meetings._buffer,
                                                 sample.meetings._buffer + sample.meetings._length);
    meetings[0].b = 3;
    bad = sample;
    bad.meetings = ViewOf<dds_sequence_rendezvous_msg_Meeting>(meetings);
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("meeting b 3"), WireError);
    meetings[0].b = 1;
    meetings[0].a_odom.theta = kNaN;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("meeting a_odom"), WireError);

    bad = sample;
    bad.cluster_of._length = bad.cluster_of._maximum = wire::kMaxRobots + 1;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("cluster_of has 1025 elements"), WireError);

    bad = sample;
    bad.header.stamp.nanosec = 2000000000u;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("stamp.nanosec"), WireError);
  }));
}

TEST_CASE("wire: samples that decode but cannot be true of the team and run are rejected naming the field") {
  const wire::TeamBounds bounds{3, 600.0};
  // Stamps: inside the run, and not far ahead of the clock.
  wire::CheckStamp(12.0, 10.0, bounds, "odometry time_s");
  wire::CheckStamp(12.0, -1.0, bounds, "odometry time_s");
  CHECK_THROWS_WITH_AS(wire::CheckStamp(2e9, -1.0, bounds, "odometry time_s"),
                       "odometry time_s 2e+09 s is outside the run [0, 600] s", WireError);
  CHECK_THROWS_WITH_AS(wire::CheckStamp(-1.0, -1.0, bounds, "status time_s"),
                       "status time_s -1 s is outside the run [0, 600] s", WireError);
  CHECK_THROWS_WITH_AS(wire::CheckStamp(20.0, 10.0, bounds, "odometry time_s"),
                       "odometry time_s 20 s is ahead of the clock (10 s)", WireError);
  // The clock: forward by at most two minutes at a time, and never past the run.
  wire::CheckClock(0.0, -1.0, bounds);
  wire::CheckClock(100.0, 10.0, bounds);
  CHECK_THROWS_WITH_AS(wire::CheckClock(500.0, 10.0, bounds), "clock 500 s jumps ahead of 10 s by more than 120 s",
                       WireError);
  CHECK_THROWS_AS(wire::CheckClock(2e9, -1.0, bounds), WireError);
  CHECK_THROWS_AS(wire::CheckClock(kNaN, -1.0, bounds), WireError);
  // Ids and leaders inside the team.
  LinkState state;
  state.cluster_of = {0, 0, 2};
  state.links = {{0, 1}};
  wire::CheckTeam(state, bounds);
  state.links = {{0, 17}};
  CHECK_THROWS_WITH_AS(wire::CheckTeam(state, bounds), "link 17 is not a robot of the team (3 robots)", WireError);
  state.links.clear();
  state.cluster_of = {0, 0};
  CHECK_THROWS_WITH_AS(wire::CheckTeam(state, bounds), "cluster_of has 2 robots, not 3", WireError);
  state.cluster_of = {0, 5, 0};
  CHECK_THROWS_AS(wire::CheckTeam(state, bounds), WireError);
  AgentStatus status;
  status.robot_id = 1;
  wire::CheckTeam(status, bounds);  // Leader -1: electing.
  status.leader = 777;
  CHECK_THROWS_WITH_AS(wire::CheckTeam(status, bounds), "leader 777 is not a robot of the team (3 robots)", WireError);
  status.leader = 2;
  status.mate_frames = {{9, Pose2{}}};
  CHECK_THROWS_AS(wire::CheckTeam(status, bounds), WireError);
  // A map: at most what the building spans in any frame, plus the lidar's range.
  wire::TeamBounds ring = bounds;
  ring.max_map_cells = wire::MaxMapCells(std::hypot(90.0, 70.0), 10.0, 0.05);
  CHECK(ring.max_map_cells == 2683u * 2683u);
  rendezvous_msg_OccupancyGrid grid{};
  grid.info.width = grid.info.height = 2000;
  wire::CheckMapSize(grid, ring);
  grid.info.width = grid.info.height = 8192;  // A 64 KB zlib bomb inflates to 64 MB.
  CHECK_THROWS_WITH_AS(wire::CheckMapSize(grid, ring),
                       "info.width x info.height 8192 x 8192 is more than this building's maps can span (7198489 cells)",
                       WireError);
}

TEST_CASE("wire: a frontier array keeps real and virtual frontiers apart") {
  const double resolution = 0.05;
  wire::FrontierSet frontiers{3, 12.5, {MakeFrontier({{1, 1}, {2, 1}, {3, 2}}, resolution)},
                              {MakeFrontier({{-5, 4}, {-5, 5}}, resolution), MakeFrontier({{9, 9}}, resolution)}};
  wire::ToWire(frontiers, MustRun()([&](const rendezvous_msg_FrontierArray& sample) {
    CHECK(sample.frontiers._length == 3u);
    CHECK_FALSE(sample.frontiers._buffer[0].is_virtual);
    CHECK(sample.frontiers._buffer[1].is_virtual);
    const wire::FrontierSet back = wire::FromWire(sample);
    CHECK(back.robot_id == 3);
    CHECK(back.time_s == doctest::Approx(12.5));
    REQUIRE(back.real.size() == 1u);
    REQUIRE(back.virtual_frontiers.size() == 2u);
    CHECK(back.real[0].cells == frontiers.real[0].cells);
    CHECK(back.virtual_frontiers[1].cells == frontiers.virtual_frontiers[1].cells);
    CHECK(back.virtual_frontiers[0].length_m == doctest::Approx(frontiers.virtual_frontiers[0].length_m));
    rendezvous_msg_FrontierArray bad = sample;
    bad.robot_id = 2000;
    CHECK_THROWS_WITH_AS(wire::FromWire(bad), doctest::Contains("robot_id 2000"), wire::WireError);
  }));
}

}  // namespace
}  // namespace rendezvous
