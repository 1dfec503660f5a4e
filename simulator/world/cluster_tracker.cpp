#include "simulator/world/cluster_tracker.h"

#include "common/input_error.h"

#include <algorithm>
#include <numeric>

namespace rendezvous {

const char* ToString(ClusterEventKind kind) { return kind == ClusterEventKind::kMerge ? "merge" : "split"; }

ClusterEventKind ClusterEventKindFromString(const std::string& text, const std::string& source) {
  if (text == "merge") return ClusterEventKind::kMerge;
  if (text == "split") return ClusterEventKind::kSplit;
  throw InputError(source + ": cluster event kind '" + text + "' is not merge or split");
}

ClusterTracker::ClusterTracker(int robot_count, const LinkOptions& options)
    : options_(options), cluster_of_(robot_count), cluster_times_s_(robot_count) {
  for (int robot = 0; robot < robot_count; ++robot) {
    clusters_.push_back({robot});
    cluster_of_[robot] = robot;
  }
}

const std::vector<int>& ClusterTracker::ClusterOf(int robot) const {
  for (const std::vector<int>& cluster : clusters_) {
    if (std::find(cluster.begin(), cluster.end(), robot) != cluster.end()) return cluster;
  }
  return clusters_.front();  // Unreachable: every robot is in a cluster.
}

int ClusterTracker::largest_cluster_size() const {
  size_t largest = 0;
  for (const std::vector<int>& cluster : clusters_) largest = std::max(largest, cluster.size());
  return static_cast<int>(largest);
}

ClusterUpdate ClusterTracker::Update(double time_s, const GroundTruthMap& map, const std::vector<Point2>& positions,
                                     const std::vector<bool>& present) {
  const int robot_count = static_cast<int>(positions.size());
  ClusterUpdate update;
  const auto absent = [&present](const std::pair<int, int>& link) {
    return !present.empty() && (!present[link.first] || !present[link.second]);
  };
  const bool authors = options_.model == ClusterModel::kAuthors;
  for (const std::pair<int, int>& link :
       authors ? ComputeLeaderLinks(map, positions, clusters_, options_) : ComputeLinks(map, positions, options_)) {
    if (!absent(link)) link_up_s_[link] = time_s;
  }
  for (auto it = link_up_s_.begin(); it != link_up_s_.end();) {
    // The authors' links never break.
    if (absent(it->first) || (!authors && time_s - it->second > options_.hold_s)) {
      it = link_up_s_.erase(it);
    } else {
      update.links.push_back(it->first);
      ++it;
    }
  }
  std::vector<std::vector<int>> clusters = ComputeClusters(robot_count, update.links);

  std::vector<int> joined(robot_count);
  std::iota(joined.begin(), joined.end(), 0);
  const auto root = [&joined](int label) {
    while (joined[label] != label) label = joined[label] = joined[joined[label]];
    return label;
  };
  for (const auto& [a, b] : update.links) {
    const int label_a = root(cluster_of_[a]), label_b = root(cluster_of_[b]);
    if (label_a == label_b) continue;
    joined[std::max(label_a, label_b)] = std::min(label_a, label_b);
    update.meetings.emplace_back(a, b);
  }
  std::vector<int> cluster_of(robot_count);
  for (const std::vector<int>& cluster : clusters) {
    for (const int robot : cluster) cluster_of[robot] = cluster.front();
  }
  // A split: some old cluster's members now lie in different clusters.
  bool split = false;
  for (const std::vector<int>& old_cluster : clusters_) {
    for (const int robot : old_cluster) split |= cluster_of[robot] != cluster_of[old_cluster.front()];
  }
  update.previous_clusters = std::move(clusters_);
  clusters_ = std::move(clusters);
  cluster_of_ = std::move(cluster_of);
  if (!update.meetings.empty()) events_.push_back({time_s, ClusterEventKind::kMerge, clusters_});
  if (split) events_.push_back({time_s, ClusterEventKind::kSplit, clusters_});
  for (int size = 1; size <= largest_cluster_size(); ++size) {
    if (!cluster_times_s_[size - 1]) cluster_times_s_[size - 1] = time_s;
  }
  return update;
}

Pose2 MeasureRelativePose(const Pose2& a_world, const Pose2& b_world, double noise_m, double noise_rad,
                          std::mt19937_64& rng) {
  std::normal_distribution<double> position_noise(0.0, noise_m);
  std::normal_distribution<double> heading_noise(0.0, noise_rad);
  Pose2 measured = a_world.inverse() * b_world;
  measured.x += position_noise(rng);
  measured.y += position_noise(rng);
  measured.theta = NormalizeAngle(measured.theta + heading_noise(rng));
  return measured;
}

}  // namespace rendezvous
