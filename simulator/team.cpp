#include "simulator/team.h"

#include <algorithm>
#include <numeric>

#include "agent/relative_pose.h"

namespace rendezvous {

Team::Team(int robot_count, const TeamOptions& options, std::uint64_t seed)
    : options_(options),
      rng_(seed),
      bus_(robot_count, options.bus, seed ^ 0x5bd1e995ULL),
      cluster_of_(robot_count),
      frames_(robot_count, std::vector<std::optional<Pose2>>(robot_count)),
      cluster_times_s_(robot_count) {
  for (int robot = 0; robot < robot_count; ++robot) {
    elections_.emplace_back(robot, options.election);
    clusters_.push_back({robot});
    cluster_of_[robot] = robot;
    frames_[robot][robot] = Pose2{};
  }
}

int Team::largest_cluster_size() const {
  size_t largest = 0;
  for (const std::vector<int>& cluster : clusters_) largest = std::max(largest, cluster.size());
  return static_cast<int>(largest);
}

void Team::UpdateLinks(double time_s, const GroundTruthMap& map, std::vector<TeamMember>& members) {
  std::vector<Point2> positions;
  for (const TeamMember& member : members) positions.push_back(member.world_pose.position());
  const std::vector<std::pair<int, int>> links = ComputeLinks(map, positions, options_.links);
  std::vector<std::vector<int>> clusters = ComputeClusters(static_cast<int>(members.size()), links);

  // Meetings: the first link joining two old clusters merges them (a
  // union-find over old labels keeps later links between them from merging twice).
  std::vector<int> joined(members.size());
  std::iota(joined.begin(), joined.end(), 0);
  const auto root = [&joined](int label) {
    while (joined[label] != label) label = joined[label] = joined[joined[label]];
    return label;
  };
  bool merged = false;
  for (const auto& [a, b] : links) {
    const int label_a = root(cluster_of_[a]), label_b = root(cluster_of_[b]);
    if (label_a == label_b) continue;
    joined[std::max(label_a, label_b)] = std::min(label_a, label_b);
    Meet(a, b, members);
    merged = true;
  }
  std::vector<int> cluster_of(members.size());
  for (size_t index = 0; index < clusters.size(); ++index) {
    for (const int robot : clusters[index]) cluster_of[robot] = clusters[index].front();
  }
  // A split: some old cluster's members now lie in different clusters.
  bool split = false;
  for (const std::vector<int>& old_cluster : clusters_) {
    for (const int robot : old_cluster) split |= cluster_of[robot] != cluster_of[old_cluster.front()];
  }
  clusters_ = std::move(clusters);
  cluster_of_ = cluster_of;
  bus_.SetClusters(cluster_of);
  for (const std::vector<int>& cluster : clusters_) CloseFrames(cluster);
  if (merged) events_.push_back({time_s, "merge", clusters_});
  if (split) events_.push_back({time_s, "split", clusters_});
  for (int size = 1; size <= largest_cluster_size(); ++size) {
    if (!cluster_times_s_[size - 1]) cluster_times_s_[size - 1] = time_s;
  }
}

void Team::Meet(int a, int b, std::vector<TeamMember>& members) {
  // What b's body looks like from a's, measured with noise.
  std::normal_distribution<double> position_noise(0.0, options_.relative_pose_noise_m);
  std::normal_distribution<double> heading_noise(0.0, options_.relative_pose_noise_rad);
  Pose2 measured = members[a].world_pose.inverse() * members[b].world_pose;
  measured.x += position_noise(rng_);
  measured.y += position_noise(rng_);
  measured.theta = NormalizeAngle(measured.theta + heading_noise(rng_));
  const Pose2 b_in_a = MapFrameTransform(members[a].local_pose(), measured, members[b].local_pose());

  // Each side merges what the other side knows: maps and traces as they
  // were before this meeting, so nothing is merged back into its source.
  const OccupancyMap map_a = members[a].explorer->map(), map_b = members[b].explorer->map();
  const std::optional<ExplorationTrace> trace_a = members[a].explorer->trace();
  const std::optional<ExplorationTrace> trace_b = members[b].explorer->trace();
  // Each cluster merges it through its meeting member, whose frame its
  // members know (the meeting member's own frame is the identity).
  for (const int side : {a, b}) {
    const OccupancyMap& other_map = side == a ? map_b : map_a;
    const std::optional<ExplorationTrace>& other_trace = side == a ? trace_b : trace_a;
    const Pose2 other_in_side = side == a ? b_in_a : b_in_a.inverse();
    for (const int member : ClusterOf(side)) {
      if (!frames_[member][side]) continue;
      members[member].explorer->MergeTeammate(other_map, other_trace ? &*other_trace : nullptr,
                                              *frames_[member][side] * other_in_side);
    }
  }
  frames_[a][b] = b_in_a;
  frames_[b][a] = b_in_a.inverse();
}

const std::vector<int>& Team::ClusterOf(int robot) const {
  for (const std::vector<int>& cluster : clusters_) {
    if (std::find(cluster.begin(), cluster.end(), robot) != cluster.end()) return cluster;
  }
  return clusters_.front();  // Unreachable: every robot is in a cluster.
}

void Team::CloseFrames(const std::vector<int>& cluster) {
  // Members tell each other the frames they know: compose along known pairs.
  for (bool changed = true; changed;) {
    changed = false;
    for (const int a : cluster) {
      for (const int via : cluster) {
        if (!frames_[a][via]) continue;
        for (const int c : cluster) {
          if (frames_[a][c] || !frames_[via][c]) continue;
          frames_[a][c] = *frames_[a][via] * *frames_[via][c];
          changed = true;
        }
      }
    }
  }
}

void Team::TickElections(double time_s) {
  for (int robot = 0; robot < static_cast<int>(elections_.size()); ++robot) {
    for (const ElectionMessage& message : bus_.Deliver(robot, time_s)) elections_[robot].Receive(message, time_s);
  }
  for (int robot = 0; robot < static_cast<int>(elections_.size()); ++robot) {
    for (const ElectionMessage& message : elections_[robot].Tick(time_s)) bus_.Broadcast(robot, time_s, message);
  }
}

std::optional<int> Team::FollowedLeader(int robot) const {
  const std::optional<int> leader = elections_[robot].leader();
  if (!leader || *leader == robot || !bus_.SameCluster(robot, *leader) || !frames_[robot][*leader] ||
      !frames_[*leader][robot]) {
    return std::nullopt;
  }
  return leader;
}

std::optional<std::pair<int, std::vector<CellClassChange>>> Team::ShareScan(int robot, const Pose2& local_pose,
                                                                            const LaserScan& scan,
                                                                            std::vector<TeamMember>& members) const {
  const std::optional<int> leader = FollowedLeader(robot);
  if (!leader) return std::nullopt;
  const Pose2 in_leader_map = *frames_[*leader][robot] * local_pose;
  return std::make_pair(*leader, members[*leader].explorer->IntegrateScan(in_leader_map, scan));
}

VelocityCommand Team::Command(int robot, double time_s, std::vector<TeamMember>& members) {
  TeamMember& member = members[robot];
  // Follow only a leader that is reachable now and whose frame is known;
  // otherwise lead (explore) yourself.
  const std::optional<int> leader = FollowedLeader(robot);
  if (!leader) return member.explorer->Step(time_s, member.local_pose());
  // The leader's pose reaches followers over the bus; in-process it is read
  // directly, and only within the cluster.
  const Point2 leader_here = *frames_[robot][*leader] * members[*leader].local_pose().position();
  int rank = 0;  // Followers line up by id.
  for (const int other : ClusterOf(robot)) rank += other != *leader && other < robot;
  return member.explorer->Follow(time_s, member.local_pose(), leader_here, options_.follow_distance_m * (rank + 1));
}

}  // namespace rendezvous
