#include "simulator/team.h"

#include <algorithm>

#include "agent/relative_pose.h"
#include "agent/team_agent.h"

namespace rendezvous {

Team::Team(int robot_count, const TeamOptions& options, std::uint64_t seed)
    : options_(options),
      rng_(seed),
      bus_(robot_count, options.bus, seed ^ 0x5bd1e995ULL),
      tracker_(robot_count, options.links),
      frames_(robot_count, std::vector<std::optional<Pose2>>(robot_count)) {
  for (int robot = 0; robot < robot_count; ++robot) {
    elections_.emplace_back(robot, options.election);
    frames_[robot][robot] = Pose2{};
  }
}

void Team::UpdateLinks(double time_s, const GroundTruthMap& map, std::vector<TeamMember>& members) {
  std::vector<Point2> positions;
  for (const TeamMember& member : members) positions.push_back(member.world_pose.position());
  const ClusterUpdate update = tracker_.Update(time_s, map, positions);
  for (const auto& [a, b] : update.meetings) Meet(a, b, update.previous_clusters, members);
  bus_.SetClusters(tracker_.cluster_of());
  for (const std::vector<int>& cluster : tracker_.clusters()) CloseFrames(cluster);
}

void Team::Meet(int a, int b, const std::vector<std::vector<int>>& previous_clusters,
                std::vector<TeamMember>& members) {
  const Pose2 measured = MeasureRelativePose(members[a].world_pose, members[b].world_pose,
                                             options_.relative_pose_noise_m, options_.relative_pose_noise_rad, rng_);
  const Pose2 b_in_a = MapFrameTransform(members[a].local_pose(), measured, members[b].local_pose());

  // Each side merges what the other side knows: maps and traces as they
  // were before this meeting, so nothing is merged back into its source.
  const OccupancyMap map_a = members[a].explorer->map(), map_b = members[b].explorer->map();
  const std::optional<ExplorationTrace> trace_a = members[a].explorer->trace();
  const std::optional<ExplorationTrace> trace_b = members[b].explorer->trace();
  const auto cluster_of = [&previous_clusters](int robot) -> const std::vector<int>& {
    for (const std::vector<int>& cluster : previous_clusters) {
      if (std::find(cluster.begin(), cluster.end(), robot) != cluster.end()) return cluster;
    }
    return previous_clusters.front();  // Unreachable: every robot is in a cluster.
  };
  // Each cluster merges it through its meeting member, whose frame its
  // members know (the meeting member's own frame is the identity).
  for (const int side : {a, b}) {
    const OccupancyMap& other_map = side == a ? map_b : map_a;
    const std::optional<ExplorationTrace>& other_trace = side == a ? trace_b : trace_a;
    const Pose2 other_in_side = side == a ? b_in_a : b_in_a.inverse();
    for (const int member : cluster_of(side)) {
      if (!frames_[member][side]) continue;
      members[member].explorer->MergeTeammate(other_map, other_trace ? &*other_trace : nullptr,
                                              *frames_[member][side] * other_in_side);
    }
  }
  frames_[a][b] = b_in_a;
  frames_[b][a] = b_in_a.inverse();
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
  const int rank = FollowRank(tracker_.ClusterOf(robot), *leader, robot);  // Followers line up by id.
  return member.explorer->Follow(time_s, member.local_pose(), leader_here, options_.follow_distance_m * (rank + 1));
}

}  // namespace rendezvous
