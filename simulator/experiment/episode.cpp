#include "simulator/experiment/episode.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "simulator/experiment/explorable_area.h"
#include "simulator/world/start_poses.h"

namespace rendezvous {

WorldOptions WorldOptionsOf(const RunConfig& config) {
  WorldOptions options;
  options.seed = config.seed;
  options.step_s = config.simulation.step_s;
  options.scan_rate_hz = config.simulation.scan_rate_hz;
  options.trajectory_period_s = config.simulation.trajectory_period_s;
  options.robot = config.robot;
  options.lidar = config.lidar;
  options.links = config.team.links;
  options.link_period_s = config.team.link_period_s;
  options.relative_pose_noise_m = config.team.relative_pose_noise_m;
  options.relative_pose_noise_rad = config.team.relative_pose_noise_rad;
  return options;
}

std::vector<Pose2> StartPosesOf(const RunConfig& config, const GroundTruthMap& map) {
  std::mt19937_64 start_rng(config.seed);
  return ChooseStartPoses(map, config.robots, config.starts, config.robot.radius_m, start_rng, config.source);
}

Episode::Episode(const RunConfig& config, const GroundTruthMap& map, CoverageSource coverage, TimingStats* timing,
                 WorldAnalyses* analyses, WorkerPool* pool)
    : config_(config),
      coverage_source_(coverage),
      timing_(timing),
      world_(WorldOptionsOf(config), map, StartPosesOf(config, map), timing),
      sensed_(config.exploration.mapping),
      coverage_every_(StepsPer(config.simulation.coverage_period_s, config.simulation.step_s)),
      robots_(world_.robot_count()),
      present_(world_.robot_count(), true),
      moving_(world_.robot_count(), true) {
  if (coverage_source_ == CoverageSource::kScans) {
    // Robots stay inside the building: storage for all their scans now,
    // before the clock runs, instead of growth copies in the first steps
    // (8 robots spread over Ring: 100 ms of the deployment's first step).
    const GridLimits& limits = map.limits();
    sensed_.ReserveForScans(limits.origin,
                            limits.origin + Point2(limits.width, limits.height) * limits.resolution,
                            config.lidar.range_m);
  }
  ExplorableAreaOptions explorable;
  explorable.robot_radius_m = config.robot.radius_m;
  explorable.lidar = config.lidar;
  {
    ScopedTimer timer(timing_, "explorable_area");
    const Point2 first = world_.start(0).position();
    coverage_.emplace(map, analyses ? analyses->ExplorableCells(map, first, explorable)
                                    : ExplorableCells(map, first, explorable));
  }
  if (config.robots > 1) {
    ScopedTimer timer(timing_, "oracle_meeting");
    std::vector<Point2> positions;
    for (int robot = 0; robot < robot_count(); ++robot) positions.push_back(world_.start(robot).position());
    const double radius_m = config.robot.radius_m, speed_mps = config.robot.max_speed_mps;
    oracle_ = analyses ? analyses->Oracle(map, positions, radius_m, speed_mps, pool)
                       : ComputeOracleMeeting(map, positions, radius_m, speed_mps, pool);
  }
}

std::vector<StampedScan> Episode::Scans(const std::vector<int>& robots, WorkerPool* pool) {
  std::vector<StampedScan> scans = world_.Scans(robots, pool);
  if (coverage_source_ == CoverageSource::kScans) {
    for (const StampedScan& scan : scans) {
      const std::vector<CellClassChange> changes = sensed_.IntegrateScan(world_.true_pose(scan.robot_id), scan.scan);
      ScopedTimer timer(timing_, "coverage");
      coverage_->Update(sensed_, Pose2{}, changes);
    }
  }
  return scans;
}

void Episode::RecordAgentMap(int robot, const OccupancyMap& map, const std::vector<CellClassChange>& changes) {
  ScopedTimer timer(timing_, "coverage");
  coverage_->Update(map, world_.start(robot), changes);
}

void Episode::OnStatus(int robot, const AgentStatus& status) {
  Robot& entry = robots_[robot];
  if (!entry.present) return;
  if (entry.status && (entry.status->leader != status.leader || entry.status->term != status.term)) {
    leader_events_.push_back(
        {{"time_s", world_.time_s()}, {"robot", robot}, {"leader", status.leader}, {"term", status.term}});
  }
  entry.status = status;
}

void Episode::MarkLost(int robot) {
  Robot& entry = robots_[robot];
  if (!entry.present) return;
  entry.present = false;
  present_[robot] = false;
  entry.lost_time_s = world_.time_s();
  lost_.push_back({{"robot", robot},
                   {"time_s", world_.time_s()},
                   {"last_heard_time_s", entry.status ? entry.status->time_s : 0.0}});
}

std::optional<LinkState> Episode::BeginStep() {
  for (int robot = 0; robot < robot_count(); ++robot) {
    if (finished(robot) && !robots_[robot].finish_time_s) robots_[robot].finish_time_s = world_.time_s();
    moving_[robot] = present_[robot] && !finished(robot);
  }
  std::optional<LinkState> links;
  if (robot_count() > 1 && world_.links_due()) {
    links = world_.UpdateLinks(present_);
    for (const Meeting& meeting : links->meetings) {
      if (meeting.epoch == links->epoch) awaiting_.push_back({world_.time_s(), world_.clusters().ClusterOf(meeting.a)});
    }
  }
  TrackAgreements();
  return links;
}

void Episode::TrackAgreements() {
  for (auto it = awaiting_.begin(); it != awaiting_.end();) {
    const std::vector<int>& members = it->members;
    const std::vector<int>& now_together = world_.clusters().ClusterOf(members.front());
    if (now_together.size() < members.size() ||
        !std::includes(now_together.begin(), now_together.end(), members.begin(), members.end())) {
      it = awaiting_.erase(it);  // Split (or a member lost) before agreeing.
      continue;
    }
    const std::optional<AgentStatus>& first = robots_[members.front()].status;
    const int leader = first ? first->leader : -1;
    bool agreed = leader >= 0 && std::binary_search(members.begin(), members.end(), leader);
    for (const int member : members) {
      const std::optional<AgentStatus>& status = robots_[member].status;
      agreed &= status && status->leader == leader && status->time_s >= it->since_s;
    }
    if (!agreed) {
      ++it;
      continue;
    }
    agreement_s_.push_back(world_.time_s() - it->since_s);
    it = awaiting_.erase(it);
  }
}

std::optional<EndReason> Episode::Ended() const {
  if (robot_count() > 1 && world_.AllPresentMet(present_)) return EndReason::kRendezvous;
  if (std::none_of(moving_.begin(), moving_.end(), [](bool value) { return value; })) return EndReason::kExplorationComplete;
  if (world_.time_s() >= config_.time_limit_s - 1e-9) return EndReason::kTimeLimit;
  return std::nullopt;
}

void Episode::EndStep(const std::vector<VelocityCommand>& commands) {
  if (world_.step() % coverage_every_ == 0) coverage_series_.emplace_back(world_.time_s(), coverage_->coverage());
  world_.Step(commands, moving_);
}

RunOutcome Episode::Outcome(EndReason end_reason) const {
  const double time_s = world_.time_s();
  RunOutcome outcome;
  outcome.end_reason = end_reason;
  if (end_reason == EndReason::kRendezvous) outcome.rendezvous_time_s = time_s;
  outcome.cluster_times_s = world_.clusters().cluster_times_s();
  outcome.cluster_events = world_.clusters().events();
  if (oracle_) outcome.oracle_time_s = oracle_->time_s;
  outcome.sim_time_s = time_s;
  outcome.coverage_series = coverage_series_;
  outcome.coverage_series.emplace_back(time_s, coverage_->coverage());
  outcome.coverage = coverage_->coverage();
  outcome.known_free_area_m2 = coverage_->known_free_area_m2();
  outcome.free_area_m2 = coverage_->free_area_m2();
  outcome.explorable_coverage = coverage_->explorable_coverage();
  outcome.explorable_area_m2 = coverage_->explorable_area_m2();
  for (int robot = 0; robot < robot_count(); ++robot) {
    RobotTrack track = world_.Track(robot);
    RobotOutcome entry;
    entry.id = robot;
    entry.start = track.start;
    entry.distance_m = track.distance_m;
    entry.trajectory = std::move(track.trajectory);
    entry.finished_exploring = robots_[robot].finish_time_s.has_value();
    entry.finish_time_s = robots_[robot].finish_time_s.value_or(-1.0);
    const std::optional<AgentStatus>& status = robots_[robot].status;
    outcome.final_leaders.push_back(status && status->leader >= 0 ? std::optional<int>(status->leader) : std::nullopt);
    if (status) {
      entry.stats = status->stats;
      entry.merges = status->merges;
    }
    outcome.robots.push_back(std::move(entry));
  }
  return outcome;
}

}  // namespace rendezvous
