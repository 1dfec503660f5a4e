#include "simulator/live_world.h"

#include <algorithm>
#include <cmath>

#include "simulator/explorable_area.h"
#include "simulator/lidar.h"
#include "simulator/start_poses.h"

namespace rendezvous {
namespace {

long StepsPer(double period_s, double step_s) { return std::max(1L, std::lround(period_s / step_s)); }

}  // namespace

LiveWorld::LiveWorld(const RunConfig& config, const GroundTruthMap& map, CoverageSource coverage,
                     TimingStats* timing, WorldAnalyses* analyses)
    : config_(config),
      map_(map),
      coverage_source_(coverage),
      timing_(timing),
      noise_rng_(config.seed ^ 0x9e3779b97f4a7c15ULL),
      meeting_rng_(config.seed ^ 0x2545f4914f6cdd1dULL),
      motion_(map, config.robot),
      sensed_(config.exploration.mapping),
      tracker_(config.robots, config.team.links),
      scan_every_(StepsPer(1.0 / config.simulation.scan_rate_hz, config.simulation.step_s)),
      link_every_(StepsPer(config.team.link_period_s, config.simulation.step_s)),
      trajectory_every_(StepsPer(config.simulation.trajectory_period_s, config.simulation.step_s)),
      coverage_every_(StepsPer(config.simulation.coverage_period_s, config.simulation.step_s)) {
  // The same streams as a batch run, so a seed gives the same starts.
  std::mt19937_64 start_rng(config.seed);
  const std::vector<Pose2> starts =
      ChooseStartPoses(map, config.robots, config.starts, config.robot.radius_m, start_rng, config.source);
  ExplorableAreaOptions explorable;
  explorable.robot_radius_m = config.robot.radius_m;
  explorable.lidar = config.lidar;
  {
    ScopedTimer timer(timing_, "explorable_area");
    const Point2 first = starts.front().position();
    coverage_.emplace(map, analyses ? analyses->ExplorableCells(map, first, explorable)
                                    : ExplorableCells(map, first, explorable));
  }
  std::vector<Point2> positions;
  for (int id = 0; id < config.robots; ++id) {
    Robot robot;
    robot.world_pose = starts[id];
    robot.outcome.id = id;
    robot.outcome.start = starts[id];
    robot.outcome.trajectory.push_back({0.0, starts[id]});
    robots_.push_back(std::move(robot));
    positions.push_back(starts[id].position());
  }
  if (config.robots > 1) {
    ScopedTimer timer(timing_, "oracle_meeting");
    const double radius_m = config.robot.radius_m, speed_mps = config.robot.max_speed_mps;
    oracle_ = analyses ? analyses->Oracle(map, positions, radius_m, speed_mps)
                       : ComputeOracleMeeting(map, positions, radius_m, speed_mps);
  }
}

StampedPose LiveWorld::Odometry(int robot) const {
  return {robot, time_s(), robots_[robot].outcome.start.inverse() * robots_[robot].world_pose};
}

StampedScan LiveWorld::Scan(int robot) {
  StampedScan scan;
  scan.robot_id = robot;
  scan.time_s = time_s();
  scan.pose = Odometry(robot).pose;
  {
    ScopedTimer timer(timing_, "scan");
    scan.scan = SimulateScan(map_, robots_[robot].world_pose, config_.lidar, noise_rng_);
  }
  if (coverage_source_ == CoverageSource::kScans) {
    const std::vector<CellClassChange> changes = sensed_.IntegrateScan(robots_[robot].world_pose, scan.scan);
    ScopedTimer timer(timing_, "coverage");
    coverage_->Update(sensed_, Pose2{}, changes);
  }
  return scan;
}

void LiveWorld::RecordAgentMap(int robot, const OccupancyMap& map, const std::vector<CellClassChange>& changes) {
  ScopedTimer timer(timing_, "coverage");
  coverage_->Update(map, start(robot), changes);
}

LinkState LiveWorld::UpdateLinks(const std::vector<bool>& present) {
  std::vector<Point2> positions;
  for (const Robot& robot : robots_) positions.push_back(robot.world_pose.position());
  const ClusterUpdate update = tracker_.Update(time_s(), map_, positions, present);
  LinkState state;
  state.epoch = ++epoch_;
  state.time_s = time_s();
  state.links = update.links;
  state.cluster_of = tracker_.cluster_of();
  follower_since_s_.resize(robots_.size());
  for (size_t robot = 0; robot < robots_.size(); ++robot) {
    if (state.cluster_of[robot] == static_cast<int>(robot)) {
      follower_since_s_[robot].reset();
    } else if (!follower_since_s_[robot]) {
      follower_since_s_[robot] = time_s();
    }
  }
  for (const auto& [a, b] : update.meetings) {
    Meeting meeting;
    meeting.epoch = epoch_;
    meeting.a = a;
    meeting.b = b;
    meeting.b_in_a_body = MeasureRelativePose(robots_[a].world_pose, robots_[b].world_pose,
                                              config_.team.relative_pose_noise_m,
                                              config_.team.relative_pose_noise_rad, meeting_rng_);
    meeting.a_odom = Odometry(a).pose;
    meeting.b_odom = Odometry(b).pose;
    meetings_.push_back(meeting);
  }
  for (const Meeting& meeting : meetings_) {
    if (state.cluster_of[meeting.a] == state.cluster_of[meeting.b]) state.meetings.push_back(meeting);
  }
  return state;
}

bool LiveWorld::AllPresentMet(const std::vector<bool>& present) const {
  int count = 0, label = -1;
  for (int robot = 0; robot < robot_count(); ++robot) {
    if (!present[robot]) continue;
    if (count++ == 0) label = tracker_.cluster_of()[robot];
    if (tracker_.cluster_of()[robot] != label) return false;
  }
  return count >= 2;
}

void LiveWorld::MarkFinished(int robot) {
  RobotOutcome& outcome = robots_[robot].outcome;
  if (outcome.finished_exploring) return;
  outcome.finished_exploring = true;
  outcome.finish_time_s = time_s();
}

bool LiveWorld::Vanished(int robot) const {
  return config_.team.links.model == ClusterModel::kAuthors && robot < static_cast<int>(follower_since_s_.size()) &&
         follower_since_s_[robot] && time_s() - *follower_since_s_[robot] >= config_.team.links.follower_vanish_s - 1e-9;
}

void LiveWorld::Step(const std::vector<VelocityCommand>& commands, const std::vector<bool>& moving) {
  if (step_ % coverage_every_ == 0) coverage_series_.emplace_back(time_s(), coverage_->coverage());
  for (int id = 0; id < robot_count(); ++id) {
    if (!moving[id] || Vanished(id)) continue;
    Robot& robot = robots_[id];
    const Point2 before = robot.world_pose.position();
    motion_.Step(commands[id], config_.simulation.step_s, noise_rng_, &robot.world_pose);
    robot.outcome.distance_m += (robot.world_pose.position() - before).norm();
  }
  ++step_;
  if (step_ % trajectory_every_ == 0) {
    for (Robot& robot : robots_) robot.outcome.trajectory.push_back({time_s(), robot.world_pose});
  }
}

RunOutcome LiveWorld::Outcome(EndReason end_reason) const {
  RunOutcome outcome;
  outcome.end_reason = end_reason;
  if (end_reason == EndReason::kRendezvous) outcome.rendezvous_time_s = time_s();
  outcome.cluster_times_s = tracker_.cluster_times_s();
  outcome.cluster_events = tracker_.events();
  if (oracle_) outcome.oracle_time_s = oracle_->time_s;
  outcome.sim_time_s = time_s();
  outcome.coverage_series = coverage_series_;
  outcome.coverage_series.emplace_back(time_s(), coverage_->coverage());
  outcome.coverage = coverage_->coverage();
  outcome.known_free_area_m2 = coverage_->known_free_area_m2();
  outcome.free_area_m2 = coverage_->free_area_m2();
  outcome.explorable_coverage = coverage_->explorable_coverage();
  outcome.explorable_area_m2 = coverage_->explorable_area_m2();
  for (const Robot& robot : robots_) {
    RobotOutcome copy = robot.outcome;
    if (copy.trajectory.back().time_s != time_s()) copy.trajectory.push_back({time_s(), robot.world_pose});
    outcome.robots.push_back(std::move(copy));
  }
  return outcome;
}

}  // namespace rendezvous
