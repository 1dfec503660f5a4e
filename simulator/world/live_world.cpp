#include "simulator/world/live_world.h"

#include <algorithm>
#include <cmath>

#include "simulator/world/lidar.h"

namespace rendezvous {

long StepsPer(double period_s, double step_s) { return std::max(1L, std::lround(period_s / step_s)); }

LiveWorld::LiveWorld(const WorldOptions& options, const GroundTruthMap& map, const std::vector<Pose2>& starts,
                     TimingStats* timing)
    : options_(options),
      map_(map),
      timing_(timing),
      noise_rng_(options.seed ^ 0x9e3779b97f4a7c15ULL),
      meeting_rng_(options.seed ^ 0x2545f4914f6cdd1dULL),
      motion_(map, options.robot),
      tracker_(static_cast<int>(starts.size()), options.links),
      scan_every_(StepsPer(1.0 / options.scan_rate_hz, options.step_s)),
      link_every_(StepsPer(options.link_period_s, options.step_s)),
      trajectory_every_(StepsPer(options.trajectory_period_s, options.step_s)) {
  for (const Pose2& start : starts) {
    Robot robot;
    robot.world_pose = start;
    robot.track.start = start;
    robot.track.trajectory.push_back({0.0, start});
    robots_.push_back(std::move(robot));
  }
}

StampedPose LiveWorld::Odometry(int robot) const {
  return {robot, time_s(), robots_[robot].track.start.inverse() * robots_[robot].world_pose};
}

StampedScan LiveWorld::Scan(int robot) { return Scans({robot}).front(); }

std::vector<StampedScan> LiveWorld::Scans(const std::vector<int>& robots, WorkerPool* pool) {
  ScopedTimer timer(timing_, "scan");
  std::vector<std::vector<double>> ranges(robots.size());
  ForEachOn(pool, static_cast<int>(robots.size()), [&](int index) {
    ranges[index] = CastBeams(map_, robots_[robots[index]].world_pose, options_.lidar);
  });
  std::vector<StampedScan> scans;
  for (size_t index = 0; index < robots.size(); ++index) {
    StampedScan scan;
    scan.robot_id = robots[index];
    scan.time_s = time_s();
    scan.pose = Odometry(robots[index]).pose;
    scan.scan = AddRangeNoise(ranges[index], options_.lidar, noise_rng_);
    scans.push_back(std::move(scan));
  }
  return scans;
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
  for (int robot = 0; robot < robot_count(); ++robot) {
    if (Vanished(robot)) state.out_of_world.push_back(robot);
  }
  for (const auto& [a, b] : update.meetings) {
    Meeting meeting;
    meeting.epoch = epoch_;
    meeting.a = a;
    meeting.b = b;
    meeting.b_in_a_body = MeasureRelativePose(robots_[a].world_pose, robots_[b].world_pose,
                                              options_.relative_pose_noise_m,
                                              options_.relative_pose_noise_rad, meeting_rng_);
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

bool LiveWorld::Vanished(int robot) const {
  return options_.links.model == ClusterModel::kAuthors && robot < static_cast<int>(follower_since_s_.size()) &&
         follower_since_s_[robot] && time_s() - *follower_since_s_[robot] >= options_.links.follower_vanish_s - 1e-9;
}

void LiveWorld::Step(const std::vector<VelocityCommand>& commands, const std::vector<bool>& moving) {
  for (int id = 0; id < robot_count(); ++id) {
    if (!moving[id] || Vanished(id)) continue;
    Robot& robot = robots_[id];
    const Point2 before = robot.world_pose.position();
    motion_.Step(commands[id], options_.step_s, noise_rng_, &robot.world_pose);
    robot.track.distance_m += (robot.world_pose.position() - before).norm();
  }
  ++step_;
  if (step_ % trajectory_every_ == 0) {
    for (Robot& robot : robots_) robot.track.trajectory.push_back({time_s(), robot.world_pose});
  }
}

RobotTrack LiveWorld::Track(int robot) const {
  RobotTrack track = robots_[robot].track;
  if (track.trajectory.back().time_s != time_s()) track.trajectory.push_back({time_s(), robots_[robot].world_pose});
  return track;
}

}  // namespace rendezvous
