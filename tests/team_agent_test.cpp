// Tests for the per-process agent core (agent/team_agent.h), fed by hand as
// the DDS node would feed it: own scans, link states with meetings, peers'
// snapshots, election messages, poses and status. No simulator process: the
// scans come from small inline worlds, the meetings are exact.
#include "agent/team_agent.h"

#include <doctest/doctest.h>

#include <deque>
#include <memory>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "agent/relative_pose.h"
#include "simulator/world/lidar.h"
#include "tests/test_worlds.h"

namespace rendezvous {
namespace {

constexpr double kStep = 0.1;

TeamAgentOptions Options(int robots, const std::string& method = "fbe") {
  TeamAgentOptions options;
  options.robot_count = robots;
  options.method = method;
  return options;
}

void CheckPose(const Pose2& actual, const Pose2& expected) {
  CHECK(actual.x == doctest::Approx(expected.x).epsilon(1e-9));
  CHECK(actual.y == doctest::Approx(expected.y).epsilon(1e-9));
  CHECK(std::abs(NormalizeAngle(actual.theta - expected.theta)) < 1e-9);
}

// A robot of the hand-fed team: where it started and where it is (world).
struct Body {
  Pose2 start;
  Pose2 world;
  Pose2 Odometry() const { return start.inverse() * world; }
};

// The exact meeting of a and b at link-state `epoch` (no measurement noise).
Meeting MeetingOf(std::uint32_t epoch, int a, int b, const std::vector<Body>& bodies) {
  return {epoch, a, b, bodies[a].world.inverse() * bodies[b].world, bodies[a].Odometry(), bodies[b].Odometry()};
}

LinkState Links(std::uint32_t epoch, std::vector<int> cluster_of, std::vector<Meeting> meetings) {
  LinkState state;
  state.epoch = epoch;
  state.time_s = epoch * 0.5;
  state.cluster_of = std::move(cluster_of);
  state.meetings = std::move(meetings);
  for (const Meeting& meeting : state.meetings) state.links.emplace_back(meeting.a, meeting.b);
  return state;
}

// Robot `robot` scans `world` from where it is.
void ScanFrom(TeamAgent& agent, const Body& body, const GroundTruthMap& world, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  agent.OnScan({agent.id(), 0.0, body.Odometry(), SimulateScan(world, body.world, LidarOptions{}, rng)});
}

// One control step of every agent; each one's election messages reach all
// the others (each agent's OnElection keeps what its cluster may hear).
std::vector<VelocityCommand> StepAll(std::deque<TeamAgent>& agents, const std::vector<Body>& bodies, double time_s) {
  std::vector<VelocityCommand> commands;
  std::vector<ElectionMessage> sent;
  for (TeamAgent& agent : agents) {
    const std::vector<ElectionMessage> election = agent.TickElection(time_s);
    commands.push_back(agent.Step(time_s, bodies[agent.id()].Odometry()));
    sent.insert(sent.end(), election.begin(), election.end());
  }
  for (const ElectionMessage& message : sent) {
    for (TeamAgent& agent : agents) {
      if (agent.id() != message.sender) agent.OnElection(message, time_s);
    }
  }
  return commands;
}

TEST_CASE("team agent: followers line up by id behind the leader") {
  CHECK(FollowRank({0, 2, 5}, 2, 0) == 0);
  CHECK(FollowRank({0, 2, 5}, 2, 5) == 1);
  CHECK(FollowRank({0, 2, 5}, 0, 2) == 0);
  CHECK(FollowRank({0, 2, 5}, 0, 5) == 1);
  CHECK(FollowRank({1, 3, 4, 7}, 1, 7) == 2);
  CHECK(FollowRank({3, 4}, 4, 3) == 0);
}

TEST_CASE("team agent: alone before any link state it explores and elects itself") {
  TeamAgent agent(1, Options(3));
  CHECK(agent.id() == 1);
  CHECK(agent.state() == AgentState::kStarting);
  CHECK(agent.ClusterMates().empty());
  CHECK_FALSE(agent.FollowedLeader());
  REQUIRE(agent.FrameOf(1));
  CheckPose(*agent.FrameOf(1), Pose2{});
  CHECK_FALSE(agent.FrameOf(0));

  int messages = 0, heartbeats = 0;
  for (int step = 0; step <= 40; ++step) {
    const std::vector<ElectionMessage> election = agent.TickElection(step * kStep);
    const VelocityCommand command = agent.Step(step * kStep, Pose2{});
    // Without a scan the explorer has nothing to drive to yet.
    CHECK(command.linear_mps == 0.0);
    CHECK(command.angular_rps == 0.0);
    for (const ElectionMessage& message : election) {
      CHECK(message.sender == 1);
      ++messages;
      heartbeats += message.kind == ElectionMessage::Kind::kHeartbeat;
    }
    CHECK(agent.state() == AgentState::kExploring);
  }
  CHECK(messages > 0);
  CHECK(heartbeats > 0);
  // Alone, it wins its own term; leading itself is not following.
  CHECK(agent.election().is_leader());
  CHECK_FALSE(agent.FollowedLeader());
  CHECK(agent.ClusterMates().empty());

  const AgentStatus status = agent.Status(4.0, 1234);
  CHECK(status.robot_id == 1);
  CHECK(status.time_s == 4.0);
  CHECK(status.state == AgentState::kExploring);
  CHECK(status.leader == 1);
  CHECK(status.term == agent.election().term());
  CHECK(status.bytes_sent == 1234u);
}

TEST_CASE("team agent: a meeting gives both robots each other's map frame") {
  const std::vector<Body> bodies = {{{1.0, 2.0, 0.3}, {2.5, 2.0, 1.0}}, {{6.0, -1.0, -2.0}, {3.5, 2.5, 2.5}}};
  const Meeting meeting = MeetingOf(1, 0, 1, bodies);
  const Pose2 expected = MapFrameTransform(meeting.a_odom, meeting.b_in_a_body, meeting.b_odom);
  // With exact measurements that is b's start seen from a's.
  CheckPose(expected, bodies[0].start.inverse() * bodies[1].start);

  TeamAgent a(0, Options(2)), b(1, Options(2));
  const LinkState state = Links(1, {0, 0}, {meeting});
  a.OnLinkState(state);
  b.OnLinkState(state);
  CHECK(a.ClusterMates() == std::vector<int>{1});
  CHECK(b.ClusterMates() == std::vector<int>{0});
  REQUIRE(a.FrameOf(1));
  REQUIRE(b.FrameOf(0));
  CheckPose(*a.FrameOf(1), expected);
  CheckPose(*b.FrameOf(0), expected.inverse());
  CheckPose(*a.FrameOf(0), Pose2{});
}

TEST_CASE("team agent: a chain of meetings composes frames across the cluster") {
  const std::vector<Body> bodies = {{{1.0, 2.0, 0.3}, {2.0, 2.0, 0.0}},
                                    {{6.0, -1.0, -2.0}, {4.0, 2.0, 3.0}},
                                    {{9.0, 7.0, 2.2}, {6.0, 2.5, -1.0}}};
  const Meeting first = MeetingOf(1, 0, 1, bodies);
  const Meeting second = MeetingOf(2, 1, 2, bodies);
  const Pose2 one_in_zero = MapFrameTransform(first.a_odom, first.b_in_a_body, first.b_odom);
  const Pose2 two_in_one = MapFrameTransform(second.a_odom, second.b_in_a_body, second.b_odom);

  std::deque<TeamAgent> agents;
  for (int id = 0; id < 3; ++id) agents.emplace_back(id, Options(3));
  for (TeamAgent& agent : agents) agent.OnLinkState(Links(1, {0, 0, 2}, {first}));
  CHECK_FALSE(agents[0].FrameOf(2));
  CHECK_FALSE(agents[2].FrameOf(0));
  CHECK(agents[2].ClusterMates().empty());

  for (TeamAgent& agent : agents) agent.OnLinkState(Links(2, {0, 0, 0}, {first, second}));
  CHECK(agents[0].ClusterMates() == std::vector<int>{1, 2});
  REQUIRE(agents[0].FrameOf(2));
  CheckPose(*agents[0].FrameOf(2), one_in_zero * two_in_one);
  CheckPose(*agents[0].FrameOf(2), bodies[0].start.inverse() * bodies[2].start);
  REQUIRE(agents[2].FrameOf(0));
  CheckPose(*agents[2].FrameOf(0), (one_in_zero * two_in_one).inverse());
  REQUIRE(agents[1].FrameOf(2));
  CheckPose(*agents[1].FrameOf(2), two_in_one);
}

TEST_CASE("team agent: a meeting of robots in other clusters gives no frame") {
  const std::vector<Body> bodies = {{{}, {}}, {{3.0, 0.0, 0.0}, {3.0, 0.0, 0.0}}, {{4.0, 0.0, 0.0}, {4.0, 0.0, 0.0}}};
  TeamAgent agent(0, Options(3));
  // The link state lists a meeting of 1 and 2, who are not in 0's cluster.
  agent.OnLinkState(Links(1, {0, 1, 1}, {MeetingOf(1, 1, 2, bodies)}));
  CHECK(agent.ClusterMates().empty());
  CHECK_FALSE(agent.FrameOf(1));
  CHECK_FALSE(agent.FrameOf(2));
  CHECK(agent.pending_merges() == 0);
}

// Two robots in TwoClosedRooms, one per room: what each sees the other has not.
struct TwoRooms {
  GroundTruthMap world = testing::TwoClosedRooms();
  std::vector<Body> bodies = {{{3.0, 3.0, 0.2}, {3.0, 3.0, 0.2}}, {{8.5, 3.0, 2.0}, {8.5, 3.0, 2.0}}};
  // A spot in the middle of room B, in robot 0's and robot 1's map frames.
  Point2 RoomBIn(int robot) const { return bodies[robot].start.inverse() * Point2(9.5, 4.5); }
  Point2 RoomAIn(int robot) const { return bodies[robot].start.inverse() * Point2(1.5, 1.5); }
};

TEST_CASE("team agent: robots that meet send their snapshots and merge each other's") {
  TwoRooms rooms;
  std::deque<TeamAgent> agents;
  for (int id = 0; id < 2; ++id) agents.emplace_back(id, Options(2));
  for (TeamAgent& agent : agents) ScanFrom(agent, rooms.bodies[agent.id()], rooms.world, 10 + agent.id());
  const OccupancyMap& map0 = agents[0].explorer().map();
  const CellIndex room_b_in_0 = map0.CellOf(rooms.RoomBIn(0));
  REQUIRE_FALSE(map0.IsKnown(room_b_in_0));
  REQUIRE(agents[1].explorer().map().IsFree(agents[1].explorer().map().CellOf(rooms.RoomBIn(1))));
  const int known_before = map0.known_cell_count();

  const LinkState state = Links(1, {0, 0}, {MeetingOf(1, 0, 1, rooms.bodies)});
  std::optional<MapSnapshot> snapshot0 = agents[0].OnLinkState(state);
  std::optional<MapSnapshot> snapshot1 = agents[1].OnLinkState(state);
  REQUIRE(snapshot0);
  REQUIRE(snapshot1);
  CHECK(snapshot0->robot_id == 0);
  CHECK(snapshot1->robot_id == 1);
  CHECK(snapshot0->epoch == 1u);
  CHECK(snapshot1->epoch == 1u);
  CHECK(snapshot0->time_s == state.time_s);
  CHECK_FALSE(snapshot0->trace);  // FBE keeps no trace.
  // Taken before anything of the meeting was merged.
  CHECK(snapshot0->map.known_cell_count() == known_before);
  CHECK(snapshot1->map.known_cell_count() == agents[1].explorer().map().known_cell_count());
  CHECK(agents[0].pending_merges() == 1);
  CHECK(agents[1].pending_merges() == 1);
  CHECK(agents[0].merges() == 0);

  // A repeated link state is ignored: no second snapshot, no second merge.
  CHECK_FALSE(agents[0].OnLinkState(state));
  CHECK(agents[0].pending_merges() == 1);

  agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot1));
  CHECK(agents[0].held_snapshots() == 1);
  agents[0].RunMerges();
  CHECK(agents[0].merges() == 1);
  CHECK(agents[0].pending_merges() == 0);
  CHECK(agents[0].held_snapshots() == 0);  // Merged: nothing awaits it any more.
  CHECK(map0.IsFree(room_b_in_0));
  CHECK(map0.known_cell_count() > known_before + 5000);
  // Room A stays as robot 0 saw it.
  CHECK(map0.IsFree(map0.CellOf(rooms.RoomAIn(0))));

  // One sent at a later meeting (epoch 2) serves this one and is kept for that one.
  MapSnapshot later = *snapshot0;
  later.epoch = 2;
  agents[1].OnPeerSnapshot(std::make_shared<const MapSnapshot>(later));
  agents[1].RunMerges();
  CHECK(agents[1].merges() == 1);
  CHECK(agents[1].pending_merges() == 0);
  CHECK(agents[1].held_snapshots() == 1);
  const OccupancyMap& map1 = agents[1].explorer().map();
  CHECK(map1.IsFree(map1.CellOf(rooms.RoomAIn(1))));

  // A snapshot arriving again is not merged again.
  agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot1));
  agents[0].RunMerges();
  CHECK(agents[0].merges() == 1);
}

TEST_CASE("team agent: an FBR snapshot carries the trace") {
  TwoRooms rooms;
  TeamAgent agent(0, Options(2, "fbr"));
  ScanFrom(agent, rooms.bodies[0], rooms.world, 3);
  agent.Step(0.0, rooms.bodies[0].Odometry());  // The trace records its first pose.
  const std::optional<MapSnapshot> snapshot = agent.OnLinkState(Links(1, {0, 0}, {MeetingOf(1, 0, 1, rooms.bodies)}));
  REQUIRE(snapshot);
  REQUIRE(snapshot->trace);
  CHECK(snapshot->trace->poses.size() == 1u);
}

TEST_CASE("team agent: in the authors' cluster model a robot keeps its own map, takes the trace and, for FBR, the frontiers") {
  // A 40 m corridor: each robot sees its end of it, and a frontier at lidar range.
  struct {
    GroundTruthMap world = testing::WorldFromText(
        {std::string(80, '#'), "#" + std::string(78, '.') + "#", "#" + std::string(78, '.') + "#",
         "#" + std::string(78, '.') + "#", "#" + std::string(78, '.') + "#", std::string(80, '#')},
        0.5);
    std::vector<Body> bodies = {{{3.0, 1.5, 0.0}, {3.0, 1.5, 0.0}}, {{37.0, 1.5, 3.0}, {37.0, 1.5, 3.0}}};
  } rooms;
  for (const std::string method : {"fbr", "fbe"}) {
    CAPTURE(method);
    std::deque<TeamAgent> agents;
    for (int id = 0; id < 2; ++id) {
      TeamAgentOptions options = Options(2, method);
      options.leader_keeps_own_map = true;
      agents.emplace_back(id, options);
    }
    for (TeamAgent& agent : agents) {
      ScanFrom(agent, rooms.bodies[agent.id()], rooms.world, 10 + agent.id());
      agent.Step(0.0, rooms.bodies[agent.id()].Odometry());  // The trace records its first pose.
    }
    const int known_before = agents[0].explorer().map().known_cell_count();
    const LinkState state = Links(1, {0, 0}, {MeetingOf(1, 0, 1, rooms.bodies)});
    agents[0].OnLinkState(state);
    const std::optional<MapSnapshot> snapshot1 = agents[1].OnLinkState(state);
    REQUIRE(snapshot1);
    const size_t peer_frontiers = FrontiersOf(snapshot1->map, Options(2).exploration.min_frontier_length_m).size();
    agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot1));
    agents[0].RunMerges();
    CHECK(agents[0].merges() == 1);
    CHECK(agents[0].explorer().map().known_cell_count() == known_before);  // Not merged.
    if (method == "fbr") {
      REQUIRE(peer_frontiers > 0u);
      CHECK(agents[0].explorer().inherited_frontier_count() == static_cast<int>(peer_frontiers));
      CHECK(agents[0].explorer().trace()->remembered_poses().size() == 2u);
    } else {
      CHECK(agents[0].explorer().inherited_frontier_count() == 0);
    }
  }
}

TEST_CASE("team agent: the old cluster of a robot that met merges the other side's snapshot") {
  // Robots 0 and 1 met at epoch 1; robot 1 meets robot 2 at epoch 2. Robot
  // 0 sends nothing but merges 2's snapshot (2 is in room B, 0 in room A).
  const GroundTruthMap world = testing::TwoClosedRooms();
  const std::vector<Body> bodies = {{{2.0, 2.0, 0.0}, {2.0, 2.0, 0.0}},
                                    {{4.5, 4.0, 1.0}, {4.5, 4.0, 1.0}},
                                    {{9.0, 3.0, -0.5}, {9.0, 3.0, -0.5}}};
  std::deque<TeamAgent> agents;
  for (int id = 0; id < 3; ++id) agents.emplace_back(id, Options(3));
  for (TeamAgent& agent : agents) ScanFrom(agent, bodies[agent.id()], world, 20 + agent.id());

  const Meeting first = MeetingOf(1, 0, 1, bodies);
  const LinkState one = Links(1, {0, 0, 2}, {first});
  const std::optional<MapSnapshot> snapshot0 = agents[0].OnLinkState(one);
  const std::optional<MapSnapshot> snapshot1_first = agents[1].OnLinkState(one);
  CHECK_FALSE(agents[2].OnLinkState(one));
  REQUIRE(snapshot0);
  REQUIRE(snapshot1_first);
  agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot1_first));
  agents[0].RunMerges();
  agents[1].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot0));
  agents[1].RunMerges();
  CHECK(agents[0].merges() == 1);
  CHECK(agents[1].merges() == 1);

  const LinkState two = Links(2, {0, 0, 0}, {first, MeetingOf(2, 1, 2, bodies)});
  CHECK_FALSE(agents[0].OnLinkState(two));  // Not in the meeting: sends nothing.
  const std::optional<MapSnapshot> snapshot1 = agents[1].OnLinkState(two);
  const std::optional<MapSnapshot> snapshot2 = agents[2].OnLinkState(two);
  REQUIRE(snapshot1);
  REQUIRE(snapshot2);
  CHECK(snapshot1->epoch == 2u);
  CHECK(snapshot2->epoch == 2u);
  CHECK(agents[0].pending_merges() == 1);  // Awaits 2's snapshot.
  CHECK(agents[1].pending_merges() == 1);
  CHECK(agents[2].pending_merges() == 1);  // Awaits 1's (which holds 0's map).

  const OccupancyMap& map0 = agents[0].explorer().map();
  const CellIndex room_b = map0.CellOf(bodies[0].start.inverse() * Point2(9.5, 4.5));
  REQUIRE_FALSE(map0.IsKnown(room_b));
  agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot2));
  agents[0].RunMerges();
  CHECK(agents[0].merges() == 2);
  CHECK(agents[0].pending_merges() == 0);
  CHECK(map0.IsFree(room_b));

  // Robot 2 learns room A through robot 1's snapshot.
  agents[2].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot1));
  agents[2].RunMerges();
  CHECK(agents[2].merges() == 1);
  const OccupancyMap& map2 = agents[2].explorer().map();
  CHECK(map2.IsFree(map2.CellOf(bodies[2].start.inverse() * Point2(1.0, 1.0))));
}

TEST_CASE("team agent: a snapshot older than the pending meeting is not merged") {
  TwoRooms rooms;
  TeamAgent agent(0, Options(2));
  ScanFrom(agent, rooms.bodies[0], rooms.world, 1);
  TeamAgent peer(1, Options(2));
  ScanFrom(peer, rooms.bodies[1], rooms.world, 2);

  REQUIRE(agent.OnLinkState(Links(5, {0, 0}, {MeetingOf(5, 0, 1, rooms.bodies)})));
  CHECK(agent.pending_merges() == 1);
  agent.OnPeerSnapshot(std::make_shared<const MapSnapshot>(MapSnapshot{1, 1.0, 4, peer.explorer().map(), std::nullopt}));
  agent.RunMerges();
  CHECK(agent.merges() == 0);
  CHECK(agent.pending_merges() == 1);
  const CellIndex room_b = agent.explorer().map().CellOf(rooms.RoomBIn(0));
  CHECK_FALSE(agent.explorer().map().IsKnown(room_b));

  agent.OnPeerSnapshot(std::make_shared<const MapSnapshot>(MapSnapshot{1, 2.5, 5, peer.explorer().map(), std::nullopt}));
  agent.RunMerges();
  CHECK(agent.merges() == 1);
  CHECK(agent.pending_merges() == 0);
  CHECK(agent.explorer().map().IsFree(room_b));
}

TEST_CASE("team agent: snapshots from robots outside the cluster and from itself are dropped") {
  TwoRooms rooms;
  TeamAgent agent(0, Options(3));
  ScanFrom(agent, rooms.bodies[0], rooms.world, 1);
  TeamAgent peer(1, Options(3));
  ScanFrom(peer, rooms.bodies[1], rooms.world, 2);
  agent.OnLinkState(Links(1, {0, 1, 2}, {}));
  agent.OnPeerSnapshot(std::make_shared<const MapSnapshot>(MapSnapshot{1, 1.0, 1, peer.explorer().map(), std::nullopt}));
  agent.RunMerges();
  agent.OnPeerSnapshot(std::make_shared<const MapSnapshot>(MapSnapshot{0, 1.0, 1, peer.explorer().map(), std::nullopt}));
  agent.RunMerges();
  CHECK(agent.merges() == 0);
  CHECK_FALSE(agent.explorer().map().IsKnown(agent.explorer().map().CellOf(rooms.RoomBIn(0))));
}

TEST_CASE("team agent: a peer that leaves the cluster drops the pending merge") {
  TwoRooms rooms;
  TeamAgent agent(0, Options(2));
  ScanFrom(agent, rooms.bodies[0], rooms.world, 1);
  TeamAgent peer(1, Options(2));
  ScanFrom(peer, rooms.bodies[1], rooms.world, 2);

  REQUIRE(agent.OnLinkState(Links(1, {0, 0}, {MeetingOf(1, 0, 1, rooms.bodies)})));
  CHECK(agent.pending_merges() == 1);
  // The link breaks before the snapshot arrived.
  CHECK_FALSE(agent.OnLinkState(Links(2, {0, 1}, {})));
  CHECK(agent.pending_merges() == 0);
  CHECK(agent.ClusterMates().empty());
  // Its snapshot, arriving late, is not merged.
  agent.OnPeerSnapshot(std::make_shared<const MapSnapshot>(MapSnapshot{1, 1.0, 1, peer.explorer().map(), std::nullopt}));
  agent.RunMerges();
  CHECK(agent.merges() == 0);
  CHECK_FALSE(agent.explorer().map().IsKnown(agent.explorer().map().CellOf(rooms.RoomBIn(0))));
  // Frames once learned are kept.
  CHECK(agent.FrameOf(1));
}

TEST_CASE("team agent: election messages from robots outside the cluster are ignored") {
  const std::vector<Body> bodies = {{{}, {}}, {{2.0, 0.0, 0.0}, {2.0, 0.0, 0.0}}};
  TeamAgent agent(1, Options(2));
  agent.OnLinkState(Links(1, {0, 1}, {}));
  const ElectionMessage claim{ElectionMessage::Kind::kHeartbeat, 0, 5, 0, -1, 0.0};
  for (int step = 0; step <= 8; ++step) {
    const double time_s = step * kStep;
    agent.OnElection(claim, time_s);
    agent.TickElection(time_s);
    agent.Step(time_s, Pose2{});
  }
  CHECK_FALSE(agent.election().leader());
  CHECK(agent.election().term() == 0u);
  CHECK(agent.election().members() == std::vector<int>{1});

  // In one cluster the same claim is heard and adopted.
  agent.OnLinkState(Links(2, {0, 0}, {MeetingOf(2, 0, 1, bodies)}));
  for (int step = 9; step <= 20; ++step) {
    const double time_s = step * kStep;
    agent.OnElection(claim, time_s);
    agent.TickElection(time_s);
    agent.Step(time_s, Pose2{});
  }
  REQUIRE(agent.election().leader());
  CHECK(*agent.election().leader() == 0);
  CHECK(agent.election().term() == 5u);
  CHECK(agent.FollowedLeader() == std::optional<int>(0));
  CHECK(agent.state() == AgentState::kFollowing);
}

// Two robots of `method` that scanned `world` from `bodies` meet at once:
// snapshots exchanged and merged, then 5 s of steps settle the election.
void SettlePair(std::deque<TeamAgent>& agents, const GroundTruthMap& world, const std::vector<Body>& bodies,
                const std::string& method, double& time_s) {
    for (int id = 0; id < 2; ++id) agents.emplace_back(id, Options(2, method));
    for (TeamAgent& agent : agents) ScanFrom(agent, bodies[agent.id()], world, 5 + agent.id());
    const LinkState state = Links(1, {0, 0}, {MeetingOf(1, 0, 1, bodies)});
    std::optional<MapSnapshot> snapshot0 = agents[0].OnLinkState(state);
    std::optional<MapSnapshot> snapshot1 = agents[1].OnLinkState(state);
    agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(std::move(*snapshot1)));
    agents[0].RunMerges();
    agents[1].OnPeerSnapshot(std::make_shared<const MapSnapshot>(std::move(*snapshot0)));
    agents[1].RunMerges();
    for (; time_s < 5.0; time_s += kStep) StepAll(agents, bodies, time_s);
}

// Two robots in ClosedRoom, one cluster, maps exchanged, election settled.
// FBR: one scan shows the whole room, and an FBE robot out of frontiers
// would be finished for good; an FBR one waits for virtual frontiers.
struct SettledPair {
  GroundTruthMap world = testing::ClosedRoom();
  std::vector<Body> bodies = {{{1.5, 1.5, 0.0}, {1.5, 1.5, 0.0}}, {{4.5, 4.5, M_PI}, {4.5, 4.5, M_PI}}};
  std::deque<TeamAgent> agents;
  double time_s = 0.0;

  explicit SettledPair(const std::string& method = "fbr") { SettlePair(agents, world, bodies, method, time_s); }
};

TEST_CASE("team agent: after the election the higher robot follows the lower one") {
  SettledPair pair;
  TeamAgent& leader = pair.agents[0];
  TeamAgent& follower = pair.agents[1];
  REQUIRE(leader.election().is_leader());
  REQUIRE(follower.election().leader() == std::optional<int>(0));
  CHECK(follower.election().term() == leader.election().term());
  CHECK_FALSE(leader.FollowedLeader());
  CHECK(follower.FollowedLeader() == std::optional<int>(0));
  CHECK(follower.state() == AgentState::kFollowing);
  CHECK(leader.state() != AgentState::kFollowing);
  CHECK(follower.Status(pair.time_s, 0).leader == 0);

  // Without the leader's pose the follower waits.
  const VelocityCommand waiting = follower.Step(pair.time_s, pair.bodies[1].Odometry());
  CHECK(waiting.linear_mps == 0.0);
  CHECK(waiting.angular_rps == 0.0);

  // With it, the follower drives toward the leader (4.2 m away, beyond the
  // 1 m follow distance) and stops near it. Unicycle kinematics, exact.
  StampedPose leader_pose{0, pair.time_s, pair.bodies[0].Odometry()};
  follower.OnPeerPose(leader_pose);
  Pose2& body = pair.bodies[1].world;
  const Point2 leader_world = pair.bodies[0].world.position();
  const double distance_before = (body.position() - leader_world).norm();
  REQUIRE(distance_before > 4.0);
  bool moved = false;
  for (int step = 0; step < 400; ++step) {
    pair.time_s += kStep;
    const std::vector<VelocityCommand> commands = StepAll(pair.agents, pair.bodies, pair.time_s);
    const VelocityCommand& command = commands[1];
    if (step == 0) CHECK((command.linear_mps != 0.0 || command.angular_rps != 0.0));
    moved |= command.linear_mps > 0.0;
    body.theta = NormalizeAngle(body.theta + command.angular_rps * kStep);
    body.x += command.linear_mps * std::cos(body.theta) * kStep;
    body.y += command.linear_mps * std::sin(body.theta) * kStep;
  }
  CHECK(moved);
  CHECK(follower.state() == AgentState::kFollowing);
  const double distance_after = (body.position() - leader_world).norm();
  CHECK(distance_after < 1.6);
  CHECK(distance_after > 0.5);
}

TEST_CASE("team agent: a follower the link state puts out of the world commands nothing until it is back") {
  SettledPair pair;
  TeamAgent& follower = pair.agents[1];
  follower.OnPeerPose({0, pair.time_s, pair.bodies[0].Odometry()});
  REQUIRE(follower.state() == AgentState::kFollowing);
  LinkState out = Links(2, {0, 0}, {MeetingOf(1, 0, 1, pair.bodies)});
  out.out_of_world = {1};
  CHECK_FALSE(follower.OnLinkState(out));  // No new meeting: no snapshot.
  CHECK_FALSE(follower.explorer().in_world());
  CHECK(pair.agents[0].OnLinkState(out) == std::nullopt);
  CHECK(pair.agents[0].explorer().in_world());
  for (int step = 0; step < 30; ++step) {
    pair.time_s += kStep;
    const VelocityCommand command = StepAll(pair.agents, pair.bodies, pair.time_s)[1];
    CHECK(command.linear_mps == 0.0);
    CHECK(command.angular_rps == 0.0);
  }
  CHECK(follower.state() == AgentState::kFollowing);
  CHECK(follower.explorer().path().empty());

  // Back in the world (in the deployment, after a split), it drives again.
  follower.OnLinkState(Links(3, {0, 0}, {MeetingOf(1, 0, 1, pair.bodies)}));
  CHECK(follower.explorer().in_world());
  pair.time_s += kStep;
  const VelocityCommand back = StepAll(pair.agents, pair.bodies, pair.time_s)[1];
  CHECK((back.linear_mps != 0.0 || back.angular_rps != 0.0));
  CHECK_FALSE(follower.explorer().path().empty());
}

TEST_CASE("team agent: a follower whose leader finished finishes with it") {
  SettledPair pair;
  TeamAgent& follower = pair.agents[1];
  REQUIRE(follower.FollowedLeader() == std::optional<int>(0));
  follower.OnPeerPose({0, pair.time_s, pair.bodies[0].Odometry()});
  AgentStatus status = pair.agents[0].Status(pair.time_s, 0);
  status.state = AgentState::kExploring;
  follower.OnPeerStatus(status);
  const VelocityCommand driving = follower.Step(pair.time_s, pair.bodies[1].Odometry());
  CHECK(follower.state() == AgentState::kFollowing);
  CHECK((driving.linear_mps != 0.0 || driving.angular_rps != 0.0));

  status.state = AgentState::kFinished;
  follower.OnPeerStatus(status);
  pair.time_s += kStep;
  const VelocityCommand result = follower.Step(pair.time_s, pair.bodies[1].Odometry());
  CHECK(follower.state() == AgentState::kFinished);
  CHECK(result.linear_mps == 0.0);
  CHECK(result.angular_rps == 0.0);
  CHECK(follower.Status(pair.time_s, 0).state == AgentState::kFinished);
}

TEST_CASE("team agent: an FBE robot that ran out of frontiers stays finished in a cluster") {
  // One scan shows all of ClosedRoom: both FBE explorers finish while the
  // election runs, and a robot that is done does not follow (as in batch mode).
  SettledPair pair("fbe");
  CHECK(pair.agents[0].explorer().finished());
  CHECK(pair.agents[1].explorer().finished());
  CHECK(pair.agents[1].FollowedLeader() == std::optional<int>(0));
  pair.agents[1].OnPeerPose({0, pair.time_s, pair.bodies[0].Odometry()});
  const VelocityCommand result = pair.agents[1].Step(pair.time_s + kStep, pair.bodies[1].Odometry());
  CHECK(pair.agents[1].state() == AgentState::kFinished);
  CHECK(pair.agents[0].state() == AgentState::kFinished);
  CHECK(result.linear_mps == 0.0);
  CHECK(result.angular_rps == 0.0);
  // It still heartbeats.
  CHECK_FALSE(pair.agents[1].TickElection(pair.time_s + 0.7).empty());
}

TEST_CASE("team agent: a leader integrates its follower's scans, others' are ignored") {
  SettledPair pair;
  TeamAgent& leader = pair.agents[0];
  std::mt19937_64 rng(9);
  const Pose2 follower_pose = pair.bodies[1].Odometry();
  LaserScan scan = SimulateScan(pair.world, pair.bodies[1].world, LidarOptions{}, rng);
  const int known_before = leader.explorer().map().known_cell_count();

  // Not addressed to the leader: ignored.
  leader.OnPeerScan({1, pair.time_s, follower_pose, scan, -1});
  CHECK(leader.explorer().map().known_cell_count() == known_before);
  // From a robot whose frame it does not know: ignored.
  leader.OnPeerScan({2, pair.time_s, follower_pose, scan, 0});
  CHECK(leader.explorer().map().known_cell_count() == known_before);

  // A scan seeing through a gap at a place far off in robot 1's frame adds
  // cells at the matching place of robot 0's frame.
  LaserScan far;
  far.angle_min = 0.0;
  far.angle_increment = 0.01;
  far.range_max = 10.0;
  far.ranges.assign(10, 2.0f);
  const Pose2 far_pose{-20.0, 0.0, 0.0};  // In robot 1's frame.
  const Point2 hit_in_zero = *leader.FrameOf(1) * (far_pose * Point2(2.0, 0.0));
  const OccupancyMap& map = leader.explorer().map();
  REQUIRE_FALSE(map.IsKnown(map.CellOf(hit_in_zero)));
  leader.OnPeerScan({1, pair.time_s, far_pose, far, 0});
  CHECK(map.known_cell_count() > known_before);
  CHECK(map.ClassOf(map.CellOf(hit_in_zero)) == CellClass::kOccupied);

  // A follower does not integrate scans sent to it.
  TeamAgent& follower = pair.agents[1];
  const int follower_known = follower.explorer().map().known_cell_count();
  follower.OnPeerScan({0, pair.time_s, Pose2{-20.0, 0.0, 0.0}, far, 1});
  CHECK(follower.explorer().map().known_cell_count() == follower_known);
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {

// Two FBE robots in FourRoomBuilding's corridor, 1.5 m apart, one cluster,
// maps exchanged, election settled: 0 leads (frontiers left in the rooms),
// 1 follows. Nobody moves unless a test moves it (LeaderSpeed turns the
// leader as it commands, so a recovery that turns it to a new direction can
// drive that way; it still goes nowhere).
struct CorridorPair {
  GroundTruthMap world = testing::FourRoomBuilding();
  std::vector<Body> bodies = {{{5.0, 7.0, 0.0}, {5.0, 7.0, 0.0}}, {{3.5, 7.0, 0.0}, {3.5, 7.0, 0.0}}};
  std::deque<TeamAgent> agents;
  double time_s = 0.0;

  CorridorPair() { SettlePair(agents, world, bodies, "fbe", time_s); }
  // Runs the leader alone for `duration_s` with its follower reported at
  // `follower_world`; returns the fastest forward speed it commanded.
  double LeaderSpeed(const Point2& follower_world, double duration_s) {
    double fastest = 0.0;
    for (const double end = time_s + duration_s; time_s < end; time_s += kStep) {
      agents[0].OnPeerPose({1, time_s, bodies[1].start.inverse() * Pose2{follower_world.x(), follower_world.y(), 0.0}});
      const VelocityCommand command = agents[0].Step(time_s, bodies[0].Odometry());
      fastest = std::max(fastest, command.linear_mps);
      bodies[0].world.theta = NormalizeAngle(bodies[0].world.theta + command.angular_rps * kStep);
    }
    return fastest;
  }
};

TEST_CASE("team agent: a leader waits for a follower that has fallen behind, for a while") {
  CorridorPair pair;
  REQUIRE(pair.agents[1].FollowedLeader() == std::optional<int>(0));
  REQUIRE(pair.agents[1].state() == AgentState::kFollowing);
  pair.agents[0].OnPeerStatus(pair.agents[1].Status(pair.time_s, 0));
  // In its place (1.5 m behind, within 1 m + 1.2 m): the leader drives on.
  CHECK(pair.LeaderSpeed({3.5, 7.0}, 3.0) > 0.0);
  // 3.8 m behind: the leader stops (it may turn) for up to 10 s...
  CHECK(pair.LeaderSpeed({1.2, 7.0}, 9.5) == 0.0);
  // ...then goes on without it.
  CHECK(pair.LeaderSpeed({1.2, 7.0}, 3.0) > 0.0);
  // A robot that only shares the cluster, not following yet, is not waited for.
  AgentStatus exploring = pair.agents[1].Status(pair.time_s, 0);
  exploring.state = AgentState::kExploring;
  pair.agents[0].OnPeerStatus(exploring);
  CHECK(pair.LeaderSpeed({1.2, 7.0}, 3.0) > 0.0);
}

TEST_CASE("team agent: a follower that loses its leader heads for where it was, then explores") {
  CorridorPair pair;
  TeamAgent& follower = pair.agents[1];
  REQUIRE(follower.FollowedLeader() == std::optional<int>(0));
  // The leader was last heard of 6 m down the corridor; then the link breaks.
  follower.OnPeerPose({0, pair.time_s, pair.bodies[0].start.inverse() * Pose2{9.5, 7.0, 0.0}});
  follower.Step(pair.time_s, pair.bodies[1].Odometry());
  const double split_s = pair.time_s;
  follower.OnLinkState(Links(2, {0, 1}, {}));
  REQUIRE_FALSE(follower.FollowedLeader());
  double fastest = 0.0;
  for (; pair.time_s < split_s + 29.5; pair.time_s += kStep) {
    fastest = std::max(fastest, follower.Step(pair.time_s, pair.bodies[1].Odometry()).linear_mps);
    REQUIRE(follower.state() == AgentState::kFollowing);  // Still seeking it (it does not get there)...
  }
  CHECK(fastest > 0.0);
  // ...for regroup_timeout_s (30 s): then it explores.
  for (; pair.time_s < split_s + 31.0; pair.time_s += kStep) follower.Step(pair.time_s, pair.bodies[1].Odometry());
  CHECK(follower.state() == AgentState::kExploring);
}

TEST_CASE("team agent: a follower that gets to where its lost leader was, alone, explores at once") {
  CorridorPair pair;
  TeamAgent& follower = pair.agents[1];
  // The leader was last heard of 1.2 m from the follower: within its place
  // (1 m) plus 0.5 m, so there is nowhere to go.
  follower.OnPeerPose({0, pair.time_s, pair.bodies[0].start.inverse() * Pose2{4.7, 7.0, 0.0}});
  follower.Step(pair.time_s, pair.bodies[1].Odometry());
  follower.OnLinkState(Links(2, {0, 1}, {}));
  pair.time_s += kStep;
  follower.Step(pair.time_s, pair.bodies[1].Odometry());
  CHECK(follower.state() == AgentState::kExploring);
}

TEST_CASE("team agent: a leader that loses a follower stops for it, until it is back or for at most 30 s") {
  CorridorPair pair;
  TeamAgent& leader = pair.agents[0];
  leader.OnPeerStatus(pair.agents[1].Status(pair.time_s, 0));
  REQUIRE(pair.LeaderSpeed({3.5, 7.0}, 1.0) > 0.0);
  // The link breaks: the leader stops...
  leader.OnLinkState(Links(2, {0, 1}, {}));
  const ExplorerStats before = leader.explorer().stats();
  CHECK(pair.LeaderSpeed({3.5, 7.0}, 29.5) == 0.0);
  // (its explorer does not take the wait for being stuck or for no progress)
  CHECK(leader.explorer().stats().recoveries == before.recoveries);
  CHECK(leader.explorer().stats().goals_blacklisted_no_progress == before.goals_blacklisted_no_progress);
  // ...and goes on after regroup_timeout_s.
  CHECK(pair.LeaderSpeed({3.5, 7.0}, 3.0) > 0.0);
  // Back, then lost again: it stops again, and drives on as soon as the
  // follower is back in its cluster.
  leader.OnLinkState(Links(3, {0, 0}, {}));
  CHECK(pair.LeaderSpeed({3.5, 7.0}, 1.0) > 0.0);
  leader.OnLinkState(Links(4, {0, 1}, {}));
  CHECK(pair.LeaderSpeed({3.5, 7.0}, 3.0) == 0.0);
  leader.OnLinkState(Links(5, {0, 0}, {}));
  CHECK(pair.LeaderSpeed({3.5, 7.0}, 3.0) > 0.0);
}

}  // namespace
}  // namespace rendezvous

namespace rendezvous {
namespace {

// Leader 0 has mapped FourRoomBuilding's corridor; robot 1 met it at
// (7.5, 7) with a relative-pose measurement 0.03 rad off, and has since
// driven 5.5 m on: through that frame its scans land 0.17 m and 0.03 rad
// off in the leader's map.
struct MisalignedFollower {
  GroundTruthMap world = testing::FourRoomBuilding();
  std::vector<Body> bodies = {{{5.0, 7.0, 0.0}, {5.0, 7.0, 0.0}}, {{7.5, 7.0, M_PI}, {7.5, 7.0, M_PI}}};
  std::deque<TeamAgent> agents;

  explicit MisalignedFollower(const TeamAgentOptions& options) {
    agents.emplace_back(0, options);
    agents.emplace_back(1, options);
    for (const double x : {10.0, 15.0, 5.0}) {
      bodies[0].world = {x, 7.0, 0.0};
      ScanFrom(agents[0], bodies[0], world, 3);
    }
    ScanFrom(agents[1], bodies[1], world, 4);
    Meeting meeting = MeetingOf(1, 0, 1, bodies);
    meeting.b_in_a_body.theta += 0.03;
    const LinkState state = Links(1, {0, 0}, {meeting});
    agents[0].OnLinkState(state);
    agents[1].OnLinkState(state);
    bodies[1].world = {13.0, 7.3, 0.2};
  }
  // How far robot 1's pose lands from the truth in robot 0's map, and the heading error.
  std::pair<double, double> FollowerError() const {
    const Pose2 seen = *agents[0].FrameOf(1) * bodies[1].Odometry();
    const Pose2 truth = bodies[0].start.inverse() * bodies[1].world;
    return {(seen.position() - truth.position()).norm(), std::abs(NormalizeAngle(seen.theta - truth.theta))};
  }
  StampedScan FollowerScan(double time_s) const {
    std::mt19937_64 rng(11);
    return {1, time_s, bodies[1].Odometry(), SimulateScan(world, bodies[1].world, LidarOptions{}, rng), 0};
  }
};

TEST_CASE("team agent: a leader corrects a follower's frame by matching its scan, at most every 5 s") {
  MisalignedFollower team(Options(2));
  TeamAgent& leader = team.agents[0];
  REQUIRE(team.FollowerError().first > 0.15);
  REQUIRE(team.FollowerError().second > 0.029);

  leader.OnPeerScan(team.FollowerScan(10.0));
  CHECK(leader.frame_corrections() == 1);
  CHECK(team.FollowerError().first < 0.08);
  CHECK(team.FollowerError().second < 0.006);
  // Scans in between are drawn with the corrected frame, not matched.
  leader.OnPeerScan(team.FollowerScan(14.9));
  CHECK(leader.frame_corrections() == 1);
  // Next period: already right, so nothing clearly better and no change.
  const Pose2 corrected = *leader.FrameOf(1);
  leader.OnPeerScan(team.FollowerScan(15.0));
  CHECK(leader.frame_corrections() == 1);
  CheckPose(*leader.FrameOf(1), corrected);
}

TEST_CASE("team agent: a merge matches the teammate's map near the robot first") {
  TeamAgentOptions options = Options(2);
  MisalignedFollower team(options);
  // Robot 1's snapshot, taken where it met robot 0: the leader, back at
  // (5, 7), matches the cells of that map within 8 m of itself.
  std::optional<MapSnapshot> snapshot = team.agents[1].OnLinkState(Links(2, {0, 0}, {MeetingOf(2, 0, 1, team.bodies)}));
  // (Epoch 2's meeting is exact, but frames once learned are kept: still 0.03 rad off.)
  team.agents[0].OnLinkState(Links(2, {0, 0}, {MeetingOf(2, 0, 1, team.bodies)}));
  REQUIRE(snapshot);
  REQUIRE(team.FollowerError().second > 0.029);
  team.agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(std::move(*snapshot)));
  team.agents[0].RunMerges();
  // One snapshot serves both meetings; the second merge finds the frame right.
  CHECK(team.agents[0].merges() == 2);
  CHECK(team.agents[0].frame_corrections() == 1);
  CHECK(team.FollowerError().second < 0.006);

  // Off, the measurement stands.
  options.frame_match_period_s = 0.0;
  MisalignedFollower unmatched(options);
  unmatched.agents[0].OnPeerScan(unmatched.FollowerScan(10.0));
  CHECK(unmatched.agents[0].frame_corrections() == 0);
  CHECK(unmatched.FollowerError().second > 0.029);
}

TEST_CASE("team agent: a snapshot from a robot its cluster met elsewhere is matched where they met") {
  // Robot 0 is in the north-west room; robots 1 and 2 meet 2.5 m apart in
  // the corridor, 11 m and more from it, with a measurement 0.03 rad off.
  // Little of robot 2's map lies near robot 0, all of it near the meeting,
  // which robot 0 knows through robot 1's map.
  const GroundTruthMap world = testing::FourRoomBuilding();
  std::vector<Body> bodies = {{{2.0, 13.0, 0.0}, {2.0, 13.0, 0.0}},
                              {{12.0, 7.0, 0.0}, {6.0, 7.0, 0.0}},
                              {{14.5, 7.0, M_PI}, {14.5, 7.0, M_PI}}};
  std::deque<TeamAgent> agents;
  for (int id = 0; id < 3; ++id) agents.emplace_back(id, Options(3));
  for (TeamAgent& agent : agents) ScanFrom(agent, bodies[agent.id()], world, 30 + agent.id());
  bodies[1].world = {12.0, 7.0, 0.0};
  ScanFrom(agents[1], bodies[1], world, 40);

  const Meeting first = MeetingOf(1, 0, 1, bodies);
  const LinkState one = Links(1, {0, 0, 2}, {first});
  const std::optional<MapSnapshot> snapshot0 = agents[0].OnLinkState(one);
  const std::optional<MapSnapshot> snapshot1 = agents[1].OnLinkState(one);
  REQUIRE(snapshot0);
  REQUIRE(snapshot1);
  agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot1));
  agents[0].RunMerges();
  REQUIRE(agents[0].merges() == 1);
  REQUIRE(agents[0].frame_corrections() == 0);  // Exact, and the maps share no place to match.

  Meeting second = MeetingOf(2, 1, 2, bodies);
  second.b_in_a_body.theta += 0.03;
  const LinkState two = Links(2, {0, 0, 0}, {first, second});
  agents[0].OnLinkState(two);
  const std::optional<MapSnapshot> snapshot2 = agents[2].OnLinkState(two);
  REQUIRE(snapshot2);
  const Pose2 truth = bodies[0].start.inverse() * bodies[2].start;
  REQUIRE(std::abs(NormalizeAngle(agents[0].FrameOf(2)->theta - truth.theta)) > 0.029);
  agents[0].OnPeerSnapshot(std::make_shared<const MapSnapshot>(*snapshot2));
  agents[0].RunMerges();
  CHECK(agents[0].merges() == 2);
  CHECK(agents[0].frame_corrections() == 1);
  const Pose2 frame = *agents[0].FrameOf(2);
  CHECK(std::abs(NormalizeAngle(frame.theta - truth.theta)) < 0.006);
  CHECK((frame.position() - truth.position()).norm() < 0.08);
}

TEST_CASE("team agent: a follower takes the frames its leader corrected from the leader's status") {
  MisalignedFollower team(Options(2));
  TeamAgent& leader = team.agents[0];
  TeamAgent& follower = team.agents[1];
  // The leader's status, once it has corrected its frame of the follower.
  for (double time_s = 0.0; time_s < 5.0; time_s += kStep) StepAll(team.agents, team.bodies, time_s);
  REQUIRE(follower.FollowedLeader() == std::optional<int>(0));
  leader.OnPeerScan(team.FollowerScan(10.0));
  REQUIRE(leader.frame_corrections() == 1);
  const AgentStatus status = leader.Status(10.0, 0);
  REQUIRE(status.mate_frames.size() == 1);
  CHECK(status.mate_frames[0].first == 1);
  CheckPose(status.mate_frames[0].second, *leader.FrameOf(1));
  CHECK(follower.Status(10.0, 0).mate_frames.empty());  // Only a leader sends frames.

  // Before: the follower's frame of the leader is the measurement's, 0.03 rad off the leader's.
  const Pose2 own = *follower.FrameOf(0);
  CHECK(std::abs(NormalizeAngle(own.theta - leader.FrameOf(1)->inverse().theta)) > 0.02);
  // A status that names no frame of this robot changes nothing.
  AgentStatus without = status;
  without.mate_frames.clear();
  follower.OnPeerStatus(without);
  CheckPose(*follower.FrameOf(0), own);
  follower.OnPeerStatus(status);
  CheckPose(*follower.FrameOf(0), leader.FrameOf(1)->inverse());

  // A robot that does not follow the sender keeps its own frame.
  MisalignedFollower unelected(Options(2));
  REQUIRE_FALSE(unelected.agents[1].FollowedLeader());
  const Pose2 before = *unelected.agents[1].FrameOf(0);
  unelected.agents[1].OnPeerStatus(status);
  CheckPose(*unelected.agents[1].FrameOf(0), before);
}

}  // namespace
}  // namespace rendezvous
